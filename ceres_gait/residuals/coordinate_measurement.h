// A measurement of one coordinate at one knot, for tracking and estimation:
//
//   r = (x[index] - z) / sigma,
//
// with z the measured value and sigma > 0 its standard deviation, so that
// 1/2 r^2 is the negative log-likelihood of Gaussian noise (up to a
// constant) and r is in units of sigma. Put it under a robust loss (a
// scale of 2-3 sigma) when some measurements are gross outliers.
//
// Parameter blocks: x [kSize] (q_k or q'_k). Residuals: 1 (dimensionless).
#ifndef CERES_GAIT_RESIDUALS_COORDINATE_MEASUREMENT_H_
#define CERES_GAIT_RESIDUALS_COORDINATE_MEASUREMENT_H_

#include "ceres/autodiff_cost_function.h"
#include "glog/logging.h"

namespace ceres_gait {

template <int kSize>
class CoordinateMeasurement {
 public:
  CoordinateMeasurement(int index, double value, double sigma)
      : index_(index), value_(value), inverse_sigma_(1.0 / sigma) {
    CHECK(index >= 0 && index < kSize);
    CHECK_GT(sigma, 0.0);
  }

  template <typename T>
  bool operator()(const T* x, T* residual) const {
    residual[0] = (x[index_] - T(value_)) * T(inverse_sigma_);
    return true;
  }

  static ceres::CostFunction* Create(int index, double value, double sigma) {
    return new ceres::AutoDiffCostFunction<CoordinateMeasurement, 1, kSize>(
        new CoordinateMeasurement(index, value, sigma));
  }

 private:
  int index_;
  double value_;
  double inverse_sigma_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_COORDINATE_MEASUREMENT_H_
