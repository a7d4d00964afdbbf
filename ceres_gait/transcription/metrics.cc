#include "ceres_gait/transcription/metrics.h"

#include <algorithm>

#include "ceres_gait/numerics/smooth_functions.h"

namespace ceres_gait {
namespace {

// Sum over intervals and inputs of `positive_part` applied as `quadrature`
// prescribes.
template <typename PositivePart>
double SumWork(const Trajectory& trajectory,
               const std::vector<int>& motor_coordinates,
               WorkQuadrature quadrature,
               const PositivePart& positive_part) {
  const double h = trajectory.h_value();
  double work = 0.0;
  for (int k = 0; k + 1 < trajectory.num_knots(); ++k) {
    for (size_t i = 0; i < motor_coordinates.size(); ++i) {
      const int u = motor_coordinates[i];
      const double tau = trajectory.tau(k + 1)[i];
      if (quadrature == WorkQuadrature::kDisplacement) {
        work +=
            positive_part(tau * (trajectory.q(k + 1)[u] - trajectory.q(k)[u]));
      } else {
        work += 0.5 * h *
                (positive_part(tau * trajectory.qd(k)[u]) +
                 positive_part(tau * trajectory.qd(k + 1)[u]));
      }
    }
  }
  return work;
}

}  // namespace

const char* ToString(WorkQuadrature quadrature) {
  return quadrature == WorkQuadrature::kDisplacement ? "displacement"
                                                     : "trapezoidal_power";
}

bool WorkQuadratureFromString(const std::string& name,
                              WorkQuadrature* quadrature) {
  if (name == "displacement") {
    *quadrature = WorkQuadrature::kDisplacement;
  } else if (name == "trapezoidal_power") {
    *quadrature = WorkQuadrature::kTrapezoidalPower;
  } else {
    return false;
  }
  return true;
}

double PositiveWork(const Trajectory& trajectory,
                    const std::vector<int>& motor_coordinates,
                    WorkQuadrature quadrature) {
  return SumWork(trajectory, motor_coordinates, quadrature, [](double x) {
    return std::max(x, 0.0);
  });
}

double SmoothedPositiveWork(const Trajectory& trajectory,
                            const std::vector<int>& motor_coordinates,
                            WorkQuadrature quadrature,
                            double delta) {
  return SumWork(trajectory, motor_coordinates, quadrature, [delta](double x) {
    return SoftPlus(x, delta);
  });
}

}  // namespace ceres_gait
