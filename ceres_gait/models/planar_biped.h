// PlanarBiped: the paper's planar biped with four series elastic actuators
// (docs/method.md section 2.2).
//
// Generalised coordinates (11)
//   q = (x, y, phi, alpha_L, l_L, alpha_R, l_R, u_alphaL, u_lL, u_alphaR,
//   u_lR):
// main-body centre (= hip) position and pitch, hip angle and leg length (hip
// to foot centre) of the left and right leg, and the four motor positions.
// Inputs tau = (tau_alphaL, tau_lL, tau_alphaR, tau_lR). Two contacts (feet
// L, R) with forces lambda = (lambda_xL, lambda_yL, lambda_xR, lambda_yR).
//
//   leg angle      theta_i = phi + alpha_i (0 = straight down),
//                  e_i = (sin theta_i, -cos theta_i)
//   bodies         main body (m1, j1) at (x, y), angle phi;
//                  upper leg i (m2, j2) at (x, y) + l2 e_i, angle theta_i;
//                  lower leg i (m3, j3) at (x, y) + (l_i - l3) e_i, angle
//                  theta_i; foot centre at (x, y) + l_i e_i
//   motors         T_motor = 1/2 j_alpha u_alphai'^2 + 1/2 m_l u_li'^2,
//                  decoupled, no gravity (reflected inertias)
//   SEA            F_li = k_l (l0 + u_li - l_i) + b_l (u_li' - l_i'),
//                  T_alphai = k_alpha (alpha0 + u_alphai - alpha_i)
//                             + b_alpha (u_alphai' - alpha_i'),
//                  acting with + on alpha_i / l_i and - on the motors, which
//                  also receive tau
//   contact i      phi_y,i = y - l_i cos theta_i - r_foot (normal gap),
//                  J_x,i = d(x + l_i sin theta_i + r_foot theta_i)/dq
//                  (rolling foot), J_y,i = d phi_y,i / dq
//
// so that M q'' = f(q, q', tau) + J^T lambda with f = -c(q, q') - dV_g/dq +
// SEA and input forces. M and c are derived in closed form from the bodies
// with ceres_gait/models/planar_kinematics.h. All quantities are normalised by
// total mass m0, leg length l0 and gravity g. The model knows nothing of Ceres:
// every function is templated on the scalar so that it runs on double and on
// ceres::Jet.
#ifndef CERES_GAIT_MODELS_PLANAR_BIPED_H_
#define CERES_GAIT_MODELS_PLANAR_BIPED_H_

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "ceres_gait/models/leg_mirror.h"
#include "ceres_gait/models/parameter_fields.h"
#include "ceres_gait/models/planar_kinematics.h"
#include "ceres_gait/numerics/eigen_types.h"

namespace ceres_gait {

struct PlanarBipedParameters {
  double m1 = 0.7;          // main-body mass [m0]
  double m2 = 0.1;          // upper-leg mass (each leg) [m0]
  double m3 = 0.05;         // lower-leg mass (each leg) [m0]
  double j1 = 0.4;          // main-body inertia about its centre [m0 l0^2]
  double j2 = 0.002;        // upper-leg inertia about its centre [m0 l0^2]
  double j3 = 0.002;        // lower-leg inertia about its centre [m0 l0^2]
  double l2 = 0.25;         // hip to upper-leg centre [l0]
  double l3 = 0.25;         // lower-leg centre to foot centre [l0]
  double r_foot = 0.05;     // foot radius [l0]
  double alpha0 = 0.0;      // rest hip angle of the hip spring [rad]
  double l0 = 1.0;          // uncompressed leg length [l0]
  double k_l = 10.0;        // leg spring stiffness [m0 g / l0]
  double k_alpha = 5.0;     // hip spring stiffness [m0 g l0 / rad]
  double zeta_l = 0.2;      // leg spring damping ratio [-]
  double zeta_alpha = 0.2;  // hip spring damping ratio [-]
  double m_l = 1.0;         // reflected inertia of a leg motor [m0]
  double j_alpha = 0.0157;  // reflected inertia of a hip motor [m0 l0^2]
  double mu = 1.0;          // foot-ground friction coefficient [-]
  double g = 1.0;           // gravity [g]

  // j_leg = j3 + (l0 - l3)^2 m3 + j2 + l2^2 m2, the inertia of a leg at rest
  // length about the hip [m0 l0^2].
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

