#include "ceres_gait/io/provenance.h"

#include <ctime>
#include <string>

#include "Eigen/Core"
#include "ceres/version.h"
#if __has_include(<suitesparse/SuiteSparse_config.h>)
#include <suitesparse/SuiteSparse_config.h>
#endif

// CMake passes both (CMakeLists.txt); the fallbacks serve other builds.
#ifndef CERES_GAIT_VERSION
#define CERES_GAIT_VERSION "unknown"
#endif
#ifndef CERES_GAIT_GIT_COMMIT
#define CERES_GAIT_GIT_COMMIT "unknown"
#endif

namespace ceres_gait {
namespace {

std::string& RecordedCommandLine() {
  static std::string command_line;
  return command_line;
}

int recorded_threads = 0;

// `argument` as a shell reads it back: plain when it needs no quotes, in
// single quotes otherwise.
std::string ShellQuoted(const std::string& argument) {
  const bool plain = !argument.empty() &&
                     argument.find_first_not_of(
                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQ"
                         "RSTUVWXYZ0123456789_-+=/.,:@%") == std::string::npos;
  if (plain) return argument;
  std::string quoted = "'";
  for (char c : argument)
    quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm utc = {};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

std::string EigenVersion() {
  return std::to_string(EIGEN_WORLD_VERSION) + "." +
         std::to_string(EIGEN_MAJOR_VERSION) + "." +
         std::to_string(EIGEN_MINOR_VERSION);
}

std::string SuiteSparseVersion() {
#ifdef SUITESPARSE_MAIN_VERSION
  return std::to_string(SUITESPARSE_MAIN_VERSION) + "." +
         std::to_string(SUITESPARSE_SUB_VERSION) + "." +
         std::to_string(SUITESPARSE_SUBSUB_VERSION);
#else
  return "none";
#endif
}

}  // namespace

const char* ToolVersion() { return CERES_GAIT_VERSION; }

const char* GitCommit() { return CERES_GAIT_GIT_COMMIT; }

std::string VersionReport() {
  return std::string("ceres_gait ") + ToolVersion() + "\n" + "git commit " +
         GitCommit() + "\n" + "Ceres " + CERES_VERSION_STRING + "\n" +
         "Eigen " + EigenVersion() + "\n" + "SuiteSparse " +
         SuiteSparseVersion() + "\n";
}

void SetProvenanceCommandLine(int argc, const char* const* argv) {
  std::string command_line;
  for (int i = 0; i < argc; ++i) {
    if (i > 0) command_line += " ";
    command_line += ShellQuoted(argv[i]);
  }
  RecordedCommandLine() = command_line;
}

void SetProvenanceThreads(int num_threads) { recorded_threads = num_threads; }

nlohmann::json ProvenanceJson() {
  return {{"tool_version", ToolVersion()},
          {"git_commit", GitCommit()},
          {"ceres_version", CERES_VERSION_STRING},
          {"eigen_version", EigenVersion()},
          {"suitesparse_version", SuiteSparseVersion()},
          {"command_line", RecordedCommandLine()},
          {"date", UtcNow()},
          {"num_threads", recorded_threads}};
}

void AddProvenance(nlohmann::json* document) {
  (*document)["format_version"] = kFormatVersion;
  (*document)["provenance"] = ProvenanceJson();
}

bool CheckFormatVersion(const nlohmann::json& document,
                        const std::string& source,
                        std::string* error) {
  if (!document.is_object() || !document.contains("format_version")) {
    return true;
  }
  const nlohmann::json& version = document["format_version"];
  if (!version.is_number_integer() || version.get<int>() < 0) {
    *error = source + ": format_version: expected an integer >= 0";
    return false;
  }
  if (version.get<int>() > kFormatVersion) {
    *error = source + ": format_version " + std::to_string(version.get<int>()) +
             " is newer than this ceres_gait (" + ToolVersion() + ") reads (" +
             std::to_string(kFormatVersion) + "); use a newer ceres_gait";
    return false;
  }
  return true;
}

}  // namespace ceres_gait
