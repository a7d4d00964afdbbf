// The interior point's homotopy on one grid (ceres_gait/homotopy/
// interior_point_grid.h).
#include "ceres_gait/homotopy/interior_point_grid.h"

#include <chrono>

#include "ceres_gait/homotopy/homotopy_stage_record.h"
#include "ceres_gait/homotopy/interior_point_homotopy.h"
#include "ceres_gait/numerics/seconds_since.h"

namespace ceres_gait {
namespace homotopy_internal {
namespace {

// HomotopyStage of an interior-point stage just solved (the problem holds
// its point).
HomotopyStage InteriorPointStage(int index,
                                 const InteriorPointHomotopyStage& solved,
                                 const GaitProblem& problem) {
  HomotopyStage stage;
  stage.index = index;
  stage.relaxation = solved.relaxation;
  stage.ceres_iterations = solved.iterations;
  stage.ceres_termination = ToString(solved.termination);
  stage.gradient_max_norm = solved.kkt_error;
  Measure(problem, &stage);
  stage.time_in_seconds = solved.time_s;
  return stage;
}

// The verdict of an interior-point grid from its summary.
void FinishInteriorPointGrid(const InteriorPointHomotopySummary& solved,
                             HomotopySummary* summary) {
  summary->usable = solved.usable;
  summary->failed_constraint = solved.failed_constraint;
  summary->total_ceres_iterations += solved.iterations;
  summary->total_jacobian_evaluations += solved.iterations;
  summary->residual_evaluation_time_in_seconds += solved.evaluation_time_s;
  summary->linear_solver_time_in_seconds += solved.factorization_time_s;
  summary->hessian_time_in_seconds += solved.hessian_time_s;
  summary->num_factorizations += solved.num_factorizations;
  const size_t count = summary->stages.size();
  if (count > 0) summary->final_point = summary->stages.back();
  if (count > 1) {
    summary->final_objective_change = RelativeChange(
        summary->stages[count - 2].objective, summary->final_point.objective);
  }
  if (solved.usable) {
    summary->termination = HomotopyTermination::kConverged;
    summary->message = "Converged: a KKT point at the final relaxation (" +
                       solved.message + ").";
  } else {
    summary->termination = solved.no_finite_point
                               ? HomotopyTermination::kFailure
                               : HomotopyTermination::kNotConverged;
    summary->message = "Not usable: " + solved.message;
  }
}

}  // namespace

bool SolveOnGridWithInteriorPoint(const HomotopyOptions& options,
                                  GaitProblem* problem,
                                  HomotopySummary* summary,
                                  std::string* reason) {
  const auto start = std::chrono::steady_clock::now();
  const int num_knots = problem->trajectory().num_knots();
  InteriorPointHomotopyOptions interior_point;
  interior_point.relaxation_per_barrier = options.relaxation_per_barrier;
  // IsValid() has accepted the name.
  ParseKktOrdering(options.kkt_ordering,
                   &interior_point.interior_point.kkt_ordering);
  interior_point.nlp.hessian_differences = options.hessian_differences;
  interior_point.nlp.own_block_hessians = options.dynamics_hessian == "own";
  interior_point.interior_point.stop_requested = options.stop_requested;
  // verbosity >= 2: the interior point's iteration log (as Ceres's for the
  // augmented Lagrangian), on stdout.
  interior_point.interior_point.verbose = options.verbosity >= 2;
  interior_point.on_stage = [&](const InteriorPointHomotopyStage& solved) {
    const HomotopyStage stage = InteriorPointStage(
        static_cast<int>(summary->stages.size()), solved, *problem);
    summary->stages.push_back(stage);
    ReportProgress(options, num_knots, stage);
    return !options.StopRequested();
  };
  InteriorPointHomotopySummary solved;
  SolveInteriorPointHomotopy(interior_point, options, problem, &solved);
  problem->HoldTimeStep(false);
  if (solved.nlp_unsupported) {
    *reason = solved.message;
    return false;
  }
  FinishInteriorPointGrid(solved, summary);
  summary->total_time_in_seconds = SecondsSince(start);
  return true;
}

}  // namespace homotopy_internal
}  // namespace ceres_gait
