// The Hessian of y^T F(q, q', tau, lambda), F = M(q)^-1 (f(q, q', tau) +
// J(q)^T lambda) the forward dynamics of any model, for the dynamics cost
// functions' own Hessian (ceres_gait/residuals/dynamics_cost_function.h).
//
// Over z = (q, q', tau, lambda), by differences of the adjoint gradient
// g = ForwardDynamicsWeightedGradient (forward_dynamics_jacobian.h) along
// the arguments D marked `differenced`; F must be jointly affine in the
// others (the block of H between two of them is zero): the NLP marks the
// variables outside each block's jointly affine set (GaitNlp,
// transcription/gait_nlp.h; on the biped F is affine in lambda, in the
// inputs and in the coordinates that enter the springs alone). With
// d_j = differences.StepAt(z_j):
//
//   C[:, j] = (g(z + d_j e_j) - g(z)) / d_j              (forward), or
//           = (g(z + d_j e_j) - g(z - d_j e_j)) / 2 d_j  (central), j in D;
//   H_ab    = (C_ab + C_ba) / 2        for a, b in D,
//   H_ab    = H_ba = C_ab              for a outside D, b in D,
//   H_ab    = 0                        for a, b outside D.
//
// |D| + 1 gradient evaluations (forward) or 2 |D| (central), each one Jet
// evaluation of the model over n and one over n + nu directions.
#ifndef CERES_GAIT_RESIDUALS_FORWARD_DYNAMICS_HESSIAN_H_
#define CERES_GAIT_RESIDUALS_FORWARD_DYNAMICS_HESSIAN_H_

#include <array>

#include "ceres_gait/numerics/eigen_types.h"
#include "ceres_gait/residuals/forward_dynamics_jacobian.h"
#include "ceres_gait/residuals/weighted_residual_hessian.h"

namespace ceres_gait {

template <typename Model>
constexpr int ForwardDynamicsArguments() {
  return 2 * Model::kNumCoordinates + Model::kNumInputs +
         Model::kNumContactForces;
}

// H over z = (q, q', tau, lambda) (the formulas above).
template <typename Model>
Mat<double,
    ForwardDynamicsArguments<Model>(),
    ForwardDynamicsArguments<Model>()>
ForwardDynamicsWeightedHessian(
    const Model& model,
    const Vec<double, ForwardDynamicsArguments<Model>()>& z,
    const Vec<double, Model::kNumCoordinates>& y,
    const std::array<bool, ForwardDynamicsArguments<Model>()>& differenced,
    const HessianDifferences& differences) {
  constexpr int kN = Model::kNumCoordinates;
  constexpr int kNu = Model::kNumInputs;
  constexpr int kNc = Model::kNumContactForces;
  constexpr int kZ = ForwardDynamicsArguments<Model>();
  using Gradient = Vec<double, kZ>;
  Vec<double, kZ> moved = z;
  const auto gradient = [&]() {
    return ForwardDynamicsWeightedGradient(
        model,
        Vec<double, kN>(moved.template head<kN>()),
        Vec<double, kN>(moved.template segment<kN>(kN)),
        Vec<double, kNu>(moved.template segment<kNu>(2 * kN)),
        Vec<double, kNc>(moved.template tail<kNc>()),
        y);
  };
  Gradient center = Gradient::Zero();
  if (differences.forward) center = gradient();
  Mat<double, kZ, kZ> columns = Mat<double, kZ, kZ>::Zero();
  for (int j = 0; j < kZ; ++j) {
    if (!differenced[j]) continue;
    const double saved = moved[j];
    const double step = differences.StepAt(saved);
    moved[j] = saved + step;
    const Gradient plus = gradient();
    if (differences.forward) {
      columns.col(j) = (plus - center) / step;
    } else {
      moved[j] = saved - step;
      columns.col(j) = (plus - gradient()) / (2.0 * step);
    }
    moved[j] = saved;
  }
  Mat<double, kZ, kZ> hessian;
  for (int b = 0; b < kZ; ++b) {
    for (int a = 0; a < kZ; ++a) {
      if (differenced[a] && differenced[b]) {
        hessian(a, b) = 0.5 * (columns(a, b) + columns(b, a));
      } else if (differenced[b]) {
        hessian(a, b) = columns(a, b);
      } else if (differenced[a]) {
        hessian(a, b) = columns(b, a);
      } else {
        hessian(a, b) = 0.0;
      }
    }
  }
  return hessian;
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_FORWARD_DYNAMICS_HESSIAN_H_
