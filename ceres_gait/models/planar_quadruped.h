// PlanarQuadruped: a planar quadruped of four of the biped's series elastic
// legs (ceres_gait/models/planar_biped.h) on one main body, the front and the
// hind hips at +-l1 from its centre along the body axis. Left and right legs
// move in the sagittal plane: a left and a right leg moving in phase are the
// leg of the two-legged bounding model (m1 0.7, m2 0.1, m3 0.05, l1 0.75,
// l2 = l3 = 0.25, j1 0.4, k_alpha 5, k_l 10), which is why each leg carries
// half of that leg (tests/models/planar_quadruped_test.cc checks the
// reduction).
//
// Legs and contacts, in this order (i = 0..3):
//   HL  hind left,  hip at -l1     HR  hind right, hip at -l1
//   FL  front left, hip at +l1     FR  front right, hip at +l1
//
// Generalised coordinates (19)
//   q = (x, y, phi, alpha_HL, l_HL, alpha_HR, l_HR, alpha_FL, l_FL,
//        alpha_FR, l_FR, u_alphaHL, u_lHL, ..., u_alphaFR, u_lFR):
// main-body centre position and pitch (phi > 0 raises the front), hip angle
// and leg length (hip to foot centre) of each leg, and the eight motor
// positions. Inputs tau = (tau_alphaHL, tau_lHL, ..., tau_alphaFR, tau_lFR).
// Four contacts with forces lambda = (lambda_xHL, lambda_yHL, ...,
// lambda_xFR, lambda_yFR).
//
//   body axis      a = (cos phi, sin phi) (= e(phi + pi/2) below)
//   hip i          h_i = (x, y) + s_i l1 a,  s_i = -1 (hind), +1 (front)
//   leg angle      theta_i = phi + alpha_i (0 = straight down),
//                  e_i = (sin theta_i, -cos theta_i)
//   bodies         main body (m1, j1) at (x, y), angle phi;
//                  upper leg i (m2, j2) at h_i + l2 e_i, angle theta_i;
//                  lower leg i (m3, j3) at h_i + (l_i - l3) e_i, angle
//                  theta_i; foot centre at h_i + l_i e_i
//   motors         T_motor = sum_i 1/2 j_alpha u_alphai'^2 + 1/2 m_l u_li'^2,
//                  decoupled, no gravity (reflected inertias)
//   SEA            F_li = k_l (l0 + u_li - l_i) + b_l (u_li' - l_i'),
//                  T_alphai = k_alpha (alpha0 + u_alphai - alpha_i)
//                             + b_alpha (u_alphai' - alpha_i'),
//                  acting with + on alpha_i / l_i and - on the motors, which
//                  also receive tau; b_l and b_alpha from the damping ratios
//                  by the biped's formulas (LegDamping, HipDamping)
//   contact i      phi_y,i = y + s_i l1 sin phi - l_i cos theta_i - r_foot
//                  (normal gap), J_x,i = d(x + s_i l1 cos phi + l_i sin
//                  theta_i + r_foot theta_i)/dq (rolling foot),
//                  J_y,i = d phi_y,i / dq
//
// so that M q'' = f(q, q', tau) + J^T lambda with f = -c(q, q') - dV_g/dq +
// SEA and input forces. M and c are derived in closed form from the bodies
// with ceres_gait/models/planar_kinematics.h. Unlike the biped's, the hips
// are off the main body's centre, so a foot impulse has a moment about it:
// only the motor velocities are continuous through impacts.
//
// Mirror: swapping left and right (HL <-> HR, FL <-> FR; x, y and phi kept)
// is a symmetry of the model, declared by Mirror, MirrorInputs and
// MirrorContactForces (ceres_gait/models/model_traits.h). The built-in
// quadruped problem is a full stride, so that asymmetric gaits (gallops) are
// possible; quadruped_symmetric is the half stride whose second half is the
// mirror of the first (walk, trot, pace; a bound or a pronk as two of its
// cycles), with the hind hip angles equal at the end (docs/quadruped.md).
//
// All quantities are normalised by total mass m0, leg length l0 and gravity
// g. The model knows nothing of Ceres: every function is templated on the
// scalar so that it runs on double and on ceres::Jet.
#ifndef CERES_GAIT_MODELS_PLANAR_QUADRUPED_H_
#define CERES_GAIT_MODELS_PLANAR_QUADRUPED_H_

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "ceres_gait/models/leg_mirror.h"
#include "ceres_gait/models/parameter_fields.h"
#include "ceres_gait/models/planar_kinematics.h"
#include "ceres_gait/numerics/eigen_types.h"

