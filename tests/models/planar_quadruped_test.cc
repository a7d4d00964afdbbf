// Tests of the planar quadruped model (ceres_gait/models/planar_quadruped.h).
//
// The references are written here from the bodies, without the model's code
// or the planar-kinematics helper: the body poses (centre position and angle)
// are spelled out directly, the kinetic energy is the sum over the bodies of
// 1/2 m |v|^2 + 1/2 j omega^2 with the body velocities taken by central
// differences of the poses along q + t q', the mass matrix is assembled from
// central-difference pose Jacobians, and the conservative generalised forces
// follow from the Euler-Lagrange equations of L = T - V with finite-
// difference derivatives of that mass matrix and of V. The two-legged
// bounding model, whose leg a left-right pair moving in phase must be, is
// written the same way from its own five bodies.
//
// Against these: M (symmetric positive definite, equal to the reference,
// 1/2 q'^T M q' equal to the bodies' kinetic energy), the conservative
// forces, the damping and input power, the potential energy, energy
// conservation of the undamped unactuated flight under RK4, the contact gaps,
// Jacobian and acceleration bias against differences of the rolling contact
// point, Jet evaluation, the parameters, the detected velocity-continuous
// coordinates, the left/right swap symmetry, the contact-set names, and the
// reduction to the bounding model (energies, and M and f restricted to the
// in-phase subspace).
#include "ceres_gait/models/planar_quadruped.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "ceres/jet.h"
#include "ceres_gait/models/continuous_coordinates.h"
#include "ceres_gait/models/forward_dynamics.h"
#include "ceres_gait/models/model_catalog.h"

