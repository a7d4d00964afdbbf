// The interior-point alternative to the shooting's augmented-Lagrangian
// outer loop (ShootingOptions::method "interior_point"): the built shooting
// problem, with its positive work in the exact epigraph form
// (ShootingWorkSlackRows: a slack p_l >= 0 per term of W's RK4 quadrature,
// the rows scale w_l - p_l <= 0, the cost sum_l p_l), read as an NLP
// (GaitNlp on its ceres::Problem and ConstraintSet: every condition a hard
// row, equality or inequality as its block's kind) and solved by one run of
// the primal-dual interior point (solvers/interior_point.h).
//
// No softplus is left in the problem, so there is no smoothing schedule:
// one solve, with mu_0 = 1e-4 (measured on hopper_hop, 8 intervals per
// phase, from its collocation: 576 iterations from IPOPT's mu_0 = 0.1,
// 996 from 1e-2, 52 from 1e-3, 48 from 1e-4, 33 from 1e-5; a barrier of
// mu_0 = 0.1 holds each of the hundreds of small work slacks near 0.1,
// a hundred times the whole work). Converged: the interior point converged
// (or reached its acceptable level) and the worst violation of the
// ConstraintSet is <= options.tolerance. options.stop_requested ends it at
// its next iteration, at the point it has reached.
//
// Internal to the shooting: not part of the public API.
#ifndef CERES_GAIT_SHOOTING_SHOOTING_INTERIOR_POINT_H_
#define CERES_GAIT_SHOOTING_SHOOTING_INTERIOR_POINT_H_

#include <string>

#include "ceres/problem.h"
#include "ceres_gait/shooting/multiple_shooting.h"
#include "ceres_gait/solvers/constraint_set.h"

namespace ceres_gait {
namespace internal {

// Whether the solve converged, and why not when it did not ("" when the
// interior point converged and only the violation decides).
struct InteriorPointShootingResult {
  bool converged = false;
  // Ended by options.stop_requested (InteriorPointTermination::kInterrupted).
  bool interrupted = false;
  std::string message;
};

// Solves `problem` from the current values of its parameter blocks and
// leaves the solution in them. Adds the interior point's iterations to
// solution->ceres_iterations and records its scaled KKT error in
// solution->stationarity.
InteriorPointShootingResult SolveShootingWithInteriorPoint(
    const ShootingOptions& options,
    ceres::Problem* problem,
    const ConstraintSet& constraints,
    ShootingSolution* solution);

}  // namespace internal
}  // namespace ceres_gait

#endif  // CERES_GAIT_SHOOTING_SHOOTING_INTERIOR_POINT_H_
