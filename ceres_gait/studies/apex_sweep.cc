#include "ceres_gait/studies/apex_sweep.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "ceres_gait/homotopy/homotopy_solver.h"
#include "ceres_gait/homotopy/multi_start.h"
#include "ceres_gait/io/atomic_file.h"
#include "ceres_gait/io/provenance.h"
#include "ceres_gait/io/result_writer.h"
#include "ceres_gait/studies/refine.h"
#include "ceres_gait/studies/refinement_file.h"
#include "ceres_gait/transcription/gait_problem.h"
#include "nlohmann/json.hpp"

namespace ceres_gait {
namespace {

std::string PointDirectory(const std::string& method, double apex_height) {
  std::ostringstream name;
  name << method << "_apex_height" << apex_height;
  return name.str();
}

// The collocation point a height's reference starts from: the usable
// partial-trapezoid point, else the usable backward-Euler one; -1 if none.
int PointToRefine(const std::vector<ApexSweepPoint>& points,
                  double apex_height) {
  int found = -1;
  for (size_t i = 0; i < points.size(); ++i) {
    const ApexSweepPoint& point = points[i];
    if (point.apex_height != apex_height || !point.usable) continue;
    if (found < 0 || point.scheme == Scheme::kPartialTrapezoid) {
      found = static_cast<int>(i);
    }
  }
  return found;
}

// Refines every height of `points` (see apex_sweep.h); a height whose
// refinement fails is reported as not usable, not as an error.
bool RefineHeights(const ApexSweepOptions& options,
                   std::vector<ApexSweepPoint>* points,
                   std::vector<ApexSweepReference>* references,
                   std::string* error) {
  for (double apex_height : options.apex_heights) {
    ApexSweepReference reference;
    reference.apex_height = apex_height;
    const int start = PointToRefine(*points, apex_height);
    if (start < 0) {
      reference.message = "no usable collocation result to refine";
      references->push_back(reference);
      continue;
    }
    reference.refined = (*points)[start].directory;
    reference.directory = PointDirectory("shooting", apex_height);
    Refinement refinement;
    std::string refine_error;
    if (!RefineCollocationResult(
            options.output_dir + "/" + reference.refined + "/result.json",
            options.shooting,
            /*sequence_text=*/"",
            &refinement,
            &refine_error) ||
        !RefineOnFinerGrids(options.finer_intervals,
                            options.shooting,
                            &refinement,
                            &refine_error)) {
      reference.message = refine_error;
      references->push_back(reference);
      continue;
    }
    if (!WriteRefinement(refinement,
                         options.shooting,
                         options.output_dir + "/" + reference.directory,
                         error)) {
      return false;
    }
    const ShootingSolution& shooting = refinement.shooting;
    reference.usable = shooting.usable;
    reference.message = shooting.message;
    reference.positive_work = shooting.objective;
    for (const GridLevel& level : refinement.grids) {
      reference.time_s += level.time_s;
    }
    references->push_back(reference);
    std::fprintf(stderr,
                 "[reference] apex %.3f: %s W = %.4f (%.1f s, from %s)\n",
                 apex_height,
                 shooting.usable ? "usable    " : "NOT usable",
                 shooting.objective,
                 reference.time_s,
                 reference.refined.c_str());
    if (!shooting.usable || !(shooting.objective > 0.0)) continue;
    for (ApexSweepPoint& point : *points) {
      if (point.apex_height != apex_height) continue;
      point.energetic_error =
          std::abs(point.positive_work - shooting.objective) /
          shooting.objective;
    }
  }
  return true;
}

nlohmann::json NumberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

}  // namespace

bool RunApexSweep(const ApexSweepOptions& options,
                  std::vector<ApexSweepPoint>* points,
                  std::string* error,
                  std::vector<ApexSweepReference>* references) {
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
      // Once a stop is requested no further height is solved.
      if (options.problem.homotopy.StopRequested()) break;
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
      point.directory = PointDirectory(ToString(scheme), apex_height);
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
  nlohmann::json sweep = {{"problem", options.problem.name},
                          {"parameter", "apex_height"},
                          {"points", entries}};
  if (options.shooting_reference && !options.problem.homotopy.StopRequested()) {
    std::vector<ApexSweepReference> refined;
    if (!RefineHeights(options, points, &refined, error)) return false;
    nlohmann::json reference = nlohmann::json::array();
    for (const ApexSweepReference& r : refined) {
      reference.push_back({{"apex_height", r.apex_height},
                           {"usable", r.usable},
                           {"message", r.message},
                           {"positive_work",
                            r.usable ? nlohmann::json(r.positive_work)
                                     : nlohmann::json(nullptr)},
                           {"time_s", r.time_s},
                           {"directory",
                            r.directory.empty() ? nlohmann::json(nullptr)
                                                : nlohmann::json(r.directory)},
                           {"refined",
                            r.refined.empty() ? nlohmann::json(nullptr)
                                              : nlohmann::json(r.refined)}});
    }
    for (size_t i = 0; i < points->size(); ++i) {
      sweep["points"][i]["energetic_error"] =
          NumberOrNull((*points)[i].energetic_error);
    }
    sweep["reference"] = reference;
    if (references != nullptr) *references = refined;
  }
  AddProvenance(&sweep);
  return WriteFileAtomically(
      options.output_dir + "/sweep.json", sweep.dump(1) + "\n", error);
}

std::string ApexSweepTable(const std::vector<ApexSweepPoint>& points,
                           const std::vector<ApexSweepReference>& references) {
  std::ostringstream table;
  char line[200];
  std::snprintf(line,
                sizeof(line),
                "%-18s %6s %5s %-6s %9s %8s %8s %8s %8s  %s\n",
                "scheme",
                "apex",
                "knots",
                "usable",
                "W",
                "h",
                "stride",
                "time_s",
                "error_%",
                "start");
  table << line;
  for (const ApexSweepPoint& point : points) {
    std::snprintf(
        line,
        sizeof(line),
        "%-18s %6.3f %5d %-6s %9.5f %8.5f %8.4f %8.2f %8.1f  %s\n",
        ToString(point.scheme),
        point.apex_height,
        point.knots,
        point.usable ? "yes" : "NO",
        point.positive_work,
        point.h,
        point.stride_time,
        point.solve_time_s,
        100.0 * point.energetic_error,
        point.warm_start.empty() ? "default" : point.warm_start.c_str());
    table << line;
  }
  for (const ApexSweepReference& reference : references) {
    std::snprintf(line,
                  sizeof(line),
                  "%-18s %6.3f %5s %-6s %9.5f %8s %8s %8.2f %8s  %s\n",
                  "multiple_shooting",
                  reference.apex_height,
                  "-",
                  reference.usable ? "yes" : "NO",
                  reference.positive_work,
                  "-",
                  "-",
                  reference.time_s,
                  "-",
                  reference.refined.empty() ? reference.message.c_str()
                                            : reference.refined.c_str());
    table << line;
  }
  return table.str();
}

}  // namespace ceres_gait
