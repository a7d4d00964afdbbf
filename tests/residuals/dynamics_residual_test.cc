// Analytic zero tests of the dynamics and contact residuals, on code paths
// independent of the library:
//  (a) free fall (foot high, lambda = 0, spring at rest, motor locked, so both
//      bodies accelerate at -g): the backward-Euler recurrence
//      q_{k+1} = q_k + h q'_{k+1}, q'_{k+1} = q'_k - g h gives a zero
//      BackwardEulerDynamics residual, and the exact parabola a zero
//      PartialTrapezoidalDynamics residual (the trapezoid is exact for a
//      constant acceleration) while its backward-Euler position defect is
//      exactly g h / 2;
//  (b) a state pair from an implicit step computed in the test (the hopper's
//      forces are affine in (q, q'), so one backward-Euler or
//      partial-trapezoidal step with a given contact force is a linear system,
//      solved with Eigen from hand-written matrices) gives a residual ~1e-12;
//  (c) residual units: a pair violating the position equation by delta has
//      position residual delta / h, a velocity jump of delta gives an
//      acceleration residual delta / h, and halving h keeps the residual of a
//      consistent pair bounded (first order for backward Euler, zero for the
//      trapezoid in free fall).
// Also ContactComplementarity (zero exactly at phi > 0, lambda = epsilon /
// phi; signs off the zero set; epsilon read through the pointer; scaling by
// h0) and the limits of the smoothed Fischer-Burmeister function.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "ceres/jet.h"
#include "ceres_gait/models/continuous_coordinates.h"
#include "ceres_gait/models/hopper1d.h"
#include "ceres_gait/numerics/smooth_functions.h"
#include "ceres_gait/residuals/backward_euler_dynamics.h"
#include "ceres_gait/residuals/contact_complementarity.h"
#include "ceres_gait/residuals/partial_trapezoidal_dynamics.h"

