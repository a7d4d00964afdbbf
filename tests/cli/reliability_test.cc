// Reliability of the ceres_gait binary, end to end: no input crashes it (bad
// input is one line naming the field, exit 2, nothing written), and no fault
// loses work: a solve, a refine chain and a sweep killed with SIGKILL leave
// no corrupt file and resume to the result of an uninterrupted run; a
// file-size limit while writing is exit 3 with the previous result intact;
// non-finite residuals mid-solve end with a message and no NaN written. And
// determinism: the same command twice writes the same result (but for its
// timings), and a sweep with --jobs=2 finds the points of --jobs=1.
//
// The kills happen at points chosen by progress (a checkpoint or the Nth
// result file appears) and at random moments; no assertion depends on
// timing. The hopper and small biped sweeps keep the runs short.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/cli/test_directory.h"
#include "tests/cli/tool_process.h"

namespace ceres_gait {
namespace {

// Whether this build runs under AddressSanitizer (scripts/sanitize.sh).
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

namespace fs = std::filesystem;
using nlohmann::json;

class ReliabilityTest : public TestDirectory {
 protected:
  void SetUp() override {
    ASSERT_FALSE(ToolBinary().empty()) << "CERES_GAIT_BINARY is not set";
    TestDirectory::SetUp();
  }
  ToolResult Run(const std::string& arguments,
                 const std::string& shell_prefix = "") {
    return RunToEnd(
        arguments, Path("log_" + std::to_string(runs_++)), shell_prefix);
  }

