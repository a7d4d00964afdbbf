// Metrics computed from a solution with exact (non-smoothed) formulas, for
// reports and result.json.
#ifndef CERES_GAIT_TRANSCRIPTION_METRICS_H_
#define CERES_GAIT_TRANSCRIPTION_METRICS_H_

#include <string>
#include <vector>

#include "ceres_gait/transcription/trajectory.h"

namespace ceres_gait {

// How the positive work of one interval is charged (the cost residuals use
// the same rule, smoothed).
enum class WorkQuadrature {
  // max(tau_{k+1} (u_{k+1} - u_k), 0): the work of the discrete motor under
  // backward Euler (eq. 14); ceres_gait/residuals/positive_work_cost.h.
  kDisplacement,
  // h/2 (max(tau_{k+1} u'_k, 0) + max(tau_{k+1} u'_{k+1}, 0)): the
  // trapezoidal rule on the positive power, for the partial trapezoidal
  // scheme; ceres_gait/residuals/trapezoidal_positive_work_cost.h says why.
  kTrapezoidalPower,
};
const char* ToString(WorkQuadrature quadrature);
bool WorkQuadratureFromString(const std::string& name,
                              WorkQuadrature* quadrature);

// Positive actuator work W = sum over intervals k -> k+1 and inputs i, with
// the max(., 0) of `quadrature`; u_i is the motor coordinate
// motor_coordinates[i] of input i.
double PositiveWork(const Trajectory& trajectory,
                    const std::vector<int>& motor_coordinates,
                    WorkQuadrature quadrature);

// The same sum with max(., 0) replaced by the cost residuals' softplus_delta
// (ceres_gait/numerics/smooth_functions.h): what the optimiser minimised. The
// difference to PositiveWork is the smoothing bias, at most 2 (N - 1) nu delta
// log 2.
double SmoothedPositiveWork(const Trajectory& trajectory,
                            const std::vector<int>& motor_coordinates,
                            WorkQuadrature quadrature,
                            double delta);

}  // namespace ceres_gait

#endif  // CERES_GAIT_TRANSCRIPTION_METRICS_H_
