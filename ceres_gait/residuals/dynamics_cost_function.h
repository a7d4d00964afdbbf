// The dynamics defect of one interval as a ceres::CostFunction with exact
// Jacobians assembled from ForwardDynamicsJacobian, for both schemes:
//
//   r[0:n]  = (q_{k+1} - q_k) / h - v,  v_i = (q'_{k+1,i} + q'_{k,i}) / 2 for
//             the trapezoidal coordinates, q'_{k+1,i} for the others
//                                                                [velocity]
//   r[n:2n] = (q'_{k+1} - q'_k) / h
//             - (w1 F(q_{k+1}, q'_{k+1}, tau_{k+1}, lambda_{k+1})
//                + w0 F(q_k, q'_k, tau_{k+1}, lambda_{k+1}))     [acceleration]
//
// Backward Euler (BackwardEulerDynamics, eq. 7): no trapezoidal coordinate,
// (w1, w0) = (1, 0). Partial trapezoid (PartialTrapezoidalDynamics, eqs. 8
// and 11): the continuous coordinates q-bar are trapezoidal, (w1, w0) =
// (1/2, 1/2). The templated functors in backward_euler_dynamics.h and
// partial_trapezoidal_dynamics.h hold the same formulas for automatic
// differentiation (and the tests compare the two); their Create() returns
// this class, whose Jacobian evaluation differentiates the model with Jets of
// n and n + nu directions instead of one Jet of 4n + nu + nc + 1 (measured on
// the biped, N = 40: see tests/residuals/dynamics_cost_function_test.cc and
// docs/experiments/collocation.md, "Exact Jacobians of the dynamics").
//
// Its own Hessian of w^T r (WeightedResidualHessian, for the interior
// point), with w = (w_v, w_a) the velocity and acceleration rows' weights:
// the F terms' by ForwardDynamicsWeightedHessian (y = w_a, times -w1 over
// (q_{k+1}, q'_{k+1}, tau, lambda) and -w0 over (q_k, q'_k, tau, lambda),
// each differenced along its own arguments that the caller marks: the two
// share only the inputs and forces, in which F is affine), and the step's
// exactly:
//
//   d^2/dh^2      = 2 (w_v^T (q_{k+1} - q_k) + w_a^T (q'_{k+1} - q'_k)) / h^3
//   d^2/dh dq_k   = w_v / h^2,   d^2/dh dq_{k+1}  = -w_v / h^2
//   d^2/dh dq'_k  = w_a / h^2,   d^2/dh dq'_{k+1} = -w_a / h^2
//
// (the rest of the kinematic rows is linear). That is |D_1| + 1 (backward
// Euler) or |D_1| + |D_0| + 2 (partial trapezoid) gradient evaluations of
// F, D_1 and D_0 the marked arguments of each evaluation, against one
// Jacobian of the whole block (one or two evaluations of F with their
// Jacobians) per marked variable when differencing the block.
//
// Parameter blocks, in order:
//   q_k [n], q'_k [n], q_{k+1} [n], q'_{k+1} [n], tau_{k+1} [kNumInputs],
//   lambda_{k+1} [kNumContactForces], h [1].
#ifndef CERES_GAIT_RESIDUALS_DYNAMICS_COST_FUNCTION_H_
#define CERES_GAIT_RESIDUALS_DYNAMICS_COST_FUNCTION_H_

#include <array>

#include "ceres/sized_cost_function.h"
#include "ceres_gait/numerics/eigen_types.h"
#include "ceres_gait/residuals/forward_dynamics_hessian.h"
#include "ceres_gait/residuals/forward_dynamics_jacobian.h"
#include "ceres_gait/residuals/weighted_residual_hessian.h"

