// Forward dynamics of any model: the generalised acceleration
//
//   F(q, q', tau, lambda) = M(q)^-1 (f(q, q', tau) + J(q)^T lambda),
//
// computed with a Cholesky factorisation of the (symmetric positive definite)
// mass matrix. Templated on the scalar so that the discretised dynamics
// residuals can differentiate through it.
#ifndef CERES_GAIT_MODELS_FORWARD_DYNAMICS_H_
#define CERES_GAIT_MODELS_FORWARD_DYNAMICS_H_

#include <Eigen/Cholesky>

#include "ceres_gait/numerics/eigen_types.h"

namespace ceres_gait {

template <typename Model, typename T>
Vec<T, Model::kNumCoordinates> ForwardDynamics(
    const Model& model,
    const Vec<T, Model::kNumCoordinates>& q,
    const Vec<T, Model::kNumCoordinates>& qd,
    const Vec<T, Model::kNumInputs>& tau,
    const Vec<T, Model::kNumContactForces>& lambda) {
  const Vec<T, Model::kNumCoordinates> forces =
      model.GeneralizedForces(q, qd, tau) +
      model.ContactJacobian(q).transpose() * lambda;
  return model.MassMatrix(q).llt().solve(forces);
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_MODELS_FORWARD_DYNAMICS_H_
