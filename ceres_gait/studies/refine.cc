// Refining a collocation result with the multiple-shooting reference
// (refine.h).
#include "ceres_gait/studies/refine.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <utility>

#include "ceres_gait/io/shooting_result_reader.h"
#include "ceres_gait/models/model_catalog.h"
#include "ceres_gait/shooting/solution_shape.h"
#include "ceres_gait/studies/refinement_file.h"

namespace ceres_gait {
namespace {

// |W_collocation - W_shooting| / W_shooting (refine.h).
double EnergeticError(double collocation, double shooting) {
  return std::abs(collocation - shooting) / std::abs(shooting);
}

// Makes `shooting` the refinement's solution: its row in the grids and the
// energetic error against it.
void AdoptGrid(ShootingSolution shooting,
               int substeps,
               Refinement* refinement) {
  refinement->shooting = std::move(shooting);
  refinement->grids.push_back(GridLevelOf(refinement->shooting, substeps));
  const double reference = refinement->shooting.objective;
  refinement->energetic_error =
      EnergeticError(refinement->collocation_objective, reference);
  refinement->resimulation_error.clear();
  if (!ResimulateShootingSolution(refinement->spec,
                                  refinement->shooting,
                                  ResimulationOptions(),
                                  &refinement->resimulation,
                                  &refinement->resimulation_error)) {
    refinement->resimulation = Resimulation();
  }
}

// A shooting result as the start of another sequence: its problem, its
// solution on uniform knots (four per node, at least 41) as the trajectory,
// and the collocation result it refined (file, objective), against which
// the new solve's energetic error is measured.
bool ReadShootingStart(const std::string& result_path,
                       CollocationResult* start,
                       std::string* error) {
  Refinement saved;
  ShootingOptions saved_options;
  if (!ReadRefinement(result_path, &saved, &saved_options, error)) {
    return false;
  }
  const std::string file = ResultJsonFile(result_path);
  const ShootingSolution& s = saved.shooting;
  ModelDescription model;
  FindModelDescription(saved.spec.model, &model);
  if (!CheckShootingSolutionShape(s,
                                  static_cast<int>(model.coordinates.size()),
                                  static_cast<int>(model.inputs.size()),
                                  error)) {
    *error = file + ": trajectory." + *error;
    return false;
  }
  start->file = saved.collocation_path;
  start->spec = saved.spec;
  start->objective = saved.collocation_objective;
  start->trajectory = ShootingTrajectoryOnKnots(
      saved.spec, s, std::max(41, 4 * static_cast<int>(s.t.size())));
  if (!start->trajectory.AllFinite()) {
    *error = file + ": trajectory: not finite";
    return false;
  }
  return true;
}

}  // namespace

Trajectory ShootingTrajectoryOnKnots(const ProblemSpec& spec,
                                     const ShootingSolution& solution,
                                     int num_knots) {
  ModelDescription model;
  FindModelDescription(spec.model, &model);
  const int nq = static_cast<int>(model.coordinates.size());
  const int nu = static_cast<int>(model.inputs.size());
  Trajectory trajectory(
      num_knots, nq, nu, static_cast<int>(model.contact_forces.size()));
  const std::vector<double>& t = solution.t;
  const int last_row = static_cast<int>(t.size()) - 1;
  const double h = (t.back() - t.front()) / (num_knots - 1);
  *trajectory.h() = h;
  // The row i with t_i <= time < t_i+1 (the last interval for the end), and
  // where time lies in it.
  const auto locate = [&](double time, int* row, double* fraction) {
    const auto after = std::upper_bound(t.begin(), t.end(), time);
    *row = std::clamp(static_cast<int>(after - t.begin()) - 1, 0, last_row - 1);
    *fraction =
        std::clamp((time - t[*row]) / (t[*row + 1] - t[*row]), 0.0, 1.0);
  };
  for (int k = 0; k < num_knots; ++k) {
    const double time = t.front() + k * h;
    int i = 0;
    double a = 0.0;
    locate(time, &i, &a);
    for (int j = 0; j < nq; ++j) {
      trajectory.q(k)[j] =
          (1 - a) * solution.q[i][j] + a * solution.q[i + 1][j];
      trajectory.qd(k)[j] =
          (1 - a) * solution.qd[i][j] + a * solution.qd[i + 1][j];
    }
    // tau(k) is held over (t_k-1, t_k]: the linear torque at its middle.
    locate(k == 0 ? time : time - 0.5 * h, &i, &a);
    for (int u = 0; u < nu; ++u) {
      trajectory.tau(k)[u] =
          (1 - a) * solution.tau[i][u] + a * solution.tau_end[i][u];
    }
  }
  return trajectory;
}

bool RefineCollocationResult(const std::string& result_path,
                             const ShootingOptions& options,
                             const std::string& sequence_text,
                             Refinement* refinement,
                             std::string* error) {
  const bool from_shooting = IsShootingResult(result_path);
  if (from_shooting && sequence_text.empty()) {
    *error = ResultJsonFile(result_path) +
             ": a multiple-shooting result starts another solve only with a "
             "prescribed sequence (--sequence)";
    return false;
  }
  CollocationResult collocation;
  if (from_shooting
          ? !ReadShootingStart(result_path, &collocation, error)
          : !ReadCollocationResult(result_path, &collocation, error)) {
    return false;
  }
  const std::string file =
      from_shooting ? ResultJsonFile(result_path) : collocation.file;
  const ProblemSpec& spec = collocation.spec;
  refinement->collocation_path = collocation.file;
  refinement->start_path = from_shooting ? file : std::string();
  refinement->spec = spec;
  refinement->collocation_objective = collocation.objective;
  refinement->sequence_text = sequence_text;
  const Trajectory& trajectory = collocation.trajectory;
  if (!sequence_text.empty()) {
    if (!ParseContactSequence(
            spec, sequence_text, options, &refinement->sequence, error)) {
      return false;
    }
    const double stride = (trajectory.num_knots() - 1) * trajectory.h_value();
    double given = 0.0, proportions = 0.0;
    int missing = 0;
    for (const ShootingPhase& phase : refinement->sequence) {
      if (phase.duration > 0.0) given += phase.duration;
      if (phase.duration < 0.0) proportions -= phase.duration;
      if (phase.duration == 0.0) ++missing;
    }
    for (ShootingPhase& phase : refinement->sequence) {
      if (proportions > 0.0) {
        phase.duration = std::abs(phase.duration) * stride / proportions;
      } else if (phase.duration == 0.0) {
        phase.duration = (stride - given) / missing;
      }
      if (!(phase.duration > 0.0)) {
        *error = file +
                 ": the prescribed sequence leaves no time for a phase "
                 "(stride time " +
                 std::to_string(stride) + ")";
        return false;
      }
    }
  } else if (!ContactSequenceOf(
                 spec, trajectory, options, &refinement->sequence, error)) {
    *error = file + ": " + *error;
    return false;
  }
  ShootingSolution shooting;
  if (!SolveMultipleShooting(
          spec, trajectory, refinement->sequence, options, &shooting, error)) {
    return false;
  }
  refinement->grids.clear();
  AdoptGrid(std::move(shooting), options.substeps, refinement);
  return true;
}

GridLevel GridLevelOf(const ShootingSolution& solution, int substeps) {
  GridLevel level;
  level.intervals_per_phase = solution.intervals_per_phase;
  level.substeps = substeps;
  level.objective = solution.objective;
  level.usable = solution.usable;
  level.max_violation = solution.max_violation;
  level.stationarity = solution.stationarity;
  level.outer_iterations = solution.outer_iterations;
  level.ceres_iterations = solution.ceres_iterations;
  level.time_s = solution.time_s;
  return level;
}

bool RefineOnFinerGrids(const std::vector<int>& intervals_per_phase,
                        const ShootingOptions& options,
                        Refinement* refinement,
                        std::string* error) {
  for (int intervals : intervals_per_phase) {
    if (options.StopRequested() || refinement->shooting.interrupted) break;
    ShootingOptions grid = options;
    grid.intervals_per_phase = intervals;
    ShootingSolution finer;
    if (!SolveMultipleShootingOnFinerGrid(
            refinement->spec, refinement->shooting, grid, &finer, error)) {
      return false;
    }
    AdoptGrid(std::move(finer), grid.substeps, refinement);
  }
  return true;
}

Refinement CheckpointOf(const Refinement& refinement,
                        const ShootingSolution& iterate) {
  Refinement checkpoint = refinement;
  checkpoint.shooting = iterate;
  checkpoint.resimulation = Resimulation();
  checkpoint.energetic_error =
      EnergeticError(refinement.collocation_objective, iterate.objective);
  checkpoint.resimulation_error =
      "a checkpoint of a solve in progress: not re-simulated";
  return checkpoint;
}

const char* ObjectiveName(const Refinement& refinement) {
  return refinement.spec.cost == "cost_of_transport" ? "COT" : "W";
}

std::string GridTable(const Refinement& refinement) {
  const char* what = ObjectiveName(refinement);
  std::ostringstream table;
  table << "| intervals | RK4 steps | " << what
        << " | change | usable | max violation | stationarity | outer / "
           "Ceres iterations | time |\n|---|---|---|---|---|---|---|---|---|\n";
  char line[256];
  for (size_t i = 0; i < refinement.grids.size(); ++i) {
    const GridLevel& level = refinement.grids[i];
    char change[32] = "-";
    if (i > 0) {
      const double previous = refinement.grids[i - 1].objective;
      std::snprintf(change,
                    sizeof(change),
                    "%+.3f %%",
                    100.0 * (level.objective - previous) / std::abs(previous));
    }
    std::snprintf(line,
                  sizeof(line),
                  "| %d | %d | %.6f | %s | %s | %.1e | %.1e | %d / %d | %.1f "
                  "s |\n",
                  level.intervals_per_phase,
                  level.substeps,
                  level.objective,
                  change,
                  level.usable ? "yes" : "no",
                  level.max_violation,
                  level.stationarity,
                  level.outer_iterations,
                  level.ceres_iterations,
                  level.time_s);
    table << line;
  }
  return table.str();
}

bool ParseContactSequence(const ProblemSpec& spec,
                          const std::string& text,
                          const ShootingOptions& options,
                          std::vector<ShootingPhase>* phases,
                          std::string* error) {
  phases->clear();
  if (!text.empty() && text[0] == '@') {
    CollocationResult other;
    if (!ReadCollocationResult(text.substr(1), &other, error)) return false;
    if (other.spec.model != spec.model) {
      *error = other.file + ": another model (" + other.spec.model + ")";
      return false;
    }
    if (!ContactSequenceOf(
            other.spec, other.trajectory, options, phases, error)) {
      *error = other.file + ": " + *error;
      return false;
    }
    // Proportions, scaled to the refined result's stride time.
    for (ShootingPhase& phase : *phases) phase.duration = -phase.duration;
    return true;
  }
  ModelDescription model;
  FindModelDescription(spec.model, &model);
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    const size_t colon = item.find(':');
    const std::string name = item.substr(0, colon);
    ShootingPhase phase;
    if (!ParseContactSet(model, name, &phase.closed)) {
      *error = "sequence '" + text + "': unknown phase '" + name + "' (" +
               ContactSetNames(model) + ")";
      return false;
    }
    if (colon != std::string::npos) {
      char* end = nullptr;
      phase.duration = std::strtod(item.c_str() + colon + 1, &end);
      if (*end != '\0' || !(phase.duration > 0.0)) {
        *error = "sequence '" + text + "': '" + item +
                 "' needs a duration > 0 after the colon";
        return false;
      }
    }
    phases->push_back(phase);
  }
  if (phases->empty()) {
    *error = "sequence '" + text + "': no phase";
    return false;
  }
  return true;
}

}  // namespace ceres_gait