namespace ceres_gait {
namespace {

constexpr int kN = PlanarQuadruped::kNumCoordinates;
constexpr int kNu = PlanarQuadruped::kNumInputs;
constexpr int kNc = PlanarQuadruped::kNumContactForces;
using VecN = Vec<double, kN>;
using MatN = Mat<double, kN, kN>;
using VecU = Vec<double, kNu>;
using Params = PlanarQuadrupedParameters;

constexpr double kTol = 1e-12;

template <typename Derived>
double MaxAbs(const Eigen::MatrixBase<Derived>& m) {
  return m.cwiseAbs().maxCoeff();
}

// ---------------------------------------------------------------------------
// Independent references, from the bodies.

struct ReferenceBody {
  double mass;
  double inertia;
  Eigen::Vector3d pose;  // (centre x, centre y, angle)
};

// The upper and lower leg of a leg with its hip at (hx, hy), absolute angle
// theta and length l.
void AppendLeg(double m2,
               double m3,
               double j2,
               double j3,
               double l2,
               double l3,
               double hx,
               double hy,
               double theta,
               double l,
               std::vector<ReferenceBody>* bodies) {
  const double s = std::sin(theta), c = std::cos(theta);
  bodies->push_back({m2, j2, Eigen::Vector3d(hx + l2 * s, hy - l2 * c, theta)});
  bodies->push_back(
      {m3, j3, Eigen::Vector3d(hx + (l - l3) * s, hy - (l - l3) * c, theta)});
}

// The quadruped's nine bodies: main body, then per leg HL, HR, FL, FR its
// upper and lower leg. Hind hips at -l1, front hips at +l1 along
// (cos phi, sin phi).
std::vector<ReferenceBody> QuadrupedBodies(const Params& p, const VecN& q) {
  const double x = q[0], y = q[1], phi = q[2];
  std::vector<ReferenceBody> bodies = {
      {p.m1, p.j1, Eigen::Vector3d(x, y, phi)}};
  for (int leg = 0; leg < 4; ++leg) {
    const double side = leg < 2 ? -1.0 : 1.0;
    AppendLeg(p.m2,
              p.m3,
              p.j2,
              p.j3,
              p.l2,
              p.l3,
              x + side * p.l1 * std::cos(phi),
              y + side * p.l1 * std::sin(phi),
              phi + q[3 + 2 * leg],
              q[4 + 2 * leg],
              &bodies);
  }
  return bodies;
}

// Motor kinetic energy 1/2 sum (j_alpha u_alpha'^2 + m_l u_l'^2) over legs
// whose motors are at hip_motor(leg), hip_motor(leg) + 1.
double MotorEnergy(double j_alpha,
                   double m_l,
                   int num_legs,
                   int first_motor,
                   const double* qd) {
  double energy = 0.0;
  for (int leg = 0; leg < num_legs; ++leg) {
    const double ua = qd[first_motor + 2 * leg];
    const double ul = qd[first_motor + 2 * leg + 1];
    energy += 0.5 * j_alpha * ua * ua + 0.5 * m_l * ul * ul;
  }
  return energy;
}

// Sum over bodies of 1/2 m |v|^2 + 1/2 j omega^2, with (v, omega) the
// central difference of the poses along q + t q'.
template <int N, typename Bodies>
double BodyKineticEnergy(const Bodies& bodies_of,
                         const Vec<double, N>& q,
                         const Vec<double, N>& qd) {
  const double t = 1e-6;
  const std::vector<ReferenceBody> plus = bodies_of(q + t * qd);
  const std::vector<ReferenceBody> minus = bodies_of(q - t * qd);
  double energy = 0.0;
  for (size_t b = 0; b < plus.size(); ++b) {
    const Eigen::Vector3d rate = (plus[b].pose - minus[b].pose) / (2.0 * t);
    energy += 0.5 * plus[b].mass * rate.head<2>().squaredNorm() +
              0.5 * plus[b].inertia * rate[2] * rate[2];
  }
  return energy;
}

// M = sum m J_xy^T J_xy + j J_angle^T J_angle with central-difference pose
// Jacobians, plus the motor inertias on the diagonal from first_motor on.
template <int N, typename Bodies>
Mat<double, N, N> ReferenceMassMatrix(const Bodies& bodies_of,
                                      double j_alpha,
                                      double m_l,
                                      int num_legs,
                                      int first_motor,
                                      const Vec<double, N>& q) {
  const double step = 1e-5;
  const size_t num_bodies = bodies_of(q).size();
  std::vector<Eigen::Matrix<double, 3, N>> jacobians(num_bodies);
  for (int k = 0; k < N; ++k) {
    Vec<double, N> plus = q, minus = q;
    plus[k] += step;
    minus[k] -= step;
    const std::vector<ReferenceBody> bodies_plus = bodies_of(plus);
    const std::vector<ReferenceBody> bodies_minus = bodies_of(minus);
    for (size_t b = 0; b < num_bodies; ++b) {
      jacobians[b].col(k) =
          (bodies_plus[b].pose - bodies_minus[b].pose) / (2.0 * step);
    }
  }
  const std::vector<ReferenceBody> bodies = bodies_of(q);
  Mat<double, N, N> mass = Mat<double, N, N>::Zero();
  for (size_t b = 0; b < num_bodies; ++b) {
    const Eigen::Matrix<double, 2, N> translation = jacobians[b].topRows(2);
    const Eigen::Matrix<double, 1, N> rotation = jacobians[b].row(2);
    mass += bodies[b].mass * translation.transpose() * translation +
            bodies[b].inertia * rotation.transpose() * rotation;
  }
  for (int leg = 0; leg < num_legs; ++leg) {
    mass(first_motor + 2 * leg, first_motor + 2 * leg) += j_alpha;
    mass(first_motor + 2 * leg + 1, first_motor + 2 * leg + 1) += m_l;
  }
  return mass;
}

// Five-point central difference of a function of q along coordinate k.
template <int N, typename F>
auto FivePointDerivative(const F& function,
                         const Vec<double, N>& q,
                         int k,
                         double h) -> decltype(function(q)) {
  Vec<double, N> q1 = q, q2 = q, q3 = q, q4 = q;
  q1[k] -= 2.0 * h;
  q2[k] -= h;
  q3[k] += h;
  q4[k] += 2.0 * h;
  return (function(q1) - 8.0 * function(q2) + 8.0 * function(q3) -
          function(q4)) /
         (12.0 * h);
}

// The conservative generalised forces from the Euler-Lagrange equations of
// L = 1/2 q'^T M(q) q' - V(q):
//   f_j = -sum_k (dM/dq_k q'_k q')_j + 1/2 q'^T (dM/dq_j) q' - dV/dq_j.
template <int N, typename MassOf, typename PotentialOf>
Vec<double, N> EulerLagrangeForces(const MassOf& mass_of,
                                   const PotentialOf& potential_of,
                                   const Vec<double, N>& q,
                                   const Vec<double, N>& qd) {
  const double h = 1e-2;
  Mat<double, N, N> mass_rate = Mat<double, N, N>::Zero();
  Vec<double, N> forces;
  for (int k = 0; k < N; ++k) {
    const Mat<double, N, N> dmass = FivePointDerivative<N>(mass_of, q, k, h);
    mass_rate += dmass * qd[k];
    forces[k] = 0.5 * qd.dot(dmass * qd) -
                FivePointDerivative<N>(potential_of, q, k, 1e-3);
  }
  return forces - mass_rate * qd;
}

double QuadrupedPotential(const Params& p, const VecN& q) {
  double energy = 0.0;
  for (const ReferenceBody& body : QuadrupedBodies(p, q)) {
    energy += body.mass * p.g * body.pose[1];
  }
  for (int leg = 0; leg < 4; ++leg) {
    const double dl = p.l0 + q[12 + 2 * leg] - q[4 + 2 * leg];
    const double da = p.alpha0 + q[11 + 2 * leg] - q[3 + 2 * leg];
    energy += 0.5 * p.k_l * dl * dl + 0.5 * p.k_alpha * da * da;
  }
  return energy;
}

double QuadrupedKinetic(const Params& p, const VecN& q, const VecN& qd) {
  const auto bodies_of = [&p](const VecN& x) { return QuadrupedBodies(p, x); };
  return BodyKineticEnergy<kN>(bodies_of, q, qd) +
         MotorEnergy(p.j_alpha, p.m_l, 4, 11, qd.data());
}

MatN QuadrupedMass(const Params& p, const VecN& q) {
  const auto bodies_of = [&p](const VecN& x) { return QuadrupedBodies(p, x); };
  return ReferenceMassMatrix<kN>(bodies_of, p.j_alpha, p.m_l, 4, 11, q);
}

// The foot's rolling contact point (x_foot + r_foot theta, y_foot - r_foot):
// its x and y differentiate to the tangential and normal rows of J.
Eigen::Vector2d ReferenceContactPoint(const Params& p, const VecN& q, int leg) {
  const double side = leg < 2 ? -1.0 : 1.0;
  const double theta = q[2] + q[3 + 2 * leg];
  const double l = q[4 + 2 * leg];
  return Eigen::Vector2d(
      q[0] + side * p.l1 * std::cos(q[2]) + l * std::sin(theta) +
          p.r_foot * theta,
      q[1] + side * p.l1 * std::sin(q[2]) - l * std::cos(theta) - p.r_foot);
}

// ---------------------------------------------------------------------------
// The two-legged bounding model, from its five bodies: q = (x, y, phi,
// alpha_H, l_H, alpha_F, l_F, u_alphaH, u_lH, u_alphaF, u_lF), hind hip at
// -l1, front hip at +l1, each leg the biped's (m2 0.1, m3 0.05, j2 = j3 =
// 0.002, k_alpha 5, k_l 10, m_l 1, j_alpha 0.0157, damping ratios 0.2).

constexpr int kB = 11;
using VecB = Vec<double, kB>;
using MatB = Mat<double, kB, kB>;

struct Bounding {
  double m1 = 0.7, m2 = 0.1, m3 = 0.05;
  double j1 = 0.4, j2 = 0.002, j3 = 0.002;
  double l1 = 0.75, l2 = 0.25, l3 = 0.25, l0 = 1.0;
  double k_alpha = 5.0, k_l = 10.0, zeta = 0.2;
  double m_l = 1.0, j_alpha = 0.0157;

