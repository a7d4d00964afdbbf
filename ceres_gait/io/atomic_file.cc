#include "ceres_gait/io/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <system_error>

namespace ceres_gait {
namespace {

std::atomic<int> num_failed_writes{0};

}  // namespace

bool MakeDirectories(const std::string& directory, std::string* error) {
  std::error_code code;
  std::filesystem::create_directories(directory, code);
  if (code) {
    *error = directory + ": cannot create directory (" + code.message() + ")";
    ++num_failed_writes;
    return false;
  }
  return true;
}

bool WriteFileAtomically(const std::string& path,
                         const std::string& text,
                         std::string* error) {
  const std::string temporary =
      path + ".tmp." + std::to_string(static_cast<long>(getpid()));
  std::FILE* file = std::fopen(temporary.c_str(), "wb");
  if (file == nullptr) {
    *error = path + ": cannot be written";
    ++num_failed_writes;
    return false;
  }
  const bool written =
      std::fwrite(text.data(), 1, text.size(), file) == text.size() &&
      std::fflush(file) == 0 && fsync(fileno(file)) == 0;
  const bool closed = std::fclose(file) == 0;
  if (!written || !closed || std::rename(temporary.c_str(), path.c_str())) {
    std::remove(temporary.c_str());
    *error = path + ": writing failed";
    ++num_failed_writes;
    return false;
  }
  return true;
}

int NumFailedWrites() { return num_failed_writes.load(); }

}  // namespace ceres_gait