namespace ceres_gait {
namespace {

constexpr double kTol = 1e-12;

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// A knot of the hopper: q and q'.
struct Knot {
  Vec3 q;
  Vec3 qd;
};

// Evaluates a dynamics functor (BackwardEulerDynamics or
// PartialTrapezoidalDynamics) on doubles.
template <typename Functor>
Vec6 Residual(const Functor& functor,
              const Knot& k0,
              const Knot& k1,
              double tau,
              double lambda,
              double h) {
  Vec6 residual;
  EXPECT_TRUE(functor(k0.q.data(),
                      k0.qd.data(),
                      k1.q.data(),
                      k1.qd.data(),
                      &tau,
                      &lambda,
                      &h,
                      residual.data()));
  return residual;
}

Hopper1DParameters OtherParameters() {
  Hopper1DParameters p;
  p.m_mb = 1.7;
  p.m3 = 0.3;
  p.k_l = 25.0;
  p.zeta_l = 0.1;
  p.r_foot = 0.02;
  p.m_r = 0.8;
  p.l0 = 1.2;
  p.g = 9.81;
  return p;
}

// ---------------------------------------------------------------------------
// (a) Free fall.

// Foot high, spring at rest (l = l0 + u_l), l' = u_l' = 0.
Knot FreeFallStart(const Hopper1DParameters& p) {
  return {Vec3(p.l0 + p.r_foot + 0.6, p.l0 + 0.1, 0.1), Vec3(0.4, 0.0, 0.0)};
}

TEST(FreeFallTest, BackwardEulerRecurrenceIsAZero) {
  for (const Hopper1DParameters& p :
       {Hopper1DParameters(), OtherParameters()}) {
    const Hopper1D model(p);
    const BackwardEulerDynamics<Hopper1D> dynamics(model);
    for (double h : {0.02, 0.1, 0.5}) {
      Knot knot = FreeFallStart(p);
      for (int k = 0; k < 10; ++k) {
        Knot next = knot;
        next.qd[0] = knot.qd[0] - p.g * h;
        next.q = knot.q + h * next.qd;
        const Vec6 r = Residual(dynamics, knot, next, 0.0, 0.0, h);
        EXPECT_LT(r.cwiseAbs().maxCoeff(), kTol * (1.0 + p.g))
            << "h " << h << " step " << k << ": " << r.transpose();
        knot = next;
      }
    }
  }
}

// y(t) = y0 + v0 t - g t^2 / 2, y' = v0 - g t; l and u_l at rest.
Knot Parabola(const Knot& start, double g, double t) {
  Knot knot = start;
  knot.q[0] = start.q[0] + start.qd[0] * t - 0.5 * g * t * t;
  knot.qd[0] = start.qd[0] - g * t;
  return knot;
}

TEST(FreeFallTest, ExactParabolaIsAPartialTrapezoidalZero) {
  for (const Hopper1DParameters& p :
       {Hopper1DParameters(), OtherParameters()}) {
    const Hopper1D model(p);
    const std::array<bool, 3> continuous = DetectContinuousCoordinates(model);
    const PartialTrapezoidalDynamics<Hopper1D> dynamics(model, continuous);
    const Knot start = FreeFallStart(p);
    for (double h : {0.02, 0.1, 0.5}) {
      for (int k = 0; k < 10; ++k) {
        const Vec6 r = Residual(dynamics,
                                Parabola(start, p.g, k * h),
                                Parabola(start, p.g, (k + 1) * h),
                                0.0,
                                0.0,
                                h);
        EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-11 * (1.0 + p.g))
            << "h " << h << " step " << k << ": " << r.transpose();
      }
    }
  }
}

TEST(FreeFallTest, ExactParabolaHasBackwardEulerDefectGhOverTwo) {
  const Hopper1DParameters p = OtherParameters();
  const Hopper1D model(p);
  const BackwardEulerDynamics<Hopper1D> dynamics(model);
  const Knot start = FreeFallStart(p);
  // (y1 - y0) / h - y'_1 = (v0 - g h / 2) - (v0 - g h) = g h / 2: first
  // order, so it halves with h (a consistent pair does not blow up like 1/h).
  double previous = 0.0;
  for (double h : {0.4, 0.2, 0.1, 0.05}) {
    const Vec6 r = Residual(dynamics,
                            Parabola(start, p.g, 0.3),
                            Parabola(start, p.g, 0.3 + h),
                            0.0,
                            0.0,
                            h);
    EXPECT_NEAR(r[0], 0.5 * p.g * h, 1e-12 * p.g);
    EXPECT_NEAR(r[1], 0.0, kTol);
    EXPECT_NEAR(r[2], 0.0, kTol);
    EXPECT_LT(r.tail<3>().cwiseAbs().maxCoeff(), 1e-11 * p.g);
    if (previous > 0.0) {
      EXPECT_NEAR(r[0] / previous, 0.5, 1e-10);
    }
    previous = r[0];
  }
}

// ---------------------------------------------------------------------------
// (b) One implicit step of the linear hopper, solved in the test.

// The hopper's forces are affine: f(q, q', tau) = f0(tau) + K q + D q'. Built
// by hand from the parameters (not from Hopper1D).
struct LinearHopper {
  Eigen::Matrix3d mass;
  Eigen::Matrix3d stiffness;  // K = df/dq
  Eigen::Matrix3d damping;    // D = df/dq'
  Vec3 contact;               // J^T
  Vec3 Offset(double tau) const { return offset_gravity + Vec3(0, 0, tau); }
  Vec3 offset_gravity;  // f0(0)
};

LinearHopper Linearise(const Hopper1DParameters& p) {
  LinearHopper lin;
  lin.mass << p.m_mb + p.m3, -p.m3, 0.0,  //
      -p.m3, p.m3, 0.0,                   //
      0.0, 0.0, p.m_r;
  // Spring force F = k (l0 + u - l) + b (u' - l') acts +F on l, -F on u.
  const double k = p.k_l;
  const double b = 2.0 * p.zeta_l * std::sqrt(p.k_l * p.m3);
  lin.stiffness << 0.0, 0.0, 0.0,  //
      0.0, -k, k,                  //
      0.0, k, -k;
  lin.damping << 0.0, 0.0, 0.0,  //
      0.0, -b, b,                //
      0.0, b, -b;
  lin.offset_gravity =
      Vec3(-(p.m_mb + p.m3) * p.g, p.m3 * p.g + k * p.l0, -k * p.l0);
  lin.contact = Vec3(1.0, -1.0, 0.0);
  return lin;
}

// Backward Euler: q1 = q0 + h qd1 and
// M (qd1 - qd0) = h (f0 + K q1 + D qd1 + J^T lambda), so
// (M - h D - h^2 K) qd1 = M qd0 + h (f0 + K q0 + J^T lambda).
Knot BackwardEulerStep(const LinearHopper& lin,
                       const Knot& k0,
                       double tau,
                       double lambda,
                       double h) {
  const Eigen::Matrix3d a = lin.mass - h * lin.damping - h * h * lin.stiffness;
  const Vec3 b =
      lin.mass * k0.qd +
      h * (lin.Offset(tau) + lin.stiffness * k0.q + lin.contact * lambda);
  Knot k1;
  k1.qd = a.fullPivLu().solve(b);
  k1.q = k0.q + h * k1.qd;
  return k1;
}

// Partial trapezoid: the 6x6 linear system in (q1, qd1) of
//   q1_i - w_i qd1_i = q0_i + (h - w_i) qd0_i, w_i = h/2 (continuous) or h,
//   qd1 - h/2 A(q1, qd1) = qd0 + h/2 A(q0, qd0), with
//   A(q, qd) = M^-1 (f0(tau1) + K q + D qd + J^T lambda1).
Knot PartialTrapezoidalStep(const LinearHopper& lin,
                            const std::array<bool, 3>& continuous,
                            const Knot& k0,
                            double tau,
                            double lambda,
                            double h) {
  const Eigen::Matrix3d inverse_mass = lin.mass.inverse();
  const Vec3 constant = inverse_mass * (lin.Offset(tau) + lin.contact * lambda);
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
  Vec6 b;
  for (int i = 0; i < 3; ++i) {
    const double w = continuous[i] ? 0.5 * h : h;
    a(i, i) = 1.0;
    a(i, 3 + i) = -w;
    b[i] = k0.q[i] + (h - w) * k0.qd[i];
  }
  a.block<3, 3>(3, 0) = -0.5 * h * inverse_mass * lin.stiffness;
  a.block<3, 3>(3, 3) =
      Eigen::Matrix3d::Identity() - 0.5 * h * inverse_mass * lin.damping;
  b.tail<3>() =
      k0.qd +
      0.5 * h *
          (inverse_mass * (lin.stiffness * k0.q + lin.damping * k0.qd) +
           constant) +
      0.5 * h * constant;
  const Vec6 x = a.fullPivLu().solve(b);
  return {x.head<3>(), x.tail<3>()};
}

// Random starting knots in stance or near it; a given contact force and
// torque.
struct StepCase {
  Knot k0;
  double tau;
  double lambda;
  double h;
};

std::vector<StepCase> StepCases(const Hopper1D& model, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> step(0.02, 0.5);
  std::vector<StepCase> cases;
  for (int i = 0; i < 10; ++i) {
    StepCase c;
    c.k0.q = model.SampleConfiguration({unit(rng), unit(rng), unit(rng)});
    c.k0.qd = Vec3(unit(rng), unit(rng), unit(rng));
    c.tau = unit(rng);
    c.lambda = i == 0 ? 0.0 : 1.0 + unit(rng);
    c.h = step(rng);
    cases.push_back(c);
  }
  return cases;
}

TEST(ImplicitStepTest, BackwardEulerStepIsAZero) {
  for (const Hopper1DParameters& p :
       {Hopper1DParameters(), OtherParameters()}) {
    const Hopper1D model(p);
    const LinearHopper lin = Linearise(p);
    const BackwardEulerDynamics<Hopper1D> dynamics(model);
    for (const StepCase& c : StepCases(model, 200)) {
      const Knot k1 = BackwardEulerStep(lin, c.k0, c.tau, c.lambda, c.h);
      const Vec6 r = Residual(dynamics, c.k0, k1, c.tau, c.lambda, c.h);
      EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-12 * (1.0 + p.g))
          << "h " << c.h << ": " << r.transpose();
      // A different force is not a zero: the step is not trivially
      // consistent.
      const Vec6 wrong =
          Residual(dynamics, c.k0, k1, c.tau, c.lambda + 0.1, c.h);
      EXPECT_GT(wrong.cwiseAbs().maxCoeff(), 1e-3);
    }
  }
}

