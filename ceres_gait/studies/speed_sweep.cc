#include "ceres_gait/studies/speed_sweep.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>

#include "ceres_gait/analysis/gait_analysis.h"
#include "ceres_gait/homotopy/multi_start.h"
#include "ceres_gait/io/atomic_file.h"
#include "ceres_gait/io/part_files.h"
#include "ceres_gait/io/result_reader.h"
#include "ceres_gait/io/result_writer.h"
#include "ceres_gait/models/model_catalog.h"
#include "ceres_gait/numerics/seconds_since.h"
#include "ceres_gait/studies/grid_extrapolation.h"
#include "ceres_gait/studies/run_in_parallel.h"
#include "ceres_gait/studies/speed_sweep_file.h"
#include "ceres_gait/transcription/gait_problem.h"
#include "ceres_gait/transcription/scheme.h"
#include "nlohmann/json.hpp"

namespace ceres_gait {
namespace {

// The generic start whose stage 0 is solved by the augmented Lagrangian.
constexpr char kAlFirst[] = "generic_al_first";

using Clock = std::chrono::steady_clock;

// A candidate with what the sweep needs of its result: the record, the
// point's fields, and the trajectory (to warm-start the next speed from).
struct Outcome {
  SweepCandidate candidate;
  SpeedSweepPoint details;
  Trajectory trajectory;
};

// Usable beats not usable, then the lower cost of transport.
bool IsBetterPoint(const SpeedSweepPoint& candidate,
                   const SpeedSweepPoint& incumbent) {
  if (candidate.usable != incumbent.usable) return candidate.usable;
  return candidate.cost_of_transport < incumbent.cost_of_transport;
}

bool IsBetter(const Outcome& candidate, const Outcome* incumbent) {
  return incumbent == nullptr ||
         IsBetterPoint(candidate.details, incumbent->details);
}

std::string SpeedDirectory(Scheme scheme, double speed) {
  char name[64];
  std::snprintf(name, sizeof(name), "%s/v%.4g", ToString(scheme), speed);
  return name;
}

// Reads result_dir/result.json when it was solved for spec's scheme, speed
// and knots; false (and *reason) otherwise.
bool ReadOutcome(const std::string& result_dir,
                 const ProblemSpec& spec,
                 Outcome* outcome,
                 std::string* reason) {
  std::ifstream file(result_dir + "/result.json");
  if (!file) {
    *reason = "no result";
    return false;
  }
  std::stringstream text;
  text << file.rdbuf();
  nlohmann::json result;
  try {
    result = nlohmann::json::parse(text.str());
    if (result.value("termination", "") == "INTERRUPTED") {
      *reason = "interrupted";
      return false;
    }
    const nlohmann::json& problem = result.at("problem");
    const bool half_stride = problem.contains("half_stride");
    const double speed = problem.at(half_stride ? "half_stride" : "full_stride")
                             .at("speed")
                             .get<double>();
    if (result.at("scheme").get<std::string>() != ToString(spec.scheme) ||
        result.at("knots").get<int>() != spec.knots ||
        std::abs(speed - spec.speed) > 1e-9) {
      *reason = "solved for another scheme, speed or grid";
      return false;
    }
    const nlohmann::json& metrics = result.at("metrics");
    SpeedSweepPoint& point = outcome->details;
    point.scheme = spec.scheme;
    point.speed = spec.speed;
    point.knots = spec.knots;
    point.usable = result.at("usable").get<bool>();
    point.message = result.at("message").get<std::string>();
    point.cost_of_transport = metrics.at("cost_of_transport").is_number()
                                  ? metrics["cost_of_transport"].get<double>()
                                  : HUGE_VAL;
    point.positive_work = metrics.at("positive_work").get<double>();
    point.stride_length =
        (half_stride ? 2.0 : 1.0) * metrics.at("distance").get<double>();
    point.solve_time_s = metrics.at("solve_time_s").get<double>();
    if (result.contains("starts") && result["starts"].is_array()) {
      double total = 0.0;
      for (const nlohmann::json& start : result["starts"]) {
        total += start.value("time_s", 0.0);
      }
      point.solve_time_s = std::max(point.solve_time_s, total);
    }
  } catch (const nlohmann::json::exception& exception) {
    *reason = std::string("unreadable: ") + exception.what();
    return false;
  }
  ModelDescription model;
  if (!FindModelDescription(spec.model, &model) ||
      !ReadInitialGuess(
          result_dir, model, spec.knots, &outcome->trajectory, reason)) {
    return false;
  }
  // The gait fields come from the current analysis of the trajectory, not
  // from the file (a result written before a change of
  // ceres_gait/analysis/gait_analysis.h is brought up to date).
  std::unique_ptr<GaitProblem> problem;
  if (!BuildGaitProblem(spec, &outcome->trajectory, &problem, reason)) {
    return false;
  }
  const GaitAnalysis gait = AnalyseGait(*problem);
  SpeedSweepPoint& point = outcome->details;
  point.label = gait.label;
  point.stride_time = gait.stride_time;
  point.double_support_fraction = gait.double_support_fraction;
  point.flight_fraction = gait.flight_fraction;
  point.humps = gait.max_humps;
  const nlohmann::json current = nlohmann::json::parse(GaitAnalysisJson(gait));
  if (result["gait"] != current) {
    result["gait"] = current;
    // The label of a single start is this gait's.
    if (result.contains("starts") && result["starts"].is_array() &&
        result["starts"].size() == 1 && result["starts"][0].is_object()) {
      result["starts"][0]["gait"] = gait.label;
    }
    if (!WriteFileAtomically(
            result_dir + "/result.json", result.dump(1) + "\n", reason)) {
      return false;
    }
  }
  SweepCandidate& candidate = outcome->candidate;
  candidate.usable = outcome->details.usable;
  candidate.cost_of_transport = outcome->details.cost_of_transport;
  candidate.label = outcome->details.label;
  candidate.solve_time_s = outcome->details.solve_time_s;
  return true;
}

class SpeedSweep {
 public:
  SpeedSweep(const SpeedSweepOptions& options, std::vector<double> speeds)
      : options_(options), speeds_(std::move(speeds)), begin_(Clock::now()) {}

