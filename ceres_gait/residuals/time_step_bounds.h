// Bounds on a free time step, as two inequality constraints g(h) <= 0 for the
// augmented-Lagrangian wrapper (a Ceres bound on h doubled the cost of an
// iteration through the projected line search, docs/method.md section 4):
//
//   g[0] = (h_min - h) / h_scale,   g[1] = (h - h_max) / h_scale
//
// h_scale (e.g. the initial time step) makes the rows dimensionless.
//
// Parameter blocks: h [1]. Residuals: 2.
#ifndef CERES_GAIT_RESIDUALS_TIME_STEP_BOUNDS_H_
#define CERES_GAIT_RESIDUALS_TIME_STEP_BOUNDS_H_

#include "ceres/autodiff_cost_function.h"

namespace ceres_gait {

class TimeStepBounds {
 public:
  static constexpr int kNumResiduals = 2;

  TimeStepBounds(double h_min, double h_max, double h_scale)
      : h_min_(h_min), h_max_(h_max), h_scale_(h_scale) {}

  template <typename T>
  bool operator()(const T* h, T* residual) const {
    residual[0] = (T(h_min_) - h[0]) / T(h_scale_);
    residual[1] = (h[0] - T(h_max_)) / T(h_scale_);
    return true;
  }

  static ceres::CostFunction* Create(double h_min,
                                     double h_max,
                                     double h_scale) {
    return new ceres::AutoDiffCostFunction<TimeStepBounds, kNumResiduals, 1>(
        new TimeStepBounds(h_min, h_max, h_scale));
  }

 private:
  double h_min_;
  double h_max_;
  double h_scale_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_TIME_STEP_BOUNDS_H_
