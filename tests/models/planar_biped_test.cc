// Tests of the planar biped model (ceres_gait/models/planar_biped.h) and,
// through it, of the planar-kinematics helper
// (ceres_gait/models/planar_kinematics.h).
//
// The reference is an independent derivation written here from docs/method.md
// section 2.2: the body poses (centre position and angle) are spelled out
// directly, their Jacobians are taken by central differences, the mass
// matrix is assembled from them, and the conservative generalised forces
// follow from the Euler-Lagrange equations of L = T - V with finite-
// difference derivatives of that mass matrix (Christoffel form) and of V.
// Against it: M (symmetric positive definite, equal to the reference), the
// Coriolis + gravity (+ spring) forces, and the damping and input power.
// Also: energy conservation of the unactuated undamped flight dynamics under
// RK4, the contact Jacobian against differences of the rolling contact point,
// Jet evaluation, parameter validation, the detected velocity-continuous
// coordinates (with the measured rows of M^-1 J^T) and the mirror symmetry.
#include "ceres_gait/models/planar_biped.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <string>

#include "ceres/jet.h"
#include "ceres_gait/models/continuous_coordinates.h"
#include "ceres_gait/models/forward_dynamics.h"

namespace ceres_gait {
namespace {

constexpr int kN = PlanarBiped::kNumCoordinates;
using VecN = Vec<double, kN>;
using MatN = Mat<double, kN, kN>;
using Vec4 = Vec<double, 4>;
using Params = PlanarBipedParameters;

constexpr double kTol = 1e-12;
const Vec4 kZeroInputs = Vec4::Zero();
const VecN kZeroVelocities = VecN::Zero();

// ---------------------------------------------------------------------------
// Independent reference, written from docs/method.md section 2.2 without the
// helper.

struct ReferenceBody {
  double mass;
  double inertia;
  Eigen::Vector3d pose;  // (centre x, centre y, angle)
};

std::array<ReferenceBody, 5> ReferenceBodies(const Params& p, const VecN& q) {
  const double x = q[0], y = q[1], phi = q[2];
  std::array<ReferenceBody, 5> bodies;
  bodies[0] = {p.m1, p.j1, Eigen::Vector3d(x, y, phi)};
  for (int leg = 0; leg < 2; ++leg) {
    const double theta = phi + q[3 + 2 * leg];
    const double l = q[4 + 2 * leg];
    bodies[1 + 2 * leg] = {
        p.m2,
        p.j2,
        Eigen::Vector3d(
            x + p.l2 * std::sin(theta), y - p.l2 * std::cos(theta), theta)};
    bodies[2 + 2 * leg] = {p.m3,
                           p.j3,
                           Eigen::Vector3d(x + (l - p.l3) * std::sin(theta),
                                           y - (l - p.l3) * std::cos(theta),
                                           theta)};
  }
  return bodies;
}

// Gravity of the five links plus the four springs.
double ReferencePotential(const Params& p, const VecN& q) {
  double energy = 0.0;
  for (const ReferenceBody& body : ReferenceBodies(p, q)) {
    energy += body.mass * p.g * body.pose[1];
  }
  for (int leg = 0; leg < 2; ++leg) {
    const double dl = p.l0 + q[8 + 2 * leg] - q[4 + 2 * leg];
    const double da = p.alpha0 + q[7 + 2 * leg] - q[3 + 2 * leg];
    energy += 0.5 * p.k_l * dl * dl + 0.5 * p.k_alpha * da * da;
  }
  return energy;
}

// M = sum m J_xy^T J_xy + j J_angle^T J_angle + motor inertias, with the pose
// Jacobians by central differences.
MatN ReferenceMassMatrix(const Params& p, const VecN& q) {
  const double step = 1e-5;
  std::array<Eigen::Matrix<double, 3, kN>, 5> jacobians;
  for (int k = 0; k < kN; ++k) {
    VecN plus = q, minus = q;
    plus[k] += step;
    minus[k] -= step;
    const auto bodies_plus = ReferenceBodies(p, plus);
    const auto bodies_minus = ReferenceBodies(p, minus);
    for (int b = 0; b < 5; ++b) {
      jacobians[b].col(k) =
          (bodies_plus[b].pose - bodies_minus[b].pose) / (2.0 * step);
    }
  }
  const auto bodies = ReferenceBodies(p, q);
  MatN mass = MatN::Zero();
  for (int b = 0; b < 5; ++b) {
    const auto translation = jacobians[b].topRows<2>();
    const auto rotation = jacobians[b].row(2);
    mass += bodies[b].mass * translation.transpose() * translation +
            bodies[b].inertia * rotation.transpose() * rotation;
  }
  for (int leg = 0; leg < 2; ++leg) {
    mass(7 + 2 * leg, 7 + 2 * leg) += p.j_alpha;
    mass(8 + 2 * leg, 8 + 2 * leg) += p.m_l;
  }
  return mass;
}

// Five-point central difference of a function of q along coordinate k.
template <typename F>
auto FivePointDerivative(const F& function, const VecN& q, int k, double h)
    -> decltype(function(q)) {
  VecN q1 = q, q2 = q, q3 = q, q4 = q;
  q1[k] -= 2.0 * h;
  q2[k] -= h;
  q3[k] += h;
  q4[k] += 2.0 * h;
  return (function(q1) - 8.0 * function(q2) + 8.0 * function(q3) -
          function(q4)) /
         (12.0 * h);
}

// The conservative generalised forces from the Euler-Lagrange equations of
// L = 1/2 q'^T M(q) q' - V(q): with d/dt(dT/dq') = M q'' + (dM/dt) q',
//   f_j = -sum_k (dM/dq_k q'_k q')_j + 1/2 q'^T (dM/dq_j) q' - dV/dq_j.
VecN ReferenceConservativeForces(const Params& p,
                                 const VecN& q,
                                 const VecN& qd) {
  const double h = 1e-2;
  const auto mass_of = [&p](const VecN& x) -> MatN {
    return ReferenceMassMatrix(p, x);
  };
  const auto potential_of = [&p](const VecN& x) {
    return ReferencePotential(p, x);
  };
  MatN mass_rate = MatN::Zero();  // dM/dt = sum_k dM/dq_k q'_k
  VecN dt_dq;                     // dT/dq_j = 1/2 q'^T dM/dq_j q'
  for (int k = 0; k < kN; ++k) {
    const MatN dmass = FivePointDerivative(mass_of, q, k, h);
    mass_rate += dmass * qd[k];
    dt_dq[k] = 0.5 * qd.dot(dmass * qd);
  }
  VecN forces = -mass_rate * qd + dt_dq;
  for (int j = 0; j < kN; ++j) {
    forces[j] -= FivePointDerivative(potential_of, q, j, 1e-3);
  }
  return forces;
}

// Contact point of foot `leg` as it rolls: (x + l sin theta + r theta,
// y - l cos theta - r).
Eigen::Vector2d ReferenceContactPoint(const Params& p, const VecN& q, int leg) {
  const double theta = q[2] + q[3 + 2 * leg];
  const double l = q[4 + 2 * leg];
  return Eigen::Vector2d(q[0] + l * std::sin(theta) + p.r_foot * theta,
                         q[1] - l * std::cos(theta) - p.r_foot);
}

// ---------------------------------------------------------------------------

struct RandomState {
  VecN q;
  VecN qd;
};

RandomState DrawState(const PlanarBiped& model,
                      double speed,
                      std::mt19937* rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::array<double, kN> u;
  for (double& value : u) value = unit(*rng);
  RandomState state;
  state.q = model.SampleConfiguration(u);
  for (int i = 0; i < kN; ++i) state.qd[i] = speed * unit(*rng);
  return state;
}

Params RandomParameters(std::mt19937* rng) {
  std::uniform_real_distribution<double> scale(0.5, 2.0);
  Params p;
  p.m1 *= scale(*rng);
  p.m2 *= scale(*rng);
  p.m3 *= scale(*rng);
  p.j1 *= scale(*rng);
  p.j2 *= scale(*rng);
  p.j3 *= scale(*rng);
  p.l2 *= scale(*rng);
  p.l3 *= scale(*rng);
  p.r_foot *= scale(*rng);
  p.alpha0 = 0.1 * (scale(*rng) - 1.0);
  p.k_l *= scale(*rng);
  p.k_alpha *= scale(*rng);
  p.m_l *= scale(*rng);
  p.j_alpha *= scale(*rng);
  p.g *= scale(*rng);
  return p;
}

double MaxAbs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

TEST(PlanarBipedTest, StaticLayout) {
  EXPECT_EQ(PlanarBiped::kNumCoordinates, 11);
  EXPECT_EQ(PlanarBiped::kNumInputs, 4);
  EXPECT_EQ(PlanarBiped::kNumContacts, 2);
  EXPECT_EQ(PlanarBiped::kNumContactForces, 4);
  EXPECT_STREQ(PlanarBiped::Name(), "planar_biped");
  EXPECT_STREQ(PlanarBiped::CoordinateNames()[2], "phi");
  EXPECT_STREQ(PlanarBiped::CoordinateNames()[10], "u_lR");
  EXPECT_STREQ(PlanarBiped::InputNames()[1], "tau_lL");
  EXPECT_STREQ(PlanarBiped::ContactForceNames()[3], "lambda_yR");
  EXPECT_EQ(PlanarBiped::NormalForceIndex(0), 1);
  EXPECT_EQ(PlanarBiped::NormalForceIndex(1), 3);
  EXPECT_EQ(PlanarBiped::TangentialForceIndex(0), 0);
  EXPECT_EQ(PlanarBiped::TangentialForceIndex(1), 2);
  EXPECT_EQ(PlanarBiped::MotorCoordinates(), (std::array<int, 4>{7, 8, 9, 10}));
}

TEST(PlanarBipedTest, DampingFromParameters) {
  const Params p;
  const double j_leg = 0.002 + 0.75 * 0.75 * 0.05 + 0.002 + 0.25 * 0.25 * 0.1;
  EXPECT_NEAR(p.LegInertia(), j_leg, kTol);
  EXPECT_NEAR(p.LegDamping(), 2.0 * 0.2 * std::sqrt(10.0 * 0.05), kTol);
  EXPECT_NEAR(p.HipDamping(), 2.0 * 0.2 * std::sqrt(5.0 * j_leg), kTol);
}

TEST(PlanarBipedTest, MassMatrixIsSymmetricPositiveDefinite) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const PlanarBiped model(trial == 0 ? Params() : RandomParameters(&rng));
    const VecN q = DrawState(model, 0.0, &rng).q;
    const MatN mass = model.MassMatrix(q);
    EXPECT_LT(MaxAbs(mass - mass.transpose()), kTol) << "trial " << trial;
    const Eigen::SelfAdjointEigenSolver<MatN> eigen(mass);
    ASSERT_EQ(eigen.info(), Eigen::Success);
    EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0) << mass;
    EXPECT_EQ(mass.llt().info(), Eigen::Success);
    // Motors decoupled.
    for (int m = 7; m < kN; ++m) {
      for (int j = 0; j < kN; ++j) {
        if (j != m) {
          EXPECT_EQ(mass(m, j), 0.0);
        }
      }
    }
  }
}

