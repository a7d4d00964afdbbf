// Half-stride boundary of a gait (docs/method.md section 3.5): at the last knot
// every state except x equals the left/right mirror of the first knot, the
// body has advanced at the average speed v, and the stride ends with equal
// hip angles. As equality constraints c = 0:
//
//   r[0 : n-1]    = q_last[j]  - Mirror(q_first)[j],  j = 1 .. n-1  [l0, rad]
//   r[n-1 : 2n-1] = q'_last[j] - Mirror(q'_first)[j], j = 0 .. n-1  [velocity]
//   r[2n-1]       = x_last - x_first - v (N - 1) h                 [l0]
//   r[2n]         = q_last[left_angle] - q_last[right_angle]       [rad]
//
// with n = Model::kNumCoordinates, x = coordinate 0, Model::Mirror swapping
// the legs (it applies equally to q and q'), N the number of knots and h the
// (uniform) time step, so that (N - 1) h = t_end - t_0. The last row
// (alpha_L(t_end) = alpha_R(t_end) for the biped: indices 3 and 5) is omitted
// when left_angle or right_angle is -1.
//
// Parameter blocks, in order: q_first [n], q'_first [n], q_last [n],
// q'_last [n], h [1]. Residuals: 2n, plus 1 with the angle row
// (ceres::DYNAMIC).
#ifndef CERES_GAIT_RESIDUALS_MIRRORED_PERIODICITY_H_
#define CERES_GAIT_RESIDUALS_MIRRORED_PERIODICITY_H_

#include "ceres/autodiff_cost_function.h"
#include "ceres_gait/numerics/eigen_types.h"
#include "glog/logging.h"

namespace ceres_gait {

template <typename Model>
class MirroredPeriodicity {
 public:
  static constexpr int kN = Model::kNumCoordinates;

  // `speed` is the average forward speed v, `num_knots` is N >= 2; the angle
  // indices select the two hip angles that must be equal at the end (-1
  // omits that row).
  MirroredPeriodicity(double speed,
                      int num_knots,
                      int left_angle,
                      int right_angle)
      : speed_(speed),
        num_knots_(num_knots),
        left_angle_(left_angle),
        right_angle_(right_angle) {
    CHECK_GE(num_knots, 2);
    if (HasAngleRow()) {
      CHECK(left_angle < kN && right_angle < kN && left_angle != right_angle);
    }
  }

  bool HasAngleRow() const { return left_angle_ >= 0 && right_angle_ >= 0; }
  int num_residuals() const { return 2 * kN + (HasAngleRow() ? 1 : 0); }

  template <typename T>
  bool operator()(const T* q_first,
                  const T* qd_first,
                  const T* q_last,
                  const T* qd_last,
                  const T* h,
                  T* residual) const {
    const Vec<T, kN> q_mirror =
        Model::Mirror(Vec<T, kN>(ConstVecMap<T, kN>(q_first)));
    const Vec<T, kN> qd_mirror =
        Model::Mirror(Vec<T, kN>(ConstVecMap<T, kN>(qd_first)));
    for (int j = 1; j < kN; ++j) {
      residual[j - 1] = q_last[j] - q_mirror[j];
    }
    for (int j = 0; j < kN; ++j) {
      residual[kN - 1 + j] = qd_last[j] - qd_mirror[j];
    }
    residual[2 * kN - 1] =
        q_last[0] - q_first[0] - T(speed_ * (num_knots_ - 1)) * h[0];
    if (HasAngleRow()) {
      residual[2 * kN] = q_last[left_angle_] - q_last[right_angle_];
    }
    return true;
  }

  static ceres::CostFunction* Create(double speed,
                                     int num_knots,
                                     int left_angle,
                                     int right_angle) {
    auto* functor =
        new MirroredPeriodicity(speed, num_knots, left_angle, right_angle);
    const int num_residuals = functor->num_residuals();
    return new ceres::AutoDiffCostFunction<MirroredPeriodicity,
                                           ceres::DYNAMIC,
                                           kN,
                                           kN,
                                           kN,
                                           kN,
                                           1>(functor, num_residuals);
  }

 private:
  double speed_;
  int num_knots_;
  int left_angle_;
  int right_angle_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_MIRRORED_PERIODICITY_H_
