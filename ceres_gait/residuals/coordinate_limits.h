// Box limits |x[index_j] - center_j| <= limit_j on selected entries of one
// block (e.g. the actuator ranges |u_alpha| <= pi/4 [rad], |u_l| <= 0.15
// [l0] on a q_k block), as inequality constraints g <= 0 for the
// augmented-Lagrangian wrapper (not Ceres bounds, docs/method.md section 4):
//
//   g[2j]     =  x[index_j] - center_j - limit_j
//   g[2j + 1] =  center_j - x[index_j] - limit_j,   j = 0 .. m-1
//
// in the units of the block entry.
//
// Parameter blocks: x [kSize]. Residuals: 2m, m = number of limited entries
// (ceres::DYNAMIC).
#ifndef CERES_GAIT_RESIDUALS_COORDINATE_LIMITS_H_
#define CERES_GAIT_RESIDUALS_COORDINATE_LIMITS_H_

#include <utility>
#include <vector>

#include "ceres/autodiff_cost_function.h"
#include "glog/logging.h"

namespace ceres_gait {

template <int kSize>
class CoordinateLimits {
 public:
  struct Limit {
    int index;      // into the block
    double center;  // centre of the allowed interval
    double limit;   // half-width, >= 0
  };

  explicit CoordinateLimits(std::vector<Limit> limits)
      : limits_(std::move(limits)) {
    for (const Limit& limit : limits_) {
      CHECK(limit.index >= 0 && limit.index < kSize);
      CHECK_GE(limit.limit, 0.0);
    }
  }

  template <typename T>
  bool operator()(const T* x, T* residual) const {
    for (size_t j = 0; j < limits_.size(); ++j) {
      const Limit& limit = limits_[j];
      const T offset = x[limit.index] - T(limit.center);
      residual[2 * j] = offset - T(limit.limit);
      residual[2 * j + 1] = -offset - T(limit.limit);
    }
    return true;
  }

  static ceres::CostFunction* Create(std::vector<Limit> limits) {
    CHECK(!limits.empty());
    const int num_residuals = 2 * static_cast<int>(limits.size());
    return new ceres::
        AutoDiffCostFunction<CoordinateLimits, ceres::DYNAMIC, kSize>(
            new CoordinateLimits(std::move(limits)), num_residuals);
  }

 private:
  std::vector<Limit> limits_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_COORDINATE_LIMITS_H_
