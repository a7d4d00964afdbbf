// WeightedResidualHessian: the interface of a cost function that computes
// the Hessian of a weighted sum of its residuals itself, faster than an
// optimiser could by differencing the whole block's Jacobian, because it
// knows which of its parts depend on which parameters.
//
// The interior point's NLP (ceres_gait/transcription/gait_nlp.h) needs, per
// constraint block, H = d^2 (w^T r(x)) / dx^2 with w the block's
// multipliers. A cost function that also derives from this interface (the
// dynamics defects, ceres_gait/residuals/dynamics_cost_function.h) is asked
// for H instead; any other block's H comes from differences of its gradient.
#ifndef CERES_GAIT_RESIDUALS_WEIGHTED_RESIDUAL_HESSIAN_H_
#define CERES_GAIT_RESIDUALS_WEIGHTED_RESIDUAL_HESSIAN_H_

#include <algorithm>
#include <cmath>

namespace ceres_gait {

// How the Hessian's differences step: by step * max(1, |x_j|), forward
// ((g(x + d e_j) - g(x)) / d) or central ((g(x + d e_j) - g(x - d e_j)) /
// 2d). The NLP passes its own rule (GaitNlpOptions::hessian_differences
// and hessian_step), so both paths difference alike.
struct HessianDifferences {
  bool forward = true;
  double step = 1.5e-8;

  double StepAt(double x) const { return step * std::max(1.0, std::abs(x)); }
};

class WeightedResidualHessian {
 public:
  virtual ~WeightedResidualHessian() = default;

  // H = d^2 (sum_r weights[r] r_r) / dx^2 over the concatenated parameter
  // blocks x (every block, in the cost function's order), as a dense
  // row-major symmetric matrix of (sum of block sizes)^2 entries.
  // differenced[i] (one per entry of x) marks the coordinates whose columns
  // need differences: the residuals must be jointly affine in the others,
  // so that H is zero between two of them (all true: no such knowledge).
  // Returns false where the residual cannot be evaluated.
  virtual bool EvaluateWeightedHessian(double const* const* parameters,
                                       const double* weights,
                                       const bool* differenced,
                                       const HessianDifferences& differences,
                                       double* hessian) const = 0;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_WEIGHTED_RESIDUAL_HESSIAN_H_
