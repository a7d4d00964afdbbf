// The Newton minimiser (ceres_gait/solvers/newton_minimizer.h) on a chain
// problem with large residuals at its minimum, a parameter shared by every
// residual (a dense column of the Hessian, as a phase duration is) and a block
// with a SubsetManifold:
//   - its coloured, differenced Hessian against the test's own: central
//     differences of Problem::Evaluate's exact gradient, one column at a time;
//   - the minimum it reaches against ceres::Solve's from the same start, and
//     its convergence against Gauss-Newton's on a problem whose residuals do
//     not vanish at the minimum.
#include "ceres_gait/solvers/newton_minimizer.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "Eigen/Dense"
#include "ceres/autodiff_cost_function.h"
#include "ceres/manifold.h"
#include "ceres/solver.h"
#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

// r_i = [x_i[0]^2 - x_{i+1}[1] + p sin(x_i[1]) - 3;
//        x_i[0] x_{i+1}[0] + p^2 - 2 + 0.1 i]:
// no point makes them all vanish, so the Hessian's second-order part is not
// small at the minimum.
struct ChainResidual {
  explicit ChainResidual(int i) : offset(0.1 * i) {}
  template <typename T>
  bool operator()(const T* x, const T* next, const T* p, T* r) const {
    r[0] = x[0] * x[0] - next[1] + p[0] * sin(x[1]) - 3.0;
    r[1] = x[0] * next[0] + p[0] * p[0] - 2.0 + offset;
    return true;
  }
  double offset;
};

// A regulariser that keeps the minimum isolated: x - (1, 0.5) per block.
struct Anchor {
  template <typename T>
  bool operator()(const T* x, T* r) const {
    r[0] = 1.0 * (x[0] - 1.0);
    r[1] = 1.0 * (x[1] - 0.5);
    return true;
  }
};

constexpr int kBlocks = 40;  // 81 variables: the shared p is a dense column

struct Chain {
  std::vector<Eigen::Vector2d> x;
  double p = 0.7;
  std::unique_ptr<ceres::Problem> problem;

  Chain() : x(kBlocks) {
    for (int i = 0; i < kBlocks; ++i) {
      x[i] = Eigen::Vector2d(1.0 + 0.05 * i, 0.3 - 0.01 * i);
    }
    problem = std::make_unique<ceres::Problem>();
    for (int i = 0; i < kBlocks; ++i) {
      problem->AddParameterBlock(x[i].data(), 2);
    }
    problem->AddParameterBlock(&p, 1);
    // Block 0 holds its second coordinate (a gauge, as pin_translation is).
    problem->SetManifold(x[0].data(), new ceres::SubsetManifold(2, {1}));
    for (int i = 0; i + 1 < kBlocks; ++i) {
      problem->AddResidualBlock(
          new ceres::AutoDiffCostFunction<ChainResidual, 2, 2, 2, 1>(
              new ChainResidual(i)),
          nullptr,
          x[i].data(),
          x[i + 1].data(),
          &p);
    }
    for (int i = 0; i < kBlocks; ++i) {
      problem->AddResidualBlock(
          new ceres::AutoDiffCostFunction<Anchor, 2, 2>(new Anchor),
          nullptr,
          x[i].data());
    }
  }
};

