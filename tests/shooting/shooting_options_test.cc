// ShootingOptions::IsValid: the defaults are valid, and every field with a
// range is refused outside it (with NaN where the field is a double) by a
// message that names the field; SolveMultipleShooting refuses such options
// before it builds anything.
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "ceres_gait/shooting/multiple_shooting.h"
#include "ceres_gait/transcription/builtin_problems.h"
#include "ceres_gait/transcription/trajectory.h"
#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct BadOptions {
  std::string field;  // the name the message must contain
  std::function<void(ShootingOptions*)> spoil;
};

std::vector<BadOptions> AllBadOptions() {
  return {
      {"intervals_per_phase",
       [](ShootingOptions* o) { o->intervals_per_phase = 0; }},
      {"substeps", [](ShootingOptions* o) { o->substeps = 0; }},
      {"contact_threshold",
       [](ShootingOptions* o) { o->contact_threshold = 0.0; }},
      {"contact_threshold",
       [](ShootingOptions* o) { o->contact_threshold = kNaN; }},
      {"final_smoothing", [](ShootingOptions* o) { o->final_smoothing = 0.0; }},
      {"initial_smoothing",
       [](ShootingOptions* o) {
         o->initial_smoothing = 0.5 * o->final_smoothing;
       }},
      {"initial_smoothing",
       [](ShootingOptions* o) { o->initial_smoothing = kNaN; }},
      {"finer_grid_smoothing",
       [](ShootingOptions* o) { o->finer_grid_smoothing = 0.0; }},
      {"finer_grid_smoothing",
       [](ShootingOptions* o) { o->finer_grid_smoothing = kNaN; }},
      {"creep_tolerance",
       [](ShootingOptions* o) { o->creep_tolerance = kNaN; }},
      {"creep_outer_iterations",
       [](ShootingOptions* o) { o->creep_outer_iterations = 0; }},
      {"max_smoothing_restarts",
       [](ShootingOptions* o) { o->max_smoothing_restarts = -1; }},
      {"smoothing_violation",
       [](ShootingOptions* o) { o->smoothing_violation = 0.0; }},
      {"smoothing_violation",
       [](ShootingOptions* o) { o->smoothing_violation = kNaN; }},
      {"initial_penalty",
       [](ShootingOptions* o) { o->initial_penalty = -1.0; }},
      {"max_penalty",
       [](ShootingOptions* o) { o->max_penalty = 0.5 * o->initial_penalty; }},
      {"tolerance", [](ShootingOptions* o) { o->tolerance = 0.0; }},
      {"tolerance", [](ShootingOptions* o) { o->tolerance = kNaN; }},
      {"objective_tolerance",
       [](ShootingOptions* o) { o->objective_tolerance = -1e-5; }},
      {"objective_tolerance",
       [](ShootingOptions* o) { o->objective_tolerance = kNaN; }},
      {"max_outer_iterations",
       [](ShootingOptions* o) { o->max_outer_iterations = 0; }},
      {"max_iterations_per_solve",
       [](ShootingOptions* o) { o->max_iterations_per_solve = 0; }},
      {"newton_iterations",
       [](ShootingOptions* o) { o->newton_iterations = -1; }},
      {"num_threads", [](ShootingOptions* o) { o->num_threads = 0; }},
      {"min_phase_duration",
       [](ShootingOptions* o) { o->min_phase_duration = 0.0; }},
      {"min_phase_duration",
       [](ShootingOptions* o) {
         o->min_phase_duration = std::numeric_limits<double>::infinity();
       }},
      {"min_phase_duration",
       [](ShootingOptions* o) { o->min_phase_duration = kNaN; }},
  };
}

TEST(ShootingOptions, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(ShootingOptions().IsValid(&error)) << error;
}

TEST(ShootingOptions, EveryOutOfRangeFieldIsRefusedByName) {
  for (const BadOptions& bad : AllBadOptions()) {
    ShootingOptions options;
    bad.spoil(&options);
    std::string error;
    EXPECT_FALSE(options.IsValid(&error)) << bad.field;
    EXPECT_NE(error.find(bad.field), std::string::npos)
        << "'" << error << "' does not name " << bad.field;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
}

TEST(ShootingOptions, SolveRefusesInvalidOptionsBeforeBuilding) {
  ProblemSpec spec;
  std::string error;
  ASSERT_TRUE(LoadProblem("hopper_hop", &spec, &error)) << error;
  // Not a valid guess either: the options are checked first.
  const Trajectory empty;
  const std::vector<ShootingPhase> phases = {{0u, 1.0}};
  ShootingOptions options;
  options.substeps = 0;
  ShootingSolution solution;
  EXPECT_FALSE(
      SolveMultipleShooting(spec, empty, phases, options, &solution, &error));
  EXPECT_NE(error.find("substeps"), std::string::npos) << error;
}

}  // namespace
}  // namespace ceres_gait
