// Periodicity of the state between the first and the last knot (docs/method.md
// section 3.5):
//
//   r[0:n]  = q_last  - q_first     [length]
//   r[n:2n] = q'_last - q'_first    [velocity]
//
// for all n = Model::kNumCoordinates coordinates: the motion repeats with the
// period t_N - t_1.
//
// Parameter blocks, in order: q_first [n], q'_first [n], q_last [n],
// q'_last [n]. Residuals: 2n.
#ifndef CERES_GAIT_RESIDUALS_PERIODIC_STATE_H_
#define CERES_GAIT_RESIDUALS_PERIODIC_STATE_H_

#include "ceres/autodiff_cost_function.h"

namespace ceres_gait {

template <typename Model>
class PeriodicState {
 public:
  static constexpr int kN = Model::kNumCoordinates;
  static constexpr int kNumResiduals = 2 * kN;

  template <typename T>
  bool operator()(const T* q_first,
                  const T* qd_first,
                  const T* q_last,
                  const T* qd_last,
                  T* residual) const {
    for (int i = 0; i < kN; ++i) {
      residual[i] = q_last[i] - q_first[i];
      residual[kN + i] = qd_last[i] - qd_first[i];
    }
    return true;
  }

  static ceres::CostFunction* Create() {
    return new ceres::
        AutoDiffCostFunction<PeriodicState, kNumResiduals, kN, kN, kN, kN>(
            new PeriodicState);
  }
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_PERIODIC_STATE_H_
