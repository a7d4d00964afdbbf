// FixedSizeCholesky: the Cholesky factorisation A = L L^T of a small
// symmetric positive definite matrix of size fixed at compile time, and
// solves A x = b with it, written as plain loops over the lower triangle:
//
//   L_jj = sqrt(A_jj - sum_{k<j} L_jk^2),
//   L_ij = (A_ij - sum_{k<j} L_ik L_jk) / L_jj              (i > j),
//   L y = b forward, then L^T x = y backward.
//
// It is what the contact-constrained dynamics
// (ceres_gait/models/contact_dynamics.h) factor the mass matrix with. Templated
// on the scalar; under automatic differentiation (T a ceres::Jet) Eigen's LLT
// runs its kernels on dynamic-size blocks, and on the biped's 11 x 11 mass
// matrix in Jet<double, 31> these loops factor and solve about 3 times faster
// (ceres_gait_dynamics_bench, rows eigen_llt_solve and cholesky_solve). The
// matrix must be positive definite (a mass matrix is); nothing is checked,
// and a failing pivot gives NaN.
#ifndef CERES_GAIT_NUMERICS_FIXED_SIZE_CHOLESKY_H_
#define CERES_GAIT_NUMERICS_FIXED_SIZE_CHOLESKY_H_

#include <cmath>

#include "ceres_gait/numerics/eigen_types.h"

namespace ceres_gait {

template <typename T, int N>
class FixedSizeCholesky {
 public:
  // Reads the lower triangle of `matrix` only.
  explicit FixedSizeCholesky(const Mat<T, N, N>& matrix) {
    using std::sqrt;
    for (int j = 0; j < N; ++j) {
      T pivot = matrix(j, j);
      for (int k = 0; k < j; ++k) pivot -= lower_(j, k) * lower_(j, k);
      lower_(j, j) = sqrt(pivot);
      const T inverse_pivot = T(1.0) / lower_(j, j);
      for (int i = j + 1; i < N; ++i) {
        T sum = matrix(i, j);
        for (int k = 0; k < j; ++k) sum -= lower_(i, k) * lower_(j, k);
        lower_(i, j) = sum * inverse_pivot;
      }
    }
  }

  // x = A^-1 b.
  Vec<T, N> Solve(const Vec<T, N>& b) const {
    Vec<T, N> x;
    for (int i = 0; i < N; ++i) {
      T sum = b[i];
      for (int k = 0; k < i; ++k) sum -= lower_(i, k) * x[k];
      x[i] = sum / lower_(i, i);
    }
    for (int i = N - 1; i >= 0; --i) {
      T sum = x[i];
      for (int k = i + 1; k < N; ++k) sum -= lower_(k, i) * x[k];
      x[i] = sum / lower_(i, i);
    }
    return x;
  }

  // L (entries above the diagonal are unset).
  const Mat<T, N, N>& lower() const { return lower_; }

 private:
  Mat<T, N, N> lower_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_NUMERICS_FIXED_SIZE_CHOLESKY_H_
