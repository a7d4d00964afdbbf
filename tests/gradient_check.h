// Gradient checks for the residual tests: ceres::GradientChecker::Probe with
// a tolerance for structural zeros that come out as round-off.
#ifndef CERES_GAIT_TESTS_GRADIENT_CHECK_H_
#define CERES_GAIT_TESTS_GRADIENT_CHECK_H_

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "ceres/cost_function.h"
#include "ceres/gradient_checker.h"
#include "ceres/manifold.h"
#include "ceres/numeric_diff_options.h"
#include "gtest/gtest.h"

namespace ceres_gait {

constexpr double kPrecision = 1e-6;

using Blocks = std::vector<std::vector<double>>;

inline ceres::NumericDiffOptions RiddersOptions(double initial_step) {
  ceres::NumericDiffOptions options;
  options.ridders_relative_initial_step_size = initial_step;
  return options;
}

// Probes `cost` at `blocks` and reports the checker's log on failure.
//
// GradientChecker compares entries by relative error whenever neither is
// exactly zero, so a structural zero that the Cholesky solve in
// ForwardDynamics returns as round-off (e.g. d y'' / d lambda = 2e-16, with
// a numerical estimate of 1e-13) counts as a relative error of ~1. No step
// choice fixes that, so when Probe fails the entries are re-examined from
// its results: an entry passes when its relative error is below kPrecision
// or its absolute error is below kRoundOff, which is many orders below
// every genuine derivative here (>= 1e-2). Everything else (evaluation
// failures, residual mismatches) still fails.
constexpr double kRoundOff = 1e-10;

// `round_off` replaces kRoundOff where residuals are large (their finite
// differences carry noise of about 1e-16 |r| / step).
inline ::testing::AssertionResult JacobiansCorrect(
    const ceres::CostFunction& cost,
    Blocks blocks,
    const ceres::NumericDiffOptions& options,
    double round_off = kRoundOff) {
  if (blocks.size() != cost.parameter_block_sizes().size()) {
    return ::testing::AssertionFailure() << "wrong number of blocks";
  }
  std::vector<double*> parameter_ptrs;
  for (size_t i = 0; i < blocks.size(); ++i) {
    if (static_cast<int>(blocks[i].size()) != cost.parameter_block_sizes()[i]) {
      return ::testing::AssertionFailure() << "wrong size of block " << i;
    }
    parameter_ptrs.push_back(blocks[i].data());
  }
  std::vector<const ceres::Manifold*>* manifolds = nullptr;  // typed null
  ceres::GradientChecker checker(&cost, manifolds, options);
  ceres::GradientChecker::ProbeResults results;
  if (checker.Probe(parameter_ptrs.data(), kPrecision, &results)) {
    return ::testing::AssertionSuccess();
  }
  if (!results.return_value ||
      results.local_jacobians.size() != blocks.size() ||
      results.local_numeric_jacobians.size() != blocks.size()) {
    return ::testing::AssertionFailure() << results.error_log;
  }
  int num_bad = 0;
  for (size_t k = 0; k < blocks.size(); ++k) {
    const ceres::Matrix& analytic = results.local_jacobians[k];
    const ceres::Matrix& numeric = results.local_numeric_jacobians[k];
    for (int i = 0; i < analytic.rows(); ++i) {
      for (int j = 0; j < analytic.cols(); ++j) {
        const double absolute = std::abs(analytic(i, j) - numeric(i, j));
        const double magnitude =
            std::max(std::abs(analytic(i, j)), std::abs(numeric(i, j)));
        if (absolute > round_off && absolute > kPrecision * magnitude) {
          ++num_bad;
        }
      }
    }
  }
  if (num_bad > 0) {
    return ::testing::AssertionFailure() << num_bad << " bad entries\n"
                                         << results.error_log;
  }
  return ::testing::AssertionSuccess();
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_TESTS_GRADIENT_CHECK_H_
