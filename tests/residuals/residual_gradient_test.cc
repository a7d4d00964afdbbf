// Checks the Jacobians of every residual for Hopper1D against numerical
// differentiation with ceres::GradientChecker: BackwardEulerDynamics,
// PartialTrapezoidalDynamics (with the detected continuous-coordinate mask),
// ContactComplementarity (epsilon read through a pointer, probed at several
// epsilons 1e-2 .. 1e-8 near phi = 0 and lambda = 0, on the relaxed zero set
// and at random points), FixedValues<3>, and AugmentedLagrangianCostFunction
// wrapping each of them (equality with nonzero multipliers set through
// mutable_multipliers(), and inequality away from the kink of
// max(0, g + mu / rho)). Every check runs at several seeded random points
// with h in [0.02, 0.5] and O(1) values.
//
// Ceres 2.1's GradientChecker always differentiates with Ridders' method
// (DynamicNumericDiffCostFunction<..., RIDDERS>); its first step is
// 2^5 * ridders_relative_initial_step_size * |x|, i.e. 0.32 |x| by default,
// which is larger than h itself and than the curvature scale sqrt(epsilon) of
// the smoothed Fischer-Burmeister function. The tests therefore set a smaller
// ridders_relative_initial_step_size (the only option they change); the
// relative tolerance stays at 1e-6, with an absolute floor of 1e-10 only for
// entries that are structural zeros evaluated as round-off (see
// JacobiansCorrect). A self-check confirms that a wrong entry still fails.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "ceres/cost_function.h"
#include "ceres/gradient_checker.h"
#include "ceres/manifold.h"
#include "ceres/numeric_diff_options.h"
#include "ceres/sized_cost_function.h"
#include "ceres_gait/models/continuous_coordinates.h"
#include "ceres_gait/models/hopper1d.h"
#include "ceres_gait/residuals/augmented_lagrangian_cost_function.h"
#include "ceres_gait/residuals/backward_euler_dynamics.h"
#include "ceres_gait/residuals/contact_complementarity.h"
#include "ceres_gait/residuals/fixed_values.h"
#include "ceres_gait/residuals/partial_trapezoidal_dynamics.h"
#include "gtest/gtest.h"
#include "tests/gradient_check.h"

namespace ceres_gait {
namespace {

constexpr int kNumPoints = 8;

void ExpectJacobiansCorrect(const ceres::CostFunction& cost,
                            Blocks blocks,
                            const ceres::NumericDiffOptions& options,
                            const std::string& where) {
  EXPECT_TRUE(JacobiansCorrect(cost, std::move(blocks), options)) << where;
}

// The constraint values of `cost` at `blocks`.
std::vector<double> Values(const ceres::CostFunction& cost,
                           const Blocks& blocks) {
  std::vector<const double*> parameter_ptrs;
  for (const auto& block : blocks) parameter_ptrs.push_back(block.data());
  std::vector<double> values(cost.num_residuals());
  EXPECT_TRUE(cost.Evaluate(parameter_ptrs.data(), values.data(), nullptr));
  return values;
}

// One interval of the hopper: q_k, q'_k, q_{k+1}, q'_{k+1}, tau, lambda, h,
// with a consistent-ish pair so that the residuals are O(1) for every h.
Blocks DrawInterval(const Hopper1D& model, std::mt19937* rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> step(0.02, 0.5);
  const double h = step(*rng);
  const Vec<double, 3> q0 =
      model.SampleConfiguration({unit(*rng), unit(*rng), unit(*rng)});
  std::vector<double> qd0(3), q1(3), qd1(3);
  for (int i = 0; i < 3; ++i) {
    qd0[i] = unit(*rng);
    qd1[i] = qd0[i] + h * unit(*rng);
    q1[i] = q0[i] + h * (qd1[i] + 0.5 * unit(*rng));
  }
  return {{q0[0], q0[1], q0[2]},
          qd0,
          q1,
          qd1,
          {unit(*rng)},
          {1.0 + unit(*rng)},
          {h}};
}

// A configuration q = (y, l, u_l) with the given gap phi = y - l - r_foot.
std::vector<double> ConfigurationWithGap(const Hopper1D& model,
                                         double gap,
                                         std::mt19937* rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double l = model.parameters().l0 * (1.0 + 0.2 * unit(*rng));
  return {l + model.parameters().r_foot + gap, l, 0.2 * unit(*rng)};
}

// Sets the inequality multipliers so that every row of `al` is at least
// `margin` away from the kink of max(0, g + mu / rho): rows with
// g < -margin stay inactive (mu = 0), the others become active with
// g + mu / rho >= margin. Returns the number of inactive rows.
int PlaceAwayFromKink(const Blocks& blocks,
                      double rho,
                      double margin,
                      AugmentedLagrangianCostFunction* al) {
  const std::vector<double> g = Values(al->constraint(), blocks);
  int inactive = 0;
  for (size_t row = 0; row < g.size(); ++row) {
    double& mu = (*al->mutable_multipliers())[row];
    if (g[row] < -margin) {
      mu = 0.0;
      ++inactive;
    } else {
      mu = rho * std::max(0.0, margin - g[row]);
    }
  }
  return inactive;
}

// ---------------------------------------------------------------------------
// The check itself: a cost function with a wrong Jacobian entry fails it,
// also when the wrong entry is small.

class ScaledSquare : public ceres::SizedCostFunction<2, 2> {
 public:
  explicit ScaledSquare(double error) : error_(error) {}
  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    const double* x = parameters[0];
    residuals[0] = x[0] * x[0];
    residuals[1] = 1e-3 * x[0] * x[1];
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      jacobians[0][0] = 2.0 * x[0];
      jacobians[0][1] = 0.0;
      jacobians[0][2] = 1e-3 * x[1] * (1.0 + error_);
      jacobians[0][3] = 1e-3 * x[0];
    }
    return true;
  }