namespace ceres_gait {

// The defaults make total mass m1 + 4 (m2 + m3) = 1, and a left-right pair
// of legs the leg of the bounding model (twice m2, m3, j2, j3, k_l, k_alpha,
// m_l, j_alpha; the same damping ratios, hence twice the damping).
struct PlanarQuadrupedParameters {
  double m1 = 0.7;           // main-body mass [m0]
  double m2 = 0.05;          // upper-leg mass (each leg) [m0]
  double m3 = 0.025;         // lower-leg mass (each leg) [m0]
  double j1 = 0.4;           // main-body inertia about its centre [m0 l0^2]
  double j2 = 0.001;         // upper-leg inertia about its centre [m0 l0^2]
  double j3 = 0.001;         // lower-leg inertia about its centre [m0 l0^2]
  double l1 = 0.75;          // main-body centre to a hip, along the axis [l0]
  double l2 = 0.25;          // hip to upper-leg centre [l0]
  double l3 = 0.25;          // lower-leg centre to foot centre [l0]
  double r_foot = 0.05;      // foot radius [l0]
  double alpha0 = 0.0;       // rest hip angle of the hip spring [rad]
  double l0 = 1.0;           // uncompressed leg length [l0]
  double k_l = 5.0;          // leg spring stiffness [m0 g / l0]
  double k_alpha = 2.5;      // hip spring stiffness [m0 g l0 / rad]
  double zeta_l = 0.2;       // leg spring damping ratio [-]
  double zeta_alpha = 0.2;   // hip spring damping ratio [-]
  double m_l = 0.5;          // reflected inertia of a leg motor [m0]
  double j_alpha = 0.00785;  // reflected inertia of a hip motor [m0 l0^2]
  double mu = 1.0;           // foot-ground friction coefficient [-]
  double g = 1.0;            // gravity [g]

  // j_leg = j3 + (l0 - l3)^2 m3 + j2 + l2^2 m2, the inertia of a leg at rest
  // length about its hip [m0 l0^2].
  double LegInertia() const {
    return j3 + (l0 - l3) * (l0 - l3) * m3 + j2 + l2 * l2 * m2;
  }
  // b_l = 2 zeta_l sqrt(k_l m3), the leg damping [m0 sqrt(g / l0)].
  double LegDamping() const { return 2.0 * zeta_l * std::sqrt(k_l * m3); }
  // b_alpha = 2 zeta_alpha sqrt(k_alpha j_leg), the hip damping
  // [m0 l0^2 sqrt(g / l0) / rad].
  double HipDamping() const {
    return 2.0 * zeta_alpha * std::sqrt(k_alpha * LegInertia());
  }

  static const std::vector<ParameterField<PlanarQuadrupedParameters>>&
  Fields() {
    using P = PlanarQuadrupedParameters;
    static const std::vector<ParameterField<P>> fields = {
        {"m1", &P::m1, "main-body mass [m0]", ParameterDomain::kPositive},
        {"m2", &P::m2, "upper-leg mass [m0]", ParameterDomain::kPositive},
        {"m3", &P::m3, "lower-leg mass [m0]", ParameterDomain::kPositive},
        {"j1",
         &P::j1,
         "main-body inertia [m0 l0^2]",
         ParameterDomain::kPositive},
        {"j2",
         &P::j2,
         "upper-leg inertia [m0 l0^2]",
         ParameterDomain::kNonNegative},
        {"j3",
         &P::j3,
         "lower-leg inertia [m0 l0^2]",
         ParameterDomain::kNonNegative},
        {"l1",
         &P::l1,
         "main-body centre to a hip [l0]",
         ParameterDomain::kNonNegative},
        {"l2",
         &P::l2,
         "hip to upper-leg centre [l0]",
         ParameterDomain::kNonNegative},
        {"l3",
         &P::l3,
         "lower-leg centre to foot centre [l0]",
         ParameterDomain::kNonNegative},
        {"r_foot",
         &P::r_foot,
         "foot radius [l0]",
         ParameterDomain::kNonNegative},
        {"alpha0", &P::alpha0, "rest hip angle [rad]", ParameterDomain::kAny},
        {"l0", &P::l0, "rest leg length [l0]", ParameterDomain::kPositive},
        {"k_l", &P::k_l, "leg stiffness [m0 g/l0]", ParameterDomain::kPositive},
        {"k_alpha",
         &P::k_alpha,
         "hip stiffness [m0 g l0/rad]",
         ParameterDomain::kPositive},
        {"zeta_l",
         &P::zeta_l,
         "leg damping ratio [-]",
         ParameterDomain::kNonNegative},
        {"zeta_alpha",
         &P::zeta_alpha,
         "hip damping ratio [-]",
         ParameterDomain::kNonNegative},
        {"m_l", &P::m_l, "leg-motor inertia [m0]", ParameterDomain::kPositive},
        {"j_alpha",
         &P::j_alpha,
         "hip-motor inertia [m0 l0^2]",
         ParameterDomain::kPositive},
        {"mu",
         &P::mu,
         "friction coefficient [-]",
         ParameterDomain::kNonNegative},
        {"g", &P::g, "gravity [g]", ParameterDomain::kPositive},
    };
    return fields;
  }

