#include "ceres_gait/residuals/augmented_lagrangian_cost_function.h"

#include <algorithm>
#include <cmath>

#include "glog/logging.h"

namespace ceres_gait {

AugmentedLagrangianCostFunction::AugmentedLagrangianCostFunction(
    ceres::CostFunction* constraint, ConstraintKind kind, const double* penalty)
    : constraint_(constraint), kind_(kind), penalty_(penalty) {
  CHECK(constraint != nullptr);
  CHECK(penalty != nullptr);
  *mutable_parameter_block_sizes() = constraint->parameter_block_sizes();
  set_num_residuals(constraint->num_residuals());
  multipliers_.assign(constraint->num_residuals(), 0.0);
}

bool AugmentedLagrangianCostFunction::Evaluate(double const* const* parameters,
                                               double* residuals,
                                               double** jacobians) const {
  if (!constraint_->Evaluate(parameters, residuals, jacobians)) return false;
  const double rho = *penalty_;
  const double sqrt_rho = std::sqrt(rho);
  const int num_rows = num_residuals();
  const std::vector<int32_t>& block_sizes = parameter_block_sizes();
  for (int row = 0; row < num_rows; ++row) {
    const double shifted = residuals[row] + multipliers_[row] / rho;
    const bool active = kind_ == ConstraintKind::kEquality || shifted > 0.0;
    residuals[row] = active ? sqrt_rho * shifted : 0.0;
    if (jacobians == nullptr) continue;
    for (size_t block = 0; block < block_sizes.size(); ++block) {
      if (jacobians[block] == nullptr) continue;
      double* jacobian_row = jacobians[block] + row * block_sizes[block];
      for (int col = 0; col < block_sizes[block]; ++col) {
        jacobian_row[col] = active ? sqrt_rho * jacobian_row[col] : 0.0;
      }
    }
  }
  return true;
}

bool AugmentedLagrangianCostFunction::EvaluateConstraint(
    double const* const* parameters, double* values) const {
  return constraint_->Evaluate(parameters, values, nullptr);
}

bool AugmentedLagrangianCostFunction::EvaluateViolation(
    double const* const* parameters, double* violations) const {
  if (!EvaluateConstraint(parameters, violations)) return false;
  for (int row = 0; row < num_residuals(); ++row) {
    violations[row] = kind_ == ConstraintKind::kEquality
                          ? std::abs(violations[row])
                          : std::max(0.0, violations[row]);
  }
  return true;
}

bool AugmentedLagrangianCostFunction::UpdateMultipliers(
    double const* const* parameters) {
  std::vector<double> values(num_residuals());
  if (!EvaluateConstraint(parameters, values.data())) return false;
  const double rho = *penalty_;
  for (int row = 0; row < num_residuals(); ++row) {
    multipliers_[row] += rho * values[row];
    if (kind_ == ConstraintKind::kInequality) {
      multipliers_[row] = std::max(0.0, multipliers_[row]);
    }
  }
  return true;
}

}  // namespace ceres_gait
