// Tests of the automatic detection of velocity-continuous coordinates
// (ceres_gait/models/continuous_coordinates.h) and of the forward dynamics
// (ceres_gait/models/forward_dynamics.h). For Hopper1D the impulse direction
// M^-1 J^T = (0, -1/m3, 0) makes y' and u_l' continuous and l' not, for the
// default and for other parameter values. Small models defined here check
// other patterns: a 2-DoF model whose contact moves both coordinates, a 3-DoF
// model with a coordinate decoupled from the contact, one whose contact
// Jacobian depends on the configuration and one with a tiny but nonzero
// coupling. ForwardDynamics is compared with M^-1 (f + J^T lambda) computed
// independently (closed form for the hopper, a dense LU solve for the others).
#include "ceres_gait/models/continuous_coordinates.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <random>

#include "ceres_gait/models/forward_dynamics.h"
#include "ceres_gait/models/hopper1d.h"

namespace ceres_gait {
namespace {

constexpr double kTol = 1e-12;

// Point mass on an inclined surface, q = (x, z), with a constant coupled mass
// matrix and a contact force acting along both coordinates: no coordinate is
// continuous.
struct InclinedPointMass {
  static constexpr int kNumCoordinates = 2;
  static constexpr int kNumInputs = 1;
  static constexpr int kNumContacts = 1;
  static constexpr int kNumContactForces = 1;

  Vec<double, 2> SampleConfiguration(const std::array<double, 2>& u) const {
    return Vec<double, 2>(u[0], 1.0 + 0.5 * u[1]);
  }
  template <typename T>
  Mat<T, 2, 2> MassMatrix(const Vec<T, 2>& /*q*/) const {
    Mat<T, 2, 2> mass;
    mass << T(2.0), T(0.3), T(0.3), T(1.0);
    return mass;
  }
  template <typename T>
  Vec<T, 2> GeneralizedForces(const Vec<T, 2>& q,
                              const Vec<T, 2>& qd,
                              const Vec<T, 1>& tau) const {
    return Vec<T, 2>(tau[0] - T(0.1) * qd[0], T(-1.0) - T(2.0) * q[1]);
  }
  template <typename T>
  Mat<T, 1, 2> ContactJacobian(const Vec<T, 2>& /*q*/) const {
    Mat<T, 1, 2> jacobian;
    jacobian << T(0.6), T(0.8);
    return jacobian;
  }
};

// Three coordinates; the third has its own inertia and is not touched by the
// contact, which pushes on the first only. Coordinates 0 and 1 are inertially
// coupled, so both jump; coordinate 2 is continuous.
struct DecoupledModel {
  static constexpr int kNumCoordinates = 3;
  static constexpr int kNumInputs = 1;
  static constexpr int kNumContacts = 1;
  static constexpr int kNumContactForces = 1;

  Vec<double, 3> SampleConfiguration(const std::array<double, 3>& u) const {
    return Vec<double, 3>(u[0], u[1], u[2]);
  }
  template <typename T>
  Mat<T, 3, 3> MassMatrix(const Vec<T, 3>& /*q*/) const {
    Mat<T, 3, 3> mass;
    mass << T(2.0), T(0.5), T(0.0),  //
        T(0.5), T(1.0), T(0.0),      //
        T(0.0), T(0.0), T(3.0);
    return mass;
  }
  template <typename T>
  Vec<T, 3> GeneralizedForces(const Vec<T, 3>& q,
                              const Vec<T, 3>& qd,
                              const Vec<T, 1>& tau) const {
    return Vec<T, 3>(-q[0], tau[0] - qd[1], T(0.5) * q[1] - tau[0]);
  }
  template <typename T>
  Mat<T, 1, 3> ContactJacobian(const Vec<T, 3>& /*q*/) const {
    Mat<T, 1, 3> jacobian;
    jacobian << T(1.0), T(0.0), T(0.0);
    return jacobian;
  }
};

// A configuration-dependent mass matrix and contact Jacobian (two contact
// force components) in which coordinate 1 is moved by the contact only
// through the configuration-dependent entry q0 of J: it is discontinuous at
// generic configurations even though its coupling vanishes at q0 = 0.
// Coordinate 2 is inertially and kinematically decoupled.
struct ConfigurationDependentModel {
  static constexpr int kNumCoordinates = 3;
  static constexpr int kNumInputs = 1;
  static constexpr int kNumContacts = 1;
  static constexpr int kNumContactForces = 2;

