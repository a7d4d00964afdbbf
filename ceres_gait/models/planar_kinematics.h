// Closed-form planar rigid-body kinematics for Lagrangian models.
//
// A body of mass m and centroidal inertia j has its centre at p(q) in the
// plane and angle theta(q). With p' = J_p q' and theta' = J_theta q' its
// kinetic energy T = 1/2 m |p'|^2 + 1/2 j theta'^2 contributes
//
//   to the mass matrix                 m J_p^T J_p + j J_theta^T J_theta,
//   to the Coriolis/centrifugal vector c = m J_p^T (J_p' q'),
//   to the generalised forces          m J_p^T (0, -g)   (gravity along -y).
//
// The Coriolis term follows from d/dt(dT/dq') - dT/dq = M q'' + c: the two
// terms quadratic in q' that involve dJ_p/dq combine into one because column
// k of J_p is dp/dq_k, so d(J_p)_{:,k}/dq_l = d^2 p/dq_k dq_l is symmetric in
// k and l. Here theta is affine in q, so J_theta is constant and the angular
// part contributes nothing to c.
//
// Positions are a base point (two coordinates of q, e.g. the hip (x, y)) plus
// radial terms s(q) e(theta(q)) with s and theta affine in q,
// e(theta) = (sin theta, -cos theta) (pointing down at theta = 0) and
// n(theta) = de/dtheta = (cos theta, sin theta). For one term
//
//   d/dt (s e)      = s' e + s theta' n,
//   d^2/dt^2 (s e)  = s'' e + s theta'' n  +  2 s' theta' n - s theta'^2 e,
//
// where the last two terms are its part of J_p' q' (the velocity-product or
// "bias" acceleration). Header-only and independent of Ceres: everything is
// templated on the scalar T (double or ceres::Jet) and branches only on the
// (double) structure of the affine functions, never on values of T.
#ifndef CERES_GAIT_MODELS_PLANAR_KINEMATICS_H_
#define CERES_GAIT_MODELS_PLANAR_KINEMATICS_H_

#include <bitset>
#include <cmath>

#include "ceres_gait/numerics/eigen_types.h"

namespace ceres_gait {

// a(q) = offset + gradient . q, with constant (double) coefficients.
template <int N>
struct AffineFunction {
  double offset = 0.0;
  Eigen::Matrix<double, 1, N> gradient = Eigen::Matrix<double, 1, N>::Zero();

  static AffineFunction Constant(double value) {
    AffineFunction function;
    function.offset = value;
    return function;
  }
  // coefficient * q[index] + offset.
  static AffineFunction Coordinate(int index,
                                   double coefficient = 1.0,
                                   double offset = 0.0) {
    AffineFunction function;
    function.offset = offset;
    function.gradient[index] = coefficient;
    return function;
  }
  // Adds coefficient * q[index]; returns *this for chaining.
  AffineFunction& Plus(int index, double coefficient = 1.0) {
    gradient[index] += coefficient;
    return *this;
  }

