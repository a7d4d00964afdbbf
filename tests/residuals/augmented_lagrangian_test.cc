// Tests of AugmentedLagrangianCostFunction on simple linear constraints
// defined here as AutoDiffCostFunction functors: the equality residual
// sqrt(rho) (c + y / rho) and its Jacobian, the identity
// 1/2 r^2 = y c + rho/2 c^2 + y^2 / (2 rho), the gradient (y + rho c) dc/dx,
// the update y <- y + rho c; the inequality residual (zero, with a zero
// Jacobian, when g + mu / rho < 0) and the clipping of mu at 0 by the update;
// EvaluateConstraint and EvaluateViolation (|c| and max(0, g)); null Jacobian
// blocks; and end-to-end augmented-Lagrangian loops with ceres::Solve on
// min (x - 3)^2 subject to x = 1 (multiplier 4), x <= 1 (active, mu = 4),
// x <= 5 (inactive, mu = 0) and x >= 5 (active, mu = 4).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "ceres/autodiff_cost_function.h"
#include "ceres/problem.h"
#include "ceres/solver.h"
#include "ceres_gait/residuals/augmented_lagrangian_cost_function.h"

namespace ceres_gait {
namespace {

constexpr double kTol = 1e-12;

// c(x) = sign (x - target).
struct LinearConstraint {
  LinearConstraint(double target, double sign) : target(target), sign(sign) {}
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    residual[0] = T(sign) * (x[0] - T(target));
    return true;
  }
  double target;
  double sign;
};

ceres::CostFunction* NewLinearConstraint(double target, double sign = 1.0) {
  return new ceres::AutoDiffCostFunction<LinearConstraint, 1, 1>(
      new LinearConstraint(target, sign));
}

// Two rows over two blocks: c = (x - 1, x + 2 z).
struct TwoRowConstraint {
  template <typename T>
  bool operator()(const T* x, const T* z, T* residual) const {
    residual[0] = x[0] - T(1.0);
    residual[1] = x[0] + T(2.0) * z[0];
    return true;
  }
};

ceres::CostFunction* NewTwoRowConstraint() {
  return new ceres::AutoDiffCostFunction<TwoRowConstraint, 2, 1, 1>(
      new TwoRowConstraint);
}

// Residual and d residual / dx of a one-block, one-row cost at x.
void Evaluate(const ceres::CostFunction& cost,
              double x,
              double* residual,
              double* jacobian) {
  const double* parameters[] = {&x};
  double* jacobians[] = {jacobian};
  ASSERT_TRUE(cost.Evaluate(
      parameters, residual, jacobian == nullptr ? nullptr : jacobians));
}

TEST(AugmentedLagrangianTest, EqualityResidualAndJacobian) {
  double rho = 4.0;
  AugmentedLagrangianCostFunction al(
      NewLinearConstraint(1.0), ConstraintKind::kEquality, &rho);
  EXPECT_EQ(al.kind(), ConstraintKind::kEquality);
  EXPECT_EQ(al.num_residuals(), 1);
  ASSERT_EQ(al.parameter_block_sizes().size(), 1u);
  EXPECT_EQ(al.parameter_block_sizes()[0], 1);
  ASSERT_EQ(al.multipliers().size(), 1u);
  EXPECT_EQ(al.multipliers()[0], 0.0);

  (*al.mutable_multipliers())[0] = 1.5;
  double residual = 0.0, jacobian = 0.0;
  Evaluate(al, 0.3, &residual, &jacobian);
  // c = -0.7, r = 2 (-0.7 + 1.5 / 4) = -0.65, dr/dx = sqrt(rho) = 2.
  EXPECT_NEAR(residual, -0.65, kTol);
  EXPECT_NEAR(jacobian, 2.0, kTol);

  // The penalty is read through the pointer.
  rho = 9.0;
  Evaluate(al, 0.3, &residual, &jacobian);
  EXPECT_NEAR(residual, 3.0 * (-0.7 + 1.5 / 9.0), kTol);
  EXPECT_NEAR(jacobian, 3.0, kTol);
  // Without Jacobians, the same residual.
  double residual_only = 0.0;
  Evaluate(al, 0.3, &residual_only, nullptr);
  EXPECT_EQ(residual_only, residual);
}

TEST(AugmentedLagrangianTest, HalfSquaredResidualIsTheAugmentedLagrangian) {
  std::mt19937 rng(400);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double rho = 1.0;
  AugmentedLagrangianCostFunction al(
      NewLinearConstraint(1.0), ConstraintKind::kEquality, &rho);
  for (int i = 0; i < 20; ++i) {
    rho = std::exp(3.0 * unit(rng));
    const double y = 5.0 * unit(rng);
    const double x = 1.0 + 2.0 * unit(rng);
    (*al.mutable_multipliers())[0] = y;
    double r = 0.0, jacobian = 0.0;
    Evaluate(al, x, &r, &jacobian);
    const double c = x - 1.0;
    EXPECT_NEAR(r, std::sqrt(rho) * (c + y / rho), kTol * (1.0 + std::abs(r)));
    const double expected = y * c + 0.5 * rho * c * c + y * y / (2.0 * rho);
    EXPECT_NEAR(0.5 * r * r, expected, 1e-10 * (1.0 + std::abs(expected)));
    // Gradient of 1/2 r^2: J^T r = (y + rho c) dc/dx, the first-order
    // multiplier estimate.
    EXPECT_NEAR(jacobian * r, y + rho * c, 1e-10 * (1.0 + std::abs(y)));
  }
}

TEST(AugmentedLagrangianTest, EqualityUpdateIsYPlusRhoC) {
  double rho = 3.0;
  AugmentedLagrangianCostFunction al(
      NewTwoRowConstraint(), ConstraintKind::kEquality, &rho);
  ASSERT_EQ(al.multipliers().size(), 2u);
  (*al.mutable_multipliers())[0] = 0.5;
  (*al.mutable_multipliers())[1] = -1.0;
  const double x = 0.2, z = -0.4;
  const double* parameters[] = {&x, &z};
  double values[2];
  ASSERT_TRUE(al.EvaluateConstraint(parameters, values));
  EXPECT_NEAR(values[0], -0.8, kTol);
  EXPECT_NEAR(values[1], -0.6, kTol);
  ASSERT_TRUE(al.UpdateMultipliers(parameters));
  EXPECT_NEAR(al.multipliers()[0], 0.5 + 3.0 * -0.8, kTol);
  EXPECT_NEAR(al.multipliers()[1], -1.0 + 3.0 * -0.6, kTol);
  // Equality multipliers may go negative, and the update is additive.
  ASSERT_TRUE(al.UpdateMultipliers(parameters));
  EXPECT_NEAR(al.multipliers()[0], 0.5 + 6.0 * -0.8, kTol);
}

TEST(AugmentedLagrangianTest, NullJacobianBlocks) {
  double rho = 4.0;
  AugmentedLagrangianCostFunction al(
      NewTwoRowConstraint(), ConstraintKind::kEquality, &rho);
  (*al.mutable_multipliers())[1] = 2.0;
  const double x = 0.2, z = -0.4;
  const double* parameters[] = {&x, &z};
  double residuals[2];
  double jacobian_z[2] = {0.0, 0.0};
  double* jacobians[] = {nullptr, jacobian_z};
  ASSERT_TRUE(al.Evaluate(parameters, residuals, jacobians));
  EXPECT_NEAR(residuals[0], 2.0 * -0.8, kTol);
  EXPECT_NEAR(residuals[1], 2.0 * (-0.6 + 0.5), kTol);
  // d c / dz = (0, 2), times sqrt(rho).
  EXPECT_NEAR(jacobian_z[0], 0.0, kTol);
  EXPECT_NEAR(jacobian_z[1], 4.0, kTol);
}

TEST(AugmentedLagrangianTest, InequalityInactiveIsZero) {
  double rho = 2.0;
  AugmentedLagrangianCostFunction al(
      NewLinearConstraint(1.0), ConstraintKind::kInequality, &rho);
  EXPECT_EQ(al.kind(), ConstraintKind::kInequality);
  (*al.mutable_multipliers())[0] = 1.0;
  // g = -0.8, g + mu / rho = -0.3 < 0: inactive.
  double residual = std::numeric_limits<double>::quiet_NaN();
  double jacobian = std::numeric_limits<double>::quiet_NaN();
  Evaluate(al, 0.2, &residual, &jacobian);
  EXPECT_EQ(residual, 0.0);
  EXPECT_EQ(jacobian, 0.0);
  // g = -0.2, g + mu / rho = 0.3 > 0: active although feasible.
  Evaluate(al, 0.8, &residual, &jacobian);
  EXPECT_NEAR(residual, std::sqrt(2.0) * 0.3, kTol);
  EXPECT_NEAR(jacobian, std::sqrt(2.0), kTol);
  // Violated, mu = 0: sqrt(rho) g.
  (*al.mutable_multipliers())[0] = 0.0;
  Evaluate(al, 1.5, &residual, &jacobian);
  EXPECT_NEAR(residual, std::sqrt(2.0) * 0.5, kTol);
  EXPECT_NEAR(jacobian, std::sqrt(2.0), kTol);
  // Feasible, mu = 0: zero.
  Evaluate(al, 0.9, &residual, &jacobian);
  EXPECT_EQ(residual, 0.0);
  EXPECT_EQ(jacobian, 0.0);
}

TEST(AugmentedLagrangianTest, InequalityUpdateClipsAtZero) {
  double rho = 1.0;
  AugmentedLagrangianCostFunction al(
      NewLinearConstraint(1.0), ConstraintKind::kInequality, &rho);
  (*al.mutable_multipliers())[0] = 0.5;
  double x = -1.0;  // g = -2: mu + rho g = -1.5 -> 0
  const double* parameters[] = {&x};
  ASSERT_TRUE(al.UpdateMultipliers(parameters));
  EXPECT_EQ(al.multipliers()[0], 0.0);
  x = 1.25;  // g = 0.25: mu = 0.25
  ASSERT_TRUE(al.UpdateMultipliers(parameters));
  EXPECT_NEAR(al.multipliers()[0], 0.25, kTol);
  rho = 10.0;
  x = 1.1;  // mu = 0.25 + 10 * 0.1 = 1.25
  ASSERT_TRUE(al.UpdateMultipliers(parameters));
  EXPECT_NEAR(al.multipliers()[0], 1.25, kTol);
  x = 0.9;  // mu = 1.25 - 1 = 0.25, still positive
  ASSERT_TRUE(al.UpdateMultipliers(parameters));
  EXPECT_NEAR(al.multipliers()[0], 0.25, kTol);
}

TEST(AugmentedLagrangianTest, EvaluateViolation) {
  double rho = 1.0;
  AugmentedLagrangianCostFunction equality(
      NewLinearConstraint(1.0), ConstraintKind::kEquality, &rho);
  AugmentedLagrangianCostFunction inequality(
      NewLinearConstraint(1.0), ConstraintKind::kInequality, &rho);
  // Multipliers do not enter the violation.
  (*equality.mutable_multipliers())[0] = 3.0;
  (*inequality.mutable_multipliers())[0] = 3.0;
  for (double x : {-0.5, 0.7, 1.0, 1.4}) {
    const double* parameters[] = {&x};
    double violation = -1.0;
    ASSERT_TRUE(equality.EvaluateViolation(parameters, &violation));
    EXPECT_NEAR(violation, std::abs(x - 1.0), kTol) << x;
    ASSERT_TRUE(inequality.EvaluateViolation(parameters, &violation));
    EXPECT_NEAR(violation, std::max(0.0, x - 1.0), kTol) << x;
    double value = 0.0;
    ASSERT_TRUE(inequality.EvaluateConstraint(parameters, &value));
    EXPECT_NEAR(value, x - 1.0, kTol);
  }
}

// ---------------------------------------------------------------------------
// End-to-end augmented-Lagrangian loops.

// The objective residual sqrt(weight) (x - 3): cost 1/2 weight (x - 3)^2.
struct Objective {
  explicit Objective(double weight) : scale(std::sqrt(weight)) {}
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    residual[0] = T(scale) * (x[0] - T(3.0));
    return true;
  }
  double scale;
};

