// hopper_drop: the smallest use of the ceres_gait API.
//
// Physics: the passive 1D hopper (ceres_gait/models/hopper1d.h) dropped from y
// = 1.3 with its motor locked; no cost, so the optimisation is a forward
// simulation in which the solver itself finds when the foot touches down.
// Decision variables: q, q', tau, lambda at every knot (h fixed).
// Residuals: partial-trapezoidal dynamics per interval, relaxed
// Fischer-Burmeister complementarity per knot, the fixed initial state.
// Expected result: usable; before the first touchdown the body falls on the
// exact parabola y = 1.3 - t^2/2 (the trapezoid is exact for constant
// acceleration) and touchdown happens between t = 0.6 and 0.8 (exact:
// sqrt(0.5) = 0.707). Exits non-zero otherwise.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "ceres_gait/homotopy/homotopy_solver.h"
#include "ceres_gait/transcription/builtin_problems.h"
#include "ceres_gait/transcription/gait_problem.h"

using ceres_gait::GaitProblem;
using ceres_gait::HomotopySummary;
using ceres_gait::ProblemSpec;

namespace {

bool Build(double h, std::unique_ptr<GaitProblem>* problem) {
  ProblemSpec spec;
  std::string error;
  if (!ceres_gait::LoadProblem("hopper_passive", &spec, &error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return false;
  }
  spec.duration = 2.0;
  if (!ceres_gait::SetTimeStep(h, &spec, &error) ||
      !ceres_gait::BuildGaitProblem(spec, nullptr, problem, &error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return false;
  }
  return true;
}

bool Report(const GaitProblem& problem, const HomotopySummary& summary) {
  std::printf("%s", summary.FullReport().c_str());
  const ceres_gait::Trajectory& trajectory = problem.trajectory();
  double max_flight_error = 0.0;
  double touchdown = -1.0;
  for (int k = 0; k < trajectory.num_knots(); ++k) {
    const double t = trajectory.time(k);
    const double gap = problem.ContactGaps(k)[0];
    if (touchdown < 0.0 && gap < 1e-6) touchdown = t;
    if (touchdown < 0.0) {
      max_flight_error = std::max(
          max_flight_error, std::abs(trajectory.q(k)[0] - (1.3 - 0.5 * t * t)));
    }
  }
  std::printf("first knot on the ground: t = %.2f; max flight error %.2e\n",
              touchdown,
              max_flight_error);
  return summary.IsSolutionUsable() && max_flight_error < 1e-6 &&
         touchdown > 0.6 && touchdown < 0.8 + 1e-9;
}

}  // namespace

int main() {
  std::unique_ptr<GaitProblem> problem;
  if (!Build(0.05, &problem)) return 2;
  HomotopySummary summary;
  ceres_gait::SolveHomotopy(problem->spec().homotopy, problem.get(), &summary);
  return Report(*problem, summary) ? 0 : 1;
}