  bool IsValid(std::string* error) const {
    return CheckParameterFields(*this, Fields(), error);
  }
};

class PlanarQuadruped {
 public:
  static constexpr int kNumLegs = 4;           // HL, HR, FL, FR
  static constexpr int kNumCoordinates = 19;   // see the file comment
  static constexpr int kNumInputs = 8;         // (tau_alphaHL, tau_lHL, ...)
  static constexpr int kNumContacts = 4;       // feet HL, HR, FL, FR
  static constexpr int kNumContactForces = 8;  // (lambda_xHL, lambda_yHL, ...)
  using Parameters = PlanarQuadrupedParameters;

  // Coordinate indices.
  static constexpr int kX = 0;
  static constexpr int kY = 1;
  static constexpr int kPhi = 2;
  // Of leg i = 0 (HL), 1 (HR), 2 (FL), 3 (FR).
  static constexpr int AlphaIndex(int leg) { return 3 + 2 * leg; }
  static constexpr int LengthIndex(int leg) { return 4 + 2 * leg; }
  static constexpr int HipMotorIndex(int leg) { return 11 + 2 * leg; }
  static constexpr int LegMotorIndex(int leg) { return 12 + 2 * leg; }
  // s_i: -1 for a hind leg, +1 for a front leg.
  static constexpr double HipSide(int leg) { return leg < 2 ? -1.0 : 1.0; }

  static const char* Name() { return "planar_quadruped"; }
  static std::array<const char*, kNumCoordinates> CoordinateNames() {
    return {"x",
            "y",
            "phi",
            "alpha_HL",
            "l_HL",
            "alpha_HR",
            "l_HR",
            "alpha_FL",
            "l_FL",
            "alpha_FR",
            "l_FR",
            "u_alphaHL",
            "u_lHL",
            "u_alphaHR",
            "u_lHR",
            "u_alphaFL",
            "u_lFL",
            "u_alphaFR",
            "u_lFR"};
  }
  static std::array<const char*, kNumInputs> InputNames() {
    return {"tau_alphaHL",
            "tau_lHL",
            "tau_alphaHR",
            "tau_lHR",
            "tau_alphaFL",
            "tau_lFL",
            "tau_alphaFR",
            "tau_lFR"};
  }
  static std::array<const char*, kNumContactForces> ContactForceNames() {
    return {"lambda_xHL",
            "lambda_yHL",
            "lambda_xHR",
            "lambda_yHR",
            "lambda_xFL",
            "lambda_yFL",
            "lambda_xFR",
            "lambda_yFR"};
  }
  // The name of each contact, in phase names
  // (ceres_gait/models/model_catalog.h: "HL+FR" for a trot's diagonal).
  static std::array<const char*, kNumContacts> ContactNames() {
    return {"HL", "HR", "FL", "FR"};
  }
  // Index into lambda of the normal force of contact `foot`.
  static int NormalForceIndex(int foot) { return 2 * foot + 1; }
  // Index into lambda of the tangential force of contact `foot`.
  static int TangentialForceIndex(int foot) { return 2 * foot; }
  // Indices of the motor coordinates driven by each input (for work).
  static std::array<int, kNumInputs> MotorCoordinates() {
    return {11, 12, 13, 14, 15, 16, 17, 18};
  }

