#include "ceres_gait/homotopy/multi_start.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <thread>

#include "ceres_gait/analysis/gait_analysis.h"
#include "ceres_gait/models/model_catalog.h"
#include "ceres_gait/transcription/generic_guess.h"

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

// One start: directly, and for the partial trapezoidal scheme with
// continuation also from the backward-Euler solution; the better of the two.
bool SolveStart(const ProblemSpec& spec,
                const Trajectory* initial_guess,
                int verbosity,
                MultiStartResult* result,
                std::string* error) {
  const bool continuation =
      spec.scheme == Scheme::kPartialTrapezoid && spec.scheme_continuation;
  if (!continuation) {
    if (!SolveOnce(spec, initial_guess, verbosity, result, error)) return false;
    result->start = "direct";
    return true;
  }
  ProblemSpec backward_euler = spec;
  backward_euler.scheme = Scheme::kBackwardEuler;
  backward_euler.work_quadrature = "auto";
  backward_euler.homotopy.progress_label += " backward Euler";
  MultiStartResult first;
  if (!SolveOnce(backward_euler, initial_guess, verbosity, &first, error)) {
    return false;
  }
  double total = first.total_time_in_seconds;
  const bool direct =
      !spec.continuation_only || !first.summary.IsSolutionUsable();
  if (direct) {
    ProblemSpec direct_spec = spec;
    direct_spec.homotopy.progress_label += " direct";
    if (!SolveOnce(direct_spec, initial_guess, verbosity, result, error)) {
      return false;
    }
    result->start = "direct";
    total += result->total_time_in_seconds;
  }
  if (first.summary.IsSolutionUsable()) {
    if (verbosity > 0) {
      std::cerr << "partial trapezoid from the backward-Euler solution\n";
    }
    ProblemSpec continuation = spec;
    continuation.homotopy.progress_label += " from backward Euler";
    if (spec.continuation_relaxation > 0.0) {
      continuation.homotopy.initial_relaxation =
          std::clamp(spec.continuation_relaxation,
                     spec.homotopy.final_relaxation,
                     spec.homotopy.initial_relaxation);
    }
    MultiStartResult continued;
    if (!SolveOnce(continuation,
                   &first.problem->trajectory(),
                   verbosity,
                   &continued,
                   error)) {
      return false;
    }
    total += continued.total_time_in_seconds;
    if (!direct || IsBetterResult(continued, result)) {
      *result = std::move(continued);
      result->start = "backward_euler_solution";
    }
  }
  result->total_time_in_seconds = total;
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

namespace {

// A generic guess: its kind and, for the swinging kinds, its swing pairing.
struct GuessKind {
  std::string kind;
  std::string pairing;
};

// The guess kinds generic starts cycle through: the spec's first, then the
// other swinging kinds, then standing; on a four-legged model each swinging
// kind with every pairing (the spec's first).
std::vector<GuessKind> GuessKinds(const ProblemSpec& spec) {
  if (spec.initial_guess == "hold") return {{"hold", spec.swing_pairing}};
  ModelDescription model;
  std::vector<std::string> pairings = {spec.swing_pairing};
  if (FindModelDescription(spec.model, &model) && TakesSwingPairings(model)) {
    for (const std::string& pairing : SwingPairings()) {
      if (pairing != spec.swing_pairing) pairings.push_back(pairing);
    }
  }
  std::vector<GuessKind> kinds;
  const auto add = [&](const std::string& kind) {
    if (kind == "standing") {
      kinds.push_back({kind, spec.swing_pairing});
      return;
    }
    for (const std::string& pairing : pairings)
      kinds.push_back({kind, pairing});
  };
  add(spec.initial_guess);
  for (const char* kind : {"legs_crossing", "linear_swing", "standing"}) {
    if (kind != spec.initial_guess) add(kind);
  }
  return kinds;
}

}  // namespace

ProblemSpec GenericStartSpec(const ProblemSpec& spec, int index) {
  ProblemSpec start = spec;
  const std::vector<GuessKind> kinds = GuessKinds(spec);
  const int num_kinds = static_cast<int>(kinds.size());
  start.initial_guess = kinds[index % num_kinds].kind;
  start.swing_pairing = kinds[index % num_kinds].pairing;
  const double kStrideFactors[] = {1.0, 1.6, 0.65};
  const int stride = (index / num_kinds) % 3;
  if (spec.free_time_step) {
    start.h =
        std::clamp(spec.h * kStrideFactors[stride], spec.h_min, spec.h_max);
    start.duration = start.h * (start.knots - 1);
  }
  const int round = index / (3 * num_kinds);
  if (round > 0) start.seed = spec.seed + round;
  return start;
}

std::string DescribeStart(const ProblemSpec& start) {
  char text[128];
  const std::string kind =
      start.swing_pairing == "lateral" || start.initial_guess == "standing" ||
              start.initial_guess == "hold"
          ? start.initial_guess
          : start.initial_guess + " " + start.swing_pairing;
  std::snprintf(text,
                sizeof(text),
                "%s, h %.4g (T %.3g), seed %d",
                kind.c_str(),
                start.h,
                start.h * (start.knots - 1),
                start.seed);
  return text;
}

bool SolveFromStarts(const ProblemSpec& spec,
                     const Trajectory* initial_guess,
                     int verbosity,
                     MultiStartResult* result,
                     std::string* error,
                     int jobs) {
  const auto begin = std::chrono::steady_clock::now();
  const int num_starts = initial_guess != nullptr ? 1 : spec.restarts;
  jobs = std::max(1, std::min(jobs, num_starts));
  std::vector<MultiStartResult> results(num_starts);
  std::vector<ProblemSpec> specs(num_starts);
  std::vector<std::string> errors(num_starts);
  std::vector<char> built(num_starts, 0);
  for (int i = 0; i < num_starts; ++i) {
    specs[i] = initial_guess != nullptr ? spec : GenericStartSpec(spec, i);
    if (num_starts > 1) {
      specs[i].homotopy.progress_label += "start " + std::to_string(i);
    }
  }
  std::atomic<int> next{0};
  std::mutex log_mutex;
  const auto worker = [&]() {
    for (int i = next++; i < num_starts; i = next++) {
      built[i] = SolveStart(
          specs[i], initial_guess, verbosity, &results[i], &errors[i]);
      if (verbosity > 0 && built[i]) {
        std::lock_guard<std::mutex> lock(log_mutex);
        std::cerr << "start " << i << " (" << DescribeStart(specs[i])
                  << "): " << results[i].summary.BriefReport() << ", objective "
                  << results[i].problem->Objective() << "\n";
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& thread : threads) thread.join();

  int best = -1;
  double total = 0.0;
  std::vector<StartRecord> starts;
  for (int i = 0; i < num_starts; ++i) {
    if (!built[i]) {
      *error = errors[i];
      return false;
    }
    total += results[i].total_time_in_seconds;
    StartRecord record;
    record.description =
        initial_guess != nullptr ? "initial_guess" : DescribeStart(specs[i]);
    record.scheme_path = results[i].start;
    record.usable = results[i].summary.IsSolutionUsable();
    record.objective = results[i].problem->Objective();
    record.time_in_seconds = results[i].total_time_in_seconds;
    record.gait_label = AnalyseGait(*results[i].problem).label;
    starts.push_back(record);
    if (best < 0 || IsBetterResult(results[i], &results[best])) best = i;
  }
  *result = std::move(results[best]);
  const bool continued = result->start == "backward_euler_solution";
  result->start = starts[best].description;
  result->starts = std::move(starts);
  if (continued) {
    result->start += " (from the backward-Euler solution)";
  }
  result->total_time_in_seconds = total;
  result->wall_time_in_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin)
          .count();
  return true;
}

}  // namespace ceres_gait
