// Fuzzes the sweep-file reader (ReadSpeedSweepFile), which sweep --merge and
// refine SWEEP_DIR use, and the writer on what it accepts.
#include <cstddef>
#include <cstdint>
#include <string>

#include "ceres_gait/studies/speed_sweep_file.h"
#include "tests/fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = ceres_gait::WriteFuzzInput(data, size, "sweep.json");
  ceres_gait::SpeedSweepResult result;
  std::string error;
  if (ceres_gait::ReadSpeedSweepFile(path, &result, &error)) {
    ceres_gait::SpeedSweepJson(result);
  }
  return 0;
}
