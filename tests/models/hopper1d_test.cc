// Tests of the one-dimensional hopper model (ceres_gait/models/hopper1d.h)
// against quantities computed by hand from the paper's equations: the mass
// matrix for the default parameters and its symmetry and positive definiteness,
// the generalised forces at a given state (including the SEA damping b_l = 2
// zeta_l sqrt(k_l m3)), the contact gap and its Jacobian (also against a
// finite-difference derivative of ContactGaps), the kinetic energy against its
// closed form, the consistency of the conservative forces with the potential
// energy (f = -dV/dq for tau = 0 and zeta_l = 0, checked by central differences
// at random states), the evaluation on ceres::Jet (value parts equal the double
// evaluation, derivative parts the analytic derivatives), and
// Hopper1DParameters::IsValid.
#include "ceres_gait/models/hopper1d.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "ceres/jet.h"

namespace ceres_gait {
namespace {

constexpr double kTol = 1e-12;

using Vec3 = Vec<double, 3>;
using Vec1 = Vec<double, 1>;

// A random state in the model's natural range (foot near the ground, leg
// around its rest length) and O(1) velocities.
struct RandomState {
  Vec3 q;
  Vec3 qd;
};

RandomState DrawState(const Hopper1D& model, std::mt19937* rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  RandomState state;
  state.q = model.SampleConfiguration({unit(*rng), unit(*rng), unit(*rng)});
  state.qd = Vec3(unit(*rng), unit(*rng), unit(*rng));
  return state;
}

TEST(Hopper1DTest, MassMatrixForDefaultParameters) {
  const Hopper1D model;
  const Eigen::Matrix3d mass = model.MassMatrix(Vec3(1.2, 0.9, 0.1));
  // m_mb = 0.95, m3 = 0.05, m_r = 2.4.
  Eigen::Matrix3d expected;
  expected << 1.00, -0.05, 0.0,  //
      -0.05, 0.05, 0.0,          //
      0.0, 0.0, 2.4;
  EXPECT_LT((mass - expected).cwiseAbs().maxCoeff(), kTol) << mass;
}

TEST(Hopper1DTest, MassMatrixIsSymmetricPositiveDefinite) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> positive(0.01, 3.0);
  for (int trial = 0; trial < 20; ++trial) {
    Hopper1DParameters p;
    p.m_mb = positive(rng);
    p.m3 = positive(rng);
    p.m_r = positive(rng);
    const Hopper1D model(p);
    const RandomState state = DrawState(model, &rng);
    const Eigen::Matrix3d mass = model.MassMatrix(state.q);
    EXPECT_LT((mass - mass.transpose()).cwiseAbs().maxCoeff(), kTol);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(mass);
    ASSERT_EQ(eigen.info(), Eigen::Success);
    EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0) << mass;
    EXPECT_EQ(mass.llt().info(), Eigen::Success);
  }
}

TEST(Hopper1DTest, LegDampingIsTwoZetaSqrtKm3) {
  Hopper1DParameters p;
  EXPECT_NEAR(p.LegDamping(), 2.0 * 0.2 * std::sqrt(10.0 * 0.05), kTol);
  p.zeta_l = 0.0;
  EXPECT_EQ(p.LegDamping(), 0.0);
}

TEST(Hopper1DTest, GeneralizedForcesByHand) {
  const Hopper1D model;
  const Vec3 q(1.2, 0.9, 0.1);
  const Vec3 qd(0.3, -0.5, 0.2);
  const Vec1 tau(0.7);
  // Deflection l0 + u_l - l = 0.2, deflection rate u_l' - l' = 0.7,
  // b_l = 2 * 0.2 * sqrt(10 * 0.05) = 0.4 sqrt(0.5).
  const double damping = 0.4 * std::sqrt(0.5);
  const double spring = 10.0 * 0.2 + damping * 0.7;
  const Vec3 forces = model.GeneralizedForces(q, qd, tau);
  EXPECT_NEAR(forces[0], -1.0, kTol);
  EXPECT_NEAR(forces[1], 0.05 + spring, kTol);
  EXPECT_NEAR(forces[2], 0.7 - spring, kTol);
  // Numbers, for the record: spring = 2.19798989873...
  EXPECT_NEAR(spring, 2.197989898732233, 1e-12);
}

TEST(Hopper1DTest, GeneralizedForcesWithOtherParameters) {
  Hopper1DParameters p;
  p.m_mb = 2.0;
  p.m3 = 0.5;
  p.k_l = 8.0;
  p.zeta_l = 0.5;
  p.l0 = 1.5;
  p.g = 9.81;
  const Hopper1D model(p);
  const Vec3 q(2.0, 1.2, -0.1);
  const Vec3 qd(-0.4, 0.6, 0.1);
  const Vec1 tau(-0.3);
  const double damping = 2.0 * 0.5 * std::sqrt(8.0 * 0.5);  // = 2
  const double spring = 8.0 * (1.5 - 0.1 - 1.2) + damping * (0.1 - 0.6);
  const Vec3 forces = model.GeneralizedForces(q, qd, tau);
  EXPECT_NEAR(forces[0], -2.5 * 9.81, kTol);
  EXPECT_NEAR(forces[1], 0.5 * 9.81 + spring, kTol);
  EXPECT_NEAR(forces[2], -0.3 - spring, kTol);
}