TEST(ImplicitStepTest, PartialTrapezoidalStepIsAZero) {
  for (const Hopper1DParameters& p :
       {Hopper1DParameters(), OtherParameters()}) {
    const Hopper1D model(p);
    const LinearHopper lin = Linearise(p);
    const std::array<bool, 3> continuous = DetectContinuousCoordinates(model);
    const PartialTrapezoidalDynamics<Hopper1D> dynamics(model, continuous);
    for (const StepCase& c : StepCases(model, 201)) {
      const Knot k1 =
          PartialTrapezoidalStep(lin, continuous, c.k0, c.tau, c.lambda, c.h);
      const Vec6 r = Residual(dynamics, c.k0, k1, c.tau, c.lambda, c.h);
      EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-12 * (1.0 + p.g))
          << "h " << c.h << ": " << r.transpose();
      // The backward-Euler step is not a partial-trapezoidal zero.
      const Knot be = BackwardEulerStep(lin, c.k0, c.tau, c.lambda, c.h);
      EXPECT_GT(Residual(dynamics, c.k0, be, c.tau, c.lambda, c.h)
                    .cwiseAbs()
                    .maxCoeff(),
                1e-6);
    }
  }
}

// ---------------------------------------------------------------------------
// (c) Residual units.

TEST(ResidualUnitsTest, PositionViolationGivesDeltaOverH) {
  const Hopper1DParameters p = OtherParameters();
  const Hopper1D model(p);
  const LinearHopper lin = Linearise(p);
  const std::array<bool, 3> continuous = DetectContinuousCoordinates(model);
  const BackwardEulerDynamics<Hopper1D> be(model);
  const PartialTrapezoidalDynamics<Hopper1D> pt(model, continuous);
  const double delta = 1e-3;
  for (const StepCase& c : StepCases(model, 202)) {
    for (int i = 0; i < 3; ++i) {
      // Backward Euler: only the position row of coordinate i moves (the
      // acceleration rows see q1 through F, so compare the position row).
      Knot k1 = BackwardEulerStep(lin, c.k0, c.tau, c.lambda, c.h);
      k1.q[i] += delta;
      Vec6 r = Residual(be, c.k0, k1, c.tau, c.lambda, c.h);
      EXPECT_NEAR(r[i], delta / c.h, 1e-10 / c.h) << "coordinate " << i;
      for (int j = 0; j < 3; ++j) {
        if (j != i) {
          EXPECT_NEAR(r[j], 0.0, 1e-10);
        }
      }
      Knot t1 =
          PartialTrapezoidalStep(lin, continuous, c.k0, c.tau, c.lambda, c.h);
      t1.q[i] += delta;
      r = Residual(pt, c.k0, t1, c.tau, c.lambda, c.h);
      EXPECT_NEAR(r[i], delta / c.h, 1e-10 / c.h) << "coordinate " << i;
    }
  }
}

