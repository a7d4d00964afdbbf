#include "ceres_gait/io/result_reader.h"

#include <cmath>
#include <fstream>
#include <vector>

#include "ceres_gait/io/provenance.h"
#include "nlohmann/json.hpp"

namespace ceres_gait {
namespace {

using nlohmann::json;

// Reads trajectory[key] as rows x columns of finite numbers; with
// allow_null_first_row, a null in row 0 (tau acts on no interval there) takes
// the value of row 1, so that resampling does not blend in a made-up value.
bool ReadMatrix(const json& trajectory,
                const char* key,
                int columns,
                bool allow_null_first_row,
                const std::string& source,
                std::vector<std::vector<double>>* rows,
                std::string* error) {
  const std::string field = std::string("trajectory.") + key;
  if (!trajectory.contains(key) || !trajectory[key].is_array()) {
    *error = source + ": " + field + ": missing or not a list";
    return false;
  }
  rows->clear();
  const json& values = trajectory[key];
  for (size_t k = 0; k < values.size(); ++k) {
    const std::string row_field = field + "[" + std::to_string(k) + "]";
    if (!values[k].is_array() ||
        static_cast<int>(values[k].size()) != columns) {
      *error = source + ": " + row_field + ": expected " +
               std::to_string(columns) + " numbers";
      return false;
    }
    std::vector<double> row(columns);
    for (int i = 0; i < columns; ++i) {
      const json& value = values[k][i];
      if (value.is_null() && k == 0 && allow_null_first_row &&
          values.size() > 1 && values[1].is_array() &&
          static_cast<int>(values[1].size()) == columns &&
          values[1][i].is_number()) {
        row[i] = values[1][i].get<double>();
      } else if (!value.is_number() || !std::isfinite(value.get<double>())) {
        *error = source + ": " + row_field + "[" + std::to_string(i) +
                 "]: not a finite number";
        return false;
      } else {
        row[i] = value.get<double>();
      }
    }
    rows->push_back(row);
  }
  return true;
}

}  // namespace

bool ReadInitialGuess(const std::string& path,
                      const ModelDescription& model,
                      int num_knots,
                      Trajectory* trajectory,
                      std::string* error) {
  const bool is_file =
      path.size() > 5 && path.compare(path.size() - 5, 5, ".json") == 0;
  const std::string source = is_file ? path : path + "/result.json";
  std::ifstream file(source);
  if (!file) {
    *error = source + ": cannot be read (initial guess)";
    return false;
  }
  json root;
  try {
    root = json::parse(file);
  } catch (const std::exception& parse_error) {
    *error = source + ": JSON: " + parse_error.what();
    return false;
  }
  if (!CheckFormatVersion(root, source, error)) return false;
  if (!root.is_object() || !root.contains("model") ||
      !root.contains("trajectory") || !root.contains("h")) {
    *error = source + ": not a result.json (model, h, trajectory needed)";
    return false;
  }
  const json& result_model = root["model"];
  if (!result_model.is_object() ||
      result_model.value("name", json()) != json(model.name) ||
      result_model.value("coordinates", json()) != json(model.coordinates) ||
      result_model.value("inputs", json()) != json(model.inputs) ||
      result_model.value("contact_forces", json()) !=
          json(model.contact_forces)) {
    *error = source + ": model: the result is not of model " + model.name;
    return false;
  }
  if (!root["h"].is_number() || !(root["h"].get<double>() > 0.0)) {
    *error = source + ": h: not a time step > 0";
    return false;
  }
  const double h = root["h"].get<double>();
  const json& data = root["trajectory"];
  const int n = static_cast<int>(model.coordinates.size());
  std::vector<std::vector<double>> q, qd, tau, lambda;
  if (!ReadMatrix(data, "q", n, false, source, &q, error) ||
      !ReadMatrix(data, "qd", n, false, source, &qd, error) ||
      !ReadMatrix(data,
                  "tau",
                  static_cast<int>(model.inputs.size()),
                  true,
                  source,
                  &tau,
                  error) ||
      !ReadMatrix(data,
                  "lambda",
                  static_cast<int>(model.contact_forces.size()),
                  false,
                  source,
                  &lambda,
                  error)) {
    return false;
  }
  const size_t knots = q.size();
  if (knots < 2 || qd.size() != knots || tau.size() != knots ||
      lambda.size() != knots) {
    *error = source + ": trajectory: q, qd, tau and lambda need the same " +
             "number (>= 2) of rows";
    return false;
  }
  Trajectory stored(static_cast<int>(knots),
                    n,
                    static_cast<int>(model.inputs.size()),
                    static_cast<int>(model.contact_forces.size()));
  const auto copy = [](const std::vector<double>& from, double* to) {
    std::copy(from.begin(), from.end(), to);
  };
  for (size_t k = 0; k < knots; ++k) {
    const int knot = static_cast<int>(k);
    copy(q[k], stored.q(knot));
    copy(qd[k], stored.qd(knot));
    copy(tau[k], stored.tau(knot));
    copy(lambda[k], stored.lambda(knot));
  }
  *stored.h() = h;
  *trajectory = stored.Resampled(num_knots);
  return true;
}

}  // namespace ceres_gait
