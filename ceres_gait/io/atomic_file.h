// Writing output files atomically: the text goes to a temporary file in the
// same directory, which is then renamed over the target, so a reader never
// sees a half-written result.json or trajectory.csv.
#ifndef CERES_GAIT_IO_ATOMIC_FILE_H_
#define CERES_GAIT_IO_ATOMIC_FILE_H_

#include <string>

namespace ceres_gait {

// Creates `directory` and its parents when missing. False with *error.
bool MakeDirectories(const std::string& directory, std::string* error);

// Writes `text` to `path` atomically. False with *error (and no file change).
bool WriteFileAtomically(const std::string& path,
                         const std::string& text,
                         std::string* error);

// How many MakeDirectories and WriteFileAtomically calls of this process
// have failed: a command whose study returned an error tells a failed write
// (a runtime failure) from bad input by it.
int NumFailedWrites();

}  // namespace ceres_gait

#endif  // CERES_GAIT_IO_ATOMIC_FILE_H_