constexpr double kMultiplierTol = 1e-6;

struct LoopResult {
  double x;
  double multiplier;
  std::vector<double> multiplier_history;
};

// min 1/2 weight (x - 3)^2 subject to the constraint, by `updates` rounds of
// ceres::Solve and UpdateMultipliers at a fixed penalty rho.
LoopResult RunAugmentedLagrangian(double weight,
                                  ceres::CostFunction* constraint,
                                  ConstraintKind kind,
                                  double rho,
                                  int updates) {
  double x = 0.0;
  double penalty = rho;
  ceres::Problem problem;
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<Objective, 1, 1>(new Objective(weight)),
      nullptr,
      &x);
  auto* al = new AugmentedLagrangianCostFunction(constraint, kind, &penalty);
  problem.AddResidualBlock(al, nullptr, &x);  // owned by the problem

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.logging_type = ceres::SILENT;
  options.function_tolerance = 1e-16;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-16;
  options.max_num_iterations = 50;
  // The problem is linear least squares: a huge initial trust region makes
  // the first Levenberg-Marquardt step the exact Gauss-Newton step, so the
  // inner solves are exact and the outer rate is that of exact AL. They
  // resolve x only to ~1e-10 (a smaller step does not change the cost in
  // floating point), and y <- y + rho c amplifies that by rho: multipliers
  // are checked to 1e-6.
  options.initial_trust_region_radius = 1e14;

  LoopResult result;
  const double* parameters[] = {&x};
  for (int k = 0; k < updates; ++k) {
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    EXPECT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();
    EXPECT_TRUE(al->UpdateMultipliers(parameters));
    result.multiplier_history.push_back(al->multipliers()[0]);
  }
  result.x = x;
  result.multiplier = al->multipliers()[0];
  return result;
}

