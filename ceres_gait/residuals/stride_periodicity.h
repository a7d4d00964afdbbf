// Full-stride boundary of a gait at an average speed: at the last knot every
// state equals that of the first knot except x, which has advanced at the
// average speed v. No mirror is assumed, so that the legs may move in any
// pattern (the quadruped's gallops). As equality constraints c = 0:
//
//   r[0 : n-1]    = q_last[j]  - q_first[j],  j = 1 .. n-1          [l0, rad]
//   r[n-1 : 2n-1] = q'_last[j] - q'_first[j], j = 0 .. n-1          [velocity]
//   r[2n-1]       = x_last - x_first - v (N - 1) h                  [l0]
//
// with n = Model::kNumCoordinates, x = coordinate 0, N the number of knots and
// h the (uniform) time step, so that (N - 1) h = t_end - t_0.
//
// Parameter blocks, in order: q_first [n], q'_first [n], q_last [n],
// q'_last [n], h [1]. Residuals: 2n.
#ifndef CERES_GAIT_RESIDUALS_STRIDE_PERIODICITY_H_
#define CERES_GAIT_RESIDUALS_STRIDE_PERIODICITY_H_

#include "ceres/autodiff_cost_function.h"
#include "glog/logging.h"

namespace ceres_gait {

template <typename Model>
class StridePeriodicity {
 public:
  static constexpr int kN = Model::kNumCoordinates;

  // `speed` is the average forward speed v, `num_knots` is N >= 2.
  StridePeriodicity(double speed, int num_knots)
      : speed_(speed), num_knots_(num_knots) {
    CHECK_GE(num_knots, 2);
  }

  template <typename T>
  bool operator()(const T* q_first,
                  const T* qd_first,
                  const T* q_last,
                  const T* qd_last,
                  const T* h,
                  T* residual) const {
    for (int j = 1; j < kN; ++j) residual[j - 1] = q_last[j] - q_first[j];
    for (int j = 0; j < kN; ++j) {
      residual[kN - 1 + j] = qd_last[j] - qd_first[j];
    }
    residual[2 * kN - 1] =
        q_last[0] - q_first[0] - T(speed_ * (num_knots_ - 1)) * h[0];
    return true;
  }

  static ceres::CostFunction* Create(double speed, int num_knots) {
    return new ceres::
        AutoDiffCostFunction<StridePeriodicity, 2 * kN, kN, kN, kN, kN, 1>(
            new StridePeriodicity(speed, num_knots));
  }

 private:
  double speed_;
  int num_knots_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_STRIDE_PERIODICITY_H_
