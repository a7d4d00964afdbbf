// SolveInteriorPoint (ceres_gait/solvers/interior_point.h) on small NLPs with
// known solutions, each a dense Nlp with analytic derivatives:
//   - Hock-Schittkowski 71: min x1 x4 (x1 + x2 + x3) + x3 s.t. x1 x2 x3 x4 >=
//     25, sum x_i^2 = 40, 1 <= x <= 5, from (1, 5, 5, 1): x* = (1, 4.7429994,
//     3.8211503, 1.3794082), f* = 17.0140173 (Hock & Schittkowski 1981);
//   - an equality-constrained convex quadratic min 1/2 x^T Q x + c^T x s.t.
//     A x = b: x* from the dense KKT system [Q A^T; A 0] [x; y] = [-c; b];
//   - active bounds: min (x1 - 2)^2 + (x2 + 1)^2 + x1 x2 / 10 over 0 <= x <=
//     1: x* = (1, 0) with z_upper,1 = -df/dx1 = 2 and z_lower,2 = df/dx2 =
//     2.1 at x*;
//   - a warm start from the solution with mu_init = 1e-9 converges in a few
//     iterations to the same point;
//   - a relaxed complementarity min (x1 - 1)^2 + (x2 - 1/2)^2 s.t. x >= 0,
//     x1 x2 <= epsilon, with epsilon following the barrier (Nlp::
//     BarrierChanged) down to its floor: x* -> (1, 0) (f* = 1/4, the better
//     of the two branches from a start on that side), and the barrier target
//     that ends a solve early.
#include "ceres_gait/solvers/interior_point.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <vector>

#include "Eigen/Dense"
#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

// A dense Nlp from callbacks: f, grad f, c, dense J (row-major), and the
// dense lower triangle of H(x, sigma, y) row by row.
class DenseNlp : public Nlp {
 public:
  int n = 0, m = 0;
  std::vector<double> x_lower, x_upper, row_lower, row_upper, start;
  std::function<double(const double*)> f;
  std::function<void(const double*, double*)> gradient;
  std::function<void(const double*, double*)> rows;
  std::function<void(const double*, double*)> jacobian;  // m x n
  std::function<void(const double*, double, const double*, double*)>
      hessian;  // n x n, full

  int num_variables() const override { return n; }
  int num_rows() const override { return m; }
  int num_jacobian_nonzeros() const override { return n * m; }
  int num_hessian_nonzeros() const override { return n * (n + 1) / 2; }
  void Bounds(double* xl, double* xu, double* rl, double* ru) const override {
    std::copy(x_lower.begin(), x_lower.end(), xl);
    std::copy(x_upper.begin(), x_upper.end(), xu);
    std::copy(row_lower.begin(), row_lower.end(), rl);
    std::copy(row_upper.begin(), row_upper.end(), ru);
  }
  void StartingPoint(double* x) const override {
    std::copy(start.begin(), start.end(), x);
  }
  bool Objective(const double* x, double* value) override {
    *value = f(x);
    return true;
  }
  bool Gradient(const double* x, double* g) override {
    gradient(x, g);
    return true;
  }
  bool Rows(const double* x, double* c) override {
    rows(x, c);
    return true;
  }
  void JacobianStructure(int* r, int* c) const override {
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < n; ++j) {
        r[i * n + j] = i;
        c[i * n + j] = j;
      }
    }
  }
  bool JacobianValues(const double* x, double* values) override {
    jacobian(x, values);
    return true;
  }
  void HessianStructure(int* r, int* c) const override {
    int e = 0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j <= i; ++j, ++e) {
        r[e] = i;
        c[e] = j;
      }
    }
  }
  bool HessianValues(const double* x,
                     double sigma,
                     const double* y,
                     double* values) override {
    std::vector<double> full(n * n);
    hessian(x, sigma, y, full.data());
    int e = 0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j <= i; ++j) values[e++] = full[i * n + j];
    }
    return true;
  }
};

