// SupernodalLdlt (ceres_gait/numerics/supernodal_ldlt.h) against
// Eigen::SimplicialLDLT, the scalar factorisation of the same matrix in the
// same order (no pivoting in either): the pivots per column (to 1e-10,
// relative), the nonzeros of L (equal), and the solution of A x = b (to
// 1e-10, relative, and A x - b small), on random sparse symmetric matrices:
// positive definite, quasi-definite (a KKT-like [[H, J^T], [J, -delta I]]),
// banded with a wrap-around (a periodic trajectory), and with the merging of
// chains into panels off (every panel one column) and loose.
#include "ceres_gait/numerics/supernodal_ldlt.h"

#include <random>
#include <vector>

#include "Eigen/SparseCholesky"
#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

using Matrix = SupernodalLdlt::Matrix;

// The lower triangle of a symmetric matrix from entries (any triangle;
// repeats add up), every diagonal entry present.
Matrix Lower(int n, const std::vector<Eigen::Triplet<double>>& entries) {
  std::vector<Eigen::Triplet<double>> lower;
  for (const auto& t : entries) {
    lower.emplace_back(
        std::max(t.row(), t.col()), std::min(t.row(), t.col()), t.value());
  }
  Matrix a(n, n);
  a.setFromTriplets(lower.begin(), lower.end());
  a.makeCompressed();
  return a;
}

// Random sparse symmetric: about `density` of the off-diagonal entries,
// diagonal `diagonal` + noise; the last `negative` rows get a negative
// diagonal (a KKT matrix's dual block).
Matrix RandomSymmetric(
    int n, double density, double diagonal, int negative, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<Eigen::Triplet<double>> entries;
  for (int i = 0; i < n; ++i) {
    const bool dual = i >= n - negative;
    const double noise = uniform(generator);
    entries.emplace_back(i, i, dual ? -0.5 - noise : diagonal + noise);
    for (int j = 0; j < i; ++j) {
      const bool both_dual = dual && j >= n - negative;
      if (!both_dual && uniform(generator) < density) {
        entries.emplace_back(i, j, 2.0 * uniform(generator) - 1.0);
      }
    }
  }
  return Lower(n, entries);
}

// A block-banded matrix of `blocks` blocks of size `block` coupled to their
// neighbours, the last coupled to the first (periodicity).
Matrix PeriodicBanded(int blocks, int block, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const int n = blocks * block;
  std::vector<Eigen::Triplet<double>> entries;
  for (int b = 0; b < blocks; ++b) {
    const int next = (b + 1) % blocks;
    for (int i = 0; i < block; ++i) {
      const int row = b * block + i;
      entries.emplace_back(row, row, 4.0 * block + uniform(generator));
      for (int j = 0; j < i; ++j) {
        entries.emplace_back(row, b * block + j, uniform(generator));
      }
      for (int j = 0; j < block; ++j) {
        entries.emplace_back(next * block + j, row, uniform(generator));
      }
    }
  }
  return Lower(n, entries);
}

void ExpectMatchesSimplicial(const Matrix& a,
                             const SupernodalLdlt::Options& options) {
  Eigen::SimplicialLDLT<Matrix, Eigen::Lower, Eigen::NaturalOrdering<int>>
      reference;
  reference.compute(a);
  ASSERT_EQ(reference.info(), Eigen::Success);
  SupernodalLdlt ldlt(options);
  ldlt.Analyze(a);
  ASSERT_TRUE(ldlt.Factorize(a));
  EXPECT_EQ(ldlt.factor_nonzeros(),
            reference.matrixL().nestedExpression().nonZeros());
  const Eigen::VectorXd& d = reference.vectorD();
  for (int k = 0; k < a.cols(); ++k) {
    EXPECT_NEAR(ldlt.pivots()[k], d[k], 1e-10 * std::abs(d[k]))
        << "column " << k;
  }
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(a.cols(), -1.0, 2.0);
  const Eigen::VectorXd x = ldlt.Solve(b);
  const Eigen::VectorXd expected = reference.solve(b);
  EXPECT_LE((x - expected).lpNorm<Eigen::Infinity>(),
            1e-10 * expected.lpNorm<Eigen::Infinity>());
  const Eigen::VectorXd residual = a.selfadjointView<Eigen::Lower>() * x - b;
  EXPECT_LE(residual.lpNorm<Eigen::Infinity>(), 1e-10);
}

SupernodalLdlt::Options SingleColumns() {
  SupernodalLdlt::Options options;
  options.max_zero_fraction = 0.0;
  options.small_width = 1;
  return options;
}

SupernodalLdlt::Options Loose() {
  SupernodalLdlt::Options options;
  options.max_zero_fraction = 0.6;
  options.small_width = 16;
  return options;
}

TEST(SupernodalLdlt, PositiveDefiniteMatchesSimplicial) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Matrix a = RandomSymmetric(60, 0.05, 10.0, 0, seed);
    ExpectMatchesSimplicial(a, SupernodalLdlt::Options());
    ExpectMatchesSimplicial(a, SingleColumns());
    ExpectMatchesSimplicial(a, Loose());
  }
}

TEST(SupernodalLdlt, QuasiDefiniteKktMatchesSimplicialWithNegativePivots) {
  const Matrix a = RandomSymmetric(80, 0.08, 10.0, 30, 7);
  ExpectMatchesSimplicial(a, SupernodalLdlt::Options());
  ExpectMatchesSimplicial(a, Loose());
  SupernodalLdlt ldlt;
  ldlt.Analyze(a);
  ASSERT_TRUE(ldlt.Factorize(a));
  EXPECT_EQ((ldlt.pivots().array() < 0.0).count(), 30);
}

TEST(SupernodalLdlt, PeriodicBandedFormsWidePanels) {
  const Matrix a = PeriodicBanded(30, 6, 3);
  ExpectMatchesSimplicial(a, SupernodalLdlt::Options());
  ExpectMatchesSimplicial(a, SingleColumns());
  SupernodalLdlt ldlt;
  ldlt.Analyze(a);
  // Dense blocks of 6 coupled in a chain: far fewer panels than columns.
  EXPECT_LT(ldlt.num_supernodes(), a.cols() / 3);
}

TEST(SupernodalLdlt, RefactorisesNewValuesOnTheSamePattern) {
  Matrix a = RandomSymmetric(50, 0.1, 8.0, 10, 11);
  SupernodalLdlt ldlt;
  ldlt.Analyze(a);
  ASSERT_TRUE(ldlt.Factorize(a));
  for (int e = 0; e < a.nonZeros(); ++e) a.valuePtr()[e] *= 1.5;
  ASSERT_TRUE(ldlt.Factorize(a));
  Eigen::SimplicialLDLT<Matrix, Eigen::Lower, Eigen::NaturalOrdering<int>>
      reference(a);
  for (int k = 0; k < a.cols(); ++k) {
    EXPECT_NEAR(ldlt.pivots()[k],
                reference.vectorD()[k],
                1e-10 * std::abs(reference.vectorD()[k]));
  }
}

TEST(SupernodalLdlt, ZeroPivotFails) {
  std::vector<Eigen::Triplet<double>> entries = {
      {0, 0, 1.0}, {1, 0, 1.0}, {1, 1, 1.0}, {2, 2, 1.0}};
  const Matrix a = Lower(3, entries);
  SupernodalLdlt ldlt;
  ldlt.Analyze(a);
  EXPECT_FALSE(ldlt.Factorize(a));
}

}  // namespace
}  // namespace ceres_gait
