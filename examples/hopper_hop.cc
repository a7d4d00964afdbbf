// hopper_hop: an optimal periodic hop of the active 1D hopper, found without
// a prescribed contact sequence (paper section III-B, variation 1).
//
// Physics: the hopper of ceres_gait/models/hopper1d.h with a damped leg spring
// (zeta_l = 0.2), apex height y(t0) = 1.3 with the leg at rest length, and a
// free motor. Decision variables: q, q', tau, lambda at 40 knots and the
// time step h (free, bounded). Residuals: partial-trapezoidal dynamics,
// relaxed complementarity, apex and periodicity conditions, and the positive
// motor work per interval as the cost.
// Expected result (the paper's Fig. 4): usable; a flight phase and a stance
// phase emerge; during the first half of stance (touchdown to maximum
// compression) the actuator stays nearly at rest, doing less than 5 % of the
// stride's positive work. Exits non-zero otherwise.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "ceres_gait/homotopy/multi_start.h"
#include "ceres_gait/transcription/builtin_problems.h"

using ceres_gait::MultiStartResult;
using ceres_gait::ProblemSpec;
using ceres_gait::Trajectory;

namespace {

// Positive work per interval k -> k+1, as the partial trapezoidal scheme
// charges it (ceres_gait/transcription/metrics.h): h/2 (max(tau u'_k, 0) +
// max(tau u'_k+1, 0)), u the motor coordinate.
double IntervalWork(const Trajectory& trajectory, int k) {
  const double tau = trajectory.tau(k + 1)[0];
  const double h = trajectory.h_value();
  return 0.5 * h *
         (std::max(tau * trajectory.qd(k)[2], 0.0) +
          std::max(tau * trajectory.qd(k + 1)[2], 0.0));
}

bool Report(const MultiStartResult& solved) {
  const Trajectory& trajectory = solved.problem->trajectory();
  const int n = trajectory.num_knots();
  int touchdown = -1, max_compression = -1, flight_knots = 0;
  for (int k = 1; k < n; ++k) {
    const bool stance = trajectory.lambda(k)[0] > 1e-3;
    if (!stance) ++flight_knots;
    if (stance && touchdown < 0) touchdown = k;
    if (stance && (max_compression < 0 ||
                   trajectory.q(k)[1] < trajectory.q(max_compression)[1])) {
      max_compression = k;
    }
  }
  double total = 0.0, early = 0.0;
  for (int k = 0; k + 1 < n; ++k) {
    total += IntervalWork(trajectory, k);
    if (k + 1 >= touchdown && k + 1 <= max_compression) {
      early += IntervalWork(trajectory, k);
    }
  }
  std::printf("%s\n", solved.summary.BriefReport().c_str());
  std::printf(
      "W = %.4f over a stride of %.3f; %d flight knots; touchdown at knot "
      "%d, maximum compression at knot %d; %.1f %% of W before maximum "
      "compression\n",
      total,
      (n - 1) * trajectory.h_value(),
      flight_knots,
      touchdown,
      max_compression,
      100.0 * early / total);
  return solved.summary.IsSolutionUsable() && flight_knots > 0 &&
         touchdown > 0 && total > 0.0 && early < 0.05 * total;
}

}  // namespace

int main() {
  ProblemSpec spec;
  std::string error;
  MultiStartResult solved;
  if (!ceres_gait::LoadProblem("hopper_hop", &spec, &error) ||
      !ceres_gait::SolveFromStarts(spec, nullptr, 0, &solved, &error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 2;
  }
  return Report(solved) ? 0 : 1;
}
