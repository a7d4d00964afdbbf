// End-to-end tests of the ceres_gait binary: exit codes, the result format
// contract (result.json keys, trajectory.csv), and bad input that must exit 2
// with a one-line message naming the field and write nothing. The interface
// itself (help, provenance, interrupts, progress, YAML) is in
// cli_interface_test.cc.
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/cli/test_directory.h"

namespace ceres_gait {
namespace {

namespace fs = std::filesystem;

struct ToolRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

// Runs the binary; `on_line`, when given, sees each line of its output as
// it comes (the process still running).
ToolRun RunTool(
    const std::string& arguments,
    const std::function<void(const std::string&)>& on_line = nullptr) {
  const char* binary = std::getenv("CERES_GAIT_BINARY");
  EXPECT_NE(binary, nullptr) << "CERES_GAIT_BINARY is not set";
  ToolRun run;
  if (binary == nullptr) return run;
  const std::string command = std::string(binary) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[4096];
  while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) {
    run.output += buffer;
    if (on_line) on_line(buffer);
  }
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

class CliTest : public TestDirectory {
 protected:
  // Runs a command that must fail with a usage error and write nothing
  // (into --output_dir, for the commands that take it).
  void ExpectUsageError(const std::string& arguments,
                        const std::string& expected_in_message) {
    const std::string output_dir = Path("must_not_exist");
    const std::string command = arguments.substr(0, arguments.find(' '));
    const bool writes =
        command != "check" && command != "plot" && command != "resimulate";
    const ToolRun run =
        RunTool(arguments + (writes ? " --output_dir=" + output_dir : ""));
    EXPECT_EQ(run.exit_code, 2) << arguments << "\n" << run.output;
    EXPECT_NE(run.output.find(expected_in_message), std::string::npos)
        << arguments << "\n"
        << run.output;
    EXPECT_EQ(std::count(run.output.begin(), run.output.end(), '\n'), 1)
        << "one line: " << run.output;
    EXPECT_FALSE(fs::exists(output_dir)) << arguments;
  }
};

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream file(path);
  return nlohmann::json::parse(file);
}

TEST_F(CliTest, SolveWritesTheResultContract) {
  const std::string out = Path("passive");
  const ToolRun run = RunTool(
      "solve hopper_passive --h=0.5 --scheme=backward_euler "
      "--output_dir=" +
      out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json result = ReadJson(out + "/result.json");
  for (const char* key : {"problem",
                          "model",
                          "scheme",
                          "knots",
                          "h",
                          "usable",
                          "message",
                          "metrics",
                          "stages",
                          "trajectory"}) {
    EXPECT_TRUE(result.contains(key)) << key;
  }
  EXPECT_EQ(result["problem"]["name"], "hopper_passive");
  EXPECT_EQ(result["scheme"], "backward_euler");
  EXPECT_EQ(result["knots"], 13);
  EXPECT_EQ(result["h"], 0.5);
  EXPECT_EQ(result["usable"], true);
  const nlohmann::json& model = result["model"];
  EXPECT_EQ(model["name"], "hopper1d");
  EXPECT_EQ(model["coordinates"], nlohmann::json({"y", "l", "u_l"}));
  EXPECT_EQ(model["inputs"], nlohmann::json({"tau_l"}));
  EXPECT_EQ(model["contact_forces"], nlohmann::json({"lambda_y"}));
  EXPECT_EQ(model["continuous_coordinates"], nlohmann::json({"y", "u_l"}));
  EXPECT_EQ(model["parameters"]["zeta_l"], 0.0);
  EXPECT_EQ(model["parameters"]["m_mb"], 0.95);
  const nlohmann::json& metrics = result["metrics"];
  for (const char* key : {"positive_work",
                          "cost_of_transport",
                          "max_dynamics_defect",
                          "max_boundary_defect",
                          "max_complementarity_violation",
                          "solve_time_s",
                          "ceres_iterations"}) {
    EXPECT_TRUE(metrics.contains(key)) << key;
  }
  EXPECT_TRUE(metrics["cost_of_transport"].is_null());
  EXPECT_LE(metrics["max_dynamics_defect"].get<double>(), 1e-6);
  EXPECT_GE(result["stages"].size(), 2u);
  const nlohmann::json& trajectory = result["trajectory"];
  for (const char* key : {"t", "q", "qd", "tau", "lambda", "energy"}) {
    ASSERT_EQ(trajectory[key].size(), 13u) << key;
  }
  EXPECT_EQ(trajectory["q"][0].size(), 3u);
  EXPECT_NEAR(trajectory["q"][0][0].get<double>(), 1.3, 1e-12);
  EXPECT_EQ(trajectory["t"][12], 6.0);

  std::ifstream csv(out + "/trajectory.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(
      header,
      "t,q:y,q:l,q:u_l,qd:y,qd:l,qd:u_l,tau:tau_l,lambda:lambda_y,energy");
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 13);
}

TEST_F(CliTest, NotUsableExitsOneAndStillWritesTheMarkedResult) {
  const std::string out = Path("bad");
  const ToolRun run = RunTool(
      "solve hopper_passive --h=0.1 --final_relaxation=1e-2 "
      "--max_iterations_per_stage=1 --stage_iterations_per_knot=0 "
      "--output_dir=" +
      out);
  EXPECT_EQ(run.exit_code, 1) << run.output;
  const nlohmann::json result = ReadJson(out + "/result.json");
  EXPECT_EQ(result["usable"], false);
  EXPECT_NE(result["message"].get<std::string>().find("at knot"),
            std::string::npos)
      << result["message"];
}

TEST_F(CliTest, BadFlagsExitTwoAndWriteNothing) {
  ExpectUsageError("solve hopper_passive --h=-1", "--h");
  ExpectUsageError("solve hopper_passive --h=0", "--h");
  ExpectUsageError("solve hopper_passive --h=abc", "--h");
  ExpectUsageError("solve hopper_passive --duration=-2", "--duration");
  ExpectUsageError("solve hopper_passive --knots=1", "--knots");
  ExpectUsageError("solve hopper_passive --scheme=rk4", "--scheme");
  ExpectUsageError("solve hopper_passive --no_such_flag=1", "no_such_flag");
  ExpectUsageError("solve hopper_passive --logtostderr", "logtostderr");
  ExpectUsageError("solve hopper_passive --h=0.3 --duration=1", "time");
  ExpectUsageError("solve hopper_passive --h=0.1 --duration=1 --knots=5",
                   "inconsistent");
  ExpectUsageError("solve hopper_passive --final_relaxation=-1",
                   "final_relaxation");
  ExpectUsageError("solve no_such_problem", "no_such_problem");
  ExpectUsageError("solve", "PROBLEM");
  ExpectUsageError("frobnicate hopper_passive", "frobnicate");
  // The gait flags.
  ExpectUsageError("solve biped --speed=-0.3", "--speed");
  ExpectUsageError("solve biped --speed=0", "--speed");
  ExpectUsageError("solve hopper_hop --speed=0.5", "--speed");
  ExpectUsageError("solve biped --restarts=0", "--restarts");
  ExpectUsageError("solve biped --jobs=0", "--jobs");
  ExpectUsageError("solve biped --guess=walking", "initial_guess.kind");
  ExpectUsageError("solve hopper_hop --guess=legs_crossing",
                   "initial_guess.kind");
}

// --loss reaches Ceres and result.json: on the tracking problem with one
// outlier (tests/data/flight_tracking.json, whose least-squares start lies
// 0.12 above the true 2.0) the Cauchy loss fits the clean data, and an
// explicit trivial loss gives the default solution back.
TEST_F(CliTest, LossFlagReachesTheSolverAndTheResult) {
  const std::string problem =
      std::string(CERES_GAIT_SOURCE_DIR) + "/tests/data/flight_tracking.json";
  const auto start_height = [&](const std::string& flags,
                                const std::string& name) {
    const std::string out = Path(name);
    const ToolRun run =
        RunTool("solve " + problem + " " + flags + " --output_dir=" + out);
    EXPECT_EQ(run.exit_code, 0) << run.output;
    const nlohmann::json result = ReadJson(out + "/result.json");
    return std::make_pair(
        result["trajectory"]["q"][0][0].get<double>(),
        result["problem"]["losses"]["tracking"]["name"].get<std::string>());
  };
  const auto plain = start_height("", "plain");
  const auto robust = start_height("--loss=tracking:cauchy:2", "cauchy");
  const auto trivial =
      start_height("--loss=tracking:trivial:1,contact:trivial", "trivial");
  EXPECT_EQ(plain.second, "trivial");
  EXPECT_EQ(robust.second, "cauchy");
  EXPECT_GT(plain.first - 2.0, 0.05);
  EXPECT_NEAR(robust.first, 2.0, 2e-3);
  EXPECT_EQ(trivial.first, plain.first);

  ExpectUsageError("solve " + problem + " --loss=tracking:l7:1", "--loss");
  ExpectUsageError("solve " + problem + " --loss=gravity:huber:1", "gravity");
  ExpectUsageError("solve " + problem + " --loss=tracking:huber:-2", "scale");
  ExpectUsageError("solve " + problem + " --loss=tracking", "GROUP:NAME");
}

// `refine` solves the multiple-shooting reference of a collocation result
// and writes a shooting result.json beside it.
TEST_F(CliTest, RefineWritesTheShootingResult) {
  const std::string hop = Path("hop");
  ASSERT_EQ(RunTool("solve hopper_hop --output_dir=" + hop).exit_code, 0);
  const ToolRun run = RunTool("refine " + hop + " --intervals=4 --substeps=4");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("energetic error"), std::string::npos);
  const nlohmann::json result = ReadJson(hop + "/shooting/result.json");
  // The checkpoints of the solve (written after every outer iteration) are
  // gone once its result is written.
  EXPECT_FALSE(std::filesystem::exists(hop + "/shooting/checkpoint"));
  EXPECT_EQ(result["method"], "multiple_shooting");
  EXPECT_EQ(result["usable"], true);
  EXPECT_EQ(result["phases"].size(), 3u);
  EXPECT_EQ(result["shooting"]["intervals_per_phase"], 4);
  EXPECT_TRUE(result["collocation"]["sequence"].is_null());  // its own
  const double error = result["collocation"]["energetic_error"].get<double>();
  EXPECT_GE(error, 0.0);
  EXPECT_LT(error, 0.1);  // the partial trapezoidal W is within 10 %
  EXPECT_EQ(result["trajectory"]["q"].size(), 13u);  // 3 x 4 nodes + end
  // The solution re-simulated by the event-driven simulation, printed and
  // recorded; the time gauge recorded (not applied: the apex is fixed).
  EXPECT_NE(run.output.find("re-simulated: sequence reproduced"),
            std::string::npos)
      << run.output;
  EXPECT_EQ(result["resimulation"]["sequence_reproduced"], true);
  EXPECT_EQ(result["resimulation"]["phases"].size(), 3u);
  EXPECT_LT(result["resimulation"]["max_deviation"].get<double>(), 1e-2);
  EXPECT_EQ(result["shooting"]["time_gauge"], "auto");
  EXPECT_EQ(result["shooting"]["time_gauge_applied"], "fixed");
  // `resimulate` reads the saved result back and prints the same verdict,
  // with a row per phase; a collocation result is not one it reads.
  const ToolRun again = RunTool("resimulate " + hop + "/shooting");
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(
      again.output.find("re-simulated: " +
                        result["resimulation"]["summary"].get<std::string>()),
      std::string::npos)
      << again.output;
  EXPECT_NE(again.output.find("| 1 | foot | "), std::string::npos)
      << again.output;
  EXPECT_EQ(result["resimulation"]["reproduced_up_to_grazes"], true);
  ExpectUsageError("resimulate " + hop, "not a multiple-shooting result");
  ExpectUsageError("resimulate", "RESULT_DIR");
  // Each of the defaults below, turned off by its flag, is recorded as false
  // in result.json and leaves the hop usable with the same W to 0.1 %.
  // `refine HOP --intervals=4 --substeps=4 --no<option>` into `directory`.
  const auto expect_same_hop_without = [&](const std::string& option,
                                           const std::string& directory) {
    SCOPED_TRACE(option);
    EXPECT_EQ(result["shooting"][option], true);
    ASSERT_EQ(RunTool("refine " + hop + " --intervals=4 --substeps=4 --no" +
                      option + " --output_dir=" + directory)
                  .exit_code,
              0);
    const nlohmann::json without = ReadJson(directory + "/result.json");
    EXPECT_EQ(without["shooting"][option], false);
    EXPECT_EQ(without["usable"], true);
    EXPECT_NEAR(without["metrics"]["positive_work"].get<double>(),
                result["metrics"]["positive_work"].get<double>(),
                1e-3 * result["metrics"]["positive_work"].get<double>());
  };
  // Clearance at every RK4 step: no foot of this hop dips between nodes.
  expect_same_hop_without("interior_clearance", Path("nodes_only"));
  // One work residual per RK4 stage: with one per interval the objective is
  // the same.
  expect_same_hop_without("work_cost_per_stage", Path("per_interval"));
  // The contact conditions also at each phase's end state: the hop has no
  // such rows (the event rows hold its lift-off's normal force and its
  // touchdown's gap, and it has no friction).
  const std::string nodes_contacts = Path("node_contacts_only");
  expect_same_hop_without("end_contact_constraints", nodes_contacts);
  // --iterations_per_solve caps every inner solve (Ceres counts its
  // iteration 0 as well: at most 3 + 1 per solve).
  const std::string capped = Path("capped");
  RunTool("refine " + hop + " --intervals=4 --substeps=4 " +
          "--iterations_per_solve=3 --output_dir=" + capped);
  const nlohmann::json short_solves = ReadJson(capped + "/result.json");
  EXPECT_LE(short_solves["shooting"]["ceres_iterations"].get<int>(),
            4 * short_solves["shooting"]["outer_iterations"].get<int>());
  EXPECT_GT(result["shooting"]["ceres_iterations"].get<int>(),
            4 * result["shooting"]["outer_iterations"].get<int>());

