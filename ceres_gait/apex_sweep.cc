#include "ceres_gait/apex_sweep.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "ceres_gait/atomic_file.h"
#include "ceres_gait/gait_problem.h"
#include "ceres_gait/multi_start.h"
#include "ceres_gait/result_writer.h"
#include "homotopy/homotopy_solver.h"
#include "nlohmann/json.hpp"

namespace ceres_gait {
namespace {

std::string PointDirectory(Scheme scheme, double apex_height) {
  std::ostringstream name;
  name << ToString(scheme) << "_apex_height" << apex_height;
  return name.str();
}

}  // namespace

bool RunApexSweep(const ApexSweepOptions& options,
                  std::vector<ApexSweepPoint>* points,
                  std::string* error) {
  if (options.apex_heights.empty() || options.schemes.empty()) {
    *error = "sweep: no apex heights or no schemes";
    return false;
  }
  if (!MakeDirectories(options.output_dir, error)) return false;
  points->clear();
  nlohmann::json entries = nlohmann::json::array();
  const auto sweep_start = std::chrono::steady_clock::now();
  const size_t total = options.apex_heights.size() * options.schemes.size();
  for (Scheme scheme : options.schemes) {
    std::unique_ptr<Trajectory> neighbour;
    std::string neighbour_directory;
    for (double apex_height : options.apex_heights) {
      ProblemSpec spec = options.problem;
      spec.scheme = scheme;
      spec.initial_q["y"] = apex_height;
      const auto point_start = std::chrono::steady_clock::now();
      MultiStartResult warm, cold;
      const MultiStartResult* best = nullptr;
      std::string winner;
      if (neighbour != nullptr) {
        if (!SolveFromStarts(
                spec, neighbour.get(), options.verbosity, &warm, error)) {
          return false;
        }
        best = &warm;
        winner = neighbour_directory;
      }
      if (!SolveFromStarts(spec, nullptr, options.verbosity, &cold, error)) {
        return false;
      }
      if (IsBetterResult(cold, best)) {
        best = &cold;
        winner = "";
      }
      ApexSweepPoint point;
      point.scheme = scheme;
      point.apex_height = apex_height;
      point.knots = spec.knots;
      point.usable = best->summary.IsSolutionUsable();
      point.message = best->summary.message;
      point.positive_work = best->problem->Objective();
      point.h = best->problem->trajectory().h_value();
      point.stride_time = (spec.knots - 1) * point.h;
      point.solve_time_s = std::chrono::duration<double>(
                               std::chrono::steady_clock::now() - point_start)
                               .count();
      point.directory = PointDirectory(scheme, apex_height);
      point.warm_start = winner;
      if (!WriteResult(*best->problem,
                       best->summary,
                       options.output_dir + "/" + point.directory,
                       error)) {
        return false;
      }
      if (point.usable) {
        neighbour = std::make_unique<Trajectory>(best->problem->trajectory());
        neighbour_directory = point.directory;
      }
      points->push_back(point);
      entries.push_back({{"apex_height", apex_height},
                         {"scheme", ToString(scheme)},
                         {"knots", point.knots},
                         {"usable", point.usable},
                         {"message", point.message},
                         {"positive_work", point.positive_work},
                         {"h", point.h},
                         {"stride_time", point.stride_time},
                         {"solve_time_s", point.solve_time_s},
                         {"directory", point.directory},
                         {"warm_start",
                          winner.empty() ? nlohmann::json(nullptr)
                                         : nlohmann::json(winner)}});
      const double elapsed = std::chrono::duration<double>(
                                 std::chrono::steady_clock::now() - sweep_start)
                                 .count();
      const double remaining =
          elapsed / points->size() * (total - points->size());
      std::fprintf(stderr,
                   "[%zu/%zu] %-17s apex %.3f: %s W = %.4f (%.2f s)  "
                   "elapsed %.1f s, about %.0f s left\n",
                   points->size(),
                   total,
                   ToString(scheme),
                   apex_height,
                   point.usable ? "usable    " : "NOT usable",
                   point.positive_work,
                   point.solve_time_s,
                   elapsed,
                   remaining);
    }
  }
  const nlohmann::json sweep = {{"problem", options.problem.name},
                                {"parameter", "apex_height"},
                                {"points", entries}};
  return WriteFileAtomically(
      options.output_dir + "/sweep.json", sweep.dump(1) + "\n", error);
}

std::string ApexSweepTable(const std::vector<ApexSweepPoint>& points) {
  std::ostringstream table;
  char line[200];
  std::snprintf(line,
                sizeof(line),
                "%-18s %6s %5s %-6s %9s %8s %8s %8s  %s\n",
                "scheme",
                "apex",
                "knots",
                "usable",
                "W",
                "h",
                "stride",
                "time_s",
                "start");
  table << line;
  for (const ApexSweepPoint& point : points) {
    std::snprintf(
        line,
        sizeof(line),
        "%-18s %6.3f %5d %-6s %9.5f %8.5f %8.4f %8.2f  %s\n",
        ToString(point.scheme),
        point.apex_height,
        point.knots,
        point.usable ? "yes" : "NO",
        point.positive_work,
        point.h,
        point.stride_time,
        point.solve_time_s,
        point.warm_start.empty() ? "default" : point.warm_start.c_str());
    table << line;
  }
  return table.str();
}

}  // namespace ceres_gait