// min (x - 3)^2 s.t. x = 1. With the wrapper's convention (1/2 r^2 = y c +
// ...), the Lagrangian is (x - 3)^2 + y (x - 1); stationarity
// 2 (x - 3) + y = 0 at x = 1 gives y = 4. Each inner solve gives
// x = (6 + rho - y) / (2 + rho), so the multiplier error shrinks by
// 2 / (2 + rho) per update.
TEST(AugmentedLagrangianLoopTest, EqualityConvergesToMultiplierFour) {
  const double rho = 100.0;
  const LoopResult result = RunAugmentedLagrangian(
      2.0, NewLinearConstraint(1.0), ConstraintKind::kEquality, rho, 6);
  EXPECT_NEAR(result.x, 1.0, 1e-8);
  EXPECT_NEAR(result.multiplier, 4.0, kMultiplierTol);
  // First update: x = 106 / 102, y = rho (x - 1) = 400 / 102.
  EXPECT_NEAR(result.multiplier_history[0], 400.0 / 102.0, 1e-8);
  // Linear convergence at the predicted rate.
  int num_checked = 0;
  for (size_t k = 1; k < result.multiplier_history.size(); ++k) {
    const double before = 4.0 - result.multiplier_history[k - 1];
    const double after = 4.0 - result.multiplier_history[k];
    if (std::abs(after) < 1e-6) break;  // at the inner solve's resolution
    EXPECT_NEAR(after / before, 2.0 / (2.0 + rho), 1e-3) << "update " << k;
    ++num_checked;
  }
  EXPECT_GE(num_checked, 2);
}