  static const std::vector<ParameterField<PlanarBipedParameters>>& Fields() {
    using P = PlanarBipedParameters;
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

class PlanarBiped {
 public:
  static constexpr int kNumCoordinates = 11;   // see the file comment
  static constexpr int kNumInputs = 4;         // (tau_alphaL, tau_lL, ...)
  static constexpr int kNumContacts = 2;       // feet L, R
  static constexpr int kNumContactForces = 4;  // (lambda_xL, lambda_yL, ...)
  using Parameters = PlanarBipedParameters;

  // Coordinate indices.
  static constexpr int kX = 0;
  static constexpr int kY = 1;
  static constexpr int kPhi = 2;
  // Of leg i = 0 (L), 1 (R).
  static constexpr int AlphaIndex(int leg) { return 3 + 2 * leg; }
  static constexpr int LengthIndex(int leg) { return 4 + 2 * leg; }
  static constexpr int HipMotorIndex(int leg) { return 7 + 2 * leg; }
  static constexpr int LegMotorIndex(int leg) { return 8 + 2 * leg; }

  static const char* Name() { return "planar_biped"; }
  static std::array<const char*, kNumCoordinates> CoordinateNames() {
    return {"x",
            "y",
            "phi",
            "alpha_L",
            "l_L",
            "alpha_R",
            "l_R",
            "u_alphaL",
            "u_lL",
            "u_alphaR",
            "u_lR"};
  }
  static std::array<const char*, kNumInputs> InputNames() {
    return {"tau_alphaL", "tau_lL", "tau_alphaR", "tau_lR"};
  }
  static std::array<const char*, kNumContactForces> ContactForceNames() {
    return {"lambda_xL", "lambda_yL", "lambda_xR", "lambda_yR"};
  }
  // The name of each contact, in phase names
  // (ceres_gait/models/model_catalog.h).
  static std::array<const char*, kNumContacts> ContactNames() {
    return {"L", "R"};
  }
  // Index into lambda of the normal force of contact `foot`.
  static int NormalForceIndex(int foot) { return 2 * foot + 1; }
  // Index into lambda of the tangential force of contact `foot`.
  static int TangentialForceIndex(int foot) { return 2 * foot; }
  // Indices of the motor coordinates driven by each input (for work).
  static std::array<int, kNumInputs> MotorCoordinates() {
    return {7, 8, 9, 10};
  }

  PlanarBiped() = default;
  explicit PlanarBiped(const Parameters& parameters)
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
    for (int leg = 0; leg < 2; ++leg) {
      q[AlphaIndex(leg)] = p.alpha0 + 0.6 * unit[AlphaIndex(leg)];
      q[LengthIndex(leg)] = p.l0 * (1.0 + 0.2 * unit[LengthIndex(leg)]);
      q[HipMotorIndex(leg)] = kQuarterPi * unit[HipMotorIndex(leg)];
      q[LegMotorIndex(leg)] = 0.15 * p.l0 * unit[LegMotorIndex(leg)];
    }
    return q;
  }

  // Standing upright on both feet with the springs at rest: the default
  // value of every coordinate that a problem does not fix.
  Vec<double, kNumCoordinates> NominalConfiguration() const {
    const Parameters& p = parameters_;
    Vec<double, kNumCoordinates> q = Vec<double, kNumCoordinates>::Zero();
    q[kY] = p.l0 * std::cos(p.alpha0) + p.r_foot;
    for (int leg = 0; leg < 2; ++leg) {
      q[AlphaIndex(leg)] = p.alpha0;
      q[LengthIndex(leg)] = p.l0;
    }
    return q;
  }

  // Swaps the left and right legs and their motors, keeping x, y and phi.
  // Applies equally to q, q' and q''.
  template <typename T>
  static Vec<T, kNumCoordinates> Mirror(const Vec<T, kNumCoordinates>& q) {
    return SwapLeftAndRightLegs<PlanarBiped, T>(q);
  }

  // The mirror of the inputs (tau_alphaL, tau_lL, tau_alphaR, tau_lR) and of
  // the contact forces (lambda_xL, lambda_yL, lambda_xR, lambda_yR): the
  // left and right pairs swapped.
  template <typename T>
  static Vec<T, kNumInputs> MirrorInputs(const Vec<T, kNumInputs>& tau) {
    return SwapLeftAndRightPairs(tau);
  }
  template <typename T>
  static Vec<T, kNumContactForces> MirrorContactForces(
      const Vec<T, kNumContactForces>& lambda) {
    return SwapLeftAndRightPairs(lambda);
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
    for (int leg = 0; leg < 2; ++leg) {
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
    for (int leg = 0; leg < 2; ++leg) {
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

  // Normal gap phi_y,i = y - l_i cos theta_i - r_foot of each foot (>= 0 off
  // the ground).
  template <typename T>
  Vec<T, kNumContacts> ContactGaps(const Vec<T, kNumCoordinates>& q) const {
    using std::cos;
    Vec<T, kNumContacts> gaps;
    for (int leg = 0; leg < 2; ++leg) {
      const T theta = q[kPhi] + q[AlphaIndex(leg)];
      gaps[leg] =
          q[kY] - q[LengthIndex(leg)] * cos(theta) - T(parameters_.r_foot);
    }
    return gaps;
  }

  // Rows, in lambda order (x_L, y_L, x_R, y_R): d(contact point displacement
  // along each force component)/dq, so that J^T lambda is the generalised
  // contact force and J q' the contact point velocity Psi. The tangential
  // row differentiates x + l_i sin theta_i + r_foot theta_i (a rolling foot),
  // the normal row phi_y,i.
  template <typename T>
  Mat<T, kNumContactForces, kNumCoordinates> ContactJacobian(
      const Vec<T, kNumCoordinates>& q) const {
    using std::cos;
    using std::sin;
    Mat<T, kNumContactForces, kNumCoordinates> jacobian;
    jacobian.setZero();
    for (int leg = 0; leg < 2; ++leg) {
      const int a = AlphaIndex(leg);
      const int l = LengthIndex(leg);
      const T theta = q[kPhi] + q[a];
      const T sin_theta = sin(theta);
      const T cos_theta = cos(theta);
      const int row_x = TangentialForceIndex(leg);
      const int row_y = NormalForceIndex(leg);
      const T dx_dtheta = q[l] * cos_theta + T(parameters_.r_foot);
      jacobian(row_x, kX) = T(1.0);
      jacobian(row_x, kPhi) = dx_dtheta;
      jacobian(row_x, a) = dx_dtheta;
      jacobian(row_x, l) = sin_theta;
      const T dy_dtheta = q[l] * sin_theta;
      jacobian(row_y, kY) = T(1.0);
      jacobian(row_y, kPhi) = dy_dtheta;
      jacobian(row_y, a) = dy_dtheta;
      jacobian(row_y, l) = -cos_theta;
    }
    return jacobian;
  }

  // J'(q, q') q', the part of the contact-point acceleration J q'' + J' q'
  // that does not depend on q'' (for contact-constrained dynamics). With
  // theta = phi + alpha_i and the foot point of the Jacobian rows above:
  //   row x_i: 2 l_i' theta' cos theta - l_i theta'^2 sin theta
  //   row y_i: 2 l_i' theta' sin theta + l_i theta'^2 cos theta
  template <typename T>
  Vec<T, kNumContactForces> ContactAccelerationBias(
      const Vec<T, kNumCoordinates>& q,
      const Vec<T, kNumCoordinates>& qd) const {
    using std::cos;
    using std::sin;
    Vec<T, kNumContactForces> bias;
    for (int leg = 0; leg < 2; ++leg) {
      const int a = AlphaIndex(leg);
      const int l = LengthIndex(leg);
      const T theta = q[kPhi] + q[a];
      const T theta_rate = qd[kPhi] + qd[a];
      const T sin_theta = sin(theta);
      const T cos_theta = cos(theta);
      bias[TangentialForceIndex(leg)] =
          T(2.0) * qd[l] * theta_rate * cos_theta -
          q[l] * theta_rate * theta_rate * sin_theta;
      bias[NormalForceIndex(leg)] = T(2.0) * qd[l] * theta_rate * sin_theta +
                                    q[l] * theta_rate * theta_rate * cos_theta;
    }
    return bias;
  }

  template <typename T>
  T KineticEnergy(const Vec<T, kNumCoordinates>& q,
                  const Vec<T, kNumCoordinates>& qd) const {
    return T(0.5) * qd.dot(MassMatrix(q) * qd);
  }

  // Gravity of the links (zero at height 0) plus the elastic energy of the
  // four SEA springs.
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
    for (int leg = 0; leg < 2; ++leg) {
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
  // Calls visit(mass, inertia, centre, angle) for each of the five link
  // bodies: the main body, then upper and lower leg of L and of R. The
  // centre's bias acceleration is computed from qd.
  template <typename T, typename Visitor>
  void ForEachBody(const Vec<T, kNumCoordinates>& q,
                   const Vec<T, kNumCoordinates>& qd,
                   Visitor visit) const {
    using Affine = AffineFunction<kNumCoordinates>;
    const Parameters& p = parameters_;
    const PlanarPoint<T, kNumCoordinates> hip =
        BasePoint<T, kNumCoordinates>(q, kX, kY);
    visit(p.m1, p.j1, hip, Affine::Coordinate(kPhi));
    for (int leg = 0; leg < 2; ++leg) {
      const Affine theta = Affine::Coordinate(kPhi).Plus(AlphaIndex(leg));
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

#endif  // CERES_GAIT_MODELS_PLANAR_BIPED_H_