TEST(ResidualUnitsTest, VelocityJumpGivesDeltaOverH) {
  const Hopper1DParameters p = OtherParameters();
  const Hopper1D model(p);
  const LinearHopper lin = Linearise(p);
  const BackwardEulerDynamics<Hopper1D> be(model);
  const double delta = 1e-3;
  for (const StepCase& c : StepCases(model, 203)) {
    const Knot k1 = BackwardEulerStep(lin, c.k0, c.tau, c.lambda, c.h);
    for (int i = 0; i < 3; ++i) {
      // q'_k enters backward Euler in (q'_{k+1} - q'_k) / h only.
      Knot k0 = c.k0;
      k0.qd[i] -= delta;
      const Vec6 r = Residual(be, k0, k1, c.tau, c.lambda, c.h);
      for (int j = 0; j < 3; ++j) {
        EXPECT_NEAR(r[j], 0.0, 1e-10);
        EXPECT_NEAR(r[3 + j], j == i ? delta / c.h : 0.0, 1e-10 / c.h);
      }
    }
  }
}

TEST(ResidualUnitsTest, HalvingHDoublesAFixedViolation) {
  const Hopper1DParameters p = OtherParameters();
  const Hopper1D model(p);
  const std::array<bool, 3> continuous = DetectContinuousCoordinates(model);
  const PartialTrapezoidalDynamics<Hopper1D> pt(model, continuous);
  const Knot start = FreeFallStart(p);
  const double delta = 1e-4;
  for (double h : {0.4, 0.2, 0.1, 0.05, 0.025}) {
    Knot k1 = Parabola(start, p.g, h);
    const Vec6 consistent = Residual(pt, start, k1, 0.0, 0.0, h);
    EXPECT_LT(consistent.cwiseAbs().maxCoeff(), 1e-11 * p.g) << "h " << h;
    k1.q[0] += delta;
    const Vec6 violated = Residual(pt, start, k1, 0.0, 0.0, h);
    EXPECT_NEAR(violated[0], delta / h, 1e-11 * p.g) << "h " << h;
  }
}

