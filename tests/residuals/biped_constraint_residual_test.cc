// The constraint residuals of the biped gait problem on the planar biped:
// the linear friction cone, the banded no-slip condition, the mirrored
// half-stride boundary, the full-stride boundary and the actuator limits.
// ceres::GradientChecker at random points, the values that define each
// constraint (zero crossings, the band floor, the exact zero of a mirrored
// state, the sign inside and outside a box), and one of each evaluated through
// the augmented-Lagrangian wrapper.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "ceres_gait/models/planar_biped.h"
#include "ceres_gait/residuals/augmented_lagrangian_cost_function.h"
#include "ceres_gait/residuals/coordinate_limits.h"
#include "ceres_gait/residuals/friction_cone.h"
#include "ceres_gait/residuals/mirrored_periodicity.h"
#include "ceres_gait/residuals/no_slip.h"
#include "ceres_gait/residuals/stride_periodicity.h"
#include "gtest/gtest.h"
#include "tests/biped_sampling.h"
#include "tests/gradient_check.h"

namespace ceres_gait {
namespace {

constexpr int kN = PlanarBiped::kNumCoordinates;
constexpr int kF = PlanarBiped::kNumContactForces;
constexpr int kNumPoints = 4;
constexpr double kBandFloor = 3e-7;
const double kQuarterPi = std::atan(1.0);

// Evaluates `cost` (values only) at `blocks`.
std::vector<double> Evaluate(const ceres::CostFunction& cost,
                             const Blocks& blocks) {
  std::vector<const double*> ptrs;
  for (const std::vector<double>& block : blocks) ptrs.push_back(block.data());
  std::vector<double> residuals(cost.num_residuals());
  EXPECT_TRUE(cost.Evaluate(ptrs.data(), residuals.data(), nullptr));
  return residuals;
}

class BipedConstraints : public BipedSampling {
 protected:
  BipedConstraints() : BipedSampling(20141002) {}
  static std::unique_ptr<ceres::CostFunction> NewActuatorLimits() {
    using Limits = CoordinateLimits<kN>;
    return std::unique_ptr<ceres::CostFunction>(Limits::Create({
        {PlanarBiped::HipMotorIndex(0), 0.0, kQuarterPi},
        {PlanarBiped::LegMotorIndex(0), 0.0, 0.15},
        {PlanarBiped::HipMotorIndex(1), 0.0, kQuarterPi},
        {PlanarBiped::LegMotorIndex(1), 0.0, 0.15},
    }));
  }
};

// ---------------------------------------------------------------- gradients

TEST_F(BipedConstraints, GradientsOfAllFour) {
  double relaxation = 1e-3;
  std::unique_ptr<ceres::CostFunction> friction(
      FrictionCone<PlanarBiped>::Create(model_.parameters().mu));
  std::unique_ptr<ceres::CostFunction> no_slip(
      NoSlip<PlanarBiped>::Create(model_, &relaxation, kBandFloor));
  std::unique_ptr<ceres::CostFunction> mirrored(
      MirroredPeriodicity<PlanarBiped>::Create(
          0.3, 40, PlanarBiped::AlphaIndex(0), PlanarBiped::AlphaIndex(1)));
  std::unique_ptr<ceres::CostFunction> limits = NewActuatorLimits();
  for (int point = 0; point < kNumPoints; ++point) {
    EXPECT_TRUE(JacobiansCorrect(*friction,
                                 {RandomVector(kF, 1.0)},
                                 RiddersOptions(kBipedStep),
                                 kBipedRoundOff))
        << "friction cone, point " << point;
    EXPECT_TRUE(JacobiansCorrect(
        *no_slip,
        {RandomState(0.05), RandomVector(kN, 0.5), RandomVector(kF, 1.0)},
        RiddersOptions(kBipedStep),
        kBipedRoundOff))
        << "no slip, point " << point;
    EXPECT_TRUE(JacobiansCorrect(*mirrored,
                                 {RandomState(0.05),
                                  RandomVector(kN, 0.5),
                                  RandomState(0.05),
                                  RandomVector(kN, 0.5),
                                  {0.03 + 0.01 * point}},
                                 RiddersOptions(kBipedStep),
                                 kBipedRoundOff))
        << "mirrored periodicity, point " << point;
    EXPECT_TRUE(JacobiansCorrect(*limits,
                                 {RandomState(0.05)},
                                 RiddersOptions(kBipedStep),
                                 kBipedRoundOff))
        << "coordinate limits, point " << point;
  }
}

// ------------------------------------------------------------ friction cone

TEST_F(BipedConstraints, FrictionConeCrossesZeroOnTheConeEdges) {
  const double mu = 0.8;
  std::unique_ptr<ceres::CostFunction> friction(
      FrictionCone<PlanarBiped>::Create(mu));
  ASSERT_EQ(friction->num_residuals(), 4);
  // lambda = (lambda_xL, lambda_yL, lambda_xR, lambda_yR): L on the + edge,
  // R on the - edge.
  const double yl = 1.25, yr = 0.5;
  std::vector<double> r = Evaluate(*friction, {{mu * yl, yl, -mu * yr, yr}});
  EXPECT_NEAR(r[0], 0.0, 1e-15);
  EXPECT_NEAR(r[1], -2.0 * mu * yl, 1e-15);
  EXPECT_NEAR(r[2], -2.0 * mu * yr, 1e-15);
  EXPECT_NEAR(r[3], 0.0, 1e-15);
  // Just outside each edge: positive; just inside: negative.
  const double d = 1e-3;
  r = Evaluate(*friction, {{mu * yl + d, yl, -mu * yr - d, yr}});
  EXPECT_GT(r[0], 0.0);
  EXPECT_GT(r[3], 0.0);
  EXPECT_NEAR(r[0], d, 1e-14);
  EXPECT_NEAR(r[3], d, 1e-14);
  r = Evaluate(*friction, {{mu * yl - d, yl, -mu * yr + d, yr}});
  EXPECT_LT(r[0], 0.0);
  EXPECT_LT(r[3], 0.0);
  // Zero force is on the boundary of every half-plane.
  r = Evaluate(*friction, {{0.0, 0.0, 0.0, 0.0}});
  for (double value : r) EXPECT_EQ(value, 0.0);
}

// ------------------------------------------------------------------ no slip

TEST_F(BipedConstraints, NoSlipIsTheBandedSlipWithAFloor) {
  double relaxation = 1e-3;
  std::unique_ptr<ceres::CostFunction> no_slip(
      NoSlip<PlanarBiped>::Create(model_, &relaxation, kBandFloor));
  ASSERT_EQ(no_slip->num_residuals(), 4);
  for (int point = 0; point < kNumPoints; ++point) {
    const Blocks blocks = {
        RandomState(0.05), RandomVector(kN, 0.5), RandomVector(kF, 1.0)};
    const Vec<double, kN> q = ConstVecMap<double, kN>(blocks[0].data());
    const Vec<double, kN> qd = ConstVecMap<double, kN>(blocks[1].data());
    const Vec<double, kF> psi = model_.ContactJacobian(q) * qd;
    for (double epsilon : {1e-3, 1e-9}) {
      relaxation = epsilon;
      const double band = epsilon > kBandFloor ? epsilon : kBandFloor;
      const std::vector<double> r = Evaluate(*no_slip, blocks);
      for (int foot = 0; foot < 2; ++foot) {
        const double slip = psi[PlanarBiped::TangentialForceIndex(foot)] *
                            blocks[2][PlanarBiped::NormalForceIndex(foot)];
        EXPECT_NEAR(r[2 * foot], slip - band, 1e-14)
            << "epsilon " << epsilon << ", foot " << foot;
        EXPECT_NEAR(r[2 * foot + 1], -slip - band, 1e-14)
            << "epsilon " << epsilon << ", foot " << foot;
        // The two rows always sum to -2 b: the band is read per evaluation.
        EXPECT_NEAR(r[2 * foot] + r[2 * foot + 1], -2.0 * band, 1e-14);
      }
    }
  }
}

TEST_F(BipedConstraints, NoSlipUsesTheRollingFootVelocity) {
  // Standing straight (theta = 0), only x' and alpha_L' moving: the left
  // contact point moves at x' + (l + r_foot) alpha_L'.
  double relaxation = 1e-9;
  std::unique_ptr<ceres::CostFunction> no_slip(
      NoSlip<PlanarBiped>::Create(model_, &relaxation, kBandFloor));
  const Vec<double, kN> q = model_.NominalConfiguration();
  std::vector<double> qd(kN, 0.0);
  qd[PlanarBiped::kX] = 0.5;
  qd[PlanarBiped::AlphaIndex(0)] = 0.25;
  const double lambda_y = 2.0;
  const std::vector<double> r =
      Evaluate(*no_slip,
               {std::vector<double>(q.data(), q.data() + kN),
                qd,
                {0.0, lambda_y, 0.0, lambda_y}});
  const double p_l = model_.parameters().l0 + model_.parameters().r_foot;
  const double slip_left = (0.5 + p_l * 0.25) * lambda_y;
  const double slip_right = 0.5 * lambda_y;
  EXPECT_NEAR(r[0], slip_left - kBandFloor, 1e-14);
  EXPECT_NEAR(r[1], -slip_left - kBandFloor, 1e-14);
  EXPECT_NEAR(r[2], slip_right - kBandFloor, 1e-14);
  EXPECT_NEAR(r[3], -slip_right - kBandFloor, 1e-14);
}

// ---------------------------------------------------- mirrored periodicity

TEST_F(BipedConstraints, MirroredPeriodicityVanishesOnAMirroredHalfStride) {
  // Exactly representable: v (N - 1) h = 0.75 * 32 * 0.03125 = 0.75.
  const double v = 0.75, h = 0.03125;
  const int num_knots = 33;
  const int left = PlanarBiped::AlphaIndex(0);
  const int right = PlanarBiped::AlphaIndex(1);
  std::unique_ptr<ceres::CostFunction> mirrored(
      MirroredPeriodicity<PlanarBiped>::Create(v, num_knots, left, right));
  ASSERT_EQ(mirrored->num_residuals(), 2 * kN + 1);

  std::vector<double> q_first = RandomState(0.05);
  q_first[PlanarBiped::kX] = 0.25;
  q_first[right] = q_first[left];  // then alpha_L(last) = alpha_R(last)
  const std::vector<double> qd_first = RandomVector(kN, 0.5);
  const Vec<double, kN> q_mirror = PlanarBiped::Mirror(
      Vec<double, kN>(ConstVecMap<double, kN>(q_first.data())));
  const Vec<double, kN> qd_mirror = PlanarBiped::Mirror(
      Vec<double, kN>(ConstVecMap<double, kN>(qd_first.data())));
  std::vector<double> q_last(q_mirror.data(), q_mirror.data() + kN);
  std::vector<double> qd_last(qd_mirror.data(), qd_mirror.data() + kN);
  q_last[PlanarBiped::kX] = 1.0;  // x_first + v (N - 1) h
  const Blocks blocks = {q_first, qd_first, q_last, qd_last, {h}};
  const std::vector<double> base = Evaluate(*mirrored, blocks);
  for (int row = 0; row < mirrored->num_residuals(); ++row) {
    EXPECT_EQ(base[row], 0.0) << "row " << row;
  }

  // Each row responds, with unit slope, to its own entry of the last knot;
  // alpha_L and alpha_R also move the angle row.
  const double delta = 0.125;
  const int angle_row = 2 * kN;
  for (int block = 2; block <= 3; ++block) {
    for (int j = 0; j < kN; ++j) {
      Blocks perturbed = blocks;
      perturbed[block][j] += delta;
      const std::vector<double> r = Evaluate(*mirrored, perturbed);
      std::vector<double> expected(r.size(), 0.0);
      if (block == 2) {
        expected[j == 0 ? 2 * kN - 1 : j - 1] = delta;
        if (j == left) expected[angle_row] = delta;
        if (j == right) expected[angle_row] = -delta;
      } else {
        expected[kN - 1 + j] = delta;
      }
      for (size_t row = 0; row < r.size(); ++row) {
        EXPECT_NEAR(r[row], expected[row], 1e-15)
            << "block " << block << ", entry " << j << ", row " << row;
      }
    }
  }
  // The time step enters only the distance row.
  Blocks longer = blocks;
  longer[4][0] = 2.0 * h;
  const std::vector<double> r = Evaluate(*mirrored, longer);
  for (size_t row = 0; row < r.size(); ++row) {
    EXPECT_NEAR(r[row], row == 2 * kN - 1 ? -0.75 : 0.0, 1e-15) << row;
  }
  // Perturbing the first knot moves its mirrored rows with slope -1.
  Blocks first = blocks;
  first[0][left] += delta;  // mirrored into alpha_R
  const std::vector<double> rf = Evaluate(*mirrored, first);
  EXPECT_NEAR(rf[right - 1], -delta, 1e-15);
  EXPECT_NEAR(rf[left - 1], 0.0, 1e-15);
}

// ------------------------------------------------------- stride periodicity

TEST_F(BipedConstraints, StridePeriodicityVanishesOnAnAdvancedFullStride) {
  // Exactly representable: v (N - 1) h = 0.75 * 32 * 0.03125 = 0.75.
  const double v = 0.75, h = 0.03125;
  std::unique_ptr<ceres::CostFunction> stride(
      StridePeriodicity<PlanarBiped>::Create(v, 33));
  ASSERT_EQ(stride->num_residuals(), 2 * kN);
  std::vector<double> q_first = RandomState(0.05);
  q_first[PlanarBiped::kX] = 0.25;
  const std::vector<double> qd_first = RandomVector(kN, 0.5);
  std::vector<double> q_last = q_first;  // no mirror
  q_last[PlanarBiped::kX] = 1.0;         // x_first + v (N - 1) h
  const Blocks blocks = {q_first, qd_first, q_last, qd_first, {h}};
  for (double r : Evaluate(*stride, blocks)) EXPECT_EQ(r, 0.0);
  // Each row responds, with unit slope, to its own entry of the last knot,
  // and with slope -1 to the same entry of the first.
  const double delta = 0.125;
  for (int block = 0; block <= 3; ++block) {
    for (int j = 0; j < kN; ++j) {
      Blocks perturbed = blocks;
      perturbed[block][j] += delta;
      const std::vector<double> r = Evaluate(*stride, perturbed);
      std::vector<double> expected(r.size(), 0.0);
      const double slope = block >= 2 ? delta : -delta;
      if (block % 2 == 0) {
        expected[j == 0 ? 2 * kN - 1 : j - 1] = slope;
      } else {
        expected[kN - 1 + j] = slope;
      }
      for (size_t row = 0; row < r.size(); ++row) {
        EXPECT_NEAR(r[row], expected[row], 1e-15)
            << "block " << block << ", entry " << j << ", row " << row;
      }
    }
  }
  // The time step enters only the distance row.
  Blocks longer = blocks;
  longer[4][0] = 2.0 * h;
  const std::vector<double> r = Evaluate(*stride, longer);
  for (size_t row = 0; row < r.size(); ++row) {
    EXPECT_NEAR(r[row], row == 2 * kN - 1 ? -0.75 : 0.0, 1e-15) << row;
  }
  for (int point = 0; point < kNumPoints; ++point) {
    EXPECT_TRUE(JacobiansCorrect(*stride,
                                 {RandomState(0.05),
                                  RandomVector(kN, 0.5),
                                  RandomState(0.05),
                                  RandomVector(kN, 0.5),
                                  {0.03 + 0.01 * point}},
                                 RiddersOptions(kBipedStep),
                                 kBipedRoundOff))
        << "stride periodicity, point " << point;
  }
}

TEST_F(BipedConstraints, MirroredPeriodicityWithoutTheAngleRow) {
  std::unique_ptr<ceres::CostFunction> mirrored(
      MirroredPeriodicity<PlanarBiped>::Create(0.3, 40, -1, -1));
  EXPECT_EQ(mirrored->num_residuals(), 2 * kN);
  EXPECT_TRUE(JacobiansCorrect(*mirrored,
                               {RandomState(0.05),
                                RandomVector(kN, 0.5),
                                RandomState(0.05),
                                RandomVector(kN, 0.5),
                                {0.04}},
                               RiddersOptions(kBipedStep),
                               kBipedRoundOff));
}

// --------------------------------------------------------- coordinate limits

TEST_F(BipedConstraints, CoordinateLimitsSignInsideAndOutside) {
  std::unique_ptr<ceres::CostFunction> limits(CoordinateLimits<kN>::Create(
      {{PlanarBiped::HipMotorIndex(0), 0.0, kQuarterPi},
       {PlanarBiped::LegMotorIndex(1), 0.05, 0.15}}));
  ASSERT_EQ(limits->num_residuals(), 4);
  std::vector<double> q(kN, 0.0);
  const int ua = PlanarBiped::HipMotorIndex(0);
  const int ul = PlanarBiped::LegMotorIndex(1);

  // At the centres: -limit on both rows.
  q[ul] = 0.05;
  std::vector<double> r = Evaluate(*limits, {q});
  EXPECT_NEAR(r[0], -kQuarterPi, 1e-15);
  EXPECT_NEAR(r[1], -kQuarterPi, 1e-15);
  EXPECT_NEAR(r[2], -0.15, 1e-15);
  EXPECT_NEAR(r[3], -0.15, 1e-15);

  // Inside: all <= 0.
  q[ua] = 0.7;
  q[ul] = 0.05 - 0.14;
  r = Evaluate(*limits, {q});
  for (double value : r) EXPECT_LE(value, 0.0);

  // On the edges: zero on the active row.
  q[ua] = -kQuarterPi;
  q[ul] = 0.2;
  r = Evaluate(*limits, {q});
  EXPECT_NEAR(r[1], 0.0, 1e-15);
  EXPECT_NEAR(r[2], 0.0, 1e-15);

  // Outside: the violated row is positive, by the excess.
  q[ua] = kQuarterPi + 0.1;
  q[ul] = 0.05 - 0.15 - 0.02;
  r = Evaluate(*limits, {q});
  EXPECT_NEAR(r[0], 0.1, 1e-14);
  EXPECT_LT(r[1], 0.0);
  EXPECT_LT(r[2], 0.0);
  EXPECT_NEAR(r[3], 0.02, 1e-14);

  // Entries that are not limited do not matter.
  q[PlanarBiped::kX] = 100.0;
  EXPECT_EQ(Evaluate(*limits, {q}), r);
}

// ------------------------------------------------- augmented-Lagrangian use

// Evaluates `wrapped` with Jacobians and checks r = sqrt(rho) c (equality)
// or sqrt(rho) max(0, g) (inequality) at zero multipliers, row by row
// against the inner constraint, with finite Jacobians that vanish on the
// inactive inequality rows.
void ExpectWrapperEvaluates(const AugmentedLagrangianCostFunction& wrapped,
                            double rho,
                            const Blocks& blocks) {
  std::vector<const double*> ptrs;
  for (const std::vector<double>& block : blocks) ptrs.push_back(block.data());
  const int m = wrapped.num_residuals();
  const std::vector<int32_t>& sizes = wrapped.parameter_block_sizes();
  ASSERT_EQ(sizes.size(), blocks.size());
  std::vector<double> values(m);
  ASSERT_TRUE(wrapped.EvaluateConstraint(ptrs.data(), values.data()));
  std::vector<double> residuals(m);
  std::vector<std::vector<double>> jacobians(sizes.size());
  std::vector<double*> jacobian_ptrs;
  for (size_t k = 0; k < sizes.size(); ++k) {
    jacobians[k].assign(m * sizes[k], 0.0);
    jacobian_ptrs.push_back(jacobians[k].data());
  }
  ASSERT_TRUE(
      wrapped.Evaluate(ptrs.data(), residuals.data(), jacobian_ptrs.data()));
  const bool equality = wrapped.kind() == ConstraintKind::kEquality;
  for (int row = 0; row < m; ++row) {
    const double expected =
        std::sqrt(rho) * (equality || values[row] > 0.0 ? values[row] : 0.0);
    EXPECT_NEAR(residuals[row], expected, 1e-12 * (1.0 + std::abs(expected)))
        << "row " << row;
    for (size_t k = 0; k < sizes.size(); ++k) {
      for (int col = 0; col < sizes[k]; ++col) {
        const double entry = jacobians[k][row * sizes[k] + col];
        EXPECT_TRUE(std::isfinite(entry));
        if (!equality && values[row] <= 0.0) {
          EXPECT_EQ(entry, 0.0);
        }
      }
    }
  }
  std::vector<double> violations(m);
  ASSERT_TRUE(wrapped.EvaluateViolation(ptrs.data(), violations.data()));
  for (int row = 0; row < m; ++row) {
    EXPECT_EQ(violations[row],
              equality ? std::abs(values[row]) : std::max(0.0, values[row]));
  }
}

TEST_F(BipedConstraints, EachEvaluatesInsideTheAugmentedLagrangianWrapper) {
  double rho = 10;
  double relaxation = 1e-3;
  AugmentedLagrangianCostFunction friction(
      FrictionCone<PlanarBiped>::Create(model_.parameters().mu),
      ConstraintKind::kInequality,
      &rho);
  AugmentedLagrangianCostFunction no_slip(
      NoSlip<PlanarBiped>::Create(model_, &relaxation, kBandFloor),
      ConstraintKind::kInequality,
      &rho);
  AugmentedLagrangianCostFunction mirrored(
      MirroredPeriodicity<PlanarBiped>::Create(
          0.3, 40, PlanarBiped::AlphaIndex(0), PlanarBiped::AlphaIndex(1)),
      ConstraintKind::kEquality,
      &rho);
  AugmentedLagrangianCostFunction limits(
      NewActuatorLimits().release(), ConstraintKind::kInequality, &rho);
  EXPECT_EQ(friction.num_residuals(), 4);
  EXPECT_EQ(no_slip.num_residuals(), 4);
  EXPECT_EQ(mirrored.num_residuals(), 2 * kN + 1);
  EXPECT_EQ(limits.num_residuals(), 8);
  // A friction force outside the left cone and inside the right one.
  ExpectWrapperEvaluates(friction, rho, {{1.5, 1.0, 0.1, 1.0}});
  ExpectWrapperEvaluates(
      no_slip,
      rho,
      {RandomState(0.05), RandomVector(kN, 0.5), RandomVector(kF, 1.0)});
  ExpectWrapperEvaluates(mirrored,
                         rho,
                         {RandomState(0.05),
                          RandomVector(kN, 0.5),
                          RandomState(0.05),
                          RandomVector(kN, 0.5),
                          {0.03}});
  std::vector<double> q = RandomState(0.0);
  q[PlanarBiped::HipMotorIndex(0)] = 1.0;  // beyond pi/4
  ExpectWrapperEvaluates(limits, rho, {q});
}

}  // namespace
}  // namespace ceres_gait