 private:
  double error_;
};

TEST(ResidualGradientTest, CheckerDetectsWrongJacobian) {
  const Blocks blocks = {{0.7, -1.3}};
  EXPECT_TRUE(
      JacobiansCorrect(ScaledSquare(0.0), blocks, RiddersOptions(1e-2)));
  EXPECT_FALSE(
      JacobiansCorrect(ScaledSquare(1e-4), blocks, RiddersOptions(1e-2)));
}

// ---------------------------------------------------------------------------
// Dynamics residuals.

TEST(ResidualGradientTest, BackwardEulerDynamics) {
  std::mt19937 rng(100);
  for (double zeta : {0.0, 0.2}) {
    Hopper1DParameters p;
    p.zeta_l = zeta;
    const Hopper1D model(p);
    std::unique_ptr<ceres::CostFunction> cost(
        BackwardEulerDynamics<Hopper1D>::Create(model));
    for (int point = 0; point < kNumPoints; ++point) {
      ExpectJacobiansCorrect(
          *cost,
          DrawInterval(model, &rng),
          RiddersOptions(1e-4),
          "zeta " + std::to_string(zeta) + " point " + std::to_string(point));
    }
  }
}

TEST(ResidualGradientTest, PartialTrapezoidalDynamics) {
  std::mt19937 rng(101);
  const Hopper1D model;
  const std::array<bool, 3> continuous = DetectContinuousCoordinates(model);
  ASSERT_TRUE(continuous[0] && !continuous[1] && continuous[2]);
  std::unique_ptr<ceres::CostFunction> cost(
      PartialTrapezoidalDynamics<Hopper1D>::Create(model, continuous));
  for (int point = 0; point < kNumPoints; ++point) {
    ExpectJacobiansCorrect(*cost,
                           DrawInterval(model, &rng),
                           RiddersOptions(1e-4),
                           "point " + std::to_string(point));
  }
  // Other masks exercise both branches on every coordinate.
  for (const std::array<bool, 3>& mask :
       {std::array<bool, 3>{false, false, false},
        std::array<bool, 3>{true, true, true}}) {
    std::unique_ptr<ceres::CostFunction> other(
        PartialTrapezoidalDynamics<Hopper1D>::Create(model, mask));
    for (int point = 0; point < 3; ++point) {
      ExpectJacobiansCorrect(*other,
                             DrawInterval(model, &rng),
                             RiddersOptions(1e-4),
                             "mask point " + std::to_string(point));
    }
  }
}

// ---------------------------------------------------------------------------
// Contact complementarity.

