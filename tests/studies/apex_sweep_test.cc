// The hopper's apex-height sweep (ceres_gait/studies/apex_sweep.h) on two
// heights with the partial trapezoid: a point per height, written with its
// result directory, the second warm-started from the first when that wins;
// and a sweep whose stop is already requested solves nothing and writes no
// point.
#include "ceres_gait/studies/apex_sweep.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "ceres_gait/transcription/builtin_problems.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"

namespace ceres_gait {
namespace {

namespace fs = std::filesystem;

ApexSweepOptions TwoHeights(const fs::path& directory) {
  ApexSweepOptions options;
  std::string error;
  EXPECT_TRUE(LoadProblem("hopper_hop", &options.problem, &error)) << error;
  options.apex_heights = {1.2, 1.3};
  options.schemes = {Scheme::kPartialTrapezoid};
  options.output_dir = directory.string();
  return options;
}

TEST(ApexSweep, SolvesEveryHeightAndStopsWhenAsked) {
  const fs::path directory =
      fs::temp_directory_path() /
      ("ceres_gait_apex_sweep_" + std::to_string(::getpid()));
  fs::remove_all(directory);
  std::vector<ApexSweepPoint> points;
  std::string error;
  ASSERT_TRUE(RunApexSweep(TwoHeights(directory / "all"), &points, &error))
      << error;
  ASSERT_EQ(points.size(), 2u);
  for (const ApexSweepPoint& point : points) {
    SCOPED_TRACE(point.apex_height);
    EXPECT_TRUE(point.usable) << point.message;
    EXPECT_GT(point.positive_work, 0.0);
    EXPECT_TRUE(
        fs::exists(directory / "all" / point.directory / "result.json"));
  }
  EXPECT_TRUE(points[0].warm_start.empty());  // no neighbour below 1.2
  // A higher hop costs more work.
  EXPECT_GT(points[1].positive_work, points[0].positive_work);

  std::atomic<bool> stop{true};
  ApexSweepOptions stopped = TwoHeights(directory / "stopped");
  stopped.problem.homotopy.stop_requested = &stop;
  stopped.shooting_reference = true;
  std::vector<ApexSweepReference> references;
  ASSERT_TRUE(RunApexSweep(stopped, &points, &error, &references)) << error;
  EXPECT_TRUE(points.empty());
  EXPECT_TRUE(references.empty());
  for (const auto& entry : fs::directory_iterator(directory / "stopped")) {
    EXPECT_FALSE(entry.is_directory()) << entry.path();
  }
  std::ifstream file(directory / "stopped" / "sweep.json");
  const nlohmann::json sweep = nlohmann::json::parse(file);
  EXPECT_TRUE(sweep["points"].empty());
  EXPECT_FALSE(sweep.contains("reference"));
  fs::remove_all(directory);
}

}  // namespace
}  // namespace ceres_gait