  bool Run(SpeedSweepResult* result, std::string* error);

 private:
  // The spec of one solve at `speed` with `scheme`.
  ProblemSpec PointSpec(Scheme scheme, double speed) const;
  ProblemSpec WarmSpec(Scheme scheme, double speed, double relaxation) const;
  // Solves (or reads back) one candidate and records it.
  bool Candidate(const ProblemSpec& spec,
                 const Trajectory* guess,
                 const std::string& start,
                 std::string* error);
  bool Chain(bool upward, std::string* error);
  // One neighbour pass (see SpeedSweepOptions::neighbour_passes); false
  // with *error. *solved: how many candidates it added.
  bool NeighbourPass(int* solved, std::string* error);
  // The winners of options_.seed_sweep (SpeedSweepOptions::seed_sweep) at
  // this sweep's speeds and schemes, resampled, into seeds_; false with
  // *error when that sweep or a winner's result cannot be read. Then the
  // starts "seed" and "seed_relaxed" from them.
  bool ReadSeeds(std::string* error);
  bool SeedStarts(std::string* error);
  // The best candidate of `scheme` at speed index i (null: none).
  const Outcome* Best(Scheme scheme, size_t i) const;
  void Progress(const Outcome& outcome, const std::string& start);

  const SpeedSweepOptions& options_;
  const std::vector<double> speeds_;
  const Clock::time_point begin_;
  // Per scheme, per speed index, the candidates by start name.
  std::map<Scheme, std::vector<std::map<std::string, Outcome>>> outcomes_;
  mutable std::mutex mutex_;
  // Per chain (0 up, 1 down), per speed index: the start (at the previous
  // speed of the chain) its warm starts began from.
  std::vector<std::string> chain_source_[2];
  // A seed sweep's winner at speed index `index` (ReadSeeds).
  struct Seed {
    Scheme scheme = Scheme::kBackwardEuler;
    size_t index = 0;
    Trajectory guess;
  };
  std::vector<Seed> seeds_;
  int done_ = 0;    // candidates finished
  int solved_ = 0;  // of those, solved in this run (not reused)
  int expected_ = 0;
};

ProblemSpec SpeedSweep::PointSpec(Scheme scheme, double speed) const {
  ProblemSpec spec = options_.problem;
  spec.scheme = scheme;
  spec.speed = speed;
  spec.scheme_continuation = false;  // the sweep continues PT from BE
  // Every solve keeps the problem's threads, whatever options_.jobs: Ceres's
  // sums with another thread count change the points.
  return spec;
}

ProblemSpec SpeedSweep::WarmSpec(Scheme scheme,
                                 double speed,
                                 double relaxation) const {
  ProblemSpec spec = PointSpec(scheme, speed);
  spec.homotopy.initial_relaxation =
      std::clamp(relaxation,
                 spec.homotopy.final_relaxation,
                 spec.homotopy.initial_relaxation);
  spec.homotopy.max_iterations_per_stage =
      options_.warm_start_iterations_per_stage;
  return spec;
}

bool SpeedSweep::Candidate(const ProblemSpec& spec,
                           const Trajectory* guess,
                           const std::string& start,
                           std::string* error) {
  // No candidate starts after a stop request (the one it stopped is
  // written, marked interrupted).
  if (options_.problem.homotopy.StopRequested()) return true;
  const size_t index =
      std::lower_bound(speeds_.begin(), speeds_.end(), spec.speed - 1e-12) -
      speeds_.begin();
  const std::string directory =
      SpeedDirectory(spec.scheme, spec.speed) + "/" + start;
  const std::string path = options_.output_dir + "/" + directory;
  Outcome outcome;
  std::string reason;
  outcome.candidate.reused = ReadOutcome(path, spec, &outcome, &reason);
  if (!outcome.candidate.reused) {
    MultiStartResult solved;
    if (!SolveFromStarts(
            spec, guess, options_.verbosity, &solved, error, /*jobs=*/1)) {
      return false;
    }
    if (!WriteResult(*solved.problem,
                     solved.summary,
                     path,
                     error,
                     solved.start,
                     solved.starts)) {
      return false;
    }
    if (!ReadOutcome(path, spec, &outcome, &reason)) {
      *error = path + ": " + reason;
      return false;
    }
  }
  outcome.candidate.start = start;
  outcome.candidate.directory = directory;
  outcome.details.start = start;
  outcome.details.directory = directory;
  std::lock_guard<std::mutex> lock(mutex_);
  Outcome& stored = outcomes_[spec.scheme][index][start];
  stored = std::move(outcome);
  Progress(stored, start);
  return true;
}

const Outcome* SpeedSweep::Best(Scheme scheme, size_t i) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = outcomes_.find(scheme);
  if (found == outcomes_.end()) return nullptr;
  const Outcome* best = nullptr;
  for (const auto& [start, outcome] : found->second[i]) {
    if (IsBetter(outcome, best)) best = &outcome;
  }
  return best;
}

void SpeedSweep::Progress(const Outcome& outcome, const std::string& start) {
  ++done_;
  if (!outcome.candidate.reused) ++solved_;
  if (!options_.progress) return;
  // The rate of the solves so far (reused candidates cost nothing).
  const double elapsed = SecondsSince(begin_);
  const double remaining =
      solved_ == 0 ? 0.0 : elapsed / solved_ * std::max(0, expected_ - done_);
  const SpeedSweepPoint& point = outcome.details;
  std::fprintf(stderr,
               "[%d/%d] %-17s v %.3f %-12s %-15s COT %8.4f %-10s %6.1f s%s  "
               "elapsed %.0f s, about %.0f s left\n",
               done_,
               std::max(done_, expected_),
               ToString(point.scheme),
               point.speed,
               start.c_str(),
               point.label.c_str(),
               point.cost_of_transport,
               point.usable ? "usable" : "NOT usable",
               point.solve_time_s,
               outcome.candidate.reused ? " (reused)" : "",
               elapsed,
               remaining);
}

bool SpeedSweep::Chain(bool upward, std::string* error) {
  const Scheme scheme = Scheme::kBackwardEuler;
  const std::string name = upward ? "up" : "down";
  const std::string relaxed = name + "_relaxed";
  const size_t n = speeds_.size();
  for (size_t step = 1; step < n; ++step) {
    const size_t i = upward ? step : n - 1 - step;
    const size_t previous = upward ? i - 1 : i + 1;
    // The chain's best at the previous speed: its own warm starts and the
    // generic result there (the chain's first speed has only the latter).
    Trajectory guess;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const auto& here = outcomes_.at(scheme)[previous];
      const Outcome* best = nullptr;
      for (const std::string& start :
           {name, relaxed, std::string("generic"), std::string(kAlFirst)}) {
        const auto found = here.find(start);
        if (found != here.end() && IsBetter(found->second, best)) {
          best = &found->second;
        }
      }
      if (best == nullptr && options_.problem.homotopy.StopRequested())
        return true;
      if (best == nullptr) {
        *error =
            "sweep: no solution at v = " + std::to_string(speeds_[previous]) +
            " to continue from";
        return false;
      }
      guess = best->trajectory;
      chain_source_[upward ? 0 : 1][i] = best->candidate.start;
    }
    if (!Candidate(WarmSpec(scheme, speeds_[i], options_.warm_start_relaxation),
                   &guess,
                   name,
                   error)) {
      return false;
    }
    if (options_.relaxed_warm_start &&
        !Candidate(WarmSpec(scheme,
                            speeds_[i],
                            options_.problem.homotopy.initial_relaxation),
                   &guess,
                   relaxed,
                   error)) {
      return false;
    }
  }
  return true;
}