// The test's own Hessian: central differences of the exact gradient, one
// tangent column at a time (the manifold's held coordinate is not a column).
Eigen::MatrixXd HessianByColumns(Chain* chain) {
  ceres::Problem::EvaluateOptions evaluate;
  std::vector<double> gradient;
  chain->problem->Evaluate(evaluate, nullptr, nullptr, &gradient, nullptr);
  const int n = static_cast<int>(gradient.size());
  // Tangent column -> the coordinate it moves.
  std::vector<double*> coordinate;
  coordinate.push_back(&chain->x[0][0]);  // x[0][1] is held
  for (int i = 1; i < kBlocks; ++i) {
    coordinate.push_back(&chain->x[i][0]);
    coordinate.push_back(&chain->x[i][1]);
  }
  coordinate.push_back(&chain->p);
  EXPECT_EQ(static_cast<int>(coordinate.size()), n);
  Eigen::MatrixXd hessian(n, n);
  const double h = 1e-5;
  for (int j = 0; j < n; ++j) {
    const double saved = *coordinate[j];
    std::vector<double> plus, minus;
    *coordinate[j] = saved + h;
    chain->problem->Evaluate(evaluate, nullptr, nullptr, &plus, nullptr);
    *coordinate[j] = saved - h;
    chain->problem->Evaluate(evaluate, nullptr, nullptr, &minus, nullptr);
    *coordinate[j] = saved;
    for (int i = 0; i < n; ++i) hessian(i, j) = (plus[i] - minus[i]) / (2 * h);
  }
  return 0.5 * (hessian + hessian.transpose());
}

TEST(NewtonMinimizerTest, ColouredHessianEqualsTheColumnByColumnOne) {
  Chain chain;
  Eigen::SparseMatrix<double> coloured;
  int colours = 0;
  ASSERT_TRUE(EvaluateNewtonHessian(
      chain.problem.get(), NewtonOptions(), &coloured, &colours));
  const Eigen::MatrixXd reference = HessianByColumns(&chain);
  ASSERT_EQ(coloured.rows(), reference.rows());
  const Eigen::MatrixXd difference = Eigen::MatrixXd(coloured) - reference;
  const double scale = reference.cwiseAbs().maxCoeff();
  EXPECT_LT(difference.cwiseAbs().maxCoeff(), 1e-6 * scale)
      << "largest entry " << scale;
  // Block columns interact through a residual only with their neighbours,
  // so a handful of groups covers the 79 chain columns; the shared p is a
  // group of its own.
  EXPECT_LT(colours, 20);
  std::printf("%d columns in %d groups; largest entry %.3g, error %.2e\n",
              static_cast<int>(reference.rows()),
              colours,
              scale,
              difference.cwiseAbs().maxCoeff());
}

TEST(NewtonMinimizerTest, ReachesTheMinimumFasterThanGaussNewton) {
  // Gauss-Newton (Ceres's Levenberg-Marquardt) run to its tolerances.
  Chain reference_chain;
  ceres::Solver::Options solver;
  solver.max_num_iterations = 2000;
  solver.function_tolerance = 1e-16;
  solver.gradient_tolerance = 1e-14;
  solver.parameter_tolerance = 1e-16;
  ceres::Solver::Summary gauss_newton;
  ceres::Solve(solver, reference_chain.problem.get(), &gauss_newton);

  Chain chain;
  NewtonOptions options;
  options.max_iterations = 30;
  options.gradient_tolerance = 1e-10;
  NewtonSummary summary;
  ASSERT_TRUE(MinimizeWithNewtonSteps(chain.problem.get(), options, &summary))
      << summary.message;
  EXPECT_LE(summary.gradient_max_norm, 1e-9) << summary.message;
  EXPECT_NEAR(summary.final_cost,
              gauss_newton.final_cost,
              1e-9 * gauss_newton.final_cost);
  EXPECT_NEAR(chain.p, reference_chain.p, 1e-6);
  EXPECT_EQ(chain.x[0][1], 0.3);  // held by the manifold
  // The residuals do not vanish at the minimum, so Gauss-Newton converges
  // linearly; Newton steps quadratically.
  EXPECT_LT(summary.iterations,
            static_cast<int>(gauss_newton.iterations.size()) / 2);
  std::printf(
      "Newton: cost %.12f in %d steps (%d Jacobian evaluations, gradient "
      "%.1e); Gauss-Newton: %.12f in %zu iterations\n",
      summary.final_cost,
      summary.iterations,
      summary.jacobian_evaluations,
      summary.gradient_max_norm,
      gauss_newton.final_cost,
      gauss_newton.iterations.size());
}

}  // namespace
}  // namespace ceres_gait
