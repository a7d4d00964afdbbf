// The parts of a sharded study (a speed sweep over its speeds, an atlas over
// its values): which contiguous block of the items shard i of n takes, the
// name of the file a shard writes ("<stem>_shard<i>of<n>.json", the whole
// study "<stem>.json"), and the files a merge reads.
#ifndef CERES_GAIT_IO_PART_FILES_H_
#define CERES_GAIT_IO_PART_FILES_H_

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace ceres_gait {

// False with "<command>: --shard=I/N: expected I/N with 1 <= I <= N" unless
// 1 <= index <= count.
bool CheckShard(int index,
                int count,
                const std::string& command,
                std::string* error);

// The block [*first, *last) of `size` items that shard `index` of `count`
// (1-based, CheckShard's range) takes: the index-th of count contiguous
// blocks. False with "<command>: --shard: N shards for only M <items>" when
// there are more shards than items.
bool ShardBlock(size_t size,
                int index,
                int count,
                const std::string& command,
                const std::string& items,
                size_t* first,
                size_t* last,
                std::string* error);

// "<stem>.json" for the whole study (count 1), else
// "<stem>_shard<index>of<count>.json".
std::string PartFileName(const std::string& stem, int index, int count);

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
