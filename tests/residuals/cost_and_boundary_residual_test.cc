// Tests of the cost and boundary residuals and their smooth helper:
// SoftPlus (an upper bound of max(x, 0) with the largest gap delta log 2 at
// x = 0, converging to max(x, 0) as delta -> 0, finite and exact at
// x / delta = +-1e4, derivative 1/2 at 0 and continuous there, checked with
// ceres::Jet); PositiveWorkCost<Hopper1D> (1/2 r^2 = w softplus(tau (u1 - u0))
// + eta / 2 against a hand computation, Jacobians checked with
// ceres::GradientChecker at random points and near zero power: work ~ delta,
// +-1e-8, exactly zero through tau = 0 and through u1 = u0, for delta =
// 1e-2, 1e-4, 1e-6 read through the pointer; finite Jacobians at zero and at
// large negative work); PeriodicState<Hopper1D> (zero for equal states, the
// differences otherwise, Jacobians); and TimeStepBounds ((h_min - h) / s and
// (h - h_max) / s, and inside an inequality AugmentedLagrangianCostFunction:
// zero residual and zero Jacobian strictly inside the bounds with zero
// multipliers, active outside, Jacobians checked away from the kink).
//
// The GradientChecker wrapper is tests/gradient_check.h: Ceres
// 2.1 differentiates with Ridders' method whose first step is
// 2^5 max(ridders_relative_initial_step_size, sqrt(eps)) for |x| <= 1, so
// the tests set a small initial step where the residual curves on a small
// scale (softplus curves on the scale delta in the work), and entries that
// differ only by round-off below 1e-10 are accepted.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "ceres/cost_function.h"
#include "ceres/gradient_checker.h"
#include "ceres/jet.h"
#include "ceres/manifold.h"
#include "ceres/numeric_diff_options.h"
#include "ceres_gait/models/hopper1d.h"
#include "ceres_gait/numerics/smooth_functions.h"
#include "ceres_gait/residuals/augmented_lagrangian_cost_function.h"
#include "ceres_gait/residuals/periodic_state.h"
#include "ceres_gait/residuals/positive_work_cost.h"
#include "ceres_gait/residuals/time_step_bounds.h"
#include "gtest/gtest.h"
#include "tests/gradient_check.h"

