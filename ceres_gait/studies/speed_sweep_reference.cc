#include "ceres_gait/studies/speed_sweep_reference.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "ceres_gait/io/atomic_file.h"
#include "ceres_gait/studies/refine.h"
#include "ceres_gait/studies/refinement_file.h"
#include "ceres_gait/studies/run_in_parallel.h"
#include "ceres_gait/studies/speed_sweep_file.h"
#include "nlohmann/json.hpp"

namespace ceres_gait {
namespace {

// The gait whose sequence is given, not taken from the sweep: walking
// without double support, one foot landing as the other leaves.
constexpr char kSwapWalking[] = "swap_walking";
constexpr char kSwapWalkingSequence[] = "L,R";

// The collocation gait a reference of `gait` starts from and takes its
// sequence source from: a swap walk starts from a walk.
std::string CollocationGait(const std::string& gait) {
  return gait == kSwapWalking ? "walking" : gait;
}

std::string ReferenceDirectory(const std::string& gait, double speed) {
  char name[96];
  std::snprintf(name, sizeof(name), "shooting_%s/v%.4g", gait.c_str(), speed);
  return name;
}

// Whether `path` ends with the path components of `tail` after its leading
// ".." (a merged sweep names its points relative to itself, "../part/...").
bool EndsWithPath(const std::string& path, const std::string& tail) {
  std::vector<std::filesystem::path> a, b;
  for (const auto& part : std::filesystem::path(path).lexically_normal()) {
    a.push_back(part);
  }
  for (const auto& part : std::filesystem::path(tail).lexically_normal()) {
    if (!(b.empty() && (part == ".." || part == "."))) b.push_back(part);
  }
  return !b.empty() && b.size() <= a.size() &&
         std::equal(b.rbegin(), b.rend(), a.rbegin());
}

// The phases at the lower bound of their duration (PhasesAtLowerBound) by
// their contacts, e.g. "LR", "flight, flight": `names[p]` the name of phase
// p's closed set (ContactSetName; "" is a flight too).
std::string PhasesAtLowerBoundText(const std::vector<ShootingPhase>& phases,
                                   const std::vector<std::string>& names,
                                   double min_phase_duration) {
  std::string text;
  for (int p : PhasesAtLowerBound(phases, min_phase_duration)) {
    text += (text.empty() ? "" : ", ") +
            (names[p].empty() ? std::string("flight") : names[p]);
  }
  return text;
}

// The same of result.json's "phases" (each {"contacts", "duration"}).
std::string PhasesAtLowerBoundText(const nlohmann::json& written,
                                   double min_phase_duration) {
  std::vector<ShootingPhase> phases;
  std::vector<std::string> names;
  if (!written.is_array()) return "";
  for (const nlohmann::json& phase : written) {
    if (!phase.is_object() || !phase.contains("duration") ||
        !phase["duration"].is_number()) {
      return "";
    }
    phases.push_back({0u, phase["duration"].get<double>()});
    names.emplace_back();
    for (const nlohmann::json& contact :
         phase.value("contacts", nlohmann::json::array())) {
      if (contact.is_string()) names.back() += contact.get<std::string>();
    }
  }
  return PhasesAtLowerBoundText(phases, names, min_phase_duration);
}

// What an earlier refinement in a reference's directory is to this run.
enum class EarlierReference {
  kNone,        // none, or solved otherwise: solve it again
  kComplete,    // solved on every grid asked for: read back
  kToContinue,  // solved on the first grids asked for: continue it
};

// The solve time of all the grids.
double TotalTime(const std::vector<GridLevel>& levels) {
  double time_s = 0.0;
  for (const GridLevel& level : levels) time_s += level.time_s;
  return time_s;
}

// The grids of a refinement, as the sweep file keeps them.
std::vector<SweepReferenceGrid> ReferenceGrids(
    const std::vector<GridLevel>& levels) {
  std::vector<SweepReferenceGrid> grids;
  for (const GridLevel& level : levels) {
    grids.push_back({level.intervals_per_phase,
                     level.substeps,
                     level.objective,
                     level.usable});
  }
  return grids;
}

// Reads an earlier refinement in `directory` into *reference when it was
// written by multiple shooting on the grids `chain` (intervals per phase,
// coarse to fine; kToContinue when on the first of them only; read back as
// well when solved on finer grids after them), with the same iterations per
// inner
// solve (ShootingOptions::max_iterations_per_solve; solved again when not
// recorded), node spacing (uniform when not recorded), substeps, Newton
// steps (ShootingOptions::newton_iterations; none when not recorded),
// clearance (ShootingOptions::interior_clearance; at the nodes only when
// not recorded), end-state contacts
// (ShootingOptions::end_contact_constraints; off when not recorded), work
// cost (ShootingOptions::work_cost_per_stage; one
// residual per interval when not recorded) and time gauge
// (ShootingOptions::time_gauge; the legs' crossing when not recorded) and
// lower bound of a phase's duration (ShootingOptions::min_phase_duration;
// the default when not recorded), from
// the same collocation result (reference->refined) and with the same
// prescribed sequence (reference->sequence_from), by the same optimiser
// (ShootingOptions::method; the augmented Lagrangian when not recorded) and
// not interrupted. A refinement that does not record its sequence is solved
// again, and so is one whose fields have the wrong JSON type
// (ReadEarlierReference).
EarlierReference ReadEarlierReferenceFields(const std::string& directory,
                                            const ShootingOptions& options,
                                            const std::vector<int>& chain,
                                            SpeedSweepReference* reference) {
  std::ifstream file(directory + "/result.json");
  if (!file) return EarlierReference::kNone;
  const nlohmann::json result = nlohmann::json::parse(file, nullptr, false);
  if (result.is_discarded() || !result.is_object() ||
      result.value("method", "") != "multiple_shooting") {
    return EarlierReference::kNone;
  }
  const nlohmann::json shooting = result.value("shooting", nlohmann::json());
  const nlohmann::json metrics = result.value("metrics", nlohmann::json());
  if (!shooting.is_object() || !metrics.is_object()) {
    return EarlierReference::kNone;
  }
  // The grids solved, coarse to fine (a result that records none: its own
  // grid). One chain must start the other: a result on finer grids than
  // asked for is read back too (not overwritten by the coarser solve).
  std::vector<GridLevel> levels;
  std::vector<int> recorded;
  if (!shooting.contains("grids")) {
    recorded.push_back(shooting.value("intervals_per_phase", -1));
  } else if (!GridLevelsFromJson(
                 shooting["grids"], options.substeps, &levels)) {
    return EarlierReference::kNone;
  }
  for (const GridLevel& level : levels) {
    recorded.push_back(level.intervals_per_phase);
  }
  const size_t common = std::min(recorded.size(), chain.size());
  if (!std::equal(recorded.begin(), recorded.begin() + common, chain.begin()) ||
      shooting.value("substeps", -1) != options.substeps ||
      shooting.value("iterations_per_solve", -1) !=
          options.max_iterations_per_solve ||
      shooting.value("node_spacing", "uniform") !=
          ToString(options.node_spacing) ||
      shooting.value("newton_iterations", 0) != options.newton_iterations ||
      shooting.value("interior_clearance", false) !=
          options.interior_clearance ||
      shooting.value("end_contact_constraints", false) !=
          options.end_contact_constraints ||
      shooting.value("work_cost_per_stage", false) !=
          options.work_cost_per_stage ||
      shooting.value("time_gauge", "crossing") !=
          ToString(options.time_gauge) ||
      shooting.value("min_phase_duration",
                     ShootingOptions().min_phase_duration) !=
          options.min_phase_duration ||
      result.value("interrupted", false) ||
      shooting.value("optimizer", "augmented_lagrangian") != options.method ||
      !metrics.contains("cost_of_transport") ||
      !metrics["cost_of_transport"].is_number() || !result.contains("usable") ||
      !result["usable"].is_boolean()) {
    return EarlierReference::kNone;
  }
  const nlohmann::json collocation =
      result.value("collocation", nlohmann::json());
  if (!collocation.is_object() || !collocation.contains("path") ||
      !collocation["path"].is_string() ||
      !EndsWithPath(collocation["path"].get<std::string>(),
                    reference->refined + "/result.json")) {
    return EarlierReference::kNone;
  }
  // The prescribed sequence: its own (null), the swap walk's, or "@" + the
  // source point.
  const nlohmann::json sequence =
      collocation.value("sequence", nlohmann::json());
  const bool own = reference->sequence_from == reference->refined;
  if (reference->gait == kSwapWalking) {
    if (sequence != kSwapWalkingSequence) return EarlierReference::kNone;
  } else if (own ? !sequence.is_null()
                 : !(sequence.is_string() &&
                     sequence.get<std::string>().rfind('@', 0) == 0 &&
                     EndsWithPath(sequence.get<std::string>().substr(1),
                                  reference->sequence_from))) {
    return EarlierReference::kNone;
  }
  if (recorded.size() < chain.size()) return EarlierReference::kToContinue;
  reference->usable = result["usable"].get<bool>();
  reference->message = result.value("message", "");
  reference->cost_of_transport = metrics["cost_of_transport"].get<double>();
  reference->grids = ReferenceGrids(levels);
  reference->time_s =
      levels.empty() ? metrics.value("solve_time_s", 0.0) : TotalTime(levels);
  const nlohmann::json resimulation =
      result.value("resimulation", nlohmann::json());
  // (A result written before grazes were told apart has no verdict.)
  if (resimulation.is_object() &&
      resimulation.contains("reproduced_up_to_grazes")) {
    reference->resimulation = ResimulationVerdict(
        resimulation.value("sequence_reproduced", false),
        resimulation.value("reproduced_up_to_grazes", false),
        resimulation.value("max_penetration", 0.0));
  }
  reference->phases_at_lower_bound = PhasesAtLowerBoundText(
      result.value("phases", nlohmann::json()),
      shooting.value("min_phase_duration", options.min_phase_duration));
  reference->reused = true;
  return EarlierReference::kComplete;
}

// ReadEarlierReferenceFields; kNone for a result.json whose fields have
// another JSON type than they should (a file edited by hand, say).
EarlierReference ReadEarlierReference(const std::string& directory,
                                      const ShootingOptions& options,
                                      const std::vector<int>& chain,
                                      SpeedSweepReference* reference) {
  try {
    return ReadEarlierReferenceFields(directory, options, chain, reference);
  } catch (const nlohmann::json::exception&) {
    // What the caller set; nothing read from the file.
    SpeedSweepReference fresh;
    fresh.speed = reference->speed;
    fresh.gait = reference->gait;
    fresh.directory = reference->directory;
    fresh.refined = reference->refined;
    fresh.sequence_from = reference->sequence_from;
    *reference = fresh;
    return EarlierReference::kNone;
  }
}

// The sequence RefineCollocationResult is given for `reference`: empty for
// the refined point's own, the swap walk's, else "@" and the source point's
// directory.
std::string SequenceText(const std::string& sweep_dir,
                         const SpeedSweepReference& reference) {
  if (reference.gait == kSwapWalking) return kSwapWalkingSequence;
  return reference.sequence_from == reference.refined
             ? std::string()
             : "@" + sweep_dir + "/" + reference.sequence_from;
}

// Refines reference->refined with the sequence of reference->sequence_from
// (its own when the two are the same) on the grids `chain` (the first is
// options.intervals_per_phase) into reference->directory, each grid from
// the one before (RefineOnFinerGrids) and written as soon as it is solved,
// so that a run stopped in between continues from there; with
// `continue_saved`, from the result saved there on the first grids of the
// chain. A solve ended by options.stop_requested is written only when it is
// the first grid (marked interrupted, which a rerun solves again); a later
// grid's is not, so that a rerun continues from the grid before. False only
// on an I/O failure.
bool RefineOne(const std::string& sweep_dir,
               const ShootingOptions& options,
               const std::vector<int>& chain,
               bool continue_saved,
               bool progress,
               SpeedSweepReference* reference,
               std::string* error) {
  const std::string output_dir = sweep_dir + "/" + reference->directory;
  Refinement refinement;
  std::string refine_error;
  if (continue_saved) {
    ShootingOptions saved;
    if (!ReadRefinement(output_dir, &refinement, &saved, &refine_error)) {
      reference->message = refine_error;
      return true;
    }
  } else {
    if (!RefineCollocationResult(sweep_dir + "/" + reference->refined,
                                 options,
                                 SequenceText(sweep_dir, *reference),
                                 &refinement,
                                 &refine_error)) {
      reference->message = refine_error;
      return true;
    }
    if (!WriteRefinement(refinement, options, output_dir, error)) return false;
  }
  for (size_t g = refinement.grids.size(); g < chain.size(); ++g) {
    if (refinement.shooting.interrupted || options.StopRequested()) break;
    if (!RefineOnFinerGrids({chain[g]}, options, &refinement, &refine_error)) {
      reference->message = refine_error;
      return true;
    }
    if (refinement.shooting.interrupted) break;
    if (!WriteRefinement(refinement, options, output_dir, error)) return false;
    if (progress) {
      const GridLevel& level = refinement.grids.back();
      std::fprintf(stderr,
                   "[grid] v %.3f %s: %d intervals per phase, COT %.6f, %s "
                   "(%.1f s)\n",
                   reference->speed,
                   reference->gait.c_str(),
                   level.intervals_per_phase,
                   level.objective,
                   level.usable ? "usable" : "NOT usable",
                   level.time_s);
    }
  }
  const ShootingSolution& shooting = refinement.shooting;
  std::vector<std::string> names;
  for (const ShootingPhase& phase : shooting.phases) {
    names.push_back(ContactSetName(refinement.spec, phase.closed));
  }
  reference->phases_at_lower_bound = PhasesAtLowerBoundText(
      shooting.phases, names, options.min_phase_duration);
  reference->usable = shooting.usable;
  reference->message = shooting.message;
  reference->cost_of_transport = shooting.cost_of_transport;
  reference->grids = ReferenceGrids(refinement.grids);
  reference->time_s = TotalTime(refinement.grids);
  reference->resimulation =
      refinement.resimulation_error.empty()
          ? ResimulationVerdict(refinement.resimulation.sequence_reproduced,
                                refinement.resimulation.reproduced_up_to_grazes,
                                refinement.resimulation.max_penetration)
          : "";
  return true;
}

}  // namespace

const std::vector<std::string>& ReferenceGaits() {
  static const std::vector<std::string> gaits = {
      "walking", "running", kSwapWalking};
  return gaits;
}

int SequenceSource(const std::vector<SpeedSweepPoint>& points,
                   const std::string& gait) {
  // Walking: the lowest speed; otherwise (running) the highest.
  const bool lowest = gait == "walking";
  int found = -1;
  for (size_t i = 0; i < points.size(); ++i) {
    const SpeedSweepPoint& point = points[i];
    if (!point.usable || point.label != gait) continue;
    if (found < 0) {
      found = static_cast<int>(i);
      continue;
    }
    const SpeedSweepPoint& best = points[found];
    const bool same_speed = std::abs(point.speed - best.speed) < 1e-9;
    if (same_speed
            ? point.scheme == Scheme::kPartialTrapezoid
            : (lowest ? point.speed < best.speed : point.speed > best.speed)) {
      found = static_cast<int>(i);
    }
  }
  return found;
}

RefinementStart StartToRefine(const std::vector<SpeedSweepPoint>& points,
                              double speed,
                              const std::string& gait) {
  const auto at_speed = [&](const SpeedSweepPoint& point) {
    return std::abs(point.speed - speed) < 1e-9;
  };
  // A usable candidate of the gait: partial trapezoid first, then lower COT.
  bool best_is_pt = false;
  const SweepCandidate* best = nullptr;
  for (const SpeedSweepPoint& point : points) {
    if (!at_speed(point)) continue;
    const bool is_pt = point.scheme == Scheme::kPartialTrapezoid;
    for (const SweepCandidate& candidate : point.candidates) {
      if (!candidate.usable || candidate.label != gait) continue;
      if (best == nullptr || (is_pt && !best_is_pt) ||
          (is_pt == best_is_pt &&
           candidate.cost_of_transport < best->cost_of_transport)) {
        best = &candidate;
        best_is_pt = is_pt;
      }
    }
  }
  if (best != nullptr) return {best->directory, best->label};
  // Else the usable point: partial trapezoid first.
  const SpeedSweepPoint* found = nullptr;
  for (const SpeedSweepPoint& point : points) {
    if (!at_speed(point) || !point.usable) continue;
    if (found == nullptr || point.scheme == Scheme::kPartialTrapezoid) {
      found = &point;
    }
  }
  if (found != nullptr) return {found->directory, found->label};
  return {};
}

void CompareWithReferences(SpeedSweepResult* result) {
  const auto same_speed = [](double a, double b) {
    return std::abs(a - b) < 1e-9;
  };
  const auto usable_cot = [](const SpeedSweepReference& reference) {
    return reference.usable && reference.cost_of_transport > 0.0;
  };
  // The penalty compares gaits, so it needs at least two usable ones at the
  // speed: against itself alone a gait would show 1, "the better gait",
  // whatever the other gait would cost.
  for (SpeedSweepReference& reference : result->references) {
    double lowest = HUGE_VAL;
    int num_usable = 0;
    for (const SpeedSweepReference& other : result->references) {
      if (same_speed(other.speed, reference.speed) && usable_cot(other)) {
        lowest = std::min(lowest, other.cost_of_transport);
        ++num_usable;
      }
    }
    reference.penalty = usable_cot(reference) && num_usable >= 2
                            ? reference.cost_of_transport / lowest
                            : NAN;
  }
  for (SpeedSweepPoint& point : result->points) {
    point.energetic_error = NAN;
    for (const SpeedSweepReference& reference : result->references) {
      if (same_speed(reference.speed, point.speed) &&
          reference.gait == point.label && usable_cot(reference) &&
          point.usable) {
        point.energetic_error =
            std::abs(point.cost_of_transport - reference.cost_of_transport) /
            reference.cost_of_transport;
      }
    }
  }
}

bool RefineSpeedSweep(const std::string& sweep_dir,
                      const ShootingOptions& options,
                      SpeedSweepResult* result,
                      std::string* error,
                      bool progress,
                      int jobs,
                      const std::vector<int>& finer_intervals) {
  std::vector<int> chain = {options.intervals_per_phase};
  for (int intervals : finer_intervals) {
    if (intervals <= chain.back() || intervals % chain.back() != 0) {
      *error = "finer grid of " + std::to_string(intervals) +
               " intervals per phase: not a multiple of the grid before (" +
               std::to_string(chain.back()) + ") larger than it";
      return false;
    }
    chain.push_back(intervals);
  }
  const std::string sweep_file = sweep_dir + "/sweep.json";
  if (!ReadSpeedSweepFile(sweep_file, result, error)) return false;
  std::vector<double> speeds;
  for (const SpeedSweepPoint& point : result->points) {
    if (std::none_of(speeds.begin(), speeds.end(), [&](double speed) {
          return std::abs(speed - point.speed) < 1e-9;
        })) {
      speeds.push_back(point.speed);
    }
  }
  std::sort(speeds.begin(), speeds.end());
  const auto report = [&](const SpeedSweepReference& reference) {
    if (!progress) return;
    // One fprintf per line: lines of parallel refinements do not interleave.
    std::fprintf(stderr,
                 "[reference] v %.3f %-8s %s COT = %.5f (%.1f s%s, from "
                 "%s, sequence of %s%s%s%s%s%s)%s%s\n",
                 reference.speed,
                 reference.gait.c_str(),
                 reference.usable ? "usable    " : "NOT usable",
                 reference.cost_of_transport,
                 reference.time_s,
                 reference.reused ? ", reused" : "",
                 reference.refined.c_str(),
                 reference.sequence_from.c_str(),
                 reference.resimulation.empty() ? "" : ", re-simulated: ",
                 reference.resimulation.c_str(),
                 reference.phases_at_lower_bound.empty() ? "" : ", ",
                 reference.phases_at_lower_bound.c_str(),
                 reference.phases_at_lower_bound.empty()
                     ? ""
                     : " at the lower bound of a phase's duration",
                 reference.usable ? "" : ": ",
                 reference.usable ? "" : reference.message.c_str());
  };
  // Each refinement keeps options.num_threads, whatever `jobs`: a share of
  // them changes the results (Ceres sums in another order).
  const ShootingOptions& per_job = options;
  // Every (speed, gait) in table order. Those with a start and no earlier
  // result to read back become tasks, solved afterwards `jobs` at a time.
  result->references.clear();
  std::vector<ParallelTask> tasks;
  for (double speed : speeds) {
    for (const std::string& gait : ReferenceGaits()) {
      SpeedSweepReference reference;
      reference.speed = speed;
      reference.gait = gait;
      reference.directory = ReferenceDirectory(gait, speed);
      const std::string like = CollocationGait(gait);
      const RefinementStart start = StartToRefine(result->points, speed, like);
      const int source = SequenceSource(result->points, like);
      bool solve = false;
      EarlierReference earlier = EarlierReference::kNone;
      if (start.directory.empty()) {
        reference.message = "no usable collocation result to refine";
      } else if (source < 0 && gait != kSwapWalking) {
        reference.message = "the sweep has no usable " + like + " gait";
      } else {
        reference.refined = start.directory;
        reference.sequence_from = gait == kSwapWalking ? kSwapWalkingSequence
                                  : start.label == gait
                                      ? reference.refined
                                      : result->points[source].directory;
        earlier = ReadEarlierReference(
            sweep_dir + "/" + reference.directory, options, chain, &reference);
        solve = earlier != EarlierReference::kComplete;
      }
      if (solve) {
        const size_t i = result->references.size();
        const bool continue_saved = earlier == EarlierReference::kToContinue;
        tasks.push_back([&, i, continue_saved](std::string* task_error) {
          SpeedSweepReference* solved = &result->references[i];
          if (options.StopRequested()) {
            solved->message = "interrupted before it started";
            return true;
          }
          if (!RefineOne(sweep_dir,
                         per_job,
                         chain,
                         continue_saved,
                         progress,
                         solved,
                         task_error)) {
            return false;
          }
          report(*solved);
          return true;
        });
      } else {
        report(reference);
      }
      result->references.push_back(reference);
    }
  }
  if (!RunInParallel(jobs, tasks, error)) return false;
  CompareWithReferences(result);
  return WriteFileAtomically(sweep_file, SpeedSweepJson(*result), error);
}

}  // namespace ceres_gait