  std::vector<ReferenceBody> Bodies(const VecB& q) const {
    const double x = q[0], y = q[1], phi = q[2];
    std::vector<ReferenceBody> bodies = {{m1, j1, Eigen::Vector3d(x, y, phi)}};
    for (int leg = 0; leg < 2; ++leg) {
      const double side = leg == 0 ? -1.0 : 1.0;
      AppendLeg(m2,
                m3,
                j2,
                j3,
                l2,
                l3,
                x + side * l1 * std::cos(phi),
                y + side * l1 * std::sin(phi),
                phi + q[3 + 2 * leg],
                q[4 + 2 * leg],
                &bodies);
    }
    return bodies;
  }
  double Kinetic(const VecB& q, const VecB& qd) const {
    const auto bodies_of = [this](const VecB& x) { return Bodies(x); };
    return BodyKineticEnergy<kB>(bodies_of, q, qd) +
           MotorEnergy(j_alpha, m_l, 2, 7, qd.data());
  }
  double Potential(const VecB& q) const {
    double energy = 0.0;
    for (const ReferenceBody& body : Bodies(q))
      energy += body.mass * body.pose[1];
    for (int leg = 0; leg < 2; ++leg) {
      const double dl = l0 + q[8 + 2 * leg] - q[4 + 2 * leg];
      const double da = q[7 + 2 * leg] - q[3 + 2 * leg];
      energy += 0.5 * k_l * dl * dl + 0.5 * k_alpha * da * da;
    }
    return energy;
  }
  MatB Mass(const VecB& q) const {
    const auto bodies_of = [this](const VecB& x) { return Bodies(x); };
    return ReferenceMassMatrix<kB>(bodies_of, j_alpha, m_l, 2, 7, q);
  }
  // Euler-Lagrange plus the SEA damping and the inputs tau = (tau_alphaH,
  // tau_lH, tau_alphaF, tau_lF) on the motors.
  VecB Forces(const VecB& q, const VecB& qd, const Vec<double, 4>& tau) const {
    const auto mass_of = [this](const VecB& x) -> MatB { return Mass(x); };
    const auto potential_of = [this](const VecB& x) { return Potential(x); };
    VecB forces = EulerLagrangeForces<kB>(mass_of, potential_of, q, qd);
    const double j_leg = j3 + (l0 - l3) * (l0 - l3) * m3 + j2 + l2 * l2 * m2;
    const double b_l = 2.0 * zeta * std::sqrt(k_l * m3);
    const double b_alpha = 2.0 * zeta * std::sqrt(k_alpha * j_leg);
    for (int leg = 0; leg < 2; ++leg) {
      const double hip = b_alpha * (qd[7 + 2 * leg] - qd[3 + 2 * leg]);
      const double length = b_l * (qd[8 + 2 * leg] - qd[4 + 2 * leg]);
      forces[3 + 2 * leg] += hip;
      forces[4 + 2 * leg] += length;
      forces[7 + 2 * leg] += tau[2 * leg] - hip;
      forces[8 + 2 * leg] += tau[2 * leg + 1] - length;
    }
    return forces;
  }
};

// E, the in-phase embedding q_quadruped = E q_bounding: both legs of the
// hind (front) pair take the bounding model's hind (front) leg.
Mat<double, kN, kB> InPhaseEmbedding() {
  Mat<double, kN, kB> embedding = Mat<double, kN, kB>::Zero();
  for (int i = 0; i < 3; ++i) embedding(i, i) = 1.0;
  for (int leg = 0; leg < 4; ++leg) {
    const int pair = leg / 2;  // 0 hind, 1 front
    embedding(3 + 2 * leg, 3 + 2 * pair) = 1.0;
    embedding(4 + 2 * leg, 4 + 2 * pair) = 1.0;
    embedding(11 + 2 * leg, 7 + 2 * pair) = 1.0;
    embedding(12 + 2 * leg, 8 + 2 * pair) = 1.0;
  }
  return embedding;
}

// ---------------------------------------------------------------------------

struct RandomState {
  VecN q;
  VecN qd;
};

RandomState DrawState(const PlanarQuadruped& model,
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

// Defaults with every mass, inertia and length scaled by U(0.7, 1.3).
Params RandomParameters(std::mt19937* rng) {
  std::uniform_real_distribution<double> factor(0.7, 1.3);
  Params p;
  for (double* value : {&p.m1,
                        &p.m2,
                        &p.m3,
                        &p.j1,
                        &p.j2,
                        &p.j3,
                        &p.l1,
                        &p.l2,
                        &p.l3,
                        &p.r_foot,
                        &p.m_l,
                        &p.j_alpha}) {
    *value *= factor(*rng);
  }
  return p;
}

TEST(PlanarQuadrupedTest, LayoutNamesAndTotalMass) {
  using Q = PlanarQuadruped;
  EXPECT_STREQ(Q::Name(), "planar_quadruped");
  EXPECT_EQ(kN, 19);
  EXPECT_EQ(kNu, 8);
  EXPECT_EQ(kNc, 8);
  EXPECT_EQ(Q::kNumContacts, 4);
  const std::array<const char*, 4> legs = {"HL", "HR", "FL", "FR"};
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_STREQ(Q::ContactNames()[leg], legs[leg]);
    EXPECT_EQ(std::string(Q::CoordinateNames()[Q::AlphaIndex(leg)]),
              std::string("alpha_") + legs[leg]);
    EXPECT_EQ(std::string(Q::CoordinateNames()[Q::LengthIndex(leg)]),
              std::string("l_") + legs[leg]);
    EXPECT_EQ(std::string(Q::CoordinateNames()[Q::HipMotorIndex(leg)]),
              std::string("u_alpha") + legs[leg]);
    EXPECT_EQ(std::string(Q::CoordinateNames()[Q::LegMotorIndex(leg)]),
              std::string("u_l") + legs[leg]);
    EXPECT_EQ(std::string(Q::InputNames()[2 * leg]),
              std::string("tau_alpha") + legs[leg]);
    EXPECT_EQ(std::string(Q::ContactForceNames()[Q::NormalForceIndex(leg)]),
              std::string("lambda_y") + legs[leg]);
    EXPECT_EQ(std::string(Q::ContactForceNames()[Q::TangentialForceIndex(leg)]),
              std::string("lambda_x") + legs[leg]);
    EXPECT_EQ(Q::MotorCoordinates()[2 * leg], Q::HipMotorIndex(leg));
    EXPECT_EQ(Q::MotorCoordinates()[2 * leg + 1], Q::LegMotorIndex(leg));
  }
  const Params p;
  EXPECT_NEAR(p.m1 + 4.0 * (p.m2 + p.m3), 1.0, kTol);
  // A pair's damping is the bounding leg's: 2 zeta sqrt(k_l m3) and
  // 2 zeta sqrt(k_alpha j_leg) of the bounding leg, halved.
  const double j_leg = 0.002 + 0.75 * 0.75 * 0.05 + 0.002 + 0.25 * 0.25 * 0.1;
  EXPECT_NEAR(2.0 * p.LegDamping(), 2.0 * 0.2 * std::sqrt(10.0 * 0.05), kTol);
  EXPECT_NEAR(2.0 * p.HipDamping(), 2.0 * 0.2 * std::sqrt(5.0 * j_leg), kTol);
}

TEST(PlanarQuadrupedTest, MassMatrixIsSymmetricPositiveDefinite) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const PlanarQuadruped model(trial == 0 ? Params() : RandomParameters(&rng));
    const VecN q = DrawState(model, 0.0, &rng).q;
    const MatN mass = model.MassMatrix(q);
    EXPECT_LT(MaxAbs(mass - mass.transpose()), kTol) << "trial " << trial;
    const Eigen::SelfAdjointEigenSolver<MatN> eigen(mass);
    ASSERT_EQ(eigen.info(), Eigen::Success);
    EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0) << mass;
    // Motors decoupled.
    for (int m = 11; m < kN; ++m) {
      for (int j = 0; j < kN; ++j) {
        if (j != m) {
          EXPECT_EQ(mass(m, j), 0.0);
        }
      }
    }
  }
}

