// Fixed-size Eigen aliases on a scalar T (double or ceres::Jet), shared by the
// models and the residuals. Models are templated on T so that the same code
// runs under automatic differentiation; these aliases keep their signatures
// short.
#ifndef CERES_GAIT_NUMERICS_EIGEN_TYPES_H_
#define CERES_GAIT_NUMERICS_EIGEN_TYPES_H_

#include <Eigen/Core>

namespace ceres_gait {

template <typename T, int N>
using Vec = Eigen::Matrix<T, N, 1>;

template <typename T, int R, int C>
using Mat = Eigen::Matrix<T, R, C>;

// Read-only and writable views of raw parameter memory (Ceres hands residual
// functors plain pointers).
template <typename T, int N>
using ConstVecMap = Eigen::Map<const Eigen::Matrix<T, N, 1>>;
template <typename T, int N>
using VecMap = Eigen::Map<Eigen::Matrix<T, N, 1>>;

}  // namespace ceres_gait

#endif  // CERES_GAIT_NUMERICS_EIGEN_TYPES_H_
