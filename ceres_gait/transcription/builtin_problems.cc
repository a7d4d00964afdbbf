#include "ceres_gait/transcription/builtin_problems.h"

#include <fstream>
#include <sstream>

namespace ceres_gait {

std::string BuiltinProblemNames() {
  std::string names;
  for (const BuiltinProblem& problem : BuiltinProblems()) {
    if (!names.empty()) names += ", ";
    names += problem.name;
  }
  return names;
}

bool LoadProblemText(const std::string& name_or_path,
                     std::string* text,
                     std::string* source,
                     std::string* error) {
  for (const BuiltinProblem& problem : BuiltinProblems()) {
    if (name_or_path == problem.name) {
      *text = problem.text;
      *source = std::string("problems/") + problem.name + ".json";
      return true;
    }
  }
  std::ifstream file(name_or_path);
  if (!file) {
    *error = "PROBLEM: '" + name_or_path + "' is neither a built-in problem (" +
             BuiltinProblemNames() + ") nor a readable problem file";
    return false;
  }
  std::stringstream contents;
  contents << file.rdbuf();
  *text = contents.str();
  *source = name_or_path;
  return true;
}

bool LoadProblem(const std::string& name_or_path,
                 ProblemSpec* spec,
                 std::string* error) {
  std::string text, source;
  return LoadProblemText(name_or_path, &text, &source, error) &&
         ParseProblemSpec(text, source, spec, error);
}

}  // namespace ceres_gait