TEST(PlanarBipedTest, MassMatrixMatchesIndependentDerivation) {
  std::mt19937 rng(2);
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const Params p = trial == 0 ? Params() : RandomParameters(&rng);
    const PlanarBiped model(p);
    const VecN q = DrawState(model, 0.0, &rng).q;
    const MatN mass = model.MassMatrix(q);
    const MatN reference = ReferenceMassMatrix(p, q);
    const double error = MaxAbs(mass - reference) / MaxAbs(reference);
    worst = std::max(worst, error);
    EXPECT_LT(error, 1e-8) << "trial " << trial << "\n"
                           << mass << "\n\n"
                           << reference;
  }
  std::cout << "max relative |M - M_ref| = " << worst << "\n";
}

// f at tau = 0 and zero damping is the Coriolis + gravity + spring force;
// compared with the Euler-Lagrange reference, also with the springs removed
// (k = 0, an invalid but evaluable parameter set) to isolate Coriolis +
// gravity.
TEST(PlanarBipedTest, ConservativeForcesMatchEulerLagrange) {
  std::mt19937 rng(3);
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    Params p = trial == 0 ? Params() : RandomParameters(&rng);
    p.zeta_l = 0.0;
    p.zeta_alpha = 0.0;
    if (trial % 2 == 1) {
      p.k_l = 0.0;
      p.k_alpha = 0.0;
    }
    const PlanarBiped model(p);
    const RandomState s = DrawState(model, 1.0, &rng);
    const VecN forces = model.GeneralizedForces(s.q, s.qd, kZeroInputs);
    const VecN reference = ReferenceConservativeForces(p, s.q, s.qd);
    const double error =
        MaxAbs(forces - reference) / (1.0 + reference.cwiseAbs().maxCoeff());
    worst = std::max(worst, error);
    EXPECT_LT(error, 1e-5) << "trial " << trial << "\nmodel     "
                           << forces.transpose() << "\nreference "
                           << reference.transpose();
    // The velocity-dependent part is quadratic in q': f(q, 0, 0) = -dV/dq.
    const VecN static_forces =
        model.GeneralizedForces(s.q, kZeroVelocities, kZeroInputs);
    const VecN static_reference =
        ReferenceConservativeForces(p, s.q, VecN::Zero());
    EXPECT_LT(MaxAbs(static_forces - static_reference), 1e-9);
  }
  std::cout << "max relative |f - f_EulerLagrange| = " << worst << "\n";
}

