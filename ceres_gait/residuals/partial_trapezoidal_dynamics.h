// Partial-trapezoidal dynamics defect of one interval (the paper's eqs. 8 and
// 11, with the input held over the interval).
//
// The coordinates split into the velocity-continuous ones q-bar (detected by
// ceres_gait/models/continuous_coordinates.h) and the others q-hat. With n =
// Model::kNumCoordinates and F = M^-1 (f + J^T lambda):
//
//   r_i     = (q_{k+1,i} - q_{k,i}) / h - (q'_{k+1,i} + q'_{k,i}) / 2
//             for i in q-bar (trapezoidal position)              [velocity]
//   r_i     = (q_{k+1,i} - q_{k,i}) / h - q'_{k+1,i}
//             for i in q-hat (backward-Euler position)           [velocity]
//   r[n:2n] = (q'_{k+1} - q'_k) / h
//             - 1/2 (F(q_{k+1}, q'_{k+1}, tau_{k+1}, lambda_{k+1})
//                    + F(q_k, q'_k, tau_{k+1}, lambda_{k+1}))   [acceleration]
//
// lambda_{k+1} enters both halves (a piecewise-linear force would oscillate
// and violate lambda >= 0), and so does tau_{k+1}: with tau_k in the first
// half an alternating torque lies in the null space of these equations, which
// a positive-work cost then exploits.
//
// Parameter blocks, in order:
//   q_k [n], q'_k [n], q_{k+1} [n], q'_{k+1} [n], tau_{k+1} [kNumInputs],
//   lambda_{k+1} [kNumContactForces], h [1].
#ifndef CERES_GAIT_RESIDUALS_PARTIAL_TRAPEZOIDAL_DYNAMICS_H_
#define CERES_GAIT_RESIDUALS_PARTIAL_TRAPEZOIDAL_DYNAMICS_H_

#include <array>

#include "ceres/autodiff_cost_function.h"
#include "ceres_gait/models/forward_dynamics.h"
#include "ceres_gait/numerics/eigen_types.h"
#include "ceres_gait/residuals/dynamics_cost_function.h"

namespace ceres_gait {

template <typename Model>
class PartialTrapezoidalDynamics {
 public:
  static constexpr int kN = Model::kNumCoordinates;
  static constexpr int kNumResiduals = 2 * kN;

  // continuous[i] is true for the coordinates of q-bar.
  PartialTrapezoidalDynamics(const Model& model,
                             const std::array<bool, kN>& continuous)
      : model_(model), continuous_(continuous) {}

  template <typename T>
  bool operator()(const T* q0_ptr,
                  const T* qd0_ptr,
                  const T* q1_ptr,
                  const T* qd1_ptr,
                  const T* tau1_ptr,
                  const T* lambda1_ptr,
                  const T* h_ptr,
                  T* residual_ptr) const {
    const Vec<T, kN> q0 = ConstVecMap<T, kN>(q0_ptr);
    const Vec<T, kN> qd0 = ConstVecMap<T, kN>(qd0_ptr);
    const Vec<T, kN> q1 = ConstVecMap<T, kN>(q1_ptr);
    const Vec<T, kN> qd1 = ConstVecMap<T, kN>(qd1_ptr);
    const Vec<T, Model::kNumInputs> tau1 =
        ConstVecMap<T, Model::kNumInputs>(tau1_ptr);
    const Vec<T, Model::kNumContactForces> lambda1 =
        ConstVecMap<T, Model::kNumContactForces>(lambda1_ptr);
    const T& h = *h_ptr;
    for (int i = 0; i < kN; ++i) {
      const T velocity = continuous_[i] ? T(0.5) * (qd1[i] + qd0[i]) : qd1[i];
      residual_ptr[i] = (q1[i] - q0[i]) / h - velocity;
    }
    const Vec<T, kN> acceleration1 =
        ForwardDynamics<Model, T>(model_, q1, qd1, tau1, lambda1);
    const Vec<T, kN> acceleration0 =
        ForwardDynamics<Model, T>(model_, q0, qd0, tau1, lambda1);
    VecMap<T, kN>(residual_ptr + kN) =
        (qd1 - qd0) / h - T(0.5) * (acceleration1 + acceleration0);
    return true;
  }

  // The cost function the transcription uses: these formulas with exact
  // Jacobians assembled from the model's
  // (ceres_gait/residuals/dynamics_cost_function.h).
  static ceres::CostFunction* Create(const Model& model,
                                     const std::array<bool, kN>& continuous) {
    return new DynamicsCostFunction<Model>(model, continuous, 0.5);
  }

  // The same residual differentiated by one Jet over every block (slower; a
  // reference for tests).
  static ceres::CostFunction* CreateAutoDiff(
      const Model& model, const std::array<bool, kN>& continuous) {
    return new ceres::AutoDiffCostFunction<PartialTrapezoidalDynamics,
                                           kNumResiduals,
                                           kN,
                                           kN,
                                           kN,
                                           kN,
                                           Model::kNumInputs,
                                           Model::kNumContactForces,
                                           1>(
        new PartialTrapezoidalDynamics(model, continuous));
  }

 private:
  Model model_;
  std::array<bool, kN> continuous_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_PARTIAL_TRAPEZOIDAL_DYNAMICS_H_
