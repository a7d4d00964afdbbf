// Metrics computed from a solution with exact (non-smoothed) formulas, for
// reports and result.json.
#ifndef CERES_GAIT_CERES_GAIT_METRICS_H_
#define CERES_GAIT_CERES_GAIT_METRICS_H_

#include <vector>

#include "ceres_gait/trajectory.h"

namespace ceres_gait {

// Positive actuator work, charged per interval with the work the discrete
// motor does while its input is held:
//   W = sum_{k=0}^{N-2} sum_i max(tau_{i,k+1} (u_{i,k+1} - u_{i,k}), 0),
// where u_i is the motor coordinate motor_coordinates[i] of input i.
double PositiveWork(const Trajectory& trajectory,
                    const std::vector<int>& motor_coordinates);

}  // namespace ceres_gait

#endif  // CERES_GAIT_CERES_GAIT_METRICS_H_
