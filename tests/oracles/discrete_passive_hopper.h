// Test oracle: an exact, step-by-step solver of the discrete (time-stepping)
// equations of the PASSIVE 1-D hopper, written independently of the library's
// residual code. Only the Hopper1DParameters struct is taken from
// ceres_gait/models/hopper1d.h; the mass matrix, forces and gap are rebuilt
// here from the parameters so that this is a separate code path.
//
// Passive: the leg motor is locked, u_l = 0 and u_l' = 0 at every knot (the
// motor row of the dynamics only determines the motor torque and is ignored).
// The reduced 2-DoF model on q = (y, l) is
//
//   M2 = [[m_mb + m3, -m3], [-m3, m3]]
//   f2(q, q') = (-(m_mb + m3) g, m3 g + F),
//   F = k_l (l0 - l) + b_l (0 - l'),   b_l = 2 zeta_l sqrt(k_l m3)
//   J = (1, -1),  phi = y - l - r_foot
//   a(q, q', lambda) = M2^-1 (f2(q, q') + J^T lambda).
//
// A step from knot k to knot k + 1 with step h; lambda_{k+1} is the (piecewise
// constant) contact force over the interval:
//
// (BE) backward Euler
//   q_{k+1}  = q_k  + h q'_{k+1}
//   q'_{k+1} = q'_k + h a(q_{k+1}, q'_{k+1}, lambda_{k+1})
//
// (PT) partial trapezoid; y is the continuous coordinate (its velocity is
//   continuous through impacts since M2^-1 J^T = (0, -1/m3)), l is not:
//   y_{k+1}  = y_k + h/2 (y'_{k+1} + y'_k)
//   l_{k+1}  = l_k + h l'_{k+1}
//   q'_{k+1} = q'_k + h/2 (a(q_{k+1}, q'_{k+1}, lambda_{k+1}) +
//                          a(q_k, q'_k, lambda_{k+1}))
//   (the SAME lambda_{k+1} in both halves).
//
// Complementarity at knot k + 1:
//   phi_{k+1} = y_{k+1} - l_{k+1} - r_foot >= 0,  lambda_{k+1} >= 0,
//   phi_{k+1} lambda_{k+1} = 0.
//
// Each step is affine in x = (y, l, y', l')_{k+1} and lambda_{k+1}, so it is a
// one-contact linear complementarity problem, solved exactly: first with
// lambda = 0 (4x4 linear system); if phi_{k+1} >= 0 that is the solution;
// otherwise phi_{k+1} = 0 is imposed with lambda unknown (5x5 system) and
// lambda >= 0 is required. The velocity equations are solved in the
// equivalent form M2 (q'_{k+1} - q'_k) = h (...) (M2 is invertible).
//
// Round-off: at a grazing contact the free solution may give phi = -eps and
// the contact solution lambda = -eps. A lambda within a tiny tolerance below
// zero is then resolved as lambda = 0 with the free solution. A clearly
// negative lambda (phi_{k+1} grows with lambda_{k+1}, so phi_free < 0 implies
// lambda > 0 in exact arithmetic) or a singular system is reported as a
// failure.
#ifndef CERES_GAIT_TESTS_ORACLES_DISCRETE_PASSIVE_HOPPER_H_
#define CERES_GAIT_TESTS_ORACLES_DISCRETE_PASSIVE_HOPPER_H_

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "ceres_gait/models/hopper1d.h"