TEST(ResidualGradientTest, ContactComplementarityAtSeveralEpsilons) {
  std::mt19937 rng(102);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Hopper1D model;
  const double gap_scale = 0.1;
  double relaxation = 1e-2;
  std::unique_ptr<ceres::CostFunction> cost(
      ContactComplementarity<Hopper1D>::Create(model, &relaxation, gap_scale));
  for (double epsilon : {1e-2, 1e-4, 1e-6, 1e-8}) {
    relaxation = epsilon;  // read through the pointer at every evaluation
    // FB(phi / h0, lambda; epsilon / h0) curves on the scale
    // sqrt(epsilon / h0) in lambda and h0 sqrt(epsilon / h0) in phi; the
    // Ridders steps must start well below it.
    const double scale = std::sqrt(epsilon / gap_scale);
    const ceres::NumericDiffOptions options =
        RiddersOptions(1e-3 * gap_scale * scale);
    const std::string tag = "epsilon " + std::to_string(epsilon);
    for (int point = 0; point < kNumPoints; ++point) {
      // Near phi = 0 and lambda = 0 (inside the smoothed corner).
      ExpectJacobiansCorrect(
          *cost,
          {ConfigurationWithGap(model, gap_scale * scale * unit(rng), &rng),
           {scale * unit(rng)}},
          options,
          tag + " corner " + std::to_string(point));
      // On the relaxed zero set phi lambda = epsilon.
      const double gap = gap_scale * scale * std::exp(unit(rng));
      ExpectJacobiansCorrect(
          *cost,
          {ConfigurationWithGap(model, gap, &rng), {epsilon / gap}},
          options,
          tag + " zero set " + std::to_string(point));
      // Random O(1)-ish points, on and off the ground.
      ExpectJacobiansCorrect(
          *cost,
          {ConfigurationWithGap(model, 0.2 * unit(rng), &rng), {unit(rng)}},
          options,
          tag + " random " + std::to_string(point));
    }
  }
}

TEST(ResidualGradientTest, ContactComplementarityExactlyAtTheCorner) {
  const Hopper1D model;
  double relaxation = 1e-6;
  std::unique_ptr<ceres::CostFunction> cost(
      ContactComplementarity<Hopper1D>::Create(model, &relaxation, 0.05));
  const Vec<double, 3> nominal = model.NominalConfiguration();
  ExpectJacobiansCorrect(*cost,
                         {{nominal[0], nominal[1], nominal[2]}, {0.0}},
                         RiddersOptions(1e-7),
                         "phi = lambda = 0");
}

// ---------------------------------------------------------------------------
// Boundary conditions.

TEST(ResidualGradientTest, FixedValues) {
  std::mt19937 rng(103);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::unique_ptr<ceres::CostFunction> cost(
      FixedValues<3>::Create({{0, 1.3}, {1, 1.0}}));
  std::unique_ptr<ceres::CostFunction> single(
      FixedValues<3>::Create({{2, -0.5}}));
  for (int point = 0; point < kNumPoints; ++point) {
    const std::vector<double> x = {unit(rng), unit(rng), unit(rng)};
    ExpectJacobiansCorrect(
        *cost, {x}, RiddersOptions(1e-2), "point " + std::to_string(point));
    ExpectJacobiansCorrect(*single,
                           {x},
                           RiddersOptions(1e-2),
                           "single point " + std::to_string(point));
  }
}

// ---------------------------------------------------------------------------
// Augmented-Lagrangian wrappers.

// Every residual of the hopper as a constraint, with a point generator.
struct ConstraintCase {
  std::string name;
  std::function<ceres::CostFunction*()> create;
  std::function<Blocks(std::mt19937*)> draw;
  double initial_step;
};

