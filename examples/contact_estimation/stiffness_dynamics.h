// The hopper's discretised dynamics with the leg stiffness k_l as a Ceres
// parameter block, for identifying k_l jointly with the state.
//
// The library's dynamics residuals take a model with fixed parameters. Here
// the model is a small adapter, HopperWithStiffness<S>, a user model type in
// the sense of docs/embedding.md, "User models" whose stiffness has the scalar
// type S of the evaluation (a ceres::Jet under autodiff): it forwards
// everything to ceres_gait/models/hopper1d.h and replaces the spring force
//
//   F = k_l (l0 + u_l - l) + b_l (u_l' - l'),   b_l = 2 zeta_l sqrt(k_l m3)
//
// by the same formula at the given k_l (zeta_l, the damping ratio, is held).
// StiffnessDynamics evaluates the library's own BackwardEulerDynamics or
// PartialTrapezoidalDynamics functor on that adapter, so the motion model is
// exactly the one the gait optimiser uses.
//
// Parameter blocks, in order: q_k [3], q'_k [3], q_{k+1} [3], q'_{k+1} [3],
// tau_{k+1} [1], lambda_{k+1} [1], h [1], k_l [1]. Residuals: 6, as those of
// ceres_gait/residuals/backward_euler_dynamics.h.
#ifndef CERES_GAIT_EXAMPLES_CONTACT_ESTIMATION_STIFFNESS_DYNAMICS_H_
#define CERES_GAIT_EXAMPLES_CONTACT_ESTIMATION_STIFFNESS_DYNAMICS_H_

#include <array>
#include <cmath>

#include "ceres/autodiff_cost_function.h"
#include "ceres_gait/ceres_gait.h"

namespace contact_estimation {

using ceres_gait::Hopper1D;
using ceres_gait::Mat;
using ceres_gait::Vec;

template <typename S>
class HopperWithStiffness {
 public:
  static constexpr int kNumCoordinates = Hopper1D::kNumCoordinates;
  static constexpr int kNumInputs = Hopper1D::kNumInputs;
  static constexpr int kNumContacts = Hopper1D::kNumContacts;
  static constexpr int kNumContactForces = Hopper1D::kNumContactForces;

  HopperWithStiffness(const Hopper1D& base, const S& stiffness)
      : base_(base), stiffness_(stiffness) {}

  Mat<S, 3, 3> MassMatrix(const Vec<S, 3>& q) const {
    return base_.MassMatrix(q);
  }
  Mat<S, 1, 3> ContactJacobian(const Vec<S, 3>& q) const {
    return base_.ContactJacobian(q);
  }
  Vec<S, 1> ContactGaps(const Vec<S, 3>& q) const {
    return base_.ContactGaps(q);
  }
  // Hopper1D's forces with the spring force taken at k_l = stiffness.
  Vec<S, 3> GeneralizedForces(const Vec<S, 3>& q,
                              const Vec<S, 3>& qd,
                              const Vec<S, 1>& tau) const {
    using std::sqrt;
    const ceres_gait::Hopper1DParameters& p = base_.parameters();
    const S damping = S(2.0 * p.zeta_l) * sqrt(stiffness_ * S(p.m3));
    const S spring =
        stiffness_ * (S(p.l0) + q[2] - q[1]) + damping * (qd[2] - qd[1]);
    return Vec<S, 3>(
        S(-(p.m_mb + p.m3) * p.g), S(p.m3 * p.g) + spring, tau[0] - spring);
  }

 private:
  Hopper1D base_;
  S stiffness_;
};

class StiffnessDynamics {
 public:
  StiffnessDynamics(const Hopper1D& model,
                    ceres_gait::Scheme scheme,
                    const std::array<bool, 3>& continuous)
      : model_(model), scheme_(scheme), continuous_(continuous) {}

  template <typename T>
  bool operator()(const T* q0,
                  const T* qd0,
                  const T* q1,
                  const T* qd1,
                  const T* tau1,
                  const T* lambda1,
                  const T* h,
                  const T* stiffness,
                  T* residual) const {
    const HopperWithStiffness<T> model(model_, stiffness[0]);
    if (scheme_ == ceres_gait::Scheme::kBackwardEuler) {
      return ceres_gait::BackwardEulerDynamics<HopperWithStiffness<T>>(model)(
          q0, qd0, q1, qd1, tau1, lambda1, h, residual);
    }
    return ceres_gait::PartialTrapezoidalDynamics<HopperWithStiffness<T>>(
        model, continuous_)(q0, qd0, q1, qd1, tau1, lambda1, h, residual);
  }

  static ceres::CostFunction* Create(const Hopper1D& model,
                                     ceres_gait::Scheme scheme,
                                     const std::array<bool, 3>& continuous) {
    return new ceres::
        AutoDiffCostFunction<StiffnessDynamics, 6, 3, 3, 3, 3, 1, 1, 1, 1>(
            new StiffnessDynamics(model, scheme, continuous));
  }

 private:
  Hopper1D model_;
  ceres_gait::Scheme scheme_;
  std::array<bool, 3> continuous_;
};

}  // namespace contact_estimation

#endif  // CERES_GAIT_EXAMPLES_CONTACT_ESTIMATION_STIFFNESS_DYNAMICS_H_