namespace ceres_gait {
namespace {

constexpr int kNumPoints = 8;

// Residuals and (row-major, block after block) Jacobians of `cost`.
struct Evaluation {
  bool ok = false;
  std::vector<double> residuals;
  std::vector<std::vector<double>> jacobians;
};

Evaluation Evaluate(const ceres::CostFunction& cost, const Blocks& blocks) {
  Evaluation evaluation;
  std::vector<const double*> parameter_ptrs;
  for (const auto& block : blocks) parameter_ptrs.push_back(block.data());
  evaluation.residuals.assign(cost.num_residuals(), 0.0);
  std::vector<double*> jacobian_ptrs;
  for (size_t i = 0; i < blocks.size(); ++i) {
    evaluation.jacobians.emplace_back(
        cost.num_residuals() * cost.parameter_block_sizes()[i], 0.0);
  }
  for (auto& jacobian : evaluation.jacobians) {
    jacobian_ptrs.push_back(jacobian.data());
  }
  evaluation.ok = cost.Evaluate(
      parameter_ptrs.data(), evaluation.residuals.data(), jacobian_ptrs.data());
  return evaluation;
}

bool AllFinite(const Evaluation& evaluation) {
  for (double r : evaluation.residuals) {
    if (!std::isfinite(r)) return false;
  }
  for (const auto& jacobian : evaluation.jacobians) {
    for (double j : jacobian) {
      if (!std::isfinite(j)) return false;
    }
  }
  return true;
}

// ---------------------------------------------------------------------------
// SoftPlus.

// Reference value delta log(1 + exp(x / delta)), written directly; for
// x / delta > 700 (where exp overflows) it equals x to double precision.
double ReferenceSoftPlus(double x, double delta) {
  const double ratio = x / delta;
  return ratio > 700.0 ? x : delta * std::log1p(std::exp(ratio));
}

TEST(SoftPlusTest, IsAnUpperBoundOfThePositivePart) {
  std::mt19937 rng(200);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (double delta : {1.0, 1e-2, 1e-4, 1e-6, 1e-9}) {
    for (int i = 0; i < 200; ++i) {
      // Both O(1) values and values on the scale of delta.
      const double x = i % 2 == 0 ? unit(rng) : 5.0 * delta * unit(rng);
      const double value = SoftPlus(x, delta);
      EXPECT_GE(value, std::max(x, 0.0)) << "x " << x << " delta " << delta;
      EXPECT_LE(value - std::max(x, 0.0), delta * std::log(2.0) * (1 + 1e-12))
          << "x " << x << " delta " << delta;
      if (std::abs(x / delta) < 30.0) {
        EXPECT_NEAR(value,
                    ReferenceSoftPlus(x, delta),
                    1e-14 * std::max(1.0, value / delta) * delta)
            << "x " << x << " delta " << delta;
      }
    }
  }
}

TEST(SoftPlusTest, GapAtZeroIsDeltaLogTwo) {
  for (double delta : {1.0, 0.3, 1e-2, 1e-6, 1e-12}) {
    EXPECT_NEAR(SoftPlus(0.0, delta), delta * std::log(2.0), 1e-15 * delta)
        << delta;
  }
}

TEST(SoftPlusTest, ConvergesToThePositivePart) {
  const std::vector<double> xs = {-1.0, -0.1, -1e-3, 0.0, 1e-3, 0.1, 1.0};
  double previous_gap = std::numeric_limits<double>::infinity();
  for (double delta = 1e-1; delta >= 1e-10; delta *= 0.1) {
    double gap = 0.0;
    for (double x : xs) {
      gap = std::max(gap, SoftPlus(x, delta) - std::max(x, 0.0));
    }
    // The largest gap is at x = 0 and shrinks linearly with delta.
    EXPECT_NEAR(gap, delta * std::log(2.0), 1e-15) << delta;
    EXPECT_LT(gap, previous_gap);
    previous_gap = gap;
  }
  EXPECT_LT(previous_gap, 1e-9);
}

TEST(SoftPlusTest, NoOverflowAtLargeRatios) {
  for (double delta : {1.0, 1e-3, 1e-8}) {
    const double large = 1e4 * delta;
    const double positive = SoftPlus(large, delta);
    const double negative = SoftPlus(-large, delta);
    EXPECT_TRUE(std::isfinite(positive)) << delta;
    EXPECT_TRUE(std::isfinite(negative)) << delta;
    // delta exp(-1e4) underflows: the exact values are x and 0.
    EXPECT_DOUBLE_EQ(positive, large) << delta;
    EXPECT_EQ(negative, 0.0) << delta;
    EXPECT_GE(negative, 0.0);
  }
  // Derivatives there are 1 and 0 (finite, no inf / inf).
  using Jet = ceres::Jet<double, 1>;
  const double delta = 1e-3;
  const Jet up = SoftPlus(Jet(1e4 * delta, 0), Jet(delta));
  const Jet down = SoftPlus(Jet(-1e4 * delta, 0), Jet(delta));
  EXPECT_TRUE(ceres::isfinite(up));
  EXPECT_TRUE(ceres::isfinite(down));
  EXPECT_DOUBLE_EQ(up.v[0], 1.0);
  EXPECT_EQ(down.v[0], 0.0);
}

TEST(SoftPlusTest, DerivativeIsContinuousAtZero) {
  using Jet = ceres::Jet<double, 1>;
  for (double delta : {1.0, 1e-2, 1e-6}) {
    const Jet at_zero = SoftPlus(Jet(0.0, 0), Jet(delta));
    EXPECT_NEAR(at_zero.a, delta * std::log(2.0), 1e-15 * delta);
    EXPECT_DOUBLE_EQ(at_zero.v[0], 0.5) << delta;
    // Either side of 0 (the two branches of the implementation): the
    // derivative is the logistic function sigma(x / delta) = 1/2 + x /
    // (4 delta) + O(x^3).
    for (double ratio : {1e-12, 1e-8, 1e-4}) {
      const double x = ratio * delta;
      const Jet right = SoftPlus(Jet(x, 0), Jet(delta));
      const Jet left = SoftPlus(Jet(-x, 0), Jet(delta));
      EXPECT_NEAR(right.v[0], 0.5 + 0.25 * ratio, 1e-12) << delta;
      EXPECT_NEAR(left.v[0], 0.5 - 0.25 * ratio, 1e-12) << delta;
      EXPECT_NEAR(right.v[0] + left.v[0], 1.0, 1e-15) << delta;
      EXPECT_NEAR(right.a - left.a, x, 1e-15 * delta) << delta;
    }
    // The derivative is sigma(x / delta) throughout.
    for (double ratio : {-20.0, -3.0, -0.5, 0.5, 3.0, 20.0}) {
      const Jet value = SoftPlus(Jet(ratio * delta, 0), Jet(delta));
      EXPECT_NEAR(value.v[0], 1.0 / (1.0 + std::exp(-ratio)), 1e-15) << ratio;
    }
  }
}

// ---------------------------------------------------------------------------
// PositiveWorkCost.

constexpr int kMotor = 2;  // u_l in q = (y, l, u_l)

// (q0, q1, tau) with the motor positions and the torque given, and y, l
// (which the cost does not read) drawn at random.
Blocks WorkPoint(double u0, double u1, double tau, std::mt19937* rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  return {{1.2 + 0.2 * unit(*rng), 1.0 + 0.1 * unit(*rng), u0},
          {1.2 + 0.2 * unit(*rng), 1.0 + 0.1 * unit(*rng), u1},
          {tau}};
}

TEST(PositiveWorkCostTest, HalfSquareIsWeightedSoftPlusOfTheWork) {
  std::mt19937 rng(201);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  ASSERT_EQ(Hopper1D::MotorCoordinates()[0], kMotor);
  double delta = 1e-2;
  for (double weight : {1.0, 0.4}) {
    for (double eta : {1e-10, 1e-6}) {
      std::unique_ptr<ceres::CostFunction> cost(
          PositiveWorkCost<Hopper1D>::Create(0, weight, &delta, eta));
      ASSERT_EQ(cost->num_residuals(), 1);
      ASSERT_EQ(cost->parameter_block_sizes(), (std::vector<int32_t>{3, 3, 1}));
      for (double d : {1e-1, 1e-2, 1e-4}) {
        delta = d;
        for (int point = 0; point < kNumPoints; ++point) {
          const double u0 = 0.3 * unit(rng);
          // Work from -5 delta to 5 delta, and O(1) work.
          const double du =
              point % 2 == 0 ? 5.0 * delta * unit(rng) : 0.3 * unit(rng);
          const double tau = point % 4 < 2 ? 1.0 : -0.7;
          const Blocks blocks = WorkPoint(u0, u0 + du, tau, &rng);
          const double work = tau * (blocks[1][kMotor] - blocks[0][kMotor]);
          const double expected =
              weight * ReferenceSoftPlus(work, delta) + 0.5 * eta;
          const Evaluation evaluation = Evaluate(*cost, blocks);
          ASSERT_TRUE(evaluation.ok);
          const double r = evaluation.residuals[0];
          EXPECT_GT(r, 0.0);
          EXPECT_NEAR(0.5 * r * r, expected, 1e-13 * (1.0 + expected))
              << "work " << work << " delta " << delta;
        }
      }
    }
  }
  // A hand-computed case: tau = 2, u0 = 0.1, u1 = 0.35, so work = 0.5;
  // delta = 0.5: softplus = 0.5 log(1 + e), w = 1, eta = 1e-10.
  delta = 0.5;
  std::unique_ptr<ceres::CostFunction> cost(
      PositiveWorkCost<Hopper1D>::Create(0, 1.0, &delta));
  const Blocks blocks = {{1.3, 1.0, 0.1}, {1.2, 0.9, 0.35}, {2.0}};
  const Evaluation evaluation = Evaluate(*cost, blocks);
  ASSERT_TRUE(evaluation.ok);
  const double r = evaluation.residuals[0];
  EXPECT_NEAR(
      0.5 * r * r, 0.5 * std::log(1.0 + std::exp(1.0)) + 0.5e-10, 1e-14);
  EXPECT_NEAR(r, std::sqrt(std::log(1.0 + std::exp(1.0)) + 1e-10), 1e-14);
  // dr/du1 = w tau sigma(work / delta) / r, dr/du0 = -dr/du1,
  // dr/dtau = w (u1 - u0) sigma / r; y and l do not enter.
  const double sigma = 1.0 / (1.0 + std::exp(-1.0));
  EXPECT_NEAR(evaluation.jacobians[1][kMotor], 2.0 * sigma / r, 1e-14);
  EXPECT_NEAR(evaluation.jacobians[0][kMotor], -2.0 * sigma / r, 1e-14);
  EXPECT_NEAR(evaluation.jacobians[2][0], 0.25 * sigma / r, 1e-14);
  for (int i : {0, 1}) {
    EXPECT_EQ(evaluation.jacobians[0][i], 0.0);
    EXPECT_EQ(evaluation.jacobians[1][i], 0.0);
  }
}

// Random points with O(1) positive work and with negative work down to
// -8 delta. Further out in the negative tail SoftPlus evaluates
// delta log(1 + exp(-|x| / delta)) without log1p, so its value is quantised
// (relative error 2e-9 at x / delta = -19, 1e-3 at -30, exactly 0 below
// about -37) while the Jet derivative stays exact: a numerical derivative
// there measures the quantisation, not the Jacobian (absolute error below
// delta * 1.2e-16; see JacobianFiniteAtZeroAndLargeNegativeWork for the
// tail).
TEST(PositiveWorkCostTest, GradientAtRandomPoints) {
  std::mt19937 rng(202);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> positive(0.05, 1.0);
  double delta = 1e-2;
  std::unique_ptr<ceres::CostFunction> cost(
      PositiveWorkCost<Hopper1D>::Create(0, 0.7, &delta));
  for (double d : {1e-1, 1e-2}) {
    delta = d;
    for (int point = 0; point < kNumPoints; ++point) {
      const double u0 = 0.3 * unit(rng);
      const double tau = (point % 2 == 0 ? 1.0 : -1.0) * 2.0 * positive(rng);
      const double work =
          point % 4 < 2 ? 0.5 * positive(rng) : -8.0 * delta * positive(rng);
      const Blocks blocks = WorkPoint(u0, u0 + work / tau, tau, &rng);
      // Steps well below delta / |tau| (softplus curves on the scale delta).
      EXPECT_TRUE(JacobiansCorrect(*cost, blocks, RiddersOptions(1e-3 * delta)))
          << "delta " << delta << " point " << point << " work " << work;
    }
  }
}

TEST(PositiveWorkCostTest, GradientNearZeroPower) {
  std::mt19937 rng(203);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double delta = 1e-2;
  std::unique_ptr<ceres::CostFunction> cost(
      PositiveWorkCost<Hopper1D>::Create(0, 1.0, &delta));
  for (double d : {1e-2, 1e-4, 1e-6}) {
    delta = d;  // read through the pointer at every evaluation
    // Ridders' first step is 32 * step in every parameter (|x| <= 1); the
    // work must change by much less than delta over it.
    const double tau = 0.5;
    const double span = 0.2;  // |u1 - u0| where tau is probed
    const ceres::NumericDiffOptions options =
        RiddersOptions(std::max(1e-3 * delta / std::max(tau, span), 1e-9));
    const std::string tag = "delta " + std::to_string(delta);
    for (int point = 0; point < kNumPoints; ++point) {
      const double u0 = 0.1 + 0.1 * unit(rng);
      // Work on the scale of delta, both signs.
      const double work = 3.0 * delta * unit(rng);
      EXPECT_TRUE(JacobiansCorrect(
          *cost, WorkPoint(u0, u0 + work / tau, tau, &rng), options))
          << tag << " work " << work;
      // Work +-1e-8.
      for (double tiny : {1e-8, -1e-8}) {
        EXPECT_TRUE(JacobiansCorrect(
            *cost, WorkPoint(u0, u0 + tiny / tau, tau, &rng), options))
            << tag << " work " << tiny;
      }
      // Exactly zero work through tau = 0 (u1 - u0 = O(0.1)).
      EXPECT_TRUE(JacobiansCorrect(
          *cost, WorkPoint(u0, u0 + span * unit(rng), 0.0, &rng), options))
          << tag << " tau = 0";
      // Exactly zero work through u1 = u0.
      EXPECT_TRUE(JacobiansCorrect(
          *cost, WorkPoint(u0, u0, tau * unit(rng), &rng), options))
          << tag << " u1 = u0";
    }
  }
}

TEST(PositiveWorkCostTest, JacobianFiniteAtZeroAndLargeNegativeWork) {
  std::mt19937 rng(204);
  double delta = 1e-6;
  const double eta = 1e-10;
  std::unique_ptr<ceres::CostFunction> cost(
      PositiveWorkCost<Hopper1D>::Create(0, 1.0, &delta, eta));
  for (double d : {1e-2, 1e-6}) {
    delta = d;
    // Work exactly 0: r = sqrt(2 delta log 2 + eta), dr/du1 = tau / (2 r).
    for (const Blocks& blocks : {WorkPoint(0.2, 0.2, 0.8, &rng),
                                 WorkPoint(0.1, -0.3, 0.0, &rng),
                                 WorkPoint(0.0, 0.0, 0.0, &rng)}) {
      const Evaluation evaluation = Evaluate(*cost, blocks);
      ASSERT_TRUE(evaluation.ok);
      EXPECT_TRUE(AllFinite(evaluation)) << delta;
      const double r = evaluation.residuals[0];
      EXPECT_NEAR(r, std::sqrt(2.0 * delta * std::log(2.0) + eta), 1e-12 * r);
      const double tau = blocks[2][0];
      const double du = blocks[1][kMotor] - blocks[0][kMotor];
      EXPECT_NEAR(evaluation.jacobians[1][kMotor], 0.5 * tau / r, 1e-12 / r);
      EXPECT_NEAR(evaluation.jacobians[2][0], 0.5 * du / r, 1e-12 / r);
    }
    // Large negative work (work / delta down to -1e6): softplus underflows
    // to 0, r = sqrt(eta), the Jacobian is (numerically) zero, not NaN.
    for (double work : {-1.0, -50.0 * delta, -1e4 * delta}) {
      const Evaluation evaluation =
          Evaluate(*cost, WorkPoint(0.0, 0.5, 2.0 * work, &rng));
      ASSERT_TRUE(evaluation.ok);
      EXPECT_TRUE(AllFinite(evaluation)) << "work " << work;
      EXPECT_GE(evaluation.residuals[0], std::sqrt(eta) * (1 - 1e-12));
      EXPECT_LT(evaluation.residuals[0], 1e-4);
      for (const auto& jacobian : evaluation.jacobians) {
        for (double entry : jacobian) EXPECT_LT(std::abs(entry), 1e-10);
      }
    }
  }
}

// ---------------------------------------------------------------------------
// PeriodicState.

TEST(PeriodicStateTest, ZeroForEqualStatesDifferencesOtherwise) {
  std::mt19937 rng(205);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::unique_ptr<ceres::CostFunction> cost(PeriodicState<Hopper1D>::Create());
  ASSERT_EQ(cost->num_residuals(), 6);
  ASSERT_EQ(cost->parameter_block_sizes(), (std::vector<int32_t>{3, 3, 3, 3}));
  for (int point = 0; point < kNumPoints; ++point) {
    const std::vector<double> q = {1.3 + unit(rng), unit(rng), unit(rng)};
    const std::vector<double> qd = {unit(rng), unit(rng), unit(rng)};
    const Evaluation equal = Evaluate(*cost, {q, qd, q, qd});
    ASSERT_TRUE(equal.ok);
    for (double r : equal.residuals) EXPECT_EQ(r, 0.0);

    const std::vector<double> q_last = {unit(rng), unit(rng), unit(rng)};
    const std::vector<double> qd_last = {unit(rng), unit(rng), unit(rng)};
    const Evaluation different = Evaluate(*cost, {q, qd, q_last, qd_last});
    ASSERT_TRUE(different.ok);
    for (int i = 0; i < 3; ++i) {
      EXPECT_DOUBLE_EQ(different.residuals[i], q_last[i] - q[i]);
      EXPECT_DOUBLE_EQ(different.residuals[3 + i], qd_last[i] - qd[i]);
    }
    // The Jacobians are -I / +I on the matching rows.
    for (int block = 0; block < 4; ++block) {
      const double sign = block < 2 ? -1.0 : 1.0;
      const int offset = block % 2 == 0 ? 0 : 3;
      for (int row = 0; row < 6; ++row) {
        for (int col = 0; col < 3; ++col) {
          EXPECT_EQ(different.jacobians[block][row * 3 + col],
                    row == offset + col ? sign : 0.0);
        }
      }
    }
  }
}

TEST(PeriodicStateTest, Gradient) {
  std::mt19937 rng(206);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::unique_ptr<ceres::CostFunction> cost(PeriodicState<Hopper1D>::Create());
  for (int point = 0; point < kNumPoints; ++point) {
    Blocks blocks(4);
    for (auto& block : blocks) block = {unit(rng), unit(rng), unit(rng)};
    EXPECT_TRUE(JacobiansCorrect(*cost, blocks, RiddersOptions(1e-3)))
        << "point " << point;
  }
}

// ---------------------------------------------------------------------------
// TimeStepBounds.

constexpr double kHMin = 0.01;
constexpr double kHMax = 0.2;
constexpr double kHScale = 0.06;

TEST(TimeStepBoundsTest, Values) {
  std::unique_ptr<ceres::CostFunction> cost(
      TimeStepBounds::Create(kHMin, kHMax, kHScale));
  ASSERT_EQ(cost->num_residuals(), 2);
  ASSERT_EQ(cost->parameter_block_sizes(), (std::vector<int32_t>{1}));
  for (double h : {0.001, 0.01, 0.06, 0.15, 0.2, 0.5}) {
    const Evaluation evaluation = Evaluate(*cost, {{h}});
    ASSERT_TRUE(evaluation.ok);
    EXPECT_NEAR(evaluation.residuals[0], (kHMin - h) / kHScale, 1e-13);
    EXPECT_NEAR(evaluation.residuals[1], (h - kHMax) / kHScale, 1e-13);
    EXPECT_NEAR(evaluation.jacobians[0][0], -1.0 / kHScale, 1e-13);
    EXPECT_NEAR(evaluation.jacobians[0][1], 1.0 / kHScale, 1e-13);
    // Both rows are <= 0 exactly inside [h_min, h_max].
    const bool inside = h >= kHMin && h <= kHMax;
    EXPECT_EQ(evaluation.residuals[0] <= 0.0 && evaluation.residuals[1] <= 0.0,
              inside)
        << h;
  }
}

TEST(TimeStepBoundsTest, InactiveInsideTheBoundsWithZeroMultipliers) {
  double rho = 1e3;
  AugmentedLagrangianCostFunction al(
      TimeStepBounds::Create(kHMin, kHMax, kHScale),
      ConstraintKind::kInequality,
      &rho);
  ASSERT_EQ(al.multipliers(), (std::vector<double>{0.0, 0.0}));
  for (double h : {0.0101, 0.02, 0.06, 0.1, 0.19, 0.1999}) {
    const Evaluation evaluation = Evaluate(al, {{h}});
    ASSERT_TRUE(evaluation.ok);
    EXPECT_EQ(evaluation.residuals[0], 0.0) << h;
    EXPECT_EQ(evaluation.residuals[1], 0.0) << h;
    EXPECT_EQ(evaluation.jacobians[0][0], 0.0) << h;
    EXPECT_EQ(evaluation.jacobians[0][1], 0.0) << h;
  }
}

TEST(TimeStepBoundsTest, ActiveOutsideTheBounds) {
  double rho = 1e3;
  AugmentedLagrangianCostFunction al(
      TimeStepBounds::Create(kHMin, kHMax, kHScale),
      ConstraintKind::kInequality,
      &rho);
  const double sqrt_rho = std::sqrt(rho);
  // Below h_min: row 0 active, row 1 inactive.
  for (double h : {0.0, 0.005, 0.0099}) {
    const Evaluation evaluation = Evaluate(al, {{h}});
    ASSERT_TRUE(evaluation.ok);
    EXPECT_NEAR(
        evaluation.residuals[0], sqrt_rho * (kHMin - h) / kHScale, 1e-12);
    EXPECT_GT(evaluation.residuals[0], 0.0);
    EXPECT_EQ(evaluation.residuals[1], 0.0);
    EXPECT_NEAR(evaluation.jacobians[0][0], -sqrt_rho / kHScale, 1e-10);
    EXPECT_EQ(evaluation.jacobians[0][1], 0.0);
  }
  // Above h_max: row 1 active.
  for (double h : {0.2001, 0.25, 1.0}) {
    const Evaluation evaluation = Evaluate(al, {{h}});
    ASSERT_TRUE(evaluation.ok);
    EXPECT_EQ(evaluation.residuals[0], 0.0);
    EXPECT_NEAR(
        evaluation.residuals[1], sqrt_rho * (h - kHMax) / kHScale, 1e-12);
    EXPECT_GT(evaluation.residuals[1], 0.0);
    EXPECT_EQ(evaluation.jacobians[0][0], 0.0);
    EXPECT_NEAR(evaluation.jacobians[0][1], sqrt_rho / kHScale, 1e-10);
  }
  // A positive multiplier activates a row inside the bounds once
  // g + mu / rho > 0, and its residual is sqrt(rho) (g + mu / rho).
  (*al.mutable_multipliers())[0] = 0.5 * rho;
  const double h = 0.03;  // g_0 = -1/3, g_0 + mu / rho = 1/6
  const Evaluation evaluation = Evaluate(al, {{h}});
  ASSERT_TRUE(evaluation.ok);
  EXPECT_NEAR(
      evaluation.residuals[0], sqrt_rho * ((kHMin - h) / kHScale + 0.5), 1e-12);
  EXPECT_EQ(evaluation.residuals[1], 0.0);
}

TEST(TimeStepBoundsTest, GradientAwayFromTheKink) {
  std::mt19937 rng(207);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::unique_ptr<ceres::CostFunction> bounds(
      TimeStepBounds::Create(kHMin, kHMax, kHScale));
  double rho = 1e2;
  AugmentedLagrangianCostFunction al(
      TimeStepBounds::Create(kHMin, kHMax, kHScale),
      ConstraintKind::kInequality,
      &rho);
  // Ridders' first step is 32 * 1e-4 = 3.2e-3 here: every point stays
  // >= 5e-3 from h_min and h_max (the kinks with zero multipliers).
  const ceres::NumericDiffOptions options = RiddersOptions(1e-4);
  for (int point = 0; point < kNumPoints; ++point) {
    const std::vector<double> hs = {
        kHMin + 5e-3 + (kHMax - kHMin - 1e-2) * unit(rng),  // inside
        kHMin - 5e-3 - 0.005 * unit(rng),                   // below
        kHMax + 5e-3 + 0.3 * unit(rng)};                    // above
    for (double h : hs) {
      EXPECT_TRUE(JacobiansCorrect(*bounds, {{h}}, options)) << h;
      EXPECT_TRUE(JacobiansCorrect(al, {{h}}, options)) << h;
    }
  }
  // With both rows active through their multipliers (far from the kinks).
  *al.mutable_multipliers() = {10.0 * rho, 10.0 * rho};
  for (double h : {0.03, 0.1, 0.18}) {
    EXPECT_TRUE(JacobiansCorrect(al, {{h}}, options)) << h;
    const Evaluation evaluation = Evaluate(al, {{h}});
    EXPECT_GT(evaluation.residuals[0], 0.0);
    EXPECT_GT(evaluation.residuals[1], 0.0);
  }
}

}  // namespace
}  // namespace ceres_gait
