// Augmented-Lagrangian form of a constraint, as a ceres::CostFunction.
//
// Ceres has no constraints, so every constraint c(x) (an inner CostFunction
// whose "residuals" are the constraint values) becomes a weighted residual
// whose squared norm is the augmented Lagrangian term:
//
//   equality   c(x) = 0:   r = sqrt(rho) (c + y / rho)
//                          1/2 |r|^2 = y^T c + rho/2 |c|^2 + const
//   inequality g(x) <= 0:  r = sqrt(rho) max(0, g + mu / rho)
//
// rho (the penalty) is read through a pointer shared by a constraint group;
// the multipliers y (or mu >= 0) are owned here, one per constraint row. Both
// change only between ceres::Solve calls: UpdateMultipliers() applies the
// first-order update y <- y + rho c, mu <- max(0, mu + rho g).
//
// Parameter blocks and their sizes are those of the inner constraint.
#ifndef CERES_GAIT_RESIDUALS_AUGMENTED_LAGRANGIAN_COST_FUNCTION_H_
#define CERES_GAIT_RESIDUALS_AUGMENTED_LAGRANGIAN_COST_FUNCTION_H_

#include <memory>
#include <vector>

#include "ceres/cost_function.h"

namespace ceres_gait {

enum class ConstraintKind {
  kEquality,    // c(x) = 0
  kInequality,  // g(x) <= 0
};

class AugmentedLagrangianCostFunction final : public ceres::CostFunction {
 public:
  // Takes ownership of `constraint`. `penalty` must outlive this object.
  AugmentedLagrangianCostFunction(ceres::CostFunction* constraint,
                                  ConstraintKind kind,
                                  const double* penalty);

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override;

  // The raw constraint values c(x) (or g(x)) at `parameters`.
  bool EvaluateConstraint(double const* const* parameters,
                          double* values) const;

  // The violation of each row: |c| for equalities, max(0, g) for
  // inequalities.
  bool EvaluateViolation(double const* const* parameters,
                         double* violations) const;

  // y <- y + rho c (equality) or mu <- max(0, mu + rho g) (inequality), at
  // the current `parameters`.
  bool UpdateMultipliers(double const* const* parameters);

  ConstraintKind kind() const { return kind_; }
  const ceres::CostFunction& constraint() const { return *constraint_; }
  std::vector<double>* mutable_multipliers() { return &multipliers_; }
  const std::vector<double>& multipliers() const { return multipliers_; }

 private:
  std::unique_ptr<ceres::CostFunction> constraint_;
  ConstraintKind kind_;
  const double* penalty_;
  std::vector<double> multipliers_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_AUGMENTED_LAGRANGIAN_COST_FUNCTION_H_