TEST(Hopper1DTest, ContactGapAndJacobian) {
  const Hopper1D model;
  const Vec3 q(1.2, 0.9, 0.1);
  EXPECT_NEAR(model.ContactGaps(q)[0], 1.2 - 0.9 - 0.05, kTol);
  // Standing nominally: foot on the ground.
  EXPECT_NEAR(model.ContactGaps(model.NominalConfiguration())[0], 0.0, kTol);
  const Eigen::Matrix<double, 1, 3> jacobian = model.ContactJacobian(q);
  EXPECT_EQ(jacobian(0, 0), 1.0);
  EXPECT_EQ(jacobian(0, 1), -1.0);
  EXPECT_EQ(jacobian(0, 2), 0.0);
  EXPECT_EQ(Hopper1D::NormalForceIndex(0), 0);
  EXPECT_EQ(Hopper1D::TangentialForceIndex(0), -1);
}

TEST(Hopper1DTest, ContactJacobianIsDerivativeOfGaps) {
  std::mt19937 rng(2);
  const Hopper1D model;
  const double step = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    const Vec3 q = DrawState(model, &rng).q;
    const Eigen::Matrix<double, 1, 3> jacobian = model.ContactJacobian(q);
    for (int j = 0; j < 3; ++j) {
      Vec3 plus = q, minus = q;
      plus[j] += step;
      minus[j] -= step;
      const double derivative =
          (model.ContactGaps(plus)[0] - model.ContactGaps(minus)[0]) /
          (2.0 * step);
      EXPECT_NEAR(jacobian(0, j), derivative, 1e-8) << "column " << j;
    }
  }
}

TEST(Hopper1DTest, KineticEnergyClosedForm) {
  std::mt19937 rng(3);
  const Hopper1D model;
  const Hopper1DParameters& p = model.parameters();
  for (int trial = 0; trial < 10; ++trial) {
    const RandomState s = DrawState(model, &rng);
    const double foot_velocity = s.qd[0] - s.qd[1];
    const double expected = 0.5 * p.m_mb * s.qd[0] * s.qd[0] +
                            0.5 * p.m3 * foot_velocity * foot_velocity +
                            0.5 * p.m_r * s.qd[2] * s.qd[2];
    EXPECT_NEAR(model.KineticEnergy(s.q, s.qd), expected, kTol);
  }
}

// With tau = 0 and no damping every generalised force is conservative, so
// f = -dV/dq (independently of q').
TEST(Hopper1DTest, ConservativeForcesAreMinusPotentialGradient) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> positive(0.05, 3.0);
  for (int trial = 0; trial < 20; ++trial) {
    Hopper1DParameters p;
    p.zeta_l = 0.0;
    if (trial > 0) {
      p.m_mb = positive(rng);
      p.m3 = positive(rng);
      p.k_l = 10.0 * positive(rng);
      p.g = positive(rng);
      p.l0 = positive(rng);
    }
    const Hopper1D model(p);
    const RandomState s = DrawState(model, &rng);
    const Vec3 forces = model.GeneralizedForces(s.q, s.qd, Vec1(0.0));
    const double step = 1e-5;
    for (int j = 0; j < 3; ++j) {
      Vec3 plus = s.q, minus = s.q;
      plus[j] += step;
      minus[j] -= step;
      const double gradient =
          (model.PotentialEnergy(plus) - model.PotentialEnergy(minus)) /
          (2.0 * step);
      EXPECT_NEAR(forces[j], -gradient, 1e-7 * (1.0 + std::abs(gradient)))
          << "trial " << trial << " coordinate " << j;
    }
  }
}

// With damping and tau the non-conservative remainder f + dV/dq is the
// damping force and the input, which dissipate power
// -b_l (u_l' - l')^2 + tau u_l'.
TEST(Hopper1DTest, NonConservativePowerIsDampingPlusInput) {
  std::mt19937 rng(5);
  const Hopper1D model;
  const double damping = model.parameters().LegDamping();
  for (int trial = 0; trial < 10; ++trial) {
    const RandomState s = DrawState(model, &rng);
    const Vec1 tau(0.3 * (trial - 5));
    Hopper1DParameters conservative = model.parameters();
    conservative.zeta_l = 0.0;
    const Vec3 remainder =
        model.GeneralizedForces(s.q, s.qd, tau) -
        Hopper1D(conservative).GeneralizedForces(s.q, s.qd, Vec1(0.0));
    const double rate = s.qd[2] - s.qd[1];
    EXPECT_NEAR(
        remainder.dot(s.qd), -damping * rate * rate + tau[0] * s.qd[2], kTol);
  }
}

