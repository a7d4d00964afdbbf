// Hopper1D: the paper's one-dimensional hopper (section II-D, Fig. 1b).
//
// Generalised coordinates q = (y, l, u_l): main-body height, leg length (hip
// to foot centre) and leg-motor position. One input tau = (tau_l), one contact
// with one force component lambda = (lambda_y), the normal force.
//
//   kinetic energy  T = 1/2 m_mb y'^2 + 1/2 m3 (y' - l')^2 + 1/2 m_r u_l'^2
//   mass matrix     M = [[m_mb + m3, -m3, 0], [-m3, m3, 0], [0, 0, m_r]]
//   SEA force       F = k_l (l0 + u_l - l) + b_l (u_l' - l'),
//                   b_l = 2 zeta_l sqrt(k_l m3)
//   forces          f = (-(m_mb + m3) g, m3 g + F, tau_l - F)
//   contact gap     phi_y = y - l - r_foot,   J = dphi_y/dq = (1, -1, 0)
//
// so that M q'' = f + J^T lambda. M^-1 J^T = (0, -1/m3, 0): y' and u_l' are
// continuous through impacts, l' is not.
//
// All quantities are normalised by total mass m0, leg length l0 and gravity g.
// The model knows nothing of Ceres: every function is templated on the scalar
// so that it runs on double and on ceres::Jet.
#ifndef CERES_GAIT_MODELS_HOPPER1D_H_
#define CERES_GAIT_MODELS_HOPPER1D_H_

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "ceres_gait/models/parameter_fields.h"
#include "ceres_gait/numerics/eigen_types.h"

namespace ceres_gait {

struct Hopper1DParameters {
  double m_mb = 0.95;    // main-body mass (main body and upper leg) [m0]
  double m3 = 0.05;      // foot (lower-leg) mass [m0]
  double k_l = 10.0;     // leg spring stiffness [m0 g / l0]
  double zeta_l = 0.2;   // leg spring damping ratio [-]
  double r_foot = 0.05;  // foot radius [l0]
  double m_r = 2.4;      // reflected inertia of the leg motor [m0]
  double l0 = 1.0;       // uncompressed leg length [l0]
  double g = 1.0;        // gravity [g]

  // b_l = 2 zeta_l sqrt(k_l m3), the leg damping [m0 sqrt(g / l0)].
  double LegDamping() const { return 2.0 * zeta_l * std::sqrt(k_l * m3); }

  static const std::vector<ParameterField<Hopper1DParameters>>& Fields() {
    using P = Hopper1DParameters;
    static const std::vector<ParameterField<P>> fields = {
        {"m_mb", &P::m_mb, "main-body mass [m0]", ParameterDomain::kPositive},
        {"m3", &P::m3, "foot mass [m0]", ParameterDomain::kPositive},
        {"k_l", &P::k_l, "leg stiffness [m0 g/l0]", ParameterDomain::kPositive},
        {"zeta_l",
         &P::zeta_l,
         "leg damping ratio [-]",
         ParameterDomain::kNonNegative},
        {"r_foot",
         &P::r_foot,
         "foot radius [l0]",
         ParameterDomain::kNonNegative},
        {"m_r", &P::m_r, "leg-motor inertia [m0]", ParameterDomain::kPositive},
        {"l0", &P::l0, "rest leg length [l0]", ParameterDomain::kPositive},
        {"g", &P::g, "gravity [g]", ParameterDomain::kPositive},
    };
    return fields;
  }

  bool IsValid(std::string* error) const {
    return CheckParameterFields(*this, Fields(), error);
  }
};

class Hopper1D {
 public:
  static constexpr int kNumCoordinates = 3;    // (y, l, u_l)
  static constexpr int kNumInputs = 1;         // (tau_l)
  static constexpr int kNumContacts = 1;       // one foot
  static constexpr int kNumContactForces = 1;  // (lambda_y)
  using Parameters = Hopper1DParameters;

  static const char* Name() { return "hopper1d"; }
  static std::array<const char*, kNumCoordinates> CoordinateNames() {
    return {"y", "l", "u_l"};
  }
  static std::array<const char*, kNumInputs> InputNames() { return {"tau_l"}; }
  static std::array<const char*, kNumContactForces> ContactForceNames() {
    return {"lambda_y"};
  }
  // The name of each contact, in phase names
  // (ceres_gait/models/model_catalog.h).
  static std::array<const char*, kNumContacts> ContactNames() {
    return {"foot"};
  }
  // Index into lambda of the normal force of contact `foot`.
  static int NormalForceIndex(int /*foot*/) { return 0; }
  // Index into lambda of the tangential force of contact `foot`, or -1 when
  // the model has none.
  static int TangentialForceIndex(int /*foot*/) { return -1; }
  // Indices of the motor coordinates driven by each input (for work).
  static std::array<int, kNumInputs> MotorCoordinates() { return {2}; }