namespace ceres_gait {
namespace testing {

enum class OracleScheme { kBackwardEuler, kPartialTrapezoid };

struct OracleKnot {
  double y, l, yd, ld, lambda;
};

namespace oracle_internal {

// Solves one step from `from` into `to`. Returns false on an LCP failure.
inline bool SolveStep(const Hopper1DParameters& p,
                      OracleScheme scheme,
                      double h,
                      const OracleKnot& from,
                      OracleKnot* to) {
  const double m1 = p.m_mb + p.m3;
  const double m3 = p.m3;
  const double k = p.k_l;
  const double b = 2.0 * p.zeta_l * std::sqrt(p.k_l * p.m3);
  const double g = p.g;
  const double rest = p.l0;

  // Weight of the new knot in the position (per coordinate) and velocity
  // updates; the old knot gets 1 - weight.
  const bool trapezoid = scheme == OracleScheme::kPartialTrapezoid;
  const double th_y = trapezoid ? 0.5 : 1.0;
  const double th_l = 1.0;
  const double th_v = trapezoid ? 0.5 : 1.0;

  Eigen::Matrix2d mass;
  mass << m1, -m3, -m3, m3;
  // f2(q, q') = c0 + K q + B q'.
  const Eigen::Vector2d c0(-m1 * g, m3 * g + k * rest);
  Eigen::Matrix2d stiff;
  stiff << 0.0, 0.0, 0.0, -k;
  Eigen::Matrix2d damp;
  damp << 0.0, 0.0, 0.0, -b;
  const Eigen::Vector2d jt(1.0, -1.0);

  const Eigen::Vector2d q0(from.y, from.l);
  const Eigen::Vector2d v0(from.yd, from.ld);
  const Eigen::Vector2d f0 = c0 + stiff * q0 + damp * v0;

  // Unknowns x = (y, l, yd, ld, lambda) at k + 1; rows 0-3 the dynamics,
  // row 4 the contact condition phi = 0.
  Eigen::Matrix<double, 5, 5> a = Eigen::Matrix<double, 5, 5>::Zero();
  Eigen::Matrix<double, 5, 1> rhs = Eigen::Matrix<double, 5, 1>::Zero();
  // y - h th_y yd = y_k + h (1 - th_y) yd_k.
  a(0, 0) = 1.0;
  a(0, 2) = -h * th_y;
  rhs(0) = from.y + h * (1.0 - th_y) * from.yd;
  // l - h th_l ld = l_k + h (1 - th_l) ld_k.
  a(1, 1) = 1.0;
  a(1, 3) = -h * th_l;
  rhs(1) = from.l + h * (1.0 - th_l) * from.ld;
  // M2 v - h th_v (K q + B v) - h J^T lambda
  //     = M2 v_k + h th_v c0 + h (1 - th_v) f2(q_k, v_k).
  a.block<2, 2>(2, 0) = -h * th_v * stiff;
  a.block<2, 2>(2, 2) = mass - h * th_v * damp;
  a.block<2, 1>(2, 4) = -h * jt;
  rhs.segment<2>(2) = mass * v0 + h * th_v * c0 + h * (1.0 - th_v) * f0;
  // y - l = r_foot.
  a(4, 0) = 1.0;
  a(4, 1) = -1.0;
  rhs(4) = p.r_foot;

  // Free flight: lambda = 0.
  const Eigen::FullPivLU<Eigen::Matrix4d> free_lu(a.block<4, 4>(0, 0));
  if (!free_lu.isInvertible()) return false;
  const Eigen::Vector4d x_free = free_lu.solve(rhs.head<4>());
  const double phi_free = x_free(0) - x_free(1) - p.r_foot;
  OracleKnot free_knot{x_free(0), x_free(1), x_free(2), x_free(3), 0.0};
  if (phi_free >= 0.0) {
    *to = free_knot;
    return true;
  }

  // Contact: phi = 0, lambda unknown.
  const Eigen::FullPivLU<Eigen::Matrix<double, 5, 5>> contact_lu(a);
  if (!contact_lu.isInvertible()) return false;
  const Eigen::Matrix<double, 5, 1> x = contact_lu.solve(rhs);
  if (x(4) >= 0.0) {
    *to = OracleKnot{x(0), x(1), x(2), x(3), x(4)};
    return true;
  }
  // Grazing round-off (see the header comment).
  const double force_scale = m1 * g + k * rest + 1.0;
  if (x(4) >= -1e-13 * force_scale) {
    *to = free_knot;
    return true;
  }
  return false;
}

}  // namespace oracle_internal

// Simulates num_knots knots (knot 0 = initial state, lambda of knot 0 = 0)
// with step h. Returns false on an LCP failure (or invalid arguments); the
// knots solved so far are left in *knots.
inline bool SimulateDiscretePassiveHopper(const Hopper1DParameters& p,
                                          OracleScheme scheme,
                                          double h,
                                          int num_knots,
                                          const OracleKnot& initial,
                                          std::vector<OracleKnot>* knots) {
  if (knots == nullptr) return false;
  knots->clear();
  if (num_knots < 1 || !(h > 0.0) || !(p.m_mb > 0.0) || !(p.m3 > 0.0)) {
    return false;
  }
  knots->reserve(num_knots);
  OracleKnot start = initial;
  start.lambda = 0.0;
  knots->push_back(start);
  for (int i = 1; i < num_knots; ++i) {
    OracleKnot next;
    if (!oracle_internal::SolveStep(p, scheme, h, knots->back(), &next)) {
      return false;
    }
    knots->push_back(next);
  }
  return true;
}

// How far a solved passive-hopper trajectory (q = (y, l, u_l) per knot) is
// from the oracle simulated from (y, l) = (1.3, 1.0) at rest with the same
// scheme and step: the largest |y - y_oracle| and |l - l_oracle|, and
// whether u_l = 0 (locked) at every knot. simulated: the oracle ran.
struct OracleDistance {
  bool simulated = false;
  double height = 0.0;
  double length = 0.0;
  bool motor_locked = true;
};

inline OracleDistance DistanceToDiscretePassiveHopper(
    const Hopper1DParameters& p,
    OracleScheme scheme,
    double h,
    const std::vector<const double*>& q) {
  OracleDistance distance;
  std::vector<OracleKnot> oracle;
  const OracleKnot initial{1.3, 1.0, 0.0, 0.0, 0.0};
  distance.simulated = SimulateDiscretePassiveHopper(
      p, scheme, h, static_cast<int>(q.size()), initial, &oracle);
  if (!distance.simulated || oracle.size() != q.size()) return distance;
  for (size_t k = 0; k < q.size(); ++k) {
    distance.height =
        std::max(distance.height, std::abs(q[k][0] - oracle[k].y));
    distance.length =
        std::max(distance.length, std::abs(q[k][1] - oracle[k].l));
    distance.motor_locked = distance.motor_locked && q[k][2] == 0.0;
  }
  return distance;
}

}  // namespace testing
}  // namespace ceres_gait

#endif  // CERES_GAIT_TESTS_ORACLES_DISCRETE_PASSIVE_HOPPER_H_