// The damping and the inputs are the non-conservative remainder; its power
// is -b_l sum (u_l' - l')^2 - b_alpha sum (u_alpha' - alpha')^2 + tau . u'.
TEST(PlanarBipedTest, NonConservativePowerIsDampingPlusInput) {
  std::mt19937 rng(4);
  const PlanarBiped model;
  Params conservative = model.parameters();
  conservative.zeta_l = 0.0;
  conservative.zeta_alpha = 0.0;
  const double b_l = model.parameters().LegDamping();
  const double b_a = model.parameters().HipDamping();
  for (int trial = 0; trial < 10; ++trial) {
    const RandomState s = DrawState(model, 1.0, &rng);
    const Vec4 tau = Vec4::Random();
    const VecN remainder =
        model.GeneralizedForces(s.q, s.qd, tau) -
        PlanarBiped(conservative).GeneralizedForces(s.q, s.qd, kZeroInputs);
    double expected = 0.0;
    for (int leg = 0; leg < 2; ++leg) {
      const double rate_a = s.qd[7 + 2 * leg] - s.qd[3 + 2 * leg];
      const double rate_l = s.qd[8 + 2 * leg] - s.qd[4 + 2 * leg];
      expected += -b_a * rate_a * rate_a - b_l * rate_l * rate_l +
                  tau[2 * leg] * s.qd[7 + 2 * leg] +
                  tau[2 * leg + 1] * s.qd[8 + 2 * leg];
    }
    EXPECT_NEAR(remainder.dot(s.qd), expected, 1e-12);
    // Nothing acts on x, y, phi.
    EXPECT_NEAR(remainder.head<3>().cwiseAbs().maxCoeff(), 0.0, kTol);
  }
}

