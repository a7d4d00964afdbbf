// Positive actuator work of one interval and one actuator with the
// trapezoidal rule on the positive power (for the partial trapezoidal
// scheme):
//
//   work+ = h/2 (max(tau_{k+1,i} u'_{k,i}, 0) + max(tau_{k+1,i} u'_{k+1,i}, 0))
//
// Why not tau (u_{k+1} - u_k), the displacement work of PositiveWorkCost:
// with trapezoidal positions an alternating motor velocity u'_k = -u'_{k+1}
// moves the motor by nothing, so its work is charged as zero, yet it feeds the
// SEA damper. The optimiser exploits that mode: measured on hopper_hop (N =
// 40), the motor velocity flipped sign every knot in stance with torque
// spikes up to 24 and a charged W of 0.130, below the converged backward-Euler
// value 0.147. The trapezoidal positive power charges each flip (the mean of
// max(.) is >= the max of the mean) and equals the displacement work when the
// power keeps its sign.
//
// As in PositiveWorkCost, max(., 0) is smoothed by softplus_delta and
//   r = sqrt(2 w work+ + eta).
//
// Parameter blocks, in order: q'_k [kNumCoordinates], q'_{k+1}
// [kNumCoordinates], tau_{k+1} [kNumInputs], h [1]. One residual. Evaluation
// fails (returns false) for h <= 0.
#ifndef CERES_GAIT_RESIDUALS_TRAPEZOIDAL_POSITIVE_WORK_COST_H_
#define CERES_GAIT_RESIDUALS_TRAPEZOIDAL_POSITIVE_WORK_COST_H_

#include <cmath>

#include "ceres/autodiff_cost_function.h"
#include "ceres_gait/numerics/smooth_functions.h"

namespace ceres_gait {

template <typename Model>
class TrapezoidalPositiveWorkCost {
 public:
  static constexpr int kNumResiduals = 1;

  TrapezoidalPositiveWorkCost(int input,
                              double weight,
                              const double* smoothing,
                              double regularization = 1e-10)
      : input_(input),
        motor_(Model::MotorCoordinates()[input]),
        weight_(weight),
        smoothing_(smoothing),
        regularization_(regularization) {}

  template <typename T>
  bool operator()(const T* qd0,
                  const T* qd1,
                  const T* tau1,
                  const T* h,
                  T* residual) const {
    using std::sqrt;
    // A non-positive step is no time grid (a trial step of the solver can
    // leave the soft bounds on h): the work is undefined there.
    if (!(h[0] > T(0.0))) return false;
    const T delta(*smoothing_);
    const T power0 = tau1[input_] * qd0[motor_];
    const T power1 = tau1[input_] * qd1[motor_];
    const T work =
        T(0.5) * h[0] * (SoftPlus(power0, delta) + SoftPlus(power1, delta));
    residual[0] = sqrt(T(2.0 * weight_) * work + T(regularization_));
    return true;
  }

  static ceres::CostFunction* Create(int input,
                                     double weight,
                                     const double* smoothing,
                                     double regularization = 1e-10) {
    return new ceres::AutoDiffCostFunction<TrapezoidalPositiveWorkCost,
                                           kNumResiduals,
                                           Model::kNumCoordinates,
                                           Model::kNumCoordinates,
                                           Model::kNumInputs,
                                           1>(new TrapezoidalPositiveWorkCost(
        input, weight, smoothing, regularization));
  }

 private:
  int input_;
  int motor_;
  double weight_;
  const double* smoothing_;
  double regularization_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_TRAPEZOIDAL_POSITIVE_WORK_COST_H_