  // --finer_intervals: the solve again on 8 intervals, from the 4-interval
  // solution; a row per grid in the table and in result.json.
  // `refine ARGUMENTS --output_dir=DIR` (exit 0), its output and result.
  const auto refine_into =
      [&](const std::string& arguments, const std::string& name, ToolRun* run) {
        const std::string directory = Path(name);
        *run = RunTool("refine " + arguments + " --output_dir=" + directory);
        EXPECT_EQ(run->exit_code, 0) << run->output;
        return ReadJson(directory + "/result.json");
      };
  ToolRun chained;
  const nlohmann::json chain =
      refine_into(hop + " --intervals=4 --substeps=4 --finer_intervals=8",
                  "grids",
                  &chained);
  EXPECT_NE(chained.output.find("| 8 | "), std::string::npos) << chained.output;
  // Each grid is reported as it is solved, before the table at the end.
  const size_t first_grid = chained.output.find("[grid] 4 intervals per phase");
  const size_t second_grid =
      chained.output.find("[grid] 8 intervals per phase");
  EXPECT_NE(first_grid, std::string::npos) << chained.output;
  EXPECT_NE(second_grid, std::string::npos) << chained.output;
  EXPECT_LT(first_grid, second_grid) << chained.output;
  ASSERT_EQ(chain["shooting"]["grids"].size(), 2u);
  EXPECT_EQ(chain["shooting"]["grids"][0]["intervals_per_phase"], 4);
  EXPECT_EQ(chain["shooting"]["intervals_per_phase"], 8);
  EXPECT_EQ(chain["trajectory"]["q"].size(), 25u);  // 3 x 8 nodes + end
  EXPECT_LE(chain["shooting"]["grids"][1]["objective"].get<double>(),
            1.0001 * chain["shooting"]["grids"][0]["objective"].get<double>());
  EXPECT_EQ(chain["shooting"]["finer_grid_smoothing"], 1e-3);
  // --finer_grid_smoothing: the finer grid starts at the coarse optimum's
  // own (final) smoothing; no worse than the coarse grid either.
  ToolRun unsmoothed_run;
  const nlohmann::json unsmoothed =
      refine_into(hop +
                      " --intervals=4 --substeps=4 --finer_intervals=8 "
                      "--finer_grid_smoothing=1e-6",
                  "grids_final_smoothing",
                  &unsmoothed_run);
  EXPECT_EQ(unsmoothed["usable"], true);
  EXPECT_EQ(unsmoothed["shooting"]["finer_grid_smoothing"], 1e-6);
  EXPECT_LE(
      unsmoothed["shooting"]["grids"][1]["objective"].get<double>(),
      1.0001 * unsmoothed["shooting"]["grids"][0]["objective"].get<double>());
  // Each grid is written as soon as it is solved, before its line: when a
  // chain's first line comes, result.json already holds that grid, so a
  // chain stopped then keeps it (before, the file came only at the end).
  const auto expect_written_when_reported = [&](const std::string& arguments,
                                                const std::string& name,
                                                int first_grid_intervals) {
    const std::string file = Path(name) + "/result.json";
    const std::string first_line =
        "[grid] " + std::to_string(first_grid_intervals) + " intervals";
    int reported = 0;
    const ToolRun run = RunTool(
        "refine " + arguments + " --output_dir=" + Path(name),
        [&](const std::string& line) {
          if (line.rfind(first_line, 0) != 0) return;
          ++reported;
          EXPECT_TRUE(fs::exists(file)) << arguments;
          if (!fs::exists(file)) return;
          const nlohmann::json grids = ReadJson(file)["shooting"]["grids"];
          EXPECT_TRUE(std::any_of(grids.begin(),
                                  grids.end(),
                                  [&](const nlohmann::json& grid) {
                                    return grid["intervals_per_phase"] ==
                                           first_grid_intervals;
                                  }))
              << arguments << "\n"
              << grids;
        });
    EXPECT_EQ(run.exit_code, 0) << arguments << "\n" << run.output;
    EXPECT_EQ(reported, 1) << arguments << "\n" << run.output;
  };
  expect_written_when_reported(
      hop + " --intervals=4 --substeps=4 --finer_intervals=8", "early", 4);
  expect_written_when_reported(
      Path("early") + " --finer_intervals=16,32", "early_continued", 16);

