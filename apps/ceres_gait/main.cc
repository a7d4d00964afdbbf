// The ceres_gait command: solve a problem, check a problem file, run the
// passive-hopper comparison or a sweep, or plot a result directory. See
// `ceres_gait --help`.
//
// Exit codes: 0 usable; 1 solved but not usable (the result is still
// written and marked usable: false); 2 usage or input error (nothing
// written); 3 runtime failure: a write failed, SIGINT / SIGTERM stopped
// the command (interrupt.h: what was solved is written, the interrupted
// solve marked usable: false with message "interrupted"), or anything
// unexpected (last_resort.h).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <string>

#include "apps/ceres_gait/commands.h"
#include "apps/ceres_gait/flags.h"
#include "apps/ceres_gait/interrupt.h"
#include "apps/ceres_gait/last_resort.h"
#include "apps/ceres_gait/plot_command.h"
#include "apps/ceres_gait/progress.h"
#include "apps/ceres_gait/report_command.h"
#include "ceres_gait/analysis/gait_analysis.h"
#include "ceres_gait/homotopy/homotopy_solver.h"
#include "ceres_gait/homotopy/multi_start.h"
#include "ceres_gait/io/atomic_file.h"
#include "ceres_gait/io/input_limits.h"
#include "ceres_gait/io/provenance.h"
#include "ceres_gait/io/result_reader.h"
#include "ceres_gait/io/result_writer.h"
#include "ceres_gait/models/model_catalog.h"
#include "ceres_gait/shooting/resimulation.h"
#include "ceres_gait/studies/apex_sweep.h"
#include "ceres_gait/studies/gait_atlas.h"
#include "ceres_gait/studies/grid_extrapolation.h"
#include "ceres_gait/studies/passive_comparison.h"
#include "ceres_gait/studies/refine.h"
#include "ceres_gait/studies/speed_sweep.h"
#include "ceres_gait/studies/speed_sweep_reference.h"
#include "ceres_gait/transcription/builtin_problems.h"
#include "ceres_gait/transcription/gait_problem.h"
#include "ceres_gait/transcription/problem_document.h"
#include "glog/logging.h"
#include "nlohmann/json.hpp"

