// Reading a shooting result.json back: the problem and, of the solution, the
// phases, the grid, the nodes' times, states and torques, the penalty and
// multipliers a continuation starts from and the outer loop's state of a
// checkpoint. The file is written by WriteRefinement
// (ceres_gait/studies/refinement_file.h, which describes its keys).
#ifndef CERES_GAIT_IO_SHOOTING_RESULT_READER_H_
#define CERES_GAIT_IO_SHOOTING_RESULT_READER_H_

#include <string>

#include "ceres_gait/shooting/multiple_shooting.h"
#include "ceres_gait/transcription/problem_spec.h"
#include "nlohmann/json.hpp"

namespace ceres_gait {

// The result.json a result path names: `path` itself when it is a .json
// file, else path/result.json.
std::string ResultJsonFile(const std::string& path);

// Reads and parses the JSON file `file`; false with a one-line *error naming
// the file when it cannot be read or is not JSON.
bool ReadJsonFile(const std::string& file,
                  nlohmann::json* result,
                  std::string* error);

// Reads a shooting result written by WriteRefinement (RESULT_DIR/
// result.json or the file itself, method "multiple_shooting"): its problem,
// and of the solution what a re-simulation needs (the phases, the grid, the
// nodes' times, states and torques). False with a one-line *error naming the
// file and the field that is missing or inconsistent.
bool ReadShootingResult(const std::string& result_path,
                        ProblemSpec* spec,
                        ShootingSolution* solution,
                        std::string* error);

// ReadShootingResult on `root`, the parsed text of `file` (named in *error).
// Besides what a re-simulation needs, *solution gets the penalty and
// multipliers of a continuation and the outer loop's state of a checkpoint
// when the file records them.
bool ParseShootingResult(const std::string& file,
                         const nlohmann::json& root,
                         ProblemSpec* spec,
                         ShootingSolution* solution,
                         std::string* error);

// True when result_path (RESULT_DIR or its result.json) holds a shooting
// result (method "multiple_shooting").
bool IsShootingResult(const std::string& result_path);

// A one-line error about a field of a result file: "FILE: FIELD: WHY" into
// *error, and false, so that a parser returns fail(field, why).
class FieldError {
 public:
  FieldError(const std::string& file, std::string* error)
      : file_(file), error_(error) {}
  bool operator()(const std::string& field, const std::string& why) const {
    *error_ = file_ + ": " + field + ": " + why;
    return false;
  }

 private:
  const std::string& file_;
  std::string* error_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_IO_SHOOTING_RESULT_READER_H_
