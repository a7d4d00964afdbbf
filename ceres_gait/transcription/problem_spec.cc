#include "ceres_gait/transcription/problem_spec.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <sstream>

#include "ceres_gait/models/model_catalog.h"
#include "ceres_gait/numerics/number_text.h"
#include "ceres_gait/transcription/generic_guess.h"
#include "ceres_gait/transcription/problem_document.h"
#include "nlohmann/json.hpp"

namespace ceres_gait {
namespace {

using nlohmann::json;

// Collects the first error of a parse, prefixed with the file name.
class ErrorSink {
 public:
  explicit ErrorSink(std::string source) : source_(std::move(source)) {}
  bool Fail(const std::string& field, const std::string& what) {
    if (message_.empty()) message_ = source_ + ": " + field + ": " + what;
    return false;
  }
  const std::string& message() const { return message_; }

 private:
  std::string source_;
  std::string message_;
};

bool CheckKeys(const json& object,
               const std::string& path,
               const std::set<std::string>& allowed,
               ErrorSink* errors) {
  if (!object.is_object()) return errors->Fail(path, "must be an object");
  for (const auto& item : object.items()) {
    if (allowed.count(item.key()) == 0) {
      std::string list;
      for (const std::string& key : allowed)
        list += (list.empty() ? "" : ", ") + key;
      return errors->Fail(path.empty() ? item.key() : path + "." + item.key(),
                          "unknown field (expected one of: " + list + ")");
    }
  }
  return true;
}

bool ReadNumber(const json& value,
                const std::string& path,
                double* out,
                ErrorSink* errors) {
  if (!value.is_number()) return errors->Fail(path, "must be a number");
  *out = value.get<double>();
  if (!std::isfinite(*out)) return errors->Fail(path, "must be finite");
  return true;
}

bool ReadInteger(const json& value,
                 const std::string& path,
                 int* out,
                 ErrorSink* errors) {
  if (!value.is_number_integer()) {
    return errors->Fail(path, "must be an integer");
  }
  const double wide = value.get<double>();
  if (wide < std::numeric_limits<int>::min() ||
      wide > std::numeric_limits<int>::max()) {
    return errors->Fail(path,
                        ShowNumber(wide) + ": out of range of an integer");
  }
  *out = value.get<int>();
  return true;
}

bool ReadString(const json& value,
                const std::string& path,
                std::string* out,
                ErrorSink* errors) {
  if (!value.is_string()) return errors->Fail(path, "must be a string");
  *out = value.get<std::string>();
  return true;
}

// The HomotopyOptions fields a problem file may set.
struct HomotopyField {
  const char* name;
  double HomotopyOptions::*real;
  int HomotopyOptions::*integer;
  std::string HomotopyOptions::*text = nullptr;
};

const std::vector<HomotopyField>& HomotopyFields() {
  using H = HomotopyOptions;
  static const std::vector<HomotopyField> fields = {
      {"initial_relaxation", &H::initial_relaxation, nullptr},
      {"final_relaxation", &H::final_relaxation, nullptr},
      {"relaxation_reduction", &H::relaxation_reduction, nullptr},
      {"relaxation_per_barrier", &H::relaxation_per_barrier, nullptr},
      {"initial_penalty", &H::initial_penalty, nullptr},
      {"penalty_growth", &H::penalty_growth, nullptr},
      {"stall_ratio", &H::stall_ratio, nullptr},
      {"smoothing_floor", &H::smoothing_floor, nullptr},
      {"max_backoffs", nullptr, &H::max_backoffs},
      {"max_penalty", &H::max_penalty, nullptr},
      {"max_polish_stages", nullptr, &H::max_polish_stages},
      {"max_restarts", nullptr, &H::max_restarts},
      {"restart_relaxation", &H::restart_relaxation, nullptr},
      {"restart_gain", &H::restart_gain, nullptr},
      {"max_iterations_per_stage", nullptr, &H::max_iterations_per_stage},
      {"stage_iterations_per_knot", &H::stage_iterations_per_knot, nullptr},
      {"stage_function_tolerance", &H::stage_function_tolerance, nullptr},
      {"intermediate_function_tolerance",
       &H::intermediate_function_tolerance,
       nullptr},
      {"mesh_continuation_knots", nullptr, &H::mesh_continuation_knots},
      {"mesh_coarsening", &H::mesh_coarsening, nullptr},
      {"mesh_initial_relaxation", &H::mesh_initial_relaxation, nullptr},
      {"feasibility_tolerance", &H::feasibility_tolerance, nullptr},
      {"cost_change_tolerance", &H::cost_change_tolerance, nullptr},
      {"num_threads", nullptr, &H::num_threads},
      {"verbosity", nullptr, &H::verbosity},
      {"sparse_linear_algebra", nullptr, nullptr, &H::sparse_linear_algebra},
      {"linear_solver", nullptr, nullptr, &H::linear_solver},
      {"trust_region_strategy", nullptr, nullptr, &H::trust_region_strategy},
      {"method", nullptr, nullptr, &H::method},
      {"first_stage", nullptr, nullptr, &H::first_stage},
      {"kkt_ordering", nullptr, nullptr, &H::kkt_ordering},
      {"hessian_differences", nullptr, nullptr, &H::hessian_differences},
      {"dynamics_hessian", nullptr, nullptr, &H::dynamics_hessian},
  };
  return fields;
}

bool ParseHomotopy(const json& object,
                   HomotopyOptions* options,
                   ErrorSink* errors) {
  std::set<std::string> allowed;
  for (const HomotopyField& field : HomotopyFields())
    allowed.insert(field.name);
  if (!CheckKeys(object, "homotopy", allowed, errors)) return false;
  for (const HomotopyField& field : HomotopyFields()) {
    if (!object.contains(field.name)) continue;
    const std::string path = std::string("homotopy.") + field.name;
    bool ok = false;
    if (field.real != nullptr) {
      ok =
          ReadNumber(object[field.name], path, &(options->*field.real), errors);
    } else if (field.integer != nullptr) {
      ok = ReadInteger(
          object[field.name], path, &(options->*field.integer), errors);
    } else {
      ok =
          ReadString(object[field.name], path, &(options->*field.text), errors);
    }
    if (!ok) return false;
  }
  std::string why;
  if (!options->IsValid(&why)) return errors->Fail("homotopy", why);
  return true;
}

bool ParseStateValues(const json& object,
                      const std::string& path,
                      const ModelDescription& model,
                      std::map<std::string, double>* values,
                      ErrorSink* errors) {
  if (!object.is_object()) return errors->Fail(path, "must be an object");
  for (const auto& item : object.items()) {
    const std::string field = path + "." + item.key();
    if (IndexOf(model.coordinates, item.key()) < 0) {
      return errors->Fail(field, "not a coordinate of model " + model.name);
    }
    double value = 0.0;
    if (!ReadNumber(item.value(), field, &value, errors)) return false;
    (*values)[item.key()] = value;
  }
  return true;
}

// The object root[key] = {"speed": v > 0} of a half or full stride: v into
// spec->speed.
bool ReadStrideSpeed(const json& root,
                     const std::string& key,
                     ProblemSpec* spec,
                     ErrorSink* errors) {
  const json& stride = root[key];
  if (!CheckKeys(stride, key, {"speed"}, errors)) return false;
  const std::string field = key + ".speed";
  if (!stride.contains("speed")) return errors->Fail(field, "missing");
  if (!ReadNumber(stride["speed"], field, &spec->speed, errors)) return false;
  if (!(spec->speed > 0.0)) {
    return errors->Fail(field, ShowNumber(spec->speed) + ": must be > 0");
  }
  return true;
}

// half_stride, coordinate_limits, contact, initial_guess, restarts.
bool ParseGaitFields(const json& root,
                     const ModelDescription& model,
                     ProblemSpec* spec,
                     ErrorSink* errors) {
  if (root.contains("half_stride")) {
    if (!ReadStrideSpeed(root, "half_stride", spec, errors)) return false;
    if (!model.has_mirror || !model.has_legs) {
      return errors->Fail(
          "half_stride",
          "model " + model.name + " has no left/right mirror of its legs");
    }
    if (spec->periodic) {
      return errors->Fail("half_stride", "excludes \"periodic\": true");
    }
    spec->half_stride = true;
  }
  if (root.contains("full_stride")) {
    if (!ReadStrideSpeed(root, "full_stride", spec, errors)) return false;
    if (spec->half_stride) {
      return errors->Fail("full_stride", "excludes half_stride");
    }
    if (spec->periodic) {
      return errors->Fail("full_stride", "excludes \"periodic\": true");
    }
    spec->full_stride = true;
  }
  if (spec->cost == "cost_of_transport" && !spec->half_stride &&
      !spec->full_stride) {
    return errors->Fail(
        "cost",
        "cost_of_transport needs half_stride or full_stride (a distance)");
  }
  if (root.contains("coordinate_limits")) {
    const json& limits = root["coordinate_limits"];
    if (!limits.is_object()) {
      return errors->Fail("coordinate_limits", "must be an object");
    }
    for (const auto& item : limits.items()) {
      const std::string field = "coordinate_limits." + item.key();
      if (IndexOf(model.coordinates, item.key()) < 0) {
        return errors->Fail(field, "not a coordinate of model " + model.name);
      }
      const json& range = item.value();
      if (!range.is_array() || range.size() != 2) {
        return errors->Fail(field, "must be [lower, upper]");
      }
      double lower = 0.0, upper = 0.0;
      if (!ReadNumber(range[0], field + "[0]", &lower, errors) ||
          !ReadNumber(range[1], field + "[1]", &upper, errors)) {
        return false;
      }
      if (!(lower < upper)) {
        return errors->Fail(field,
                            "lower " + ShowNumber(lower) + " must be < upper " +
                                ShowNumber(upper));
      }
      spec->coordinate_limits[item.key()] = {lower, upper};
    }
  }
  if (root.contains("contact")) {
    const json& contact = root["contact"];
    if (!CheckKeys(contact, "contact", {"no_slip_floor"}, errors)) return false;
    if (contact.contains("no_slip_floor")) {
      if (!ReadNumber(contact["no_slip_floor"],
                      "contact.no_slip_floor",
                      &spec->no_slip_floor,
                      errors)) {
        return false;
      }
      if (!(spec->no_slip_floor >= 0.0)) {
        return errors->Fail("contact.no_slip_floor", "must be >= 0");
      }
    }
  }
  if (root.contains("initial_guess")) {
    const json& guess = root["initial_guess"];
    if (!CheckKeys(guess,
                   "initial_guess",
                   {"kind", "swing_amplitude", "swing_pairing"},
                   errors))
      return false;
    if (guess.contains("kind")) {
      if (!ReadString(guess["kind"],
                      "initial_guess.kind",
                      &spec->initial_guess,
                      errors))
        return false;
      const std::set<std::string> kinds = {
          "hold", "standing", "legs_crossing", "linear_swing"};
      if (kinds.count(spec->initial_guess) == 0) {
        return errors->Fail("initial_guess.kind",
                            "'" + spec->initial_guess +
                                "' (expected hold, standing, legs_crossing "
                                "or linear_swing)");
      }
      if (spec->initial_guess != "hold" && !model.has_legs) {
        return errors->Fail(
            "initial_guess.kind",
            "'" + spec->initial_guess + "' needs a model with legs");
      }
    }
    if (guess.contains("swing_amplitude") &&
        !ReadNumber(guess["swing_amplitude"],
                    "initial_guess.swing_amplitude",
                    &spec->swing_amplitude,
                    errors)) {
      return false;
    }
    if (guess.contains("swing_pairing")) {
      if (!ReadString(guess["swing_pairing"],
                      "initial_guess.swing_pairing",
                      &spec->swing_pairing,
                      errors))
        return false;
      const std::vector<std::string>& pairings = SwingPairings();
      if (std::find(pairings.begin(), pairings.end(), spec->swing_pairing) ==
          pairings.end()) {
        return errors->Fail("initial_guess.swing_pairing",
                            "'" + spec->swing_pairing +
                                "' (expected lateral, diagonal or fore_aft)");
      }
      if (spec->swing_pairing != SwingPairings()[0] &&
          !TakesSwingPairings(model)) {
        return errors->Fail(
            "initial_guess.swing_pairing",
            "'" + spec->swing_pairing + "' needs a model with four legs");
      }
    }
  }
  if (root.contains("restarts")) {
    if (!ReadInteger(root["restarts"], "restarts", &spec->restarts, errors))
      return false;
    if (spec->restarts < 1) {
      return errors->Fail("restarts",
                          std::to_string(spec->restarts) + ": must be >= 1");
    }
  }
  return true;
}

// "tracking": a list of coordinate measurements at knots.
bool ParseTracking(const json& list,
                   const ModelDescription& model,
                   ProblemSpec* spec,
                   ErrorSink* errors) {
  if (!list.is_array()) {
    return errors->Fail("tracking", "must be a list of measurements");
  }
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string path = "tracking[" + std::to_string(i) + "]";
    const json& entry = list[i];
    if (!CheckKeys(
            entry, path, {"coordinate", "knot", "value", "sigma"}, errors)) {
      return false;
    }
    CoordinateMeasurementSpec measurement;
    for (const char* key : {"coordinate", "knot", "value"}) {
      if (!entry.contains(key)) {
        return errors->Fail(path + "." + key, "missing");
      }
    }
    if (!ReadString(entry["coordinate"],
                    path + ".coordinate",
                    &measurement.coordinate,
                    errors) ||
        !ReadInteger(
            entry["knot"], path + ".knot", &measurement.knot, errors) ||
        !ReadNumber(
            entry["value"], path + ".value", &measurement.value, errors)) {
      return false;
    }
    if (IndexOf(model.coordinates, measurement.coordinate) < 0) {
      return errors->Fail(path + ".coordinate",
                          "'" + measurement.coordinate +
                              "' is not a coordinate of model " + model.name);
    }
    if (measurement.knot < 0 || measurement.knot >= spec->knots) {
      return errors->Fail(path + ".knot",
                          std::to_string(measurement.knot) +
                              ": must lie in [0, " +
                              std::to_string(spec->knots - 1) + "]");
    }
    if (!std::isfinite(measurement.value)) {
      return errors->Fail(path + ".value", "must be finite");
    }
    if (entry.contains("sigma")) {
      if (!ReadNumber(
              entry["sigma"], path + ".sigma", &measurement.sigma, errors)) {
        return false;
      }
      if (!(measurement.sigma > 0.0) || !std::isfinite(measurement.sigma)) {
        return errors->Fail(path + ".sigma",
                            ShowNumber(measurement.sigma) + ": must be > 0");
      }
    }
    spec->tracking.push_back(measurement);
  }
  return true;
}

// "losses": {GROUP: {"name": NAME, "scale": S}, ...}.
bool ParseLosses(const json& object, ProblemSpec* spec, ErrorSink* errors) {
  if (!object.is_object()) return errors->Fail("losses", "must be an object");
  for (const auto& item : object.items()) {
    const std::string path = "losses." + item.key();
    ResidualGroup group;
    if (!ResidualGroupFromString(item.key(), &group)) {
      return errors->Fail(path,
                          "not a residual group (expected one of: " +
                              KnownResidualGroupNames() + ")");
    }
    if (!CheckKeys(item.value(), path, {"name", "scale"}, errors)) {
      return false;
    }
    LossSpec loss;
    if (!item.value().contains("name")) {
      return errors->Fail(path + ".name", "missing");
    }
    if (!ReadString(item.value()["name"], path + ".name", &loss.name, errors)) {
      return false;
    }
    if (item.value().contains("scale") &&
        !ReadNumber(
            item.value()["scale"], path + ".scale", &loss.scale, errors)) {
      return false;
    }
    std::string why;
    if (!loss.IsValid(&why)) return errors->Fail(path, why);
    // Trivial is the default: not stored, so that specs compare equal.
    if (!loss.IsTrivial()) spec->losses[group] = loss;
  }
  return true;
}

// Resolves any two of (h, duration, knots) into all three.
bool ParseTime(const json& object, ProblemSpec* spec, ErrorSink* errors) {
  if (!CheckKeys(object,
                 "time",
                 {"h", "duration", "knots", "free", "h_min", "h_max"},
                 errors)) {
    return false;
  }
  if (object.contains("free")) {
    if (!object["free"].is_boolean()) {
      return errors->Fail("time.free", "must be true or false");
    }
    spec->free_time_step = object["free"].get<bool>();
  }
  if (spec->free_time_step) {
    if (!object.contains("h_min") || !object.contains("h_max")) {
      return errors->Fail("time", "a free time step needs h_min and h_max");
    }
    if (!ReadNumber(object["h_min"], "time.h_min", &spec->h_min, errors) ||
        !ReadNumber(object["h_max"], "time.h_max", &spec->h_max, errors)) {
      return false;
    }
    if (!(spec->h_min > 0.0 && spec->h_min < spec->h_max)) {
      return errors->Fail("time.h_min",
                          ShowNumber(spec->h_min) +
                              ": must be > 0 and < h_max " +
                              ShowNumber(spec->h_max));
    }
  } else if (object.contains("h_min") || object.contains("h_max")) {
    return errors->Fail("time", "h_min and h_max need \"free\": true");
  }
  const bool has_h = object.contains("h");
  const bool has_duration = object.contains("duration");
  const bool has_knots = object.contains("knots");
  if (has_h && !ReadNumber(object["h"], "time.h", &spec->h, errors)) {
    return false;
  }
  if (has_duration &&
      !ReadNumber(
          object["duration"], "time.duration", &spec->duration, errors)) {
    return false;
  }
  if (has_knots &&
      !ReadInteger(object["knots"], "time.knots", &spec->knots, errors)) {
    return false;
  }
  if (has_h && !(spec->h > 0.0)) {
    return errors->Fail("time.h", ShowNumber(spec->h) + ": must be > 0");
  }
  if (has_duration && !(spec->duration > 0.0)) {
    return errors->Fail("time.duration",
                        ShowNumber(spec->duration) + ": must be > 0");
  }
  if (has_knots && spec->knots < 2) {
    return errors->Fail("time.knots",
                        std::to_string(spec->knots) + ": must be >= 2");
  }
  if (has_h + has_duration + has_knots < 2) {
    return errors->Fail("time", "give at least two of h, duration, knots");
  }
  if (!has_knots) {
    const double intervals = spec->duration / spec->h;
    const double rounded = std::round(intervals);
    if (std::abs(intervals - rounded) > 1e-6 * std::max(1.0, intervals) ||
        rounded < 1.0) {
      return errors->Fail(
          "time",
          "duration " + ShowNumber(spec->duration) +
              " is not a whole number of steps h = " + ShowNumber(spec->h));
    }
    if (rounded > 1e7) {
      return errors->Fail("time", "more than 1e7 knots");
    }
    spec->knots = static_cast<int>(rounded) + 1;
  } else if (!has_h) {
    spec->h = spec->duration / (spec->knots - 1);
  } else if (!has_duration) {
    spec->duration = spec->h * (spec->knots - 1);
  } else if (std::abs(spec->duration - spec->h * (spec->knots - 1)) >
             1e-9 * spec->duration) {
    return errors->Fail("time",
                        "inconsistent: duration " + ShowNumber(spec->duration) +
                            " != h " + ShowNumber(spec->h) + " * (knots " +
                            std::to_string(spec->knots) + " - 1)");
  }
  if (spec->free_time_step &&
      !(spec->h >= spec->h_min && spec->h <= spec->h_max)) {
    return errors->Fail(
        "time.h",
        ShowNumber(spec->h) + ": the initial step must lie in [h_min, h_max]");
  }
  return true;
}

// The top-level keys of a problem file.
const std::set<std::string>& DocumentKeys() {
  static const std::set<std::string> keys = {"name",
                                             "description",
                                             "model",
                                             "scheme",
                                             "time",
                                             "initial_state",
                                             "locked_coordinates",
                                             "periodic",
                                             "cost",
                                             "half_stride",
                                             "full_stride",
                                             "coordinate_limits",
                                             "contact",
                                             "initial_guess",
                                             "restarts",
                                             "work_quadrature",
                                             "scheme_continuation",
                                             "continuation_relaxation",
                                             "seed",
                                             "seed_perturbation",
                                             "homotopy",
                                             "tracking",
                                             "losses"};
  return keys;
}

bool ParseName(const json& root, ProblemSpec* spec, ErrorSink* errors) {
  if (!root.contains("name")) return errors->Fail("name", "missing");
  if (!ReadString(root["name"], "name", &spec->name, errors)) return false;
  if (spec->name.empty()) return errors->Fail("name", "must not be empty");
  return !root.contains("description") ||
         ReadString(
             root["description"], "description", &spec->description, errors);
}

// "model": its name (a known model) into spec->model and *model, and its
// parameter overrides, validated with the defaults.
bool ParseModel(const json& root,
                ProblemSpec* spec,
                ModelDescription* model,
                ErrorSink* errors) {
  if (!root.contains("model")) return errors->Fail("model", "missing");
  const json& model_object = root["model"];
  if (!CheckKeys(model_object, "model", {"name", "parameters"}, errors)) {
    return false;
  }
  if (!model_object.contains("name")) {
    return errors->Fail("model.name", "missing");
  }
  if (!ReadString(model_object["name"], "model.name", &spec->model, errors)) {
    return false;
  }
  if (!FindModelDescription(spec->model, model)) {
    return errors->Fail("model.name",
                        "'" + spec->model + "' is not a known model (" +
                            KnownModelNames() + ")");
  }
  std::map<std::string, double> parameters = model->default_parameters;
  if (model_object.contains("parameters")) {
    const json& values = model_object["parameters"];
    if (!values.is_object()) {
      return errors->Fail("model.parameters", "must be an object");
    }
    for (const auto& item : values.items()) {
      const std::string field = "model.parameters." + item.key();
      if (model->default_parameters.count(item.key()) == 0) {
        return errors->Fail(field, "not a parameter of model " + model->name);
      }
      double value = 0.0;
      if (!ReadNumber(item.value(), field, &value, errors)) return false;
      spec->model_parameters[item.key()] = value;
      parameters[item.key()] = value;
    }
  }
  std::string why;
  if (!model->validate_parameters(parameters, &why)) {
    return errors->Fail("model.parameters", why);
  }
  return true;
}

bool ParseScheme(const json& root, ProblemSpec* spec, ErrorSink* errors) {
  if (!root.contains("scheme")) return true;
  std::string scheme;
  if (!ReadString(root["scheme"], "scheme", &scheme, errors)) return false;
  if (!SchemeFromString(scheme, &spec->scheme)) {
    return errors->Fail("scheme",
                        "'" + scheme +
                            "' (expected backward_euler or "
                            "partial_trapezoid)");
  }
  return true;
}

// "initial_state" and "locked_coordinates" (which need a value in it).
bool ParseInitialState(const json& root,
                       const ModelDescription& model,
                       ProblemSpec* spec,
                       ErrorSink* errors) {
  if (root.contains("initial_state")) {
    const json& state = root["initial_state"];
    if (!CheckKeys(state, "initial_state", {"q", "qd"}, errors)) return false;
    if (state.contains("q") &&
        !ParseStateValues(
            state["q"], "initial_state.q", model, &spec->initial_q, errors)) {
      return false;
    }
    if (state.contains("qd") && !ParseStateValues(state["qd"],
                                                  "initial_state.qd",
                                                  model,
                                                  &spec->initial_qd,
                                                  errors)) {
      return false;
    }
  }
  if (!root.contains("locked_coordinates")) return true;
  const json& locked = root["locked_coordinates"];
  if (!locked.is_array()) {
    return errors->Fail("locked_coordinates", "must be a list of names");
  }
  for (const json& entry : locked) {
    std::string name;
    if (!ReadString(entry, "locked_coordinates", &name, errors)) return false;
    if (IndexOf(model.coordinates, name) < 0) {
      return errors->Fail(
          "locked_coordinates",
          "'" + name + "' is not a coordinate of model " + model.name);
    }
    if (spec->initial_q.count(name) == 0) {
      return errors->Fail("locked_coordinates",
                          "'" + name + "' needs a value in initial_state.q");
    }
    if (IndexOf(spec->locked_coordinates, name) >= 0) {
      return errors->Fail("locked_coordinates", "'" + name + "' twice");
    }
    spec->locked_coordinates.push_back(name);
  }
  return true;
}

// "periodic" and "cost".
bool ParseObjective(const json& root, ProblemSpec* spec, ErrorSink* errors) {
  if (root.contains("periodic")) {
    if (!root["periodic"].is_boolean()) {
      return errors->Fail("periodic", "must be true or false");
    }
    spec->periodic = root["periodic"].get<bool>();
  }
  if (root.contains("cost")) {
    if (!ReadString(root["cost"], "cost", &spec->cost, errors)) return false;
    if (spec->cost != "none" && spec->cost != "positive_work" &&
        spec->cost != "cost_of_transport") {
      return errors->Fail("cost",
                          "'" + spec->cost +
                              "' (expected none, positive_work or "
                              "cost_of_transport)");
    }
  }
  return true;
}

// "work_quadrature", "scheme_continuation", "continuation_relaxation",
// "seed" and "seed_perturbation".
bool ParseSolveSettings(const json& root,
                        ProblemSpec* spec,
                        ErrorSink* errors) {
  if (root.contains("work_quadrature")) {
    if (!ReadString(root["work_quadrature"],
                    "work_quadrature",
                    &spec->work_quadrature,
                    errors)) {
      return false;
    }
    WorkQuadrature quadrature;
    if (spec->work_quadrature != "auto" &&
        !WorkQuadratureFromString(spec->work_quadrature, &quadrature)) {
      return errors->Fail("work_quadrature",
                          "'" + spec->work_quadrature +
                              "' (expected auto, displacement or "
                              "trapezoidal_power)");
    }
  }
  if (root.contains("scheme_continuation")) {
    const json& continuation = root["scheme_continuation"];
    if (continuation.is_string() && continuation.get<std::string>() == "only") {
      spec->scheme_continuation = true;
      spec->continuation_only = true;
    } else if (continuation.is_boolean()) {
      spec->scheme_continuation = continuation.get<bool>();
      spec->continuation_only = false;
    } else {
      return errors->Fail("scheme_continuation",
                          "must be true, false or \"only\"");
    }
  }
  if (root.contains("continuation_relaxation")) {
    if (!ReadNumber(root["continuation_relaxation"],
                    "continuation_relaxation",
                    &spec->continuation_relaxation,
                    errors)) {
      return false;
    }
    if (!(spec->continuation_relaxation >= 0.0)) {
      return errors->Fail("continuation_relaxation", "must be >= 0");
    }
  }
  if (root.contains("seed")) {
    if (!ReadInteger(root["seed"], "seed", &spec->seed, errors)) return false;
    if (spec->seed < 0) {
      return errors->Fail("seed",
                          std::to_string(spec->seed) + ": must be >= 0");
    }
  }
  if (root.contains("seed_perturbation")) {
    if (!ReadNumber(root["seed_perturbation"],
                    "seed_perturbation",
                    &spec->seed_perturbation,
                    errors)) {
      return false;
    }
    if (!(spec->seed_perturbation >= 0.0)) {
      return errors->Fail("seed_perturbation", "must be >= 0");
    }
  }
  return true;
}

bool ParseDocument(const json& root, ProblemSpec* spec, ErrorSink* errors) {
  if (!CheckKeys(root, "", DocumentKeys(), errors)) return false;
  ModelDescription model;
  if (!ParseName(root, spec, errors) ||
      !ParseModel(root, spec, &model, errors) ||
      !ParseScheme(root, spec, errors)) {
    return false;
  }
  if (!root.contains("time")) return errors->Fail("time", "missing");
  if (!ParseTime(root["time"], spec, errors) ||
      !ParseInitialState(root, model, spec, errors) ||
      !ParseObjective(root, spec, errors) ||
      !ParseGaitFields(root, model, spec, errors) ||
      !ParseSolveSettings(root, spec, errors)) {
    return false;
  }
  if (root.contains("homotopy") &&
      !ParseHomotopy(root["homotopy"], &spec->homotopy, errors)) {
    return false;
  }
  if (root.contains("tracking") &&
      !ParseTracking(root["tracking"], model, spec, errors)) {
    return false;
  }
  return !root.contains("losses") || ParseLosses(root["losses"], spec, errors);
}

}  // namespace