  // A saved shooting result continues from its solution, penalty and
  // multipliers with its own options (RK4 4 steps here, not the flag's
  // default 8): 4 -> 8 intervals from the file is the in-process chain
  // above (the same objective and iterations, up to the summation order:
  // this one runs on one Ceres thread, the chain on two).
  ToolRun resumed;
  const nlohmann::json resumed_chain =
      refine_into(hop + "/shooting --finer_intervals=8 --num_threads=1",
                  "continued",
                  &resumed);
  EXPECT_EQ(resumed_chain["shooting"]["substeps"], 4);
  ASSERT_EQ(resumed_chain["shooting"]["grids"].size(), 2u);
  EXPECT_EQ(resumed_chain["shooting"]["grids"][0],
            result["shooting"]["grids"][0]);
  EXPECT_NEAR(resumed_chain["metrics"]["objective"].get<double>(),
              chain["metrics"]["objective"].get<double>(),
              1e-9 * chain["metrics"]["objective"].get<double>());
  EXPECT_NEAR(resumed_chain["shooting"]["ceres_iterations"].get<double>(),
              chain["shooting"]["ceres_iterations"].get<double>(),
              0.05 * chain["shooting"]["ceres_iterations"].get<double>());
  EXPECT_EQ(resumed_chain["collocation"]["objective"],
            result["collocation"]["objective"]);
  EXPECT_FALSE(resumed_chain["shooting"]["multipliers"].empty());
  // The same grid with other RK4 steps (the integrator check): a second
  // row on 4 intervals, 8 steps recorded, W within 1 % (the 4-step
  // integration error of this grid), written beside the source by default.
  const ToolRun integrator =
      RunTool("refine " + hop + "/shooting --intervals=4 --substeps=8");
  ASSERT_EQ(integrator.exit_code, 0) << integrator.output;
  EXPECT_NE(integrator.output.find("| 4 | 8 | "), std::string::npos)
      << integrator.output;
  const nlohmann::json steps = ReadJson(hop + "/shooting_m4_s8/result.json");
  EXPECT_EQ(steps["shooting"]["grids"][1]["substeps"], 8);
  EXPECT_EQ(steps["shooting"]["substeps"], 8);
  EXPECT_NEAR(steps["metrics"]["objective"].get<double>(),
              result["metrics"]["objective"].get<double>(),
              1e-2 * result["metrics"]["objective"].get<double>());
  ExpectUsageError("refine " + hop + "/shooting", "--finer_intervals");
  // With --sequence a shooting result starts a new solve of that sequence
  // from its trajectory. Its own sequence with its own durations, on its
  // grid and RK4 steps, is a start on the converged solution (up to the
  // resampling on uniform knots), so the new solve ends at the same W; the
  // start and the refined collocation result are recorded.
  std::string own_sequence;
  for (const nlohmann::json& phase : result["phases"]) {
    char duration[64];
    std::snprintf(
        duration, sizeof(duration), "%.17g", phase["duration"].get<double>());
    own_sequence += std::string(own_sequence.empty() ? "" : ",") +
                    (phase["contacts"].empty() ? "flight" : "stance") + ":" +
                    duration;
  }
  ToolRun restarted_run;
  const nlohmann::json restarted =
      refine_into(hop + "/shooting --sequence=" + own_sequence +
                      " --intervals=4 --substeps=4",
                  "restarted",
                  &restarted_run);
  EXPECT_EQ(restarted["usable"], true);
  EXPECT_NEAR(restarted["metrics"]["objective"].get<double>(),
              result["metrics"]["objective"].get<double>(),
              1e-6 * result["metrics"]["objective"].get<double>());
  EXPECT_EQ(restarted["shooting"]["start"], hop + "/shooting/result.json");
  EXPECT_EQ(restarted["collocation"]["path"], result["collocation"]["path"]);
  EXPECT_EQ(restarted["collocation"]["sequence"], own_sequence);
  ASSERT_EQ(restarted["shooting"]["grids"].size(), 1u);
  EXPECT_TRUE(result["shooting"]["start"].is_null());
  // By default beside the start, in its shooting/ directory.
  EXPECT_EQ(RunTool("refine " + hop + "/shooting --sequence=" + own_sequence +
                    " --intervals=4 --substeps=4 --num_threads=1")
                .exit_code,
            0);
  EXPECT_EQ(
      ReadJson(hop + "/shooting/shooting/result.json")["shooting"]["start"],
      hop + "/shooting/result.json");
  ExpectUsageError("refine " + hop + "/shooting --sequence=L", "'L'");
  // A saved row of another width than the model's is named, not read.
  nlohmann::json narrow = result;
  narrow["trajectory"]["q"][2].erase(narrow["trajectory"]["q"][2].begin());
  std::filesystem::create_directories(Path("narrow"));
  std::ofstream(Path("narrow") + "/result.json") << narrow.dump();
  ExpectUsageError("refine " + Path("narrow") + " --sequence=" + own_sequence,
                   "trajectory.q[2]");
  // A continuation keeps the end-state contact rows as its source had them.
  ToolRun open_end_run;
  const nlohmann::json open_end_fine = refine_into(
      nodes_contacts + " --finer_intervals=8", "open_end_8", &open_end_run);
  EXPECT_EQ(open_end_fine["shooting"]["end_contact_constraints"], false);
  EXPECT_EQ(resumed_chain["shooting"]["end_contact_constraints"], true);
  EXPECT_EQ(result["shooting"]["node_spacing"], "uniform");
  EXPECT_TRUE(chain["shooting"]["grid_extrapolation"].is_null());  // 2 grids
  // --node_spacing=cosine: recorded, and kept by a continuation from the
  // file, whose nodes are then every other node of the finer grid.
  ToolRun cosine_run;
  const nlohmann::json cosine =
      refine_into(hop + " --intervals=4 --substeps=4 --node_spacing=cosine",
                  "cosine",
                  &cosine_run);
  EXPECT_EQ(cosine["shooting"]["node_spacing"], "cosine");
  const nlohmann::json cosine_fine = refine_into(
      Path("cosine") + " --finer_intervals=8", "cosine_8", &cosine_run);
  EXPECT_EQ(cosine_fine["shooting"]["node_spacing"], "cosine");
  ASSERT_EQ(cosine_fine["trajectory"]["t"].size(), 25u);
  const double first = cosine_fine["phases"][0]["duration"].get<double>();
  EXPECT_NEAR(cosine_fine["trajectory"]["t"][1].get<double>(),
              first * 0.5 * (1.0 - std::cos(M_PI / 8.0)),
              1e-9);
  ExpectUsageError("refine " + hop + "/shooting --finer_intervals=8 " +
                       "--node_spacing=cosine",
                   "node spacing");
  ExpectUsageError("refine " + hop + " --node_spacing=chebyshev",
                   "--node_spacing");
  // A shooting result without what a continuation needs (this one is
  // trimmed to what resimulate reads) is refused, naming the field.
  ExpectUsageError("refine " + std::string(CERES_GAIT_SOURCE_DIR) +
                       "/tests/data/biped_walk_shooting.json "
                       "--finer_intervals=16",
                   "metrics");
  ExpectUsageError("refine " + hop + "/shooting --intervals=6",
                   "not a multiple");
  ExpectUsageError("refine " + hop + "/shooting --finer_intervals=4",
                   "--finer_intervals");
  ExpectUsageError("refine " + hop + " --intervals=4 --finer_intervals=6",
                   "--finer_intervals");
  ExpectUsageError("refine " + hop + " --intervals=4 --finer_intervals=4",
                   "--finer_intervals");
  ExpectUsageError("refine " + hop + " --num_threads=-1", "--num_threads");
  ExpectUsageError("refine " + hop + "/shooting --num_threads=-2",
                   "--num_threads");
  // --jobs parallelises the references of a sweep; one result has one.
  ExpectUsageError("refine " + hop + " --jobs=2", "--jobs");
  ExpectUsageError("refine " + hop + "/shooting --intervals=8 --jobs=2",
                   "--jobs");
  ExpectUsageError("refine " + hop + " --finer_intervals=16,x",
                   "--finer_intervals");
  ExpectUsageError("sweep biped --finer_intervals=16", "--finer_intervals");
  ExpectUsageError("sweep hopper_hop --intervals=8 --finer_intervals=12",
                   "--finer_intervals");

