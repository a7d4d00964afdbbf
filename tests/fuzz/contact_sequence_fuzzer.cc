// Fuzzes the contact-sequence parser of refine --sequence
// (ParseContactSequence) on the built-in hopper and biped problems.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "ceres_gait/studies/refine.h"
#include "ceres_gait/transcription/builtin_problems.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::vector<ceres_gait::ProblemSpec> specs = [] {
    std::vector<ceres_gait::ProblemSpec> loaded;
    for (const char* name : {"hopper_hop", "biped"}) {
      ceres_gait::ProblemSpec spec;
      std::string error;
      if (ceres_gait::LoadProblem(name, &spec, &error)) loaded.push_back(spec);
    }
    return loaded;
  }();
  const std::string text(reinterpret_cast<const char*>(data), size);
  const ceres_gait::ShootingOptions options;
  for (const ceres_gait::ProblemSpec& spec : specs) {
    std::vector<ceres_gait::ShootingPhase> phases;
    std::string error;
    ceres_gait::ParseContactSequence(spec, text, options, &phases, &error);
  }
  return 0;
}
