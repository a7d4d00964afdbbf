// KktSystem (ceres_gait/solvers/kkt_system.h) against a dense Eigen
// reference on small random KKT matrices [[W + D + delta_w I, J^T], [J,
// -delta_c I]]: the solution of K u = r (to 1e-10, relative) and the inertia
// (the signs of K's eigenvalues, from Eigen::SelfAdjointEigenSolver), for a
// quasi-definite case (W positive definite, J full rank: inertia (n, m, 0)),
// an indefinite W (the inertia the dense eigenvalues give) and a
// rank-deficient J with delta_c = 0 (reported singular: a zero or relatively
// tiny pivot) and delta_c = 1e-2.
#include "ceres_gait/solvers/kkt_system.h"

#include <random>
#include <vector>

#include "Eigen/Dense"
#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

struct RandomKkt {
  int n = 0, m = 0;
  std::vector<int> hessian_rows, hessian_columns, jacobian_rows,
      jacobian_columns;
  std::vector<double> hessian, jacobian, diagonal;
};

// A sparse random W (lower triangle, about a third of the entries, some
// repeated), J (about half the entries) and D.
RandomKkt MakeRandomKkt(int n, int m, double w_shift, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  RandomKkt kkt;
  kkt.n = n;
  kkt.m = m;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j) {
      if (i == j || uniform(generator) > 0.4) {
        kkt.hessian_rows.push_back(i);
        kkt.hessian_columns.push_back(j);
        kkt.hessian.push_back(uniform(generator) + (i == j ? w_shift : 0.0));
      }
    }
  }
  kkt.hessian_rows.push_back(n - 1);  // a repeated entry adds up
  kkt.hessian_columns.push_back(0);
  kkt.hessian.push_back(0.25);
  for (int r = 0; r < m; ++r) {
    for (int j = 0; j < n; ++j) {
      if (j == r || uniform(generator) > 0.0) {
        kkt.jacobian_rows.push_back(r);
        kkt.jacobian_columns.push_back(j);
        kkt.jacobian.push_back(uniform(generator) + (j == r ? 2.0 : 0.0));
      }
    }
  }
  for (int j = 0; j < n; ++j)
    kkt.diagonal.push_back(0.5 + uniform(generator) * 0.4);
  return kkt;
}

void Analyze(const RandomKkt& kkt, KktOrdering ordering, KktSystem* system) {
  system->Analyze(kkt.n,
                  kkt.m,
                  kkt.hessian_rows,
                  kkt.hessian_columns,
                  kkt.jacobian_rows,
                  kkt.jacobian_columns,
                  ordering);
}

Eigen::MatrixXd Dense(const RandomKkt& kkt, double delta_w, double delta_c) {
  const int size = kkt.n + kkt.m;
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(size, size);
  for (size_t e = 0; e < kkt.hessian.size(); ++e) {
    const int i = kkt.hessian_rows[e], j = kkt.hessian_columns[e];
    k(i, j) += kkt.hessian[e];
    if (i != j) k(j, i) += kkt.hessian[e];
  }
  for (size_t e = 0; e < kkt.jacobian.size(); ++e) {
    const int r = kkt.n + kkt.jacobian_rows[e], j = kkt.jacobian_columns[e];
    k(r, j) += kkt.jacobian[e];
    k(j, r) += kkt.jacobian[e];
  }
  for (int j = 0; j < kkt.n; ++j) k(j, j) += kkt.diagonal[j] + delta_w;
  for (int r = 0; r < kkt.m; ++r) k(kkt.n + r, kkt.n + r) -= delta_c;
  return k;
}

void ExpectMatchesDense(const RandomKkt& kkt,
                        double delta_w,
                        double delta_c,
                        KktOrdering ordering) {
  KktSystem system;
  Analyze(kkt, ordering, &system);
  ASSERT_TRUE(system.Factorize(kkt.hessian.data(),
                               kkt.jacobian.data(),
                               kkt.diagonal.data(),
                               delta_w,
                               delta_c));
  const Eigen::MatrixXd dense = Dense(kkt, delta_w, delta_c);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(dense);
  const Eigen::VectorXd& values = eigen.eigenvalues();
  EXPECT_EQ(system.num_positive(), (values.array() > 0).count());
  EXPECT_EQ(system.num_negative(), (values.array() < 0).count());

  const Eigen::VectorXd rhs = Eigen::VectorXd::LinSpaced(kkt.n + kkt.m, -1, 2);
  Eigen::VectorXd solution;
  system.Solve(rhs, &solution, 1);
  const Eigen::VectorXd reference = dense.fullPivLu().solve(rhs);
  EXPECT_LT((solution - reference).norm(), 1e-10 * reference.norm());
}