  ExpectUsageError("refine", "RESULT_DIR");
  ExpectUsageError("refine " + Path("nothing_here"), "cannot be read");
  // A shooting result (nodes not uniform in time) is no sequence source.
  ExpectUsageError("refine " + hop + " --sequence=@" + hop + "/shooting",
                   "multiple-shooting result");
  ExpectUsageError("refine " + hop + " --intervals=0", "--intervals");
  ExpectUsageError("refine " + hop + " --substeps=0", "--substeps");
  ExpectUsageError("refine " + hop + " --time_gauge=start", "--time_gauge");
  ExpectUsageError("refine " + hop + " --iterations_per_solve=0",
                   "--iterations_per_solve");
  ExpectUsageError("refine " + hop + " --shooting_method=newton",
                   "--shooting_method");
  ExpectUsageError("refine " + hop + " --newton_iterations=-1",
                   "--newton_iterations");
  ExpectUsageError("refine " + hop + " --finer_grid_smoothing=0",
                   "--finer_grid_smoothing");
  const std::string not_result = WriteFile("x.json", "{\"name\": 1}");
  ExpectUsageError("refine " + not_result, "not a collocation result");
  // A directory with a sweep.json is a sweep to refine: it takes neither a
  // sequence nor an output directory, and a malformed sweep file is named.
  fs::create_directories(Path("sweep_dir"));
  WriteFile("sweep_dir/sweep.json", "{\"problem\": \"biped\"}");
  ExpectUsageError("refine " + Path("sweep_dir") + " --sequence=L",
                   "--sequence");
  ExpectUsageError("refine " + Path("sweep_dir") + " --finer_intervals=12",
                   "--finer_intervals");
  const ToolRun malformed_sweep = RunTool("refine " + Path("sweep_dir"));
  EXPECT_EQ(malformed_sweep.exit_code, 2) << malformed_sweep.output;
  EXPECT_NE(malformed_sweep.output.find("parameter"), std::string::npos)
      << malformed_sweep.output;
}

