// Fuzzes the readers of result.json: the warm start (ReadInitialGuess, on
// the hopper and the biped), the collocation result refine starts from
// (ReadCollocationResult), and the shooting result refine continues and
// resimulate reads (ReadRefinement, ReadShootingResult).
#include <cstddef>
#include <cstdint>
#include <string>

#include "ceres_gait/io/result_reader.h"
#include "ceres_gait/models/model_catalog.h"
#include "ceres_gait/studies/refine.h"
#include "tests/fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path =
      ceres_gait::WriteFuzzInput(data, size, "result.json");
  std::string error;
  for (const char* name : {"hopper1d", "planar_biped"}) {
    ceres_gait::ModelDescription model;
    if (!ceres_gait::FindModelDescription(name, &model)) continue;
    ceres_gait::Trajectory guess;
    ceres_gait::ReadInitialGuess(path, model, /*num_knots=*/7, &guess, &error);
  }
  ceres_gait::CollocationResult collocation;
  ceres_gait::ReadCollocationResult(path, &collocation, &error);
  ceres_gait::Refinement refinement;
  ceres_gait::ShootingOptions options;
  ceres_gait::ReadRefinement(path, &refinement, &options, &error);
  ceres_gait::ProblemSpec spec;
  ceres_gait::ShootingSolution solution;
  ceres_gait::ReadShootingResult(path, &spec, &solution, &error);
  return 0;
}
