// The contact inequalities g <= 0 of one closed foot, shared by the
// shooting residuals that hold them at a node (ShootingNodeConstraints) and
// at a phase's end (ShootingEndContacts):
//
//   g[0] = -lambda_y,   and with friction   g[1] = lambda_x - mu lambda_y,
//                                           g[2] = -lambda_x - mu lambda_y
//
// with lambda the contact forces of the constrained dynamics [the model's
// force] and mu the friction coefficient [dimensionless].
#ifndef CERES_GAIT_RESIDUALS_CLOSED_FOOT_ROWS_H_
#define CERES_GAIT_RESIDUALS_CLOSED_FOOT_ROWS_H_

#include "ceres_gait/numerics/eigen_types.h"

namespace ceres_gait {

// The inequalities of a closed foot c, g <= 0: -lambda_y and, with
// friction, the half-planes +-lambda_x - mu lambda_y. Written from g[0];
// returns the number of rows (ClosedFootRows).
template <typename Model>
int ClosedFootRows(int c) {
  return Model::TangentialForceIndex(c) >= 0 ? 3 : 1;
}
template <typename Model, typename T>
int WriteClosedFootRows(const Vec<T, Model::kNumContactForces>& lambda,
                        int c,
                        double mu,
                        T* g) {
  const T normal = lambda[Model::NormalForceIndex(c)];
  g[0] = -normal;
  const int tangential = Model::TangentialForceIndex(c);
  if (tangential < 0) return 1;
  g[1] = lambda[tangential] - T(mu) * normal;
  g[2] = -lambda[tangential] - T(mu) * normal;
  return 3;
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_CLOSED_FOOT_ROWS_H_
