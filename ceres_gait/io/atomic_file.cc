#include "ceres_gait/io/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace ceres_gait {
namespace {

std::atomic<int> num_failed_writes{0};

std::string TemporaryPath(const std::string& path) {
  return path + ".tmp." + std::to_string(static_cast<long>(getpid()));
}

// Writes `text` to `temporary` and syncs it. False with *error naming `path`
// and the system's reason (e.g. "No space left on device"); the temporary is
// removed then.
bool WriteTemporary(const std::string& path,
                    const std::string& temporary,
                    const std::string& text,
                    std::string* error) {
  std::FILE* file = std::fopen(temporary.c_str(), "wb");
  if (file == nullptr) {
    *error = path + ": cannot be written (" + std::strerror(errno) + ")";
    return false;
  }
  bool written =
      std::fwrite(text.data(), 1, text.size(), file) == text.size() &&
      std::fflush(file) == 0 && fsync(fileno(file)) == 0;
  const int write_errno = errno;
  written = std::fclose(file) == 0 && written;
  if (!written) {
    std::remove(temporary.c_str());
    *error = path + ": writing failed (" +
             std::strerror(write_errno != 0 ? write_errno : errno) + ")";
    return false;
  }
  return true;
}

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

bool WriteFilesAtomically(const std::vector<FileText>& files,
                          std::string* error) {
  std::vector<std::string> temporaries;
  const auto remove_temporaries = [&temporaries] {
    for (const std::string& temporary : temporaries) {
      std::remove(temporary.c_str());
    }
  };
  for (const FileText& file : files) {
    errno = 0;
    if (!WriteTemporary(
            file.path, TemporaryPath(file.path), file.text, error)) {
      remove_temporaries();
      ++num_failed_writes;
      return false;
    }
    temporaries.push_back(TemporaryPath(file.path));
  }
  for (size_t i = 0; i < files.size(); ++i) {
    if (std::rename(temporaries[i].c_str(), files[i].path.c_str()) != 0) {
      *error =
          files[i].path + ": writing failed (" + std::strerror(errno) + ")";
      remove_temporaries();
      ++num_failed_writes;
      return false;
    }
  }
  return true;
}

bool WriteFileAtomically(const std::string& path,
                         const std::string& text,
                         std::string* error) {
  return WriteFilesAtomically({{path, text}}, error);
}

int NumFailedWrites() { return num_failed_writes.load(); }

}  // namespace ceres_gait
