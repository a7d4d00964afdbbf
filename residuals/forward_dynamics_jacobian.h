// The forward dynamics F = M(q)^-1 (f(q, q', tau) + J(q)^T lambda) of any
// model together with its Jacobian, for the dynamics cost functions.
//
// Differentiating through the Cholesky solve with one Jet over every input
// (53 directions for an interval of the biped) made Jacobian evaluation 80-90
// % of a Ceres iteration. Instead, with b = f + J^T lambda and M F = b, the
// implicit-function rule gives
//
//   dF/dq       = M^-1 d(b - M F)/dq        (F held at its value)
//   dF/dq'      = M^-1 df/dq'
//   dF/dtau     = M^-1 df/dtau
//   dF/dlambda  = M^-1 J^T
//
// so the model functions are differentiated by Jets of only n directions
// (over q) and n + nu directions (over q' and tau), and every solve uses the
// double-valued Cholesky factor of M. The model contract is that of
// models/forward_dynamics.h (MassMatrix, GeneralizedForces, ContactJacobian,
// templated on the scalar).
#ifndef CERES_GAIT_RESIDUALS_FORWARD_DYNAMICS_JACOBIAN_H_
#define CERES_GAIT_RESIDUALS_FORWARD_DYNAMICS_JACOBIAN_H_

#include <Eigen/Cholesky>

#include "ceres/jet.h"
#include "models/eigen_types.h"

namespace ceres_gait {

template <typename Model>
struct ForwardDynamicsJacobian {
  static constexpr int kN = Model::kNumCoordinates;
  static constexpr int kNu = Model::kNumInputs;
  static constexpr int kNc = Model::kNumContactForces;
  Vec<double, kN> acceleration;
  Mat<double, kN, kN> d_q;
  Mat<double, kN, kN> d_qd;
  Mat<double, kN, kNu> d_tau;
  Mat<double, kN, kNc> d_lambda;
};

// F at (q, q', tau, lambda) and, when `with_jacobian`, its Jacobian blocks.
template <typename Model>
void EvaluateForwardDynamics(
    const Model& model,
    const Vec<double, Model::kNumCoordinates>& q,
    const Vec<double, Model::kNumCoordinates>& qd,
    const Vec<double, Model::kNumInputs>& tau,
    const Vec<double, Model::kNumContactForces>& lambda,
    bool with_jacobian,
    ForwardDynamicsJacobian<Model>* out) {
  constexpr int kN = Model::kNumCoordinates;
  constexpr int kNu = Model::kNumInputs;
  constexpr int kNc = Model::kNumContactForces;
  const Mat<double, kNc, kN> contact_jacobian = model.ContactJacobian(q);
  const Vec<double, kN> forces = model.GeneralizedForces(q, qd, tau) +
                                 contact_jacobian.transpose() * lambda;
  const Eigen::LLT<Mat<double, kN, kN>> mass(model.MassMatrix(q));
  out->acceleration = mass.solve(forces);
  if (!with_jacobian) return;

  // Over q: d(f + J^T lambda - M F)/dq with F held.
  {
    using J = ceres::Jet<double, kN>;
    Vec<J, kN> q_jet;
    for (int i = 0; i < kN; ++i) q_jet[i] = J(q[i], i);
    const Vec<J, kN> residual =
        model.GeneralizedForces(q_jet,
                                Vec<J, kN>(qd.template cast<J>()),
                                Vec<J, kNu>(tau.template cast<J>())) +
        model.ContactJacobian(q_jet).transpose() *
            Vec<J, kNc>(lambda.template cast<J>()) -
        model.MassMatrix(q_jet) *
            Vec<J, kN>(out->acceleration.template cast<J>());
    Mat<double, kN, kN> d_residual;
    for (int r = 0; r < kN; ++r) d_residual.row(r) = residual[r].v.transpose();
    out->d_q = mass.solve(d_residual);
  }
  // Over q' and tau: df/d(q', tau).
  {
    using J = ceres::Jet<double, kN + kNu>;
    Vec<J, kN> qd_jet;
    Vec<J, kNu> tau_jet;
    for (int i = 0; i < kN; ++i) qd_jet[i] = J(qd[i], i);
    for (int i = 0; i < kNu; ++i) tau_jet[i] = J(tau[i], kN + i);
    const Vec<J, kN> f = model.GeneralizedForces(
        Vec<J, kN>(q.template cast<J>()), qd_jet, tau_jet);
    Mat<double, kN, kN + kNu> d_f;
    for (int r = 0; r < kN; ++r) d_f.row(r) = f[r].v.transpose();
    out->d_qd = mass.solve(d_f.template leftCols<kN>());
    out->d_tau = mass.solve(d_f.template rightCols<kNu>());
  }
  out->d_lambda = mass.solve(contact_jacobian.transpose());
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_FORWARD_DYNAMICS_JACOBIAN_H_
