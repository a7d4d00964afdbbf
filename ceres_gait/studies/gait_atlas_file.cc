#include "ceres_gait/studies/gait_atlas_file.h"

#include <cmath>
#include <filesystem>

#include "ceres_gait/io/json_field_reader.h"
#include "ceres_gait/io/provenance.h"
#include "ceres_gait/studies/speed_sweep_file.h"
#include "nlohmann/json.hpp"

namespace ceres_gait {
namespace {

using nlohmann::json;

json NumberOrNull(double value) {
  return std::isfinite(value) ? json(value) : json(nullptr);
}

// A point's directory relative to the atlas file.
std::string FromAtlas(const GaitAtlasRow& row, const std::string& directory) {
  return directory.empty() ? directory
                           : (std::filesystem::path(row.directory) / directory)
                                 .lexically_normal()
                                 .string();
}

json PointsJson(const GaitAtlasResult& result) {
  json points = json::array();
  for (const GaitAtlasRow& row : result.rows) {
    for (const SpeedSweepPoint& point : row.sweep.points) {
      points.push_back(
          {{"value", row.value},
           {"scheme", ToString(point.scheme)},
           {"speed", point.speed},
           {"usable", point.usable},
           {"label", point.label},
           {"cost_of_transport", NumberOrNull(point.cost_of_transport)},
           {"double_support_fraction", point.double_support_fraction},
           {"flight_fraction", point.flight_fraction},
           {"humps", point.humps},
           {"directory", FromAtlas(row, point.directory)}});
    }
  }
  return points;
}

json TransitionsJson(const GaitAtlasResult& result) {
  json transitions = json::array();
  for (const GaitAtlasRow& row : result.rows) {
    for (const auto& [scheme, list] : row.sweep.transitions) {
      for (const GaitTransition& transition : list) {
        transitions.push_back({{"value", row.value},
                               {"scheme", ToString(scheme)},
                               {"from", transition.from},
                               {"to", transition.to},
                               {"speed_below", transition.speed_below},
                               {"speed_above", transition.speed_above},
                               {"speed", transition.speed}});
      }
    }
  }
  return transitions;
}

}  // namespace

std::string GaitAtlasJson(const GaitAtlasResult& result) {
  json rows = json::array();
  for (const GaitAtlasRow& row : result.rows) {
    rows.push_back({{"value", row.value}, {"directory", row.directory}});
  }
  json atlas = {{"problem", result.problem},
                {"parameter", result.parameter},
                {"problem_value", result.problem_value},
                {"wall_time_s", result.wall_time_s},
                {"rows", rows},
                {"points", PointsJson(result)},
                {"transitions", TransitionsJson(result)}};
  AddProvenance(&atlas);
  return atlas.dump(1) + "\n";
}

bool ReadGaitAtlasFile(const std::string& path,
                       GaitAtlasResult* result,
                       std::string* error) {
  error->clear();
  json atlas;
  if (!ReadJsonDocument(path, &atlas, error)) return false;
  JsonFieldReader reader(path, error);
  *result = GaitAtlasResult();
  if (!reader.Get(atlas, "problem", "", &result->problem) ||
      !reader.Get(atlas, "parameter", "", &result->parameter) ||
      !reader.Get(atlas, "problem_value", "", &result->problem_value) ||
      !reader.Get(atlas, "wall_time_s", "", &result->wall_time_s)) {
    return false;
  }
  const json rows = atlas.value("rows", json());
  if (!rows.is_array()) return reader.Fail("rows", "must be a list");
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  for (size_t i = 0; i < rows.size(); ++i) {
    const std::string where = "rows[" + std::to_string(i) + "].";
    GaitAtlasRow row;
    if (!reader.Get(rows[i], "value", where, &row.value) ||
        !reader.Get(rows[i], "directory", where, &row.directory)) {
      return false;
    }
    const std::string sweep_file =
        (base / row.directory / "sweep.json").string();
    if (!ReadSpeedSweepFile(sweep_file, &row.sweep, error)) {
      *error = path + ": " + where + "directory: " + *error;
      return false;
    }
    result->rows.push_back(std::move(row));
  }
  return true;
}

}  // namespace ceres_gait
