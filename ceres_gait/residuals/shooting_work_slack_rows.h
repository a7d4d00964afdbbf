// ShootingWorkSlackRows and SlackSumCost: the positive work of one
// multiple-shooting interval (notation: ceres_gait/residuals/
// shooting_interval_spec.h) in epigraph form, exact where ShootingWorkCost
// smooths max(P, 0) by a softplus: one slack p_l >= 0 per term of W's RK4
// quadrature (per step i, stage k and input m, NumWorkTerms), with the rows
//
//   g_l = scale (h / 6) b_k tau_m u_m'(stage k of step i) - p_l <= 0,
//   scale = 1 / (v D) (cost "cost_of_transport") or 1 (cost "positive_work"),
//
// and the cost sum_l p_l. At a minimum p_l = max(scale w_l, 0), so the cost
// is the quadrature of W (or W / (v D)) with the exact max(P, 0): no
// smoothing. The interval's flow must record the raw work terms
// (ShootingIntervalSpec::work_terms and raw_work_terms).
//
// ShootingWorkSlackRows: parameter blocks s [2n], tau_j [nu], tau_j+1 [nu],
// T_p [1], D [1], p [L]; L residuals (an inequality block, g <= 0).
// SlackSumCost: parameter block p [L]; one residual r = sqrt(2 sum_l p_l +
// eta), so that the cost 1/2 r^2 = sum_l p_l + eta / 2 (p >= 0 by bounds;
// the constant eta = 1 keeps r real where an interior point's relaxed
// bounds let the p_l dip below 0 by round-off).
#ifndef CERES_GAIT_RESIDUALS_SHOOTING_WORK_SLACK_ROWS_H_
#define CERES_GAIT_RESIDUALS_SHOOTING_WORK_SLACK_ROWS_H_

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
class ShootingWorkSlackRows final : public FlowResidual<Model> {
 public:
  using Flow = ShootingFlow<Model>;
  using Base = FlowResidual<Model>;

  // speed > 0: the cost of transport's scale 1 / (v D); speed 0: 1. Own
  // blocks: D [1], p [L]. The flow's spec must ask for raw work terms.
  ShootingWorkSlackRows(std::shared_ptr<Flow> flow,
                        const double* smoothing,
                        double speed)
      : Base(flow,
             smoothing,
             NumWorkTerms<Model>(flow->spec()),
             {1, NumWorkTerms<Model>(flow->spec())}),
        num_gaps_(NumInteriorGaps<Model>(flow->spec())),
        speed_(speed) {}

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    const int rows = this->num_residuals();
    Vec<double, Flow::kStates> x;
    typename Flow::Jacobian flow_jacobian;
    Eigen::VectorXd outputs;
    typename Flow::OutputJacobian output_jacobian;
    const bool any_jacobian = this->EvaluateFlow(
        parameters, jacobians, &x, &flow_jacobian, &outputs, &output_jacobian);
    const Eigen::VectorXd works = outputs.segment(num_gaps_, rows);
    const double total = parameters[4][0];
    const double scale = speed_ > 0.0 ? 1.0 / (speed_ * total) : 1.0;
    const double* slacks = parameters[5];
    for (int l = 0; l < rows; ++l) {
      residuals[l] = scale * works[l] - slacks[l];
    }
    if (!AllFinite(residuals, rows)) return false;
    if (!any_jacobian) return true;
    typename Base::FlowDerivative d_p(
        output_jacobian.middleRows(num_gaps_, rows));
    d_p *= scale;
    this->WriteFlowJacobians(d_p, jacobians);
    if (jacobians[4] != nullptr) {
      // d(scale)/dD = -scale / D for the cost of transport.
      for (int l = 0; l < rows; ++l) {
        jacobians[4][l] = speed_ > 0.0 ? -scale * works[l] / total : 0.0;
      }
    }
    if (jacobians[5] != nullptr) {
      Eigen::Map<
          Eigen::
              Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          jacobians[5], rows, rows) = -Eigen::MatrixXd::Identity(rows, rows);
    }
    return true;
  }

  static ceres::CostFunction* Create(const Model& model,
                                     const ShootingIntervalSpec& spec,
                                     const double* smoothing,
                                     double speed,
                                     std::shared_ptr<Flow> flow = nullptr) {
    if (flow == nullptr) flow = std::make_shared<Flow>(model, spec);
    return new ShootingWorkSlackRows(std::move(flow), smoothing, speed);
  }

 private:
  int num_gaps_;  // the flow's outputs before its work terms
  double speed_;
};

// 1/2 r^2 = sum_l p_l + eta / 2, r = sqrt(2 sum_l p_l + eta), over one
// block of L slacks p_l >= 0.
class SlackSumCost final : public ceres::CostFunction {
 public:
  explicit SlackSumCost(int num_slacks, double regularization = 1.0)
      : regularization_(regularization) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(num_slacks);
  }

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    const int size = parameter_block_sizes()[0];
    double sum = 0.0;
    for (int l = 0; l < size; ++l) sum += parameters[0][l];
    residuals[0] = std::sqrt(2.0 * sum + regularization_);
    if (!std::isfinite(residuals[0])) return false;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      // dr/dp_l = 1 / r.
      for (int l = 0; l < size; ++l) jacobians[0][l] = 1.0 / residuals[0];
    }
    return true;
  }

 private:
  double regularization_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_SHOOTING_WORK_SLACK_ROWS_H_