// --min_phase_duration holds every phase of the prescribed sequence at least
// that long. Below the hop's phases it changes nothing. Above its flights the
// hop must change: the interior point (the default) finds it, a hop whose
// leg retracts in the first flight and touches down later, dearer than the
// free hop, with the last flight on the bound and reported there. The
// augmented Lagrangian does not find it from the hop's start (it ends
// infeasible), which is how a solve that does not converge is reported: the
// result is written, marked not usable (exit 1), naming the constraint
// that failed. A continuation keeps the bound.
TEST_F(CliTest, RefineHoldsEveryPhaseAboveTheMinimumDuration) {
  const std::string hop = Path("hop");
  ASSERT_EQ(RunTool("solve hopper_hop --output_dir=" + hop).exit_code, 0);
  // `refine HOP --intervals=4 --substeps=4 FLAGS` into `name`: its result.
  const auto refine_hop = [&](const std::string& flags,
                              const std::string& name,
                              int expected_exit,
                              ToolRun* run) {
    const std::string directory = Path(name);
    *run = RunTool("refine " + hop + " --intervals=4 --substeps=4 " + flags +
                   " --output_dir=" + directory);
    EXPECT_EQ(run->exit_code, expected_exit) << run->output;
    return ReadJson(directory + "/result.json");
  };
  ToolRun run;
  const nlohmann::json free = refine_hop("", "free", 0, &run);
  ASSERT_EQ(free["phases"].size(), 3u);  // flight, stance, flight
  EXPECT_TRUE(free["shooting"]["phases_at_lower_bound"].empty());
  const double free_work = free["metrics"]["positive_work"].get<double>();
  double shortest = free["phases"][1]["duration"].get<double>();
  for (int p : {0, 2}) {
    shortest = std::min(shortest, free["phases"][p]["duration"].get<double>());
  }

  // An inactive bound changes the interior point's path, not its KKT point:
  // the same W up to the KKT tolerance.
  const nlohmann::json inactive =
      refine_hop("--min_phase_duration=" + std::to_string(0.5 * shortest),
                 "inactive",
                 0,
                 &run);
  EXPECT_NEAR(inactive["metrics"]["positive_work"].get<double>(),
              free_work,
              1e-6 * free_work);
  EXPECT_TRUE(inactive["shooting"]["phases_at_lower_bound"].empty());

  const double bound = 1.1 * shortest;
  ASSERT_LT(bound, free["phases"][1]["duration"].get<double>());
  const std::string bound_flag =
      "--min_phase_duration=" + std::to_string(bound);
  const nlohmann::json bounded = refine_hop(bound_flag, "bounded", 0, &run);
  EXPECT_NE(run.output.find("at the lower bound of a phase's"),
            std::string::npos)
      << run.output;
  EXPECT_EQ(bounded["usable"], true);
  const double recorded = bounded["shooting"]["min_phase_duration"];
  EXPECT_NEAR(recorded, bound, 1e-6 * bound);
  // The interior point relaxes every bound by 1e-8 (bound_relax_factor).
  for (const nlohmann::json& phase : bounded["phases"]) {
    EXPECT_GE(phase["duration"].get<double>(), recorded - 2e-8);
  }
  EXPECT_FALSE(bounded["shooting"]["phases_at_lower_bound"].empty());
  EXPECT_GT(bounded["metrics"]["positive_work"].get<double>(), free_work);

  const nlohmann::json stuck = refine_hop(
      bound_flag + " --shooting_method=augmented_lagrangian", "stuck", 1, &run);
  EXPECT_NE(run.output.find("Not converged"), std::string::npos) << run.output;
  EXPECT_EQ(stuck["usable"], false);
  EXPECT_TRUE(stuck["failed_constraint"].is_string());
  for (const nlohmann::json& phase : stuck["phases"]) {
    EXPECT_GE(phase["duration"].get<double>(), recorded * (1.0 - 1e-9));
  }
  EXPECT_GT(stuck["metrics"]["max_violation"].get<double>(), 1e-6);

  // A continuation from the file reads the bound back.
  const std::string finer_dir = Path("bounded_8");
  EXPECT_EQ(RunTool("refine " + Path("bounded") + " --finer_intervals=8 " +
                    "--output_dir=" + finer_dir)
                .exit_code,
            0);
  const nlohmann::json finer = ReadJson(finer_dir + "/result.json");
  EXPECT_EQ(finer["shooting"]["min_phase_duration"], recorded);
  EXPECT_EQ(finer["shooting"]["phases_at_lower_bound"],
            bounded["shooting"]["phases_at_lower_bound"]);

  ExpectUsageError("refine " + hop + " --min_phase_duration=0",
                   "--min_phase_duration");
  ExpectUsageError("refine " + hop + " --min_phase_duration=-0.1",
                   "--min_phase_duration");
  ExpectUsageError("refine " + hop + " --min_phase_duration=nan",
                   "--min_phase_duration");
  ExpectUsageError("refine " + Path("bounded") +
                       " --finer_intervals=8 --min_phase_duration=inf",
                   "--min_phase_duration");
}

