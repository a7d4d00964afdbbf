#include "ceres_gait/studies/speed_sweep_file.h"

#include <cmath>

#include "ceres_gait/io/json_field_reader.h"
#include "ceres_gait/io/provenance.h"
#include "nlohmann/json.hpp"

namespace ceres_gait {
namespace {

using nlohmann::json;

// An undefined cost of transport (no distance covered) is null in the file.
json NumberOrNull(double value) {
  return std::isfinite(value) ? json(value) : json(nullptr);
}

json CandidateJson(const SweepCandidate& candidate) {
  return {{"start", candidate.start},
          {"directory", candidate.directory},
          {"usable", candidate.usable},
          {"cost_of_transport", NumberOrNull(candidate.cost_of_transport)},
          {"label", candidate.label},
          {"solve_time_s", candidate.solve_time_s},
          {"reused", candidate.reused}};
}

json PointJson(const SpeedSweepPoint& point) {
  json candidates = json::array();
  for (const SweepCandidate& candidate : point.candidates) {
    candidates.push_back(CandidateJson(candidate));
  }
  return {{"scheme", ToString(point.scheme)},
          {"speed", point.speed},
          {"knots", point.knots},
          {"usable", point.usable},
          {"message", point.message},
          {"cost_of_transport", NumberOrNull(point.cost_of_transport)},
          {"positive_work", point.positive_work},
          {"stride_time", point.stride_time},
          {"stride_length", point.stride_length},
          {"gait",
           {{"label", point.label},
            {"double_support_fraction", point.double_support_fraction},
            {"flight_fraction", point.flight_fraction},
            {"double_support_time",
             point.double_support_fraction * point.stride_time},
            {"flight_time", point.flight_fraction * point.stride_time},
            {"humps", point.humps}}},
          {"solve_time_s", point.solve_time_s},
          {"start", point.start},
          {"directory", point.directory},
          {"candidates", candidates},
          {"energetic_error", NumberOrNull(point.energetic_error)}};
}

json GridsJson(const std::vector<SweepReferenceGrid>& grids) {
  json list = json::array();
  for (const SweepReferenceGrid& grid : grids) {
    list.push_back({{"intervals_per_phase", grid.intervals_per_phase},
                    {"substeps", grid.substeps},
                    {"cost_of_transport", NumberOrNull(grid.cost_of_transport)},
                    {"usable", grid.usable}});
  }
  return list;
}

json ReferenceJson(const SpeedSweepReference& reference) {
  return {{"speed", reference.speed},
          {"gait", reference.gait},
          {"usable", reference.usable},
          {"message", reference.message},
          {"cost_of_transport", NumberOrNull(reference.cost_of_transport)},
          {"penalty", NumberOrNull(reference.penalty)},
          {"time_s", reference.time_s},
          {"directory", reference.directory},
          {"refined", reference.refined},
          {"sequence_from", reference.sequence_from},
          {"reused", reference.reused},
          {"resimulation", reference.resimulation},
          {"phases_at_lower_bound", reference.phases_at_lower_bound},
          {"grids", GridsJson(reference.grids)}};
}

json TransitionJson(const GaitTransition& transition) {
  return {{"from", transition.from},
          {"to", transition.to},
          {"speed_below", transition.speed_below},
          {"speed_above", transition.speed_above},
          {"speed", transition.speed},
          {"flight_fraction_below", transition.flight_fraction_below},
          {"flight_fraction_above", transition.flight_fraction_above},
          {"abrupt_flight", transition.abrupt_flight}};
}

bool ReadCandidate(const json& value,
                   const std::string& where,
                   JsonFieldReader* reader,
                   SweepCandidate* candidate) {
  return reader->Get(value, "start", where, &candidate->start) &&
         reader->Get(value, "directory", where, &candidate->directory) &&
         reader->Get(value, "usable", where, &candidate->usable) &&
         reader->GetOrNull(value,
                           "cost_of_transport",
                           where,
                           &candidate->cost_of_transport) &&
         reader->Get(value, "label", where, &candidate->label) &&
         reader->Get(value, "solve_time_s", where, &candidate->solve_time_s) &&
         reader->Get(value, "reused", where, &candidate->reused);
}

bool ReadPoint(const json& value,
               const std::string& where,
               JsonFieldReader* reader,
               SpeedSweepPoint* point) {
  std::string scheme;
  if (!reader->Get(value, "scheme", where, &scheme)) return false;
  if (!SchemeFromString(scheme, &point->scheme)) {
    return reader->Fail(where + "scheme", "unknown scheme '" + scheme + "'");
  }
  const std::string gait_where = where + "gait.";
  const json gait = value.value("gait", json());
  if (!(reader->Get(value, "speed", where, &point->speed) &&
        reader->Get(value, "knots", where, &point->knots) &&
        reader->Get(value, "usable", where, &point->usable) &&
        reader->Get(value, "message", where, &point->message) &&
        reader->GetOrNull(
            value, "cost_of_transport", where, &point->cost_of_transport) &&
        reader->Get(value, "positive_work", where, &point->positive_work) &&
        reader->Get(value, "stride_time", where, &point->stride_time) &&
        reader->Get(value, "stride_length", where, &point->stride_length) &&
        reader->Get(gait, "label", gait_where, &point->label) &&
        reader->Get(gait,
                    "double_support_fraction",
                    gait_where,
                    &point->double_support_fraction) &&
        reader->Get(
            gait, "flight_fraction", gait_where, &point->flight_fraction) &&
        reader->Get(gait, "humps", gait_where, &point->humps) &&
        reader->Get(value, "solve_time_s", where, &point->solve_time_s) &&
        reader->Get(value, "start", where, &point->start) &&
        reader->Get(value, "directory", where, &point->directory))) {
    return false;
  }
  const json candidates = value.value("candidates", json());
  if (!candidates.is_array()) {
    return reader->Fail(where + "candidates", "must be a list");
  }
  point->candidates.clear();
  for (size_t i = 0; i < candidates.size(); ++i) {
    SweepCandidate candidate;
    if (!ReadCandidate(candidates[i],
                       where + "candidates[" + std::to_string(i) + "].",
                       reader,
                       &candidate)) {
      return false;
    }
    point->candidates.push_back(candidate);
  }
  // Written since the sweep's shooting reference; absent in older files.
  point->energetic_error = NAN;
  if (value.contains("energetic_error") &&
      !reader->GetOrNull(
          value, "energetic_error", where, &point->energetic_error)) {
    return false;
  }
  if (!std::isfinite(point->energetic_error)) point->energetic_error = NAN;
  return true;
}

bool ReadReference(const json& value,
                   const std::string& where,
                   JsonFieldReader* reader,
                   SpeedSweepReference* reference) {
  if (!(reader->Get(value, "speed", where, &reference->speed) &&
        reader->Get(value, "gait", where, &reference->gait) &&
        reader->Get(value, "usable", where, &reference->usable) &&
        reader->Get(value, "message", where, &reference->message) &&
        reader->GetOrNull(
            value, "cost_of_transport", where, &reference->cost_of_transport) &&
        reader->GetOrNull(value, "penalty", where, &reference->penalty) &&
        reader->Get(value, "time_s", where, &reference->time_s) &&
        reader->Get(value, "directory", where, &reference->directory) &&
        reader->Get(value, "refined", where, &reference->refined) &&
        reader->Get(value, "sequence_from", where, &reference->sequence_from) &&
        reader->Get(value, "reused", where, &reference->reused))) {
    return false;
  }
  // Absent from sweeps written before the re-simulation.
  if (value.contains("resimulation") &&
      !reader->Get(value, "resimulation", where, &reference->resimulation)) {
    return false;
  }
  // Absent from sweeps written before it was recorded.
  if (value.contains("phases_at_lower_bound") &&
      !reader->Get(value,
                   "phases_at_lower_bound",
                   where,
                   &reference->phases_at_lower_bound)) {
    return false;
  }
  for (double* number : {&reference->cost_of_transport, &reference->penalty}) {
    if (!std::isfinite(*number)) *number = NAN;
  }
  // Absent from sweeps written before the grids were recorded.
  if (!value.contains("grids")) return true;
  const json& grids = value["grids"];
  if (!grids.is_array()) return reader->Fail(where + "grids", "must be a list");
  for (size_t i = 0; i < grids.size(); ++i) {
    const std::string at = where + "grids[" + std::to_string(i) + "].";
    SweepReferenceGrid grid;
    if (!(reader->Get(
              grids[i], "intervals_per_phase", at, &grid.intervals_per_phase) &&
          reader->Get(grids[i], "substeps", at, &grid.substeps) &&
          reader->GetOrNull(
              grids[i], "cost_of_transport", at, &grid.cost_of_transport) &&
          reader->Get(grids[i], "usable", at, &grid.usable))) {
      return false;
    }
    if (!std::isfinite(grid.cost_of_transport)) grid.cost_of_transport = NAN;
    reference->grids.push_back(grid);
  }
  return true;
}

}  // namespace

std::string SpeedSweepJson(const SpeedSweepResult& result) {
  json points = json::array();
  for (const SpeedSweepPoint& point : result.points) {
    points.push_back(PointJson(point));
  }
  json transitions = json::object();
  for (const auto& [scheme, list] : result.transitions) {
    json entries = json::array();
    for (const GaitTransition& transition : list) {
      entries.push_back(TransitionJson(transition));
    }
    transitions[ToString(scheme)] = entries;
  }
  json sweep = {{"problem", result.problem},
                {"parameter", "speed"},
                {"wall_time_s", result.wall_time_s},
                {"points", points},
                {"transitions", transitions}};
  AddProvenance(&sweep);
  if (!result.references.empty()) {
    json references = json::array();
    for (const SpeedSweepReference& reference : result.references) {
      references.push_back(ReferenceJson(reference));
    }
    sweep["reference"] = references;
  }
  return sweep.dump(1) + "\n";
}

bool ReadSpeedSweepFile(const std::string& path,
                        SpeedSweepResult* result,
                        std::string* error) {
  error->clear();
  json sweep;
  if (!ReadJsonDocument(path, &sweep, error)) return false;
  JsonFieldReader reader(path, error);
  std::string parameter;
  *result = SpeedSweepResult();
  if (!reader.Get(sweep, "problem", "", &result->problem) ||
      !reader.Get(sweep, "parameter", "", &parameter) ||
      !reader.Get(sweep, "wall_time_s", "", &result->wall_time_s)) {
    return false;
  }
  if (parameter != "speed") {
    return reader.Fail("parameter", "'" + parameter + "' is not a speed sweep");
  }
  const json points = sweep.value("points", json());
  if (!points.is_array()) return reader.Fail("points", "must be a list");
  for (size_t i = 0; i < points.size(); ++i) {
    SpeedSweepPoint point;
    if (!ReadPoint(
            points[i], "points[" + std::to_string(i) + "].", &reader, &point)) {
      return false;
    }
    result->points.push_back(point);
  }
  if (sweep.contains("reference")) {
    const json references = sweep["reference"];
    if (!references.is_array())
      return reader.Fail("reference", "must be a list");
    for (size_t i = 0; i < references.size(); ++i) {
      SpeedSweepReference reference;
      if (!ReadReference(references[i],
                         "reference[" + std::to_string(i) + "].",
                         &reader,
                         &reference)) {
        return false;
      }
      result->references.push_back(reference);
    }
  }
  FindSweepTransitions(result);
  return true;
}

}  // namespace ceres_gait
