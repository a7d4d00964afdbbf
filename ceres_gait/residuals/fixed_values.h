// Boundary condition fixing selected entries of one state block:
//
//   r_j = x[index_j] - value_j,   j = 0 .. m-1,
//
// e.g. the fixed initial state y(t0) = 1.3, l(t0) = 1 on the q_1 block, or
// y'(t0) = 0 on the q'_1 block. Units are those of the block (length or
// velocity).
//
// Parameter blocks: x [kSize]. Residuals: m = number of fixed entries.
#ifndef CERES_GAIT_RESIDUALS_FIXED_VALUES_H_
#define CERES_GAIT_RESIDUALS_FIXED_VALUES_H_

#include <utility>
#include <vector>

#include "ceres/autodiff_cost_function.h"
#include "glog/logging.h"

namespace ceres_gait {

template <int kSize>
class FixedValues {
 public:
  // Pairs (index into the block, target value).
  explicit FixedValues(std::vector<std::pair<int, double>> targets)
      : targets_(std::move(targets)) {
    for (const auto& target : targets_) {
      CHECK(target.first >= 0 && target.first < kSize);
    }
  }

  template <typename T>
  bool operator()(const T* x, T* residual) const {
    for (size_t j = 0; j < targets_.size(); ++j) {
      residual[j] = x[targets_[j].first] - T(targets_[j].second);
    }
    return true;
  }

  static ceres::CostFunction* Create(
      std::vector<std::pair<int, double>> targets) {
    CHECK(!targets.empty());
    const int num_residuals = static_cast<int>(targets.size());
    return new ceres::AutoDiffCostFunction<FixedValues, ceres::DYNAMIC, kSize>(
        new FixedValues(std::move(targets)), num_residuals);
  }

 private:
  std::vector<std::pair<int, double>> targets_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_FIXED_VALUES_H_
