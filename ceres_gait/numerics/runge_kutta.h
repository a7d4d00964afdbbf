// Explicit Runge-Kutta steps for x' = f(t, x), templated on the scalar so
// that Ceres can differentiate through them:
//
//   RungeKutta4Step      the classical fourth-order step (fixed step sizes:
//                        the multiple-shooting integrator);
//   DormandPrinceStep    the Dormand-Prince 5(4) pair: the fifth-order
//                        solution and the difference to the embedded
//                        fourth-order one as the local error estimate (the
//                        error-controlled event-driven simulation).
//
// f is any callable Vec<T, N> f(const T& t, const Vec<T, N>& x).
#ifndef CERES_GAIT_NUMERICS_RUNGE_KUTTA_H_
#define CERES_GAIT_NUMERICS_RUNGE_KUTTA_H_

#include "ceres_gait/numerics/eigen_types.h"

namespace ceres_gait {

template <typename T, int N, typename F>
Vec<T, N> RungeKutta4Step(const F& f,
                          const T& t,
                          const Vec<T, N>& x,
                          const T& h) {
  const T half = T(0.5) * h;
  const Vec<T, N> k1 = f(t, x);
  const Vec<T, N> k2 = f(T(t + half), Vec<T, N>(x + half * k1));
  const Vec<T, N> k3 = f(T(t + half), Vec<T, N>(x + half * k2));
  const Vec<T, N> k4 = f(T(t + h), Vec<T, N>(x + h * k3));
  return x + (h / T(6.0)) * (k1 + T(2.0) * (k2 + k3) + k4);
}

template <typename T, int N>
struct DormandPrinceResult {
  Vec<T, N> x;      // fifth-order solution at t + h
  Vec<T, N> error;  // fifth- minus fourth-order solution
};

// Coefficients: Dormand & Prince (1980), as in Hairer, Norsett & Wanner,
// Solving Ordinary Differential Equations I, Table 5.2.
template <typename T, int N, typename F>
DormandPrinceResult<T, N> DormandPrinceStep(const F& f,
                                            const T& t,
                                            const Vec<T, N>& x,
                                            const T& h) {
  using V = Vec<T, N>;
  const V k1 = f(t, x);
  const V k2 = f(T(t + h / T(5.0)), V(x + h * (T(1.0 / 5.0) * k1)));
  const V k3 = f(T(t + h * T(3.0 / 10.0)),
                 V(x + h * (T(3.0 / 40.0) * k1 + T(9.0 / 40.0) * k2)));
  const V k4 = f(T(t + h * T(4.0 / 5.0)),
                 V(x + h * (T(44.0 / 45.0) * k1 - T(56.0 / 15.0) * k2 +
                            T(32.0 / 9.0) * k3)));
  const V k5 =
      f(T(t + h * T(8.0 / 9.0)),
        V(x + h * (T(19372.0 / 6561.0) * k1 - T(25360.0 / 2187.0) * k2 +
                   T(64448.0 / 6561.0) * k3 - T(212.0 / 729.0) * k4)));
  const V k6 = f(T(t + h),
                 V(x + h * (T(9017.0 / 3168.0) * k1 - T(355.0 / 33.0) * k2 +
                            T(46732.0 / 5247.0) * k3 + T(49.0 / 176.0) * k4 -
                            T(5103.0 / 18656.0) * k5)));
  DormandPrinceResult<T, N> result;
  result.x = x + h * (T(35.0 / 384.0) * k1 + T(500.0 / 1113.0) * k3 +
                      T(125.0 / 192.0) * k4 - T(2187.0 / 6784.0) * k5 +
                      T(11.0 / 84.0) * k6);
  const V k7 = f(T(t + h), result.x);
  // b5 - b4 (the embedded solution's weights subtracted).
  result.error = h * (T(71.0 / 57600.0) * k1 - T(71.0 / 16695.0) * k3 +
                      T(71.0 / 1920.0) * k4 - T(17253.0 / 339200.0) * k5 +
                      T(22.0 / 525.0) * k6 - T(1.0 / 40.0) * k7);
  return result;
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_NUMERICS_RUNGE_KUTTA_H_
