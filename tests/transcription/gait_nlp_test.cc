// GaitNlp (ceres_gait/transcription/gait_nlp.h): the Hessian of the
// Lagrangian sigma f + y^T c against central differences of the gradient of
// the Lagrangian, grad f and J^T y from the NLP's own Gradient and
// JacobianValues, on the hopper (hopper_hop, both schemes, N = 12) and the
// biped (both schemes, N = 6), with the dynamics blocks' own Hessian and
// with every block differenced (GaitNlpOptions::own_block_hessians), at a
// point off the initial guess and with multipliers y_r = sin(r): every
// column j, (grad L(x + t e_j) - grad L(x - t e_j)) / 2t with t = 1e-6 (1 +
// |x_j|), must equal H e_j (assembled from the lower-triangle triplets, both
// triangles) to 1e-5 times the largest entry; and the structure is a lower
// triangle (row >= column).
#include "ceres_gait/transcription/gait_nlp.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "Eigen/Dense"
#include "ceres_gait/transcription/builtin_problems.h"
#include "ceres_gait/transcription/gait_problem.h"
#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

// grad f + J^T y at x.
std::vector<double> LagrangianGradient(GaitNlp* nlp,
                                       const std::vector<double>& x,
                                       double sigma,
                                       const std::vector<double>& y) {
  const int n = nlp->num_variables();
  std::vector<double> gradient(n);
  EXPECT_TRUE(nlp->Gradient(x.data(), gradient.data()));
  for (double& g : gradient) g *= sigma;
  const int nj = nlp->num_jacobian_nonzeros();
  std::vector<int> rows(nj), columns(nj);
  std::vector<double> values(nj);
  nlp->JacobianStructure(rows.data(), columns.data());
  EXPECT_TRUE(nlp->JacobianValues(x.data(), values.data()));
  for (int e = 0; e < nj; ++e) gradient[columns[e]] += values[e] * y[rows[e]];
  return gradient;
}

void ExpectHessianMatchesDifferences(const std::string& problem_name,
                                     int knots,
                                     Scheme scheme,
                                     bool own_block_hessians) {
  ProblemSpec spec;
  std::string error;
  ASSERT_TRUE(LoadProblem(problem_name, &spec, &error)) << error;
  spec.scheme = scheme;
  SetKnots(knots, &spec);
  std::unique_ptr<GaitProblem> problem;
  ASSERT_TRUE(BuildGaitProblem(spec, nullptr, &problem, &error)) << error;
  problem->SetRelaxation(1e-3);
  problem->SetSmoothing(1e-2);
  GaitNlpOptions options;
  options.own_block_hessians = own_block_hessians;
  GaitNlp nlp(options, problem.get());
  ASSERT_TRUE(nlp.Build(&error)) << error;
  const int n = nlp.num_variables(), m = nlp.num_rows();
  std::vector<double> x(n), lower(n), upper(n), row_lower(m), row_upper(m);
  nlp.StartingPoint(x.data());
  nlp.Bounds(lower.data(), upper.data(), row_lower.data(), row_upper.data());
  for (int j = 0; j < n; ++j) {
    if (lower[j] != upper[j]) x[j] += 0.05 * std::sin(1.0 + 3.0 * j);
  }
  std::vector<double> y(m);
  for (int r = 0; r < m; ++r) y[r] = std::sin(static_cast<double>(r));
  const double sigma = 0.7;

  const int nh = nlp.num_hessian_nonzeros();
  std::vector<int> rows(nh), columns(nh);
  std::vector<double> values(nh);
  nlp.HessianStructure(rows.data(), columns.data());
  ASSERT_TRUE(nlp.HessianValues(x.data(), sigma, y.data(), values.data()));
  Eigen::MatrixXd hessian = Eigen::MatrixXd::Zero(n, n);
  for (int e = 0; e < nh; ++e) {
    ASSERT_GE(rows[e], columns[e]);
    hessian(rows[e], columns[e]) += values[e];
    if (rows[e] != columns[e]) hessian(columns[e], rows[e]) += values[e];
  }
  Eigen::MatrixXd differences = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) {
    if (lower[j] == upper[j]) continue;  // fixed: not in the Hessian
    const double t = 1e-6 * (1.0 + std::abs(x[j]));
    std::vector<double> plus = x, minus = x;
    plus[j] += t;
    minus[j] -= t;
    const std::vector<double> g_plus = LagrangianGradient(&nlp, plus, sigma, y);
    const std::vector<double> g_minus =
        LagrangianGradient(&nlp, minus, sigma, y);
    for (int i = 0; i < n; ++i) {
      if (lower[i] == upper[i]) continue;
      differences(i, j) = (g_plus[i] - g_minus[i]) / (2.0 * t);
    }
  }
  const double scale = std::max(1.0, differences.cwiseAbs().maxCoeff());
  EXPECT_LT((hessian - differences).cwiseAbs().maxCoeff(), 1e-5 * scale)
      << "largest entry " << scale;
  EXPECT_GT(hessian.cwiseAbs().maxCoeff(), 1e-3);  // not trivially zero
}

TEST(GaitNlp, HessianMatchesDifferencesOfTheLagrangianGradientBackwardEuler) {
  ExpectHessianMatchesDifferences(
      "hopper_hop", 12, Scheme::kBackwardEuler, true);
  ExpectHessianMatchesDifferences(
      "hopper_hop", 12, Scheme::kBackwardEuler, false);
}

TEST(GaitNlp, HessianMatchesDifferencesOfTheLagrangianGradientTrapezoid) {
  ExpectHessianMatchesDifferences(
      "hopper_hop", 12, Scheme::kPartialTrapezoid, true);
  ExpectHessianMatchesDifferences(
      "hopper_hop", 12, Scheme::kPartialTrapezoid, false);
}

TEST(GaitNlp, BipedHessianMatchesDifferencesOfTheLagrangianGradient) {
  for (Scheme scheme : {Scheme::kBackwardEuler, Scheme::kPartialTrapezoid}) {
    ExpectHessianMatchesDifferences("biped", 6, scheme, true);
    ExpectHessianMatchesDifferences("biped", 6, scheme, false);
  }
}

}  // namespace
}  // namespace ceres_gait
