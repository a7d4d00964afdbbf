// FlowResidual: the base of the residuals of a multiple-shooting interval
// that share its flow (ShootingFlow, ceres_gait/residuals/
// shooting_interval_flow.h, integrated once per evaluation): the constraint
// (ShootingInterval), the work cost (ShootingWorkCost), the impulse
// condition (ShootingImpactImpulse), the interior clearance
// (ShootingIntervalInterior) and the end contacts (ShootingEndContacts).
//
// Parameter blocks 0-3 are the flow's inputs p = (s [2n], tau_j [nu],
// tau_j+1 [nu], T_p [1]), then the residual's own blocks. A derived residual
// computes dr/dx of its rows from the flow x = (q_e, q'_e, W), and the base
// writes the chain rule dr/dp = dr/dx dx/dp into the Jacobians of blocks
// 0-3.
//
// AllFinite: whether a residual block's values are finite (its return
// value).
#ifndef CERES_GAIT_RESIDUALS_SHOOTING_FLOW_RESIDUAL_H_
#define CERES_GAIT_RESIDUALS_SHOOTING_FLOW_RESIDUAL_H_

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <memory>
#include <utility>

#include "ceres/cost_function.h"
#include "ceres_gait/numerics/eigen_types.h"
#include "ceres_gait/residuals/shooting_interval_flow.h"

namespace ceres_gait {

// The base of the residuals that share an interval's flow (its constraint,
// its work cost, its impulse condition): parameter blocks 0-3 are the flow's
// inputs p = (s, tau_start, tau_end, T_p), then the residual's own blocks.
template <typename Model>
class FlowResidual : public ceres::CostFunction {
 public:
  using Flow = ShootingFlow<Model>;
  using FlowDerivative =
      Eigen::Matrix<double, Eigen::Dynamic, Flow::kInputs, Eigen::RowMajor>;

 protected:
  // `smoothing` points at delta > 0 (the flow's work rate), read at every
  // evaluation.
  FlowResidual(std::shared_ptr<Flow> flow,
               const double* smoothing,
               int num_residuals,
               std::initializer_list<int> own_blocks)
      : flow_(std::move(flow)), smoothing_(smoothing) {
    set_num_residuals(num_residuals);
    constexpr int kN = Model::kNumCoordinates;
    constexpr int kNu = Model::kNumInputs;
    for (int size : {2 * kN, kNu, kNu, 1}) {
      mutable_parameter_block_sizes()->push_back(size);
    }
    for (int size : own_blocks) {
      mutable_parameter_block_sizes()->push_back(size);
    }
  }

  // The flow x = (q_e, q'_e, W) at the parameters, with dx/dp when any
  // Jacobian is requested, and the flow's outputs (with theirs) when
  // `outputs` is given; returns whether a Jacobian is requested.
  bool EvaluateFlow(
      double const* const* parameters,
      double** jacobians,
      Vec<double, Flow::kStates>* x,
      typename Flow::Jacobian* flow_jacobian,
      Eigen::VectorXd* outputs = nullptr,
      typename Flow::OutputJacobian* output_jacobian = nullptr) const {
    const int blocks = static_cast<int>(parameter_block_sizes().size());
    const bool any_jacobian =
        jacobians != nullptr &&
        std::any_of(jacobians, jacobians + blocks, [](double* j) {
          return j != nullptr;
        });
    flow_->Evaluate(parameters[0],
                    parameters[1],
                    parameters[2],
                    parameters[3][0],
                    *smoothing_,
                    x,
                    any_jacobian ? flow_jacobian : nullptr,
                    outputs,
                    any_jacobian ? output_jacobian : nullptr);
    return any_jacobian;
  }

  // Writes dr/dp [rows x (2n + 2 nu + 1)] into the requested Jacobians of
  // blocks 0-3.
  void WriteFlowJacobians(const FlowDerivative& d_p, double** jacobians) const {
    int column = 0;
    for (int block = 0; block < 4; ++block) {
      const int size = parameter_block_sizes()[block];
      if (jacobians[block] != nullptr) {
        Eigen::Map<Eigen::Matrix<double,
                                 Eigen::Dynamic,
                                 Eigen::Dynamic,
                                 Eigen::RowMajor>>(
            jacobians[block], d_p.rows(), size) = d_p.middleCols(column, size);
      }
      column += size;
    }
  }

  const Flow& flow() const { return *flow_; }

 private:
  std::shared_ptr<Flow> flow_;
  const double* smoothing_;
};

// Whether the n values are all finite (a residual block's return value).
inline bool AllFinite(const double* values, int n) {
  return std::all_of(
      values, values + n, [](double value) { return std::isfinite(value); });
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_SHOOTING_FLOW_RESIDUAL_H_
