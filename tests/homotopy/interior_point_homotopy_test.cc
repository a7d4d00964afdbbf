// SolveInteriorPointHomotopy (ceres_gait/homotopy/interior_point_homotopy.h)
// end to end on the built-in problems, checked as the Ceres path is checked:
//   - the passive hopper (both schemes, h = 0.1 and 0.05) reproduces the
//     exact discrete solution of the same scheme (tests/oracles/, the
//     independent complementarity solver) to 1e-5 in y and l, with the
//     motor held locked (the partial trapezoid at h = 0.05, 121 knots, is
//     the hard one: IPOPT needs 705 iterations; with the KKT's AMD ordering
//     this core stalled in the first stage at 3000 iterations);
//   - hopper_stand (both schemes) stands still: usable, W <= 1e-4, foot on
//     the ground (gap <= 1e-6), l = 1.25 and u_l = 0.345 within 0.01
//     (README; tests/homotopy/active_hopper_solve_test.cc);
//   - hopper_hop N = 40 backward Euler: usable, W within 0.1 % of the IPOPT
//     peer's on the same NLP (measured: IPOPT 0.466867; this core 0.466866);
//   - a usable result is a KKT point: a restart at the final relaxation from
//     it moves the objective by less than 0.1 % and stays usable.
#include "ceres_gait/homotopy/interior_point_homotopy.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "ceres_gait/models/model_parameters.h"
#include "ceres_gait/transcription/builtin_problems.h"
#include "ceres_gait/transcription/gait_problem.h"
#include "gtest/gtest.h"
#include "tests/oracles/discrete_passive_hopper.h"

