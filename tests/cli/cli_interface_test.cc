// End-to-end tests of the ceres_gait binary's interface: --version and the
// provenance of the files written, per-command help and the refusal of
// foreign flags, the exit codes (a failed write, an interrupt), the live
// progress on stderr, and problem files in YAML.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/cli/test_directory.h"

namespace ceres_gait {
namespace {

namespace fs = std::filesystem;

std::string Binary() {
  const char* binary = std::getenv("CERES_GAIT_BINARY");
  return binary == nullptr ? "" : binary;
}

std::string ReadText(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

struct ToolOutput {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

class CliInterfaceTest : public TestDirectory {
 protected:
  void SetUp() override {
    ASSERT_FALSE(Binary().empty()) << "CERES_GAIT_BINARY is not set";
    TestDirectory::SetUp();
  }

  // Runs the binary with stdout and stderr apart.
  ToolOutput Tool(const std::string& arguments) {
    const std::string command = Binary() + " " + arguments + " >" +
                                Path("stdout") + " 2>" + Path("stderr");
    ToolOutput run;
    const int status = std::system(command.c_str());
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    run.out = ReadText(Path("stdout"));
    run.err = ReadText(Path("stderr"));
    return run;
  }

  // Expects `command` of the problem file `text` to exit 2 with a one-line
  // message holding every one of `expected`, and to write nothing.
  void ExpectBadFile(const std::string& command,
                     const std::string& name,
                     const std::string& text,
                     const std::vector<std::string>& expected) {
    const std::string output = Path("never");
    const bool writes = command == "solve";
    const ToolOutput run = Tool(command + " " + WriteFile(name, text) +
                                (writes ? " --output_dir=" + output : ""));
    EXPECT_EQ(run.exit_code, 2) << name << "\n" << run.err;
    for (const std::string& part : expected) {
      EXPECT_NE(run.err.find(part), std::string::npos)
          << name << ": " << part << "\n"
          << run.err;
    }
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_FALSE(fs::exists(output)) << name;
  }
};

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST_F(CliInterfaceTest, VersionNamesToolCommitAndLibraries) {
  const ToolOutput run = Tool("--version");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(Contains(run.out, "ceres_gait 0.")) << run.out;
  EXPECT_TRUE(Contains(run.out, "git commit ")) << run.out;
  EXPECT_TRUE(Contains(run.out, "Ceres 2.")) << run.out;
  EXPECT_TRUE(Contains(run.out, "Eigen 3.")) << run.out;
  EXPECT_TRUE(Contains(run.out, "SuiteSparse ")) << run.out;
}

TEST_F(CliInterfaceTest, HelpListsOnlyTheCommandsFlagsWithDefaults) {
  const ToolOutput help = Tool("help solve");
  EXPECT_EQ(help.exit_code, 0) << help.err;
  EXPECT_TRUE(Contains(help.out, "Usage: ceres_gait solve PROBLEM"))
      << help.out;
  EXPECT_TRUE(Contains(help.out, "--knots=INTEGER\n")) << help.out;
  EXPECT_TRUE(Contains(help.out, "(default: the problem's)")) << help.out;
  EXPECT_TRUE(Contains(help.out, "--jobs=INTEGER (default: 1)")) << help.out;
  EXPECT_TRUE(Contains(help.out, "--quiet")) << help.out;
  EXPECT_FALSE(Contains(help.out, "--intervals")) << help.out;
  EXPECT_FALSE(Contains(help.out, "--speeds")) << help.out;
  // The same text as `solve --help`.
  EXPECT_EQ(Tool("solve --help").out, help.out);

  const ToolOutput refine = Tool("help refine");
  EXPECT_EQ(refine.exit_code, 0);
  EXPECT_TRUE(Contains(refine.out, "--intervals=INTEGER (default: 8)"))
      << refine.out;
  EXPECT_TRUE(Contains(refine.out, "--interior_clearance (default: on"))
      << refine.out;
  EXPECT_FALSE(Contains(refine.out, "--knots")) << refine.out;

  const ToolOutput general = Tool("--help");
  EXPECT_EQ(general.exit_code, 0);
  EXPECT_TRUE(Contains(general.out, "ceres_gait help COMMAND"));
  EXPECT_TRUE(Contains(general.out, "runtime failure"));
  EXPECT_FALSE(Contains(general.out, "--finer_grid_smoothing"));

  const ToolOutput unknown = Tool("help frobnicate");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_TRUE(Contains(unknown.err, "frobnicate")) << unknown.err;
}

TEST_F(CliInterfaceTest, AFlagOfAnotherCommandIsRefusedByName) {
  const std::string out = Path("hop");
  const ToolOutput run =
      Tool("solve hopper_hop --intervals=16 --output_dir=" + out);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_TRUE(Contains(run.err, "--intervals does not apply to solve"))
      << run.err;
  EXPECT_FALSE(fs::exists(out));
  const ToolOutput sweep = Tool("sweep biped --speed=0.5 --output_dir=" + out);
  EXPECT_EQ(sweep.exit_code, 2);
  EXPECT_TRUE(Contains(sweep.err, "use --speeds")) << sweep.err;
  const ToolOutput check = Tool("check hopper_hop --output_dir=" + out);
  EXPECT_EQ(check.exit_code, 2);
  EXPECT_TRUE(Contains(check.err, "--output_dir does not apply to check"))
      << check.err;
  EXPECT_EQ(Tool("plot " + out + " --jobs=2").exit_code, 2);
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliInterfaceTest, ResultRecordsProvenanceAndNewerFormatsAreRefused) {
  const std::string out = Path("passive");
  const ToolOutput run = Tool(
      "solve hopper_passive --h=0.5 --scheme=backward_euler --output_dir=" +
      out);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  nlohmann::json result = nlohmann::json::parse(ReadText(out + "/result.json"));
  EXPECT_EQ(result["format_version"], 1);
  const nlohmann::json& provenance = result["provenance"];
  for (const char* key : {"tool_version",
                          "git_commit",
                          "ceres_version",
                          "eigen_version",
                          "suitesparse_version",
                          "date"}) {
    ASSERT_TRUE(provenance.contains(key)) << key;
    EXPECT_FALSE(provenance[key].get<std::string>().empty()) << key;
  }
  EXPECT_EQ(provenance["num_threads"], 1);  // hopper_passive.json's
  EXPECT_TRUE(Contains(provenance["command_line"].get<std::string>(),
                       "solve hopper_passive --h=0.5"))
      << provenance;

  // A result of a newer format is refused by every reader, naming it.
  result["format_version"] = 99;
  std::ofstream(out + "/result.json") << result.dump();
  const ToolOutput warm =
      Tool("solve hopper_passive --h=0.5 --initial_guess=" + out +
           " --output_dir=" + Path("warm"));
  EXPECT_EQ(warm.exit_code, 2);
  EXPECT_TRUE(Contains(warm.err, "format_version 99 is newer")) << warm.err;
  EXPECT_FALSE(fs::exists(Path("warm")));
  const ToolOutput refine =
      Tool("refine " + out + " --output_dir=" + Path("shoot"));
  EXPECT_EQ(refine.exit_code, 2);
  EXPECT_TRUE(Contains(refine.err, "format_version 99")) << refine.err;

  const std::string sweep_dir = Path("sweep");
  fs::create_directories(sweep_dir);
  WriteFile("sweep/sweep.json",
            R"({"format_version": 7, "problem": "biped", "parameter": "speed",
                "wall_time_s": 1, "points": []})");
  const ToolOutput merge =
      Tool("sweep --merge " + sweep_dir + " --output_dir=" + Path("merged"));
  EXPECT_EQ(merge.exit_code, 2);
  EXPECT_TRUE(Contains(merge.err, "format_version 7 is newer")) << merge.err;
}

// An output directory that cannot be made is refused before any work (exit
// 2, ReliabilityTest); a write that fails during the run (a full disk, a
// file-size limit) is a runtime failure, exit 3:
// ReliabilityTest.FileSizeLimitKeepsThePreviousResult.
TEST_F(CliInterfaceTest, AnUnwritableOutputDirectoryIsRefusedBeforeWork) {
  const std::string file = WriteFile("a_file", "not a directory");
  const ToolOutput run =
      Tool("solve hopper_passive --h=0.5 --output_dir=" + file + "/result_dir");
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_TRUE(Contains(run.err, "result_dir")) << run.err;
}

// Starts the binary with `arguments` and SIGINT ignored, as a script's
// background job inherits it, sends `signal_number` after `seconds` and
// waits for the exit: its code, or -2 when it did not stop within a minute.
int InterruptAfter(const std::vector<std::string>& arguments,
                   int seconds,
                   int signal_number,
                   const std::string& log) {
  const pid_t child = fork();
  if (child == 0) {
    std::signal(SIGINT, SIG_IGN);
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    std::vector<char*> argv = {const_cast<char*>("ceres_gait")};
    for (const std::string& argument : arguments) {
      argv.push_back(const_cast<char*>(argument.c_str()));
    }
    argv.push_back(nullptr);
    execv(Binary().c_str(), argv.data());
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::seconds(seconds));
  kill(child, signal_number);
  int status = 0;
  for (int waited = 0; waited < 600; ++waited) {
    if (waitpid(child, &status, WNOHANG) == child) {
      return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  kill(child, SIGKILL);
  waitpid(child, &status, 0);
  return -2;
}

int InterruptBipedSolve(int signal_number,
                        const std::string& output_dir,
                        const std::string& log) {
  return InterruptAfter(
      {"solve", "biped", "--output_dir=" + output_dir}, 2, signal_number, log);
}

void ExpectInterruptedResult(const std::string& output_dir) {
  ASSERT_TRUE(fs::exists(output_dir + "/result.json"));
  const nlohmann::json result =
      nlohmann::json::parse(ReadText(output_dir + "/result.json"));
  EXPECT_EQ(result["usable"], false);
  EXPECT_EQ(result["message"], "interrupted");
  EXPECT_EQ(result["trajectory"]["q"].size(), result["knots"].get<size_t>());
  EXPECT_TRUE(fs::exists(output_dir + "/trajectory.csv"));
  for (const auto& entry : fs::directory_iterator(output_dir)) {
    EXPECT_FALSE(Contains(entry.path().filename().string(), ".tmp"))
        << entry.path();
  }
}

TEST_F(CliInterfaceTest, SigintStopsASolveInTheBackgroundOfAScript) {
  const std::string out = Path("biped");
  EXPECT_EQ(InterruptBipedSolve(SIGINT, out, Path("log")), 3)
      << ReadText(Path("log"));
  ExpectInterruptedResult(out);
  EXPECT_TRUE(Contains(ReadText(Path("log")), "interrupted"));
}

TEST_F(CliInterfaceTest, SigtermStopsASolve) {
  const std::string out = Path("biped");
  EXPECT_EQ(InterruptBipedSolve(SIGTERM, out, Path("log")), 3)
      << ReadText(Path("log"));
  ExpectInterruptedResult(out);
}

TEST_F(CliInterfaceTest, SigintStopsARefineAtItsNextCheckpoint) {
  const std::string hop = Path("hop");
  ASSERT_EQ(Tool("solve hopper_hop --quiet --output_dir=" + hop).exit_code, 0);
  const std::string out = Path("refined");
  EXPECT_EQ(InterruptAfter({"refine",
                            hop,
                            "--intervals=8",
                            "--finer_intervals=16,32,64",
                            "--output_dir=" + out},
                           4,
                           SIGINT,
                           Path("log")),
            3)
      << ReadText(Path("log"));
  EXPECT_TRUE(Contains(ReadText(Path("log")), "interrupted; the last iterate"))
      << ReadText(Path("log"));
  const nlohmann::json checkpoint =
      nlohmann::json::parse(ReadText(out + "/checkpoint/result.json"));
  EXPECT_EQ(checkpoint["usable"], false);
}

TEST_F(CliInterfaceTest, ProgressGoesToStderrUnlessQuiet) {
  const std::string arguments =
      "solve hopper_passive --h=0.5 --scheme=backward_euler --output_dir=" +
      Path("passive");
  const ToolOutput run = Tool(arguments);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(Contains(run.err, "knots stage  epsilon iters")) << run.err;
  // One line per stage under the header: the stage count of the summary.
  const nlohmann::json result =
      nlohmann::json::parse(ReadText(Path("passive") + "/result.json"));
  size_t lines = 0;
  std::istringstream stream(run.err);
  for (std::string line; std::getline(stream, line);) ++lines;
  EXPECT_EQ(lines, result["stages"].size() + 1) << run.err;
  EXPECT_FALSE(Contains(run.out, "knots stage")) << "progress on stdout";

  const ToolOutput quiet = Tool(arguments + " --quiet");
  EXPECT_EQ(quiet.exit_code, 0);
  EXPECT_EQ(quiet.err, "");
  EXPECT_TRUE(Contains(quiet.out, "Homotopy (interior_point): CONVERGED"))
      << quiet.out;

  // --verbose=2 adds the interior point's iteration log, and with
  // --method=augmented_lagrangian Ceres's.
  const ToolOutput verbose = Tool(arguments + " --verbose=2");
  EXPECT_EQ(verbose.exit_code, 0);
  EXPECT_TRUE(Contains(verbose.out + verbose.err, "  theta ")) << verbose.out;
  EXPECT_FALSE(Contains(run.out + run.err, "  theta "));
  const ToolOutput ceres =
      Tool(arguments + " --verbose=2 --method=augmented_lagrangian");
  EXPECT_EQ(ceres.exit_code, 0);
  EXPECT_TRUE(Contains(ceres.out + ceres.err, "iter      cost")) << ceres.out;
  EXPECT_TRUE(Contains(ceres.out, "Homotopy (augmented_lagrangian)"))
      << ceres.out;
  EXPECT_FALSE(Contains(run.out + run.err, "iter      cost"));
}

TEST_F(CliInterfaceTest, TheExampleYamlFilesPassCheckLikeTheirJson) {
  const fs::path examples =
      fs::path(CERES_GAIT_SOURCE_DIR) / "problems" / "examples";
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(examples)) {
    if (entry.path().extension() != ".yaml") continue;
    const ToolOutput run = Tool("check " + entry.path().string());
    EXPECT_EQ(run.exit_code, 0) << entry.path() << "\n" << run.err;
    EXPECT_TRUE(Contains(run.out, ": ok (problem ")) << run.out;
    ++checked;
  }
  EXPECT_GE(checked, 2);
  // The YAML form of hopper_passive is the same problem as the JSON one.
  const std::string yaml_check =
      Tool("check " + (examples / "hopper_passive.yaml").string()).out;
  const std::string json_check = Tool("check hopper_passive").out;
  EXPECT_EQ(yaml_check.substr(yaml_check.find(": ok")),
            json_check.substr(json_check.find(": ok")));
}

TEST_F(CliInterfaceTest, BadYamlExitsTwoNamingTheField) {
  ExpectBadFile("check",
                "duplicate.yaml",
                "name: x\n"
                "model: {name: hopper1d}\n"
                "time: {h: 0.1, knots: 5}\n"
                "time: {h: 0.2, knots: 5}\n",
                {"duplicate.yaml: YAML: line 4", "time: given twice"});
  ExpectBadFile("check",
                "unknown.yaml",
                "# a comment\n"
                "name: x\n"
                "model: {name: hopper1d}\n"
                "time: {h: 0.1, knots: 5}\n"
                "colour: red\n",
                {"unknown.yaml: colour: unknown field"});
  ExpectBadFile("solve",
                "negative.yaml",
                "name: x\n"
                "model: {name: hopper1d, parameters: {m3: -0.05}}\n"
                "time: {h: 0.1, knots: 5}\n",
                {"m3"});
  // A quoted scalar is a string, not a number.
  ExpectBadFile("check",
                "quoted.yaml",
                "name: x\n"
                "model: {name: hopper1d}\n"
                "time: {h: '0.1', knots: 5}\n",
                {"time.h"});
  ExpectBadFile("check",
                "broken.yaml",
                "name: x\nmodel: {name: hopper1d\n",
                {"broken.yaml: YAML: line"});
}

}  // namespace
}  // namespace ceres_gait
