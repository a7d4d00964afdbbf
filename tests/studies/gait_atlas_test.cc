// The gait atlas (ceres_gait/studies/gait_atlas.h) at small size: the biped
// at N = 12, v = 0.4 and 0.5, backward Euler, leg stiffness k_l = 5 and 10.
// Each row is the speed sweep of that stiffness, point for point (an
// independent RunSpeedSweep with the parameter set in the problem is the
// oracle), and every result it points at was solved with that stiffness;
// atlas.json reads back to the same rows; a rerun solves nothing; shards
// merged give the same atlas; bad options are one-line errors that write
// nothing; malformed atlas files name the field.
#include "ceres_gait/studies/gait_atlas.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "ceres_gait/studies/gait_atlas_file.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/small_biped_problem.h"

namespace ceres_gait {
namespace {

namespace fs = std::filesystem;

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream file(path);
  if (!file) {
    ADD_FAILURE() << path << ": cannot open";
    return nlohmann::json();
  }
  return nlohmann::json::parse(file);
}

GaitAtlasOptions SmallAtlas(const fs::path& directory) {
  GaitAtlasOptions options;
  options.sweep.problem = SmallBipedSpec(12);
  options.sweep.speeds = {0.4, 0.5};
  options.sweep.schemes = {Scheme::kBackwardEuler};
  options.sweep.downward = false;
  options.sweep.restarts = 0;
  options.sweep.relaxed_warm_start = false;
  options.sweep.penalty_first_stage_starts = false;
  options.sweep.jobs = 2;
  options.parameter = "k_l";
  options.values = {10.0, 5.0, 10.0};  // unsorted, repeated on purpose
  options.output_dir = directory.string();
  options.progress = false;
  return options;
}

void ExpectSamePoints(const SpeedSweepResult& expected,
                      const SpeedSweepResult& actual) {
  ASSERT_EQ(actual.points.size(), expected.points.size());
  for (size_t i = 0; i < expected.points.size(); ++i) {
    EXPECT_EQ(actual.points[i].speed, expected.points[i].speed);
    EXPECT_EQ(actual.points[i].usable, expected.points[i].usable);
    EXPECT_EQ(actual.points[i].label, expected.points[i].label);
    EXPECT_NEAR(actual.points[i].cost_of_transport,
                expected.points[i].cost_of_transport,
                1e-9);
  }
}

// Each row is the plain speed sweep of its stiffness, and the winners'
// result files were solved with it.
void ExpectRowsAreSweeps(const fs::path& directory,
                         const GaitAtlasOptions& options,
                         const GaitAtlasResult& atlas) {
  ASSERT_EQ(atlas.rows.size(), 2u);
  EXPECT_EQ(atlas.rows[0].value, 5.0);
  EXPECT_EQ(atlas.rows[1].value, 10.0);
  EXPECT_EQ(atlas.problem_value, 10.0);  // the biped's default k_l
  for (const GaitAtlasRow& row : atlas.rows) {
    SCOPED_TRACE("k_l = " + std::to_string(row.value));
    EXPECT_EQ(row.directory, GaitAtlasRowDirectory("k_l", row.value));
    ASSERT_EQ(row.sweep.points.size(), 2u);
    for (const SpeedSweepPoint& point : row.sweep.points) {
      EXPECT_TRUE(point.usable) << point.message;
      const nlohmann::json solved =
          ReadJson(directory / "atlas" / row.directory / point.directory /
                   "result.json");
      EXPECT_EQ(solved["model"]["parameters"]["k_l"].get<double>(), row.value);
    }
    SpeedSweepOptions plain = options.sweep;
    plain.problem.model_parameters["k_l"] = row.value;
    plain.output_dir = (directory / "plain" / row.directory).string();
    plain.progress = false;
    SpeedSweepResult sweep;
    std::string error;
    ASSERT_TRUE(RunSpeedSweep(plain, &sweep, &error)) << error;
    ExpectSamePoints(sweep, row.sweep);
  }
  // The stiffness matters: a softer leg walks at another cost.
  EXPECT_GT(std::abs(atlas.rows[0].sweep.points[0].cost_of_transport -
                     atlas.rows[1].sweep.points[0].cost_of_transport),
            1e-4);
}

void ExpectFileReadsBack(const fs::path& directory,
                         const GaitAtlasResult& atlas) {
  GaitAtlasResult read;
  std::string error;
  ASSERT_TRUE(
      ReadGaitAtlasFile((directory / "atlas.json").string(), &read, &error))
      << error;
  EXPECT_EQ(read.problem, atlas.problem);
  EXPECT_EQ(read.parameter, "k_l");
  ASSERT_EQ(read.rows.size(), atlas.rows.size());
  for (size_t i = 0; i < atlas.rows.size(); ++i) {
    EXPECT_EQ(read.rows[i].value, atlas.rows[i].value);
    ExpectSamePoints(atlas.rows[i].sweep, read.rows[i].sweep);
  }
  // The map for readers of the one file: a point per value and speed, each
  // naming a result directory that exists.
  const nlohmann::json file = ReadJson(directory / "atlas.json");
  ASSERT_EQ(file["points"].size(), 4u);
  for (const nlohmann::json& point : file["points"]) {
    EXPECT_TRUE(fs::exists(directory / point["directory"].get<std::string>() /
                           "result.json"));
  }
}

void ExpectRerunSolvesNothing(const GaitAtlasOptions& options,
                              const GaitAtlasResult& atlas) {
  GaitAtlasResult rerun;
  std::string error;
  ASSERT_TRUE(RunGaitAtlas(options, &rerun, &error)) << error;
  ASSERT_EQ(rerun.rows.size(), atlas.rows.size());
  for (size_t i = 0; i < atlas.rows.size(); ++i) {
    ExpectSamePoints(atlas.rows[i].sweep, rerun.rows[i].sweep);
    for (const SpeedSweepPoint& point : rerun.rows[i].sweep.points) {
      for (const SweepCandidate& candidate : point.candidates) {
        EXPECT_TRUE(candidate.reused) << candidate.directory;
      }
    }
  }
}

// Shards 1/2 and 2/2 in the atlas's directory (each reads the sweeps the
// full atlas solved), merged elsewhere.
void ExpectShardsMerge(const fs::path& directory,
                       GaitAtlasOptions options,
                       const GaitAtlasResult& atlas) {
  std::vector<std::string> parts;
  for (int shard = 1; shard <= 2; ++shard) {
    options.shard_index = shard;
    options.shard_count = 2;
    options.output_dir = (directory / "atlas").string();
    GaitAtlasResult part;
    std::string error;
    ASSERT_TRUE(RunGaitAtlas(options, &part, &error)) << error;
    ASSERT_EQ(part.rows.size(), 1u);
    EXPECT_TRUE(fs::exists(options.output_dir + "/atlas_shard" +
                           std::to_string(shard) + "of2.json"));
  }
  parts.push_back((directory / "atlas" / "atlas_shard1of2.json").string());
  parts.push_back((directory / "atlas" / "atlas_shard2of2.json").string());
  GaitAtlasResult merged;
  std::string error;
  const fs::path merged_dir = directory / "merged";
  ASSERT_TRUE(MergeGaitAtlases(parts, merged_dir.string(), &merged, &error))
      << error;
  ASSERT_EQ(merged.rows.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(merged.rows[i].value, atlas.rows[i].value);
    ExpectSamePoints(atlas.rows[i].sweep, merged.rows[i].sweep);
  }
  GaitAtlasResult read;
  ASSERT_TRUE(
      ReadGaitAtlasFile((merged_dir / "atlas.json").string(), &read, &error))
      << error;
  EXPECT_EQ(read.rows.size(), 2u);
  EXPECT_EQ(read.rows[0].directory, "../atlas/k_l_5");
}

TEST(GaitAtlas, SmallAtlasEndToEnd) {
  const fs::path directory = fs::temp_directory_path() /
                             ("ceres_gait_atlas_" + std::to_string(::getpid()));
  fs::remove_all(directory);
  const GaitAtlasOptions options = SmallAtlas(directory / "atlas");
  GaitAtlasResult atlas;
  std::string error;
  ASSERT_TRUE(RunGaitAtlas(options, &atlas, &error)) << error;
  {
    SCOPED_TRACE("rows are the sweeps of their stiffness");
    ExpectRowsAreSweeps(directory, options, atlas);
  }
  {
    SCOPED_TRACE("atlas.json");
    ExpectFileReadsBack(directory / "atlas", atlas);
  }
  {
    SCOPED_TRACE("rerun");
    ExpectRerunSolvesNothing(options, atlas);
  }
  {
    SCOPED_TRACE("shards and merge");
    ExpectShardsMerge(directory, options, atlas);
  }
  const std::string table = GaitAtlasTable(atlas);
  EXPECT_NE(table.find("backward_euler: gait and COT by speed"),
            std::string::npos)
      << table;
  fs::remove_all(directory);
}

TEST(GaitAtlas, BadOptionsAreOneLineErrorsThatWriteNothing) {
  const fs::path directory =
      fs::temp_directory_path() /
      ("ceres_gait_atlas_bad_" + std::to_string(::getpid()));
  fs::remove_all(directory);
  struct Case {
    std::string parameter;
    std::vector<double> values;
    int shard_index, shard_count;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"k_x", {5.0}, 1, 1, "--parameter=k_x: not a parameter of the model"},
      {"k_l", {5.0, -1.0}, 1, 1, "k_l"},
      {"k_l", {}, 1, 1, "--values: give at least one value"},
      {"k_l", {5.0, 10.0}, 3, 2, "--shard=3/2"},
      {"k_l", {5.0}, 1, 2, "2 shards for only 1 values"},
  };
  for (const Case& bad : cases) {
    GaitAtlasOptions options = SmallAtlas(directory);
    options.parameter = bad.parameter;
    options.values = bad.values;
    options.shard_index = bad.shard_index;
    options.shard_count = bad.shard_count;
    GaitAtlasResult result;
    std::string error;
    EXPECT_FALSE(RunGaitAtlas(options, &result, &error)) << bad.message;
    EXPECT_NE(error.find(bad.message), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    EXPECT_FALSE(fs::exists(directory)) << bad.message;
  }
}

TEST(GaitAtlasFile, MalformedFilesNameTheField) {
  const fs::path directory =
      fs::temp_directory_path() /
      ("ceres_gait_atlas_file_" + std::to_string(::getpid()));
  fs::remove_all(directory);
  fs::create_directories(directory);
  const auto read = [&](const std::string& text) {
    const fs::path path = directory / "atlas.json";
    std::ofstream(path) << text;
    GaitAtlasResult result;
    std::string error;
    EXPECT_FALSE(ReadGaitAtlasFile(path.string(), &result, &error)) << text;
    return error;
  };
  const std::string head =
      R"({"problem": "biped", "parameter": "k_l", "problem_value": 10, )"
      R"("wall_time_s": 1, )";
  EXPECT_NE(read("{").find("JSON"), std::string::npos);
  EXPECT_NE(read(R"({"problem": "biped"})").find("parameter: missing"),
            std::string::npos);
  EXPECT_NE(read(head + R"("rows": 3})").find("rows: must be a list"),
            std::string::npos);
  EXPECT_NE(read(head + R"("rows": [{"value": "5", "directory": "a"}]})")
                .find("rows[0].value: must be a number"),
            std::string::npos);
  EXPECT_NE(read(head + R"("rows": [{"value": 5, "directory": "k_l_5"}]})")
                .find("rows[0].directory: " +
                      (directory / "k_l_5" / "sweep.json").string() +
                      ": cannot open"),
            std::string::npos);
  fs::remove_all(directory);
}

}  // namespace
}  // namespace ceres_gait