  Vec<double, 3> SampleConfiguration(const std::array<double, 3>& u) const {
    return Vec<double, 3>(u[0], u[1], u[2]);
  }
  template <typename T>
  Mat<T, 3, 3> MassMatrix(const Vec<T, 3>& q) const {
    using std::cos;
    Mat<T, 3, 3> mass;
    mass << T(2.0), T(0.0), T(0.0),                   //
        T(0.0), T(1.5) + T(0.5) * cos(q[0]), T(0.0),  //
        T(0.0), T(0.0), T(1.0);
    return mass;
  }
  template <typename T>
  Vec<T, 3> GeneralizedForces(const Vec<T, 3>& q,
                              const Vec<T, 3>& qd,
                              const Vec<T, 1>& tau) const {
    using std::sin;
    return Vec<T, 3>(-sin(q[0]), tau[0] - qd[1] * qd[0], -q[2]);
  }
  template <typename T>
  Mat<T, 2, 3> ContactJacobian(const Vec<T, 3>& q) const {
    Mat<T, 2, 3> jacobian;
    jacobian << T(1.0), T(0.0), T(0.0),  //
        T(0.0), q[0], T(0.0);
    return jacobian;
  }
};

// Coordinate 1 is coupled to the contact with a tiny (but nonzero) weight: it
// must not be taken for continuous.
struct WeaklyCoupledModel {
  static constexpr int kNumCoordinates = 2;
  static constexpr int kNumInputs = 1;
  static constexpr int kNumContacts = 1;
  static constexpr int kNumContactForces = 1;

  Vec<double, 2> SampleConfiguration(const std::array<double, 2>& u) const {
    return Vec<double, 2>(u[0], u[1]);
  }
  template <typename T>
  Mat<T, 2, 2> MassMatrix(const Vec<T, 2>& /*q*/) const {
    return Mat<T, 2, 2>::Identity();
  }
  template <typename T>
  Mat<T, 1, 2> ContactJacobian(const Vec<T, 2>& /*q*/) const {
    Mat<T, 1, 2> jacobian;
    jacobian << T(1.0), T(1e-6);
    return jacobian;
  }
};

TEST(ContinuousCoordinatesTest, Hopper1DDefaultParameters) {
  const std::array<bool, 3> continuous =
      DetectContinuousCoordinates(Hopper1D());
  EXPECT_TRUE(continuous[0]) << "y";
  EXPECT_FALSE(continuous[1]) << "l";
  EXPECT_TRUE(continuous[2]) << "u_l";
}

TEST(ContinuousCoordinatesTest, Hopper1DOtherParameters) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> positive(0.01, 5.0);
  for (int trial = 0; trial < 10; ++trial) {
    Hopper1DParameters p;
    p.m_mb = positive(rng);
    p.m3 = positive(rng);
    p.m_r = positive(rng);
    p.k_l = 10.0 * positive(rng);
    p.l0 = positive(rng);
    p.r_foot = 0.1 * positive(rng);
    const std::array<bool, 3> expected = {true, false, true};
    EXPECT_EQ(DetectContinuousCoordinates(Hopper1D(p)), expected)
        << "m_mb " << p.m_mb << " m3 " << p.m3 << " m_r " << p.m_r;
    // Other sampling options give the same answer.
    ContinuousCoordinateOptions options;
    options.num_samples = 3;
    options.seed = 1000 + trial;
    EXPECT_EQ(DetectContinuousCoordinates(Hopper1D(p), options), expected);
  }
}

TEST(ContinuousCoordinatesTest, ContactOnBothCoordinates) {
  const std::array<bool, 2> expected = {false, false};
  EXPECT_EQ(DetectContinuousCoordinates(InclinedPointMass()), expected);
}

TEST(ContinuousCoordinatesTest, DecoupledCoordinateIsContinuous) {
  const std::array<bool, 3> expected = {false, false, true};
  EXPECT_EQ(DetectContinuousCoordinates(DecoupledModel()), expected);
}

TEST(ContinuousCoordinatesTest, ConfigurationDependentCoupling) {
  const std::array<bool, 3> expected = {false, false, true};
  EXPECT_EQ(DetectContinuousCoordinates(ConfigurationDependentModel()),
            expected);
}

TEST(ContinuousCoordinatesTest, WeakCouplingIsNotContinuous) {
  const std::array<bool, 2> expected = {false, false};
  EXPECT_EQ(DetectContinuousCoordinates(WeaklyCoupledModel()), expected);
  // With a (too) loose tolerance the weak coupling is taken for zero.
  ContinuousCoordinateOptions loose;
  loose.relative_tolerance = 1e-3;
  const std::array<bool, 2> loose_expected = {false, true};
  EXPECT_EQ(DetectContinuousCoordinates(WeaklyCoupledModel(), loose),
            loose_expected);
}

TEST(ForwardDynamicsTest, Hopper1DClosedForm) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Hopper1D model;
  const Hopper1DParameters& p = model.parameters();
  for (int trial = 0; trial < 20; ++trial) {
    const Vec<double, 3> q =
        model.SampleConfiguration({unit(rng), unit(rng), unit(rng)});
    const Vec<double, 3> qd(unit(rng), unit(rng), unit(rng));
    const Vec<double, 1> tau(unit(rng));
    const Vec<double, 1> lambda(1.0 + unit(rng));
    // Closed form of M q'' = F with F = f + J^T lambda:
    //   (m_mb + m3) y'' - m3 l'' = F_0,  -m3 y'' + m3 l'' = F_1,
    //   m_r u'' = F_2
    // so m_mb y'' = F_0 + F_1, l'' = y'' + F_1 / m3.
    const double spring =
        p.k_l * (p.l0 + q[2] - q[1]) + p.LegDamping() * (qd[2] - qd[1]);
    const double f0 = -(p.m_mb + p.m3) * p.g + lambda[0];
    const double f1 = p.m3 * p.g + spring - lambda[0];
    const double f2 = tau[0] - spring;
    const double ydd = (f0 + f1) / p.m_mb;
    const double ldd = ydd + f1 / p.m3;
    const double udd = f2 / p.m_r;
    const Vec<double, 3> qdd =
        ForwardDynamics<Hopper1D, double>(model, q, qd, tau, lambda);
    EXPECT_NEAR(qdd[0], ydd, 1e-12 * (1.0 + std::abs(ydd)));
    EXPECT_NEAR(qdd[1], ldd, 1e-12 * (1.0 + std::abs(ldd)));
    EXPECT_NEAR(qdd[2], udd, 1e-12 * (1.0 + std::abs(udd)));
  }
}

