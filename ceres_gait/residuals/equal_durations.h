// EqualDurations: two phases of a multiple-shooting motion last as long
// (ShootingOptions::time_gauge: the start held in the middle of the phase
// that joins across the boundary; notation:
// ceres_gait/residuals/shooting_interval_spec.h),
//
//   r = T_a - T_b = 0   [time].
//
// Parameter blocks: T_a [1], T_b [1]. Residuals: 1.
#ifndef CERES_GAIT_RESIDUALS_EQUAL_DURATIONS_H_
#define CERES_GAIT_RESIDUALS_EQUAL_DURATIONS_H_

#include "ceres/sized_cost_function.h"

namespace ceres_gait {

// EqualDurations: r = T_a - T_b. Blocks: T_a [1], T_b [1].
class EqualDurations final : public ceres::SizedCostFunction<1, 1, 1> {
 public:
  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    residuals[0] = parameters[0][0] - parameters[1][0];
    if (jacobians != nullptr) {
      if (jacobians[0] != nullptr) jacobians[0][0] = 1.0;
      if (jacobians[1] != nullptr) jacobians[1][0] = -1.0;
    }
    return true;
  }
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_EQUAL_DURATIONS_H_