TEST(PlanarBipedTest, FlightEnergyIsConservedUnderRk4) {
  std::mt19937 rng(5);
  Params p;
  p.zeta_l = 0.0;
  p.zeta_alpha = 0.0;
  const PlanarBiped model(p);
  const Vec4 tau = Vec4::Zero();
  const Vec4 lambda = Vec4::Zero();
  using State = Eigen::Matrix<double, 2 * kN, 1>;
  const auto derivative = [&](const State& x) {
    State dx;
    const VecN q = x.head<kN>(), qd = x.tail<kN>();
    dx.head<kN>() = qd;
    dx.tail<kN>() = ForwardDynamics(model, q, qd, tau, lambda);
    return dx;
  };
  const auto energy = [&](const State& x) {
    const VecN q = x.head<kN>(), qd = x.tail<kN>();
    return model.KineticEnergy(q, qd) + model.PotentialEnergy(q);
  };
  for (int trial = 0; trial < 3; ++trial) {
    const RandomState s = DrawState(model, 0.5, &rng);
    State x;
    x << s.q, s.qd;
    const double e0 = energy(x);
    const double h = 1e-4;
    double worst = 0.0;
    for (int step = 0; step < 10000; ++step) {
      const State k1 = derivative(x);
      const State k2 = derivative(x + 0.5 * h * k1);
      const State k3 = derivative(x + 0.5 * h * k2);
      const State k4 = derivative(x + h * k3);
      x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      worst = std::max(worst, std::abs(energy(x) - e0) / std::abs(e0));
    }
    std::cout << "trial " << trial << ": E(0) = " << e0
              << ", max |E(t) - E(0)| / |E(0)| = " << worst << "\n";
    EXPECT_LT(worst, 1e-8);
    // The state actually moved (the test is not vacuous).
    EXPECT_GT((x.head<kN>() - s.q).norm(), 0.1);
  }
}

