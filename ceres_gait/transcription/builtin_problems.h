// The built-in problems: the problem files under problems/, compiled into the
// library at build time (cmake/embed_problems.cmake), looked up by name.
#ifndef CERES_GAIT_TRANSCRIPTION_BUILTIN_PROBLEMS_H_
#define CERES_GAIT_TRANSCRIPTION_BUILTIN_PROBLEMS_H_

#include <string>
#include <vector>

#include "ceres_gait/transcription/problem_spec.h"

namespace ceres_gait {

struct BuiltinProblem {
  const char* name;  // the file name without .json
  const char* text;  // the file's JSON text
};

// Every built-in problem, in file-name order.
const std::vector<BuiltinProblem>& BuiltinProblems();

// "hopper_passive, ..." for help texts and error messages.
std::string BuiltinProblemNames();

// The text of PROBLEM (a built-in name, or else a path to a problem file) and
// the name to use for it in messages. Returns false with a one-line *error.
bool LoadProblemText(const std::string& name_or_path,
                     std::string* text,
                     std::string* source,
                     std::string* error);

// Resolves PROBLEM as the CLI takes it: a built-in name, or else a path to a
// problem file. Returns false with a one-line *error.
bool LoadProblem(const std::string& name_or_path,
                 ProblemSpec* spec,
                 std::string* error);

}  // namespace ceres_gait

#endif  // CERES_GAIT_TRANSCRIPTION_BUILTIN_PROBLEMS_H_
