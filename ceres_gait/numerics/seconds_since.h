// SecondsSince: the wall time since a steady-clock time point, in seconds,
// for the timings the solvers and studies report.
#ifndef CERES_GAIT_NUMERICS_SECONDS_SINCE_H_
#define CERES_GAIT_NUMERICS_SECONDS_SINCE_H_

#include <chrono>

namespace ceres_gait {

inline double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_NUMERICS_SECONDS_SINCE_H_