// The oracle of M: 1/2 q'^T M q' against the bodies' kinetic energy at random
// states, and each entry of M by polarisation of that energy,
// M_ij = T(e_i + e_j) - T(e_i) - T(e_j), M_ii = 2 T(e_i); also M against the
// matrix assembled from the pose Jacobians.
TEST(PlanarQuadrupedTest, KineticEnergyMatchesTheBodies) {
  std::mt19937 rng(2);
  double worst = 0.0;
  for (int trial = 0; trial < 10; ++trial) {
    const Params p = trial == 0 ? Params() : RandomParameters(&rng);
    const PlanarQuadruped model(p);
    const RandomState s = DrawState(model, 1.0, &rng);
    const double kinetic = model.KineticEnergy(s.q, s.qd);
    const double reference = QuadrupedKinetic(p, s.q, s.qd);
    EXPECT_NEAR(kinetic, reference, 1e-8 * reference) << "trial " << trial;
    const MatN mass = model.MassMatrix(s.q);
    MatN polarised;
    for (int i = 0; i < kN; ++i) {
      for (int j = 0; j <= i; ++j) {
        const VecN ei = VecN::Unit(i), ej = VecN::Unit(j);
        polarised(i, j) = polarised(j, i) =
            i == j ? 2.0 * QuadrupedKinetic(p, s.q, ei)
                   : QuadrupedKinetic(p, s.q, ei + ej) -
                         QuadrupedKinetic(p, s.q, ei) -
                         QuadrupedKinetic(p, s.q, ej);
      }
    }
    const double error = MaxAbs(mass - polarised) / MaxAbs(mass);
    worst = std::max(worst, error);
    EXPECT_LT(error, 1e-8) << "trial " << trial << "\n"
                           << mass << "\n\n"
                           << polarised;
    EXPECT_LT(MaxAbs(mass - QuadrupedMass(p, s.q)) / MaxAbs(mass), 1e-8);
  }
  std::cout << "max relative |M - M_bodies| = " << worst << "\n";
}

