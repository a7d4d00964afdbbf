// FixedSizeCholesky (ceres_gait/numerics/fixed_size_cholesky.h) against Eigen's
// LLT on random symmetric positive definite matrices (A = B B^T + I) of the
// sizes the models have: L L^T = A, L equal to Eigen's factor, and A x = b
// solved to rounding; on ceres::Jet the derivative parts of x match Eigen's
// too.
#include "ceres_gait/numerics/fixed_size_cholesky.h"

#include <Eigen/Cholesky>
#include <random>

#include "ceres/jet.h"
#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

template <int N>
Mat<double, N, N> RandomPositiveDefinite(std::mt19937* rng) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Mat<double, N, N> b;
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) b(i, j) = uniform(*rng);
  }
  return b * b.transpose() + Mat<double, N, N>::Identity();
}

template <int N>
void CheckAgainstEigen() {
  std::mt19937 rng(N);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Mat<double, N, N> a = RandomPositiveDefinite<N>(&rng);
    Vec<double, N> b;
    for (int i = 0; i < N; ++i) b[i] = uniform(rng);
    const FixedSizeCholesky<double, N> factor(a);
    const Mat<double, N, N> lower =
        factor.lower().template triangularView<Eigen::Lower>();
    EXPECT_LT((lower * lower.transpose() - a).cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::LLT<Mat<double, N, N>> eigen(a);
    EXPECT_LT(
        (lower - Mat<double, N, N>(eigen.matrixL())).cwiseAbs().maxCoeff(),
        1e-12);
    const Vec<double, N> x = factor.Solve(b);
    EXPECT_LT((a * x - b).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((x - eigen.solve(b)).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(FixedSizeCholeskyTest, MatchesEigenLltOnDoubles) {
  CheckAgainstEigen<1>();
  CheckAgainstEigen<3>();
  CheckAgainstEigen<11>();
}

TEST(FixedSizeCholeskyTest, DerivativesMatchEigenLltOnJets) {
  constexpr int kN = 11;
  constexpr int kDerivatives = 5;
  using J = ceres::Jet<double, kDerivatives>;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  // A(t) = A0 + sum_d t_d (A_d + A_d^T) and b(t) = b0 + sum_d t_d b_d: every
  // entry has a derivative along each of the kDerivatives directions.
  const Mat<double, kN, kN> a0 = RandomPositiveDefinite<kN>(&rng);
  Mat<J, kN, kN> a;
  Vec<J, kN> b;
  for (int i = 0; i < kN; ++i) {
    b[i] = J(uniform(rng));
    for (int d = 0; d < kDerivatives; ++d) b[i].v[d] = uniform(rng);
    for (int j = 0; j <= i; ++j) {
      a(i, j) = J(a0(i, j));
      for (int d = 0; d < kDerivatives; ++d) a(i, j).v[d] = 0.1 * uniform(rng);
      a(j, i) = a(i, j);
    }
  }
  const Vec<J, kN> x = FixedSizeCholesky<J, kN>(a).Solve(b);
  const Vec<J, kN> expected = Eigen::LLT<Mat<J, kN, kN>>(a).solve(b);
  for (int i = 0; i < kN; ++i) {
    EXPECT_NEAR(x[i].a, expected[i].a, 1e-12) << i;
    for (int d = 0; d < kDerivatives; ++d) {
      EXPECT_NEAR(x[i].v[d], expected[i].v[d], 1e-11) << i << " " << d;
    }
  }
}

}  // namespace
}  // namespace ceres_gait
