// Positive actuator work of one interval and one actuator, as a Ceres
// residual (docs/method.md section 3.4, the paper's eqs. 12, 14 and 18).
//
// With the input tau_{k+1,i} held over (t_k, t_{k+1}] and u_i the motor
// coordinate of input i, the work the discrete motor does is
//
//   work = tau_{k+1,i} (u_{k+1,i} - u_{k,i})
//
// which is exactly h tau u' of eq. 14 for backward Euler and h tau times the
// mean motor velocity for the partial trapezoidal scheme (u is a continuous
// coordinate). Ceres minimises 1/2 sum r^2, so the positive part enters as
//
//   r = sqrt(2 w p + eta),  p = softplus_delta(work)
//     = delta log(1 + exp(work / delta)),
//
// so that 1/2 r^2 = w p + eta/2: a linear cost in the smoothed positive work.
// delta (read through a pointer; the homotopy drives it down with epsilon to
// a floor) bounds the smoothing bias by delta log 2 per term; eta > 0 keeps
// the square root differentiable where p = 0. w is the weight of the cost
// (1 for the hopper's W, 1 / distance for a cost of transport).
//
// Parameter blocks, in order: q_k [kNumCoordinates], q_{k+1}
// [kNumCoordinates], tau_{k+1} [kNumInputs]. One residual. Units: sqrt of
// work [sqrt(m0 g l0)].
#ifndef CERES_GAIT_RESIDUALS_POSITIVE_WORK_COST_H_
#define CERES_GAIT_RESIDUALS_POSITIVE_WORK_COST_H_

#include <cmath>

#include "ceres/autodiff_cost_function.h"
#include "ceres_gait/numerics/smooth_functions.h"

namespace ceres_gait {

template <typename Model>
class PositiveWorkCost {
 public:
  static constexpr int kNumResiduals = 1;

  // `input` selects the actuator; `smoothing` points at delta > 0 and must
  // outlive the functor.
  PositiveWorkCost(int input,
                   double weight,
                   const double* smoothing,
                   double regularization = 1e-10)
      : input_(input),
        motor_(Model::MotorCoordinates()[input]),
        weight_(weight),
        smoothing_(smoothing),
        regularization_(regularization) {}

  template <typename T>
  bool operator()(const T* q0, const T* q1, const T* tau1, T* residual) const {
    using std::sqrt;
    const T work = tau1[input_] * (q1[motor_] - q0[motor_]);
    const T positive = SoftPlus(work, T(*smoothing_));
    residual[0] = sqrt(T(2.0 * weight_) * positive + T(regularization_));
    return true;
  }

  static ceres::CostFunction* Create(int input,
                                     double weight,
                                     const double* smoothing,
                                     double regularization = 1e-10) {
    return new ceres::AutoDiffCostFunction<PositiveWorkCost,
                                           kNumResiduals,
                                           Model::kNumCoordinates,
                                           Model::kNumCoordinates,
                                           Model::kNumInputs>(
        new PositiveWorkCost(input, weight, smoothing, regularization));
  }

 private:
  int input_;
  int motor_;
  double weight_;
  const double* smoothing_;
  double regularization_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_POSITIVE_WORK_COST_H_
