// End-to-end acceptance of the passive hopper (paper section III-A, Figs.
// 2-3): the optimiser, run through the built-in problem file, the
// transcription and the homotopy, must reproduce
//   (1) the exact discrete solution of the same scheme, computed step by step
//       by an independent complementarity solver (tests/oracles/), and
//   (2) the energetics of the analytic event solution: backward Euler loses
//       about 20 % of the energy by t = 2 at h = 0.1; the partial trapezoidal
//       scheme stays within 2 % of the analytic energy up to t = 6 at
//       h = 0.1 and stays bounded at h = 0.5.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "ceres_gait/analysis/passive_hopper_analytic.h"
#include "ceres_gait/homotopy/homotopy_solver.h"
#include "ceres_gait/models/model_parameters.h"
#include "ceres_gait/transcription/builtin_problems.h"
#include "ceres_gait/transcription/gait_problem.h"
#include "gtest/gtest.h"
#include "tests/oracles/discrete_passive_hopper.h"

namespace ceres_gait {
namespace {

struct Solved {
  std::unique_ptr<GaitProblem> problem;
  HomotopySummary summary;
};

Solved SolvePassive(Scheme scheme, double h) {
  ProblemSpec spec;
  std::string error;
  EXPECT_TRUE(LoadProblem("hopper_passive", &spec, &error)) << error;
  spec.scheme = scheme;
  EXPECT_TRUE(SetTimeStep(h, &spec, &error)) << error;
  Solved solved;
  EXPECT_TRUE(BuildGaitProblem(spec, nullptr, &solved.problem, &error))
      << error;
  // The augmented-Lagrangian method against the oracle (the interior point's
  // own oracle test, interior_point_homotopy_test.cc, leaves out h = 0.5,
  // where the final barrier parameter's sqrt(mu) perturbation of the grazing
  // contact exceeds 1e-5).
  spec.homotopy.method = "augmented_lagrangian";
  SolveHomotopy(spec.homotopy, solved.problem.get(), &solved.summary);
  return solved;
}

Hopper1DParameters PassiveParameters(const GaitProblem& problem) {
  Hopper1DParameters parameters;
  std::string error;
  EXPECT_TRUE(
      ApplyParameterMap(problem.spec().model_parameters, &parameters, &error));
  return parameters;
}

struct Case {
  Scheme scheme;
  double h;
};

class PassiveHopperAgainstOracle : public ::testing::TestWithParam<Case> {};

TEST_P(PassiveHopperAgainstOracle, ReproducesTheExactDiscreteSolution) {
  const Case c = GetParam();
  Solved solved = SolvePassive(c.scheme, c.h);
  ASSERT_TRUE(solved.summary.IsSolutionUsable()) << solved.summary.FullReport();
  const GaitProblem& problem = *solved.problem;
  const Trajectory& trajectory = problem.trajectory();

  std::vector<testing::OracleKnot> oracle;
  const testing::OracleKnot initial{1.3, 1.0, 0.0, 0.0, 0.0};
  ASSERT_TRUE(testing::SimulateDiscretePassiveHopper(
      PassiveParameters(problem),
      c.scheme == Scheme::kBackwardEuler
          ? testing::OracleScheme::kBackwardEuler
          : testing::OracleScheme::kPartialTrapezoid,
      c.h,
      trajectory.num_knots(),
      initial,
      &oracle));
  ASSERT_EQ(static_cast<int>(oracle.size()), trajectory.num_knots());
  double max_height_error = 0.0, max_length_error = 0.0;
  for (int k = 0; k < trajectory.num_knots(); ++k) {
    max_height_error =
        std::max(max_height_error, std::abs(trajectory.q(k)[0] - oracle[k].y));
    max_length_error =
        std::max(max_length_error, std::abs(trajectory.q(k)[1] - oracle[k].l));
    EXPECT_EQ(trajectory.q(k)[2], 0.0) << "the motor is locked, knot " << k;
  }
  EXPECT_LE(max_height_error, 1e-5);
  EXPECT_LE(max_length_error, 1e-5);
}

INSTANTIATE_TEST_SUITE_P(
    BothSchemes,
    PassiveHopperAgainstOracle,
    ::testing::Values(Case{Scheme::kBackwardEuler, 0.5},
                      Case{Scheme::kBackwardEuler, 0.2},
                      Case{Scheme::kBackwardEuler, 0.1},
                      Case{Scheme::kBackwardEuler, 0.05},
                      Case{Scheme::kBackwardEuler, 0.02},
                      // 601 knots: once stalled with the initial state moved
                      // (boundary penalty not scaled with N).
                      Case{Scheme::kBackwardEuler, 0.01},
                      Case{Scheme::kPartialTrapezoid, 0.5},
                      Case{Scheme::kPartialTrapezoid, 0.2},
                      Case{Scheme::kPartialTrapezoid, 0.1},
                      Case{Scheme::kPartialTrapezoid, 0.05},
                      Case{Scheme::kPartialTrapezoid, 0.02},
                      Case{Scheme::kPartialTrapezoid, 0.01}),
    [](const ::testing::TestParamInfo<Case>& info) {
      std::string name = ToString(info.param.scheme);
      name += "_h" + std::to_string(static_cast<int>(info.param.h * 1000));
      return name;
    });

PassiveHopperAnalytic Analytic(const GaitProblem& problem) {
  PassiveHopperAnalytic analytic;
  std::string error;
  EXPECT_TRUE(PassiveHopperAnalytic::Create(PassiveParameters(problem),
                                            1.3,
                                            problem.spec().duration,
                                            &analytic,
                                            &error))
      << error;
  return analytic;
}

TEST(PassiveHopperEnergy, BackwardEulerLosesAboutTwentyPercentByTimeTwo) {
  Solved solved = SolvePassive(Scheme::kBackwardEuler, 0.1);
  ASSERT_TRUE(solved.summary.IsSolutionUsable());
  const std::vector<double> energy = solved.problem->Energies();
  const double ratio = energy[20] / energy[0];  // t = 2
  // The paper: "almost 20 % of the system energy is erroneously lost";
  // the analytic solution has lost only the 1 % foot impact by then.
  EXPECT_GT(ratio, 0.75);
  EXPECT_LT(ratio, 0.85);
  const PassiveHopperAnalytic analytic = Analytic(*solved.problem);
  EXPECT_NEAR(
      analytic.StateAt(2.0).energy / analytic.StateAt(0.0).energy, 0.99, 1e-9);
}

TEST(PassiveHopperEnergy, PartialTrapezoidStaysWithinTwoPercentAtHZeroOne) {
  Solved solved = SolvePassive(Scheme::kPartialTrapezoid, 0.1);
  ASSERT_TRUE(solved.summary.IsSolutionUsable());
  const PassiveHopperAnalytic analytic = Analytic(*solved.problem);
  const std::vector<double> energy = solved.problem->Energies();
  const Trajectory& trajectory = solved.problem->trajectory();
  double worst = 0.0;
  for (int k = 0; k < trajectory.num_knots(); ++k) {
    const double exact = analytic.StateAt(trajectory.time(k)).energy;
    worst = std::max(worst, std::abs(energy[k] - exact) / energy[0]);
  }
  EXPECT_LE(worst, 0.02);
}

TEST(PassiveHopperEnergy, PartialTrapezoidStaysBoundedAtHZeroFive) {
  Solved solved = SolvePassive(Scheme::kPartialTrapezoid, 0.5);
  ASSERT_TRUE(solved.summary.IsSolutionUsable());
  const std::vector<double> energy = solved.problem->Energies();
  for (size_t k = 0; k < energy.size(); ++k) {
    EXPECT_LE(energy[k] / energy[0], 1.0 + 1e-6) << "knot " << k;
    EXPECT_GE(energy[k] / energy[0], 0.5) << "knot " << k;
  }
}

TEST(PassiveHopperProblem, DetectsExactlyYAndMotorAsContinuous) {
  ProblemSpec spec;
  std::string error;
  ASSERT_TRUE(LoadProblem("hopper_passive", &spec, &error)) << error;
  std::unique_ptr<GaitProblem> problem;
  ASSERT_TRUE(BuildGaitProblem(spec, nullptr, &problem, &error)) << error;
  EXPECT_EQ(problem->continuous_coordinates(),
            (std::vector<bool>{true, false, true}));
}

}  // namespace
}  // namespace ceres_gait