  template <typename T>
  T Value(const Vec<T, N>& q) const {
    T value = T(offset);
    for (int k = 0; k < N; ++k) {
      if (gradient[k] != 0.0) value += T(gradient[k]) * q[k];
    }
    return value;
  }
  // d/dt a(q) = gradient . q'.
  template <typename T>
  T Rate(const Vec<T, N>& qd) const {
    T rate = T(0.0);
    for (int k = 0; k < N; ++k) {
      if (gradient[k] != 0.0) rate += T(gradient[k]) * qd[k];
    }
    return rate;
  }
};

// A point of a mechanism: its position p(q), Jacobian J_p = dp/dq and bias
// acceleration J_p' q' (the part of p'' that does not involve q'').
// `columns` marks the coordinates that p can depend on (the base point's two
// and those in the length or angle of a radial term): every other column of
// J_p is exactly zero, and the products below skip it. On the biped a body
// depends on 2 to 5 of the 11 coordinates, and the dense J_p^T J_p was most
// of the cost of its dynamics under automatic differentiation.
template <typename T, int N>
struct PlanarPoint {
  Vec<T, 2> position;
  Mat<T, 2, N> jacobian;
  Vec<T, 2> bias_acceleration;
  std::bitset<N> columns;
};

// The point p = (q[x_index], q[y_index]).
template <typename T, int N>
PlanarPoint<T, N> BasePoint(const Vec<T, N>& q, int x_index, int y_index) {
  PlanarPoint<T, N> point;
  point.position << q[x_index], q[y_index];
  point.jacobian.setZero();
  point.jacobian(0, x_index) = T(1.0);
  point.jacobian(1, y_index) = T(1.0);
  point.bias_acceleration.setZero();
  point.columns.set(x_index);
  point.columns.set(y_index);
  return point;
}

// Adds the radial term s(q) e(theta(q)) to *point; see the file comment.
// Pass qd = 0 when only the position and Jacobian are needed.
template <typename T, int N>
void AddRadialTerm(const AffineFunction<N>& length,
                   const AffineFunction<N>& angle,
                   const Vec<T, N>& q,
                   const Vec<T, N>& qd,
                   PlanarPoint<T, N>* point) {
  using std::cos;
  using std::sin;
  const T s = length.Value(q);
  const T s_rate = length.Rate(qd);
  const T theta = angle.Value(q);
  const T theta_rate = angle.Rate(qd);
  const Vec<T, 2> e(sin(theta), -cos(theta));
  const Vec<T, 2> n(cos(theta), sin(theta));
  point->position += s * e;
  for (int k = 0; k < N; ++k) {
    if (length.gradient[k] != 0.0) {
      point->jacobian.col(k) += T(length.gradient[k]) * e;
      point->columns.set(k);
    }
    if (angle.gradient[k] != 0.0) {
      point->jacobian.col(k) += (T(angle.gradient[k]) * s) * n;
      point->columns.set(k);
    }
  }
  point->bias_acceleration +=
      (T(2.0) * s_rate * theta_rate) * n - (s * theta_rate * theta_rate) * e;
}

// *mass_matrix += m J_p^T J_p + j J_theta^T J_theta for a body of mass m and
// centroidal inertia j centred at `centre`, with angle `angle`.
template <typename T, int N>
void AddBodyMassMatrix(double mass,
                       double inertia,
                       const PlanarPoint<T, N>& centre,
                       const AffineFunction<N>& angle,
                       Mat<T, N, N>* mass_matrix) {
  // m (J_p^T J_p)_kl = m (J_0k J_0l + J_1k J_1l) over the structurally
  // nonzero columns k, l only, each pair once (M is symmetric).
  const Mat<T, 2, N>& jacobian = centre.jacobian;
  for (int k = 0; k < N; ++k) {
    if (!centre.columns[k]) continue;
    for (int l = 0; l <= k; ++l) {
      if (!centre.columns[l]) continue;
      const T entry = T(mass) * (jacobian(0, k) * jacobian(0, l) +
                                 jacobian(1, k) * jacobian(1, l));
      (*mass_matrix)(k, l) += entry;
      if (l != k) (*mass_matrix)(l, k) += entry;
    }
  }
  for (int k = 0; k < N; ++k) {
    if (angle.gradient[k] == 0.0) continue;
    for (int l = 0; l < N; ++l) {
      if (angle.gradient[l] == 0.0) continue;
      (*mass_matrix)(k, l) +=
          T(inertia * angle.gradient[k] * angle.gradient[l]);
    }
  }
}

// *coriolis += m J_p^T (J_p' q'): the body's Coriolis/centrifugal
// generalised force, entering the equations as M q'' + c = Q.
template <typename T, int N>
void AddBodyCoriolis(double mass,
                     const PlanarPoint<T, N>& centre,
                     Vec<T, N>* coriolis) {
  const Mat<T, 2, N>& jacobian = centre.jacobian;
  const Vec<T, 2>& bias = centre.bias_acceleration;
  for (int k = 0; k < N; ++k) {
    if (!centre.columns[k]) continue;
    (*coriolis)[k] += (T(mass) * jacobian(0, k)) * bias[0] +
                      (T(mass) * jacobian(1, k)) * bias[1];
  }
}

// *force += m J_p^T (0, -g): the generalised force of gravity on the body,
// i.e. -d(m g p_y)/dq.
template <typename T, int N>
void AddBodyGravity(double mass,
                    double gravity,
                    const PlanarPoint<T, N>& centre,
                    Vec<T, N>* force) {
  for (int k = 0; k < N; ++k) {
    if (centre.columns[k]) {
      (*force)[k] -= T(mass * gravity) * centre.jacobian(1, k);
    }
  }
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_MODELS_PLANAR_KINEMATICS_H_
