// Provenance of every file the tool writes, and the version check of every
// reader.
//
// A written JSON document carries, at its top level,
//   format_version  kFormatVersion: the layout of the tool's files (one
//                   number for result.json, sweep.json and comparison.json)
//   provenance      tool_version (the CMake project version), git_commit
//                   (the commit the build was configured from, "unknown"
//                   outside a git checkout), ceres_version, eigen_version,
//                   suitesparse_version (the headers built against),
//                   command_line (as SetProvenanceCommandLine recorded it,
//                   empty for a library caller that did not), date (UTC,
//                   ISO 8601, when written) and num_threads (the threads
//                   the command solves with, SetProvenanceThreads; 0 when
//                   not recorded).
// Readers accept files without format_version (written before it existed)
// and refuse a newer one with a one-line message (CheckFormatVersion).
#ifndef CERES_GAIT_IO_PROVENANCE_H_
#define CERES_GAIT_IO_PROVENANCE_H_

#include <string>

#include "nlohmann/json.hpp"

namespace ceres_gait {

// The layout version of the files written; raised when a reader of an older
// version would misread them.
constexpr int kFormatVersion = 1;

// The tool's version, e.g. "0.1.0".
const char* ToolVersion();
// The git commit the build was configured from, or "unknown".
const char* GitCommit();

// The text of `ceres_gait --version`: the tool, its commit and the
// versions of Ceres, Eigen and SuiteSparse, one per line.
std::string VersionReport();

// Record the command line (each argument quoted where the shell would need
// it) and the thread count for ProvenanceJson. Call them before the
// command's threads start.
void SetProvenanceCommandLine(int argc, const char* const* argv);
void SetProvenanceThreads(int num_threads);

// The "provenance" object described above.
nlohmann::json ProvenanceJson();

// Sets document["format_version"] and document["provenance"].
void AddProvenance(nlohmann::json* document);

// False with "<source>: format_version N is newer than this ceres_gait
// reads (kFormatVersion); ..." for a newer or malformed format_version.
bool CheckFormatVersion(const nlohmann::json& document,
                        const std::string& source,
                        std::string* error);

}  // namespace ceres_gait

#endif  // CERES_GAIT_IO_PROVENANCE_H_
