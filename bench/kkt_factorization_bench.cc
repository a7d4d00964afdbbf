// ceres_gait_kkt_factorization_bench: how long one factorisation of the
// interior point's KKT matrix takes with the library's supernodal LDL^T
// (SupernodalLdlt, what KktSystem uses) against Eigen::SimplicialLDLT (the
// scalar factorisation it replaced), on the same matrix in the same
// elimination order.
//
// The matrix is that of a built-in problem's NLP at its starting point:
//   K = [[W + D + delta_w I, J^T], [J, -delta_c I]]
// over the primal v = (x, s), a slack s_r (-1 in its row) for every row
// with l_r < u_r as the interior point has, W the exact Hessian of the
// Lagrangian at multipliers y_r = sin(r) (sigma 1), D = 1 on every bounded
// variable and slack, delta_w = --delta_w, delta_c = 1e-8.
//
// Rows: per ordering, the size, the nonzeros of K and L, the panels, and the
// median over --repetitions of the milliseconds per factorisation of each
// method, their ratio, the largest relative difference of the pivots and
// the number of negative pivots (equal for both when they agree).
//
// Run (Release build, idle machine):
//   build/bench/ceres_gait_kkt_factorization_bench [--problem=biped]
//       [--knots=40] [--scheme=backward_euler] [--repetitions=21]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "Eigen/SparseCholesky"
#include "ceres_gait/solvers/kkt_system.h"
#include "ceres_gait/transcription/builtin_problems.h"
#include "ceres_gait/transcription/gait_nlp.h"
#include "ceres_gait/transcription/gait_problem.h"
#include "ceres_gait/transcription/scheme.h"
#include "gflags/gflags.h"

DEFINE_string(problem,
              "biped",
              "Built-in problem whose NLP gives the KKT matrix.");
DEFINE_int32(knots, 0, "Knots N (0: the problem's).");
DEFINE_string(scheme,
              "",
              "backward_euler or partial_trapezoid (default: the problem's).");
DEFINE_int32(repetitions,
             21,
             "Factorisations timed per method (the median is shown), >= 1.");
DEFINE_double(delta_w, 1e-4, "Primal regularisation delta_w of the matrix.");