  int runs_ = 0;
};

// The whole JSON document of a file; null when it does not parse.
json ReadJson(const std::string& path) {
  json document =
      json::parse(ReadText(path), nullptr, /*allow_exceptions=*/false);
  return document.is_discarded() ? json() : document;
}

// A document without its timings (keys ending in time_s) and its provenance
// (the date and the command line), which differ from run to run.
json WithoutTimings(json document) {
  if (document.is_object()) {
    for (auto it = document.begin(); it != document.end();) {
      const std::string& key = it.key();
      if ((key.size() >= 6 && key.compare(key.size() - 6, 6, "time_s") == 0) ||
          key == "provenance") {
        it = document.erase(it);
      } else {
        *it = WithoutTimings(*it);
        ++it;
      }
    }
  } else if (document.is_array()) {
    for (json& item : document) item = WithoutTimings(item);
  }
  return document;
}

// Kill delays drawn at random; printed so that a failure can be replayed.
double RandomDelay(double max_seconds) {
  static std::mt19937 generator(std::random_device{}());
  const double delay =
      std::uniform_real_distribution<double>(0.0, max_seconds)(generator);
  std::printf("kill after %.3f s\n", delay);
  return delay;
}

int CountFiles(const std::string& directory, const std::string& name) {
  std::error_code code;
  int count = 0;
  for (fs::recursive_directory_iterator it(directory, code), end;
       !code && it != end;
       it.increment(code)) {
    if (it->path().filename() == name) ++count;
  }
  return count;
}

// Every result.json under `directory` parses (none is half-written).
void ExpectEveryResultParses(const std::string& directory) {
  std::error_code code;
  for (fs::recursive_directory_iterator it(directory, code), end;
       !code && it != end;
       it.increment(code)) {
    const std::string name = it->path().filename().string();
    if (name == "result.json" || name == "sweep.json") {
      EXPECT_FALSE(ReadJson(it->path().string()).is_null()) << it->path();
    }
  }
}

TEST_F(ReliabilityTest,
       BadInputExitsTwoWithOneLineNamingTheFieldAndWritesNothing) {
  const std::string hop = Path("hop");
  ASSERT_EQ(Run("solve hopper_passive --h=0.5 --scheme=backward_euler "
                "--output_dir=" +
                hop)
                .exit_code,
            0);
  const std::string base =
      R"({"name": "x", "model": {"name": "hopper1d"}, "time": )";
  const std::string a_file = WriteFile("a_file", "not a directory");
  const std::string guess_model_number =
      WriteFile("guess.json", R"({"model": {"name": 5}, "trajectory": {},
                                  "h": 1})");
  const std::string guess_model_list =
      WriteFile("guess_list.json", R"({"model": [1], "trajectory": {},
                                       "h": 1})");
  struct BadInput {
    std::string arguments;
    std::string expected_in_message;
    std::string shell_prefix = "";
  };
  const std::vector<BadInput> inputs = {
      // Numbers out of their type's range.
      {"check " + WriteFile("overflow.json",
                            base + R"({"h": 0.1, "knots": 1e400})" + "}"),
       "1e400"},
      {"check " + WriteFile("wide.json",
                            base + R"({"h": 0.1, "knots": 5000000000})" + "}"),
       "time.knots"},
      {"check " + WriteFile("negative_wide.json",
                            base + R"({"h": 0.1, "knots": -5000000000})" + "}"),
       "time.knots"},
      {"solve " + WriteFile("seed.json", base + R"({"h": 0.1, "knots": 5},
                                   "seed": 18446744073709551615})"),
       "seed"},
      // Wrong types.
      {"check " + WriteFile("fraction.json",
                            base + R"({"h": 0.1, "knots": 2.5})" + "}"),
       "time.knots"},
      {"check " +
           WriteFile("string.json", base + R"({"h": "0.1", "knots": 5})" + "}"),
       "time.h"},
      // An empty file is an empty YAML document (problem files may be YAML).
      {"check " + WriteFile("empty.json", ""), "must hold an object"},
      {"check " + WriteFile("list.json", "[1, 2]"), "object"},
      // Sizes beyond the limit, and beyond the memory this process has.
      {"solve hopper_hop --knots=2000000000", "estimate"},
      {"solve biped --knots=200000", "can allocate", "ulimit -v 1000000;"},
      {"refine " + hop + " --intervals=2000000000", "--intervals"},
      {"refine " + hop + " --substeps=1000000", "--substeps"},
      {"refine " + hop + " --intervals=50000 --substeps=5000", "RK4 steps"},
      {"solve hopper_hop --knots=99999999999", "--knots"},
      // Warm starts that are not results.
      {"solve hopper_hop --initial_guess=" + guess_model_number, "model"},
      {"solve hopper_hop --initial_guess=" + guess_model_list, "model"},
      {"solve hopper_hop --initial_guess=" +
           WriteFile("guess_overflow.json", R"({"h": 1e999})"),
       "JSON"},
      {"sweep --merge " + WriteFile("sweep.json", R"({"points": [1e400]})"),
       "JSON"},
      {"refine " + hop + " --sequence=stance:1e400", "contact sequence"},
  };
  for (const BadInput& input : inputs) {
    SCOPED_TRACE(input.arguments);
    // AddressSanitizer reserves terabytes of shadow memory at start-up,
    // which a ulimit -v refuses before main runs.
    if (kAddressSanitizer && !input.shell_prefix.empty()) continue;
    // check writes nothing and takes no --output_dir.
    const std::string output_dir = Path("must_not_exist");
    const bool writes = input.arguments.rfind("check ", 0) != 0;
    const ToolResult run =
        Run(input.arguments + (writes ? " --output_dir=" + output_dir : ""),
            input.shell_prefix);
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find(input.expected_in_message), std::string::npos)
        << run.output;
    EXPECT_EQ(std::count(run.output.begin(), run.output.end(), '\n'), 1)
        << run.output;
    EXPECT_FALSE(fs::exists(output_dir));
  }
  // Output directories that cannot be written are refused before any work.
  for (const std::string& output_dir : {a_file, a_file + "/sub"}) {
    const ToolResult run = Run("solve hopper_hop --output_dir=" + output_dir);
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find("not a directory"), std::string::npos)
        << run.output;
    EXPECT_EQ(run.output.find("Homotopy"), std::string::npos) << run.output;
  }
  EXPECT_EQ(ReadText(a_file), "not a directory");
  if (geteuid() != 0) {  // root writes anywhere
    const std::string read_only = Path("read_only");
    fs::create_directories(read_only);
    fs::permissions(read_only, fs::perms::owner_read | fs::perms::owner_exec);
    const ToolResult run =
        Run("solve hopper_hop --output_dir=" + read_only + "/out");
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find("not writable"), std::string::npos) << run.output;
    fs::permissions(read_only, fs::perms::owner_all);
  }
}