// Without regularisation (an ordering that takes no dual pivot before one
// of its columns): the inertia is (n, m, 0).
void ExpectInertiaNM(const RandomKkt& kkt,
                     KktOrdering ordering = KktOrdering::kPrimalFirst) {
  KktSystem system;
  Analyze(kkt, ordering, &system);
  ASSERT_TRUE(system.Factorize(
      kkt.hessian.data(), kkt.jacobian.data(), kkt.diagonal.data(), 0.0, 0.0));
  EXPECT_TRUE(system.InertiaIsCorrect());
}

TEST(KktSystem, QuasiDefiniteMatchesTheDenseSolveAndHasInertiaNM) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE(seed);
    const RandomKkt kkt = MakeRandomKkt(9, 4, 6.0, seed);
    // delta_c = 0 needs the primal-first order (AMD may pivot on a dual
    // zero first); with delta_c > 0 any order factorises.
    ExpectMatchesDense(kkt, 0.0, 0.0, KktOrdering::kPrimalFirst);
    ExpectMatchesDense(kkt, 0.0, 0.0, KktOrdering::kMatchedPairs);
    ExpectMatchesDense(kkt, 0.0, 1e-8, KktOrdering::kAmd);
    ExpectInertiaNM(kkt);
    ExpectInertiaNM(kkt, KktOrdering::kMatchedPairs);
  }
}

TEST(KktSystem, IndefiniteHessianGivesTheDenseInertia) {
  for (unsigned seed = 11; seed <= 15; ++seed) {
    SCOPED_TRACE(seed);
    const RandomKkt kkt = MakeRandomKkt(10, 3, -1.5, seed);
    for (KktOrdering ordering : {KktOrdering::kPrimalFirst,
                                 KktOrdering::kMatchedPairs,
                                 KktOrdering::kAmd}) {
      ExpectMatchesDense(kkt, 0.0, 1e-3, ordering);
      // A large delta_w makes the (1,1) block definite: inertia (n, m, 0).
      ExpectMatchesDense(kkt, 50.0, 1e-3, ordering);
    }
    KktSystem system;
    Analyze(kkt, KktOrdering::kAmd, &system);
    ASSERT_TRUE(system.Factorize(kkt.hessian.data(),
                                 kkt.jacobian.data(),
                                 kkt.diagonal.data(),
                                 50.0,
                                 1e-3));
    EXPECT_TRUE(system.InertiaIsCorrect());
  }
}

TEST(KktSystem, RankDeficientJacobianIsSingularWithoutDeltaC) {
  RandomKkt kkt = MakeRandomKkt(6, 2, 5.0, 7);
  // Row 1 := row 0 (same pattern and values).
  std::vector<int> rows, columns;
  std::vector<double> values;
  for (size_t e = 0; e < kkt.jacobian.size(); ++e) {
    if (kkt.jacobian_rows[e] != 0) continue;
    for (int copy = 0; copy < 2; ++copy) {
      rows.push_back(copy);
      columns.push_back(kkt.jacobian_columns[e]);
      values.push_back(kkt.jacobian[e]);
    }
  }
  kkt.jacobian_rows = rows;
  kkt.jacobian_columns = columns;
  kkt.jacobian = values;
  KktSystem system;
  Analyze(kkt, KktOrdering::kPrimalFirst, &system);
  const bool regular = system.Factorize(
      kkt.hessian.data(), kkt.jacobian.data(), kkt.diagonal.data(), 0.0, 0.0);
  EXPECT_TRUE(!regular || system.NearlySingular(1e-14) ||
              !system.InertiaIsCorrect());
  ExpectMatchesDense(kkt, 0.0, 1e-2, KktOrdering::kAmd);
}

// An inequality row's slack: a column in that row alone (coefficient -1)
// with only a diagonal Hessian entry (the barrier's Sigma). The primal-first
// order eliminates such a row and its slack before everything else; the
// solve and the inertia still match the dense reference, with delta_c = 0 and
// for an indefinite W.
RandomKkt WithSlackRows(RandomKkt kkt, int slack_rows) {
  const int first = kkt.n;
  for (int r = 0; r < slack_rows; ++r) {
    const int column = first + r;
    kkt.jacobian_rows.push_back(kkt.m - 1 - r);
    kkt.jacobian_columns.push_back(column);
    kkt.jacobian.push_back(-1.0);
    kkt.hessian_rows.push_back(column);
    kkt.hessian_columns.push_back(column);
    kkt.hessian.push_back(0.0);
    kkt.diagonal.push_back(r % 2 == 0 ? 1e3 : 1e-3);  // active and inactive
  }
  kkt.n += slack_rows;
  return kkt;
}

TEST(KktSystem, SlackRowsFirstMatchTheDenseSolveAndInertia) {
  for (unsigned seed = 31; seed <= 35; ++seed) {
    SCOPED_TRACE(seed);
    const RandomKkt definite = WithSlackRows(MakeRandomKkt(9, 5, 6.0, seed), 3);
    const RandomKkt indefinite =
        WithSlackRows(MakeRandomKkt(10, 4, -1.5, seed), 2);
    for (KktOrdering ordering :
         {KktOrdering::kPrimalFirst, KktOrdering::kMatchedPairs}) {
      ExpectMatchesDense(definite, 0.0, 0.0, ordering);
      ExpectInertiaNM(definite, ordering);
      ExpectMatchesDense(indefinite, 0.0, 1e-3, ordering);
      ExpectMatchesDense(indefinite, 50.0, 1e-3, ordering);
    }
  }
}