  // Swaps the left and right legs and their motors, keeping x, y and phi.
  // Applies equally to q, q' and q''.
  template <typename T>
  static Vec<T, kNumCoordinates> Mirror(const Vec<T, kNumCoordinates>& q) {
    return SwapLeftAndRightLegs<PlanarQuadruped, T>(q);
  }

  // The mirrors of the inputs and of the contact forces: each leg's pair of
  // entries (tau_alpha, tau_l) or (lambda_x, lambda_y) swapped with its
  // partner's.
  template <typename T>
  static Vec<T, kNumInputs> MirrorInputs(const Vec<T, kNumInputs>& tau) {
    return SwapLeftAndRightPairs(tau);
  }
  template <typename T>
  static Vec<T, kNumContactForces> MirrorContactForces(
      const Vec<T, kNumContactForces>& lambda) {
    return SwapLeftAndRightPairs(lambda);
  }

  PlanarQuadruped() = default;
  explicit PlanarQuadruped(const Parameters& parameters)
      : parameters_(parameters) {}
  const Parameters& parameters() const { return parameters_; }

  // A configuration in the model's natural range, for sampling-based checks
  // (continuous-coordinate detection, tests). `unit` holds numbers in [-1, 1].
  Vec<double, kNumCoordinates> SampleConfiguration(
      const std::array<double, kNumCoordinates>& unit) const {
    const Parameters& p = parameters_;
    const double kQuarterPi = std::atan(1.0);
    Vec<double, kNumCoordinates> q;
    q[kX] = 0.5 * p.l0 * unit[0];
    q[kY] = p.l0 * (1.0 + 0.3 * unit[1]) + p.r_foot;
    q[kPhi] = 0.3 * unit[2];
    for (int leg = 0; leg < kNumLegs; ++leg) {
      q[AlphaIndex(leg)] = p.alpha0 + 0.6 * unit[AlphaIndex(leg)];
      q[LengthIndex(leg)] = p.l0 * (1.0 + 0.2 * unit[LengthIndex(leg)]);
      q[HipMotorIndex(leg)] = kQuarterPi * unit[HipMotorIndex(leg)];
      q[LegMotorIndex(leg)] = 0.15 * p.l0 * unit[LegMotorIndex(leg)];
    }
    return q;
  }

  // Standing level on all four feet with the springs at rest: the default
  // value of every coordinate that a problem does not fix.
  Vec<double, kNumCoordinates> NominalConfiguration() const {
    const Parameters& p = parameters_;
    Vec<double, kNumCoordinates> q = Vec<double, kNumCoordinates>::Zero();
    q[kY] = p.l0 * std::cos(p.alpha0) + p.r_foot;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      q[AlphaIndex(leg)] = p.alpha0;
      q[LengthIndex(leg)] = p.l0;
    }
    return q;
  }

  template <typename T>
  Mat<T, kNumCoordinates, kNumCoordinates> MassMatrix(
      const Vec<T, kNumCoordinates>& q) const {
    const Parameters& p = parameters_;
    Mat<T, kNumCoordinates, kNumCoordinates> mass;
    mass.setZero();
    const Vec<T, kNumCoordinates> zero = Vec<T, kNumCoordinates>::Zero();
    ForEachBody(q,
                zero,
                [&mass](double m,
                        double j,
                        const PlanarPoint<T, kNumCoordinates>& centre,
                        const AffineFunction<kNumCoordinates>& angle) {
                  AddBodyMassMatrix(m, j, centre, angle, &mass);
                });
    for (int leg = 0; leg < kNumLegs; ++leg) {
      mass(HipMotorIndex(leg), HipMotorIndex(leg)) += T(p.j_alpha);
      mass(LegMotorIndex(leg), LegMotorIndex(leg)) += T(p.m_l);
    }
    return mass;
  }

