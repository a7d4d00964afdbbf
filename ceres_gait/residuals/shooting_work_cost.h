// ShootingWorkCost: the same integration's work W of one multiple-shooting
// interval (ceres_gait/residuals/shooting_interval_flow.h; notation:
// ceres_gait/residuals/shooting_interval_spec.h) as the cost:
//
//   1/2 r^2 = W (cost "positive_work") or W / (v D) (cost
//   "cost_of_transport"),   r = sqrt(2 (.) + eta);   W > 0 (softplus).
//
// W is in the model's energy, W / (v D) per length (v the speed, D the total
// duration). With the spec's work_terms, one residual per term w_l of W's
// RK4 quadrature (per step, stage and input: W = sum_l w_l),
// r_l = sqrt(2 w_l scale + eta): the same objective, and Gauss-Newton's
// model J^T J then holds the curvature of each smoothed power across its
// kink (c / (8 delta ln 2) grad P grad P^T at P = 0 for a term c
// softplus_delta(P), against the exact c / (4 delta)), where the one
// residual per interval gives a single rank-one term.
//
// Parameter blocks: s [2n], tau_j [nu], tau_j+1 [nu], T_p [1], D [1].
// Residuals: 1, or NumWorkTerms with work_terms.
#ifndef CERES_GAIT_RESIDUALS_SHOOTING_WORK_COST_H_
#define CERES_GAIT_RESIDUALS_SHOOTING_WORK_COST_H_

#include <cmath>
#include <memory>
#include <utility>

#include "ceres/cost_function.h"
#include "ceres_gait/numerics/eigen_types.h"
#include "ceres_gait/residuals/shooting_flow_residual.h"
#include "ceres_gait/residuals/shooting_interval_flow.h"
#include "ceres_gait/residuals/shooting_interval_spec.h"

namespace ceres_gait {

template <typename Model>
class ShootingWorkCost final : public FlowResidual<Model> {
 public:
  static constexpr int kN = Model::kNumCoordinates;
  using Flow = ShootingFlow<Model>;
  using Base = FlowResidual<Model>;

  // speed > 0: cost of transport W / (v D); speed 0: the work W itself.
  // Own block: D [1].
  ShootingWorkCost(std::shared_ptr<Flow> flow,
                   const double* smoothing,
                   double speed,
                   double regularization = 1e-10)
      : Base(flow, smoothing, Rows(flow->spec()), {1}),
        num_gaps_(NumInteriorGaps<Model>(flow->spec())),
        speed_(speed),
        regularization_(regularization) {}

  // One residual, or one per work term (spec.work_terms).
  static int Rows(const ShootingIntervalSpec& spec) {
    return spec.work_terms ? NumWorkTerms<Model>(spec) : 1;
  }

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    const int rows = this->num_residuals();
    const bool per_term = this->flow().spec().work_terms;
    Vec<double, Flow::kStates> x;
    typename Flow::Jacobian flow_jacobian;
    Eigen::VectorXd outputs;
    typename Flow::OutputJacobian output_jacobian;
    const bool any_jacobian =
        per_term
            ? this->EvaluateFlow(parameters,
                                 jacobians,
                                 &x,
                                 &flow_jacobian,
                                 &outputs,
                                 &output_jacobian)
            : this->EvaluateFlow(parameters, jacobians, &x, &flow_jacobian);
    // The works w_l whose residuals these are, and their dp.
    const Eigen::VectorXd works =
        per_term ? Eigen::VectorXd(outputs.segment(num_gaps_, rows))
                 : Eigen::VectorXd::Constant(1, x[2 * kN]);
    const double total = parameters[4][0];
    const double scale = speed_ > 0.0 ? 1.0 / (speed_ * total) : 1.0;
    for (int l = 0; l < rows; ++l) {
      residuals[l] = std::sqrt(2.0 * works[l] * scale + regularization_);
    }
    if (!AllFinite(residuals, rows)) return false;
    if (!any_jacobian) return true;
    // dr/dw = scale / r and dr/dD = -w scale / (D r) of r = sqrt(2 w scale +
    // eta).
    const Eigen::ArrayXd d_work =
        scale / Eigen::Map<const Eigen::ArrayXd>(residuals, rows);
    typename Base::FlowDerivative d_p =
        per_term ? typename Base::FlowDerivative(
                       output_jacobian.middleRows(num_gaps_, rows))
                 : typename Base::FlowDerivative(flow_jacobian.row(2 * kN));
    d_p.array().colwise() *= d_work;
    this->WriteFlowJacobians(d_p, jacobians);
    if (jacobians[4] != nullptr) {
      for (int l = 0; l < rows; ++l) {
        jacobians[4][l] =
            speed_ > 0.0 ? -works[l] * scale / total / residuals[l] : 0.0;
      }
    }
    return true;
  }

  static ceres::CostFunction* Create(const Model& model,
                                     const ShootingIntervalSpec& spec,
                                     const double* smoothing,
                                     double speed,
                                     std::shared_ptr<Flow> flow = nullptr) {
    if (flow == nullptr) flow = std::make_shared<Flow>(model, spec);
    return new ShootingWorkCost(std::move(flow), smoothing, speed);
  }

 private:
  int num_gaps_;  // the flow's outputs before its work terms
  double speed_;
  double regularization_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_SHOOTING_WORK_COST_H_