std::vector<ConstraintCase> ConstraintCases(const Hopper1D& model,
                                            const double* relaxation) {
  const std::array<bool, 3> continuous = DetectContinuousCoordinates(model);
  auto draw_interval = [model](std::mt19937* rng) {
    return DrawInterval(model, rng);
  };
  auto draw_contact = [model](std::mt19937* rng) {
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const std::vector<double> q =
        ConfigurationWithGap(model, 0.1 * unit(*rng), rng);
    return Blocks{q, {0.5 * (1.0 + unit(*rng))}};
  };
  auto draw_state = [](std::mt19937* rng) {
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    return Blocks{{unit(*rng), unit(*rng), unit(*rng)}};
  };
  return {
      {"BackwardEulerDynamics",
       [model] { return BackwardEulerDynamics<Hopper1D>::Create(model); },
       draw_interval,
       1e-4},
      {"PartialTrapezoidalDynamics",
       [model, continuous] {
         return PartialTrapezoidalDynamics<Hopper1D>::Create(model, continuous);
       },
       draw_interval,
       1e-4},
      {"ContactComplementarity",
       [model, relaxation] {
         return ContactComplementarity<Hopper1D>::Create(
             model, relaxation, 0.1);
       },
       draw_contact,
       1e-4},
      {"FixedValues",
       [] {
         return FixedValues<3>::Create({{0, 1.3}, {1, -0.2}, {2, 0.4}});
       },
       draw_state,
       1e-3},
  };
}

TEST(ResidualGradientTest, AugmentedLagrangianEquality) {
  std::mt19937 rng(104);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Hopper1D model;
  double relaxation = 1e-3;
  double rho = 10.0;
  for (const ConstraintCase& c : ConstraintCases(model, &relaxation)) {
    AugmentedLagrangianCostFunction al(
        c.create(), ConstraintKind::kEquality, &rho);
    for (int point = 0; point < kNumPoints; ++point) {
      for (double& y : *al.mutable_multipliers()) y = 5.0 * unit(rng);
      rho = point % 2 == 0 ? 10.0 : 0.5;
      const Blocks blocks = c.draw(&rng);
      ExpectJacobiansCorrect(al,
                             blocks,
                             RiddersOptions(c.initial_step),
                             c.name + " point " + std::to_string(point));
      // The wrapper's Jacobian is sqrt(rho) times the constraint's, and its
      // residual sqrt(rho) (c + y / rho).
      const std::vector<double> values = Values(al.constraint(), blocks);
      const std::vector<double> residuals = Values(al, blocks);
      for (size_t row = 0; row < values.size(); ++row) {
        const double expected =
            std::sqrt(rho) * (values[row] + al.multipliers()[row] / rho);
        EXPECT_NEAR(residuals[row], expected, 1e-12 * (1 + std::abs(expected)))
            << c.name << " row " << row;
      }
    }
  }
}

TEST(ResidualGradientTest, AugmentedLagrangianInequality) {
  std::mt19937 rng(105);
  const Hopper1D model;
  double relaxation = 1e-3;
  double rho = 10.0;
  const double margin = 0.5;
  for (const ConstraintCase& c : ConstraintCases(model, &relaxation)) {
    AugmentedLagrangianCostFunction al(
        c.create(), ConstraintKind::kInequality, &rho);
    for (int point = 0; point < kNumPoints; ++point) {
      const Blocks blocks = c.draw(&rng);
      PlaceAwayFromKink(blocks, rho, margin, &al);
      ExpectJacobiansCorrect(al,
                             blocks,
                             RiddersOptions(c.initial_step),
                             c.name + " point " + std::to_string(point));
    }
  }
}

// Both sides of the kink on one block: FixedValues with one row far inside
// the feasible set and one far outside.
TEST(ResidualGradientTest, AugmentedLagrangianInequalityMixedRows) {
  std::mt19937 rng(106);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double rho = 4.0;
  AugmentedLagrangianCostFunction al(
      FixedValues<3>::Create({{0, 2.0}, {1, -2.0}}),
      ConstraintKind::kInequality,
      &rho);
  for (int point = 0; point < kNumPoints; ++point) {
    // g_0 = x_0 - 2 < -1 (inactive), g_1 = x_1 + 2 > 1 (active).
    const Blocks blocks = {{0.5 * unit(rng), 0.5 * unit(rng), unit(rng)}};
    EXPECT_EQ(PlaceAwayFromKink(blocks, rho, 0.5, &al), 1);
    ExpectJacobiansCorrect(
        al, blocks, RiddersOptions(1e-3), "point " + std::to_string(point));
    const std::vector<double> residuals = Values(al, blocks);
    EXPECT_EQ(residuals[0], 0.0);
    EXPECT_GT(residuals[1], 0.0);
  }
}

}  // namespace
}  // namespace ceres_gait