TEST(PlanarQuadrupedTest, PotentialEnergyMatchesTheBodies) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const Params p = trial == 0 ? Params() : RandomParameters(&rng);
    const PlanarQuadruped model(p);
    const VecN q = DrawState(model, 0.0, &rng).q;
    EXPECT_NEAR(model.PotentialEnergy(q), QuadrupedPotential(p, q), 1e-12);
  }
}

// f at tau = 0 without damping is the Coriolis + gravity + spring force of
// the Euler-Lagrange equations of the bodies.
TEST(PlanarQuadrupedTest, ConservativeForcesMatchEulerLagrange) {
  std::mt19937 rng(4);
  double worst = 0.0;
  for (int trial = 0; trial < 6; ++trial) {
    Params p = trial == 0 ? Params() : RandomParameters(&rng);
    p.zeta_l = 0.0;
    p.zeta_alpha = 0.0;
    const PlanarQuadruped model(p);
    const RandomState s = DrawState(model, 1.0, &rng);
    const auto mass_of = [&p](const VecN& x) -> MatN {
      return QuadrupedMass(p, x);
    };
    const auto potential_of = [&p](const VecN& x) {
      return QuadrupedPotential(p, x);
    };
    const VecN reference =
        EulerLagrangeForces<kN>(mass_of, potential_of, s.q, s.qd);
    const VecN forces = model.GeneralizedForces(s.q, s.qd, VecU::Zero().eval());
    const double error = MaxAbs(forces - reference) / (1.0 + MaxAbs(reference));
    worst = std::max(worst, error);
    EXPECT_LT(error, 1e-5) << "trial " << trial << "\nmodel     "
                           << forces.transpose() << "\nreference "
                           << reference.transpose();
  }
  std::cout << "max relative |f - f_EulerLagrange| = " << worst << "\n";
}

// The damping and the inputs are the non-conservative remainder; its power
// is -b_l sum (u_l' - l')^2 - b_alpha sum (u_alpha' - alpha')^2 + tau . u'.
TEST(PlanarQuadrupedTest, NonConservativePowerIsDampingPlusInput) {
  std::mt19937 rng(5);
  const PlanarQuadruped model;
  Params conservative = model.parameters();
  conservative.zeta_l = 0.0;
  conservative.zeta_alpha = 0.0;
  const double b_l = model.parameters().LegDamping();
  const double b_a = model.parameters().HipDamping();
  for (int trial = 0; trial < 10; ++trial) {
    const RandomState s = DrawState(model, 1.0, &rng);
    const VecU tau = VecU::Random();
    const VecN remainder =
        model.GeneralizedForces(s.q, s.qd, tau) -
        PlanarQuadruped(conservative)
            .GeneralizedForces(s.q, s.qd, VecU::Zero().eval());
    double expected = 0.0;
    for (int leg = 0; leg < 4; ++leg) {
      const double rate_a = s.qd[11 + 2 * leg] - s.qd[3 + 2 * leg];
      const double rate_l = s.qd[12 + 2 * leg] - s.qd[4 + 2 * leg];
      expected += -b_a * rate_a * rate_a - b_l * rate_l * rate_l +
                  tau[2 * leg] * s.qd[11 + 2 * leg] +
                  tau[2 * leg + 1] * s.qd[12 + 2 * leg];
    }
    EXPECT_NEAR(remainder.dot(s.qd), expected, 1e-12);
    EXPECT_LT(MaxAbs(remainder.head<3>()), kTol);  // nothing on x, y, phi
  }
}

TEST(PlanarQuadrupedTest, FlightEnergyIsConservedUnderRk4) {
  std::mt19937 rng(6);
  Params p;
  p.zeta_l = 0.0;
  p.zeta_alpha = 0.0;
  const PlanarQuadruped model(p);
  const VecU tau = VecU::Zero();
  const Vec<double, kNc> lambda = Vec<double, kNc>::Zero();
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
  for (int trial = 0; trial < 2; ++trial) {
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
    EXPECT_GT((x.head<kN>() - s.q).norm(), 0.1);  // the state moved
  }
}

TEST(PlanarQuadrupedTest, NominalConfigurationStandsOnFourFeet) {
  Params tilted;
  tilted.alpha0 = 0.2;
  for (const Params& p : {Params(), tilted}) {
    const PlanarQuadruped model(p);
    const VecN q = model.NominalConfiguration();
    EXPECT_LT(MaxAbs(model.ContactGaps(q)), kTol);
    // Springs at rest: no force on the motors, the whole weight on y.
    const VecN forces =
        model.GeneralizedForces(q, VecN::Zero().eval(), VecU::Zero().eval());
    EXPECT_LT(MaxAbs(forces.tail<8>()), kTol);
    EXPECT_NEAR(forces[1], -p.g, kTol);  // total weight, m0 = 1
  }
}

