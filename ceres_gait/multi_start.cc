#include "ceres_gait/multi_start.h"

#include <iostream>

namespace ceres_gait {
namespace {

bool SolveOnce(const ProblemSpec& spec,
               const Trajectory* start,
               int verbosity,
               MultiStartResult* result,
               std::string* error) {
  if (!BuildGaitProblem(spec, start, &result->problem, error)) return false;
  HomotopyOptions options = spec.homotopy;
  options.verbosity = std::max(options.verbosity, verbosity);
  SolveHomotopy(options, result->problem.get(), &result->summary);
  result->total_time_in_seconds = result->summary.total_time_in_seconds;
  return true;
}

}  // namespace

bool IsBetterResult(const MultiStartResult& candidate,
                    const MultiStartResult* incumbent) {
  if (incumbent == nullptr) return true;
  const bool usable = candidate.summary.IsSolutionUsable();
  if (usable != incumbent->summary.IsSolutionUsable()) return usable;
  return candidate.problem->Objective() < incumbent->problem->Objective();
}

bool SolveFromStarts(const ProblemSpec& spec,
                     const Trajectory* initial_guess,
                     int verbosity,
                     MultiStartResult* result,
                     std::string* error) {
  if (!SolveOnce(spec, initial_guess, verbosity, result, error)) return false;
  result->start = initial_guess != nullptr ? "initial_guess" : "default";
  if (spec.scheme != Scheme::kPartialTrapezoid || !spec.scheme_continuation) {
    return true;
  }
  ProblemSpec backward_euler = spec;
  backward_euler.scheme = Scheme::kBackwardEuler;
  backward_euler.work_quadrature = "auto";
  MultiStartResult first;
  if (!SolveOnce(backward_euler, initial_guess, verbosity, &first, error)) {
    return false;
  }
  double total = result->total_time_in_seconds + first.total_time_in_seconds;
  if (first.summary.IsSolutionUsable()) {
    if (verbosity > 0) {
      std::cerr << "partial trapezoid from the backward-Euler solution\n";
    }
    MultiStartResult continued;
    if (!SolveOnce(
            spec, &first.problem->trajectory(), verbosity, &continued, error)) {
      return false;
    }
    total += continued.total_time_in_seconds;
    if (IsBetterResult(continued, result)) {
      *result = std::move(continued);
      result->start = "backward_euler_solution";
    }
  }
  result->total_time_in_seconds = total;
  return true;
}

}  // namespace ceres_gait