namespace ceres_gait {
namespace {

using Clock = std::chrono::steady_clock;

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

// The primal-dual pattern and values of the header's K.
struct KktInput {
  int num_primal = 0, num_dual = 0;
  std::vector<int> hessian_rows, hessian_columns, jacobian_rows,
      jacobian_columns;
  std::vector<double> hessian, jacobian, diagonal;
};

bool BuildKktInput(KktInput* kkt, std::string* scheme, std::string* error) {
  ProblemSpec spec;
  if (!LoadProblem(FLAGS_problem, &spec, error)) return false;
  if (FLAGS_knots > 0) SetKnots(FLAGS_knots, &spec);
  if (!FLAGS_scheme.empty() && !SchemeFromString(FLAGS_scheme, &spec.scheme)) {
    *error = "--scheme: unknown scheme '" + FLAGS_scheme + "'";
    return false;
  }
  *scheme = ToString(spec.scheme);
  std::unique_ptr<GaitProblem> problem;
  if (!BuildGaitProblem(spec, nullptr, &problem, error)) return false;
  problem->SetRelaxation(1e-3);
  problem->SetSmoothing(1e-2);
  GaitNlp nlp(GaitNlpOptions(), problem.get());
  if (!nlp.Build(error)) return false;
  const int n = nlp.num_variables(), m = nlp.num_rows();
  std::vector<double> x(n), lower(n), upper(n), row_lower(m), row_upper(m);
  nlp.StartingPoint(x.data());
  nlp.Bounds(lower.data(), upper.data(), row_lower.data(), row_upper.data());
  std::vector<double> y(m);
  for (int r = 0; r < m; ++r) y[r] = std::sin(static_cast<double>(r));
  kkt->hessian_rows.resize(nlp.num_hessian_nonzeros());
  kkt->hessian_columns.resize(nlp.num_hessian_nonzeros());
  kkt->hessian.resize(nlp.num_hessian_nonzeros());
  nlp.HessianStructure(kkt->hessian_rows.data(), kkt->hessian_columns.data());
  kkt->jacobian_rows.resize(nlp.num_jacobian_nonzeros());
  kkt->jacobian_columns.resize(nlp.num_jacobian_nonzeros());
  kkt->jacobian.resize(nlp.num_jacobian_nonzeros());
  nlp.JacobianStructure(kkt->jacobian_rows.data(),
                        kkt->jacobian_columns.data());
  if (!nlp.HessianValues(x.data(), 1.0, y.data(), kkt->hessian.data()) ||
      !nlp.JacobianValues(x.data(), kkt->jacobian.data())) {
    *error = "the NLP cannot be evaluated at its starting point";
    return false;
  }
  for (int j = 0; j < n; ++j) {
    const bool bounded =
        lower[j] > -kNlpInfiniteBound || upper[j] < kNlpInfiniteBound;
    kkt->diagonal.push_back(bounded ? 1.0 : 0.0);
  }
  int primal = n;
  for (int r = 0; r < m; ++r) {
    if (row_lower[r] == row_upper[r]) continue;
    kkt->jacobian_rows.push_back(r);
    kkt->jacobian_columns.push_back(primal++);
    kkt->jacobian.push_back(-1.0);
    kkt->diagonal.push_back(1.0);
  }
  kkt->num_primal = primal;
  kkt->num_dual = m;
  return true;
}

void TimeOrdering(const KktInput& kkt, KktOrdering ordering, const char* name) {
  KktSystem system;
  system.Analyze(kkt.num_primal,
                 kkt.num_dual,
                 kkt.hessian_rows,
                 kkt.hessian_columns,
                 kkt.jacobian_rows,
                 kkt.jacobian_columns,
                 ordering);
  std::vector<double> supernodal, simplicial;
  bool ok = true;
  for (int r = 0; r < FLAGS_repetitions; ++r) {
    const Clock::time_point start = Clock::now();
    ok = system.Factorize(kkt.hessian.data(),
                          kkt.jacobian.data(),
                          kkt.diagonal.data(),
                          FLAGS_delta_w,
                          1e-8) &&
         ok;
    supernodal.push_back(
        std::chrono::duration<double, std::milli>(Clock::now() - start)
            .count());
  }
  const auto& matrix = system.permuted_matrix();
  Eigen::SimplicialLDLT<std::decay_t<decltype(matrix)>,
                        Eigen::Lower,
                        Eigen::NaturalOrdering<int>>
      reference;
  reference.analyzePattern(matrix);
  for (int r = 0; r < FLAGS_repetitions; ++r) {
    const Clock::time_point start = Clock::now();
    reference.factorize(matrix);
    simplicial.push_back(
        std::chrono::duration<double, std::milli>(Clock::now() - start)
            .count());
  }
  // The pivots: re-factorise once and compare in the eliminated order.
  SupernodalLdlt check;
  check.Analyze(matrix);
  ok = check.Factorize(matrix) && ok && reference.info() == Eigen::Success;
  double difference = 0.0;
  int negative = 0, reference_negative = 0;
  for (int k = 0; ok && k < matrix.cols(); ++k) {
    const double d = reference.vectorD()[k];
    difference =
        std::max(difference, std::abs(check.pivots()[k] - d) / std::abs(d));
    negative += check.pivots()[k] < 0.0;
    reference_negative += d < 0.0;
  }
  const double a = Median(supernodal), b = Median(simplicial);
  std::printf("%-14s %6d %8d %8d %6d %12.3f %12.3f %7.2f %10.1e %5d/%-5d %s\n",
              name,
              static_cast<int>(matrix.cols()),
              static_cast<int>(matrix.nonZeros()),
              check.factor_nonzeros(),
              check.num_supernodes(),
              a,
              b,
              b / a,
              difference,
              negative,
              reference_negative,
              ok ? "" : "(a factorisation failed)");
}

}  // namespace
}  // namespace ceres_gait

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  if (FLAGS_repetitions < 1) {
    std::fprintf(stderr, "--repetitions must be >= 1\n");
    return 1;
  }
  ceres_gait::KktInput kkt;
  std::string scheme, error;
  if (!ceres_gait::BuildKktInput(&kkt, &scheme, &error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  std::printf(
      "%s (%s): the KKT matrix at the starting point, median of %d "
      "factorisations [ms]\n\n",
      FLAGS_problem.c_str(),
      scheme.c_str(),
      FLAGS_repetitions);
  std::printf("%-14s %6s %8s %8s %6s %12s %12s %7s %10s %11s\n",
              "ordering",
              "size",
              "nnz(K)",
              "nnz(L)",
              "panels",
              "supernodal",
              "simplicial",
              "ratio",
              "max|dd|/|d|",
              "negative");
  ceres_gait::TimeOrdering(
      kkt, ceres_gait::KktOrdering::kPrimalFirst, "primal_first");
  ceres_gait::TimeOrdering(
      kkt, ceres_gait::KktOrdering::kMatchedPairs, "matched_pairs");
  ceres_gait::TimeOrdering(kkt, ceres_gait::KktOrdering::kAmd, "amd");
  return 0;
}
