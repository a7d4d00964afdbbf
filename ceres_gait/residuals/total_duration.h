// TotalDuration: the total duration of a multiple-shooting motion as the sum
// of its phases' (notation: ceres_gait/residuals/shooting_interval_spec.h),
//
//   r = D - sum_p T_p = 0   [time].
//
// Parameter blocks: D [1], T_0 [1], ..., T_P-1 [1]. Residuals: 1.
#ifndef CERES_GAIT_RESIDUALS_TOTAL_DURATION_H_
#define CERES_GAIT_RESIDUALS_TOTAL_DURATION_H_

#include "ceres/cost_function.h"

namespace ceres_gait {

// TotalDuration: r = D - sum_p T_p. Blocks: D [1], T_0 [1], ..., T_P-1 [1].
class TotalDuration final : public ceres::CostFunction {
 public:
  explicit TotalDuration(int num_phases) {
    set_num_residuals(1);
    for (int p = 0; p <= num_phases; ++p) {
      mutable_parameter_block_sizes()->push_back(1);
    }
  }
  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    const int blocks = static_cast<int>(parameter_block_sizes().size());
    residuals[0] = parameters[0][0];
    for (int p = 1; p < blocks; ++p) residuals[0] -= parameters[p][0];
    if (jacobians != nullptr) {
      for (int p = 0; p < blocks; ++p) {
        if (jacobians[p] != nullptr) jacobians[p][0] = p == 0 ? 1.0 : -1.0;
      }
    }
    return true;
  }
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_TOTAL_DURATION_H_
