// For the fuzz harnesses whose parser reads a file: the input written to a
// file of this process's own, whose path the parser is given.
#ifndef CERES_GAIT_TESTS_FUZZ_FUZZ_INPUT_FILE_H_
#define CERES_GAIT_TESTS_FUZZ_FUZZ_INPUT_FILE_H_

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace ceres_gait {

// Writes data to <temp>/ceres_gait_fuzz_<pid>/<name> and returns its path.
inline std::string WriteFuzzInput(const uint8_t* data,
                                  size_t size,
                                  const std::string& name) {
  static const std::filesystem::path directory =
      std::filesystem::temp_directory_path() /
      ("ceres_gait_fuzz_" + std::to_string(static_cast<long>(getpid())));
  std::filesystem::create_directories(directory);
  const std::string path = (directory / name).string();
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file != nullptr) {
    std::fwrite(data, 1, size, file);
    std::fclose(file);
  }
  return path;
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_TESTS_FUZZ_FUZZ_INPUT_FILE_H_
