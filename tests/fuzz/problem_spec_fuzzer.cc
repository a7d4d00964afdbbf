// Fuzzes the problem-file parser (ParseProblemSpec) and, for what it accepts,
// the size check the command applies before a solve (CheckProblemSize) and
// the spec's JSON round trip.
#include <cstddef>
#include <cstdint>
#include <string>

#include "ceres_gait/io/input_limits.h"
#include "ceres_gait/transcription/problem_spec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ceres_gait::ProblemSpec spec;
  std::string error;
  if (!ceres_gait::ParseProblemSpec(text, "fuzz.json", &spec, &error)) {
    return 0;
  }
  ceres_gait::CheckProblemSize(spec, /*solves_at_once=*/1, &error);
  ceres_gait::ProblemSpec again;
  ceres_gait::ParseProblemSpec(
      ceres_gait::ProblemSpecToJson(spec), "round trip", &again, &error);
  return 0;
}