// Iterative refinement against K without its regularisation: the solution
// of the unregularised system from a factorisation with delta_w = delta_c =
// 1e-6.
TEST(KktSystem, RefinementRemovesTheRegularisation) {
  const RandomKkt kkt = MakeRandomKkt(9, 4, 6.0, 21);
  KktSystem system;
  Analyze(kkt, KktOrdering::kAmd, &system);
  ASSERT_TRUE(system.Factorize(kkt.hessian.data(),
                               kkt.jacobian.data(),
                               kkt.diagonal.data(),
                               1e-6,
                               1e-6));
  const Eigen::VectorXd rhs = Eigen::VectorXd::LinSpaced(kkt.n + kkt.m, -1, 2);
  const Eigen::VectorXd reference = Dense(kkt, 0.0, 0.0).fullPivLu().solve(rhs);
  Eigen::VectorXd plain, refined;
  system.Solve(rhs, &plain, 0);
  system.Solve(rhs, &refined, 10, 1e-6, 1e-6);
  EXPECT_GT((plain - reference).norm(), 1e-9 * reference.norm());
  EXPECT_LT((refined - reference).norm(), 1e-12 * reference.norm());
}

// A chain like a transcription's: states x_0 ... x_N (2 each) and inputs
// u_0 ... u_{N-1} (1 each), the rows x_{k+1} - x_k - h A x_k - h b u_k = 0
// (2 per interval), a positive diagonal W + D (small, 1e-3, on every second
// state: a coordinate that enters almost linearly; the inputs bounded, D =
// 0.5). Without regularisation a dual pivot taken before its columns would
// be exactly zero; the matched pairs take none, so the factorisation exists,
// matches the dense solve and has inertia (n, m, 0), with and without the
// bounded columns' hint.
TEST(KktSystem, MatchedPairsFactorChainsWithoutRegularisation) {
  const int intervals = 12;
  RandomKkt kkt;
  kkt.n = 2 * (intervals + 1) + intervals;
  kkt.m = 2 * intervals;
  const auto state = [](int k, int i) { return 2 * k + i; };
  const auto input = [&](int k) { return 2 * (intervals + 1) + k; };
  for (int j = 0; j < kkt.n; ++j) {
    kkt.hessian_rows.push_back(j);
    kkt.hessian_columns.push_back(j);
    kkt.hessian.push_back(j < 2 * (intervals + 1) && j % 2 == 1 ? 1e-3 : 1.0);
    kkt.diagonal.push_back(j >= 2 * (intervals + 1) ? 0.5 : 0.0);
  }
  const double h = 0.1;
  for (int k = 0; k < intervals; ++k) {
    for (int i = 0; i < 2; ++i) {
      const int row = 2 * k + i;
      const auto add = [&](int column, double value) {
        kkt.jacobian_rows.push_back(row);
        kkt.jacobian_columns.push_back(column);
        kkt.jacobian.push_back(value);
      };
      add(state(k + 1, i), 1.0);
      add(state(k, i), -1.0);
      add(state(k, 1 - i), -h * (i == 0 ? 1.0 : -2.0));
      if (i == 1) add(input(k), -h);
    }
  }
  ExpectMatchesDense(kkt, 0.0, 0.0, KktOrdering::kMatchedPairs);
  ExpectInertiaNM(kkt, KktOrdering::kMatchedPairs);
  std::vector<bool> bounded(kkt.n, false);
  for (int k = 0; k < intervals; ++k) bounded[input(k)] = true;
  KktSystem system;
  system.Analyze(kkt.n,
                 kkt.m,
                 kkt.hessian_rows,
                 kkt.hessian_columns,
                 kkt.jacobian_rows,
                 kkt.jacobian_columns,
                 KktOrdering::kMatchedPairs,
                 bounded);
  ASSERT_TRUE(system.Factorize(
      kkt.hessian.data(), kkt.jacobian.data(), kkt.diagonal.data(), 0.0, 0.0));
  EXPECT_TRUE(system.InertiaIsCorrect());
  const Eigen::VectorXd rhs = Eigen::VectorXd::LinSpaced(kkt.n + kkt.m, -1, 2);
  Eigen::VectorXd solution;
  system.Solve(rhs, &solution, 1);
  const Eigen::VectorXd reference = Dense(kkt, 0.0, 0.0).fullPivLu().solve(rhs);
  EXPECT_LT((solution - reference).norm(), 1e-10 * reference.norm());
}

}  // namespace
}  // namespace ceres_gait
