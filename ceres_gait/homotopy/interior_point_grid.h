// The relaxation homotopy on one grid with the interior point
// (HomotopyOptions::method "interior_point"): SolveInteriorPointHomotopy
// (interior_point_homotopy.h) over the options' schedule from the problem's
// current point, each stage recorded and reported as a HomotopyStage, and
// the grid's verdict, effort and message in the HomotopySummary that
// SolveHomotopy's mesh continuation and restarts read
// (homotopy_solver.cc holds the augmented Lagrangian's stage loop beside it).
//
// Internal to the homotopy: not part of the public API.
#ifndef CERES_GAIT_HOMOTOPY_INTERIOR_POINT_GRID_H_
#define CERES_GAIT_HOMOTOPY_INTERIOR_POINT_GRID_H_

#include <string>

#include "ceres_gait/homotopy/homotopy_solver.h"

namespace ceres_gait {
namespace homotopy_internal {

// The homotopy on the problem's own grid, from its current point; the
// stages are appended to summary->stages. False (nothing solved, *reason
// set) when the NLP cannot take the problem (a loss on a constraint group,
// a manifold other than SubsetManifold): the caller falls back to the
// augmented Lagrangian.
bool SolveOnGridWithInteriorPoint(const HomotopyOptions& options,
                                  GaitProblem* problem,
                                  HomotopySummary* summary,
                                  std::string* reason);

}  // namespace homotopy_internal
}  // namespace ceres_gait

#endif  // CERES_GAIT_HOMOTOPY_INTERIOR_POINT_GRID_H_