TEST(PlanarQuadrupedTest, ContactGapsJacobianAndBiasMatchTheRollingPoint) {
  std::mt19937 rng(7);
  const double step = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    const Params p = trial == 0 ? Params() : RandomParameters(&rng);
    const PlanarQuadruped model(p);
    const RandomState s = DrawState(model, 1.0, &rng);
    const VecN& q = s.q;
    const auto gaps = model.ContactGaps(q);
    const Mat<double, kNc, kN> jacobian = model.ContactJacobian(q);
    Mat<double, kNc, kN> reference;
    for (int k = 0; k < kN; ++k) {
      VecN plus = q, minus = q;
      plus[k] += step;
      minus[k] -= step;
      for (int leg = 0; leg < 4; ++leg) {
        const Eigen::Vector2d d = (ReferenceContactPoint(p, plus, leg) -
                                   ReferenceContactPoint(p, minus, leg)) /
                                  (2.0 * step);
        reference(PlanarQuadruped::TangentialForceIndex(leg), k) = d[0];
        reference(PlanarQuadruped::NormalForceIndex(leg), k) = d[1];
      }
    }
    for (int leg = 0; leg < 4; ++leg) {
      EXPECT_NEAR(gaps[leg], ReferenceContactPoint(p, q, leg)[1], kTol);
    }
    EXPECT_LT(MaxAbs(jacobian - reference), 1e-8) << jacobian << "\n\n"
                                                  << reference;
    EXPECT_EQ(MaxAbs(jacobian.rightCols<8>()), 0.0);  // motors
    // J' q' = d/dt (J(q + t q')) q' at t = 0.
    const double t = 1e-6;
    const Vec<double, kNc> bias_reference =
        (model.ContactJacobian((q + t * s.qd).eval()) -
         model.ContactJacobian((q - t * s.qd).eval())) /
        (2.0 * t) * s.qd;
    EXPECT_LT(MaxAbs(model.ContactAccelerationBias(q, s.qd) - bias_reference),
              1e-7);
  }
}

TEST(PlanarQuadrupedTest, JetEvaluationMatchesDouble) {
  using Jet = ceres::Jet<double, kN>;
  std::mt19937 rng(8);
  const PlanarQuadruped model;
  for (int trial = 0; trial < 3; ++trial) {
    const RandomState s = DrawState(model, 1.0, &rng);
    const VecU tau_double = VecU::Random();
    Vec<Jet, kN> q, qd, qd_zero;
    for (int i = 0; i < kN; ++i) {
      q[i] = Jet(s.q[i], i);  // differentiate with respect to q
      qd[i] = Jet(s.qd[i]);
      qd_zero[i] = Jet(0.0);
    }
    Vec<Jet, kNu> tau, tau_zero;
    for (int i = 0; i < kNu; ++i) {
      tau[i] = Jet(tau_double[i]);
      tau_zero[i] = Jet(0.0);
    }
    const Mat<Jet, kN, kN> mass = model.MassMatrix(q);
    const MatN mass_double = model.MassMatrix(s.q);
    const Vec<Jet, kN> forces = model.GeneralizedForces(q, qd, tau);
    const VecN forces_double = model.GeneralizedForces(s.q, s.qd, tau_double);
    const Vec<Jet, 4> gaps = model.ContactGaps(q);
    const Mat<Jet, kNc, kN> jacobian = model.ContactJacobian(q);
    const Mat<double, kNc, kN> jacobian_double = model.ContactJacobian(s.q);
    const Vec<Jet, kNc> bias = model.ContactAccelerationBias(q, qd);
    const Vec<double, kNc> bias_double =
        model.ContactAccelerationBias(s.q, s.qd);
    for (int i = 0; i < kN; ++i) {
      for (int j = 0; j < kN; ++j) {
        EXPECT_NEAR(mass(i, j).a, mass_double(i, j), kTol);
      }
      EXPECT_NEAR(forces[i].a, forces_double[i], kTol);
      for (int r = 0; r < kNc; ++r) {
        EXPECT_NEAR(jacobian(r, i).a, jacobian_double(r, i), kTol);
      }
    }
    for (int r = 0; r < kNc; ++r) EXPECT_NEAR(bias[r].a, bias_double[r], kTol);
    EXPECT_NEAR(
        model.KineticEnergy(q, qd).a, model.KineticEnergy(s.q, s.qd), kTol);
    const Jet potential = model.PotentialEnergy(q);
    EXPECT_NEAR(potential.a, model.PotentialEnergy(s.q), kTol);
    // Derivative parts: d phi_y / dq is the normal row of J, and
    // dV/dq = -f(q, 0, 0).
    const Vec<Jet, kN> static_forces =
        model.GeneralizedForces(q, qd_zero, tau_zero);
    for (int leg = 0; leg < 4; ++leg) {
      EXPECT_NEAR(gaps[leg].a, model.ContactGaps(s.q)[leg], kTol);
      for (int j = 0; j < kN; ++j) {
        EXPECT_NEAR(gaps[leg].v[j],
                    jacobian_double(PlanarQuadruped::NormalForceIndex(leg), j),
                    kTol);
      }
    }
    for (int j = 0; j < kN; ++j) {
      EXPECT_NEAR(potential.v[j], -static_forces[j].a, 1e-11);
    }
  }
}

