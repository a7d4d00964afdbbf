// The command-line flags of the ceres_gait tool and their mapping onto the
// problem file: every flag overrides the setting of the same name.
//
// gflags holds the values; ParseCommandLine checks each argument against the
// flags of the commands (commands.h: anything else, including gflags's own
// flags, is an unknown flag, and a flag of another command is refused) and
// reports bad values as one-line errors instead of exiting, so that the tool
// controls its exit codes.
#ifndef CERES_GAIT_APPS_CERES_GAIT_FLAGS_H_
#define CERES_GAIT_APPS_CERES_GAIT_FLAGS_H_

#include <set>
#include <string>
#include <vector>

#include "ceres_gait/shooting/multiple_shooting.h"
#include "ceres_gait/transcription/scheme.h"
#include "nlohmann/json.hpp"

namespace ceres_gait {
namespace cli {

struct ParsedCommandLine {
  std::string command;                  // solve, check, ..., help
  std::vector<std::string> positional;  // e.g. the PROBLEM
  std::set<std::string> set_flags;      // names of the flags given
  bool help = false;                    // --help or -h
  bool version = false;                 // --version
};

// Parses argv (argv[0] is the program). False with a one-line *error for an
// unknown flag, a flag that does not belong to the command (commands.h), a
// malformed value or a flag without a value.
bool ParseCommandLine(int argc,
                      char** argv,
                      ParsedCommandLine* parsed,
                      std::string* error);

// Applies the problem-setting flags that were given (scheme, h, duration,
// knots, homotopy options) onto a problem file's JSON document. False with a
// one-line *error naming the flag when a value is out of range.
bool ApplyProblemFlags(const std::set<std::string>& set_flags,
                       nlohmann::json* problem,
                       std::string* error);

// The value of --output_dir, or out/<problem name> when not given.
std::string OutputDirectory(const std::set<std::string>& set_flags,
                            const std::string& problem_name);
// --verbose=N (0 when not given; --verbose alone is 1).
int Verbosity();
// --quiet: no progress on stderr.
bool Quiet();
// --jobs, checked. False with *error.
bool JobsFlag(int* jobs, std::string* error);
// --initial_guess (empty when not given).
std::string InitialGuessPath();
// --apex_heights of `sweep` as a list. False with *error.
bool SweepApexHeights(std::vector<double>* heights, std::string* error);
// --speeds of `sweep` (half-stride problems) as a list. False with *error.
bool SweepSpeeds(std::vector<double>* speeds, std::string* error);
// --directions of `sweep`. False with *error.
bool DirectionsFlag(bool* upward, bool* downward, std::string* error);
// --shard=I/N of `sweep` (1-based), parsed; RunSpeedSweep checks the range.
// False with *error.
bool ShardFlag(int* index, int* count, std::string* error);
// --merge of `sweep` and `atlas`.
bool Merge();
// --parameter of `atlas`.
std::string ParameterFlag();
// --values of `atlas`: a comma-separated list or FROM:TO:STEP; false with
// *error naming the item that is not a number.
bool ValuesFlag(std::vector<double>* values, std::string* error);
// --penalty_first_starts of a speed sweep.
bool PenaltyFirstStartsFlag();
// --seed_sweep of a speed sweep ("": none).
std::string SeedSweepFlag();
// The value of --restarts (meaningful when it was given).
int RestartsFlag();
// The shooting reference's flags into *options, checked: --intervals,
// --substeps, --iterations_per_solve, --newton_iterations, --num_threads,
// --min_phase_duration, --interior_clearance, --end_contact_constraints,
// --work_cost_per_stage, --time_gauge and --node_spacing. False with
// *error.
bool ShootingFlags(ShootingOptions* options, std::string* error);
// --finer_intervals (refine RESULT_DIR), parsed: each a multiple of the one
// before (the first of --intervals); empty when not given. False with *error.
bool FinerIntervalsFlag(std::vector<int>* intervals, std::string* error);
// The same, the first a multiple of `previous_grid` instead.
bool FinerIntervalsFlag(int previous_grid,
                        std::vector<int>* intervals,
                        std::string* error);
// --sequence (refine), empty when not given.
std::string SequenceFlag();
// --reference of an apex sweep: true for "shooting", false for "none".
bool ShootingReferenceFlag(bool* shooting_reference, std::string* error);
// --time_steps of `compare`, as a list. False with *error.
bool ComparisonTimeSteps(std::vector<double>* steps, std::string* error);
// --schemes of `compare` and `sweep`, parsed. False with *error.
bool SchemesFlag(std::vector<Scheme>* schemes, std::string* error);

}  // namespace cli
}  // namespace ceres_gait

#endif  // CERES_GAIT_APPS_CERES_GAIT_FLAGS_H_