TEST(PlanarBipedTest, ContactGapsAndNominalConfiguration) {
  Params p;
  p.alpha0 = 0.2;
  for (const Params& params : {Params(), p}) {
    const PlanarBiped model(params);
    const VecN q = model.NominalConfiguration();
    EXPECT_LT(model.ContactGaps(q).cwiseAbs().maxCoeff(), kTol);
    // Springs at rest: only gravity acts.
    EXPECT_NEAR(model.PotentialEnergy(q), ReferencePotential(params, q), kTol);
  }
  std::mt19937 rng(6);
  const PlanarBiped model;
  for (int trial = 0; trial < 10; ++trial) {
    const VecN q = DrawState(model, 0.0, &rng).q;
    const auto gaps = model.ContactGaps(q);
    for (int leg = 0; leg < 2; ++leg) {
      EXPECT_NEAR(gaps[leg],
                  ReferenceContactPoint(model.parameters(), q, leg)[1],
                  kTol);
    }
  }
}

TEST(PlanarBipedTest, ContactJacobianMatchesRollingContactPoint) {
  std::mt19937 rng(7);
  const double step = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    const Params p = trial == 0 ? Params() : RandomParameters(&rng);
    const PlanarBiped model(p);
    const VecN q = DrawState(model, 0.0, &rng).q;
    const Mat<double, 4, kN> jacobian = model.ContactJacobian(q);
    Mat<double, 4, kN> reference;
    for (int k = 0; k < kN; ++k) {
      VecN plus = q, minus = q;
      plus[k] += step;
      minus[k] -= step;
      for (int leg = 0; leg < 2; ++leg) {
        const Eigen::Vector2d d = (ReferenceContactPoint(p, plus, leg) -
                                   ReferenceContactPoint(p, minus, leg)) /
                                  (2.0 * step);
        reference(PlanarBiped::TangentialForceIndex(leg), k) = d[0];
        reference(PlanarBiped::NormalForceIndex(leg), k) = d[1];
      }
    }
    EXPECT_LT(MaxAbs(jacobian - reference), 1e-8) << jacobian << "\n\n"
                                                  << reference;
    // The rolling term r_foot is present in d x_contact / d theta.
    const double theta = q[2] + q[3];
    EXPECT_NEAR(jacobian(0, 2), q[4] * std::cos(theta) + p.r_foot, kTol);
    // Motors have zero columns.
    EXPECT_EQ(jacobian.rightCols<4>().cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(PlanarBipedTest, JetEvaluationMatchesDouble) {
  using Jet = ceres::Jet<double, kN>;
  std::mt19937 rng(8);
  const PlanarBiped model;
  for (int trial = 0; trial < 5; ++trial) {
    const RandomState s = DrawState(model, 1.0, &rng);
    const Vec4 tau_double = Vec4::Random();
    Vec<Jet, kN> q, qd, qd_zero;
    for (int i = 0; i < kN; ++i) {
      q[i] = Jet(s.q[i], i);  // differentiate with respect to q
      qd[i] = Jet(s.qd[i]);
      qd_zero[i] = Jet(0.0);
    }
    Vec<Jet, 4> tau, tau_zero;
    for (int i = 0; i < 4; ++i) {
      tau[i] = Jet(tau_double[i]);
      tau_zero[i] = Jet(0.0);
    }
    const Mat<Jet, kN, kN> mass = model.MassMatrix(q);
    const MatN mass_double = model.MassMatrix(s.q);
    const Vec<Jet, kN> forces = model.GeneralizedForces(q, qd, tau);
    const VecN forces_double = model.GeneralizedForces(s.q, s.qd, tau_double);
    const Vec<Jet, 2> gaps = model.ContactGaps(q);
    const Mat<Jet, 4, kN> jacobian = model.ContactJacobian(q);
    const Mat<double, 4, kN> jacobian_double = model.ContactJacobian(s.q);
    for (int i = 0; i < kN; ++i) {
      for (int j = 0; j < kN; ++j) {
        EXPECT_NEAR(mass(i, j).a, mass_double(i, j), kTol);
      }
      EXPECT_NEAR(forces[i].a, forces_double[i], kTol);
      for (int r = 0; r < 4; ++r) {
        EXPECT_NEAR(jacobian(r, i).a, jacobian_double(r, i), kTol);
      }
    }
    EXPECT_NEAR(gaps[0].a, model.ContactGaps(s.q)[0], kTol);
    EXPECT_NEAR(gaps[1].a, model.ContactGaps(s.q)[1], kTol);
    EXPECT_NEAR(
        model.KineticEnergy(q, qd).a, model.KineticEnergy(s.q, s.qd), kTol);
    const Jet potential = model.PotentialEnergy(q);
    EXPECT_NEAR(potential.a, model.PotentialEnergy(s.q), kTol);
    EXPECT_NEAR(PlanarBiped::Mirror(q)[3].a, s.q[5], 0.0);

    // Derivative parts: d phi_y / dq is the normal row of J, and
    // dV/dq = -f(q, 0, 0).
    const Vec<Jet, kN> static_forces =
        model.GeneralizedForces(q, qd_zero, tau_zero);
    for (int j = 0; j < kN; ++j) {
      EXPECT_NEAR(gaps[0].v[j], jacobian_double(1, j), kTol);
      EXPECT_NEAR(gaps[1].v[j], jacobian_double(3, j), kTol);
      EXPECT_NEAR(potential.v[j], -static_forces[j].a, 1e-11);
    }
  }
}

TEST(PlanarBipedTest, DefaultParametersAreValid) {
  std::string error;
  EXPECT_TRUE(Params().IsValid(&error)) << error;
  EXPECT_TRUE(Params().IsValid(nullptr));
  Params p;
  p.zeta_l = 0.0;
  p.zeta_alpha = 0.0;
  p.r_foot = 0.0;
  p.alpha0 = -0.3;
  EXPECT_TRUE(p.IsValid(&error)) << error;
  EXPECT_EQ(Params::Fields().size(), 19u);
}

TEST(PlanarBipedTest, IsValidRejectsNegativeMass) {
  Params p;
  p.m2 = -0.1;
  std::string error;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_EQ(error.rfind("m2", 0), 0u) << error;
  EXPECT_FALSE(p.IsValid(nullptr));
}

TEST(PlanarBipedTest, IsValidRejectsNaN) {
  Params p;
  p.j_alpha = std::numeric_limits<double>::quiet_NaN();
  std::string error;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_EQ(error.rfind("j_alpha", 0), 0u) << error;
  EXPECT_NE(error.find("finite"), std::string::npos) << error;

  Params q;
  q.alpha0 = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(q.IsValid(&error));
  EXPECT_EQ(error.rfind("alpha0", 0), 0u) << error;
}

TEST(PlanarBipedTest, IsValidNamesEveryPositiveField) {
  for (const auto& field : Params::Fields()) {
    if (field.domain == ParameterDomain::kAny) continue;
    Params p;
    p.*(field.member) =
        field.domain == ParameterDomain::kPositive ? 0.0 : -1e-3;
    std::string error;
    EXPECT_FALSE(p.IsValid(&error)) << field.name;
    EXPECT_EQ(error.rfind(field.name, 0), 0u) << error;
  }
}

// Expected (docs/method.md section 2.3): phi and the four motors. The hips sit
// at the main-body centre, so a foot impulse reaches the main body only as a
// force through its centre and cannot change phi'; the motors are decoupled and
// have zero columns in J.
TEST(PlanarBipedTest, ContinuousCoordinatesArePhiAndMotors) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 4; ++trial) {
    const Params p = trial == 0 ? Params() : RandomParameters(&rng);
    const PlanarBiped model(p);
    const std::array<bool, kN> continuous = DetectContinuousCoordinates(model);
    std::array<bool, kN> expected{};
    for (int i : {2, 7, 8, 9, 10}) expected[i] = true;
    EXPECT_EQ(continuous, expected) << "trial " << trial;

    // The measured rows of M^-1 J^T (same sampling as the detector).
    std::mt19937 sample_rng(ContinuousCoordinateOptions().seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::array<double, kN> row_max{};
    for (int s = 0; s < ContinuousCoordinateOptions().num_samples; ++s) {
      std::array<double, kN> u;
      for (double& value : u) value = unit(sample_rng);
      const VecN q = model.SampleConfiguration(u);
      const Mat<double, kN, 4> coupling =
          model.MassMatrix(q).llt().solve(model.ContactJacobian(q).transpose());
      for (int i = 0; i < kN; ++i) {
        row_max[i] =
            std::max(row_max[i], coupling.row(i).cwiseAbs().maxCoeff());
      }
    }
    if (trial == 0) {
      std::cout << "max |M^-1 J^T| per row (default parameters):\n";
      for (int i = 0; i < kN; ++i) {
        std::cout << "  " << PlanarBiped::CoordinateNames()[i] << ": "
                  << row_max[i] << "\n";
      }
    }
    const double overall = *std::max_element(row_max.begin(), row_max.end());
    EXPECT_LT(row_max[2], 1e-12 * overall) << "phi row, trial " << trial;
  }
}

TEST(PlanarBipedTest, MirrorTwiceIsIdentityAndSwapsLegs) {
  std::mt19937 rng(10);
  const PlanarBiped model;
  // Permutation of coordinates and of inputs / forces (pairs L <-> R).
  MatN permutation = MatN::Zero();
  for (int i = 0; i < kN; ++i) {
    VecN unit = VecN::Zero();
    unit[i] = 1.0;
    permutation.col(i) = PlanarBiped::Mirror(unit);
  }
  Mat<double, 4, 4> swap_pairs = Mat<double, 4, 4>::Zero();
  swap_pairs(0, 2) = swap_pairs(2, 0) = swap_pairs(1, 3) = swap_pairs(3, 1) =
      1.0;
  for (int trial = 0; trial < 10; ++trial) {
    const RandomState s = DrawState(model, 1.0, &rng);
    const VecN mirrored = PlanarBiped::Mirror(s.q);
    EXPECT_EQ(PlanarBiped::Mirror(mirrored), s.q);
    EXPECT_EQ(mirrored.head<3>(), s.q.head<3>());
    EXPECT_EQ(mirrored[3], s.q[5]);
    EXPECT_EQ(mirrored[4], s.q[6]);
    EXPECT_EQ(mirrored[7], s.q[9]);
    EXPECT_EQ(mirrored[8], s.q[10]);
    // The model is symmetric under the swap.
    const Vec4 tau = Vec4::Random();
    const Vec4 mirrored_tau = swap_pairs * tau;
    const VecN mirrored_qd = PlanarBiped::Mirror(s.qd);
    EXPECT_LT(
        MaxAbs(model.MassMatrix(mirrored) -
               permutation * model.MassMatrix(s.q) * permutation.transpose()),
        kTol);
    EXPECT_LT(
        MaxAbs(model.GeneralizedForces(mirrored, mirrored_qd, mirrored_tau) -
               permutation * model.GeneralizedForces(s.q, s.qd, tau)),
        kTol);
    EXPECT_LT(MaxAbs(model.ContactJacobian(mirrored) -
                     swap_pairs * model.ContactJacobian(s.q) *
                         permutation.transpose()),
              kTol);
  }
}

}  // namespace
}  // namespace ceres_gait