namespace ceres_gait {

template <typename Model>
class DynamicsCostFunction
    : public ceres::SizedCostFunction<2 * Model::kNumCoordinates,
                                      Model::kNumCoordinates,
                                      Model::kNumCoordinates,
                                      Model::kNumCoordinates,
                                      Model::kNumCoordinates,
                                      Model::kNumInputs,
                                      Model::kNumContactForces,
                                      1>,
      public WeightedResidualHessian {
 public:
  static constexpr int kN = Model::kNumCoordinates;
  static constexpr int kNu = Model::kNumInputs;
  static constexpr int kNc = Model::kNumContactForces;

  // trapezoidal[i]: coordinate i has a trapezoidal position rule;
  // `start_weight` is w0 (0 for backward Euler, 1/2 for the partial trapezoid);
  // w1 = 1 - w0.
  DynamicsCostFunction(const Model& model,
                       const std::array<bool, kN>& trapezoidal,
                       double start_weight)
      : model_(model), start_weight_(start_weight) {
    for (int i = 0; i < kN; ++i) {
      end_share_[i] = trapezoidal[i] ? 0.5 : 1.0;
      start_share_[i] = trapezoidal[i] ? 0.5 : 0.0;
    }
  }

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    const Vec<double, kN> q0 = ConstVecMap<double, kN>(parameters[0]);
    const Vec<double, kN> qd0 = ConstVecMap<double, kN>(parameters[1]);
    const Vec<double, kN> q1 = ConstVecMap<double, kN>(parameters[2]);
    const Vec<double, kN> qd1 = ConstVecMap<double, kN>(parameters[3]);
    const Vec<double, kNu> tau = ConstVecMap<double, kNu>(parameters[4]);
    const Vec<double, kNc> lambda = ConstVecMap<double, kNc>(parameters[5]);
    const double h = parameters[6][0];
    const double w0 = start_weight_;
    const double w1 = 1.0 - start_weight_;
    const bool with_jacobian = jacobians != nullptr;

    ForwardDynamicsJacobian<Model> end, start;
    EvaluateForwardDynamics(model_, q1, qd1, tau, lambda, with_jacobian, &end);
    const bool has_start = w0 != 0.0;
    if (has_start) {
      EvaluateForwardDynamics(
          model_, q0, qd0, tau, lambda, with_jacobian, &start);
    }
    const Vec<double, kN>& share1 = end_share_;
    const Vec<double, kN>& share0 = start_share_;
    VecMap<double, 2 * kN> r(residuals);
    r.template head<kN>() =
        (q1 - q0) / h - share1.cwiseProduct(qd1) - share0.cwiseProduct(qd0);
    Vec<double, kN> acceleration = w1 * end.acceleration;
    if (has_start) acceleration += w0 * start.acceleration;
    r.template tail<kN>() = (qd1 - qd0) / h - acceleration;
    if (!with_jacobian) return true;

    const auto block = [&](int index, int cols) {
      return Eigen::Map<
          Eigen::Matrix<double, 2 * kN, Eigen::Dynamic, Eigen::RowMajor>>(
          jacobians[index], 2 * kN, cols);
    };
    const Mat<double, kN, kN> identity = Mat<double, kN, kN>::Identity();
    if (jacobians[0] != nullptr) {  // q_k
      auto j = block(0, kN);
      j.template topRows<kN>() = -identity / h;
      j.template bottomRows<kN>().setZero();
      if (has_start) j.template bottomRows<kN>() = -w0 * start.d_q;
    }
    if (jacobians[1] != nullptr) {  // q'_k
      auto j = block(1, kN);
      j.template topRows<kN>() = -Mat<double, kN, kN>(share0.asDiagonal());
      j.template bottomRows<kN>() = -identity / h;
      if (has_start) j.template bottomRows<kN>() -= w0 * start.d_qd;
    }
    if (jacobians[2] != nullptr) {  // q_{k+1}
      auto j = block(2, kN);
      j.template topRows<kN>() = identity / h;
      j.template bottomRows<kN>() = -w1 * end.d_q;
    }
    if (jacobians[3] != nullptr) {  // q'_{k+1}
      auto j = block(3, kN);
      j.template topRows<kN>() = -Mat<double, kN, kN>(share1.asDiagonal());
      j.template bottomRows<kN>() = identity / h - w1 * end.d_qd;
    }
    if (jacobians[4] != nullptr) {  // tau_{k+1}
      auto j = block(4, kNu);
      j.template topRows<kN>().setZero();
      j.template bottomRows<kN>() = -w1 * end.d_tau;
      if (has_start) j.template bottomRows<kN>() -= w0 * start.d_tau;
    }
    if (jacobians[5] != nullptr) {  // lambda_{k+1}
      auto j = block(5, kNc);
      j.template topRows<kN>().setZero();
      j.template bottomRows<kN>() = -w1 * end.d_lambda;
      if (has_start) j.template bottomRows<kN>() -= w0 * start.d_lambda;
    }
    if (jacobians[6] != nullptr) {  // h
      VecMap<double, 2 * kN> j(jacobians[6]);
      j.template head<kN>() = -(q1 - q0) / (h * h);
      j.template tail<kN>() = -(qd1 - qd0) / (h * h);
    }
    return true;
  }

