// Cost of transport of one interval and one actuator, charged through the
// positive motor power (eq. 15 with the per-interval work of docs/method.md
// section 3.4):
//
//   COT_k,i = work+_k,i / (x_N - x_1),   x_N - x_1 = v (N - 1) h
//
// With the work of the discrete motor, work+ = h (a max(P_k, 0) + b
// max(P_{k+1}, 0)), P_j = tau_{k+1,i} u'_{j,i}, the time step cancels:
//
//   COT_k,i = w (a max(P_k, 0) + b max(P_{k+1}, 0)),   w = 1 / (v (N - 1))
//
// [dimensionless]. (a, b) = (0, 1) is backward Euler, whose position rule
// u_{k+1} - u_k = h u'_{k+1} makes this the displacement work of
// PositiveWorkCost at every feasible point; (a, b) = (1/2, 1/2) is the
// trapezoidal positive power of TrapezoidalPositiveWorkCost. Because h
// cancels, the cost has no h block: a free stride time is not pulled by the
// cost's dependence on h, only by the physics.
//
// As in PositiveWorkCost, max(., 0) is smoothed by softplus_delta (delta
// read through a pointer at every evaluation) and
//   r = sqrt(2 COT_k,i + eta),
// so that 1/2 r^2 = COT_k,i + eta / 2.
//
// Parameter blocks, in order: q'_k [kNumCoordinates], q'_{k+1}
// [kNumCoordinates], tau_{k+1} [kNumInputs]. One residual.
#ifndef CERES_GAIT_RESIDUALS_POSITIVE_POWER_COST_H_
#define CERES_GAIT_RESIDUALS_POSITIVE_POWER_COST_H_

#include <cmath>

#include "ceres/autodiff_cost_function.h"
#include "ceres_gait/numerics/smooth_functions.h"
#include "glog/logging.h"

namespace ceres_gait {

template <typename Model>
class PositivePowerCost {
 public:
  static constexpr int kNumResiduals = 1;

  // `weight` is w (1 / (v (N - 1)) for the cost of transport); the power
  // at knot k counts `start_share` a and the power at knot k + 1
  // `end_share` b; `smoothing` points at delta and must outlive the functor.
  PositivePowerCost(int input,
                    double weight,
                    double start_share,
                    double end_share,
                    const double* smoothing,
                    double regularization = 1e-10)
      : input_(input),
        motor_(Model::MotorCoordinates()[input]),
        weight_(weight),
        start_share_(start_share),
        end_share_(end_share),
        smoothing_(smoothing),
        regularization_(regularization) {
    CHECK(smoothing != nullptr);
    CHECK_GE(weight, 0.0);
    CHECK_GE(start_share, 0.0);
    CHECK_GE(end_share, 0.0);
  }

  template <typename T>
  bool operator()(const T* qd0,
                  const T* qd1,
                  const T* tau1,
                  T* residual) const {
    using std::sqrt;
    const T delta(*smoothing_);
    const T power0 = tau1[input_] * qd0[motor_];
    const T power1 = tau1[input_] * qd1[motor_];
    const T cost = T(start_share_) * SoftPlus(power0, delta) +
                   T(end_share_) * SoftPlus(power1, delta);
    residual[0] = sqrt(T(2.0 * weight_) * cost + T(regularization_));
    return true;
  }

  static ceres::CostFunction* Create(int input,
                                     double weight,
                                     double start_share,
                                     double end_share,
                                     const double* smoothing,
                                     double regularization = 1e-10) {
    return new ceres::AutoDiffCostFunction<PositivePowerCost,
                                           kNumResiduals,
                                           Model::kNumCoordinates,
                                           Model::kNumCoordinates,
                                           Model::kNumInputs>(
        new PositivePowerCost(
            input, weight, start_share, end_share, smoothing, regularization));
  }

 private:
  int input_;
  int motor_;
  double weight_;
  double start_share_;
  double end_share_;
  const double* smoothing_;
  double regularization_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_POSITIVE_POWER_COST_H_
