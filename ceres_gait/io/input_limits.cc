#include "ceres_gait/io/input_limits.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <system_error>

#include "ceres_gait/models/model_catalog.h"

namespace ceres_gait {
namespace {

// Per knot: a dense block of (variables per knot)^2 in the Jacobian, the
// normal equations and their factor, several copies of each through the
// homotopy's stages; and the residual blocks' own bookkeeping.
constexpr double kBytesPerSquaredVariable = 320.0;
constexpr double kBytesPerKnot = 8192.0;

// MemAvailable of /proc/meminfo in bytes; infinity when unknown.
double SystemAvailableBytes() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double kilobytes = 0.0;
  std::string unit;
  while (meminfo >> key >> kilobytes >> unit) {
    if (key == "MemAvailable:") return kilobytes * 1024.0;
  }
  const long pages = sysconf(_SC_AVPHYS_PAGES);
  const long page_size = sysconf(_SC_PAGESIZE);
  if (pages > 0 && page_size > 0) {
    return static_cast<double>(pages) * static_cast<double>(page_size);
  }
  return std::numeric_limits<double>::infinity();
}

// The soft limit `resource` in bytes; infinity when unlimited.
double ResourceLimitBytes(int resource) {
  rlimit limit;
  if (getrlimit(resource, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) {
    return std::numeric_limits<double>::infinity();
  }
  return static_cast<double>(limit.rlim_cur);
}

}  // namespace

double EstimatedSolveBytes(const ProblemSpec& spec) {
  ModelDescription model;
  if (!FindModelDescription(spec.model, &model)) return 0.0;
  const double variables = 2.0 * model.coordinates.size() +
                           model.inputs.size() + model.contact_forces.size() +
                           1.0;
  return static_cast<double>(spec.knots) *
         (kBytesPerSquaredVariable * variables * variables + kBytesPerKnot);
}

double AvailableMemoryBytes() {
  return std::min({SystemAvailableBytes(),
                   ResourceLimitBytes(RLIMIT_AS),
                   ResourceLimitBytes(RLIMIT_DATA)});
}

std::string FormatBytes(double bytes) {
  static const char* const kUnits[] = {"B", "kB", "MB", "GB", "TB", "PB"};
  int unit = 0;
  while (bytes >= 1000.0 && unit < 5) {
    bytes /= 1000.0;
    ++unit;
  }
  char text[32];
  std::snprintf(text, sizeof(text), "%.3g %s", bytes, kUnits[unit]);
  return text;
}

bool CheckProblemSize(const ProblemSpec& spec,
                      int solves_at_once,
                      std::string* error) {
  const double needed = EstimatedSolveBytes(spec) * std::max(1, solves_at_once);
  const std::string knots = std::to_string(spec.knots) + " knots";
  const std::string estimate =
      "a solve needs about " + FormatBytes(needed) + " (estimate)";
  if (spec.knots > kMaxKnots) {
    *error = "time.knots: " + knots + ": more than the limit of " +
             std::to_string(kMaxKnots) + "; " + estimate;
    return false;
  }
  const double available = AvailableMemoryBytes();
  if (needed > available) {
    *error = "time.knots: " + knots + ": " + estimate + ", more than the " +
             FormatBytes(available) + " this process can allocate";
    return false;
  }
  return true;
}

bool CheckShootingGrid(int intervals_per_phase,
                       int substeps,
                       std::string* error) {
  if (intervals_per_phase > kMaxShootingIntervals) {
    *error = "--intervals=" + std::to_string(intervals_per_phase) +
             ": more than the limit of " +
             std::to_string(kMaxShootingIntervals);
    return false;
  }
  if (substeps > kMaxSubsteps) {
    *error = "--substeps=" + std::to_string(substeps) +
             ": more than the limit of " + std::to_string(kMaxSubsteps);
    return false;
  }
  if (static_cast<int64_t>(intervals_per_phase) * substeps >
      kMaxShootingStepsPerPhase) {
    *error = "--intervals=" + std::to_string(intervals_per_phase) +
             " --substeps=" + std::to_string(substeps) +
             ": more than the limit of " +
             std::to_string(kMaxShootingStepsPerPhase) + " RK4 steps per phase";
    return false;
  }
  return true;
}

bool CheckOutputDirectory(const std::string& directory,
                          const std::string& what,
                          std::string* error) {
  namespace fs = std::filesystem;
  const std::string named = what + "=" + directory;
  if (directory.empty()) {
    *error = what + ": empty";
    return false;
  }
  std::error_code code;
  fs::path existing = fs::absolute(directory, code);
  if (code) {
    *error = named + ": " + code.message();
    return false;
  }
  // The nearest part of the path that exists must be a writable directory.
  while (!fs::exists(fs::symlink_status(existing, code)) &&
         existing.has_parent_path() && existing != existing.parent_path()) {
    existing = existing.parent_path();
  }
  if (!fs::is_directory(existing, code)) {
    *error =
        named + ": " + existing.string() + " exists and is not a directory";
    return false;
  }
  if (access(existing.c_str(), W_OK | X_OK) != 0) {
    *error = named + ": " + existing.string() + " is not writable";
    return false;
  }
  return true;
}

}  // namespace ceres_gait