  // f(q, q', tau): every generalised force except the contact forces,
  // -c(q, q') - dV_g/dq + SEA and input forces.
  template <typename T>
  Vec<T, kNumCoordinates> GeneralizedForces(
      const Vec<T, kNumCoordinates>& q,
      const Vec<T, kNumCoordinates>& qd,
      const Vec<T, kNumInputs>& tau) const {
    const Parameters& p = parameters_;
    Vec<T, kNumCoordinates> coriolis;
    coriolis.setZero();
    Vec<T, kNumCoordinates> forces;
    forces.setZero();
    ForEachBody(q,
                qd,
                [&](double m,
                    double /*j*/,
                    const PlanarPoint<T, kNumCoordinates>& centre,
                    const AffineFunction<kNumCoordinates>& /*angle*/) {
                  AddBodyCoriolis(m, centre, &coriolis);
                  AddBodyGravity(m, p.g, centre, &forces);
                });
    forces -= coriolis;
    const T leg_damping(p.LegDamping());
    const T hip_damping(p.HipDamping());
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const int a = AlphaIndex(leg);
      const int l = LengthIndex(leg);
      const int ua = HipMotorIndex(leg);
      const int ul = LegMotorIndex(leg);
      const T leg_force =
          T(p.k_l) * (T(p.l0) + q[ul] - q[l]) + leg_damping * (qd[ul] - qd[l]);
      const T hip_torque = T(p.k_alpha) * (T(p.alpha0) + q[ua] - q[a]) +
                           hip_damping * (qd[ua] - qd[a]);
      forces[a] += hip_torque;
      forces[l] += leg_force;
      forces[ua] += tau[2 * leg] - hip_torque;
      forces[ul] += tau[2 * leg + 1] - leg_force;
    }
    return forces;
  }

  // Normal gap phi_y,i = y + s_i l1 sin phi - l_i cos theta_i - r_foot of
  // each foot (>= 0 off the ground).
  template <typename T>
  Vec<T, kNumContacts> ContactGaps(const Vec<T, kNumCoordinates>& q) const {
    using std::cos;
    using std::sin;
    const Parameters& p = parameters_;
    Vec<T, kNumContacts> gaps;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const T theta = q[kPhi] + q[AlphaIndex(leg)];
      gaps[leg] = q[kY] + T(HipSide(leg) * p.l1) * sin(q[kPhi]) -
                  q[LengthIndex(leg)] * cos(theta) - T(p.r_foot);
    }
    return gaps;
  }

  // Rows, in lambda order (x_HL, y_HL, ..., x_FR, y_FR): d(contact point
  // displacement along each force component)/dq, so that J^T lambda is the
  // generalised contact force and J q' the contact point velocity Psi. The
  // tangential row differentiates the foot centre's x plus r_foot theta_i (a
  // rolling foot), the normal row phi_y,i.
  template <typename T>
  Mat<T, kNumContactForces, kNumCoordinates> ContactJacobian(
      const Vec<T, kNumCoordinates>& q) const {
    Mat<T, kNumContactForces, kNumCoordinates> jacobian;
    const Vec<T, kNumCoordinates> zero = Vec<T, kNumCoordinates>::Zero();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const PlanarPoint<T, kNumCoordinates> foot = FootCentre(leg, q, zero);
      const int row_x = TangentialForceIndex(leg);
      jacobian.row(row_x) = foot.jacobian.row(0);
      jacobian(row_x, kPhi) += T(parameters_.r_foot);
      jacobian(row_x, AlphaIndex(leg)) += T(parameters_.r_foot);
      jacobian.row(NormalForceIndex(leg)) = foot.jacobian.row(1);
    }
    return jacobian;
  }

  // J'(q, q') q', the part of the contact-point acceleration J q'' + J' q'
  // that does not depend on q'': the foot centre's bias acceleration (the
  // rolling term r_foot theta_i is linear in q and adds none), with theta =
  // phi + alpha_i:
  //   row x_i: -s_i l1 phi'^2 cos phi + 2 l_i' theta' cos theta
  //            - l_i theta'^2 sin theta
  //   row y_i: -s_i l1 phi'^2 sin phi + 2 l_i' theta' sin theta
  //            + l_i theta'^2 cos theta
  template <typename T>
  Vec<T, kNumContactForces> ContactAccelerationBias(
      const Vec<T, kNumCoordinates>& q,
      const Vec<T, kNumCoordinates>& qd) const {
    Vec<T, kNumContactForces> bias;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const PlanarPoint<T, kNumCoordinates> foot = FootCentre(leg, q, qd);
      bias[TangentialForceIndex(leg)] = foot.bias_acceleration[0];
      bias[NormalForceIndex(leg)] = foot.bias_acceleration[1];
    }
    return bias;
  }

  template <typename T>
  T KineticEnergy(const Vec<T, kNumCoordinates>& q,
                  const Vec<T, kNumCoordinates>& qd) const {
    return T(0.5) * qd.dot(MassMatrix(q) * qd);
  }

  // Gravity of the links (zero at height 0) plus the elastic energy of the
  // eight SEA springs.
  template <typename T>
  T PotentialEnergy(const Vec<T, kNumCoordinates>& q) const {
    const Parameters& p = parameters_;
    T energy = T(0.0);
    const Vec<T, kNumCoordinates> zero = Vec<T, kNumCoordinates>::Zero();
    ForEachBody(q,
                zero,
                [&](double m,
                    double /*j*/,
                    const PlanarPoint<T, kNumCoordinates>& centre,
                    const AffineFunction<kNumCoordinates>& /*angle*/) {
                  energy += T(m * p.g) * centre.position[1];
                });
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const T leg_deflection =
          T(p.l0) + q[LegMotorIndex(leg)] - q[LengthIndex(leg)];
      const T hip_deflection =
          T(p.alpha0) + q[HipMotorIndex(leg)] - q[AlphaIndex(leg)];
      energy += T(0.5 * p.k_l) * leg_deflection * leg_deflection +
                T(0.5 * p.k_alpha) * hip_deflection * hip_deflection;
    }
    return energy;
  }

 private:
  using Affine = AffineFunction<kNumCoordinates>;

  // The hip of `leg`, h_i = (x, y) + s_i l1 e(phi + pi/2).
  template <typename T>
  PlanarPoint<T, kNumCoordinates> Hip(int leg,
                                      const Vec<T, kNumCoordinates>& q,
                                      const Vec<T, kNumCoordinates>& qd) const {
    const double kHalfPi = 2.0 * std::atan(1.0);
    PlanarPoint<T, kNumCoordinates> hip =
        BasePoint<T, kNumCoordinates>(q, kX, kY);
    AddRadialTerm(Affine::Constant(HipSide(leg) * parameters_.l1),
                  Affine::Coordinate(kPhi, 1.0, kHalfPi),
                  q,
                  qd,
                  &hip);
    return hip;
  }

  static Affine LegAngle(int leg) {
    return Affine::Coordinate(kPhi).Plus(AlphaIndex(leg));
  }

  // The foot centre of `leg`, h_i + l_i e_i.
  template <typename T>
  PlanarPoint<T, kNumCoordinates> FootCentre(
      int leg,
      const Vec<T, kNumCoordinates>& q,
      const Vec<T, kNumCoordinates>& qd) const {
    PlanarPoint<T, kNumCoordinates> foot = Hip(leg, q, qd);
    AddRadialTerm(
        Affine::Coordinate(LengthIndex(leg)), LegAngle(leg), q, qd, &foot);
    return foot;
  }

  // Calls visit(mass, inertia, centre, angle) for each of the nine link
  // bodies: the main body, then upper and lower leg of HL, HR, FL and FR.
  // The centre's bias acceleration is computed from qd.
  template <typename T, typename Visitor>
  void ForEachBody(const Vec<T, kNumCoordinates>& q,
                   const Vec<T, kNumCoordinates>& qd,
                   Visitor visit) const {
    const Parameters& p = parameters_;
    visit(p.m1,
          p.j1,
          BasePoint<T, kNumCoordinates>(q, kX, kY),
          Affine::Coordinate(kPhi));
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const PlanarPoint<T, kNumCoordinates> hip = Hip(leg, q, qd);
      const Affine theta = LegAngle(leg);
      PlanarPoint<T, kNumCoordinates> upper = hip;
      AddRadialTerm(Affine::Constant(p.l2), theta, q, qd, &upper);
      visit(p.m2, p.j2, upper, theta);
      PlanarPoint<T, kNumCoordinates> lower = hip;
      AddRadialTerm(Affine::Coordinate(LengthIndex(leg), 1.0, -p.l3),
                    theta,
                    q,
                    qd,
                    &lower);
      visit(p.m3, p.j3, lower, theta);
    }
  }

  Parameters parameters_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_MODELS_PLANAR_QUADRUPED_H_