namespace ceres_gait {
namespace {

struct Solved {
  std::unique_ptr<GaitProblem> problem;
  InteriorPointHomotopySummary summary;
};

Solved SolveSpec(const ProblemSpec& spec) {
  Solved solved;
  std::string error;
  EXPECT_TRUE(BuildGaitProblem(spec, nullptr, &solved.problem, &error))
      << error;
  if (solved.problem == nullptr) return solved;
  SolveInteriorPointHomotopy(
      InteriorPointHomotopyOptions(), solved.problem.get(), &solved.summary);
  return solved;
}

ProblemSpec Load(const std::string& name, Scheme scheme) {
  ProblemSpec spec;
  std::string error;
  EXPECT_TRUE(LoadProblem(name, &spec, &error)) << error;
  spec.scheme = scheme;
  return spec;
}

struct PassiveCase {
  Scheme scheme;
  double h;
};

std::string PassiveCaseName(const ::testing::TestParamInfo<PassiveCase>& info) {
  std::string name = ToString(info.param.scheme);
  name += "_h" + std::to_string(static_cast<int>(info.param.h * 1000));
  return name;
}

class InteriorPointPassiveHopper
    : public ::testing::TestWithParam<PassiveCase> {};

TEST_P(InteriorPointPassiveHopper, ReproducesTheExactDiscreteSolution) {
  const PassiveCase c = GetParam();
  ProblemSpec spec = Load("hopper_passive", c.scheme);
  std::string error;
  ASSERT_TRUE(SetTimeStep(c.h, &spec, &error)) << error;
  Solved solved = SolveSpec(spec);
  ASSERT_NE(solved.problem, nullptr);
  ASSERT_TRUE(solved.summary.usable) << solved.summary.FullReport();
  const Trajectory& trajectory = solved.problem->trajectory();
  Hopper1DParameters parameters;
  ASSERT_TRUE(ApplyParameterMap(
      solved.problem->spec().model_parameters, &parameters, &error));
  std::vector<const double*> q;
  for (int k = 0; k < trajectory.num_knots(); ++k) q.push_back(trajectory.q(k));
  const testing::OracleDistance distance =
      testing::DistanceToDiscretePassiveHopper(
          parameters,
          c.scheme == Scheme::kBackwardEuler
              ? testing::OracleScheme::kBackwardEuler
              : testing::OracleScheme::kPartialTrapezoid,
          c.h,
          q);
  ASSERT_TRUE(distance.simulated);
  EXPECT_LE(distance.height, 1e-5);
  EXPECT_LE(distance.length, 1e-5);
  EXPECT_TRUE(distance.motor_locked);
}

INSTANTIATE_TEST_SUITE_P(
    BothSchemes,
    InteriorPointPassiveHopper,
    ::testing::Values(PassiveCase{Scheme::kBackwardEuler, 0.1},
                      PassiveCase{Scheme::kBackwardEuler, 0.05},
                      PassiveCase{Scheme::kPartialTrapezoid, 0.1},
                      PassiveCase{Scheme::kPartialTrapezoid, 0.05}),
    PassiveCaseName);

class InteriorPointStand : public ::testing::TestWithParam<Scheme> {};

TEST_P(InteriorPointStand, StandsStillWithTheSpringCarryingTheBody) {
  Solved solved = SolveSpec(Load("hopper_stand", GetParam()));
  ASSERT_NE(solved.problem, nullptr);
  EXPECT_TRUE(solved.summary.usable) << solved.summary.FullReport();
  const GaitProblem& problem = *solved.problem;
  const Trajectory& trajectory = problem.trajectory();
  EXPECT_LE(problem.Objective(), 1e-4) << solved.summary.FullReport();
  double l_min = INFINITY, l_max = -INFINITY;
  double u_min = INFINITY, u_max = -INFINITY;
  double max_gap = -INFINITY;
  for (int k = 0; k < trajectory.num_knots(); ++k) {
    l_min = std::min(l_min, trajectory.q(k)[1]);
    l_max = std::max(l_max, trajectory.q(k)[1]);
    u_min = std::min(u_min, trajectory.q(k)[2]);
    u_max = std::max(u_max, trajectory.q(k)[2]);
    max_gap = std::max(max_gap, problem.ContactGaps(k)[0]);
  }
  EXPECT_NEAR(l_min, 1.25, 0.01);
  EXPECT_NEAR(l_max, 1.25, 0.01);
  EXPECT_NEAR(u_min, 0.345, 0.01);
  EXPECT_NEAR(u_max, 0.345, 0.01);
  EXPECT_LE(max_gap, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(BothSchemes,
                         InteriorPointStand,
                         ::testing::Values(Scheme::kBackwardEuler,
                                           Scheme::kPartialTrapezoid),
                         [](const ::testing::TestParamInfo<Scheme>& info) {
                           return std::string(ToString(info.param));
                         });

TEST(InteriorPointHomotopy, HopperHopBackwardEulerMatchesTheIpoptPeerWork) {
  ProblemSpec spec = Load("hopper_hop", Scheme::kBackwardEuler);
  SetKnots(40, &spec);
  Solved solved = SolveSpec(spec);
  ASSERT_NE(solved.problem, nullptr);
  ASSERT_TRUE(solved.summary.usable) << solved.summary.FullReport();
  EXPECT_NEAR(solved.problem->Objective(), 0.466867, 0.001 * 0.466867);
  EXPECT_LE(solved.summary.max_violation, 1e-6);
}

// Restart at the final relaxation: one stage from the returned trajectory
// (primal only: y by least squares, z = 1), with the warm-start barrier
// (mu_0 = 1e-6, bound push 1e-9) so that the interior point does not leave
// the point to re-centre.
TEST(InteriorPointHomotopy, RestartFromAUsableResultMovesTheObjectiveLittle) {
  ProblemSpec spec = Load("hopper_hop", Scheme::kBackwardEuler);
  SetKnots(40, &spec);
  Solved solved = SolveSpec(spec);
  ASSERT_NE(solved.problem, nullptr);
  ASSERT_TRUE(solved.summary.usable) << solved.summary.FullReport();
  const double objective = solved.problem->Objective();
  ProblemSpec restart_spec = spec;
  restart_spec.homotopy.initial_relaxation = spec.homotopy.final_relaxation;
  std::unique_ptr<GaitProblem> restart;
  std::string error;
  ASSERT_TRUE(BuildGaitProblem(
      restart_spec, &solved.problem->trajectory(), &restart, &error))
      << error;
  InteriorPointHomotopyOptions options;
  options.interior_point.mu_init = 1e-6;
  options.interior_point.bound_push = 1e-9;
  options.interior_point.bound_frac = 1e-9;
  InteriorPointHomotopySummary summary;
  SolveInteriorPointHomotopy(options, restart.get(), &summary);
  ASSERT_TRUE(summary.usable) << summary.FullReport();
  EXPECT_LT(std::abs(restart->Objective() - objective), 1e-3 * objective)
      << objective << " -> " << restart->Objective();
}

// Every stage but the last stops at intermediate_stage_max_iterations; the
// last one still converges (hopper_hop, BE, N = 40: three stages).
TEST(InteriorPointHomotopy, IntermediateStagesStopAtTheirIterationCap) {
  ProblemSpec spec = Load("hopper_hop", Scheme::kBackwardEuler);
  SetKnots(40, &spec);
  std::unique_ptr<GaitProblem> problem;
  std::string error;
  ASSERT_TRUE(BuildGaitProblem(spec, nullptr, &problem, &error)) << error;
  InteriorPointHomotopyOptions options;
  options.intermediate_stage_max_iterations = 5;
  InteriorPointHomotopySummary summary;
  SolveInteriorPointHomotopy(options, problem.get(), &summary);
  ASSERT_GE(summary.stage_reports.size(), 2u) << summary.FullReport();
  for (size_t i = 0; i + 1 < summary.stage_reports.size(); ++i) {
    EXPECT_LE(summary.stage_reports[i].iterations, 5) << "stage " << i;
  }
  EXPECT_GT(summary.stage_reports.back().iterations, 5);
  EXPECT_TRUE(summary.usable) << summary.FullReport();
  options.intermediate_stage_max_iterations = 0;
  SolveInteriorPointHomotopy(options, problem.get(), &summary);
  EXPECT_FALSE(summary.usable);
  EXPECT_NE(summary.message.find("intermediate_stage_max_iterations"),
            std::string::npos)
      << summary.message;
}

TEST(InteriorPointHomotopy, ReportsAnUnknownCostFormulation) {
  ProblemSpec spec = Load("hopper_hop", Scheme::kBackwardEuler);
  std::unique_ptr<GaitProblem> problem;
  std::string error;
  ASSERT_TRUE(BuildGaitProblem(spec, nullptr, &problem, &error)) << error;
  InteriorPointHomotopyOptions options;
  options.nlp.cost_formulation = "quadratic";
  InteriorPointHomotopySummary summary;
  SolveInteriorPointHomotopy(options, problem.get(), &summary);
  EXPECT_FALSE(summary.usable);
  EXPECT_NE(summary.message.find("cost_formulation"), std::string::npos)
      << summary.message;
  EXPECT_EQ(summary.stages, 0);
}

}  // namespace
}  // namespace ceres_gait