DenseNlp HockSchittkowski71() {
  DenseNlp nlp;
  nlp.n = 4;
  nlp.m = 2;
  nlp.x_lower.assign(4, 1.0);
  nlp.x_upper.assign(4, 5.0);
  nlp.row_lower = {25.0, 40.0};
  nlp.row_upper = {kNlpInfinity, 40.0};
  nlp.start = {1.0, 5.0, 5.0, 1.0};
  nlp.f = [](const double* x) {
    return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
  };
  nlp.gradient = [](const double* x, double* g) {
    g[0] = x[3] * (2 * x[0] + x[1] + x[2]);
    g[1] = x[0] * x[3];
    g[2] = x[0] * x[3] + 1;
    g[3] = x[0] * (x[0] + x[1] + x[2]);
  };
  nlp.rows = [](const double* x, double* c) {
    c[0] = x[0] * x[1] * x[2] * x[3];
    c[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
  };
  nlp.jacobian = [](const double* x, double* j) {
    j[0] = x[1] * x[2] * x[3];
    j[1] = x[0] * x[2] * x[3];
    j[2] = x[0] * x[1] * x[3];
    j[3] = x[0] * x[1] * x[2];
    for (int i = 0; i < 4; ++i) j[4 + i] = 2 * x[i];
  };
  nlp.hessian = [](const double* x, double s, const double* y, double* h) {
    Eigen::Map<Eigen::Matrix4d> H(h);
    H.setZero();
    H(0, 0) = s * 2 * x[3];
    H(1, 0) = H(0, 1) = s * x[3];
    H(2, 0) = H(0, 2) = s * x[3];
    H(3, 0) = H(0, 3) = s * (2 * x[0] + x[1] + x[2]);
    H(3, 1) = H(1, 3) = s * x[0];
    H(3, 2) = H(2, 3) = s * x[0];
    H(1, 0) += y[0] * x[2] * x[3];
    H(0, 1) = H(1, 0);
    H(2, 0) += y[0] * x[1] * x[3];
    H(0, 2) = H(2, 0);
    H(3, 0) += y[0] * x[1] * x[2];
    H(0, 3) = H(3, 0);
    H(2, 1) += y[0] * x[0] * x[3];
    H(1, 2) = H(2, 1);
    H(3, 1) += y[0] * x[0] * x[2];
    H(1, 3) = H(3, 1);
    H(3, 2) += y[0] * x[0] * x[1];
    H(2, 3) = H(3, 2);
    for (int i = 0; i < 4; ++i) H(i, i) += 2 * y[1];
  };
  return nlp;
}

TEST(InteriorPoint, HockSchittkowski71) {
  DenseNlp nlp = HockSchittkowski71();
  PrimalDualPoint solution;
  InteriorPointSummary summary;
  InteriorPointOptions options;
  options.verbose = std::getenv("CERES_GAIT_VERBOSE") != nullptr;
  SolveInteriorPoint(options, &nlp, nullptr, &solution, &summary);
  ASSERT_EQ(summary.termination, InteriorPointTermination::kConverged)
      << summary.BriefReport();
  const double expected[] = {1.0, 4.7429994, 3.8211503, 1.3794082};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(solution.x[i], expected[i], 1e-6);
  EXPECT_NEAR(summary.objective, 17.0140173, 1e-6);
  EXPECT_LE(summary.constraint_violation, 1e-8);
  // IPOPT needs 8 iterations here; a second-order method should not need
  // many more.
  EXPECT_LE(summary.iterations, 20) << summary.BriefReport();
  // The active lower bound x1 = 1 carries z_lower > 0; the product row is
  // active with y < 0 (a lower row bound).
  EXPECT_GT(solution.z_lower[0], 0.1);
  EXPECT_LT(solution.y[0], 0.0);
}

TEST(InteriorPoint, WarmStartFromTheSolutionConvergesAtOnce) {
  DenseNlp nlp = HockSchittkowski71();
  PrimalDualPoint solution, again;
  InteriorPointSummary summary;
  SolveInteriorPoint(
      InteriorPointOptions(), &nlp, nullptr, &solution, &summary);
  ASSERT_TRUE(summary.IsSolutionUsable());
  InteriorPointOptions warm;
  warm.mu_init = 1e-9;
  warm.bound_push = warm.bound_frac = 1e-9;
  SolveInteriorPoint(warm, &nlp, &solution, &again, &summary);
  ASSERT_EQ(summary.termination, InteriorPointTermination::kConverged)
      << summary.BriefReport();
  EXPECT_LE(summary.iterations, 3);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(again.x[i], solution.x[i], 1e-7);
}

// min 1/2 x^T Q x + c^T x s.t. A x = b, no bounds: one Newton step from any
// start, x* from the dense KKT system.
TEST(InteriorPoint, EqualityConstrainedQuadraticMatchesTheClosedForm) {
  const int n = 5, m = 2;
  Eigen::MatrixXd q(n, n);
  q << 4, 1, 0, 0, 1,  //
      1, 3, 1, 0, 0,   //
      0, 1, 5, 1, 0,   //
      0, 0, 1, 2, 0,   //
      1, 0, 0, 0, 3;
  Eigen::VectorXd c(n);
  c << 1, -2, 0.5, 0, 3;
  Eigen::MatrixXd a(m, n);
  a << 1, 1, 1, 1, 1,  //
      1, -1, 2, 0, 0;
  Eigen::VectorXd b(m);
  b << 1, -0.5;
  DenseNlp nlp;
  nlp.n = n;
  nlp.m = m;
  nlp.x_lower.assign(n, -kNlpInfinity);
  nlp.x_upper.assign(n, kNlpInfinity);
  nlp.row_lower = {b[0], b[1]};
  nlp.row_upper = {b[0], b[1]};
  nlp.start.assign(n, 0.3);
  nlp.f = [&](const double* x) {
    const Eigen::Map<const Eigen::VectorXd> v(x, n);
    return 0.5 * v.dot(q * v) + c.dot(v);
  };
  nlp.gradient = [&](const double* x, double* g) {
    Eigen::Map<Eigen::VectorXd>(g, n) =
        q * Eigen::Map<const Eigen::VectorXd>(x, n) + c;
  };
  nlp.rows = [&](const double* x, double* r) {
    Eigen::Map<Eigen::VectorXd>(r, m) =
        a * Eigen::Map<const Eigen::VectorXd>(x, n);
  };
  nlp.jacobian = [&](const double*, double* j) {
    Eigen::Map<Eigen::Matrix<double, -1, -1, Eigen::RowMajor>>(j, m, n) = a;
  };
  nlp.hessian = [&](const double*, double s, const double*, double* h) {
    Eigen::Map<Eigen::MatrixXd>(h, n, n) = s * q;
  };
  PrimalDualPoint solution;
  InteriorPointSummary summary;
  SolveInteriorPoint(
      InteriorPointOptions(), &nlp, nullptr, &solution, &summary);
  ASSERT_EQ(summary.termination, InteriorPointTermination::kConverged)
      << summary.BriefReport();
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + m, n + m);
  kkt << q, a.transpose(), a, Eigen::MatrixXd::Zero(m, m);
  Eigen::VectorXd rhs(n + m);
  rhs << -c, b;
  const Eigen::VectorXd reference = kkt.fullPivLu().solve(rhs);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(solution.x[i], reference[i], 1e-9);
  for (int r = 0; r < m; ++r) {
    EXPECT_NEAR(solution.y[r], reference[n + r], 1e-8);
  }
  EXPECT_LE(summary.iterations, 3);
}