namespace ceres_gait {
namespace cli {
namespace {

constexpr int kUsable = 0;
constexpr int kNotUsable = 1;
constexpr int kUsageError = 2;
constexpr int kRuntimeFailure = 3;

// kUsable when every entry (a sweep point, a comparison run) is usable.
template <typename Entries>
int UsableExitCode(const Entries& entries) {
  for (const auto& entry : entries) {
    if (!entry.usable) return kNotUsable;
  }
  return kUsable;
}

int UsageError(const std::string& message) {
  std::cerr << "ceres_gait: " << message << "\n";
  return kUsageError;
}

// A study (solve, sweep, refine, comparison) that returned an error: a
// runtime failure when a write failed or a signal stopped it, bad input
// otherwise.
int StudyError(const std::string& message) {
  std::cerr << "ceres_gait: " << message << "\n";
  return NumFailedWrites() > 0 || StopRequested() ? kRuntimeFailure
                                                  : kUsageError;
}

// The exit code of a study that ran to its end with `status`, or
// kRuntimeFailure when a write failed on the way (a candidate's or a
// point's file: the study went on and wrote the rest) or a signal stopped it
// (its results are written, not usable).
int Finished(int status) {
  if (NumFailedWrites() > 0) {
    static bool reported = false;  // a sweep's refine finishes twice
    if (!reported) {
      std::cerr << "ceres_gait: " << NumFailedWrites()
                << " file(s) could not be written (the errors above); the "
                   "rest is written\n";
    }
    reported = true;
    return kRuntimeFailure;
  }
  if (!StopRequested()) return status;
  std::cerr << "ceres_gait: interrupted; what was solved is written, the "
               "interrupted solve marked usable: false\n";
  return kRuntimeFailure;
}

// The verbosity of the library's own logs: --verbose=3 only adds Ceres's
// warnings (SetUpLogging).
int LibraryVerbosity() { return std::min(Verbosity(), 2); }

// Loads PROBLEM, applies the flags and validates the result; the solves of
// the spec stop on a signal and report their stages (unless --quiet).
bool LoadSpec(const ParsedCommandLine& command_line,
              ProblemSpec* spec,
              std::string* error) {
  if (command_line.positional.size() != 1) {
    *error = command_line.command + " takes exactly one PROBLEM (got " +
             std::to_string(command_line.positional.size()) + ")";
    return false;
  }
  std::string text, source;
  if (!LoadProblemText(command_line.positional[0], &text, &source, error)) {
    return false;
  }
  nlohmann::json document;
  if (!ParseProblemDocument(text, source, &document, error)) return false;
  if (!document.is_object()) {
    *error = source + ": must hold an object (keys and values)";
    return false;
  }
  if (!ApplyProblemFlags(command_line.set_flags, &document, error)) {
    return false;
  }
  const std::string label =
      command_line.set_flags.empty() ? source : source + " with the flags";
  // A flag's bytes that are not UTF-8 are replaced, not an exception.
  const std::string text_with_flags =
      document.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (!ParseProblemSpec(text_with_flags, label, spec, error) ||
      !CheckProblemSize(*spec, /*solves_at_once=*/1, error)) {
    return false;
  }
  spec->homotopy.stop_requested = StopFlag();
  if (!Quiet()) spec->homotopy.progress = StageProgressToStderr();
  return true;
}

int Solve(const ParsedCommandLine& command_line) {
  ProblemSpec spec;
  std::string error;
  if (!LoadSpec(command_line, &spec, &error)) return UsageError(error);
  const std::string output_dir =
      OutputDirectory(command_line.set_flags, spec.name);
  if (!CheckOutputDirectory(output_dir, "--output_dir", &error)) {
    return UsageError(error);
  }
  std::unique_ptr<Trajectory> initial_guess;
  if (!InitialGuessPath().empty()) {
    ModelDescription model;
    FindModelDescription(spec.model, &model);
    initial_guess = std::make_unique<Trajectory>();
    if (!ReadInitialGuess(InitialGuessPath(),
                          model,
                          spec.knots,
                          initial_guess.get(),
                          &error)) {
      return UsageError("--initial_guess: " + error);
    }
  }
  int jobs = 1;
  if (!JobsFlag(&jobs, &error)) return UsageError(error);
  SetProvenanceThreads(spec.homotopy.num_threads);
  MultiStartResult solved;
  if (!SolveFromStarts(spec,
                       initial_guess.get(),
                       LibraryVerbosity(),
                       &solved,
                       &error,
                       jobs)) {
    return StudyError(error);
  }
  const GaitProblem* problem = solved.problem.get();
  const HomotopySummary& summary = solved.summary;
  if (!WriteResult(
          *problem, summary, output_dir, &error, solved.start, solved.starts)) {
    std::cerr << "ceres_gait: " << error << "\n";
    return kRuntimeFailure;
  }
  std::cout << summary.BriefReport() << " (best start: " << solved.start << "; "
            << solved.starts.size() << " start(s), "
            << solved.wall_time_in_seconds << " s wall)\n"
            << summary.message << "\n";
  if (spec.half_stride || spec.full_stride) {
    const GaitAnalysis gait = AnalyseGait(*problem);
    std::cout << "gait: " << gait.label << ", cost of transport "
              << problem->Objective() << ", stride time " << gait.stride_time
              << ", double support " << gait.double_support_fraction
              << ", flight " << gait.flight_fraction << ", humps "
              << gait.max_humps << "\n";
  }
  std::cout << "wrote " << output_dir << "/result.json, " << output_dir
            << "/trajectory.csv\n";
  return Finished(summary.IsSolutionUsable() ? kUsable : kNotUsable);
}

int Check(const ParsedCommandLine& command_line) {
  ProblemSpec spec;
  std::string error;
  if (!LoadSpec(command_line, &spec, &error)) return UsageError(error);
  std::cout << command_line.positional[0] << ": ok (problem " << spec.name
            << ", model " << spec.model << ", " << ToString(spec.scheme) << ", "
            << spec.knots << " knots, h = " << spec.h
            << ", duration = " << spec.duration << ")\n";
  return kUsable;
}

int Compare(const ParsedCommandLine& command_line) {
  PassiveComparisonOptions options;
  std::string error;
  if (!LoadSpec(command_line, &options.problem, &error)) {
    return UsageError(error);
  }
  if (!ComparisonTimeSteps(&options.time_steps, &error) ||
      !SchemesFlag(&options.schemes, &error)) {
    return UsageError(error);
  }
  options.output_dir = OutputDirectory(command_line.set_flags,
                                       options.problem.name + "_comparison");
  options.verbosity = LibraryVerbosity();
  SetProvenanceThreads(options.problem.homotopy.num_threads);
  std::vector<PassiveComparisonRun> runs;
  if (!RunPassiveComparison(options, &runs, &error)) {
    return StudyError(error);
  }
  std::cout << PassiveComparisonTable(runs, options.energy_report_time)
            << "wrote " << options.output_dir << "/comparison.json, "
            << options.output_dir << "/analytic.csv and one result "
            << "directory per run\n";
  return Finished(UsableExitCode(runs));
}

// `sweep --merge PART... [--output_dir=DIR]`.
int MergeSweeps(const ParsedCommandLine& command_line) {
  if (command_line.positional.empty()) {
    return UsageError(
        "sweep --merge: give the parts (sweep files or directories)");
  }
  const std::string output_dir =
      OutputDirectory(command_line.set_flags, "biped_sweep");
  SpeedSweepResult result;
  std::string error;
  if (!MergeSpeedSweeps(command_line.positional, output_dir, &result, &error)) {
    return StudyError(error);
  }
  std::cout << SpeedSweepTable(result) << "wrote " << output_dir
            << "/sweep.json\n";
  return Finished(UsableExitCode(result.points));
}

// The shooting reference of the speed sweep in sweep_dir: prints the table
// with the reference rows; the exit code of its references. `jobs`
// refinements are solved at a time, each also on `finer_intervals`.
int RefineSweep(const std::string& sweep_dir,
                const ShootingOptions& options,
                int jobs,
                const std::vector<int>& finer_intervals) {
  SpeedSweepResult result;
  std::string error;
  if (!RefineSpeedSweep(sweep_dir,
                        options,
                        &result,
                        &error,
                        /*progress=*/true,
                        jobs,
                        finer_intervals)) {
    return StudyError("refine: " + error);
  }
  std::cout << SpeedSweepTable(result) << "wrote " << sweep_dir
            << "/sweep.json and one result directory per reference under "
            << sweep_dir << "/shooting_<gait>/v<speed>/\n";
  return Finished(UsableExitCode(result.references));
}

// The options of a speed sweep of `problem` from the sweep flags (speeds,
// schemes, directions, shard, jobs, restarts, starts, seed sweep); false
// with *error, a usage error. output_dir is the caller's.
bool SpeedSweepFlags(const ParsedCommandLine& command_line,
                     ProblemSpec problem,
                     SpeedSweepOptions* options,
                     std::string* error) {
  options->problem = std::move(problem);
  if (!SweepSpeeds(&options->speeds, error) ||
      !SchemesFlag(&options->schemes, error) ||
      !DirectionsFlag(&options->upward, &options->downward, error) ||
      !ShardFlag(&options->shard_index, &options->shard_count, error) ||
      !JobsFlag(&options->jobs, error)) {
    return false;
  }
  if (command_line.set_flags.count("restarts")) {
    options->restarts = RestartsFlag();
    if (options->restarts < 0) {
      *error =
          "--restarts=" + std::to_string(options->restarts) + ": must be >= 0";
      return false;
    }
  }
  options->penalty_first_stage_starts = PenaltyFirstStartsFlag();
  options->seed_sweep = SeedSweepFlag();
  options->verbosity = LibraryVerbosity();
  return true;
}

// `sweep` of a half- or full-stride gait over speed.
int SpeedSweepCommand(const ParsedCommandLine& command_line,
                      ProblemSpec problem) {
  SpeedSweepOptions options;
  std::string error;
  if (!SpeedSweepFlags(command_line, std::move(problem), &options, &error)) {
    return UsageError(error);
  }
  bool shooting_reference = false;
  ShootingOptions shooting;
  std::vector<int> finer_intervals;
  if (!ShootingReferenceFlag(&shooting_reference, &error) ||
      !ShootingFlags(&shooting, &error) ||
      !FinerIntervalsFlag(&finer_intervals, &error)) {
    return UsageError(error);
  }
  if (!finer_intervals.empty() && !shooting_reference) {
    return UsageError(
        "--finer_intervals: the grids of the shooting reference; give "
        "--reference=shooting");
  }
  if (shooting_reference && options.shard_count > 1) {
    return UsageError(
        "--reference=shooting: a shard is not the whole sweep; merge the "
        "shards, then `ceres_gait refine MERGED_DIR`");
  }
  options.output_dir =
      OutputDirectory(command_line.set_flags, options.problem.name + "_sweep");
  SpeedSweepResult result;
  if (!RunSpeedSweep(options, &result, &error)) return StudyError(error);
  std::cout << SpeedSweepTable(result) << "wall time " << result.wall_time_s
            << " s; wrote " << options.output_dir
            << (options.shard_count > 1 ? "/sweep_shard*.json" : "/sweep.json")
            << " and one result directory per candidate under "
            << options.output_dir << "/<scheme>/v<speed>/\n";
  const int status = UsableExitCode(result.points);
  if (!shooting_reference || StopRequested()) return Finished(status);
  shooting.verbosity = options.verbosity;
  const int reference_status =
      RefineSweep(options.output_dir, shooting, options.jobs, finer_intervals);
  return Finished(status == kUsable ? reference_status : status);
}

int Sweep(const ParsedCommandLine& command_line) {
  if (Merge()) return MergeSweeps(command_line);
  ApexSweepOptions options;
  std::string error;
  // --restarts of a speed sweep is the number of generic starts per speed,
  // where 0 is allowed (ceres_gait/studies/speed_sweep.h), not the problem's;
  // for an apex sweep it is the problem's, so the spec is loaded again with it.
  ParsedCommandLine problem_flags = command_line;
  problem_flags.set_flags.erase("restarts");
  if (!LoadSpec(problem_flags, &options.problem, &error)) {
    return UsageError(error);
  }
  SetProvenanceThreads(options.problem.homotopy.num_threads);
  if (options.problem.half_stride || options.problem.full_stride) {
    return SpeedSweepCommand(command_line, options.problem);
  }
  if (command_line.set_flags.count("restarts") &&
      !LoadSpec(command_line, &options.problem, &error)) {
    return UsageError(error);
  }
  if (options.problem.initial_q.count("y") == 0) {
    return UsageError("sweep: " + options.problem.name +
                      " has no apex height (initial_state.q.y) to sweep");
  }
  if (command_line.set_flags.count("seed_sweep")) {
    return UsageError(
        "--seed_sweep: seeds a speed sweep; an apex sweep continues each "
        "height from its neighbour");
  }
  if (!SweepApexHeights(&options.apex_heights, &error) ||
      !SchemesFlag(&options.schemes, &error) ||
      !ShootingReferenceFlag(&options.shooting_reference, &error) ||
      !ShootingFlags(&options.shooting, &error) ||
      !FinerIntervalsFlag(&options.finer_intervals, &error)) {
    return UsageError(error);
  }
  options.output_dir =
      OutputDirectory(command_line.set_flags, options.problem.name + "_sweep");
  options.verbosity = LibraryVerbosity();
  std::vector<ApexSweepPoint> points;
  std::vector<ApexSweepReference> references;
  if (!RunApexSweep(options, &points, &error, &references)) {
    return StudyError(error);
  }
  std::cout << ApexSweepTable(points, references) << "wrote "
            << options.output_dir
            << "/sweep.json and one result directory per point\n";
  // A reference that did not converge makes the sweep not usable too.
  const int status = UsableExitCode(points);
  return Finished(status == kUsable ? UsableExitCode(references) : status);
}

// kUsable when every point of every row of the atlas is usable.
int AtlasExitCode(const GaitAtlasResult& result) {
  int status = kUsable;
  for (const GaitAtlasRow& row : result.rows) {
    status = std::max(status, UsableExitCode(row.sweep.points));
  }
  return status;
}

// `atlas --merge PART... [--output_dir=DIR]`.
int MergeAtlases(const ParsedCommandLine& command_line) {
  if (command_line.positional.empty()) {
    return UsageError(
        "atlas --merge: give the parts (atlas files or directories)");
  }
  const std::string output_dir =
      OutputDirectory(command_line.set_flags, "biped_atlas");
  GaitAtlasResult result;
  std::string error;
  if (!MergeGaitAtlases(command_line.positional, output_dir, &result, &error)) {
    return StudyError(error);
  }
  std::cout << GaitAtlasTable(result) << "wrote " << output_dir
            << "/atlas.json\n";
  return Finished(AtlasExitCode(result));
}

// `atlas PROBLEM`: the speed sweep at every value of a model parameter.
int Atlas(const ParsedCommandLine& command_line) {
  if (Merge()) return MergeAtlases(command_line);
  // --restarts is the sweep's generic starts per speed (see Sweep).
  ParsedCommandLine problem_flags = command_line;
  problem_flags.set_flags.erase("restarts");
  ProblemSpec problem;
  std::string error;
  if (!LoadSpec(problem_flags, &problem, &error)) return UsageError(error);
  SetProvenanceThreads(problem.homotopy.num_threads);
  if (!problem.half_stride && !problem.full_stride) {
    return UsageError("atlas: " + problem.name +
                      " is not a half- or full-stride gait problem (no "
                      "half_stride.speed or full_stride.speed)");
  }
  GaitAtlasOptions options;
  if (!SpeedSweepFlags(command_line, problem, &options.sweep, &error) ||
      !ValuesFlag(&options.values, &error)) {
    return UsageError(error);
  }
  options.shard_index = options.sweep.shard_index;
  options.shard_count = options.sweep.shard_count;
  options.parameter = ParameterFlag();
  options.output_dir =
      OutputDirectory(command_line.set_flags, problem.name + "_atlas");
  GaitAtlasResult result;
  if (!RunGaitAtlas(options, &result, &error)) return StudyError(error);
  std::cout << GaitAtlasTable(result) << "wall time " << result.wall_time_s
            << " s; wrote " << options.output_dir
            << (options.shard_count > 1 ? "/atlas_shard*.json" : "/atlas.json")
            << " and one speed sweep per value under " << options.output_dir
            << "/" << options.parameter << "_<value>/\n";
  return Finished(AtlasExitCode(result));
}

// `plot DIR`: the figures of a result, sweep or comparison directory.
int Plot(const ParsedCommandLine& command_line) {
  if (command_line.positional.size() != 1) {
    return UsageError("plot takes exactly one DIR (got " +
                      std::to_string(command_line.positional.size()) + ")");
  }
  std::vector<std::string> command;
  std::string error;
  if (!PlotCommandFor(command_line.positional[0], &command, &error)) {
    return UsageError(error);
  }
  const int status = RunCommand(command);
  if (status == 127) {
    return UsageError("plot: cannot run " + command[0] +
                      " (run scripts/setup.sh, or set CERES_GAIT_PYTHON)");
  }
  return status;
}

// One line on stderr for the grid a refinement has just solved: on the
// biped a finer grid takes hours, and the table comes only at the end.
void ReportGridSolved(const Refinement& refinement) {
  const GridLevel& level = refinement.grids.back();
  std::fprintf(stderr,
               "[grid] %d intervals per phase, %d RK4 steps: %s %.6g, %s "
               "(max violation %.1e, %d outer iterations, %.1f s)\n",
               level.intervals_per_phase,
               level.substeps,
               ObjectiveName(refinement),
               level.objective,
               level.usable ? "usable" : "NOT usable",
               level.max_violation,
               level.outer_iterations,
               level.time_s);
}

// The directory of a RESULT_DIR argument, which may also name its
// result.json: where refine's default output directories go.
std::filesystem::path ResultDirectory(const std::string& source) {
  const std::filesystem::path path = source;
  return path.extension() == ".json" ? path.parent_path() : path;
}

// Where the checkpoints of a refinement into output_dir go.
std::string CheckpointDirectory(const std::string& output_dir) {
  return (std::filesystem::path(output_dir) / "checkpoint").string();
}

// `options` with a checkpoint (ShootingOptions::checkpoint) that writes the
// solve `refinement` is running into output_dir/checkpoint (CheckpointOf):
// after every outer iteration of the augmented Lagrangian, and where Ctrl-C
// stops the interior point. A grid stopped after hours leaves its last
// iterate, which `refine OUTPUT_DIR/checkpoint --intervals=M
// --output_dir=OUTPUT_DIR` continues. KeepGridSolved removes it once the
// grid's result is written. A checkpoint that cannot be written is reported
// once, and the solve goes on.
ShootingOptions WithCheckpoints(const ShootingOptions& options,
                                const Refinement* refinement,
                                const std::string& output_dir) {
  ShootingOptions with = options;
  auto reported = std::make_shared<bool>(false);
  with.checkpoint = [options, refinement, output_dir, reported](
                        const ShootingSolution& iterate) {
    std::string error;
    if (!WriteRefinement(CheckpointOf(*refinement, iterate),
                         options,
                         CheckpointDirectory(output_dir),
                         &error) &&
        !*reported) {
      std::fprintf(stderr, "refine: no checkpoint: %s\n", error.c_str());
      *reported = true;
    }
    if (!Quiet()) PrintOuterIteration(iterate);
    // The augmented Lagrangian has no stop hook of its own: it ends here,
    // with its last outer iteration in the checkpoint just written. The
    // interior point calls this once, when stop_requested ended it.
    if (StopRequested()) {
      throw Interrupted("interrupted; the last iterate is in " +
                        CheckpointDirectory(output_dir) +
                        " (refine it with --intervals=M to continue)");
    }
  };
  return with;
}

// Writes the refinement into output_dir and reports the grid just solved:
// a chain stopped between grids (on the biped a grid takes hours) keeps
// the grids it has solved as a complete result, which `refine
// SHOOTING_RESULT_DIR` continues. The grid's checkpoint is removed.
bool KeepGridSolved(const Refinement& refinement,
                    const ShootingOptions& options,
                    const std::string& output_dir,
                    std::string* error) {
  if (!WriteRefinement(refinement, options, output_dir, error)) return false;
  std::error_code ignored;
  std::filesystem::remove_all(CheckpointDirectory(output_dir), ignored);
  if (!Quiet()) ReportGridSolved(refinement);
  return true;
}

// RefineOnFinerGrids one grid at a time, each written and reported as it is
// solved (KeepGridSolved).
bool RefineGridByGrid(const std::vector<int>& intervals_per_phase,
                      const ShootingOptions& options,
                      const std::string& output_dir,
                      Refinement* refinement,
                      std::string* error) {
  const ShootingOptions with_checkpoints =
      WithCheckpoints(options, refinement, output_dir);
  for (int intervals : intervals_per_phase) {
    if (!RefineOnFinerGrids({intervals}, with_checkpoints, refinement, error) ||
        !KeepGridSolved(*refinement, options, output_dir, error)) {
      return false;
    }
  }
  return true;
}

// Prints a refinement's grids, sequence, energetic error and
// re-simulation; its last grid is already in output_dir (KeepGridSolved).
// The exit code: usable or not.
int ReportRefinement(const Refinement& refinement,
                     const ShootingOptions& options,
                     const std::string& output_dir) {
  const ShootingSolution& s = refinement.shooting;
  const char* what = ObjectiveName(refinement);
  if (refinement.grids.size() > 1) std::cout << GridTable(refinement);
  const std::string extrapolation =
      DescribeGridExtrapolation(ExtrapolateGrid(refinement.grids), what);
  if (!extrapolation.empty()) std::cout << extrapolation << "\n";
  std::cout << "contact sequence: "
            << DescribeContactSequence(refinement.spec, s.phases) << "\n";
  const std::string at_bound = DescribePhasesAtLowerBound(
      refinement.spec, s.phases, options.min_phase_duration);
  if (!at_bound.empty()) std::cout << at_bound << "\n";
  std::cout << s.message << " (" << s.time_s << " s)\n"
            << what << " collocation (" << ToString(refinement.spec.scheme)
            << ") " << refinement.collocation_objective << ", " << what
            << " shooting " << s.objective << ": energetic error "
            << 100.0 * refinement.energetic_error << " %\n"
            << "re-simulated: "
            << (refinement.resimulation_error.empty()
                    ? refinement.resimulation.summary
                    : refinement.resimulation_error)
            << "\n"
            << "wrote " << output_dir << "/result.json\n";
  return Finished(s.usable ? kUsable : kNotUsable);
}

// `refine SHOOTING_RESULT_DIR`: continues a saved shooting result on
// --intervals (a multiple of its grid, or the same grid with other
// --substeps: the integrator check) and then on --finer_intervals, from its
// solution, penalty and multipliers. The options are the saved ones; the
// shooting flags given override them.
int ContinueRefinement(const ParsedCommandLine& command_line,
                       const std::string& source) {
  Refinement refinement;
  ShootingOptions options;
  ShootingOptions flags;
  std::string error;
  if (!ShootingFlags(&flags, &error)) return UsageError(error);
  if (!ReadRefinement(source, &refinement, &options, &error)) {
    return UsageError("refine: " + error);
  }
  const std::set<std::string>& set = command_line.set_flags;
  if (set.count("substeps")) options.substeps = flags.substeps;
  if (set.count("iterations_per_solve")) {
    options.max_iterations_per_solve = flags.max_iterations_per_solve;
  }
  if (set.count("newton_iterations")) {
    options.newton_iterations = flags.newton_iterations;
  }
  if (set.count("shooting_method")) options.method = flags.method;
  options.stop_requested = flags.stop_requested;  // not in the file
  if (set.count("finer_grid_smoothing")) {
    options.finer_grid_smoothing = flags.finer_grid_smoothing;
  }
  if (set.count("end_contact_constraints")) {
    options.end_contact_constraints = flags.end_contact_constraints;
  }
  if (set.count("interior_clearance")) {
    options.interior_clearance = flags.interior_clearance;
  }
  if (set.count("work_cost_per_stage")) {
    options.work_cost_per_stage = flags.work_cost_per_stage;
  }
  if (set.count("time_gauge")) options.time_gauge = flags.time_gauge;
  if (set.count("min_phase_duration")) {
    options.min_phase_duration = flags.min_phase_duration;
  }
  if (set.count("num_threads")) options.num_threads = flags.num_threads;
  if (set.count("node_spacing") &&
      flags.node_spacing != refinement.shooting.node_spacing) {
    return UsageError(std::string("refine SHOOTING_RESULT_DIR continues on "
                                  "the result's own node spacing (") +
                      ToString(refinement.shooting.node_spacing) +
                      "): --node_spacing=" + ToString(flags.node_spacing) +
                      " does not nest with it");
  }
  options.verbosity = LibraryVerbosity();
  SetProvenanceThreads(options.num_threads);
  const int saved_grid = refinement.shooting.intervals_per_phase;
  std::vector<int> grids;
  if (set.count("intervals")) {
    if (flags.intervals_per_phase % saved_grid != 0) {
      return UsageError(
          "--intervals=" + std::to_string(flags.intervals_per_phase) +
          ": not a multiple of the result's " + std::to_string(saved_grid) +
          " intervals per phase");
    }
    grids.push_back(flags.intervals_per_phase);
  }
  std::vector<int> finer;
  if (!FinerIntervalsFlag(
          grids.empty() ? saved_grid : grids.back(), &finer, &error)) {
    return UsageError(error);
  }
  grids.insert(grids.end(), finer.begin(), finer.end());
  if (grids.empty()) {
    return UsageError(
        "refine SHOOTING_RESULT_DIR continues the result: give --intervals=M "
        "(a multiple of its " +
        std::to_string(saved_grid) + ") or --finer_intervals=M1,M2,...");
  }
  // Beside the source by default: RESULT_DIR_m<intervals>_s<substeps>.
  const std::filesystem::path source_dir = ResultDirectory(source);
  const std::string output_dir =
      set.count("output_dir") ? OutputDirectory(set, "")
                              : source_dir.lexically_normal().string() + "_m" +
                                    std::to_string(grids.back()) + "_s" +
                                    std::to_string(options.substeps);
  if (!RefineGridByGrid(grids, options, output_dir, &refinement, &error)) {
    return StudyError("refine: " + error);
  }
  return ReportRefinement(refinement, options, output_dir);
}

int Refine(const ParsedCommandLine& command_line) {
  if (command_line.positional.size() != 1) {
    return UsageError("refine takes exactly one RESULT_DIR (got " +
                      std::to_string(command_line.positional.size()) + ")");
  }
  const std::string& source = command_line.positional[0];
  const bool is_sweep = std::filesystem::is_regular_file(
      std::filesystem::path(source) / "sweep.json");
  if (!is_sweep && command_line.set_flags.count("jobs")) {
    return UsageError(
        "--jobs: refine solves one problem for RESULT_DIR; --jobs applies "
        "to refine SWEEP_DIR only (use --num_threads)");
  }
  // A shooting result continues on its own sequence; with --sequence it
  // starts a new solve of that sequence below, as a collocation result does.
  if (IsShootingResult(source) && SequenceFlag().empty()) {
    return ContinueRefinement(command_line, source);
  }
  ShootingOptions options;
  std::vector<int> finer_intervals;
  std::string error;
  if (!ShootingFlags(&options, &error) ||
      !FinerIntervalsFlag(&finer_intervals, &error)) {
    return UsageError(error);
  }
  options.verbosity = LibraryVerbosity();
  SetProvenanceThreads(options.num_threads);
  if (is_sweep) {
    if (!SequenceFlag().empty() || command_line.set_flags.count("output_dir")) {
      return UsageError(
          "refine SWEEP_DIR prescribes the sweep's walking and running "
          "sequences and the swap walk's, and writes into SWEEP_DIR: "
          "--sequence and --output_dir do not apply");
    }
    int jobs = 1;
    if (!JobsFlag(&jobs, &error)) return UsageError(error);
    return RefineSweep(source, options, jobs, finer_intervals);
  }
  // RESULT_DIR/shooting by default, for a shooting start too.
  const std::filesystem::path source_dir = ResultDirectory(source);
  const std::string output_dir =
      command_line.set_flags.count("output_dir")
          ? OutputDirectory(command_line.set_flags, "")
          : (source_dir / "shooting").string();
  Refinement refinement;
  if (!RefineCollocationResult(
          source,
          WithCheckpoints(options, &refinement, output_dir),
          SequenceFlag(),
          &refinement,
          &error)) {
    return StudyError("refine: " + error);
  }
  if (!KeepGridSolved(refinement, options, output_dir, &error) ||
      !RefineGridByGrid(
          finer_intervals, options, output_dir, &refinement, &error)) {
    return StudyError("refine: " + error);
  }
  return ReportRefinement(refinement, options, output_dir);
}

// Re-simulates a saved shooting result: the summary line and a row per
// phase. Exit 0 when the sequence is reproduced (up to grazes), 1 when not.
int Resimulate(const ParsedCommandLine& command_line) {
  if (command_line.positional.size() != 1) {
    return UsageError("resimulate takes exactly one RESULT_DIR (got " +
                      std::to_string(command_line.positional.size()) + ")");
  }
  ProblemSpec spec;
  ShootingSolution solution;
  Resimulation resimulation;
  std::string error;
  if (!ReadShootingResult(
          command_line.positional[0], &spec, &solution, &error) ||
      !ResimulateShootingSolution(
          spec, solution, ResimulationOptions(), &resimulation, &error)) {
    return UsageError("resimulate: " + error);
  }
  ModelDescription model;
  FindModelDescription(spec.model, &model);
  const int num_contacts = static_cast<int>(model.contacts.size());
  const auto foot = [&spec](int contact) -> std::string {
    return contact < 0 ? "-" : ContactName(spec, contact);
  };
  char line[256];
  std::cout << "| phase | contacts | duration | deviation | lowest gap (foot, "
               "t) | lowest normal force (foot, t) | events (t) | verdict |\n"
               "|---|---|---|---|---|---|---|---|\n";
  for (size_t p = 0; p < resimulation.phases.size(); ++p) {
    const ResimulatedPhase& phase = resimulation.phases[p];
    std::string contacts;
    for (int c = 0; c < num_contacts; ++c) {
      if (phase.closed >> c & 1u) contacts += foot(c);
    }
    std::string events;
    for (const HybridEvent& event : phase.events) {
      std::snprintf(line,
                    sizeof(line),
                    "%s%s %s %.4g",
                    events.empty() ? "" : ", ",
                    event.kind == HybridEvent::Kind::kTouchdown ? "touchdown"
                                                                : "lift-off",
                    foot(event.contact).c_str(),
                    event.t);
      events += line;
    }
    if (phase.events_at_end > 0) {
      events += (events.empty() ? "" : ", ") +
                std::to_string(phase.events_at_end) +
                " at the end without crossing";
    }
    std::snprintf(line,
                  sizeof(line),
                  "| %zu | %s | %.4g | %.2g | %.2g (%s, %.4g) | %.3g (%s, "
                  "%.4g) | ",
                  p,
                  contacts.empty() ? "flight" : contacts.c_str(),
                  phase.duration,
                  phase.deviation,
                  phase.lowest_gap,
                  foot(phase.lowest_gap_contact).c_str(),
                  phase.lowest_gap_time,
                  phase.lowest_normal_force,
                  foot(phase.lowest_normal_force_contact).c_str(),
                  phase.lowest_normal_force_time);
    const char* verdict = phase.unexpected_events == 0 &&
                                  phase.matched_events == phase.expected_events
                              ? "reproduced"
                          : phase.grazed ? "grazed"
                                         : "NOT reproduced";
    std::cout << line << (events.empty() ? "none" : events) << " | " << verdict
              << " |\n";
  }
  std::cout << "re-simulated: " << resimulation.summary << "\n";
  return Finished(resimulation.reproduced_up_to_grazes ? kUsable : kNotUsable);
}

// Runs the command named on the command line.
int Dispatch(const ParsedCommandLine& command_line) {
  const std::string& command = command_line.command;
  if (command == "solve") return Solve(command_line);
  if (command == "check") return Check(command_line);
  if (command == "compare") return Compare(command_line);
  if (command == "sweep") return Sweep(command_line);
  if (command == "atlas") return Atlas(command_line);
  if (command == "plot") return Plot(command_line);
  if (command == "report") return Report(command_line);
  if (command == "refine") return Refine(command_line);
  if (command == "resimulate") return Resimulate(command_line);
  return UsageError("unknown command '" + command +
                    "' (expected solve, check, compare, sweep, atlas, plot, "
                    "report, refine or resimulate; see --help)");
}

// `ceres_gait help [COMMAND]`, `--help`, `COMMAND --help`.
int Help(const ParsedCommandLine& command_line) {
  const bool help_command = command_line.command == "help";
  const std::string topic =
      help_command
          ? (command_line.positional.empty() ? "" : command_line.positional[0])
          : command_line.command;
  if (topic.empty()) {
    std::cout << GeneralHelp();
    return kUsable;
  }
  const Command* command = FindCommand(topic);
  if (command == nullptr) {
    return UsageError("help: unknown command '" + topic +
                      "' (see ceres_gait help)");
  }
  std::cout << CommandHelp(*command);
  return kUsable;
}

int Main(int argc, char** argv) {
  SetProvenanceCommandLine(argc, argv);
  ParsedCommandLine command_line;
  std::string error;
  if (!ParseCommandLine(argc, argv, &command_line, &error)) {
    return UsageError(error);
  }
  if (command_line.version) {
    std::cout << VersionReport();
    return kUsable;
  }
  if (command_line.help || command_line.command == "help") {
    return Help(command_line);
  }
  if (command_line.command.empty()) {
    std::cerr << GeneralHelp();
    return kUsageError;
  }
  if (command_line.set_flags.count("output_dir") &&
      !CheckOutputDirectory(OutputDirectory(command_line.set_flags, ""),
                            "--output_dir",
                            &error)) {
    return UsageError(error);
  }
  SetUpLogging(/*show_warnings=*/Verbosity() >= 3);
  InstallStopHandlers();
  int status = kRuntimeFailure;
  try {
    status = Dispatch(command_line);
  } catch (const Interrupted& interrupted) {
    std::cerr << "ceres_gait: " << interrupted.what() << "\n";
  }
  if (NumHiddenWarnings() > 0) {
    std::cout << NumHiddenWarnings()
              << " warnings of Ceres not shown (--verbose=3 shows them)\n";
  }
  return status;
}

}  // namespace
}  // namespace cli
}  // namespace ceres_gait

int main(int argc, char** argv) {
  // Progress goes to stderr while tables and verdicts go to stdout; line
  // buffering keeps their lines whole when both go to one pipe or log file
  // (`> log 2>&1`), where stdout would otherwise be flushed in 4 KiB blocks
  // that cut lines.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  return ceres_gait::cli::RunWithLastResort([argc, argv] {
    google::InitGoogleLogging(argv[0]);
    FLAGS_logtostderr = true;
    return ceres_gait::cli::Main(argc, argv);
  });
}