// A failed write in a study (compare: a result per run, then
// comparison.json; sweep: a result per point, then sweep.json) exits 3 and
// names the file and the reason (which file fails first depends on the
// sizes: a 13-knot result.json fits in 8 kB where a 40-knot one does not).
TEST_F(ReliabilityTest, AFailedWriteInACompareOrASweepExitsThree) {
  for (const std::string& study :
       {std::string("compare hopper_passive --time_steps=0.5 "
                    "--schemes=backward_euler"),
        std::string("sweep hopper_hop --apex_heights=1.3:1.3:0.1 "
                    "--schemes=backward_euler")}) {
    SCOPED_TRACE(study);
    const ToolResult run =
        Run(study + " --output_dir=" + Path("study"), "ulimit -f 8;");
    EXPECT_EQ(run.exit_code, 3) << run.output;
    EXPECT_NE(run.output.find("File too large"), std::string::npos)
        << run.output;
    EXPECT_NE(run.output.find("writing failed"), std::string::npos)
        << run.output;
  }
}

// ulimit -f: the write fails with "File too large" (SIGXFSZ is ignored),
// the run exits 3, and the previous result is left byte for byte.
TEST_F(ReliabilityTest, FileSizeLimitKeepsThePreviousResult) {
  const std::string out = Path("out");
  ASSERT_EQ(Run("solve hopper_passive --h=0.5 --scheme=backward_euler "
                "--output_dir=" +
                out)
                .exit_code,
            0);
  const std::string result = ReadText(out + "/result.json");
  const std::string csv = ReadText(out + "/trajectory.csv");
  ASSERT_GT(result.size(), 8192u);
  // 8 blocks of 1 kB: less than the new result.json needs.
  const ToolResult run = Run(
      "solve hopper_passive --h=0.25 --scheme=backward_euler --output_dir=" +
          out,
      "ulimit -f 8;");
  EXPECT_EQ(run.exit_code, 3) << run.output;
  EXPECT_NE(run.output.find("File too large"), std::string::npos) << run.output;
  EXPECT_EQ(ReadText(out + "/result.json"), result);
  EXPECT_EQ(ReadText(out + "/trajectory.csv"), csv);
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(out)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"result.json", "trajectory.csv"}))
      << "no temporary left";
}

// Extreme but valid parameters make the residuals overflow inside the solve
// (gravity 1e200: Inf and NaN after a few steps; a stiff spring on a foot of
// mass 1e-300: at the first evaluation). The steps are rejected or the stage
// backs off, and the run ends with a message, exit 1 and a result without
// NaN (JSON would hold it as null; the CSV as nan).
TEST_F(ReliabilityTest, NonFiniteResidualsEndWithAMessageAndNoNaNWritten) {
  const std::string problem = ReadText(std::string(CERES_GAIT_SOURCE_DIR) +
                                       "/problems/hopper_passive.json");
  for (const char* parameters :
       {R"({"zeta_l": 0.0, "g": 1e200})",
        R"({"zeta_l": 0.0, "m3": 1e-300, "k_l": 1e300})"}) {
    SCOPED_TRACE(parameters);
    json spec = json::parse(problem);
    spec["model"]["parameters"] = json::parse(parameters);
    const std::string file = WriteFile("extreme.json", spec.dump());
    const std::string out = Path("extreme");
    fs::remove_all(out);
    const ToolResult run = Run("solve " + file +
                               " --h=0.5 --scheme=backward_euler "
                               "--output_dir=" +
                               out);
    EXPECT_EQ(run.exit_code, 1) << run.output;
    EXPECT_NE(run.output.find("NOT usable"), std::string::npos) << run.output;
    const json result = ReadJson(out + "/result.json");
    ASSERT_FALSE(result.is_null());
    EXPECT_EQ(result["usable"], false);
    EXPECT_FALSE(result["message"].get<std::string>().empty());
    for (const char* key : {"t", "q", "qd", "lambda", "energy"}) {
      const std::string rows = result["trajectory"][key].dump();
      EXPECT_EQ(rows.find("null"), std::string::npos) << key << ": " << rows;
    }
    // Row 0's tau acts on no interval and is nan by design; every later
    // row is finite.
    std::istringstream csv(ReadText(out + "/trajectory.csv"));
    int row = -1;
    for (std::string line; std::getline(csv, line); ++row) {
      if (row < 1) continue;
      EXPECT_EQ(line.find("nan"), std::string::npos) << line;
      EXPECT_EQ(line.find("inf"), std::string::npos) << line;
    }
    EXPECT_EQ(row, result["knots"].get<int>());
  }
}

