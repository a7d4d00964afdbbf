// The biped gait problem (built-in "biped", docs/method.md section 3.5): the
// transcription's blocks, the generic guesses against the half-stride
// boundary, the objective W / distance against a computation from the
// trajectory written here, the mirrored inputs of knot 0, and an end-to-end
// solve at a small grid that must be usable and reproducible.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "ceres_gait/analysis/gait_analysis.h"
#include "ceres_gait/homotopy/homotopy_solver.h"
#include "ceres_gait/homotopy/multi_start.h"
#include "ceres_gait/models/planar_biped.h"
#include "ceres_gait/transcription/builtin_problems.h"
#include "ceres_gait/transcription/gait_problem.h"
#include "gtest/gtest.h"
#include "tests/small_biped_problem.h"

namespace ceres_gait {
namespace {

constexpr int kN = PlanarBiped::kNumCoordinates;

ProblemSpec BipedSpec() {
  ProblemSpec spec;
  std::string error;
  EXPECT_TRUE(LoadProblem("biped", &spec, &error)) << error;
  return spec;
}

std::unique_ptr<GaitProblem> Build(const ProblemSpec& spec) {
  std::unique_ptr<GaitProblem> problem;
  std::string error;
  EXPECT_TRUE(BuildGaitProblem(spec, nullptr, &problem, &error)) << error;
  return problem;
}

int CountBlocks(const GaitProblem& problem, ConstraintGroup group) {
  return static_cast<int>(
      std::count_if(problem.constraints().blocks().begin(),
                    problem.constraints().blocks().end(),
                    [group](const ConstraintSet::Block& block) {
                      return block.group == group;
                    }));
}

TEST(BipedGaitProblem, HasTheHalfStrideBlocks) {
  const ProblemSpec spec = BipedSpec();
  ASSERT_EQ(spec.knots, 40);
  ASSERT_TRUE(spec.half_stride);
  const std::unique_ptr<GaitProblem> problem = Build(spec);
  ASSERT_NE(problem, nullptr);
  ceres::Problem* ceres_problem = problem->mutable_problem();
  Trajectory* trajectory = problem->mutable_trajectory();
  // Knot 0 is the mirror of knot N-1: no tau_0, no lambda_0.
  EXPECT_FALSE(ceres_problem->HasParameterBlock(trajectory->lambda(0)));
  EXPECT_FALSE(ceres_problem->HasParameterBlock(trajectory->tau(0)));
  EXPECT_TRUE(ceres_problem->HasParameterBlock(trajectory->lambda(1)));
  EXPECT_EQ(CountBlocks(*problem, ConstraintGroup::kDynamics), 39);
  EXPECT_EQ(CountBlocks(*problem, ConstraintGroup::kContact), 39);
  // Friction cone and no-slip at every knot with contact.
  EXPECT_EQ(CountBlocks(*problem, ConstraintGroup::kFriction), 2 * 39);
  // Coordinate ranges at every knot, plus the time-step bounds.
  EXPECT_EQ(CountBlocks(*problem, ConstraintGroup::kLimits), 40 + 1);
  EXPECT_EQ(CountBlocks(*problem, ConstraintGroup::kBoundary), 1);
  // Constraints plus one cost residual per interval and motor.
  EXPECT_EQ(ceres_problem->NumResidualBlocks(),
            39 + 39 + 78 + 41 + 1 + 39 * PlanarBiped::kNumInputs);
}

// The legs-crossing and standing guesses satisfy the whole half-stride
// boundary (mirror, speed, equal hip angles) exactly and carry no force; the
// held posture does not move and so misses the speed row.
TEST(BipedGaitProblem, GenericGuessesMeetTheBoundaryWithoutForces) {
  for (const char* kind : {"legs_crossing", "standing", "hold"}) {
    ProblemSpec spec = BipedSpec();
    spec.initial_guess = kind;
    const std::unique_ptr<GaitProblem> problem = Build(spec);
    const GroupViolation boundary =
        problem->constraints()
            .Violations()[static_cast<int>(ConstraintGroup::kBoundary)];
    if (std::string(kind) == "hold") {
      EXPECT_NEAR(boundary.max_violation, spec.speed * 39 * spec.h, 1e-12);
    } else {
      EXPECT_LE(boundary.max_violation, 1e-12) << kind;
    }
    const Trajectory& trajectory = problem->trajectory();
    for (int k = 0; k < trajectory.num_knots(); ++k) {
      for (int i = 0; i < PlanarBiped::kNumInputs; ++i) {
        EXPECT_EQ(trajectory.tau(k)[i], 0.0);
      }
      for (int i = 0; i < PlanarBiped::kNumContactForces; ++i) {
        EXPECT_EQ(trajectory.lambda(k)[i], 0.0);
      }
    }
  }
  // The legs do cross: the left leg behind, the right in front mid-stride.
  ProblemSpec spec = BipedSpec();
  const std::unique_ptr<GaitProblem> problem = Build(spec);
  const double* middle = problem->trajectory().q(20);
  EXPECT_LT(middle[PlanarBiped::AlphaIndex(0)], -0.25);
  EXPECT_GT(middle[PlanarBiped::AlphaIndex(1)], 0.25);
}

TEST(BipedGaitProblem, ObjectiveIsPositiveWorkOverDistance) {
  for (Scheme scheme : {Scheme::kBackwardEuler, Scheme::kPartialTrapezoid}) {
    ProblemSpec spec = BipedSpec();
    spec.scheme = scheme;
    const std::unique_ptr<GaitProblem> problem = Build(spec);
    Trajectory* trajectory = problem->mutable_trajectory();
    // Torques and motor velocities of both signs.
    for (int k = 1; k < trajectory->num_knots(); ++k) {
      for (int i = 0; i < PlanarBiped::kNumInputs; ++i) {
        trajectory->tau(k)[i] = std::sin(0.7 * k + i);
        const int motor = PlanarBiped::MotorCoordinates()[i];
        trajectory->qd(k)[motor] = std::cos(0.3 * k - i);
        trajectory->q(k)[motor] = 0.1 * std::sin(0.2 * k + i);
      }
    }
    const double h = trajectory->h_value();
    double work = 0.0;
    for (int k = 0; k + 1 < trajectory->num_knots(); ++k) {
      for (int i = 0; i < PlanarBiped::kNumInputs; ++i) {
        const int motor = PlanarBiped::MotorCoordinates()[i];
        const double tau = trajectory->tau(k + 1)[i];
        if (scheme == Scheme::kBackwardEuler) {
          work += std::max(
              tau * (trajectory->q(k + 1)[motor] - trajectory->q(k)[motor]),
              0.0);
        } else {
          work += 0.5 * h *
                  (std::max(tau * trajectory->qd(k)[motor], 0.0) +
                   std::max(tau * trajectory->qd(k + 1)[motor], 0.0));
        }
      }
    }
    const double distance =
        trajectory->q(trajectory->num_knots() - 1)[0] - trajectory->q(0)[0];
    ASSERT_GT(distance, 0.0);
    EXPECT_NEAR(problem->Objective(), work / distance, 1e-12 * work / distance);
  }
}

TEST(BipedGaitProblem, KnotZeroInputsMirrorTheLastInterval) {
  const std::unique_ptr<GaitProblem> problem = Build(BipedSpec());
  Trajectory* trajectory = problem->mutable_trajectory();
  const int last = trajectory->num_knots() - 1;
  for (int i = 0; i < 4; ++i) {
    trajectory->tau(last)[i] = 1.0 + i;
    trajectory->lambda(last)[i] = 10.0 + i;
  }
  double tau[4], lambda[4];
  ASSERT_TRUE(problem->InputsAt(0, tau, lambda));
  // (L, R) pairs swapped.
  EXPECT_EQ(tau[0], 3.0);
  EXPECT_EQ(tau[1], 4.0);
  EXPECT_EQ(tau[2], 1.0);
  EXPECT_EQ(tau[3], 2.0);
  EXPECT_EQ(lambda[0], 12.0);
  EXPECT_EQ(lambda[1], 13.0);
  EXPECT_EQ(lambda[2], 10.0);
  EXPECT_EQ(lambda[3], 11.0);
}

// End to end at N = 12 (the shipped problem with --knots=12 --speed=0.5,
// backward Euler): usable, so every defect is within the tolerance; the body
// advances v T; a second solve of the same spec gives the same numbers.
TEST(BipedGaitProblem, SmallGridSolvesToAUsableGaitReproducibly) {
  ProblemSpec spec = SmallBipedSpec(12);
  spec.speed = 0.5;
  spec.scheme = Scheme::kBackwardEuler;
  MultiStartResult first, second;
  std::string error;
  ASSERT_TRUE(SolveFromStarts(spec, nullptr, 0, &first, &error)) << error;
  ASSERT_TRUE(SolveFromStarts(spec, nullptr, 0, &second, &error)) << error;
  const HomotopySummary& summary = first.summary;
  EXPECT_TRUE(summary.IsSolutionUsable()) << summary.FullReport();
  const double tolerance = spec.homotopy.feasibility_tolerance;
  EXPECT_LE(summary.final_point.dynamics.max_violation, tolerance);
  EXPECT_LE(summary.final_point.boundary.max_violation, tolerance);
  EXPECT_LE(summary.final_point.friction.max_violation, tolerance);
  EXPECT_LE(summary.final_point.limits.max_violation, tolerance);
  EXPECT_LE(summary.final_point.complementarity.max_violation, tolerance);
  const GaitProblem& problem = *first.problem;
  const double stride = problem.trajectory().h_value() * 11;
  EXPECT_NEAR(problem.Distance(), spec.speed * stride, 1e-5);
  const double cot = problem.Objective();
  EXPECT_GT(cot, 0.0);
  EXPECT_LT(cot, 1.0);
  const GaitAnalysis gait = AnalyseGait(problem);
  EXPECT_NE(gait.label, "other");
  EXPECT_NE(gait.label, "standing");
  // Reproducible: the same spec gives the same solution.
  EXPECT_EQ(second.problem->Objective(), cot);
  EXPECT_EQ(second.summary.total_ceres_iterations,
            summary.total_ceres_iterations);
}

}  // namespace
}  // namespace ceres_gait