  Hopper1D() = default;
  explicit Hopper1D(const Parameters& parameters) : parameters_(parameters) {}
  const Parameters& parameters() const { return parameters_; }

  // A configuration in the model's natural range, for sampling-based checks
  // (continuous-coordinate detection, tests). `unit` holds numbers in [-1, 1].
  Vec<double, kNumCoordinates> SampleConfiguration(
      const std::array<double, kNumCoordinates>& unit) const {
    const Parameters& p = parameters_;
    return Vec<double, kNumCoordinates>(p.l0 * (1.2 + 0.3 * unit[0]),
                                        p.l0 * (1.0 + 0.2 * unit[1]),
                                        p.l0 * 0.2 * unit[2]);
  }

  // Standing on the ground with the spring at rest: the default value of
  // every coordinate that a problem does not fix.
  Vec<double, kNumCoordinates> NominalConfiguration() const {
    const Parameters& p = parameters_;
    return Vec<double, kNumCoordinates>(p.l0 + p.r_foot, p.l0, 0.0);
  }

  template <typename T>
  Mat<T, kNumCoordinates, kNumCoordinates> MassMatrix(
      const Vec<T, kNumCoordinates>& /*q*/) const {
    const Parameters& p = parameters_;
    Mat<T, kNumCoordinates, kNumCoordinates> mass;
    mass << T(p.m_mb + p.m3), T(-p.m3), T(0.0),  //
        T(-p.m3), T(p.m3), T(0.0),               //
        T(0.0), T(0.0), T(p.m_r);
    return mass;
  }

  // f(q, q', tau): every generalised force except the contact forces.
  template <typename T>
  Vec<T, kNumCoordinates> GeneralizedForces(
      const Vec<T, kNumCoordinates>& q,
      const Vec<T, kNumCoordinates>& qd,
      const Vec<T, kNumInputs>& tau) const {
    const Parameters& p = parameters_;
    const T spring = T(p.k_l) * (T(p.l0) + q[2] - q[1]) +
                     T(p.LegDamping()) * (qd[2] - qd[1]);
    return Vec<T, kNumCoordinates>(
        T(-(p.m_mb + p.m3) * p.g), T(p.m3 * p.g) + spring, tau[0] - spring);
  }

  // Normal gap phi_y of each contact (>= 0 off the ground).
  template <typename T>
  Vec<T, kNumContacts> ContactGaps(const Vec<T, kNumCoordinates>& q) const {
    return Vec<T, kNumContacts>(q[0] - q[1] - T(parameters_.r_foot));
  }

  // Rows: d(contact point displacement along each force component)/dq, so
  // that J^T lambda is the generalised contact force and J q' the contact
  // point velocity Psi.
  template <typename T>
  Mat<T, kNumContactForces, kNumCoordinates> ContactJacobian(
      const Vec<T, kNumCoordinates>& /*q*/) const {
    Mat<T, kNumContactForces, kNumCoordinates> jacobian;
    jacobian << T(1.0), T(-1.0), T(0.0);
    return jacobian;
  }

  // J'(q, q') q' = 0: the contact Jacobian is constant.
  template <typename T>
  Vec<T, kNumContactForces> ContactAccelerationBias(
      const Vec<T, kNumCoordinates>& /*q*/,
      const Vec<T, kNumCoordinates>& /*qd*/) const {
    return Vec<T, kNumContactForces>::Zero();
  }

  template <typename T>
  T KineticEnergy(const Vec<T, kNumCoordinates>& q,
                  const Vec<T, kNumCoordinates>& qd) const {
    return T(0.5) * qd.dot(MassMatrix(q) * qd);
  }

  // Gravity (zero at y = 0 for the body and foot centre height 0) plus the
  // elastic energy of the leg spring.
  template <typename T>
  T PotentialEnergy(const Vec<T, kNumCoordinates>& q) const {
    const Parameters& p = parameters_;
    const T deflection = T(p.l0) + q[2] - q[1];
    return T(p.m_mb * p.g) * q[0] + T(p.m3 * p.g) * (q[0] - q[1]) +
           T(0.5 * p.k_l) * deflection * deflection;
  }

 private:
  Parameters parameters_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_MODELS_HOPPER1D_H_