// With cost 1/2 (x - 3)^2 (residual x - 3), stationarity x - 3 + y = 0 at
// x = 1 gives y = 2.
TEST(AugmentedLagrangianLoopTest, EqualityWithHalfSquaredObjective) {
  const LoopResult result = RunAugmentedLagrangian(
      1.0, NewLinearConstraint(1.0), ConstraintKind::kEquality, 50.0, 8);
  EXPECT_NEAR(result.x, 1.0, 1e-8);
  EXPECT_NEAR(result.multiplier, 2.0, kMultiplierTol);
}

// x = 5 lies above the unconstrained minimum: a negative multiplier,
// 2 (5 - 3) + y = 0, y = -4.
TEST(AugmentedLagrangianLoopTest, EqualityWithNegativeMultiplier) {
  const LoopResult result = RunAugmentedLagrangian(
      2.0, NewLinearConstraint(5.0), ConstraintKind::kEquality, 100.0, 6);
  EXPECT_NEAR(result.x, 5.0, 1e-8);
  EXPECT_NEAR(result.multiplier, -4.0, kMultiplierTol);
}

// x <= 1 (g = x - 1) is active: same solution as the equality, mu = 4.
TEST(AugmentedLagrangianLoopTest, ActiveInequality) {
  const LoopResult result = RunAugmentedLagrangian(
      2.0, NewLinearConstraint(1.0), ConstraintKind::kInequality, 100.0, 6);
  EXPECT_NEAR(result.x, 1.0, 1e-8);
  EXPECT_NEAR(result.multiplier, 4.0, kMultiplierTol);
  for (double mu : result.multiplier_history) EXPECT_GE(mu, 0.0);
}

// x <= 5 (g = x - 5) is inactive: the unconstrained minimum x = 3, mu = 0.
TEST(AugmentedLagrangianLoopTest, InactiveInequality) {
  const LoopResult result = RunAugmentedLagrangian(
      2.0, NewLinearConstraint(5.0), ConstraintKind::kInequality, 100.0, 3);
  EXPECT_NEAR(result.x, 3.0, 1e-8);
  for (double mu : result.multiplier_history) EXPECT_EQ(mu, 0.0);
}

// x >= 5, written g = -(x - 5) <= 0, is active: L = (x - 3)^2 + mu (5 - x),
// 2 (x - 3) - mu = 0 at x = 5, mu = 4 >= 0.
TEST(AugmentedLagrangianLoopTest, ActiveLowerBound) {
  const LoopResult result =
      RunAugmentedLagrangian(2.0,
                             NewLinearConstraint(5.0, -1.0),
                             ConstraintKind::kInequality,
                             100.0,
                             6);
  EXPECT_NEAR(result.x, 5.0, 1e-8);
  EXPECT_NEAR(result.multiplier, 4.0, kMultiplierTol);
}

}  // namespace
}  // namespace ceres_gait