bool SpeedSweep::NeighbourPass(int* solved, std::string* error) {
  const Scheme scheme = Scheme::kBackwardEuler;
  const size_t n = speeds_.size();
  // The bests at the start of the pass (later solves of the pass do not
  // feed it: every task of the pass is independent).
  std::vector<std::string> best_start(n);
  std::vector<Trajectory> best_trajectory(n);
  std::vector<char> usable(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const Outcome* best = Best(scheme, i);
    if (best == nullptr) continue;
    std::lock_guard<std::mutex> lock(mutex_);
    best_start[i] = best->candidate.start;
    best_trajectory[i] = best->trajectory;
    usable[i] = best->candidate.usable;
  }
  std::vector<ParallelTask> tasks;
  for (size_t i = 0; i < n; ++i) {
    for (int side : {-1, 1}) {
      if ((side < 0 && i == 0) || (side > 0 && i + 1 == n)) continue;
      const size_t j = i + side;
      if (!usable[j]) continue;
      // The chain that comes from that side already started from it.
      const int chain = side < 0 ? 0 : 1;
      const bool chain_ran = side < 0 ? options_.upward : options_.downward;
      if (chain_ran && chain_source_[chain][i] == best_start[j]) continue;
      const std::string start =
          (side < 0 ? "lower_" : "upper_") + best_start[j];
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (outcomes_.at(scheme)[i].count(start)) continue;
      }
      ++*solved;
      tasks.push_back([this, i, j, start, &best_trajectory](std::string* e) {
        return Candidate(WarmSpec(Scheme::kBackwardEuler,
                                  speeds_[i],
                                  options_.warm_start_relaxation),
                         &best_trajectory[j],
                         start,
                         e);
      });
    }
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    expected_ += *solved;
  }
  return RunInParallel(options_.jobs, tasks, error);
}

