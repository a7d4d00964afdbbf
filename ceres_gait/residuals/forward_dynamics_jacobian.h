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
// (over q; their values give M, J and b, so nothing is evaluated twice) and
// n + nu directions (over q' and tau), and every solve uses the
// double-valued Cholesky factor of M. The model contract is that of
// ceres_gait/models/forward_dynamics.h (MassMatrix, GeneralizedForces,
// ContactJacobian, templated on the scalar).
#ifndef CERES_GAIT_RESIDUALS_FORWARD_DYNAMICS_JACOBIAN_H_
#define CERES_GAIT_RESIDUALS_FORWARD_DYNAMICS_JACOBIAN_H_

#include <Eigen/Cholesky>

#include "ceres/jet.h"
#include "ceres_gait/numerics/eigen_types.h"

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

// The pieces both the Jacobian of F and the gradient of y^T F are made of,
// before any solve with M: with b = f + J^T lambda,
//   d_residual = d(b - M F)/dq (F held at its value), d_f = df/d(q', tau).
template <typename Model>
struct ForwardDynamicsPartials {
  static constexpr int kN = Model::kNumCoordinates;
  static constexpr int kNu = Model::kNumInputs;
  static constexpr int kNc = Model::kNumContactForces;
  Eigen::LLT<Mat<double, kN, kN>> mass;
  Mat<double, kNc, kN> contact_jacobian;
  Vec<double, kN> acceleration;
  Mat<double, kN, kN> d_residual;
  Mat<double, kN, kN + kNu> d_f;
};

template <typename Model>
void EvaluateForwardDynamicsPartials(
    const Model& model,
    const Vec<double, Model::kNumCoordinates>& q,
    const Vec<double, Model::kNumCoordinates>& qd,
    const Vec<double, Model::kNumInputs>& tau,
    const Vec<double, Model::kNumContactForces>& lambda,
    ForwardDynamicsPartials<Model>* out) {
  constexpr int kN = Model::kNumCoordinates;
  constexpr int kNu = Model::kNumInputs;
  constexpr int kNc = Model::kNumContactForces;
  // Over q: M, J and b = f + J^T lambda as Jets, whose values serve for F as
  // well; then d(b - M F)/dq with F held.
  using JetQ = ceres::Jet<double, kN>;
  Vec<JetQ, kN> q_jet;
  for (int i = 0; i < kN; ++i) q_jet[i] = JetQ(q[i], i);
  const Mat<JetQ, kN, kN> mass_jet = model.MassMatrix(q_jet);
  const Mat<JetQ, kNc, kN> contact_jet = model.ContactJacobian(q_jet);
  const Vec<JetQ, kN> forces_jet =
      model.GeneralizedForces(q_jet,
                              Vec<JetQ, kN>(qd.template cast<JetQ>()),
                              Vec<JetQ, kNu>(tau.template cast<JetQ>())) +
      contact_jet.transpose() * Vec<JetQ, kNc>(lambda.template cast<JetQ>());
  Mat<double, kN, kN> mass_value;
  Vec<double, kN> forces;
  for (int r = 0; r < kN; ++r) {
    forces[r] = forces_jet[r].a;
    for (int c = 0; c < kN; ++c) mass_value(r, c) = mass_jet(r, c).a;
  }
  for (int r = 0; r < kNc; ++r) {
    for (int c = 0; c < kN; ++c) {
      out->contact_jacobian(r, c) = contact_jet(r, c).a;
    }
  }
  out->mass.compute(mass_value);
  out->acceleration = out->mass.solve(forces);
  for (int r = 0; r < kN; ++r) {
    Vec<double, kN> row = forces_jet[r].v;
    for (int c = 0; c < kN; ++c) {
      row -= mass_jet(r, c).v * out->acceleration[c];
    }
    out->d_residual.row(r) = row.transpose();
  }
  // Over q' and tau: df/d(q', tau).
  using J = ceres::Jet<double, kN + kNu>;
  Vec<J, kN> qd_jet;
  Vec<J, kNu> tau_jet;
  for (int i = 0; i < kN; ++i) qd_jet[i] = J(qd[i], i);
  for (int i = 0; i < kNu; ++i) tau_jet[i] = J(tau[i], kN + i);
  const Vec<J, kN> f = model.GeneralizedForces(
      Vec<J, kN>(q.template cast<J>()), qd_jet, tau_jet);
  for (int r = 0; r < kN; ++r) out->d_f.row(r) = f[r].v.transpose();
}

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
  if (!with_jacobian) {
    const Mat<double, kNc, kN> contact_jacobian = model.ContactJacobian(q);
    const Vec<double, kN> forces = model.GeneralizedForces(q, qd, tau) +
                                   contact_jacobian.transpose() * lambda;
    out->acceleration = model.MassMatrix(q).llt().solve(forces);
    return;
  }
  ForwardDynamicsPartials<Model> partials;
  EvaluateForwardDynamicsPartials(model, q, qd, tau, lambda, &partials);
  const Eigen::LLT<Mat<double, kN, kN>>& mass = partials.mass;
  out->acceleration = partials.acceleration;
  out->d_q = mass.solve(partials.d_residual);
  out->d_qd = mass.solve(partials.d_f.template leftCols<kN>());
  out->d_tau = mass.solve(partials.d_f.template rightCols<kNu>());
  out->d_lambda = mass.solve(partials.contact_jacobian.transpose());
}

// The gradient of y^T F over z = (q, q', tau, lambda), by the adjoint
// u = M^-1 y of the same rule (M is symmetric):
//   d(y^T F)/dq = d_residual^T u,  d(y^T F)/d(q', tau) = d_f^T u,
//   d(y^T F)/dlambda = J u.
template <typename Model>
Vec<double,
    2 * Model::kNumCoordinates + Model::kNumInputs + Model::kNumContactForces>
ForwardDynamicsWeightedGradient(
    const Model& model,
    const Vec<double, Model::kNumCoordinates>& q,
    const Vec<double, Model::kNumCoordinates>& qd,
    const Vec<double, Model::kNumInputs>& tau,
    const Vec<double, Model::kNumContactForces>& lambda,
    const Vec<double, Model::kNumCoordinates>& y) {
  constexpr int kN = Model::kNumCoordinates;
  constexpr int kNu = Model::kNumInputs;
  constexpr int kNc = Model::kNumContactForces;
  ForwardDynamicsPartials<Model> partials;
  EvaluateForwardDynamicsPartials(model, q, qd, tau, lambda, &partials);
  const Vec<double, kN> u = partials.mass.solve(y);
  Vec<double, 2 * kN + kNu + kNc> gradient;
  gradient.template head<kN>() = partials.d_residual.transpose() * u;
  gradient.template segment<kN + kNu>(kN) = partials.d_f.transpose() * u;
  gradient.template tail<kNc>() = partials.contact_jacobian * u;
  return gradient;
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_FORWARD_DYNAMICS_JACOBIAN_H_
