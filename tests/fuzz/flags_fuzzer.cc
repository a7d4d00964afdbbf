// Fuzzes the command line's flag parser: the input, split at newlines, is
// the argument list; ParseCommandLine, then every flag reader and the
// mapping of the flags onto a built-in problem (ApplyProblemFlags,
// ParseProblemSpec, CheckProblemSize), as the command runs them before any
// work. Nothing is solved or written.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "apps/ceres_gait/flags.h"
#include "ceres_gait/io/input_limits.h"
#include "ceres_gait/transcription/builtin_problems.h"
#include "ceres_gait/transcription/problem_spec.h"
#include "nlohmann/json.hpp"

namespace ceres_gait {
namespace cli {
namespace {

void ReadEveryFlag(const ParsedCommandLine& command_line) {
  std::string error;
  int jobs = 0, index = 0, count = 0;
  bool up = false, down = false, reference = false;
  std::vector<double> values;
  std::vector<int> intervals;
  std::vector<Scheme> schemes;
  ShootingOptions shooting;
  JobsFlag(&jobs, &error);
  SweepApexHeights(&values, &error);
  SweepSpeeds(&values, &error);
  DirectionsFlag(&up, &down, &error);
  ShardFlag(&index, &count, &error);
  // As the command does: the finer grids only after valid shooting flags.
  if (ShootingFlags(&shooting, &error)) {
    FinerIntervalsFlag(&intervals, &error);
    FinerIntervalsFlag(/*previous_grid=*/3, &intervals, &error);
  }
  ShootingReferenceFlag(&reference, &error);
  ComparisonTimeSteps(&values, &error);
  SchemesFlag(&schemes, &error);
  OutputDirectory(command_line.set_flags, "fuzz");
  for (const char* problem : {"hopper_hop", "biped"}) {
    std::string text, source;
    if (!LoadProblemText(problem, &text, &source, &error)) continue;
    nlohmann::json document = nlohmann::json::parse(text);
    if (!ApplyProblemFlags(command_line.set_flags, &document, &error)) {
      continue;
    }
    ProblemSpec spec;
    // As the command line's LoadSpec: a flag's bytes that are not UTF-8
    // are replaced (a plain dump() throws on them).
    const std::string with_flags =
        document.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    if (ParseProblemSpec(with_flags, source, &spec, &error)) {
      CheckProblemSize(spec, /*solves_at_once=*/1, &error);
    }
  }
}

}  // namespace
}  // namespace cli
}  // namespace ceres_gait

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> arguments = {"ceres_gait"};
  std::istringstream lines(
      std::string(reinterpret_cast<const char*>(data), size));
  for (std::string line; std::getline(lines, line);) {
    arguments.push_back(line);
    if (arguments.size() > 64) break;
  }
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  argv.push_back(nullptr);
  ceres_gait::cli::ParsedCommandLine command_line;
  std::string error;
  if (ceres_gait::cli::ParseCommandLine(static_cast<int>(arguments.size()),
                                        argv.data(),
                                        &command_line,
                                        &error)) {
    ceres_gait::cli::ReadEveryFlag(command_line);
  }
  return 0;
}