// A solve killed at random moments over a previous result leaves either
// that result or the new one, whole; the rerun writes what an uninterrupted
// run writes. The same command twice writes the same files but for the
// timings.
TEST_F(ReliabilityTest, KilledSolveLeavesAWholeResultAndRerunsIdentically) {
  const std::string reference = Path("reference");
  const std::string command = "solve hopper_hop --output_dir=";
  ASSERT_EQ(Run(command + reference).exit_code, 0);
  const std::string out = Path("out");
  ASSERT_EQ(Run("solve hopper_hop --knots=30 --output_dir=" + out).exit_code,
            0);
  for (int kill = 0; kill < 3; ++kill) {
    ToolProcess process(command + out, Path("killed.log"));
    process.WaitAtMost(RandomDelay(1.5));
    process.Kill();
    const json result = ReadJson(out + "/result.json");
    ASSERT_FALSE(result.is_null());
    const int knots = result["knots"].get<int>();
    EXPECT_TRUE(knots == 30 || knots == 40) << knots;
    const std::string csv = ReadText(out + "/trajectory.csv");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), knots + 1)
        << "trajectory.csv belongs to result.json";
  }
  ASSERT_EQ(Run(command + out).exit_code, 0);
  EXPECT_EQ(ReadText(out + "/trajectory.csv"),
            ReadText(reference + "/trajectory.csv"));
  EXPECT_EQ(WithoutTimings(ReadJson(out + "/result.json")),
            WithoutTimings(ReadJson(reference + "/result.json")));
}

// What to run to finish `refine SOURCE --intervals=4 --substeps=4
// --finer_intervals=8` into `out` after a kill, as a user would: continue
// the checkpoint of a grid stopped mid-solve; else continue the last grid
// written on the grids still to solve; else start again. Empty when done.
std::string RefineResumeArguments(const std::string& source,
                                  const std::string& out) {
  const std::vector<int> grids = {4, 8};
  const auto later_grids = [&grids](int grid) {
    std::string list;
    for (int later : grids) {
      if (later > grid)
        list += (list.empty() ? "" : ",") + std::to_string(later);
    }
    return list.empty() ? list : " --finer_intervals=" + list;
  };
  const json checkpoint = ReadJson(out + "/checkpoint/result.json");
  if (!checkpoint.is_null()) {
    const int grid = checkpoint["shooting"]["intervals_per_phase"].get<int>();
    return "refine " + out + "/checkpoint --intervals=" + std::to_string(grid) +
           later_grids(grid) + " --output_dir=" + out;
  }
  const json written = ReadJson(out + "/result.json");
  if (!written.is_null()) {
    const int grid = written["shooting"]["intervals_per_phase"].get<int>();
    const std::string later = later_grids(grid);
    return later.empty() ? later
                         : "refine " + out + later + " --output_dir=" + out;
  }
  return "refine " + source + " --intervals=4 --substeps=4" + later_grids(4) +
         " --output_dir=" + out;
}

