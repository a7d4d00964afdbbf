// Checks of the discrete passive-hopper oracle against facts that do not
// depend on it: closed-form free fall, complementarity, re-evaluated step
// residuals and energy behaviour.
#include "tests/oracles/discrete_passive_hopper.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace ceres_gait {
namespace testing {
namespace {

constexpr double kTol = 1e-12;

Hopper1DParameters UndampedParameters() {
  Hopper1DParameters p;
  p.zeta_l = 0.0;
  return p;
}

Hopper1DParameters DampedParameters() {
  Hopper1DParameters p;
  p.zeta_l = 0.2;
  return p;
}

OracleKnot InitialKnot() { return OracleKnot{1.3, 1.0, 0.0, 0.0, 0.0}; }

const char* SchemeName(OracleScheme scheme) {
  return scheme == OracleScheme::kBackwardEuler ? "BE" : "PT";
}

// Knots covering t in [0, duration].
int KnotsFor(double duration, double h) {
  return static_cast<int>(std::lround(duration / h)) + 1;
}

std::vector<OracleKnot> Simulate(const Hopper1DParameters& p,
                                 OracleScheme scheme,
                                 double h,
                                 int num_knots) {
  std::vector<OracleKnot> knots;
  EXPECT_TRUE(SimulateDiscretePassiveHopper(
      p, scheme, h, num_knots, InitialKnot(), &knots));
  EXPECT_EQ(static_cast<int>(knots.size()), num_knots);
  return knots;
}

double Gap(const Hopper1DParameters& p, const OracleKnot& knot) {
  return knot.y - knot.l - p.r_foot;
}

// Index of the first knot with a positive contact force, or -1.
int FirstTouchdown(const std::vector<OracleKnot>& knots) {
  for (int i = 0; i < static_cast<int>(knots.size()); ++i) {
    if (knots[i].lambda > 0.0) return i;
  }
  return -1;
}

// Accelerations (y'', l'') = M2^-1 (f2 + J^T lambda), with the closed-form
// inverse of M2: det = m_mb m3, M2^-1 = [[m3, m3], [m3, m_mb + m3]] / det.
void Accelerations(const Hopper1DParameters& p,
                   const OracleKnot& state,
                   double lambda,
                   double* ydd,
                   double* ldd) {
  const double b = 2.0 * p.zeta_l * std::sqrt(p.k_l * p.m3);
  const double spring = p.k_l * (p.l0 - state.l) + b * (0.0 - state.ld);
  const double f_y = -(p.m_mb + p.m3) * p.g + lambda;
  const double f_l = p.m3 * p.g + spring - lambda;
  const double det = p.m_mb * p.m3;
  *ydd = (p.m3 * f_y + p.m3 * f_l) / det;
  *ldd = (p.m3 * f_y + (p.m_mb + p.m3) * f_l) / det;
}

// Largest absolute residual of the step equations from `a` to `b`.
double StepResidual(const Hopper1DParameters& p,
                    OracleScheme scheme,
                    double h,
                    const OracleKnot& a,
                    const OracleKnot& b) {
  const double lambda = b.lambda;
  double ydd1, ldd1;
  Accelerations(p, b, lambda, &ydd1, &ldd1);
  double r[5];
  if (scheme == OracleScheme::kBackwardEuler) {
    r[0] = b.y - (a.y + h * b.yd);
    r[1] = b.l - (a.l + h * b.ld);
    r[2] = b.yd - (a.yd + h * ydd1);
    r[3] = b.ld - (a.ld + h * ldd1);
  } else {
    double ydd0, ldd0;
    Accelerations(p, a, lambda, &ydd0, &ldd0);
    r[0] = b.y - (a.y + 0.5 * h * (b.yd + a.yd));
    r[1] = b.l - (a.l + h * b.ld);
    r[2] = b.yd - (a.yd + 0.5 * h * (ydd1 + ydd0));
    r[3] = b.ld - (a.ld + 0.5 * h * (ldd1 + ldd0));
  }
  r[4] = Gap(p, b) * lambda;
  double worst = 0.0;
  for (double v : r) worst = std::max(worst, std::abs(v));
  return worst;
}

// Kinetic + potential energy of the locked-motor hopper.
double Energy(const Hopper1DParameters& p, const OracleKnot& s) {
  const double potential = p.m_mb * p.g * s.y + p.m3 * p.g * (s.y - s.l) +
                           0.5 * p.k_l * (p.l0 - s.l) * (p.l0 - s.l);
  const double kinetic = 0.5 * ((p.m_mb + p.m3) * s.yd * s.yd -
                                2.0 * p.m3 * s.yd * s.ld + p.m3 * s.ld * s.ld);
  return potential + kinetic;
}

struct EnergyRange {
  double min_ratio;
  double max_ratio;
};

EnergyRange EnergyRatioRange(const Hopper1DParameters& p,
                             const std::vector<OracleKnot>& knots) {
  const double e0 = Energy(p, knots.front());
  EnergyRange range{1.0, 1.0};
  for (const OracleKnot& knot : knots) {
    const double ratio = Energy(p, knot) / e0;
    range.min_ratio = std::min(range.min_ratio, ratio);
    range.max_ratio = std::max(range.max_ratio, ratio);
  }
  return range;
}

TEST(DiscretePassiveHopperOracle, BackwardEulerFreeFallMatchesClosedForm) {
  const Hopper1DParameters p = UndampedParameters();
  const OracleKnot x0 = InitialKnot();
  const double h = 0.1;
  const std::vector<OracleKnot> knots =
      Simulate(p, OracleScheme::kBackwardEuler, h, KnotsFor(6.0, h));
  // Closed form of the BE recurrence under constant acceleration -g, and the
  // first knot at which it would penetrate.
  int expected_touchdown = -1;
  for (int k = 0; k < static_cast<int>(knots.size()); ++k) {
    const double y = x0.y - p.g * h * h * k * (k + 1) / 2.0;
    if (y - x0.l - p.r_foot < 0.0) {
      expected_touchdown = k;
      break;
    }
  }
  const int touchdown = FirstTouchdown(knots);
  std::printf("BE h=%g: first touchdown knot %d (t = %g)\n",
              h,
              touchdown,
              touchdown * h);
  ASSERT_GT(expected_touchdown, 0);
  EXPECT_EQ(touchdown, expected_touchdown);
  for (int k = 0; k < expected_touchdown; ++k) {
    EXPECT_NEAR(knots[k].yd, -p.g * k * h, kTol) << "k = " << k;
    EXPECT_NEAR(knots[k].y, x0.y - p.g * h * h * k * (k + 1) / 2.0, kTol)
        << "k = " << k;
    EXPECT_NEAR(knots[k].l, x0.l, kTol);
    EXPECT_NEAR(knots[k].ld, 0.0, kTol);
    EXPECT_EQ(knots[k].lambda, 0.0);
  }
}

TEST(DiscretePassiveHopperOracle, PartialTrapezoidFreeFallIsExactParabola) {
  const Hopper1DParameters p = UndampedParameters();
  const OracleKnot x0 = InitialKnot();
  const double h = 0.1;
  const std::vector<OracleKnot> knots =
      Simulate(p, OracleScheme::kPartialTrapezoid, h, KnotsFor(6.0, h));
  int expected_touchdown = -1;
  for (int k = 0; k < static_cast<int>(knots.size()); ++k) {
    const double t = k * h;
    if (x0.y - 0.5 * p.g * t * t - x0.l - p.r_foot < 0.0) {
      expected_touchdown = k;
      break;
    }
  }
  const int touchdown = FirstTouchdown(knots);
  std::printf("PT h=%g: first touchdown knot %d (t = %g)\n",
              h,
              touchdown,
              touchdown * h);
  ASSERT_GT(expected_touchdown, 0);
  EXPECT_EQ(touchdown, expected_touchdown);
  for (int k = 0; k < expected_touchdown; ++k) {
    const double t = k * h;
    EXPECT_NEAR(knots[k].y, x0.y - 0.5 * p.g * t * t, kTol) << "k = " << k;
    EXPECT_NEAR(knots[k].yd, -p.g * t, kTol) << "k = " << k;
    EXPECT_NEAR(knots[k].l, x0.l, kTol);
    EXPECT_NEAR(knots[k].ld, 0.0, kTol);
    EXPECT_EQ(knots[k].lambda, 0.0);
  }
}

TEST(DiscretePassiveHopperOracle, ComplementarityAndStepResiduals) {
  const OracleScheme schemes[] = {OracleScheme::kBackwardEuler,
                                  OracleScheme::kPartialTrapezoid};
  const Hopper1DParameters params[] = {UndampedParameters(),
                                       DampedParameters()};
  const double steps[] = {0.01, 0.05, 0.1, 0.5};
  for (const Hopper1DParameters& p : params) {
    for (OracleScheme scheme : schemes) {
      for (double h : steps) {
        SCOPED_TRACE(::testing::Message() << SchemeName(scheme) << " h=" << h
                                          << " zeta=" << p.zeta_l);
        const std::vector<OracleKnot> knots =
            Simulate(p, scheme, h, KnotsFor(6.0, h));
        int contact_knots = 0;
        double worst_residual = 0.0;
        for (int k = 0; k < static_cast<int>(knots.size()); ++k) {
          const double phi = Gap(p, knots[k]);
          const double lambda = knots[k].lambda;
          EXPECT_GE(phi, -kTol) << "k = " << k;
          EXPECT_GE(lambda, 0.0) << "k = " << k;
          if (lambda > 0.0) {
            ++contact_knots;
            EXPECT_NEAR(phi, 0.0, kTol) << "k = " << k;
          }
          if (phi > kTol) {
            EXPECT_EQ(lambda, 0.0) << "k = " << k;
          }
          if (k > 0) {
            const double r = StepResidual(p, scheme, h, knots[k - 1], knots[k]);
            worst_residual = std::max(worst_residual, r);
            EXPECT_LE(r, kTol) << "k = " << k;
          }
        }
        EXPECT_GT(contact_knots, 0);
        EXPECT_EQ(knots.front().lambda, 0.0);
        std::printf("%s h=%-5g zeta=%g: %d contact knots, max residual %.2e\n",
                    SchemeName(scheme),
                    h,
                    p.zeta_l,
                    contact_knots,
                    worst_residual);
      }
    }
  }
}

TEST(DiscretePassiveHopperOracle, BackwardEulerEnergyIsNonIncreasing) {
  const Hopper1DParameters p = UndampedParameters();
  for (double h : {0.01, 0.1, 0.5}) {
    SCOPED_TRACE(::testing::Message() << "h=" << h);
    const std::vector<OracleKnot> knots =
        Simulate(p, OracleScheme::kBackwardEuler, h, KnotsFor(6.0, h));
    for (int k = 1; k < static_cast<int>(knots.size()); ++k) {
      EXPECT_LE(Energy(p, knots[k]), Energy(p, knots[k - 1]) + kTol)
          << "k = " << k;
    }
  }
}

TEST(DiscretePassiveHopperOracle, BackwardEulerEnergyLossAtTwoSeconds) {
  const Hopper1DParameters p = UndampedParameters();
  const double h = 0.1;
  const int knot_at_2 = KnotsFor(2.0, h) - 1;
  const std::vector<OracleKnot> knots =
      Simulate(p, OracleScheme::kBackwardEuler, h, knot_at_2 + 1);
  const double ratio = Energy(p, knots[knot_at_2]) / Energy(p, knots[0]);
  std::printf("BE h=%g: E(t=2)/E0 = %.6f (loss %.2f %%)\n",
              h,
              ratio,
              100.0 * (1.0 - ratio));
  EXPECT_LT(ratio, 1.0);
  EXPECT_GT(ratio, 0.0);
}

TEST(DiscretePassiveHopperOracle, PartialTrapezoidEnergyStaysBounded) {
  const Hopper1DParameters p = UndampedParameters();
  for (double h : {0.1, 0.5}) {
    const std::vector<OracleKnot> knots =
        Simulate(p, OracleScheme::kPartialTrapezoid, h, KnotsFor(6.0, h));
    const EnergyRange range = EnergyRatioRange(p, knots);
    std::printf("PT h=%g, t in [0, 6]: E/E0 in [%.6f, %.6f]\n",
                h,
                range.min_ratio,
                range.max_ratio);
    if (h == 0.1) {
      EXPECT_GE(range.min_ratio, 0.5);
      EXPECT_LE(range.max_ratio, 1.1);
    }
  }
}

}  // namespace
}  // namespace testing
}  // namespace ceres_gait
