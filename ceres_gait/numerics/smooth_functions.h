// Smooth scalar helpers used by the residuals, templated on the scalar so that
// no residual branches on the value of a ceres::Jet.
#ifndef CERES_GAIT_NUMERICS_SMOOTH_FUNCTIONS_H_
#define CERES_GAIT_NUMERICS_SMOOTH_FUNCTIONS_H_

#include <cmath>

namespace ceres_gait {

// Smoothed Fischer-Burmeister function
//
//   FB(a, b; c) = a + b - sqrt(a^2 + b^2 + 2 c),   c > 0.
//
// FB(a, b; c) = 0 holds exactly when a > 0, b > 0 and a b = c, so one smooth
// equality encodes the relaxed complementarity a >= 0, b >= 0, a b = c; c -> 0
// recovers a >= 0, b >= 0, a b = 0. Smooth everywhere for c > 0; at c = 0 the
// derivative is undefined at a = b = 0.
template <typename T>
T FischerBurmeister(const T& a, const T& b, const T& c) {
  using std::sqrt;
  return a + b - sqrt(a * a + b * b + T(2.0) * c);
}

// Smooth positive part
//
//   softplus_delta(x) = delta log(1 + exp(x / delta)),   delta > 0,
//
// evaluated in the overflow-free form max(x, 0) + delta log1p(exp(-|x| /
// delta)) (both branches are the same analytic function, so the derivative is
// continuous). softplus >= max(x, 0), with the largest gap delta log 2 at
// x = 0; delta -> 0 recovers max(x, 0).
template <typename T>
T SoftPlus(const T& x, const T& delta) {
  using std::exp;
  using std::log1p;
  if (x > T(0.0)) return x + delta * log1p(exp(-x / delta));
  return delta * log1p(exp(x / delta));
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_NUMERICS_SMOOTH_FUNCTIONS_H_