bool SpeedSweep::ReadSeeds(std::string* error) {
  if (options_.seed_sweep.empty()) return true;
  SpeedSweepResult seed_sweep;
  if (!ReadSpeedSweepFile(
          options_.seed_sweep + "/sweep.json", &seed_sweep, error)) {
    *error = "seed_sweep: " + *error;
    return false;
  }
  ModelDescription model;
  if (!FindModelDescription(options_.problem.model, &model)) {
    *error = "seed_sweep: unknown model " + options_.problem.model;
    return false;
  }
  for (const SpeedSweepPoint& point : seed_sweep.points) {
    if (!point.usable || std::count(options_.schemes.begin(),
                                    options_.schemes.end(),
                                    point.scheme) == 0) {
      continue;
    }
    const auto found =
        std::find_if(speeds_.begin(), speeds_.end(), [&point](double v) {
          return std::abs(v - point.speed) <= 1e-9;
        });
    if (found == speeds_.end()) continue;
    Seed seed;
    seed.scheme = point.scheme;
    seed.index = found - speeds_.begin();
    const std::string directory = options_.seed_sweep + "/" + point.directory;
    std::string reason;
    if (!ReadInitialGuess(
            directory, model, options_.problem.knots, &seed.guess, &reason)) {
      *error = "seed_sweep: " + directory + ": " + reason;
      return false;
    }
    seeds_.push_back(std::move(seed));
  }
  return true;
}

bool SpeedSweep::SeedStarts(std::string* error) {
  std::vector<ParallelTask> tasks;
  for (const Seed& seed : seeds_) {
    const auto add = [&](double relaxation, const char* name) {
      tasks.push_back([this, &seed, relaxation, name](std::string* e) {
        return Candidate(WarmSpec(seed.scheme, speeds_[seed.index], relaxation),
                         &seed.guess,
                         name,
                         e);
      });
    };
    add(options_.warm_start_relaxation, "seed");
    if (options_.relaxed_warm_start) {
      add(options_.problem.homotopy.initial_relaxation, "seed_relaxed");
    }
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    expected_ += static_cast<int>(tasks.size());
  }
  return RunInParallel(options_.jobs, tasks, error);
}

