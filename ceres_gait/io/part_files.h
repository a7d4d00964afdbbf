// The files of a sharded study's parts, for a merge: each part is a file, or
// a directory whose "<stem>.json" and "<stem>_shard*.json" are taken (sorted
// by name), e.g. stem "sweep" for sweep.json and sweep_shard1of2.json.
#ifndef CERES_GAIT_IO_PART_FILES_H_
#define CERES_GAIT_IO_PART_FILES_H_

#include <filesystem>
#include <string>
#include <vector>

namespace ceres_gait {

// False with "<command>: <part>: no such file or directory", "...: no
// <stem>.json or <stem>_shard*" or "<command>: give the parts ..." when a
// part is missing or nothing was found; `command` prefixes the message
// (e.g. "sweep --merge").
bool FindPartFiles(const std::vector<std::string>& parts,
                   const std::string& stem,
                   const std::string& command,
                   std::vector<std::filesystem::path>* files,
                   std::string* error);

}  // namespace ceres_gait

#endif  // CERES_GAIT_IO_PART_FILES_H_
