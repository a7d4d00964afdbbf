// Backward-Euler dynamics defect of one interval (the paper's eq. 7).
//
// With n = Model::kNumCoordinates, F = M^-1 (f + J^T lambda) (see
// ceres_gait/models/forward_dynamics.h), and tau_{k+1}, lambda_{k+1} held
// constant over (t_k, t_{k+1}]:
//
//   r[0:n]  = (q_{k+1} - q_k) / h - q'_{k+1}                     [velocity]
//   r[n:2n] = (q'_{k+1} - q'_k) / h
//             - F(q_{k+1}, q'_{k+1}, tau_{k+1}, lambda_{k+1})    [acceleration]
//
// The impulse-form equations are divided by h so that the residual does not
// shrink with the step: a free h would otherwise collapse to its lower bound.
//
// Parameter blocks, in order:
//   q_k [n], q'_k [n], q_{k+1} [n], q'_{k+1} [n], tau_{k+1} [kNumInputs],
//   lambda_{k+1} [kNumContactForces], h [1].
#ifndef CERES_GAIT_RESIDUALS_BACKWARD_EULER_DYNAMICS_H_
#define CERES_GAIT_RESIDUALS_BACKWARD_EULER_DYNAMICS_H_

#include <array>

#include "ceres/autodiff_cost_function.h"
#include "ceres_gait/models/forward_dynamics.h"
#include "ceres_gait/numerics/eigen_types.h"
#include "ceres_gait/residuals/dynamics_cost_function.h"

namespace ceres_gait {

template <typename Model>
class BackwardEulerDynamics {
 public:
  static constexpr int kN = Model::kNumCoordinates;
  static constexpr int kNumResiduals = 2 * kN;

  explicit BackwardEulerDynamics(const Model& model) : model_(model) {}

  template <typename T>
  bool operator()(const T* q0_ptr,
                  const T* qd0_ptr,
                  const T* q1_ptr,
                  const T* qd1_ptr,
                  const T* tau1_ptr,
                  const T* lambda1_ptr,
                  const T* h_ptr,
                  T* residual_ptr) const {
    const ConstVecMap<T, kN> q0(q0_ptr), qd0(qd0_ptr), q1(q1_ptr), qd1(qd1_ptr);
    const Vec<T, Model::kNumInputs> tau1 =
        ConstVecMap<T, Model::kNumInputs>(tau1_ptr);
    const Vec<T, Model::kNumContactForces> lambda1 =
        ConstVecMap<T, Model::kNumContactForces>(lambda1_ptr);
    const T& h = *h_ptr;
    VecMap<T, kNumResiduals> residual(residual_ptr);
    residual.template head<kN>() = (q1 - q0) / h - qd1;
    residual.template tail<kN>() =
        (qd1 - qd0) / h -
        ForwardDynamics<Model, T>(model_, q1, qd1, tau1, lambda1);
    return true;
  }

  // The cost function the transcription uses: these formulas with exact
  // Jacobians assembled from the model's
  // (ceres_gait/residuals/dynamics_cost_function.h).
  static ceres::CostFunction* Create(const Model& model) {
    return new DynamicsCostFunction<Model>(model, std::array<bool, kN>{}, 0.0);
  }

  // The same residual differentiated by one Jet over every block (slower; a
  // reference for tests).
  static ceres::CostFunction* CreateAutoDiff(const Model& model) {
    return new ceres::AutoDiffCostFunction<BackwardEulerDynamics,
                                           kNumResiduals,
                                           kN,
                                           kN,
                                           kN,
                                           kN,
                                           Model::kNumInputs,
                                           Model::kNumContactForces,
                                           1>(new BackwardEulerDynamics(model));
  }

 private:
  Model model_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_BACKWARD_EULER_DYNAMICS_H_