bool SpeedSweep::Run(SpeedSweepResult* result, std::string* error) {
  const size_t n = speeds_.size();
  for (Scheme scheme : {Scheme::kBackwardEuler, Scheme::kPartialTrapezoid}) {
    outcomes_[scheme].resize(n);
  }
  chain_source_[0].assign(n, "");
  chain_source_[1].assign(n, "");
  if (!ReadSeeds(error)) return false;
  const bool want_partial_trapezoid = std::count(options_.schemes.begin(),
                                                 options_.schemes.end(),
                                                 Scheme::kPartialTrapezoid) > 0;
  // Generic starts: at every speed with restarts, else where chains begin.
  std::vector<size_t> generic;
  for (size_t i = 0; i < n; ++i) {
    if (options_.restarts > 0 || (options_.upward && i == 0) ||
        (options_.downward && i + 1 == n)) {
      generic.push_back(i);
    }
  }
  const int per_chain_point = options_.relaxed_warm_start ? 2 : 1;
  const int chain_points = (options_.upward ? static_cast<int>(n) - 1 : 0) +
                           (options_.downward ? static_cast<int>(n) - 1 : 0);
  const bool al_first = options_.penalty_first_stage_starts &&
                        options_.problem.homotopy.method == "interior_point";
  expected_ = static_cast<int>(generic.size()) * (al_first ? 2 : 1) +
              per_chain_point * chain_points +
              (want_partial_trapezoid
                   ? static_cast<int>(n) * options_.partial_trapezoid_starts
                   : 0);

  std::vector<ParallelTask> tasks;
  // The generic start of speed i, its stage 0 by first_stage.
  const auto generic_start = [this](size_t i,
                                    const std::string& first_stage,
                                    const std::string& name) {
    return [this, i, first_stage, name](std::string* task_error) {
      ProblemSpec spec = PointSpec(Scheme::kBackwardEuler, speeds_[i]);
      if (options_.restarts > 0) spec.restarts = options_.restarts;
      spec.homotopy.first_stage = first_stage;
      return Candidate(spec, nullptr, name, task_error);
    };
  };
  const std::string own_first_stage = options_.problem.homotopy.first_stage;
  for (size_t i : generic) {
    tasks.push_back(generic_start(i, own_first_stage, "generic"));
    if (al_first) {
      tasks.push_back(generic_start(i, "augmented_lagrangian", kAlFirst));
    }
  }
  if (!RunInParallel(options_.jobs, tasks, error)) return false;
  if (!SeedStarts(error)) return false;

  tasks.clear();
  if (options_.upward) {
    tasks.push_back([this](std::string* e) { return Chain(true, e); });
  }
  if (options_.downward) {
    tasks.push_back([this](std::string* e) { return Chain(false, e); });
  }
  if (!RunInParallel(options_.jobs, tasks, error)) return false;
  for (int pass = 0; pass < options_.neighbour_passes; ++pass) {
    int solved = 0;
    if (!NeighbourPass(&solved, error)) return false;
    if (solved == 0) break;
  }

  if (want_partial_trapezoid) {
    // From the best partial_trapezoid_starts backward-Euler candidates of
    // the speed (usable ones first).
    tasks.clear();
    int planned = 0;
    for (size_t i = 0; i < n; ++i) {
      std::vector<const Outcome*> ranked;
      for (const auto& [start, outcome] :
           outcomes_.at(Scheme::kBackwardEuler)[i]) {
        ranked.push_back(&outcome);
      }
      std::sort(
          ranked.begin(), ranked.end(), [](const Outcome* a, const Outcome* b) {
            return IsBetter(*a, b);
          });
      std::vector<std::string> starts;
      for (const Outcome* outcome : ranked) {
        if (static_cast<int>(starts.size()) <
                options_.partial_trapezoid_starts &&
            (starts.empty() || outcome->candidate.usable)) {
          starts.push_back(outcome->candidate.start);
        }
      }
      for (const std::string& start : starts) {
        ++planned;
        tasks.push_back([this, i, start](std::string* task_error) {
          Trajectory guess;
          {
            std::lock_guard<std::mutex> lock(mutex_);
            guess =
                outcomes_.at(Scheme::kBackwardEuler)[i].at(start).trajectory;
          }
          const double relaxation =
              options_.problem.continuation_relaxation > 0.0
                  ? options_.problem.continuation_relaxation
                  : options_.warm_start_relaxation;
          return Candidate(
              WarmSpec(Scheme::kPartialTrapezoid, speeds_[i], relaxation),
              &guess,
              "from_" + start,
              task_error);
        });
      }
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      expected_ = done_ + planned;
    }
    if (!RunInParallel(options_.jobs, tasks, error)) return false;
  }

  result->problem = options_.problem.name;
  result->points.clear();
  for (Scheme scheme : options_.schemes) {
    for (size_t i = 0; i < n; ++i) {
      const Outcome* best = Best(scheme, i);
      if (best == nullptr) continue;
      SpeedSweepPoint point = best->details;
      point.solve_time_s = 0.0;
      for (const auto& [start, outcome] : outcomes_[scheme][i]) {
        point.candidates.push_back(outcome.candidate);
        point.solve_time_s += outcome.candidate.solve_time_s;
      }
      result->points.push_back(point);
    }
  }
  FindSweepTransitions(result);
  result->wall_time_s = SecondsSince(begin_);
  return true;
}