TEST(PlanarQuadrupedTest, ParametersValidateByField) {
  std::string error;
  EXPECT_TRUE(Params().IsValid(&error)) << error;
  EXPECT_EQ(Params::Fields().size(), 20u);
  for (const auto& field : Params::Fields()) {
    if (field.domain == ParameterDomain::kAny) continue;
    Params p;
    p.*(field.member) =
        field.domain == ParameterDomain::kPositive ? 0.0 : -1e-3;
    EXPECT_FALSE(p.IsValid(&error)) << field.name;
    EXPECT_EQ(error.rfind(field.name, 0), 0u) << error;
  }
  Params p;
  p.l1 = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_EQ(error.rfind("l1", 0), 0u) << error;
}

// The hips are off the main body's centre, so a foot impulse turns the main
// body: only the motors (decoupled, zero columns in J) keep their velocity
// through impacts.
TEST(PlanarQuadrupedTest, ContinuousCoordinatesAreTheMotors) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 3; ++trial) {
    const PlanarQuadruped model(trial == 0 ? Params() : RandomParameters(&rng));
    const std::array<bool, kN> continuous = DetectContinuousCoordinates(model);
    for (int i = 0; i < kN; ++i) {
      EXPECT_EQ(continuous[i], i >= 11)
          << PlanarQuadruped::CoordinateNames()[i] << ", trial " << trial;
    }
  }
}

// The permutation matrices of a relabelling of the legs: (P q)_i =
// q_perm(i) on the coordinates, the same on the (tau_alpha, tau_l) and
// (lambda_x, lambda_y) pairs.
struct LegPermutation {
  MatN coordinates = MatN::Zero();
  Mat<double, kNu, kNu> pairs = Mat<double, kNu, kNu>::Zero();
};

LegPermutation PermuteLegs(const std::array<int, 4>& swapped) {
  LegPermutation p;
  for (int i = 0; i < 3; ++i) p.coordinates(i, i) = 1.0;
  for (int leg = 0; leg < 4; ++leg) {
    const int other = swapped[leg];
    for (int offset : {3, 4, 11, 12}) {
      p.coordinates(offset + 2 * leg, offset + 2 * other) = 1.0;
    }
    p.pairs(2 * leg, 2 * other) = p.pairs(2 * leg + 1, 2 * other + 1) = 1.0;
  }
  return p;
}

// A relabelling maps solutions to solutions when M, f and J transform with
// it: M(P q) = P M(q) P^T, f(P q, P q', P tau) = P f, J(P q) = P J(q) P^T.
void ExpectSymmetry(const LegPermutation& p, std::mt19937* rng) {
  const PlanarQuadruped model;
  for (int trial = 0; trial < 5; ++trial) {
    const RandomState s = DrawState(model, 1.0, rng);
    const VecU tau = VecU::Random();
    const VecN q = p.coordinates * s.q, qd = p.coordinates * s.qd;
    EXPECT_LT(
        MaxAbs(model.MassMatrix(q) - p.coordinates * model.MassMatrix(s.q) *
                                         p.coordinates.transpose()),
        kTol);
    EXPECT_LT(MaxAbs(model.GeneralizedForces(q, qd, (p.pairs * tau).eval()) -
                     p.coordinates * model.GeneralizedForces(s.q, s.qd, tau)),
              kTol);
    EXPECT_LT(
        MaxAbs(model.ContactJacobian(q) - p.pairs * model.ContactJacobian(s.q) *
                                              p.coordinates.transpose()),
        kTol);
  }
}

// Swapping left and right (HL <-> HR, FL <-> FR) maps solutions to
// solutions, and it is what Mirror, MirrorInputs and MirrorContactForces
// apply (twice: the identity).
TEST(PlanarQuadrupedTest, LeftRightSwapIsASymmetry) {
  std::mt19937 rng(10);
  const LegPermutation p = PermuteLegs({1, 0, 3, 2});
  ExpectSymmetry(p, &rng);
  for (int trial = 0; trial < 5; ++trial) {
    const RandomState s = DrawState(PlanarQuadruped(), 1.0, &rng);
    const VecU tau = VecU::Random();
    const VecN q = p.coordinates * s.q;
    EXPECT_EQ(PlanarQuadruped::Mirror(s.q), q);
    EXPECT_EQ(PlanarQuadruped::Mirror(q), s.q);
    EXPECT_EQ(PlanarQuadruped::MirrorInputs(tau), (p.pairs * tau).eval());
    EXPECT_EQ(PlanarQuadruped::MirrorContactForces(tau),
              (p.pairs * tau).eval());
  }
}

// In the plane the left and right leg of a pair are interchangeable on their
// own: swapping only the front legs (or only the hind legs) is a symmetry
// too. It maps a pace onto a trot and a transverse gallop onto a rotary one
// at the same cost (docs/quadruped.md).
TEST(PlanarQuadrupedTest, SwappingOnePairAloneIsASymmetry) {
  std::mt19937 rng(11);
  ExpectSymmetry(PermuteLegs({0, 1, 3, 2}), &rng);
  ExpectSymmetry(PermuteLegs({1, 0, 2, 3}), &rng);
  // A hind leg and a front leg are not interchangeable (their hips are at
  // -l1 and +l1): the check can fail.
  const LegPermutation hind_front = PermuteLegs({2, 1, 0, 3});
  const RandomState s = DrawState(PlanarQuadruped(), 1.0, &rng);
  const VecN q = hind_front.coordinates * s.q;
  EXPECT_GT(MaxAbs(PlanarQuadruped().MassMatrix(q) -
                   hind_front.coordinates * PlanarQuadruped().MassMatrix(s.q) *
                       hind_front.coordinates.transpose()),
            1e-3);
}

