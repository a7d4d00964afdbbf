// Homotopy stage measures and progress (ceres_gait/homotopy/
// homotopy_stage_record.h).
#include "ceres_gait/homotopy/homotopy_stage_record.h"

#include <algorithm>
#include <cmath>
#include <iostream>

namespace ceres_gait {
namespace homotopy_internal {

constexpr double kObjectiveScale = 1e-6;
double RelativeChange(double previous, double current) {
  return std::abs(current - previous) /
         std::max(std::abs(previous), kObjectiveScale);
}

void Measure(const GaitProblem& problem, HomotopyStage* stage) {
  stage->objective = problem.Objective();
  const auto violations = problem.constraints().Violations();
  stage->dynamics = violations[static_cast<int>(ConstraintGroup::kDynamics)];
  stage->boundary = violations[static_cast<int>(ConstraintGroup::kBoundary)];
  stage->limits = violations[static_cast<int>(ConstraintGroup::kLimits)];
  stage->friction = violations[static_cast<int>(ConstraintGroup::kFriction)];
  stage->contact_residual =
      violations[static_cast<int>(ConstraintGroup::kContact)];
  stage->complementarity = problem.ComplementarityViolation();
}

void ReportProgress(const HomotopyOptions& options,
                    int num_knots,
                    const HomotopyStage& stage) {
  if (options.verbosity > 0) {
    std::cerr << stage.Report() << (stage.backed_off ? "  back-off" : "")
              << std::endl;
  }
  if (!options.progress) return;
  HomotopyProgress progress;
  progress.label = options.progress_label;
  progress.num_knots = num_knots;
  progress.stage = stage.index;
  progress.relaxation = stage.relaxation;
  progress.ceres_iterations = stage.ceres_iterations;
  progress.objective = stage.objective;
  progress.worst_violation = stage.WorstViolation();
  progress.time_in_seconds = stage.time_in_seconds;
  progress.backed_off = stage.backed_off;
  options.progress(progress);
}

}  // namespace homotopy_internal
}  // namespace ceres_gait