// The energetic error of the `scheme` point at `speed` with `gait`, as
// text ("-" without one).
std::string ErrorText(const SpeedSweepResult& result,
                      Scheme scheme,
                      double speed,
                      const std::string& gait) {
  for (const SpeedSweepPoint& point : result.points) {
    if (point.scheme == scheme && std::abs(point.speed - speed) < 1e-9 &&
        point.label == gait && std::isfinite(point.energetic_error)) {
      char text[32];
      std::snprintf(
          text, sizeof(text), "%.1f%%", 100.0 * point.energetic_error);
      return text;
    }
  }
  return "-";
}

// The wrong-gait penalty as text ("-" where there is no usable gait to
// compare with).
std::string PenaltyText(double penalty) {
  if (!std::isfinite(penalty)) return "-";
  char text[32];
  std::snprintf(text, sizeof(text), "%.3f", penalty);
  return text;
}

// A reference's grids, coarse to fine, with the change of its last grid and
// the extrapolation to the grid limit: "grids of v 0.750 swap_walking: 8
// 0.118107, 16 0.113114, 32 0.111571, 64 0.111193 (last -0.339 %); observed
// order 2.03 ...".
std::string ReferenceGridLine(const SpeedSweepReference& reference) {
  std::vector<GridLevel> levels;
  std::string text;
  char item[96];
  std::snprintf(item,
                sizeof(item),
                "grids of v %.3f %s:",
                reference.speed,
                reference.gait.c_str());
  text = item;
  for (const SweepReferenceGrid& grid : reference.grids) {
    GridLevel level;
    level.intervals_per_phase = grid.intervals_per_phase;
    level.substeps = grid.substeps;
    level.objective = grid.cost_of_transport;
    level.usable = grid.usable;
    levels.push_back(level);
    std::snprintf(item,
                  sizeof(item),
                  "%s %d %.6f%s",
                  levels.size() > 1 ? "," : "",
                  grid.intervals_per_phase,
                  grid.cost_of_transport,
                  grid.usable ? "" : " (not usable)");
    text += item;
  }
  const double last = levels.back().objective;
  const double before = levels[levels.size() - 2].objective;
  std::snprintf(
      item, sizeof(item), " (last %+.3f %%)", 100.0 * (last - before) / before);
  text += item;
  const std::string extrapolation =
      DescribeGridExtrapolation(ExtrapolateGrid(levels), "COT");
  if (!extrapolation.empty()) text += "; " + extrapolation;
  return text + "\n";
}