WorkQuadrature ResolvedWorkQuadrature(const ProblemSpec& spec) {
  WorkQuadrature quadrature;
  if (WorkQuadratureFromString(spec.work_quadrature, &quadrature)) {
    return quadrature;
  }
  return spec.scheme == Scheme::kBackwardEuler
             ? WorkQuadrature::kDisplacement
             : WorkQuadrature::kTrapezoidalPower;
}

bool SetTimeStep(double h, ProblemSpec* spec, std::string* error) {
  const double intervals = spec->duration / h;
  const double rounded = std::round(intervals);
  if (!(h > 0.0) || !std::isfinite(intervals) || rounded < 1.0 ||
      std::abs(intervals - rounded) > 1e-6 * std::max(1.0, intervals)) {
    *error = "h = " + ShowNumber(h) + " does not divide the duration " +
             ShowNumber(spec->duration) + " into whole steps";
    return false;
  }
  spec->h = h;
  spec->knots = static_cast<int>(rounded) + 1;
  return true;
}

void SetKnots(int knots, ProblemSpec* spec) {
  const double scale = (spec->knots - 1.0) / (knots - 1.0);
  spec->knots = knots;
  spec->h *= scale;
  spec->h_min *= scale;
  spec->h_max *= scale;
  spec->duration = spec->h * (knots - 1);
}

