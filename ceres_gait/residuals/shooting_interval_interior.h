// ShootingIntervalInterior: inequalities g <= 0 between a multiple-shooting
// interval's ends (notation: ceres_gait/residuals/shooting_interval_spec.h),
// from the same flow (ShootingOptions::interior_clearance;
// ceres_gait/residuals/shooting_interval_flow.h): g = -phi_y,c [length]
// after each RK4 step but the last, for each open contact c. The nodes alone
// let a swing foot dip below the ground between them.
//
// Parameter blocks: s [2n], tau_j [nu], tau_j+1 [nu], T_p [1]. Residuals:
// NumInteriorGaps.
#ifndef CERES_GAIT_RESIDUALS_SHOOTING_INTERVAL_INTERIOR_H_
#define CERES_GAIT_RESIDUALS_SHOOTING_INTERVAL_INTERIOR_H_

#include <memory>
#include <utility>

#include "ceres/cost_function.h"
#include "ceres_gait/numerics/eigen_types.h"
#include "ceres_gait/residuals/shooting_flow_residual.h"
#include "ceres_gait/residuals/shooting_interval_flow.h"
#include "ceres_gait/residuals/shooting_interval_spec.h"

namespace ceres_gait {

template <typename Model>
class ShootingIntervalInterior final : public FlowResidual<Model> {
 public:
  using Flow = ShootingFlow<Model>;
  using Base = FlowResidual<Model>;

  // No own blocks.
  ShootingIntervalInterior(std::shared_ptr<Flow> flow, const double* smoothing)
      : Base(flow, smoothing, Rows(flow->spec()), {}) {}

  static int Rows(const ShootingIntervalSpec& spec) {
    return NumInteriorGaps<Model>(spec);
  }

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    const int rows = this->num_residuals();
    Vec<double, Flow::kStates> x;
    typename Flow::Jacobian flow_jacobian;
    Eigen::VectorXd outputs;  // the gaps first
    typename Flow::OutputJacobian output_jacobian;
    const bool any_jacobian = this->EvaluateFlow(
        parameters, jacobians, &x, &flow_jacobian, &outputs, &output_jacobian);
    for (int l = 0; l < rows; ++l) residuals[l] = -outputs[l];
    if (any_jacobian) {
      this->WriteFlowJacobians(-output_jacobian.topRows(rows), jacobians);
    }
    return AllFinite(residuals, rows);
  }

  static ceres::CostFunction* Create(const Model& model,
                                     const ShootingIntervalSpec& spec,
                                     const double* smoothing,
                                     std::shared_ptr<Flow> flow = nullptr) {
    if (flow == nullptr) flow = std::make_shared<Flow>(model, spec);
    return new ShootingIntervalInterior(std::move(flow), smoothing);
  }
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_SHOOTING_INTERVAL_INTERIOR_H_