// The shooting rows (one per speed and prescribed gait) with the wrong-gait
// penalty and the energetic error of each scheme's point of that gait, then
// the ratio of the two schemes' errors at each speed where both exist.
void ReferenceTable(const SpeedSweepResult& result, std::ostringstream* table) {
  char line[512];
  std::snprintf(line,
                sizeof(line),
                "multiple-shooting reference (prescribed sequence)\n"
                "%-18s %6s %-6s %-9s %9s %8s %9s %9s %8s  %s\n",
                "method",
                "speed",
                "usable",
                "sequence",
                "COT",
                "penalty",
                "error_BE",
                "error_PT",
                "time_s",
                "from");
  *table << line;
  for (const SpeedSweepReference& reference : result.references) {
    std::snprintf(
        line,
        sizeof(line),
        "%-18s %6.3f %-6s %-9s %9.5f %8s %9s %9s %8.1f  %s%s%s%s%s%s\n",
        "multiple_shooting",
        reference.speed,
        reference.usable ? "yes" : "NO",
        reference.gait.c_str(),
        reference.cost_of_transport,
        PenaltyText(reference.penalty).c_str(),
        ErrorText(
            result, Scheme::kBackwardEuler, reference.speed, reference.gait)
            .c_str(),
        ErrorText(
            result, Scheme::kPartialTrapezoid, reference.speed, reference.gait)
            .c_str(),
        reference.time_s,
        reference.refined.empty() ? reference.message.c_str()
                                  : reference.refined.c_str(),
        reference.sequence_from.empty() ||
                reference.sequence_from == reference.refined
            ? ""
            : " with the sequence of ",
        reference.sequence_from == reference.refined
            ? ""
            : reference.sequence_from.c_str(),
        reference.phases_at_lower_bound.empty() ? "" : " (",
        reference.phases_at_lower_bound.c_str(),
        reference.phases_at_lower_bound.empty()
            ? ""
            : " at the lower bound of a phase's duration)");
    *table << line;
  }
  for (const SpeedSweepReference& reference : result.references) {
    if (reference.grids.size() > 1) *table << ReferenceGridLine(reference);
  }
  std::vector<double> ratios;
  for (const SpeedSweepPoint& be : result.points) {
    if (be.scheme != Scheme::kBackwardEuler || !(be.energetic_error > 0.0)) {
      continue;
    }
    for (const SpeedSweepPoint& pt : result.points) {
      if (pt.scheme == Scheme::kPartialTrapezoid &&
          std::abs(pt.speed - be.speed) < 1e-9 && pt.label == be.label &&
          std::isfinite(pt.energetic_error)) {
        ratios.push_back(pt.energetic_error / be.energetic_error);
        std::snprintf(line,
                      sizeof(line),
                      "energetic error PT / BE at v = %.3f (%s): %.2f\n",
                      be.speed,
                      be.label.c_str(),
                      ratios.back());
        *table << line;
      }
    }
  }
  if (ratios.size() > 1) {
    std::sort(ratios.begin(), ratios.end());
    const size_t n = ratios.size();
    const double median =
        n % 2 == 1 ? ratios[n / 2] : 0.5 * (ratios[n / 2 - 1] + ratios[n / 2]);
    std::snprintf(line,
                  sizeof(line),
                  "energetic error PT / BE: median %.2f over %zu speeds\n",
                  median,
                  n);
    *table << line;
  }
}

}  // namespace

void FindSweepTransitions(SpeedSweepResult* result) {
  result->transitions.clear();
  std::map<Scheme, std::vector<GaitAtSpeed>> by_scheme;
  for (const SpeedSweepPoint& point : result->points) {
    by_scheme[point.scheme].push_back(
        {point.speed, point.usable, point.label, point.flight_fraction});
  }
  for (const auto& [scheme, points] : by_scheme) {
    result->transitions[scheme] = FindGaitTransitions(points);
  }
}

bool RunSpeedSweep(const SpeedSweepOptions& options,
                   SpeedSweepResult* result,
                   std::string* error) {
  if (!options.problem.half_stride && !options.problem.full_stride) {
    *error = "sweep: " + options.problem.name +
             " is not a half- or full-stride gait problem (no "
             "half_stride.speed or full_stride.speed)";
    return false;
  }
  if (options.speeds.empty() || options.schemes.empty()) {
    *error = "sweep: no speeds or no schemes";
    return false;
  }
  if (!options.upward && !options.downward) {
    *error = "sweep: --directions: give up, down or both";
    return false;
  }
  if (!CheckShard(options.shard_index, options.shard_count, "sweep", error)) {
    return false;
  }
  std::vector<double> speeds = options.speeds;
  for (double speed : speeds) {
    if (!(speed > 0.0) || !std::isfinite(speed)) {
      *error = "sweep: speed " + std::to_string(speed) + " must be > 0";
      return false;
    }
  }
  std::sort(speeds.begin(), speeds.end());
  speeds.erase(std::unique(speeds.begin(),
                           speeds.end(),
                           [](double a, double b) { return b - a < 1e-9; }),
               speeds.end());
  size_t first = 0, last = 0;
  if (!ShardBlock(speeds.size(),
                  options.shard_index,
                  options.shard_count,
                  "sweep",
                  "speeds",
                  &first,
                  &last,
                  error)) {
    return false;
  }
  speeds = std::vector<double>(speeds.begin() + first, speeds.begin() + last);
  if (!MakeDirectories(options.output_dir, error)) return false;
  SpeedSweep sweep(options, speeds);
  if (!sweep.Run(result, error)) return false;
  return WriteFileAtomically(
      options.output_dir + "/" +
          PartFileName("sweep", options.shard_index, options.shard_count),
      SpeedSweepJson(*result),
      error);
}

