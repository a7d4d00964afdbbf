#include "ceres_gait/metrics.h"

#include <algorithm>

namespace ceres_gait {

double PositiveWork(const Trajectory& trajectory,
                    const std::vector<int>& motor_coordinates) {
  double work = 0.0;
  for (int k = 0; k + 1 < trajectory.num_knots(); ++k) {
    for (size_t i = 0; i < motor_coordinates.size(); ++i) {
      const int u = motor_coordinates[i];
      const double displacement = trajectory.q(k + 1)[u] - trajectory.q(k)[u];
      work += std::max(trajectory.tau(k + 1)[i] * displacement, 0.0);
    }
  }
  return work;
}

}  // namespace ceres_gait