// A refine chain killed while a grid is solved (its checkpoint just
// written), just after a grid was written, and at a random moment resumes to
// the uninterrupted chain's result.
TEST_F(ReliabilityTest, KilledRefineChainResumesToTheSameResult) {
  const std::string hop = Path("hop");
  ASSERT_EQ(Run("solve hopper_hop --output_dir=" + hop).exit_code, 0);
  const std::string reference = Path("reference");
  ASSERT_EQ(Run(RefineResumeArguments(hop, reference)).exit_code, 0);
  const json expected = ReadJson(reference + "/result.json");
  ASSERT_EQ(expected["shooting"]["intervals_per_phase"], 8);

  const std::string out = Path("out");
  const std::string checkpoint = out + "/checkpoint/result.json";
  const std::vector<std::function<bool()>> kill_when = {
      [&] { return fs::exists(checkpoint); },
      [&] { return fs::exists(out + "/result.json"); },
      [&] {
        return fs::exists(checkpoint) && fs::exists(out + "/result.json");
      },
  };
  for (const auto& condition : kill_when) {
    ToolProcess process(RefineResumeArguments(hop, out), Path("killed.log"));
    process.WaitFor(condition);
    process.Kill();
    ExpectEveryResultParses(out);
  }
  {
    ToolProcess process(RefineResumeArguments(hop, out), Path("killed.log"));
    process.WaitAtMost(RandomDelay(2.0));
    process.Kill();
    ExpectEveryResultParses(out);
  }
  for (int resume = 0; resume < 3; ++resume) {
    const std::string arguments = RefineResumeArguments(hop, out);
    if (arguments.empty()) break;
    const ToolResult run = Run(arguments);
    ASSERT_EQ(run.exit_code, 0) << arguments << "\n" << run.output;
  }
  EXPECT_EQ(RefineResumeArguments(hop, out), "");
  EXPECT_FALSE(fs::exists(out + "/checkpoint"));
  const json result = ReadJson(out + "/result.json");
  EXPECT_EQ(result["usable"], true);
  EXPECT_EQ(result["shooting"]["intervals_per_phase"], 8);
  const double objective = expected["metrics"]["objective"].get<double>();
  EXPECT_NEAR(result["metrics"]["objective"].get<double>(),
              objective,
              1e-7 * objective);
  ASSERT_EQ(result["phases"].size(), expected["phases"].size());
  for (size_t p = 0; p < expected["phases"].size(); ++p) {
    EXPECT_EQ(result["phases"][p]["contacts"],
              expected["phases"][p]["contacts"]);
    EXPECT_NEAR(result["phases"][p]["duration"].get<double>(),
                expected["phases"][p]["duration"].get<double>(),
                1e-6);
  }
}

// The points of a sweep.json that an interrupted or parallel run must
// reproduce: speed, scheme, usability, gait, cost of transport and work,
// the start that won and its directory.
json SweepPoints(const std::string& sweep_dir) {
  const json sweep = ReadJson(sweep_dir + "/sweep.json");
  json points = json::array();
  if (sweep.is_null()) return points;
  for (const json& point : sweep["points"]) {
    json kept;
    for (const char* key : {"speed",
                            "scheme",
                            "knots",
                            "usable",
                            "gait",
                            "cost_of_transport",
                            "positive_work",
                            "start",
                            "directory"}) {
      if (point.contains(key)) kept[key] = point[key];
    }
    points.push_back(kept);
  }
  return points;
}

// A small biped speed sweep run with --jobs=2, killed after its first and
// its third candidate and at a random moment, resumes (reading the
// candidates written) to the points of an uninterrupted run with --jobs=1.
TEST_F(ReliabilityTest, KilledSweepResumesToTheSamePointsAndJobsAgree) {
  const std::string command =
      "sweep biped --knots=8 --speeds=0.3:0.4:0.1 --schemes=backward_euler "
      "--restarts=0 --directions=up --max_iterations_per_stage=50 "
      "--output_dir=";
  const std::string reference = Path("reference");
  ASSERT_EQ(Run(command + reference + " --jobs=1").exit_code, 0);
  const json expected = SweepPoints(reference);
  ASSERT_EQ(expected.size(), 2u);
  for (const json& point : expected) {
    EXPECT_TRUE(point.contains("cost_of_transport")) << point;
  }
  const int candidates = CountFiles(reference, "result.json");
  ASSERT_GE(candidates, 3);

  const std::string out = Path("out");
  const std::string parallel = command + out + " --jobs=2";
  for (int written : {1, 3}) {
    ToolProcess process(parallel, Path("killed.log"));
    process.WaitFor([&] { return CountFiles(out, "result.json") >= written; });
    process.Kill();
    ExpectEveryResultParses(out);
  }
  {
    ToolProcess process(parallel, Path("killed.log"));
    process.WaitAtMost(RandomDelay(3.0));
    process.Kill();
    ExpectEveryResultParses(out);
  }
  const ToolResult run = Run(parallel);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(SweepPoints(out), expected);
  EXPECT_EQ(CountFiles(out, "result.json"), candidates);
}

}  // namespace
}  // namespace ceres_gait
