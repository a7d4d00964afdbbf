// The checks made before any work (ceres_gait/io/input_limits.h) and the
// all-or-nothing write of a result's files (ceres_gait/io/atomic_file.h).
#include "ceres_gait/io/input_limits.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "ceres_gait/io/atomic_file.h"
#include "ceres_gait/transcription/builtin_problems.h"
#include "gtest/gtest.h"
#include "tests/cli/test_directory.h"

namespace ceres_gait {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// A fresh directory_ per test.
using InputLimitsTest = TestDirectory;

TEST_F(InputLimitsTest, TheEstimateGrowsWithTheKnotsAndTheModel) {
  ProblemSpec hopper, biped;
  std::string error;
  ASSERT_TRUE(LoadProblem("hopper_hop", &hopper, &error)) << error;
  ASSERT_TRUE(LoadProblem("biped", &biped, &error)) << error;
  hopper.knots = biped.knots = 1000;
  // Measured peak memory at 1000 knots: hopper 10 MB, biped 110 MB; the
  // estimate is above it, within a small factor.
  EXPECT_GT(EstimatedSolveBytes(hopper), 10e6);
  EXPECT_LT(EstimatedSolveBytes(hopper), 100e6);
  EXPECT_GT(EstimatedSolveBytes(biped), 110e6);
  EXPECT_LT(EstimatedSolveBytes(biped), 1e9);
  const double per_thousand = EstimatedSolveBytes(biped);
  biped.knots = 2000;
  EXPECT_DOUBLE_EQ(EstimatedSolveBytes(biped), 2.0 * per_thousand);
  EXPECT_TRUE(CheckProblemSize(hopper, 1, &error)) << error;
  hopper.knots = kMaxKnots + 1;
  EXPECT_FALSE(CheckProblemSize(hopper, 1, &error));
  EXPECT_NE(error.find("time.knots"), std::string::npos) << error;
  EXPECT_NE(error.find("estimate"), std::string::npos) << error;
  EXPECT_GT(AvailableMemoryBytes(), 0.0);
  EXPECT_EQ(FormatBytes(1.5e9), "1.5 GB");
}

TEST_F(InputLimitsTest, ShootingGridLimits) {
  std::string error;
  EXPECT_TRUE(CheckShootingGrid(64, 8, &error));
  EXPECT_FALSE(CheckShootingGrid(kMaxShootingIntervals + 1, 1, &error));
  EXPECT_NE(error.find("--intervals"), std::string::npos) << error;
  EXPECT_FALSE(CheckShootingGrid(1, kMaxSubsteps + 1, &error));
  EXPECT_NE(error.find("--substeps"), std::string::npos) << error;
  EXPECT_FALSE(CheckShootingGrid(kMaxShootingIntervals, kMaxSubsteps, &error));
  EXPECT_NE(error.find("RK4 steps"), std::string::npos) << error;
}

TEST_F(InputLimitsTest, OutputDirectoryThatCannotBeWritten) {
  std::string error;
  const std::string file = (directory_ / "file").string();
  std::ofstream(file) << "x";
  EXPECT_TRUE(
      CheckOutputDirectory(directory_.string(), "--output_dir", &error));
  EXPECT_TRUE(CheckOutputDirectory(
      (directory_ / "new" / "deeper").string(), "--output_dir", &error));
  EXPECT_FALSE(fs::exists(directory_ / "new")) << "creates nothing";
  EXPECT_FALSE(CheckOutputDirectory(file, "--output_dir", &error));
  EXPECT_NE(error.find("--output_dir=" + file), std::string::npos) << error;
  EXPECT_NE(error.find("not a directory"), std::string::npos) << error;
  EXPECT_FALSE(CheckOutputDirectory(file + "/sub", "--output_dir", &error));
  EXPECT_FALSE(CheckOutputDirectory("", "--output_dir", &error));
}

// A pair of files whose second cannot be written leaves the first as it was.
TEST_F(InputLimitsTest, WriteFilesAtomicallyChangesAllOrNothing) {
  const std::string first = (directory_ / "trajectory.csv").string();
  const std::string second = (directory_ / "missing" / "result.json").string();
  std::string error;
  ASSERT_TRUE(WriteFileAtomically(first, "old", &error)) << error;
  EXPECT_FALSE(WriteFilesAtomically({{first, "new"}, {second, "new"}}, &error));
  EXPECT_NE(error.find("result.json"), std::string::npos) << error;
  EXPECT_NE(error.find("No such file or directory"), std::string::npos)
      << error;
  EXPECT_EQ(ReadText(first), "old");
  int entries = 0;
  for (const auto& entry : fs::directory_iterator(directory_)) {
    (void)entry;
    ++entries;
  }
  EXPECT_EQ(entries, 1) << "no temporary left";
  const std::string existing = (directory_ / "result.json").string();
  EXPECT_TRUE(
      WriteFilesAtomically({{first, "new"}, {existing, "new too"}}, &error));
  EXPECT_EQ(ReadText(first), "new");
  EXPECT_EQ(ReadText(existing), "new too");
}

}  // namespace
}  // namespace ceres_gait
