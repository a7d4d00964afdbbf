// The measures and the progress report of a homotopy stage, shared by the
// augmented-Lagrangian stage loop (homotopy_solver.cc) and the
// interior-point grid (interior_point_grid.h): a stage's objective and
// worst violations per constraint group, the report to
// HomotopyOptions::progress, and the relative change of the objective that
// the settled tests compare.
//
// Internal to the homotopy: not part of the public API.
#ifndef CERES_GAIT_HOMOTOPY_HOMOTOPY_STAGE_RECORD_H_
#define CERES_GAIT_HOMOTOPY_HOMOTOPY_STAGE_RECORD_H_

#include "ceres_gait/homotopy/homotopy_solver.h"

namespace ceres_gait {
namespace homotopy_internal {

// |current - previous| / max(|previous|, 1e-6): objectives below 1e-6 count
// as 1e-6 (a standing hopper has W ~ 1e-9, whose relative changes mean
// nothing).
double RelativeChange(double previous, double current);

// The objective, the worst violation of every constraint group and the
// complementarity of the problem's current point, into *stage.
void Measure(const GaitProblem& problem, HomotopyStage* stage);

// Tells HomotopyOptions::progress (and stderr, with verbosity > 0) about
// `stage`, solved on `num_knots`.
void ReportProgress(const HomotopyOptions& options,
                    int num_knots,
                    const HomotopyStage& stage);

}  // namespace homotopy_internal
}  // namespace ceres_gait

#endif  // CERES_GAIT_HOMOTOPY_HOMOTOPY_STAGE_RECORD_H_