// ---------------------------------------------------------------------------
// Contact complementarity.

double Complementarity(const ContactComplementarity<Hopper1D>& residual,
                       const Vec3& q,
                       double lambda) {
  double r = 0.0;
  EXPECT_TRUE(residual(q.data(), &lambda, &r));
  return r;
}

// A configuration with gap phi.
Vec3 WithGap(const Hopper1DParameters& p, double gap) {
  return Vec3(p.l0 + p.r_foot + gap + 0.1, p.l0 + 0.1, 0.05);
}

TEST(ContactComplementarityTest, ZeroOnTheRelaxedComplementaritySet) {
  const Hopper1DParameters p;
  double relaxation = 1.0;
  for (double gap_scale : {0.02, 0.1, 0.5}) {
    const ContactComplementarity<Hopper1D> residual(
        Hopper1D(p), &relaxation, gap_scale);
    for (double epsilon : {1e-2, 1e-4, 1e-6, 1e-8}) {
      relaxation = epsilon;
      for (double gap : {1e-6, 1e-4, 1e-2, 0.1, 0.5}) {
        EXPECT_NEAR(Complementarity(residual, WithGap(p, gap), epsilon / gap),
                    0.0,
                    kTol)
            << "h0 " << gap_scale << " epsilon " << epsilon << " phi " << gap;
      }
    }
  }
}

TEST(ContactComplementarityTest, MatchesFormula) {
  const Hopper1DParameters p = OtherParameters();
  const double gap_scale = 0.05;
  double relaxation = 1e-3;
  const ContactComplementarity<Hopper1D> residual(
      Hopper1D(p), &relaxation, gap_scale);
  std::mt19937 rng(300);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 20; ++i) {
    const double gap = 0.2 * unit(rng);
    const double lambda = 2.0 * unit(rng);
    const double a = gap / gap_scale;
    const double expected =
        a + lambda -
        std::sqrt(a * a + lambda * lambda + 2.0 * relaxation / gap_scale);
    EXPECT_NEAR(
        Complementarity(residual, WithGap(p, gap), lambda), expected, kTol);
  }
}

TEST(ContactComplementarityTest, SignsOffTheZeroSet) {
  const Hopper1DParameters p;
  double relaxation = 1e-4;
  const ContactComplementarity<Hopper1D> residual(
      Hopper1D(p), &relaxation, 0.1);
  for (double gap : {-0.3, -1e-3, -1e-6}) {
    for (double lambda : {0.0, 1e-4, 1.0, 10.0}) {
      EXPECT_LT(Complementarity(residual, WithGap(p, gap), lambda), 0.0)
          << "penetration phi " << gap << " lambda " << lambda;
    }
  }
  for (double lambda : {-2.0, -1e-3, -1e-6}) {
    for (double gap : {0.0, 1e-4, 0.1, 1.0}) {
      EXPECT_LT(Complementarity(residual, WithGap(p, gap), lambda), 0.0)
          << "pulling lambda " << lambda << " phi " << gap;
    }
  }
  // Both positive: the sign of phi lambda - epsilon.
  for (double gap : {1e-3, 0.1}) {
    const double on = relaxation / gap;
    EXPECT_LT(Complementarity(residual, WithGap(p, gap), 0.5 * on), 0.0);
    EXPECT_GT(Complementarity(residual, WithGap(p, gap), 2.0 * on), 0.0);
  }
}

TEST(ContactComplementarityTest, ReadsEpsilonThroughThePointer) {
  const Hopper1DParameters p;
  double relaxation = 1e-2;
  const ContactComplementarity<Hopper1D> residual(
      Hopper1D(p), &relaxation, 0.1);
  const Vec3 q = WithGap(p, 0.05);
  const double lambda = 1e-2 / 0.05;
  EXPECT_NEAR(Complementarity(residual, q, lambda), 0.0, kTol);
  relaxation = 1e-6;  // lowered by the homotopy driver
  EXPECT_GT(Complementarity(residual, q, lambda), 1e-3);
  EXPECT_NEAR(Complementarity(residual, q, 1e-6 / 0.05), 0.0, kTol);
}