bool MergeSpeedSweeps(const std::vector<std::string>& parts,
                      const std::string& output_dir,
                      SpeedSweepResult* result,
                      std::string* error) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  if (!FindPartFiles(parts, "sweep", "sweep --merge", &files, error)) {
    return false;
  }
  const fs::path output = fs::absolute(output_dir).lexically_normal();
  *result = SpeedSweepResult();
  std::map<std::pair<Scheme, long long>, SpeedSweepPoint> merged;
  for (const fs::path& file : files) {
    SpeedSweepResult part;
    if (!ReadSpeedSweepFile(file.string(), &part, error)) return false;
    if (!result->problem.empty() && part.problem != result->problem) {
      *error = "sweep --merge: " + file.string() + ": problem '" +
               part.problem + "', expected '" + result->problem + "'";
      return false;
    }
    result->problem = part.problem;
    result->wall_time_s += part.wall_time_s;
    const fs::path base = fs::absolute(file).parent_path();
    for (SpeedSweepPoint point : part.points) {
      const auto relative = [&](const std::string& directory) {
        return (base / directory)
            .lexically_normal()
            .lexically_relative(output)
            .string();
      };
      point.directory = relative(point.directory);
      point.energetic_error = NAN;  // references are not merged
      for (SweepCandidate& candidate : point.candidates) {
        candidate.directory = relative(candidate.directory);
      }
      const auto key = std::make_pair(
          point.scheme,
          static_cast<long long>(std::llround(point.speed * 1e9)));
      const auto found = merged.find(key);
      if (found == merged.end() || IsBetterPoint(point, found->second)) {
        merged[key] = point;
      }
    }
  }
  for (const auto& [key, point] : merged) result->points.push_back(point);
  FindSweepTransitions(result);
  return MakeDirectories(output_dir, error) &&
         WriteFileAtomically(
             output_dir + "/sweep.json", SpeedSweepJson(*result), error);
}

std::string SpeedSweepTable(const SpeedSweepResult& result) {
  std::ostringstream table;
  char line[256];
  std::snprintf(line,
                sizeof(line),
                "%-18s %6s %-6s %-15s %9s %7s %7s %7s %5s %8s  %s\n",
                "scheme",
                "speed",
                "usable",
                "gait",
                "COT",
                "stride",
                "DS",
                "flight",
                "humps",
                "time_s",
                "start");
  table << line;
  for (const SpeedSweepPoint& point : result.points) {
    std::snprintf(line,
                  sizeof(line),
                  "%-18s %6.3f %-6s %-15s %9.5f %7.3f %7.3f %7.3f %5d %8.1f  "
                  "%s\n",
                  ToString(point.scheme),
                  point.speed,
                  point.usable ? "yes" : "NO",
                  point.label.c_str(),
                  point.cost_of_transport,
                  point.stride_time,
                  point.double_support_fraction,
                  point.flight_fraction,
                  point.humps,
                  point.solve_time_s,
                  point.start.c_str());
    table << line;
  }
  for (const auto& [scheme, transitions] : result.transitions) {
    table << "transitions (" << ToString(scheme) << "):";
    if (transitions.empty()) table << " none";
    table << "\n";
    for (const GaitTransition& transition : transitions) {
      std::snprintf(
          line,
          sizeof(line),
          "  %s -> %s at v = %.3f (between %.3f and %.3f)%s\n",
          transition.from.c_str(),
          transition.to.c_str(),
          transition.speed,
          transition.speed_below,
          transition.speed_above,
          transition.flight_fraction_above > 0.0 &&
                  transition.flight_fraction_below == 0.0
              ? (transition.abrupt_flight ? ", flight appears abruptly"
                                          : ", flight grows gradually")
              : "");
      table << line;
    }
  }
  if (!result.references.empty()) ReferenceTable(result, &table);
  return table.str();
}

}  // namespace ceres_gait
