// The back-off of the homotopy driver (ceres_gait/homotopy/homotopy_solver.h):
// a stage whose ceres::Solve ends in FAILURE is retried from the previous point
// with the relaxation sqrt(previous * failed), at most max_backoffs times in a
// row, and the driver keeps the best usable point (method
// augmented_lagrangian).
//
// Failures are forced by an extra residual block, written here, whose
// Evaluate returns false for its first K calls (counted in a shared counter)
// and then returns a zero residual. It sits on a constant parameter block
// (the fixed time step h of the passive hopper, or a constant block owned by
// the test), so Ceres evaluates it exactly once per Solve, while it removes
// the fixed residual blocks in the preprocessor; a failed evaluation there
// ends that Solve in FAILURE before any iterate moves. The tests check:
//   - one failed first stage: num_backoffs, the stage's backed_off flag, the
//     retried relaxation sqrt((initial / reduction) * initial), the schedule
//     after it, a usable end point equal (to 1e-6) to a clean solve;
//   - two failures in a row: sqrt(previous * failed) with the previous
//     relaxation unchanged;
//   - a residual that always fails: max_backoffs + 1 attempts, termination
//     kFailure, not usable, a message saying that the stage failed, and the
//     initial trajectory (the last good point) returned unchanged;
//   - on the active hopper (a problem with a cost), with many polishing
//     stages and a failure at the final relaxation: the returned objective
//     is no worse than that of any stage that met the usable test. (The
//     driver stops at its first usable stage, so this mainly checks that
//     the reported final point is the returned one and is that stage's.)
#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "ceres/problem.h"
#include "ceres/sized_cost_function.h"
#include "ceres_gait/homotopy/homotopy_solver.h"
#include "ceres_gait/transcription/builtin_problems.h"
#include "ceres_gait/transcription/gait_problem.h"
#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

// The back-off belongs to the augmented-Lagrangian method (a failed Ceres
// solve); the interior point has no stage retry.
HomotopyOptions AugmentedLagrangian(HomotopyOptions options) {
  options.method = "augmented_lagrangian";
  return options;
}

// Fails the evaluations number first_failure .. first_failure +
// num_failures - 1 (all from first_failure on when num_failures < 0) and
// otherwise returns r = 0 with a zero Jacobian. `calls` counts evaluations
// and must outlive the cost function (the ceres::Problem owns the latter).
class FailingResidual : public ceres::SizedCostFunction<1, 1> {
 public:
  FailingResidual(std::atomic<int>* calls, int first_failure, int num_failures)
      : calls_(calls),
        first_failure_(first_failure),
        num_failures_(num_failures) {}

  bool Evaluate(double const* const* /*parameters*/,
                double* residuals,
                double** jacobians) const override {
    const int call = calls_->fetch_add(1);
    if (call >= first_failure_ &&
        (num_failures_ < 0 || call < first_failure_ + num_failures_)) {
      return false;
    }
    residuals[0] = 0.0;
    if (jacobians != nullptr && jacobians[0] != nullptr) jacobians[0][0] = 0.0;
    return true;
  }

 private:
  std::atomic<int>* calls_;
  int first_failure_;
  int num_failures_;
};

std::unique_ptr<GaitProblem> BuildProblem(const std::string& name, double h) {
  ProblemSpec spec;
  std::string error;
  EXPECT_TRUE(LoadProblem(name, &spec, &error)) << error;
  if (h > 0.0) {
    EXPECT_TRUE(SetTimeStep(h, &spec, &error)) << error;
  }
  std::unique_ptr<GaitProblem> problem;
  EXPECT_TRUE(BuildGaitProblem(spec, nullptr, &problem, &error)) << error;
  return problem;
}

// The passive hopper at h = 0.5 (13 knots): a fast problem whose time step
// is a constant parameter block.
std::unique_ptr<GaitProblem> PassiveProblem() {
  return BuildProblem("hopper_passive", 0.5);
}

// Adds a FailingResidual on the constant h block of `problem` that fails
// its first `num_failures` evaluations (all when < 0).
void AddFailingResidualOnTimeStep(GaitProblem* problem,
                                  std::atomic<int>* calls,
                                  int num_failures) {
  ASSERT_TRUE(problem->mutable_problem()->IsParameterBlockConstant(
      problem->mutable_trajectory()->h()));
  problem->mutable_problem()->AddResidualBlock(
      new FailingResidual(calls, 0, num_failures),
      nullptr,
      problem->mutable_trajectory()->h());
}

double MaxHeightDifference(const Trajectory& a, const Trajectory& b) {
  double worst = 0.0;
  for (int k = 0; k < a.num_knots(); ++k) {
    worst = std::max(worst, std::abs(a.q(k)[0] - b.q(k)[0]));
  }
  return worst;
}