TEST(ContactComplementarityTest, VelocityScaledResidual) {
  const Hopper1DParameters p;
  double relaxation = 1e-12;
  for (double gap_scale : {0.02, 0.1}) {
    const ContactComplementarity<Hopper1D> residual(
        Hopper1D(p), &relaxation, gap_scale);
    // Penetration without force: FB(a, 0; ~0) = a - |a| = 2 phi / h0.
    EXPECT_NEAR(Complementarity(residual, WithGap(p, -0.01), 0.0),
                -0.02 / gap_scale,
                1e-9);
    // Otherwise, for c -> 0, FB(a, b; 0) = min(a, b) - min^2 / (2 max) + ...:
    // the residual is the smaller of phi / h0 and lambda.
    EXPECT_NEAR(Complementarity(residual, WithGap(p, 0.5), 0.01), 0.01, 2e-5);
    EXPECT_NEAR(Complementarity(residual, WithGap(p, 1e-4), 10.0),
                1e-4 / gap_scale,
                2e-6);
  }
}

// ---------------------------------------------------------------------------
// Smoothed Fischer-Burmeister function.

TEST(FischerBurmeisterTest, Limits) {
  // c = 0: the plain Fischer-Burmeister function, zero on the complementarity
  // set a >= 0, b >= 0, a b = 0.
  for (double a : {0.0, 1e-8, 0.3, 5.0}) {
    EXPECT_EQ(FischerBurmeister(a, 0.0, 0.0), 0.0);
    EXPECT_EQ(FischerBurmeister(0.0, a, 0.0), 0.0);
  }
  // Negative argument with the other zero: 2 a.
  EXPECT_NEAR(FischerBurmeister(-0.7, 0.0, 0.0), -1.4, kTol);
  EXPECT_NEAR(FischerBurmeister(0.0, -0.7, 0.0), -1.4, kTol);
  // Corner: -sqrt(2 c).
  for (double c : {1e-8, 1e-4, 1.0}) {
    EXPECT_NEAR(FischerBurmeister(0.0, 0.0, c), -std::sqrt(2.0 * c), kTol);
  }
  // Zero exactly on a b = c, a, b > 0.
  for (double c : {1e-8, 1e-4, 1.0}) {
    for (double a : {1e-3, 0.5, 3.0}) {
      EXPECT_NEAR(FischerBurmeister(a, c / a, c), 0.0, kTol);
      // Both negative with a b = c: a + b - |a + b| = 2 (a + b).
      EXPECT_NEAR(FischerBurmeister(-a, -c / a, c),
                  -2.0 * (a + c / a),
                  kTol * (1.0 + a + c / a));
    }
  }
  // Symmetric, and tends to the smaller argument when the other grows.
  EXPECT_NEAR(FischerBurmeister(0.3, 1.7, 0.01),
              FischerBurmeister(1.7, 0.3, 0.01),
              kTol);
  EXPECT_NEAR(FischerBurmeister(1e6, 0.4, 1e-3), 0.4, 1e-6);
  EXPECT_NEAR(FischerBurmeister(0.4, 1e6, 1e-3), 0.4, 1e-6);
  // Continuous as c -> 0.
  EXPECT_NEAR(FischerBurmeister(0.2, 0.3, 1e-14),
              FischerBurmeister(0.2, 0.3, 0.0),
              1e-12);
}

TEST(FischerBurmeisterTest, SmoothAtTheCornerForPositiveC) {
  using Jet = ceres::Jet<double, 2>;
  const Jet value = FischerBurmeister(Jet(0.0, 0), Jet(0.0, 1), Jet(1e-6));
  EXPECT_NEAR(value.a, -std::sqrt(2e-6), kTol);
  // d/da = 1 - a / sqrt(a^2 + b^2 + 2c) = 1 at a = b = 0.
  EXPECT_NEAR(value.v[0], 1.0, kTol);
  EXPECT_NEAR(value.v[1], 1.0, kTol);
  EXPECT_TRUE(std::isfinite(value.v[0]) && std::isfinite(value.v[1]));
}

}  // namespace
}  // namespace ceres_gait
