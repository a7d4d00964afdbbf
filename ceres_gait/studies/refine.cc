#include "ceres_gait/studies/refine.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "ceres_gait/io/atomic_file.h"
#include "ceres_gait/io/result_reader.h"
#include "ceres_gait/models/model_catalog.h"
#include "ceres_gait/models/model_dispatch.h"
#include "ceres_gait/models/model_parameters.h"
#include "ceres_gait/shooting/solution_shape.h"
#include "ceres_gait/solvers/constraint_set.h"
#include "ceres_gait/studies/grid_extrapolation.h"
#include "nlohmann/json.hpp"

namespace ceres_gait {
namespace {

using nlohmann::json;

std::string ResultFile(const std::string& path) {
  return path.size() > 5 && path.substr(path.size() - 5) == ".json"
             ? path
             : path + "/result.json";
}

// Reads and parses the JSON file `file`; false with a one-line *error naming
// the file when it cannot be read or is not JSON.
bool ReadJsonFile(const std::string& file, json* result, std::string* error) {
  std::ifstream stream(file);
  if (!stream) {
    *error = file + ": cannot be read";
    return false;
  }
  try {
    *result = json::parse(stream);
  } catch (const std::exception& parse_error) {
    *error = file + ": JSON: " + parse_error.what();
    return false;
  }
  return true;
}

json NumberOrNull(double value) {
  return std::isfinite(value) ? json(value) : json(nullptr);
}

// Total energy per sample, with the model of the spec.
std::vector<double> Energies(const ProblemSpec& spec,
                             const ShootingSolution& solution) {
  std::vector<double> energies;
  std::string error;
  const auto compute = [&](const auto& model) {
    constexpr int kN = std::decay_t<decltype(model)>::kNumCoordinates;
    for (size_t i = 0; i < solution.t.size(); ++i) {
      const Vec<double, kN> q = ConstVecMap<double, kN>(solution.q[i].data());
      const Vec<double, kN> qd = ConstVecMap<double, kN>(solution.qd[i].data());
      energies.push_back(model.KineticEnergy(q, qd) + model.PotentialEnergy(q));
    }
  };
  VisitModel(spec.model, [&](auto tag) {
    using Model = typename decltype(tag)::type;
    typename Model::Parameters p;
    ApplyParameterMap(spec.model_parameters, &p, &error);
    compute(Model(p));
  });
  return energies;
}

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

// {contact, value, t} of a held phase's lowest gap or force; null when the
// phase has no such foot.
json ContactValue(int contact, double value, double t) {
  if (contact < 0) return nullptr;
  return {{"contact", contact}, {"value", value}, {"t", t}};
}

// ExtrapolateGrid of the refinement's last three grids, or null.
json GridExtrapolationJson(const std::vector<GridLevel>& grids) {
  const GridExtrapolation e = ExtrapolateGrid(grids);
  if (!e.valid) return json(nullptr);
  return {
      {"intervals_per_phase", {e.intervals[0], e.intervals[1], e.intervals[2]}},
      {"order", e.order},
      {"limit", e.limit},
      {"finest_error", e.finest_error},
      {"previous_order",
       e.has_previous_order ? json(e.previous_order) : json(nullptr)},
      {"steady", e.steady}};
}

json ResimulationJson(const Refinement& refinement) {
  if (!refinement.resimulation_error.empty()) {
    return {{"error", refinement.resimulation_error}};
  }
  const Resimulation& r = refinement.resimulation;
  json phases = json::array();
  for (const ResimulatedPhase& phase : r.phases) {
    json events = json::array();
    for (const HybridEvent& event : phase.events) {
      events.push_back(
          {{"kind",
            event.kind == HybridEvent::Kind::kTouchdown ? "touchdown"
                                                        : "liftoff"},
           {"contact", event.contact},
           {"t", event.t}});
    }
    phases.push_back({{"start", phase.start},
                      {"duration", phase.duration},
                      {"deviation", phase.deviation},
                      {"expected_events", phase.expected_events},
                      {"matched_events", phase.matched_events},
                      {"max_event_offset", phase.max_event_offset},
                      {"unexpected_events", phase.unexpected_events},
                      {"extra_events", phase.extra_events},
                      {"events_at_end", phase.events_at_end},
                      {"grazed", phase.grazed},
                      {"events", events},
                      {"lowest_gap",
                       ContactValue(phase.lowest_gap_contact,
                                    phase.lowest_gap,
                                    phase.lowest_gap_time)},
                      {"lowest_normal_force",
                       ContactValue(phase.lowest_normal_force_contact,
                                    phase.lowest_normal_force,
                                    phase.lowest_normal_force_time)}});
  }
  return {{"sequence_reproduced", r.sequence_reproduced},
          {"reproduced_up_to_grazes", r.reproduced_up_to_grazes},
          {"max_deviation", r.max_deviation},
          {"max_event_offset", r.max_event_offset},
          {"extra_events", r.extra_events},
          {"events_at_end", r.events_at_end},
          {"max_penetration", r.max_penetration},
          {"max_pull", r.max_pull},
          {"max_friction_excess", r.max_friction_excess},
          {"summary", r.summary},
          {"phases", phases}};
}

}  // namespace

bool ReadCollocationResult(const std::string& result_path,
                           CollocationResult* result,
                           std::string* error) {
  const std::string file = ResultFile(result_path);
  json root;
  if (!ReadJsonFile(file, &root, error)) return false;
  if (!root.is_object() || !root.contains("problem") ||
      !root.contains("knots") || !root["knots"].is_number_integer()) {
    *error = file + ": not a collocation result (problem, knots missing)";
    return false;
  }
  if (root.value("method", json()) == "multiple_shooting") {
    *error = file + ": a multiple-shooting result, not a collocation result";
    return false;
  }
  result->file = file;
  if (!ParseProblemSpec(
          root["problem"].dump(), file + " problem", &result->spec, error)) {
    return false;
  }
  ModelDescription model;
  FindModelDescription(result->spec.model, &model);
  if (!ReadInitialGuess(
          file, model, root["knots"].get<int>(), &result->trajectory, error)) {
    return false;
  }
  const json& metrics = root.value("metrics", json::object());
  const char* objective_key = result->spec.cost == "cost_of_transport"
                                  ? "cost_of_transport"
                                  : "positive_work";
  if (!metrics.contains(objective_key) || !metrics[objective_key].is_number()) {
    *error = file + ": metrics." + objective_key + ": missing";
    return false;
  }
  result->objective = metrics[objective_key].get<double>();
  return true;
}

namespace {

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
  const std::string file = ResultFile(result_path);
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
    *error = ResultFile(result_path) +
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
      from_shooting ? ResultFile(result_path) : collocation.file;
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

namespace {

// ReadShootingResult on the parsed `root` of `file`.
bool ParseShootingResult(const std::string& file,
                         const json& root,
                         ProblemSpec* spec,
                         ShootingSolution* solution,
                         std::string* error) {
  if (!root.is_object() ||
      root.value("method", json()) != "multiple_shooting") {
    *error = file + ": not a multiple-shooting result (method)";
    return false;
  }
  if (!root.contains("problem")) {
    *error = file + ": problem: missing";
    return false;
  }
  if (!ParseProblemSpec(
          root["problem"].dump(), file + " problem", spec, error)) {
    return false;
  }
  const auto fail = [&](const std::string& field, const std::string& why) {
    *error = file + ": " + field + ": " + why;
    return false;
  };
  *solution = ShootingSolution();
  const json& shooting = root.value("shooting", json::object());
  if (!shooting.contains("intervals_per_phase") ||
      !shooting["intervals_per_phase"].is_number_integer() ||
      shooting["intervals_per_phase"].get<int>() < 1) {
    return fail("shooting.intervals_per_phase", "missing or < 1");
  }
  solution->intervals_per_phase = shooting["intervals_per_phase"].get<int>();
  // Results written before the spacing was recorded: uniform.
  const json& spacing = shooting.value("node_spacing", json("uniform"));
  if (!spacing.is_string() ||
      !ParseNodeSpacing(spacing.get<std::string>(), &solution->node_spacing)) {
    return fail("shooting.node_spacing", "must be uniform or cosine");
  }
  ModelDescription model;
  FindModelDescription(spec->model, &model);
  const json& phases = root.value("phases", json::array());
  if (!phases.is_array() || phases.empty()) return fail("phases", "missing");
  for (size_t p = 0; p < phases.size(); ++p) {
    const std::string field = "phases[" + std::to_string(p) + "]";
    const json& phase = phases[p];
    if (!phase.is_object() || !phase.contains("contacts") ||
        !phase["contacts"].is_array() || !phase.contains("duration") ||
        !phase["duration"].is_number() ||
        !(phase["duration"].get<double>() > 0.0)) {
      return fail(field, "needs contacts and a duration > 0");
    }
    ShootingPhase parsed;
    parsed.duration = phase["duration"].get<double>();
    for (const json& contact : phase["contacts"]) {
      const std::string name =
          contact.is_string() ? contact.get<std::string>() : std::string();
      const int found = IndexOf(model.contacts, name);
      if (found < 0) {
        std::string known;
        for (const std::string& foot : model.contacts) {
          known += (known.empty() ? "" : ", ") + foot;
        }
        return fail(field + ".contacts",
                    "unknown contact '" + name + "' (" + known + ")");
      }
      parsed.closed |= 1u << found;
    }
    solution->phases.push_back(parsed);
  }
  const json& trajectory = root.value("trajectory", json::object());
  const size_t rows =
      solution->phases.size() * solution->intervals_per_phase + 1;
  try {
    solution->t = trajectory.at("t").get<std::vector<double>>();
    solution->q = trajectory.at("q").get<std::vector<std::vector<double>>>();
    solution->qd = trajectory.at("qd").get<std::vector<std::vector<double>>>();
    solution->tau =
        trajectory.at("tau").get<std::vector<std::vector<double>>>();
    solution->tau_end =
        trajectory.at("tau_end").get<std::vector<std::vector<double>>>();
  } catch (const json::exception&) {
    return fail("trajectory",
                "needs t, q, qd, tau and tau_end as arrays of numbers");
  }
  for (const auto& [name, size] :
       {std::pair<const char*, size_t>{"t", solution->t.size()},
        {"q", solution->q.size()},
        {"qd", solution->qd.size()},
        {"tau", solution->tau.size()},
        {"tau_end", solution->tau_end.size()}}) {
    if (size != rows) {
      return fail(std::string("trajectory.") + name,
                  std::to_string(size) + " rows, the phases and grid need " +
                      std::to_string(rows));
    }
  }
  for (size_t k = 1; k < rows; ++k) {
    if (!(solution->t[k] > solution->t[k - 1])) {
      return fail("trajectory.t", "not increasing at row " + std::to_string(k));
    }
  }
  // What a continuation starts from (results written before these keys
  // existed have neither: a continuation then starts at zero multipliers).
  if (shooting.contains("penalty")) {
    if (!shooting["penalty"].is_number() ||
        !(shooting["penalty"].get<double>() >= 0.0)) {
      return fail("shooting.penalty", "not a number >= 0");
    }
    solution->penalty = shooting["penalty"].get<double>();
  }
  if (shooting.contains("multipliers")) {
    const json& blocks = shooting["multipliers"];
    if (!blocks.is_array()) return fail("shooting.multipliers", "not an array");
    for (size_t b = 0; b < blocks.size(); ++b) {
      const json& block = blocks[b];
      ShootingSolution::BlockMultipliers parsed;
      try {
        parsed.group = block.at("group").get<int>();
        parsed.node = block.at("node").get<int>();
        parsed.values = block.at("values").get<std::vector<double>>();
      } catch (const json::exception&) {
        return fail("shooting.multipliers[" + std::to_string(b) + "]",
                    "needs group, node and values (numbers)");
      }
      if (parsed.group < 0 || parsed.group >= kNumConstraintGroups) {
        return fail(
            "shooting.multipliers[" + std::to_string(b) + "].group",
            std::to_string(parsed.group) + " is not a constraint group");
      }
      solution->multipliers.push_back(std::move(parsed));
    }
  }
  // The outer loop's state of a checkpoint (null for a finished solve).
  if (shooting.contains("checkpoint") && !shooting["checkpoint"].is_null()) {
    const json& loop = shooting["checkpoint"];
    // A null violation or objective: before the first outer iteration.
    const auto number_or_infinity = [](const json& value) {
      return value.is_null() ? std::numeric_limits<double>::infinity()
                             : value.get<double>();
    };
    try {
      solution->loop.smoothing = loop.at("smoothing").get<double>();
      solution->loop.last_violation =
          number_or_infinity(loop.at("last_violation"));
      solution->loop.last_objective =
          number_or_infinity(loop.at("last_objective"));
      solution->loop.creeping = loop.at("creeping").get<int>();
      solution->smoothing_restarts = loop.at("smoothing_restarts").get<int>();
      solution->newton_steps = loop.at("newton_steps").get<int>();
      solution->outer_iterations = shooting.at("outer_iterations").get<int>();
      solution->ceres_iterations = shooting.at("ceres_iterations").get<int>();
    } catch (const json::exception&) {
      return fail("shooting.checkpoint",
                  "needs smoothing, last_violation, last_objective, creeping, "
                  "smoothing_restarts, newton_steps (numbers) and the "
                  "shooting's outer and Ceres iterations");
    }
    if (!(solution->loop.smoothing > 0.0) || solution->loop.creeping < 0) {
      return fail("shooting.checkpoint",
                  "needs smoothing > 0 and creeping >= 0");
    }
    solution->loop.in_progress = true;
  }
  return true;
}

}  // namespace

bool ReadShootingResult(const std::string& result_path,
                        ProblemSpec* spec,
                        ShootingSolution* solution,
                        std::string* error) {
  const std::string file = ResultFile(result_path);
  json root;
  return ReadJsonFile(file, &root, error) &&
         ParseShootingResult(file, root, spec, solution, error);
}

bool IsShootingResult(const std::string& result_path) {
  json root;
  std::string error;
  return ReadJsonFile(ResultFile(result_path), &root, &error) &&
         root.is_object() &&
         root.value("method", json()) == "multiple_shooting";
}

bool ReadRefinement(const std::string& result_path,
                    Refinement* refinement,
                    ShootingOptions* options,
                    std::string* error) {
  *refinement = Refinement();
  const std::string file = ResultFile(result_path);
  json root;
  if (!ReadJsonFile(file, &root, error) ||
      !ParseShootingResult(
          file, root, &refinement->spec, &refinement->shooting, error)) {
    return false;
  }
  const auto fail = [&](const std::string& field, const std::string& why) {
    *error = file + ": " + field + ": " + why;
    return false;
  };
  ShootingSolution& s = refinement->shooting;
  const json& metrics = root.value("metrics", json::object());
  const json& collocation = root.value("collocation", json::object());
  const json& shooting = root.value("shooting", json::object());
  try {
    s.objective = metrics.at("objective").get<double>();
    s.positive_work = metrics.at("positive_work").get<double>();
    s.max_violation = metrics.at("max_violation").get<double>();
    s.usable = root.at("usable").get<bool>();
    s.message = root.at("message").get<std::string>();
  } catch (const json::exception&) {
    return fail("metrics", "needs objective, positive_work and max_violation");
  }
  try {
    refinement->collocation_path = collocation.at("path").get<std::string>();
    refinement->collocation_objective =
        collocation.at("objective").get<double>();
    const json& sequence = collocation.value("sequence", json(nullptr));
    refinement->sequence_text =
        sequence.is_string() ? sequence.get<std::string>() : std::string();
    const json& start = shooting.value("start", json(nullptr));
    refinement->start_path =
        start.is_string() ? start.get<std::string>() : std::string();
  } catch (const json::exception&) {
    return fail("collocation", "needs path and objective");
  }
  refinement->sequence = s.phases;
  const char* const kShootingFields =
      "needs substeps, newton_iterations, interior_clearance, "
      "work_cost_per_stage, time_gauge and grids";
  try {
    options->substeps = shooting.at("substeps").get<int>();
    options->max_iterations_per_solve = shooting.value(
        "iterations_per_solve", options->max_iterations_per_solve);
    options->newton_iterations = shooting.at("newton_iterations").get<int>();
    options->interior_clearance = shooting.at("interior_clearance").get<bool>();
    options->end_contact_constraints =
        shooting.value("end_contact_constraints", false);
    options->work_cost_per_stage =
        shooting.at("work_cost_per_stage").get<bool>();
    // Results written before it was recorded were solved with the default.
    options->min_phase_duration = shooting.value(
        "min_phase_duration", ShootingOptions().min_phase_duration);
    if (!ParseTimeGauge(shooting.at("time_gauge").get<std::string>(),
                        &options->time_gauge)) {
      return fail("shooting.time_gauge", "must be auto, crossing or middle");
    }
    // Results written before grids recorded substeps: the file's.
    if (!GridLevelsFromJson(
            shooting.at("grids"), options->substeps, &refinement->grids)) {
      return fail("shooting", kShootingFields);
    }
  } catch (const json::exception&) {
    return fail("shooting", kShootingFields);
  }
  options->intervals_per_phase = s.intervals_per_phase;
  options->node_spacing = s.node_spacing;
  if (!options->IsValid(error)) {
    *error = file + ": shooting: " + *error;
    return false;
  }
  return true;
}

bool GridLevelsFromJson(const json& grids,
                        int default_substeps,
                        std::vector<GridLevel>* levels) {
  levels->clear();
  if (!grids.is_array()) return false;
  try {
    for (const json& grid : grids) {
      GridLevel level;
      level.intervals_per_phase = grid.at("intervals_per_phase").get<int>();
      level.substeps = grid.value("substeps", default_substeps);
      const json& objective = grid.at("objective");
      level.objective =
          objective.is_number() ? objective.get<double>() : std::nan("");
      level.usable = grid.at("usable").get<bool>();
      level.max_violation = grid.at("max_violation").get<double>();
      const json& stationarity = grid.value("stationarity", json(nullptr));
      level.stationarity =
          stationarity.is_number() ? stationarity.get<double>() : std::nan("");
      level.outer_iterations = grid.at("outer_iterations").get<int>();
      level.ceres_iterations = grid.at("ceres_iterations").get<int>();
      level.time_s = grid.at("time_s").get<double>();
      levels->push_back(level);
    }
  } catch (const json::exception&) {
    levels->clear();
    return false;
  }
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

std::string RefinementJson(const Refinement& refinement,
                           const ShootingOptions& options) {
  const ProblemSpec& spec = refinement.spec;
  const ShootingSolution& s = refinement.shooting;
  ModelDescription model;
  FindModelDescription(spec.model, &model);
  json root;
  root["method"] = "multiple_shooting";
  root["problem"] = json::parse(ProblemSpecToJson(spec));
  root["model"] = {{"name", spec.model},
                   {"coordinates", model.coordinates},
                   {"inputs", model.inputs},
                   {"contact_forces", model.contact_forces}};
  root["scheme"] = "multiple_shooting";
  root["knots"] = s.t.size();
  root["usable"] = s.usable;
  root["message"] = s.message;
  root["failed_constraint"] =
      s.usable ? json(nullptr) : json(s.worst_constraint);
  json metrics;
  metrics["positive_work"] = s.positive_work;
  metrics["cost_of_transport"] =
      spec.half_stride ? NumberOrNull(s.cost_of_transport) : json(nullptr);
  metrics["distance"] = s.distance;
  metrics["stride_time"] = s.total_duration;
  metrics["objective"] = NumberOrNull(s.objective);
  metrics["max_violation"] = s.max_violation;
  metrics["solve_time_s"] = s.time_s;
  metrics["ceres_iterations"] = s.ceres_iterations;
  root["metrics"] = metrics;
  json phases = json::array();
  for (const ShootingPhase& phase : s.phases) {
    json contacts = json::array();
    for (int c = 0; c < static_cast<int>(model.contact_forces.size()); ++c) {
      if (phase.closed >> c & 1u) {
        contacts.push_back(ContactName(spec, c));
      }
    }
    phases.push_back({{"contacts", contacts}, {"duration", phase.duration}});
  }
  root["phases"] = phases;
  root["collocation"] = {
      {"path", refinement.collocation_path},
      {"scheme", ToString(spec.scheme)},
      {"objective", refinement.collocation_objective},
      {"energetic_error", NumberOrNull(refinement.energetic_error)},
      {"sequence",
       refinement.sequence_text.empty() ? json(nullptr)
                                        : json(refinement.sequence_text)}};
  json grids = json::array();
  for (const GridLevel& level : refinement.grids) {
    grids.push_back({{"intervals_per_phase", level.intervals_per_phase},
                     {"substeps", level.substeps},
                     {"objective", NumberOrNull(level.objective)},
                     {"usable", level.usable},
                     {"max_violation", level.max_violation},
                     {"stationarity", NumberOrNull(level.stationarity)},
                     {"outer_iterations", level.outer_iterations},
                     {"ceres_iterations", level.ceres_iterations},
                     {"time_s", level.time_s}});
  }
  root["resimulation"] = ResimulationJson(refinement);
  json multipliers = json::array();
  for (const ShootingSolution::BlockMultipliers& block : s.multipliers) {
    multipliers.push_back({{"group", block.group},
                           {"node", block.node},
                           {"values", block.values}});
  }
  root["shooting"] = {
      {"intervals_per_phase", s.intervals_per_phase},
      {"node_spacing", ToString(s.node_spacing)},
      {"substeps", options.substeps},
      {"iterations_per_solve", options.max_iterations_per_solve},
      {"finer_grid_smoothing", options.finer_grid_smoothing},
      {"outer_iterations", s.outer_iterations},
      {"ceres_iterations", s.ceres_iterations},
      {"newton_iterations", options.newton_iterations},
      {"newton_steps", s.newton_steps},
      {"interior_clearance", options.interior_clearance},
      {"end_contact_constraints", options.end_contact_constraints},
      {"work_cost_per_stage", options.work_cost_per_stage},
      {"time_gauge", ToString(options.time_gauge)},
      {"time_gauge_applied", s.time_gauge},
      {"stationarity", NumberOrNull(s.stationarity)},
      {"start",
       refinement.start_path.empty() ? json(nullptr)
                                     : json(refinement.start_path)},
      {"min_phase_duration", options.min_phase_duration},
      {"phases_at_lower_bound",
       PhasesAtLowerBound(s.phases, options.min_phase_duration)},
      {"grids", grids},
      {"grid_extrapolation", GridExtrapolationJson(refinement.grids)},
      {"penalty", s.penalty},
      {"multipliers", multipliers},
      {"checkpoint",
       s.loop.in_progress
           ? json{{"smoothing", s.loop.smoothing},
                  {"last_violation", NumberOrNull(s.loop.last_violation)},
                  {"last_objective", NumberOrNull(s.loop.last_objective)},
                  {"creeping", s.loop.creeping},
                  {"smoothing_restarts", s.smoothing_restarts},
                  {"newton_steps", s.newton_steps}}
           : json(nullptr)}};
  const std::vector<double> energies = Energies(spec, s);
  root["trajectory"] = {{"t", s.t},
                        {"q", s.q},
                        {"qd", s.qd},
                        {"tau", s.tau},
                        {"tau_end", s.tau_end},
                        {"lambda", s.lambda},
                        {"energy", energies}};
  return root.dump(1) + "\n";
}

bool WriteRefinement(const Refinement& refinement,
                     const ShootingOptions& options,
                     const std::string& output_dir,
                     std::string* error) {
  std::error_code code;
  std::filesystem::create_directories(output_dir, code);
  if (code) {
    *error = output_dir + ": " + code.message();
    return false;
  }
  return WriteFileAtomically(
      output_dir + "/result.json", RefinementJson(refinement, options), error);
}

}  // namespace ceres_gait
