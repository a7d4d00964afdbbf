// Contact-constrained dynamics and the plastic impact map of any model, the
// continuous and discrete parts of the hybrid dynamics that the event-driven
// simulation and the multiple-shooting reference integrate.
//
// A contact is *closed* when its foot is on the ground and does not slip:
// every force row of the contact (the normal one and, for feet with
// friction, the tangential one) is then a holonomic constraint whose
// contact-point velocity J_C q' is zero. With J_C the rows of
// Model::ContactJacobian of the closed contacts, f = GeneralizedForces and
// b = J_C' q' (Model::ContactAccelerationBias, or a central difference of J
// along q' for models without it), the constrained dynamics are
//
//   M q'' = f + J_C^T lambda_C,   J_C q'' + b = 0
//   =>  lambda_C = -(J_C M^-1 J_C^T)^-1 (J_C M^-1 f + b),
//       q''      = M^-1 (f + J_C^T lambda_C),
//
// and the forces of open contacts are zero. At a touchdown the contacts C+
// that are closed after it (the touching foot and those already down) stop
// plastically, eqs. (9)-(10) of the paper:
//
//   q'+ = q'- + M^-1 J_C+^T Lambda,   J_C+ q'+ = 0
//   =>  Lambda = -(J_C+ M^-1 J_C+^T)^-1 J_C+ q'-.
//
// Everything is templated on the scalar (double or ceres::Jet). A closed set
// is a bit mask over the model's contacts (bit i: contact i closed).
#ifndef CERES_GAIT_MODELS_CONTACT_DYNAMICS_H_
#define CERES_GAIT_MODELS_CONTACT_DYNAMICS_H_

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <type_traits>
#include <utility>
#include <vector>

#include "ceres_gait/numerics/eigen_types.h"
#include "ceres_gait/numerics/fixed_size_cholesky.h"