  bool EvaluateWeightedHessian(double const* const* parameters,
                               const double* weights,
                               const bool* differenced,
                               const HessianDifferences& differences,
                               double* hessian_values) const override {
    constexpr int kZ = ForwardDynamicsArguments<Model>();
    constexpr int kTau = 4 * kN, kStep = 4 * kN + kNu + kNc;
    constexpr int kSize = kStep + 1;
    // x: the parameter blocks concatenated, in their order.
    Vec<double, kSize> x;
    const std::array<int, 7> sizes = {kN, kN, kN, kN, kNu, kNc, 1};
    for (int block = 0, offset = 0; block < 7; offset += sizes[block++]) {
      for (int i = 0; i < sizes[block]; ++i) {
        x[offset + i] = parameters[block][i];
      }
    }
    const Vec<double, kN> q0 = x.template segment<kN>(0);
    const Vec<double, kN> qd0 = x.template segment<kN>(kN);
    const Vec<double, kN> q1 = x.template segment<kN>(2 * kN);
    const Vec<double, kN> qd1 = x.template segment<kN>(3 * kN);
    const double h = x[kStep];
    const Vec<double, kN> w_v = ConstVecMap<double, kN>(weights);
    const Vec<double, kN> w_a = ConstVecMap<double, kN>(weights + kN);
    Eigen::Map<Eigen::Matrix<double, kSize, kSize, Eigen::RowMajor>> hessian(
        hessian_values);
    hessian.setZero();
    // -w F(z), z = (q, q', tau, lambda) with (q, q') at `coordinates` in x.
    const auto add_dynamics = [&](double w, int coordinates) {
      // z index -> x position.
      const auto position = [&](int z) {
        return z < 2 * kN ? coordinates + z : kTau + (z - 2 * kN);
      };
      Vec<double, kZ> z;
      std::array<bool, kZ> z_differenced;
      for (int a = 0; a < kZ; ++a) {
        z[a] = x[position(a)];
        z_differenced[a] = differenced[position(a)];
      }
      const Mat<double, kZ, kZ> part = ForwardDynamicsWeightedHessian(
          model_, z, w_a, z_differenced, differences);
      for (int a = 0; a < kZ; ++a) {
        for (int b = 0; b < kZ; ++b) {
          hessian(position(a), position(b)) -= w * part(a, b);
        }
      }
    };
    add_dynamics(1.0 - start_weight_, 2 * kN);
    if (start_weight_ != 0.0) add_dynamics(start_weight_, 0);
    const double h2 = h * h;
    hessian(kStep, kStep) =
        2.0 * (w_v.dot(q1 - q0) + w_a.dot(qd1 - qd0)) / (h2 * h);
    for (int i = 0; i < kN; ++i) {
      const double velocity = w_v[i] / h2, acceleration = w_a[i] / h2;
      hessian(kStep, i) = hessian(i, kStep) = velocity;
      hessian(kStep, kN + i) = hessian(kN + i, kStep) = acceleration;
      hessian(kStep, 2 * kN + i) = hessian(2 * kN + i, kStep) = -velocity;
      hessian(kStep, 3 * kN + i) = hessian(3 * kN + i, kStep) = -acceleration;
    }
    return true;
  }

 private:
  Model model_;
  double start_weight_;
  // d v / d q'_{k+1} and d v / d q'_k per coordinate.
  Vec<double, kN> end_share_;
  Vec<double, kN> start_share_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_DYNAMICS_COST_FUNCTION_H_