bool SameValues(const Trajectory& a, const Trajectory& b) {
  if (!a.SameShape(b) || a.h_value() != b.h_value()) return false;
  for (int k = 0; k < a.num_knots(); ++k) {
    for (int i = 0; i < a.num_coordinates(); ++i) {
      if (a.q(k)[i] != b.q(k)[i] || a.qd(k)[i] != b.qd(k)[i]) return false;
    }
    for (int i = 0; i < a.num_inputs(); ++i) {
      if (a.tau(k)[i] != b.tau(k)[i]) return false;
    }
    for (int i = 0; i < a.num_contact_forces(); ++i) {
      if (a.lambda(k)[i] != b.lambda(k)[i]) return false;
    }
  }
  return true;
}

TEST(HomotopyBackoff, FailedFirstStageIsRetriedWithALargerRelaxation) {
  // The clean solve.
  auto clean = PassiveProblem();
  const HomotopyOptions options = AugmentedLagrangian(clean->spec().homotopy);
  HomotopySummary clean_summary;
  SolveHomotopy(options, clean.get(), &clean_summary);
  ASSERT_TRUE(clean_summary.IsSolutionUsable()) << clean_summary.FullReport();
  EXPECT_EQ(clean_summary.num_backoffs, 0);

  // The same problem, with the first stage's Solve forced to fail.
  auto problem = PassiveProblem();
  std::atomic<int> calls(0);
  AddFailingResidualOnTimeStep(problem.get(), &calls, 1);
  HomotopySummary summary;
  SolveHomotopy(options, problem.get(), &summary);
  ASSERT_GE(summary.stages.size(), 3u) << summary.FullReport();
  // One evaluation per Solve (the preprocessor's, of a fixed block).
  EXPECT_EQ(calls.load(), static_cast<int>(summary.stages.size()));

  EXPECT_GE(summary.num_backoffs, 1);
  EXPECT_EQ(summary.num_backoffs, 1);
  const HomotopyStage& failed = summary.stages[0];
  EXPECT_TRUE(failed.backed_off);
  EXPECT_EQ(failed.ceres_termination, "FAILURE");
  EXPECT_EQ(failed.relaxation, options.initial_relaxation);
  for (size_t s = 1; s < summary.stages.size(); ++s) {
    EXPECT_FALSE(summary.stages[s].backed_off) << s;
  }
  // The retry: sqrt(previous * failed), where the previous relaxation is
  // that of the virtual stage before stage 0, initial / reduction; i.e.
  // initial / sqrt(reduction) = 0.01 / sqrt(0.1) = 0.0316 here.
  const double previous =
      options.initial_relaxation / options.relaxation_reduction;
  const double retried = std::sqrt(previous * options.initial_relaxation);
  EXPECT_NEAR(summary.stages[1].relaxation, retried, 1e-15);
  EXPECT_GT(summary.stages[1].relaxation, options.initial_relaxation);
  EXPECT_LT(summary.stages[1].relaxation, previous);
  // Then the schedule continues from the retried relaxation.
  EXPECT_NEAR(summary.stages[2].relaxation,
              retried * options.relaxation_reduction,
              1e-15);

  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.FullReport();
  EXPECT_EQ(summary.termination, HomotopyTermination::kConverged);
  EXPECT_LE(summary.stages.back().relaxation, options.final_relaxation);
  EXPECT_TRUE(problem->trajectory().AllFinite());
  EXPECT_LE(MaxHeightDifference(problem->trajectory(), clean->trajectory()),
            1e-6);
}

TEST(HomotopyBackoff, ConsecutiveFailuresKeepThePreviousRelaxation) {
  auto problem = PassiveProblem();
  const HomotopyOptions options = AugmentedLagrangian(problem->spec().homotopy);
  ASSERT_GE(options.max_backoffs, 2);
  std::atomic<int> calls(0);
  AddFailingResidualOnTimeStep(problem.get(), &calls, 2);
  HomotopySummary summary;
  SolveHomotopy(options, problem.get(), &summary);
  ASSERT_GE(summary.stages.size(), 3u) << summary.FullReport();
  EXPECT_EQ(summary.num_backoffs, 2);
  EXPECT_TRUE(summary.stages[0].backed_off);
  EXPECT_TRUE(summary.stages[1].backed_off);
  EXPECT_FALSE(summary.stages[2].backed_off);
  const double previous =
      options.initial_relaxation / options.relaxation_reduction;
  const double first_retry = std::sqrt(previous * options.initial_relaxation);
  EXPECT_NEAR(summary.stages[1].relaxation, first_retry, 1e-15);
  EXPECT_NEAR(
      summary.stages[2].relaxation, std::sqrt(previous * first_retry), 1e-15);
  EXPECT_TRUE(summary.IsSolutionUsable()) << summary.FullReport();
}