namespace ceres_gait {

// HasContactAccelerationBias<Model>: Model::ContactAccelerationBias(q, q')
// exists (J'(q, q') q', exact); otherwise a central difference is used.
template <typename Model, typename = void>
struct HasContactAccelerationBias : std::false_type {};
template <typename Model>
struct HasContactAccelerationBias<
    Model,
    std::void_t<decltype(std::declval<const Model&>()
                             .template ContactAccelerationBias<double>(
                                 Vec<double, Model::kNumCoordinates>(),
                                 Vec<double, Model::kNumCoordinates>()))>>
    : std::true_type {};

// The force rows (indices into lambda) of the closed contacts, in order.
template <typename Model>
std::vector<int> ClosedForceRows(unsigned closed) {
  std::vector<int> rows;
  for (int c = 0; c < Model::kNumContacts; ++c) {
    if ((closed >> c & 1u) == 0) continue;
    if (Model::TangentialForceIndex(c) >= 0) {
      rows.push_back(Model::TangentialForceIndex(c));
    }
    rows.push_back(Model::NormalForceIndex(c));
  }
  return rows;
}

// J'(q, q') q' for all force rows.
template <typename Model, typename T>
Vec<T, Model::kNumContactForces> ContactBias(
    const Model& model,
    const Vec<T, Model::kNumCoordinates>& q,
    const Vec<T, Model::kNumCoordinates>& qd) {
  if constexpr (HasContactAccelerationBias<Model>::value) {
    return model.ContactAccelerationBias(q, qd);
  } else {
    // (J(q + s q') - J(q - s q')) q' / (2 s): error O(s^2).
    const T step(1e-5);
    const auto above =
        model.ContactJacobian(Vec<T, Model::kNumCoordinates>(q + step * qd));
    const auto below =
        model.ContactJacobian(Vec<T, Model::kNumCoordinates>(q - step * qd));
    return (above - below) * qd / (T(2.0) * step);
  }
}

// Matrices with at most one row or column per contact force row: fixed
// maximum sizes, so that no evaluation allocates (under automatic
// differentiation most of an interval's cost was heap traffic).
template <typename Model, typename T>
using ClosedRowsMatrix = Eigen::Matrix<T,
                                       Eigen::Dynamic,
                                       Model::kNumCoordinates,
                                       Eigen::RowMajor,
                                       Model::kNumContactForces,
                                       Model::kNumCoordinates>;
template <typename Model, typename T>
using ClosedColumnsMatrix = Eigen::Matrix<T,
                                          Model::kNumCoordinates,
                                          Eigen::Dynamic,
                                          Eigen::ColMajor,
                                          Model::kNumCoordinates,
                                          Model::kNumContactForces>;
template <typename Model, typename T>
using ClosedSquareMatrix = Eigen::Matrix<T,
                                         Eigen::Dynamic,
                                         Eigen::Dynamic,
                                         Eigen::ColMajor,
                                         Model::kNumContactForces,
                                         Model::kNumContactForces>;
template <typename Model, typename T>
using ClosedVector = Eigen::
    Matrix<T, Eigen::Dynamic, 1, Eigen::ColMajor, Model::kNumContactForces, 1>;

// The rows J_C of the contact Jacobian for the force rows `rows`, and
// M^-1 J_C^T, with `factor` the Cholesky factor of M(q).
template <typename Model, typename T>
struct ClosedContactJacobian {
  ClosedRowsMatrix<Model, T> jacobian;
  ClosedColumnsMatrix<Model, T> inverse_mass_jt;
};

template <typename Model, typename T>
ClosedContactJacobian<Model, T> ClosedJacobian(
    const Model& model,
    const Vec<T, Model::kNumCoordinates>& q,
    const FixedSizeCholesky<T, Model::kNumCoordinates>& factor,
    const std::vector<int>& rows) {
  const auto jacobian_all = model.ContactJacobian(q);
  ClosedContactJacobian<Model, T> closed;
  closed.jacobian.resize(static_cast<int>(rows.size()), Model::kNumCoordinates);
  closed.inverse_mass_jt.resize(Model::kNumCoordinates,
                                static_cast<int>(rows.size()));
  for (size_t i = 0; i < rows.size(); ++i) {
    closed.jacobian.row(i) = jacobian_all.row(rows[i]);
    closed.inverse_mass_jt.col(i) = factor.Solve(
        Vec<T, Model::kNumCoordinates>(jacobian_all.row(rows[i]).transpose()));
  }
  return closed;
}

template <typename Model, typename T>
struct ContactDynamicsResult {
  Vec<T, Model::kNumCoordinates> acceleration;
  Vec<T, Model::kNumContactForces> lambda;  // zero on open contacts
};

// q'' and lambda of the constrained dynamics with the contacts in `closed`.
template <typename Model, typename T>
ContactDynamicsResult<Model, T> ConstrainedDynamics(
    const Model& model,
    const Vec<T, Model::kNumCoordinates>& q,
    const Vec<T, Model::kNumCoordinates>& qd,
    const Vec<T, Model::kNumInputs>& tau,
    unsigned closed) {
  constexpr int kN = Model::kNumCoordinates;
  using DynamicVec = ClosedVector<Model, T>;
  ContactDynamicsResult<Model, T> result;
  result.lambda.setZero();
  const Mat<T, kN, kN> mass = model.MassMatrix(q);
  const FixedSizeCholesky<T, kN> factor(mass);
  const Vec<T, kN> forces = model.GeneralizedForces(q, qd, tau);
  const std::vector<int> rows = ClosedForceRows<Model>(closed);
  if (rows.empty()) {
    result.acceleration = factor.Solve(forces);
    return result;
  }
  const auto bias_all = ContactBias(model, q, qd);
  const int m = static_cast<int>(rows.size());
  DynamicVec bias(m);
  for (int i = 0; i < m; ++i) bias[i] = bias_all[rows[i]];
  const auto [jacobian, inverse_mass_jt] =
      ClosedJacobian(model, q, factor, rows);
  const ClosedSquareMatrix<Model, T> delassus = jacobian * inverse_mass_jt;
  const Vec<T, kN> free_acceleration = factor.Solve(forces);
  const DynamicVec lambda =
      delassus.llt().solve(DynamicVec(-(jacobian * free_acceleration) - bias));
  result.acceleration = free_acceleration + inverse_mass_jt * lambda;
  for (int i = 0; i < m; ++i) result.lambda[rows[i]] = lambda[i];
  return result;
}

// The velocity after a plastic impact that closes the contacts in `closed`
// (eqs. 9-10), and the impulse Lambda of each force row (zero elsewhere).
template <typename Model, typename T>
std::pair<Vec<T, Model::kNumCoordinates>, Vec<T, Model::kNumContactForces>>
ImpactMap(const Model& model,
          const Vec<T, Model::kNumCoordinates>& q,
          const Vec<T, Model::kNumCoordinates>& qd_before,
          unsigned closed) {
  constexpr int kN = Model::kNumCoordinates;
  using DynamicVec = ClosedVector<Model, T>;
  Vec<T, Model::kNumContactForces> impulse =
      Vec<T, Model::kNumContactForces>::Zero();
  const std::vector<int> rows = ClosedForceRows<Model>(closed);
  if (rows.empty()) return {qd_before, impulse};
  const FixedSizeCholesky<T, kN> factor(model.MassMatrix(q));
  const int m = static_cast<int>(rows.size());
  const auto [jacobian, inverse_mass_jt] =
      ClosedJacobian(model, q, factor, rows);
  const ClosedSquareMatrix<Model, T> delassus = jacobian * inverse_mass_jt;
  const DynamicVec lambda =
      delassus.llt().solve(DynamicVec(-(jacobian * qd_before)));
  for (int i = 0; i < m; ++i) impulse[rows[i]] = lambda[i];
  return {Vec<T, kN>(qd_before + inverse_mass_jt * lambda), impulse};
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_MODELS_CONTACT_DYNAMICS_H_