TEST(ForwardDynamicsTest, Hopper1DFreeFallAndImpulseDirection) {
  const Hopper1D model;
  // Spring at rest, no motion, no force: both bodies fall at -g.
  const Vec<double, 3> q(1.5, 1.0, 0.0);
  const Vec<double, 3> zero = Vec<double, 3>::Zero();
  const Vec<double, 3> qdd = ForwardDynamics<Hopper1D, double>(
      model, q, zero, Vec<double, 1>(0.0), Vec<double, 1>(0.0));
  EXPECT_NEAR(qdd[0], -1.0, kTol);
  EXPECT_NEAR(qdd[1], 0.0, kTol);
  EXPECT_NEAR(qdd[2], 0.0, kTol);
  // A unit normal force changes the acceleration by M^-1 J^T = (0, -1/m3, 0).
  const Vec<double, 3> pushed = ForwardDynamics<Hopper1D, double>(
      model, q, zero, Vec<double, 1>(0.0), Vec<double, 1>(1.0));
  EXPECT_NEAR(pushed[0] - qdd[0], 0.0, kTol);
  EXPECT_NEAR(pushed[1] - qdd[1], -1.0 / 0.05, 1e-10);
  EXPECT_NEAR(pushed[2] - qdd[2], 0.0, kTol);
}

template <typename Model>
void ExpectForwardDynamicsMatchesDenseSolve(const Model& model, unsigned seed) {
  constexpr int kN = Model::kNumCoordinates;
  constexpr int kC = Model::kNumContactForces;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    std::array<double, kN> u;
    for (double& value : u) value = unit(rng);
    const Vec<double, kN> q = model.SampleConfiguration(u);
    Vec<double, kN> qd;
    for (int i = 0; i < kN; ++i) qd[i] = unit(rng);
    const Vec<double, 1> tau(unit(rng));
    Vec<double, kC> lambda;
    for (int i = 0; i < kC; ++i) lambda[i] = 1.0 + unit(rng);
    const Mat<double, kN, kN> mass = model.MassMatrix(q);
    const Vec<double, kN> forces =
        model.GeneralizedForces(q, qd, tau) +
        model.ContactJacobian(q).transpose() * lambda;
    const Vec<double, kN> expected = mass.fullPivLu().solve(forces);
    const Vec<double, kN> actual =
        ForwardDynamics<Model, double>(model, q, qd, tau, lambda);
    EXPECT_LT((actual - expected).cwiseAbs().maxCoeff(), 1e-12)
        << actual.transpose() << " vs " << expected.transpose();
    // And M q'' reproduces the forces.
    EXPECT_LT((mass * actual - forces).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(ForwardDynamicsTest, SmallModelsMatchDenseSolve) {
  ExpectForwardDynamicsMatchesDenseSolve(InclinedPointMass(), 9);
  ExpectForwardDynamicsMatchesDenseSolve(DecoupledModel(), 10);
  ExpectForwardDynamicsMatchesDenseSolve(ConfigurationDependentModel(), 11);
  ExpectForwardDynamicsMatchesDenseSolve(Hopper1D(), 12);
}

}  // namespace
}  // namespace ceres_gait