TEST(HomotopyBackoff, GivesUpAfterMaxBackoffsPlusOneAttempts) {
  for (int max_backoffs : {0, 2, 4}) {
    auto problem = PassiveProblem();
    const Trajectory initial = problem->trajectory();
    HomotopyOptions options = AugmentedLagrangian(problem->spec().homotopy);
    options.max_backoffs = max_backoffs;
    std::atomic<int> calls(0);
    AddFailingResidualOnTimeStep(problem.get(), &calls, -1);
    HomotopySummary summary;
    SolveHomotopy(options, problem.get(), &summary);
    const std::string tag = "max_backoffs " + std::to_string(max_backoffs);

    ASSERT_EQ(static_cast<int>(summary.stages.size()), max_backoffs + 1)
        << tag << "\n"
        << summary.FullReport();
    EXPECT_EQ(calls.load(), max_backoffs + 1) << tag;
    EXPECT_EQ(summary.num_backoffs, max_backoffs) << tag;
    for (int s = 0; s <= max_backoffs; ++s) {
      EXPECT_EQ(summary.stages[s].ceres_termination, "FAILURE") << tag;
      EXPECT_EQ(summary.stages[s].backed_off, s < max_backoffs) << tag;
    }
    EXPECT_EQ(summary.termination, HomotopyTermination::kFailure) << tag;
    EXPECT_FALSE(summary.IsSolutionUsable()) << tag;
    EXPECT_NE(summary.message.find("failed"), std::string::npos)
        << tag << ": " << summary.message;
    EXPECT_NE(summary.message.find(std::to_string(max_backoffs + 1) +
                                   " times in a row"),
              std::string::npos)
        << tag << ": " << summary.message;
    // No stage succeeded: the returned point is the initial guess.
    EXPECT_TRUE(problem->trajectory().AllFinite()) << tag;
    EXPECT_TRUE(SameValues(problem->trajectory(), initial)) << tag;
    EXPECT_TRUE(std::isfinite(summary.final_point.objective)) << tag;
  }
}

// The stages of `summary` that met the driver's usable test: two
// consecutive successful stages at the final relaxation, both feasible, with
// a settled objective.
std::vector<const HomotopyStage*> UsableStages(const HomotopySummary& summary,
                                               const HomotopyOptions& options) {
  auto worst = [](const HomotopyStage& stage) {
    return std::max({stage.dynamics.max_violation,
                     stage.boundary.max_violation,
                     stage.limits.max_violation,
                     stage.complementarity.max_violation});
  };
  std::vector<const HomotopyStage*> usable;
  const HomotopyStage* previous = nullptr;
  for (const HomotopyStage& stage : summary.stages) {
    if (stage.ceres_termination == "FAILURE") continue;  // retried
    if (previous != nullptr &&
        previous->relaxation <= options.final_relaxation &&
        stage.relaxation <= options.final_relaxation &&
        worst(*previous) <= options.feasibility_tolerance &&
        worst(stage) <= options.feasibility_tolerance) {
      const double change = std::abs(stage.objective - previous->objective);
      const double relative =
          change <= 1e-12
              ? 0.0
              : change / std::max(std::abs(previous->objective), 1e-12);
      if (relative <= options.cost_change_tolerance) usable.push_back(&stage);
    }
    previous = &stage;
  }
  return usable;
}

TEST(HomotopyBackoff, NeverReturnsAWorsePointThanTheBestUsableOne) {
  auto problem = BuildProblem("hopper_stand", -1.0);
  HomotopyOptions options = AugmentedLagrangian(problem->spec().homotopy);
  options.max_polish_stages = 20;
  // A constant block of the test's own carries the failing residual; fail
  // the Solve of the first final-relaxation stage (one evaluation per
  // Solve), so that a back-off happens at the end of the schedule too.
  const int schedule =
      static_cast<int>(std::ceil(
          std::log(options.final_relaxation / options.initial_relaxation) /
              std::log(options.relaxation_reduction) -
          1e-9)) +
      1;
  double constant_block = 0.0;
  std::atomic<int> calls(0);
  problem->mutable_problem()->AddParameterBlock(&constant_block, 1);
  problem->mutable_problem()->SetParameterBlockConstant(&constant_block);
  problem->mutable_problem()->AddResidualBlock(
      new FailingResidual(&calls, schedule - 1, 1), nullptr, &constant_block);

  HomotopySummary summary;
  SolveHomotopy(options, problem.get(), &summary);
  ASSERT_GE(static_cast<int>(summary.stages.size()), schedule + 1)
      << summary.FullReport();
  EXPECT_EQ(calls.load(), static_cast<int>(summary.stages.size()));
  EXPECT_EQ(summary.num_backoffs, 1) << summary.FullReport();
  EXPECT_TRUE(summary.stages[schedule - 1].backed_off);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.FullReport();

  const std::vector<const HomotopyStage*> usable =
      UsableStages(summary, options);
  ASSERT_FALSE(usable.empty()) << summary.FullReport();
  for (const HomotopyStage* stage : usable) {
    EXPECT_LE(summary.final_point.objective, stage->objective)
        << "stage " << stage->index << "\n"
        << summary.FullReport();
  }
  // The reported point is the returned one.
  EXPECT_NEAR(problem->Objective(), summary.final_point.objective, 1e-15);
  EXPECT_LE(std::max({summary.final_point.dynamics.max_violation,
                      summary.final_point.boundary.max_violation,
                      summary.final_point.limits.max_violation,
                      summary.final_point.complementarity.max_violation}),
            options.feasibility_tolerance);
}

}  // namespace
}  // namespace ceres_gait