TEST_F(CliTest, BadProblemFilesExitTwoNamingFileAndField) {
  const std::string malformed = WriteFile("malformed.json", "{\"name\": ");
  ExpectUsageError("solve " + malformed, "malformed.json");
  const std::string negative_mass = WriteFile(
      "negative_mass.json",
      R"({"name": "x", "model": {"name": "hopper1d", "parameters": {"m3": -0.05}},
          "time": {"h": 0.1, "knots": 5}})");
  ExpectUsageError("solve " + negative_mass, "m3");
  ExpectUsageError("check " + negative_mass, "negative_mass.json");
  const std::string unknown_field =
      WriteFile("unknown.json",
                R"({"name": "x", "model": {"name": "hopper1d"},
          "time": {"h": 0.1, "knots": 5}, "colour": "red"})");
  ExpectUsageError("check " + unknown_field, "colour");
}

TEST_F(CliTest, CheckAcceptsAValidFileAndHelpWorks) {
  const ToolRun check = RunTool(std::string("check ") + CERES_GAIT_SOURCE_DIR +
                                "/problems/hopper_passive.json");
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_NE(check.output.find("61 knots"), std::string::npos) << check.output;
  const ToolRun help = RunTool("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.output.find("solve PROBLEM"), std::string::npos);
  EXPECT_NE(help.output.find("hopper_passive"), std::string::npos);
}

TEST_F(CliTest, CompareWritesTheComparison) {
  const std::string out = Path("comparison");
  const ToolRun run = RunTool(
      "compare hopper_passive --time_steps=0.5,0.2 "
      "--output_dir=" +
      out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json comparison = ReadJson(out + "/comparison.json");
  ASSERT_EQ(comparison["runs"].size(), 4u);
  for (const auto& entry : comparison["runs"]) {
    EXPECT_TRUE(fs::exists(out + "/" + entry["directory"].get<std::string>() +
                           "/result.json"));
    EXPECT_EQ(entry["usable"], true);
  }
  EXPECT_TRUE(fs::exists(out + "/analytic.csv"));
  EXPECT_NE(run.output.find("partial_trapezoid"), std::string::npos);
}

TEST_F(CliTest, SweepWarmStartsFromTheNeighbour) {
  const std::string out = Path("sweep");
  const ToolRun run = RunTool(
      "sweep hopper_hop --apex_heights=1.25:1.3:0.05 "
      "--schemes=backward_euler --output_dir=" +
      out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json sweep = ReadJson(out + "/sweep.json");
  EXPECT_EQ(sweep["parameter"], "apex_height");
  ASSERT_EQ(sweep["points"].size(), 2u);
  for (const auto& point : sweep["points"]) {
    EXPECT_EQ(point["usable"], true);
    EXPECT_GT(point["positive_work"].get<double>(), 0.0);
    const nlohmann::json result = ReadJson(
        out + "/" + point["directory"].get<std::string>() + "/result.json");
    EXPECT_NEAR(result["trajectory"]["q"][0][0].get<double>(),
                point["apex_height"].get<double>(),
                1e-6);
  }
  // The progress line names each point.
  EXPECT_NE(run.output.find("[2/2]"), std::string::npos) << run.output;
  ExpectUsageError("sweep hopper_hop --apex_heights=1.3", "--apex_heights");
  ExpectUsageError("sweep hopper_hop --apex_heights=1.5:1.1:0.1",
                   "--apex_heights");
  ExpectUsageError(
      "sweep hopper_passive --apex_heights=1.2:1.3:0.1 "
      "--scheme=backward_euler",
      "--scheme");
}

// The apex sweep's shooting column (Fig. 5's reference). A coarse shooting
// grid keeps it short; the claims checked do not depend on its accuracy:
// every height has a usable reference that starts from that height's result,
// backward Euler over-predicts the work (its numerical damping must be paid
// by the actuator; measured 200 % and more at N = 40), and the reported
// energetic error is |W - W_shooting| / W_shooting of the two reported W.
TEST_F(CliTest, SweepWithTheShootingReference) {
  const std::string out = Path("sweep_reference");
  const ToolRun run = RunTool(
      "sweep hopper_hop --apex_heights=1.25:1.3:0.05 "
      "--schemes=backward_euler --reference=shooting --intervals=4 "
      "--substeps=4 --output_dir=" +
      out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json sweep = ReadJson(out + "/sweep.json");
  ASSERT_EQ(sweep["points"].size(), 2u);
  ASSERT_EQ(sweep["reference"].size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    const nlohmann::json& point = sweep["points"][i];
    const nlohmann::json& reference = sweep["reference"][i];
    EXPECT_EQ(reference["apex_height"], point["apex_height"]);
    ASSERT_EQ(reference["usable"], true) << reference["message"];
    EXPECT_EQ(reference["refined"], point["directory"]);
    const double shooting = reference["positive_work"].get<double>();
    const double collocation = point["positive_work"].get<double>();
    EXPECT_GT(shooting, 0.0);
    EXPECT_GT(collocation, 1.5 * shooting);
    EXPECT_NEAR(point["energetic_error"].get<double>(),
                std::abs(collocation - shooting) / shooting,
                1e-12);
    const nlohmann::json result = ReadJson(
        out + "/" + reference["directory"].get<std::string>() + "/result.json");
    EXPECT_EQ(result["method"], "multiple_shooting");
  }
  EXPECT_NE(run.output.find("multiple_shooting"), std::string::npos)
      << run.output;
  ExpectUsageError("sweep hopper_hop --reference=exact", "--reference");
  ExpectUsageError("sweep biped --reference=shooting --shard=1/2",
                   "--reference");
}

TEST_F(CliTest, SpeedSweepAndPlotFlagErrors) {
  ExpectUsageError("sweep biped --speeds=1.0:0.5:0.1", "--speeds");
  ExpectUsageError("sweep biped --speeds=0.3", "--speeds");
  ExpectUsageError("sweep biped --speeds=0:1:0.1", "--speeds");
  ExpectUsageError("sweep biped --directions=sideways", "--directions");
  ExpectUsageError("sweep biped --shard=3/2", "--shard");
  ExpectUsageError("sweep biped --shard=1", "--shard");
  ExpectUsageError("sweep biped --speed=0.3", "--speeds");
  ExpectUsageError("sweep biped --schemes=rk4", "--schemes");
  ExpectUsageError("sweep biped --jobs=0", "--jobs");
  ExpectUsageError("sweep biped --restarts=-1", "--restarts");
  ExpectUsageError("sweep hopper_hop --restarts=0", "--restarts");
  ExpectUsageError("sweep --merge", "parts");
  ExpectUsageError("sweep --merge " + Path("no_such_part"), "no_such_part");
  ExpectUsageError("plot " + Path("no_such_dir"), "no_such_dir");
  ExpectUsageError("plot", "DIR");
}

TEST_F(CliTest, AtlasFlagErrorsAndASmallAtlas) {
  ExpectUsageError("atlas hopper_hop", "not a half- or full-stride");
  ExpectUsageError("atlas biped --parameter=k_x", "--parameter=k_x");
  ExpectUsageError("atlas biped --values=5,-1", "k_l");
  ExpectUsageError("atlas biped --values=5,a", "--values");
  ExpectUsageError("atlas biped --values=5 --shard=1/2", "--shard");
  ExpectUsageError("atlas biped --shard=3/2", "--shard");
  ExpectUsageError("atlas biped --seed_sweep=" + Path("x"), "seed_sweep");
  ExpectUsageError("atlas --merge", "parts");
  ExpectUsageError("atlas --merge " + Path("no_such_part"), "no_such_part");
  const std::string atlas = Path("atlas");
  const ToolRun run = RunTool(
      "atlas biped --knots=12 --speeds=0.4:0.5:0.1 --values=5,10 "
      "--schemes=backward_euler --directions=up --restarts=0 "
      "--nopenalty_first_starts --jobs=2 --quiet --output_dir=" +
      atlas);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("by speed (rows) and k_l (columns)"),
            std::string::npos)
      << run.output;
  const nlohmann::json file = ReadJson(atlas + "/atlas.json");
  ASSERT_EQ(file["rows"].size(), 2u);
  EXPECT_EQ(file["rows"][0]["directory"], "k_l_5");
  EXPECT_EQ(file["points"].size(), 4u);
  const ToolRun merged =
      RunTool("atlas --merge " + atlas + " --output_dir=" + Path("merged"));
  EXPECT_EQ(merged.exit_code, 0) << merged.output;
  EXPECT_EQ(ReadJson(Path("merged") + "/atlas.json")["rows"].size(), 2u);
}

TEST_F(CliTest, InitialGuessAndSeed) {
  const std::string first = Path("first");
  ASSERT_EQ(
      RunTool("solve hopper_hop --scheme=backward_euler --output_dir=" + first)
          .exit_code,
      0);
  const std::string second = Path("second");
  const ToolRun warm = RunTool(
      "solve hopper_hop --scheme=backward_euler --initial_guess=" + first +
      " --output_dir=" + second);
  EXPECT_EQ(warm.exit_code, 0) << warm.output;
  EXPECT_EQ(ReadJson(second + "/result.json")["start"], "initial_guess");
  const std::string seeded = Path("seeded");
  const ToolRun seed = RunTool(
      "solve hopper_hop --scheme=backward_euler --seed=2 --output_dir=" +
      seeded);
  EXPECT_EQ(seed.exit_code, 0) << seed.output;
  EXPECT_EQ(ReadJson(seeded + "/result.json")["problem"]["seed"], 2);

  // A warm start with a NaN (written as null) is an input error naming it.
  std::ifstream in(first + "/result.json");
  nlohmann::json result = nlohmann::json::parse(in);
  result["trajectory"]["qd"][5][1] = nullptr;
  const std::string bad = Path("bad_guess");
  fs::create_directories(bad);
  std::ofstream(bad + "/result.json") << result.dump();
  ExpectUsageError("solve hopper_hop --initial_guess=" + bad,
                   "trajectory.qd[5][1]");
  ExpectUsageError("solve hopper_hop --initial_guess=" + Path("nowhere"),
                   "--initial_guess");
  ExpectUsageError("solve hopper_hop --seed=-3", "--seed");
  ExpectUsageError("solve hopper_hop --apex_height=-1", "--apex_height");
}

}  // namespace
}  // namespace ceres_gait
