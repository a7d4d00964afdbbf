// The files of a refinement (refinement_file.h).
#include "ceres_gait/studies/refinement_file.h"

#include <cmath>
#include <filesystem>
#include <string>
#include <system_error>
#include <type_traits>
#include <vector>

#include "ceres_gait/io/atomic_file.h"
#include "ceres_gait/io/provenance.h"
#include "ceres_gait/io/result_reader.h"
#include "ceres_gait/models/model_catalog.h"
#include "ceres_gait/models/model_dispatch.h"
#include "ceres_gait/models/model_parameters.h"
#include "ceres_gait/studies/grid_extrapolation.h"

namespace ceres_gait {
namespace {

using nlohmann::json;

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
  const std::string file = ResultJsonFile(result_path);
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

bool ReadRefinement(const std::string& result_path,
                    Refinement* refinement,
                    ShootingOptions* options,
                    std::string* error) {
  *refinement = Refinement();
  const std::string file = ResultJsonFile(result_path);
  json root;
  if (!ReadJsonFile(file, &root, error) ||
      !ParseShootingResult(
          file, root, &refinement->spec, &refinement->shooting, error)) {
    return false;
  }
  const FieldError fail(file, error);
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
  const json interrupted = root.value("interrupted", json(false));
  if (!interrupted.is_boolean()) return fail("interrupted", "not a boolean");
  s.interrupted = interrupted.get<bool>();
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
    // Results written before it was recorded were solved by the default.
    options->method =
        shooting.value("optimizer", std::string("augmented_lagrangian"));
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

namespace {

// The phases of a shooting result: the names of the closed contacts and the
// duration of each.
json PhasesJson(const ProblemSpec& spec,
                const std::vector<ShootingPhase>& shooting_phases) {
  ModelDescription model;
  FindModelDescription(spec.model, &model);
  json phases = json::array();
  for (const ShootingPhase& phase : shooting_phases) {
    json contacts = json::array();
    for (int c = 0; c < static_cast<int>(model.contact_forces.size()); ++c) {
      if (phase.closed >> c & 1u) {
        contacts.push_back(ContactName(spec, c));
      }
    }
    phases.push_back({{"contacts", contacts}, {"duration", phase.duration}});
  }
  return phases;
}

// The shooting object of a shooting result: the grid, the options that
// change the problem, the grids solved, and what a continuation starts from.
json ShootingJson(const Refinement& refinement,
                  const ShootingOptions& options) {
  const ShootingSolution& s = refinement.shooting;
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
  json multipliers = json::array();
  for (const ShootingSolution::BlockMultipliers& block : s.multipliers) {
    multipliers.push_back({{"group", block.group},
                           {"node", block.node},
                           {"values", block.values}});
  }
  return {{"intervals_per_phase", s.intervals_per_phase},
          {"node_spacing", ToString(s.node_spacing)},
          {"substeps", options.substeps},
          {"iterations_per_solve", options.max_iterations_per_solve},
          {"finer_grid_smoothing", options.finer_grid_smoothing},
          {"outer_iterations", s.outer_iterations},
          {"ceres_iterations", s.ceres_iterations},
          {"optimizer", options.method},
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
}

}  // namespace

std::string RefinementJson(const Refinement& refinement,
                           const ShootingOptions& options) {
  const ProblemSpec& spec = refinement.spec;
  const ShootingSolution& s = refinement.shooting;
  ModelDescription model;
  FindModelDescription(spec.model, &model);
  json root;
  AddProvenance(&root);
  root["method"] = "multiple_shooting";
  root["problem"] = json::parse(ProblemSpecToJson(spec));
  root["model"] = {{"name", spec.model},
                   {"coordinates", model.coordinates},
                   {"inputs", model.inputs},
                   {"contact_forces", model.contact_forces}};
  root["scheme"] = "multiple_shooting";
  root["knots"] = s.t.size();
  root["usable"] = s.usable;
  if (s.interrupted) root["interrupted"] = true;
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
  root["phases"] = PhasesJson(spec, s.phases);
  root["collocation"] = {
      {"path", refinement.collocation_path},
      {"scheme", ToString(spec.scheme)},
      {"objective", refinement.collocation_objective},
      {"energetic_error", NumberOrNull(refinement.energetic_error)},
      {"sequence",
       refinement.sequence_text.empty() ? json(nullptr)
                                        : json(refinement.sequence_text)}};
  root["resimulation"] = ResimulationJson(refinement);
  root["shooting"] = ShootingJson(refinement, options);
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