TEST(Hopper1DTest, JetEvaluationMatchesDouble) {
  using Jet = ceres::Jet<double, 3>;
  std::mt19937 rng(6);
  const Hopper1D model;
  for (int trial = 0; trial < 5; ++trial) {
    const RandomState s = DrawState(model, &rng);
    const double tau_value = 0.1 * trial;
    // Differentiate with respect to q.
    Vec<Jet, 3> q, qd;
    for (int i = 0; i < 3; ++i) {
      q[i] = Jet(s.q[i], i);
      qd[i] = Jet(s.qd[i]);
    }
    const Vec<Jet, 1> tau{Jet(tau_value)};
    const Vec1 tau_double(tau_value);

    const Mat<Jet, 3, 3> mass = model.MassMatrix(q);
    const Eigen::Matrix3d mass_double = model.MassMatrix(s.q);
    const Vec<Jet, 3> forces = model.GeneralizedForces(q, qd, tau);
    const Vec3 forces_double = model.GeneralizedForces(s.q, s.qd, tau_double);
    const Vec<Jet, 1> gaps = model.ContactGaps(q);
    const Mat<Jet, 1, 3> jacobian = model.ContactJacobian(q);
    const Eigen::Matrix<double, 1, 3> jacobian_double =
        model.ContactJacobian(s.q);
    // Equal up to rounding: Eigen may order the Jet and double reductions
    // differently.
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        EXPECT_DOUBLE_EQ(mass(i, j).a, mass_double(i, j));
      }
      EXPECT_NEAR(forces[i].a, forces_double[i], kTol);
      EXPECT_DOUBLE_EQ(jacobian(0, i).a, jacobian_double(0, i));
    }
    EXPECT_NEAR(gaps[0].a, model.ContactGaps(s.q)[0], kTol);
    EXPECT_NEAR(
        model.KineticEnergy(q, qd).a, model.KineticEnergy(s.q, s.qd), kTol);
    const Jet potential = model.PotentialEnergy(q);
    EXPECT_NEAR(potential.a, model.PotentialEnergy(s.q), kTol);

    // The derivative parts: d phi / dq = J and, with tau = 0 and zeta = 0
    // only, dV/dq = -f; here check dV/dq against its closed form.
    const Hopper1DParameters& p = model.parameters();
    const double deflection = p.l0 + s.q[2] - s.q[1];
    const Vec3 potential_gradient((p.m_mb + p.m3) * p.g,
                                  -p.m3 * p.g - p.k_l * deflection,
                                  p.k_l * deflection);
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(gaps[0].v[j], jacobian_double(0, j), kTol);
      EXPECT_NEAR(potential.v[j], potential_gradient[j], kTol);
    }
    // df/dq: only the spring terms depend on q.
    EXPECT_NEAR(forces[1].v[1], -p.k_l, kTol);
    EXPECT_NEAR(forces[1].v[2], p.k_l, kTol);
    EXPECT_NEAR(forces[2].v[1], p.k_l, kTol);
    EXPECT_NEAR(forces[2].v[2], -p.k_l, kTol);
    EXPECT_EQ(forces[0].v.cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(Hopper1DTest, DefaultParametersAreValid) {
  std::string error;
  EXPECT_TRUE(Hopper1DParameters().IsValid(&error)) << error;
  EXPECT_TRUE(Hopper1DParameters().IsValid(nullptr));
  // Non-negative fields accept zero.
  Hopper1DParameters p;
  p.zeta_l = 0.0;
  p.r_foot = 0.0;
  EXPECT_TRUE(p.IsValid(&error)) << error;
}

TEST(Hopper1DTest, IsValidRejectsNegativeMass) {
  Hopper1DParameters p;
  p.m_mb = -0.5;
  std::string error;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_NE(error.find("m_mb"), std::string::npos) << error;
  EXPECT_FALSE(p.IsValid(nullptr));
}

TEST(Hopper1DTest, IsValidRejectsNaN) {
  Hopper1DParameters p;
  p.m3 = std::numeric_limits<double>::quiet_NaN();
  std::string error;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_NE(error.find("m3"), std::string::npos) << error;
  EXPECT_NE(error.find("finite"), std::string::npos) << error;

  Hopper1DParameters q;
  q.r_foot = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(q.IsValid(&error));
  EXPECT_NE(error.find("r_foot"), std::string::npos) << error;
}

TEST(Hopper1DTest, IsValidRejectsZeroStiffness) {
  Hopper1DParameters p;
  p.k_l = 0.0;
  std::string error;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_NE(error.find("k_l"), std::string::npos) << error;
}

TEST(Hopper1DTest, IsValidRejectsNegativeDampingRatio) {
  Hopper1DParameters p;
  p.zeta_l = -0.1;
  std::string error;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_NE(error.find("zeta_l"), std::string::npos) << error;
}

TEST(Hopper1DTest, IsValidNamesEveryPositiveField) {
  for (const auto& field : Hopper1DParameters::Fields()) {
    if (field.domain != ParameterDomain::kPositive) continue;
    Hopper1DParameters p;
    p.*(field.member) = 0.0;
    std::string error;
    EXPECT_FALSE(p.IsValid(&error)) << field.name;
    EXPECT_EQ(error.rfind(field.name, 0), 0u) << error;
  }
}

}  // namespace
}  // namespace ceres_gait
