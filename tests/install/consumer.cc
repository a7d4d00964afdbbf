// Solves the built-in passive hopper through the installed headers and
// library, and exits 0 only when the solution is usable.
#include <iostream>
#include <memory>
#include <string>

#include "ceres_gait/builtin_problems.h"
#include "ceres_gait/gait_problem.h"
#include "homotopy/homotopy_solver.h"

int main() {
  ceres_gait::ProblemSpec spec;
  std::string error;
  std::unique_ptr<ceres_gait::GaitProblem> problem;
  if (!ceres_gait::LoadProblem("hopper_passive", &spec, &error) ||
      !ceres_gait::SetTimeStep(0.5, &spec, &error) ||
      !ceres_gait::BuildGaitProblem(spec, nullptr, &problem, &error)) {
    std::cerr << error << "\n";
    return 2;
  }
  ceres_gait::HomotopySummary summary;
  ceres_gait::SolveHomotopy(spec.homotopy, problem.get(), &summary);
  std::cout << summary.BriefReport() << "\n";
  return summary.IsSolutionUsable() ? 0 : 1;
}