// Four contacts: names joined by '+', read back; the biped's and the
// hopper's names unchanged.
TEST(PlanarQuadrupedTest, ContactSetNames) {
  ModelDescription quadruped, biped, hopper;
  ASSERT_TRUE(FindModelDescription("planar_quadruped", &quadruped));
  ASSERT_TRUE(FindModelDescription("planar_biped", &biped));
  ASSERT_TRUE(FindModelDescription("hopper1d", &hopper));
  EXPECT_TRUE(quadruped.has_mirror);
  EXPECT_TRUE(quadruped.has_legs);
  EXPECT_EQ(ContactSetName(quadruped, 0u), "flight");
  EXPECT_EQ(ContactSetName(quadruped, 1u), "HL");
  EXPECT_EQ(ContactSetName(quadruped, 0b1001u), "HL+FR");
  EXPECT_EQ(ContactSetName(quadruped, 0b0110u), "HR+FL");
  EXPECT_EQ(ContactSetName(quadruped, 0b1111u), "HL+HR+FL+FR");
  unsigned closed = 0;
  EXPECT_TRUE(ParseContactSet(quadruped, "FL+FR", &closed));
  EXPECT_EQ(closed, 0b1100u);
  EXPECT_FALSE(ParseContactSet(quadruped, "FR+FL", &closed));
  EXPECT_FALSE(ParseContactSet(quadruped, "HLFR", &closed));
  EXPECT_EQ(ContactSetNames(biped), "flight, L, R, LR");
  EXPECT_EQ(ContactSetNames(hopper), "flight, stance");
}

// A left and a right leg moving in phase are the bounding model's leg: the
// energies agree on the in-phase subspace q = E q_b, and the equations of
// motion restricted to it (E^T M E, E^T f with each leg of a pair taking half
// of the pair's input) are the bounding model's.
TEST(PlanarQuadrupedTest, InPhasePairsAreTheBoundingModel) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const PlanarQuadruped model;
  const Bounding bounding;
  const Mat<double, kN, kB> embedding = InPhaseEmbedding();
  double worst_mass = 0.0, worst_forces = 0.0;
  for (int trial = 0; trial < 6; ++trial) {
    // A bounding state in the model's range: x, y, phi, the hind leg and
    // motors of HL, the front leg and motors of FL.
    const RandomState s = DrawState(model, 1.0, &rng);
    const std::array<int, kB> source = {0, 1, 2, 3, 4, 7, 8, 11, 12, 15, 16};
    VecB qb, qdb;
    for (int i = 0; i < kB; ++i) {
      qb[i] = s.q[source[i]];
      qdb[i] = s.qd[source[i]];
    }
    const VecN q = embedding * qb, qd = embedding * qdb;
    // The same alpha, l and motors on both legs of each pair.
    for (int pair = 0; pair < 2; ++pair) {
      EXPECT_EQ(q[PlanarQuadruped::AlphaIndex(2 * pair)],
                q[PlanarQuadruped::AlphaIndex(2 * pair + 1)]);
    }
    EXPECT_NEAR(model.KineticEnergy(q, qd),
                bounding.Kinetic(qb, qdb),
                1e-8 * bounding.Kinetic(qb, qdb));
    EXPECT_NEAR(model.PotentialEnergy(q), bounding.Potential(qb), 1e-12);

    const MatB restricted_mass =
        embedding.transpose() * model.MassMatrix(q) * embedding;
    const MatB mass = bounding.Mass(qb);
    worst_mass =
        std::max(worst_mass, MaxAbs(restricted_mass - mass) / MaxAbs(mass));
    EXPECT_LT(MaxAbs(restricted_mass - mass) / MaxAbs(mass), 1e-8)
        << restricted_mass << "\n\n"
        << mass;

    Vec<double, 4> tau_b;
    for (int i = 0; i < 4; ++i) tau_b[i] = unit(rng);
    VecU tau;
    for (int leg = 0; leg < 4; ++leg) {
      tau[2 * leg] = 0.5 * tau_b[2 * (leg / 2)];
      tau[2 * leg + 1] = 0.5 * tau_b[2 * (leg / 2) + 1];
    }
    const VecB restricted_forces =
        embedding.transpose() * model.GeneralizedForces(q, qd, tau);
    const VecB forces = bounding.Forces(qb, qdb, tau_b);
    const double error =
        MaxAbs(restricted_forces - forces) / (1.0 + MaxAbs(forces));
    worst_forces = std::max(worst_forces, error);
    EXPECT_LT(error, 1e-5) << "trial " << trial << "\nquadruped "
                           << restricted_forces.transpose() << "\nbounding  "
                           << forces.transpose();
    // The in-phase subspace is invariant: the left and right rows of each
    // pair agree, so that the pair's accelerations do too.
    const VecN full_forces = model.GeneralizedForces(q, qd, tau);
    for (int pair = 0; pair < 2; ++pair) {
      for (int offset : {3, 4, 11, 12}) {
        EXPECT_NEAR(full_forces[offset + 4 * pair],
                    full_forces[offset + 4 * pair + 2],
                    1e-12);
      }
    }
  }
  std::cout << "in-phase restriction vs bounding model: max relative |dM| = "
            << worst_mass << ", |df| = " << worst_forces << "\n";
}

}  // namespace
}  // namespace ceres_gait
