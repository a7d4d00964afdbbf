// Reading a shooting result.json back (shooting_result_reader.h).
#include "ceres_gait/io/shooting_result_reader.h"

#include <fstream>
#include <limits>
#include <utility>
#include <vector>

#include "ceres_gait/io/provenance.h"
#include "ceres_gait/models/model_catalog.h"
#include "ceres_gait/shooting/node_spacing.h"
#include "ceres_gait/solvers/constraint_set.h"

namespace ceres_gait {
namespace {

using nlohmann::json;

// The grid of the solution: intervals_per_phase and node_spacing of the
// file's shooting object.
bool ParseGrid(const json& shooting,
               const FieldError& fail,
               ShootingSolution* solution) {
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
  return true;
}

// The phases: their closed contacts, by the names of `spec`'s model, and
// durations.
bool ParsePhases(const ProblemSpec& spec,
                 const json& phases,
                 const FieldError& fail,
                 ShootingSolution* solution) {
  ModelDescription model;
  FindModelDescription(spec.model, &model);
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
  return true;
}

// The nodes' times, states and torques: one row per node of the phases and
// grid already parsed, plus the end of the stride, in increasing time.
bool ParseTrajectory(const json& trajectory,
                     const FieldError& fail,
                     ShootingSolution* solution) {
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
  return true;
}

// What a continuation starts from: the penalty and the multipliers (results
// written before these keys existed have neither: a continuation then
// starts at zero multipliers).
bool ParseContinuation(const json& shooting,
                       const FieldError& fail,
                       ShootingSolution* solution) {
  if (shooting.contains("penalty")) {
    if (!shooting["penalty"].is_number() ||
        !(shooting["penalty"].get<double>() >= 0.0)) {
      return fail("shooting.penalty", "not a number >= 0");
    }
    solution->penalty = shooting["penalty"].get<double>();
  }
  if (!shooting.contains("multipliers")) return true;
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
      return fail("shooting.multipliers[" + std::to_string(b) + "].group",
                  std::to_string(parsed.group) + " is not a constraint group");
    }
    solution->multipliers.push_back(std::move(parsed));
  }
  return true;
}

// The outer loop's state of a checkpoint (null for a finished solve).
bool ParseCheckpoint(const json& shooting,
                     const FieldError& fail,
                     ShootingSolution* solution) {
  if (!shooting.contains("checkpoint") || shooting["checkpoint"].is_null()) {
    return true;
  }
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
    return fail("shooting.checkpoint", "needs smoothing > 0 and creeping >= 0");
  }
  solution->loop.in_progress = true;
  return true;
}

}  // namespace

std::string ResultJsonFile(const std::string& path) {
  return path.size() > 5 && path.substr(path.size() - 5) == ".json"
             ? path
             : path + "/result.json";
}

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
  return CheckFormatVersion(*result, file, error);
}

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
  const FieldError fail(file, error);
  *solution = ShootingSolution();
  const json& shooting = root.value("shooting", json::object());
  return ParseGrid(shooting, fail, solution) &&
         ParsePhases(
             *spec, root.value("phases", json::array()), fail, solution) &&
         ParseTrajectory(
             root.value("trajectory", json::object()), fail, solution) &&
         ParseContinuation(shooting, fail, solution) &&
         ParseCheckpoint(shooting, fail, solution);
}

bool ReadShootingResult(const std::string& result_path,
                        ProblemSpec* spec,
                        ShootingSolution* solution,
                        std::string* error) {
  const std::string file = ResultJsonFile(result_path);
  json root;
  return ReadJsonFile(file, &root, error) &&
         ParseShootingResult(file, root, spec, solution, error);
}

bool IsShootingResult(const std::string& result_path) {
  json root;
  std::string error;
  return ReadJsonFile(ResultJsonFile(result_path), &root, &error) &&
         root.is_object() &&
         root.value("method", json()) == "multiple_shooting";
}

}  // namespace ceres_gait
