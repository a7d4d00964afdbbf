// SolveShootingWithInteriorPoint (ceres_gait/shooting/
// shooting_interior_point.h): one interior-point solve of a shooting problem.
#include "ceres_gait/shooting/shooting_interior_point.h"

#include <cstdio>
#include <string>

#include "ceres_gait/shooting/shooting_outer_loop.h"
#include "ceres_gait/solvers/interior_point.h"
#include "ceres_gait/transcription/gait_nlp.h"

namespace ceres_gait {
namespace internal {

InteriorPointShootingResult SolveShootingWithInteriorPoint(
    const ShootingOptions& options,
    ceres::Problem* problem,
    const ConstraintSet& constraints,
    ShootingSolution* solution) {
  InteriorPointShootingResult result;
  GaitNlpOptions nlp_options;
  // The work is exact (slack rows); the cost blocks are the slack sums.
  nlp_options.cost_formulation = "smoothed";
  nlp_options.num_threads = options.num_threads;
  GaitNlp nlp(nlp_options, problem, &constraints);
  std::string error;
  if (!nlp.Build(&error)) {
    result.message = "cannot build the shooting NLP: " + error;
    return result;
  }
  InteriorPointOptions interior_point;
  interior_point.mu_init = 1e-4;  // the header's measurement
  interior_point.max_iterations = options.max_iterations_per_solve;
  interior_point.verbose = options.verbosity >= 2;
  interior_point.stop_requested = options.stop_requested;
  PrimalDualPoint point;
  InteriorPointSummary summary;
  SolveInteriorPoint(interior_point, &nlp, nullptr, &point, &summary);
  solution->ceres_iterations += summary.iterations;
  solution->stationarity = summary.kkt_error;
  if (options.verbosity >= 1) {
    std::fprintf(stderr, "%s\n", summary.BriefReport().c_str());
  }
  if (point.x.empty()) {
    result.message = "no finite point: " + summary.message;
    return result;
  }
  std::string where;
  const double violation = WorstViolation(constraints, &where);
  result.converged =
      summary.IsSolutionUsable() && violation <= options.tolerance;
  result.interrupted =
      summary.termination == InteriorPointTermination::kInterrupted;
  if (result.interrupted) {
    result.message = "interrupted after " + std::to_string(summary.iterations) +
                     " iterations, at KKT error " +
                     std::to_string(summary.kkt_error);
  } else if (!summary.IsSolutionUsable()) {
    result.message = std::string("the interior point ended ") +
                     ToString(summary.termination) + " at KKT error " +
                     std::to_string(summary.kkt_error);
  }
  return result;
}

}  // namespace internal
}  // namespace ceres_gait
