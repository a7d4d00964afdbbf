#include "ceres_gait/studies/gait_atlas.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "ceres_gait/io/atomic_file.h"
#include "ceres_gait/io/part_files.h"
#include "ceres_gait/models/model_catalog.h"
#include "ceres_gait/numerics/number_text.h"
#include "ceres_gait/numerics/seconds_since.h"
#include "ceres_gait/studies/gait_atlas_file.h"

namespace ceres_gait {
namespace {

namespace fs = std::filesystem;

long long ValueKey(double value) {
  return static_cast<long long>(std::llround(value * 1e9));
}

// The problem's value of the parameter, after checking that the model has
// it and accepts every value of the atlas.
bool CheckParameter(const GaitAtlasOptions& options,
                    double* problem_value,
                    std::string* error) {
  const ProblemSpec& problem = options.sweep.problem;
  ModelDescription model;
  if (!FindModelDescription(problem.model, &model)) {
    *error = "atlas: unknown model " + problem.model;
    return false;
  }
  if (model.default_parameters.count(options.parameter) == 0) {
    std::string names;
    for (const auto& [name, value] : model.default_parameters) {
      names += (names.empty() ? "" : ", ") + name;
    }
    *error = "atlas: --parameter=" + options.parameter +
             ": not a parameter of the model " + problem.model + " (" + names +
             ")";
    return false;
  }
  std::map<std::string, double> parameters = model.default_parameters;
  for (const auto& [name, value] : problem.model_parameters) {
    parameters[name] = value;
  }
  *problem_value = parameters[options.parameter];
  for (double value : options.values) {
    parameters[options.parameter] = value;
    std::string reason;
    if (!std::isfinite(value) ||
        (model.validate_parameters != nullptr &&
         !model.validate_parameters(parameters, &reason))) {
      *error = "atlas: --values: " +
               (reason.empty() ? options.parameter + " = " + ShowNumber(value) +
                                     ": not a number"
                               : reason);
      return false;
    }
  }
  return true;
}

// This shard's block of the sorted, deduplicated values.
bool ShardValues(const GaitAtlasOptions& options,
                 std::vector<double>* values,
                 std::string* error) {
  if (!CheckShard(options.shard_index, options.shard_count, "atlas", error)) {
    return false;
  }
  *values = options.values;
  std::sort(values->begin(), values->end());
  values->erase(std::unique(values->begin(),
                            values->end(),
                            [](double a, double b) {
                              return ValueKey(a) == ValueKey(b);
                            }),
                values->end());
  if (values->empty()) {
    *error = "atlas: --values: give at least one value";
    return false;
  }
  size_t first = 0, last = 0;
  if (!ShardBlock(values->size(),
                  options.shard_index,
                  options.shard_count,
                  "atlas",
                  "values",
                  &first,
                  &last,
                  error)) {
    return false;
  }
  *values =
      std::vector<double>(values->begin() + first, values->begin() + last);
  return true;
}

// The short name of a gait label in the table.
std::string ShortLabel(const std::string& label) {
  static const std::map<std::string, std::string> names = {
      {"walking", "W"},
      {"elastic_walking", "E"},
      {"running", "R"},
      {"skipping", "S"},
      {"hopping", "H"},
      {"standing", "T"},
      {"other", "O"},
      {"walk", "Wk"},
      {"trot", "Tr"},
      {"pace", "Pa"},
      {"bound", "Bd"},
      {"half_bound", "HB"},
      {"transverse_gallop", "TG"},
      {"rotary_gallop", "RG"},
      {"pronk", "Pr"}};
  const auto found = names.find(label);
  return found == names.end() ? label : found->second;
}

// One line per speed, one column per value: the winner's short label and
// COT, "-" where it is not usable; the labels shown are added to *labels.
void AppendSchemeMap(const GaitAtlasResult& result,
                     Scheme scheme,
                     std::ostringstream* table,
                     std::set<std::string>* labels) {
  // speed -> column (row index) -> point
  std::map<long long, std::map<size_t, const SpeedSweepPoint*>> grid;
  for (size_t column = 0; column < result.rows.size(); ++column) {
    for (const SpeedSweepPoint& point : result.rows[column].sweep.points) {
      if (point.scheme == scheme) grid[ValueKey(point.speed)][column] = &point;
    }
  }
  char cell[64];
  *table << ToString(scheme) << ": gait and COT by speed (rows) and "
         << result.parameter << " (columns)\n";
  std::snprintf(cell, sizeof(cell), "%6s", "speed");
  *table << cell;
  for (const GaitAtlasRow& row : result.rows) {
    std::snprintf(cell, sizeof(cell), " %10.4g", row.value);
    *table << cell;
  }
  *table << "\n";
  for (const auto& [key, columns] : grid) {
    std::snprintf(cell, sizeof(cell), "%6.3f", key * 1e-9);
    *table << cell;
    for (size_t column = 0; column < result.rows.size(); ++column) {
      const auto found = columns.find(column);
      if (found == columns.end() || !found->second->usable) {
        std::snprintf(cell, sizeof(cell), " %10s", "-");
      } else {
        labels->insert(found->second->label);
        std::snprintf(cell,
                      sizeof(cell),
                      " %3s %6.4f",
                      ShortLabel(found->second->label).c_str(),
                      found->second->cost_of_transport);
      }
      *table << cell;
    }
    *table << "\n";
  }
}

// One line per value: its transitions in this scheme, with the speeds they
// lie between.
void AppendTransitions(const GaitAtlasResult& result,
                       Scheme scheme,
                       std::ostringstream* table) {
  char cell[96];
  for (const GaitAtlasRow& row : result.rows) {
    *table << "  " << result.parameter << " = " << ShowNumber(row.value) << ":";
    const auto found = row.sweep.transitions.find(scheme);
    if (found == row.sweep.transitions.end() || found->second.empty()) {
      *table << " no transition";
    } else {
      for (const GaitTransition& transition : found->second) {
        std::snprintf(cell,
                      sizeof(cell),
                      " %s->%s %.3f..%.3f",
                      ShortLabel(transition.from).c_str(),
                      ShortLabel(transition.to).c_str(),
                      transition.speed_below,
                      transition.speed_above);
        *table << cell;
      }
    }
    *table << "\n";
  }
}

}  // namespace

std::string GaitAtlasRowDirectory(const std::string& parameter, double value) {
  char name[96];
  std::snprintf(name, sizeof(name), "%s_%.6g", parameter.c_str(), value);
  return name;
}

bool RunGaitAtlas(const GaitAtlasOptions& options,
                  GaitAtlasResult* result,
                  std::string* error) {
  const auto start = std::chrono::steady_clock::now();
  *result = GaitAtlasResult();
  double problem_value = 0.0;
  std::vector<double> values;
  if (!CheckParameter(options, &problem_value, error) ||
      !ShardValues(options, &values, error)) {
    return false;
  }
  result->problem = options.sweep.problem.name;
  result->parameter = options.parameter;
  result->problem_value = problem_value;
  if (!MakeDirectories(options.output_dir, error)) return false;
  for (size_t i = 0; i < values.size(); ++i) {
    if (options.sweep.problem.homotopy.StopRequested()) break;
    if (options.progress) {
      // The rest estimated from the values done so far.
      const double elapsed = SecondsSince(start);
      std::cerr << "atlas: " << options.parameter << " = "
                << ShowNumber(values[i]) << " (" << i + 1 << " of "
                << values.size() << "), elapsed "
                << static_cast<long long>(elapsed) << " s";
      if (i > 0) {
        std::cerr << ", about "
                  << static_cast<long long>(elapsed / i * (values.size() - i))
                  << " s left";
      }
      std::cerr << "\n";
    }
    GaitAtlasRow row;
    row.value = values[i];
    row.directory = GaitAtlasRowDirectory(options.parameter, values[i]);
    SpeedSweepOptions sweep = options.sweep;
    sweep.problem.model_parameters[options.parameter] = values[i];
    sweep.output_dir = options.output_dir + "/" + row.directory;
    sweep.shard_index = sweep.shard_count = 1;
    sweep.progress = options.progress;
    if (!RunSpeedSweep(sweep, &row.sweep, error)) {
      *error = "atlas: " + options.parameter + " = " + ShowNumber(values[i]) +
               ": " + *error;
      return false;
    }
    result->rows.push_back(std::move(row));
  }
  result->wall_time_s = SecondsSince(start);
  return WriteFileAtomically(
      options.output_dir + "/" +
          PartFileName("atlas", options.shard_index, options.shard_count),
      GaitAtlasJson(*result),
      error);
}

bool MergeGaitAtlases(const std::vector<std::string>& parts,
                      const std::string& output_dir,
                      GaitAtlasResult* result,
                      std::string* error) {
  std::vector<fs::path> files;
  if (!FindPartFiles(parts, "atlas", "atlas --merge", &files, error)) {
    return false;
  }
  const fs::path output = fs::absolute(output_dir).lexically_normal();
  *result = GaitAtlasResult();
  std::map<long long, GaitAtlasRow> merged;
  for (const fs::path& file : files) {
    GaitAtlasResult part;
    if (!ReadGaitAtlasFile(file.string(), &part, error)) return false;
    if (!result->problem.empty() && (part.problem != result->problem ||
                                     part.parameter != result->parameter)) {
      *error = "atlas --merge: " + file.string() + ": problem '" +
               part.problem + "' over '" + part.parameter + "', expected '" +
               result->problem + "' over '" + result->parameter + "'";
      return false;
    }
    result->problem = part.problem;
    result->parameter = part.parameter;
    result->problem_value = part.problem_value;
    result->wall_time_s += part.wall_time_s;
    const fs::path base = fs::absolute(file).parent_path();
    for (GaitAtlasRow& row : part.rows) {
      row.directory = (base / row.directory)
                          .lexically_normal()
                          .lexically_relative(output)
                          .string();
      merged[ValueKey(row.value)] = std::move(row);
    }
  }
  for (auto& [key, row] : merged) result->rows.push_back(std::move(row));
  return MakeDirectories(output_dir, error) &&
         WriteFileAtomically(
             output_dir + "/atlas.json", GaitAtlasJson(*result), error);
}

std::string GaitAtlasTable(const GaitAtlasResult& result) {
  std::ostringstream table;
  std::set<Scheme> schemes;
  for (const GaitAtlasRow& row : result.rows) {
    for (const SpeedSweepPoint& point : row.sweep.points) {
      schemes.insert(point.scheme);
    }
  }
  std::set<std::string> labels;
  for (Scheme scheme : schemes) {
    AppendSchemeMap(result, scheme, &table, &labels);
    AppendTransitions(result, scheme, &table);
  }
  std::string legend;
  for (const std::string& label : labels) {
    legend += ShortLabel(label) + " " + label + ", ";
  }
  table << legend << "- not usable\n";
  return table.str();
}

}  // namespace ceres_gait