// min (x1 - 2)^2 + (x2 + 1)^2 + x1 x2 / 10 over [0, 1]^2: x* = (1, 0), both
// bounds active with multipliers from stationarity at x*:
// z_U,1 = -df/dx1 = -(2 (1 - 2) + 0) = 2, z_L,2 = df/dx2 = 2 + 0.1 = 2.1.
TEST(InteriorPoint, ActiveBoundsAndTheirMultipliers) {
  DenseNlp nlp;
  nlp.n = 2;
  nlp.m = 0;
  nlp.x_lower = {0.0, 0.0};
  nlp.x_upper = {1.0, 1.0};
  nlp.start = {0.5, 0.5};
  nlp.f = [](const double* x) {
    return (x[0] - 2) * (x[0] - 2) + (x[1] + 1) * (x[1] + 1) +
           0.1 * x[0] * x[1];
  };
  nlp.gradient = [](const double* x, double* g) {
    g[0] = 2 * (x[0] - 2) + 0.1 * x[1];
    g[1] = 2 * (x[1] + 1) + 0.1 * x[0];
  };
  nlp.rows = [](const double*, double*) {};
  nlp.jacobian = [](const double*, double*) {};
  nlp.hessian = [](const double*, double s, const double*, double* h) {
    h[0] = 2 * s;
    h[1] = h[2] = 0.1 * s;
    h[3] = 2 * s;
  };
  PrimalDualPoint solution;
  InteriorPointSummary summary;
  SolveInteriorPoint(
      InteriorPointOptions(), &nlp, nullptr, &solution, &summary);
  ASSERT_EQ(summary.termination, InteriorPointTermination::kConverged)
      << summary.BriefReport();
  EXPECT_NEAR(solution.x[0], 1.0, 1e-7);
  EXPECT_NEAR(solution.x[1], 0.0, 1e-7);
  EXPECT_NEAR(solution.z_upper[0], 2.0, 1e-6);
  EXPECT_NEAR(solution.z_lower[1], 2.1, 1e-6);
  EXPECT_NEAR(summary.objective, 1.0 + 1.0, 1e-7);
}

// min (x1 - 1)^2 + (x2 - 1/2)^2 s.t. x >= 0, x1 x2 <= epsilon(mu) =
// max(lowest, ratio mu): the row bound follows the barrier parameter.
class RelaxedComplementarity : public DenseNlp {
 public:
  double ratio = 10.0, lowest = 1e-8;
  std::vector<double> barriers;  // every mu BarrierChanged was called with

