#include "ceres_gait/io/part_files.h"

#include <algorithm>

namespace ceres_gait {

bool CheckShard(int index,
                int count,
                const std::string& command,
                std::string* error) {
  if (count >= 1 && index >= 1 && index <= count) return true;
  *error = command + ": --shard=" + std::to_string(index) + "/" +
           std::to_string(count) + ": expected I/N with 1 <= I <= N";
  return false;
}

bool ShardBlock(size_t size,
                int index,
                int count,
                const std::string& command,
                const std::string& items,
                size_t* first,
                size_t* last,
                std::string* error) {
  const size_t shards = static_cast<size_t>(count);
  if (shards > size) {
    *error = command + ": --shard: " + std::to_string(shards) +
             " shards for only " + std::to_string(size) + " " + items;
    return false;
  }
  *first = size * (index - 1) / shards;
  *last = size * index / shards;
  return true;
}

std::string PartFileName(const std::string& stem, int index, int count) {
  if (count == 1) return stem + ".json";
  return stem + "_shard" + std::to_string(index) + "of" +
         std::to_string(count) + ".json";
}

bool FindPartFiles(const std::vector<std::string>& parts,
                   const std::string& stem,
                   const std::string& command,
                   std::vector<std::filesystem::path>* files,
                   std::string* error) {
  namespace fs = std::filesystem;
  files->clear();
  const std::string shard_prefix = stem + "_shard";
  for (const std::string& part : parts) {
    const fs::path path(part);
    std::error_code code;
    if (fs::is_directory(path, code)) {
      std::vector<fs::path> found;
      for (const fs::directory_entry& entry : fs::directory_iterator(path)) {
        const std::string name = entry.path().filename().string();
        if (name == stem + ".json" || (name.rfind(shard_prefix, 0) == 0 &&
                                       entry.path().extension() == ".json")) {
          found.push_back(entry.path());
        }
      }
      if (found.empty()) {
        *error = command + ": " + part + ": no " + stem + ".json or " +
                 shard_prefix + "*";
        return false;
      }
      std::sort(found.begin(), found.end());
      files->insert(files->end(), found.begin(), found.end());
    } else if (fs::is_regular_file(path, code)) {
      files->push_back(path);
    } else {
      *error = command + ": " + part + ": no such file or directory";
      return false;
    }
  }
  if (files->empty()) {
    *error = command + ": give the parts (" + stem + " files or directories)";
    return false;
  }
  return true;
}

}  // namespace ceres_gait