bool ParseProblemSpec(const std::string& text,
                      const std::string& source,
                      ProblemSpec* spec,
                      std::string* error) {
  ErrorSink errors(source);
  json root;
  if (!ParseProblemDocument(text, source, &root, error)) return false;
  ProblemSpec parsed;
  if (!ParseDocument(root, &parsed, &errors)) {
    *error = errors.message();
    return false;
  }
  *spec = parsed;
  return true;
}

bool ReadProblemSpecFile(const std::string& path,
                         ProblemSpec* spec,
                         std::string* error) {
  std::ifstream file(path);
  if (!file) {
    *error = path + ": cannot be read";
    return false;
  }
  std::stringstream text;
  text << file.rdbuf();
  return ParseProblemSpec(text.str(), path, spec, error);
}

std::string ProblemSpecToJson(const ProblemSpec& spec) {
  json root;
  root["name"] = spec.name;
  root["description"] = spec.description;
  ModelDescription model;
  json parameters = json::object();
  if (FindModelDescription(spec.model, &model)) {
    for (const auto& [name, value] : model.default_parameters) {
      parameters[name] = value;
    }
  }
  for (const auto& [name, value] : spec.model_parameters) {
    parameters[name] = value;
  }
  root["model"] = {{"name", spec.model}, {"parameters", parameters}};
  root["scheme"] = ToString(spec.scheme);
  root["time"] = {{"h", spec.h},
                  {"duration", spec.duration},
                  {"knots", spec.knots},
                  {"free", spec.free_time_step}};
  if (spec.free_time_step) {
    root["time"]["h_min"] = spec.h_min;
    root["time"]["h_max"] = spec.h_max;
  }
  root["periodic"] = spec.periodic;
  root["initial_state"] = {{"q", spec.initial_q}, {"qd", spec.initial_qd}};
  root["locked_coordinates"] = spec.locked_coordinates;
  if (spec.half_stride) root["half_stride"] = {{"speed", spec.speed}};
  if (spec.full_stride) root["full_stride"] = {{"speed", spec.speed}};
  json limits = json::object();
  for (const auto& [name, range] : spec.coordinate_limits) {
    limits[name] = {range.first, range.second};
  }
  root["coordinate_limits"] = limits;
  root["contact"] = {{"no_slip_floor", spec.no_slip_floor}};
  root["initial_guess"] = {{"kind", spec.initial_guess},
                           {"swing_amplitude", spec.swing_amplitude},
                           {"swing_pairing", spec.swing_pairing}};
  root["restarts"] = spec.restarts;
  root["cost"] = spec.cost;
  root["work_quadrature"] = spec.work_quadrature;
  root["scheme_continuation"] =
      spec.continuation_only ? json("only") : json(spec.scheme_continuation);
  root["continuation_relaxation"] = spec.continuation_relaxation;
  root["seed"] = spec.seed;
  root["seed_perturbation"] = spec.seed_perturbation;
  json homotopy;
  for (const HomotopyField& field : HomotopyFields()) {
    if (field.real != nullptr) {
      homotopy[field.name] = spec.homotopy.*field.real;
    } else if (field.integer != nullptr) {
      homotopy[field.name] = spec.homotopy.*field.integer;
    } else {
      homotopy[field.name] = spec.homotopy.*field.text;
    }
  }
  root["homotopy"] = homotopy;
  json tracking = json::array();
  for (const CoordinateMeasurementSpec& measurement : spec.tracking) {
    tracking.push_back({{"coordinate", measurement.coordinate},
                        {"knot", measurement.knot},
                        {"value", measurement.value},
                        {"sigma", measurement.sigma}});
  }
  root["tracking"] = tracking;
  // Every group, so that a result says which loss each one was under.
  json losses = json::object();
  for (ResidualGroup group : kResidualGroups) {
    const LossSpec loss = LossOf(spec.losses, group);
    losses[ToString(group)] = {{"name", loss.name}, {"scale", loss.scale}};
  }
  root["losses"] = losses;
  // A string of the spec that is not UTF-8 (a YAML file may hold one) is
  // written with U+FFFD for its bad bytes: dump() would throw.
  return root.dump(2, ' ', false, json::error_handler_t::replace);
}

}  // namespace ceres_gait