  RelaxedComplementarity() {
    n = 2;
    m = 1;
    x_lower = {0.0, 0.0};
    x_upper = {kNlpInfinity, kNlpInfinity};
    row_lower = {-kNlpInfinity};
    row_upper = {1.0};
    start = {1.0, 0.4};
    f = [](const double* x) {
      return (x[0] - 1) * (x[0] - 1) + (x[1] - 0.5) * (x[1] - 0.5);
    };
    gradient = [](const double* x, double* g) {
      g[0] = 2 * (x[0] - 1);
      g[1] = 2 * (x[1] - 0.5);
    };
    rows = [](const double* x, double* c) { c[0] = x[0] * x[1]; };
    jacobian = [](const double* x, double* j) {
      j[0] = x[1];
      j[1] = x[0];
    };
    hessian = [](const double*, double s, const double* y, double* h) {
      h[0] = h[3] = 2 * s;
      h[1] = h[2] = y[0];
    };
  }
  bool BarrierChanged(double mu) override {
    barriers.push_back(mu);
    const double bound = std::max(lowest, ratio * mu);
    if (bound == row_upper[0]) return false;
    row_upper[0] = bound;
    return true;
  }
};

TEST(InteriorPoint, RowBoundsFollowTheBarrierToTheirFloor) {
  RelaxedComplementarity nlp;
  InteriorPointOptions options;
  PrimalDualPoint solution;
  InteriorPointSummary summary;
  SolveInteriorPoint(options, &nlp, nullptr, &solution, &summary);
  ASSERT_EQ(summary.termination, InteriorPointTermination::kConverged)
      << summary.BriefReport();
  // Called at the start and at every decrease of mu, which only falls.
  ASSERT_GE(nlp.barriers.size(), 3u);
  EXPECT_DOUBLE_EQ(nlp.barriers.front(), options.mu_init);
  for (size_t i = 1; i < nlp.barriers.size(); ++i) {
    EXPECT_LT(nlp.barriers[i], nlp.barriers[i - 1]);
  }
  // The bound reached its floor (the row within the solver's relaxation of
  // bounds and its violation tolerance); the solution is on the x2 = 0
  // branch.
  EXPECT_DOUBLE_EQ(nlp.row_upper[0], nlp.lowest);
  EXPECT_LE(solution.x[0] * solution.x[1],
            nlp.lowest + options.bound_relax_factor +
                options.constraint_violation_tolerance);
  EXPECT_NEAR(solution.x[0], 1.0, 1e-6);
  EXPECT_NEAR(solution.x[1], 0.0, 1e-6);
  EXPECT_NEAR(summary.objective, 0.25, 1e-6);
}

TEST(InteriorPoint, BarrierTargetEndsTheSolveEarly) {
  RelaxedComplementarity nlp;
  nlp.ratio = 0.0;  // epsilon = lowest throughout
  InteriorPointOptions options;
  options.barrier_target = 1e-3;
  PrimalDualPoint solution;
  InteriorPointSummary summary;
  SolveInteriorPoint(options, &nlp, nullptr, &solution, &summary);
  ASSERT_EQ(summary.termination,
            InteriorPointTermination::kBarrierTargetReached)
      << summary.BriefReport();
  EXPECT_FALSE(summary.IsSolutionUsable());
  EXPECT_LE(summary.mu, 1e-3);
  EXPECT_GT(summary.mu, options.tolerance);
  // Near the central path at that mu: within sqrt(mu) of the solution.
  EXPECT_NEAR(solution.x[0], 1.0, std::sqrt(1e-3));

  options.barrier_target = -1.0;
  SolveInteriorPoint(options, &nlp, nullptr, &solution, &summary);
  EXPECT_EQ(summary.termination, InteriorPointTermination::kInvalidInput);
  EXPECT_NE(summary.message.find("barrier_target"), std::string::npos);
}

TEST(InteriorPoint, InvalidOptionsAreReported) {
  DenseNlp nlp = HockSchittkowski71();
  InteriorPointOptions options;
  options.kappa_mu = 2.0;
  PrimalDualPoint solution;
  InteriorPointSummary summary;
  SolveInteriorPoint(options, &nlp, nullptr, &solution, &summary);
  EXPECT_EQ(summary.termination, InteriorPointTermination::kInvalidInput);
  EXPECT_NE(summary.message.find("kappa_mu"), std::string::npos);
}

}  // namespace
}  // namespace ceres_gait
