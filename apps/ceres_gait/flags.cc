#include "apps/ceres_gait/flags.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "apps/ceres_gait/commands.h"
#include "apps/ceres_gait/interrupt.h"
#include "ceres_gait/io/input_limits.h"
#include "ceres_gait/numerics/number_text.h"
#include "ceres_gait/studies/speed_sweep.h"
#include "ceres_gait/transcription/builtin_problems.h"
#include "ceres_gait/transcription/loss_functions.h"
#include "ceres_gait/transcription/scheme.h"
#include "gflags/gflags.h"

DEFINE_string(scheme,
              "",
              "Discretisation: backward_euler or partial_trapezoid "
              "(default: the problem's).");
DEFINE_double(h, 0.0, "Time step [sqrt(l0/g)] (default: the problem's).");
DEFINE_double(duration, 0.0, "Duration [sqrt(l0/g)] (default: the problem's).");
DEFINE_int32(knots, 0, "Number of knots N (default: the problem's).");
DEFINE_double(apex_height,
              0.0,
              "Fixed initial (apex) height y(t0) [l0] (default: the "
              "problem's).");
DEFINE_int32(seed,
             0,
             "> 0: perturb the initial guess reproducibly with this seed.");
DEFINE_string(initial_guess,
              "",
              "Warm start from RESULT_DIR/result.json (resampled to the "
              "problem's knots).");
DEFINE_string(apex_heights,
              "1.1:1.5:0.05",
              "sweep: apex heights FROM:TO:STEP.");
DEFINE_string(speeds,
              "0.1:1.3:0.05",
              "sweep of a half- or full-stride gait: speeds FROM:TO:STEP.");
DEFINE_string(
    directions,
    "up,down",
    "sweep of a half- or full-stride gait: the continuation chains, up, "
    "down or up,down.");
DEFINE_string(shard,
              "1/1",
              "sweep: solve part I of N of the speed grid (contiguous "
              "blocks); join the parts with --merge.");
DEFINE_bool(penalty_first_starts,
            ceres_gait::SpeedSweepOptions().penalty_first_stage_starts,
            "speed sweep: also solve every generic start with an "
            "augmented-Lagrangian stage 0 (the generic_al_first candidates; "
            "off by default).");
DEFINE_string(seed_sweep,
              "",
              "speed sweep: a finished sweep's directory whose winner at "
              "each speed and scheme seeds the starts seed and seed_relaxed, "
              "resampled to --knots (SpeedSweepOptions::seed_sweep; a fine "
              "grid continues a coarse sweep's gaits); default: none.");
DEFINE_bool(merge,
            false,
            "sweep --merge PART...: join sweep files (or directories holding "
            "them) into OUTPUT_DIR/sweep.json; atlas --merge PART...: atlas "
            "files into OUTPUT_DIR/atlas.json.");
DEFINE_string(parameter,
              "k_l",
              "atlas: the model parameter of the second axis (a field of the "
              "problem's model, e.g. k_l or k_alpha).");
DEFINE_string(values,
              "5,10,15,20,30,40",
              "atlas: comma-separated values of --parameter (or FROM:TO:STEP), "
              "one speed sweep each.");
DEFINE_string(output_dir,
              "",
              "Directory for result.json and trajectory.csv "
              "(default: out/<problem>).");
DEFINE_int32(verbose,
             0,
             "Besides the progress: 1 the detailed stage log and the "
             "shooting solve's own log on stderr, 2 also Ceres's iteration "
             "log (on stdout), 3 also Ceres's warnings (counted otherwise); "
             "--verbose alone is 1.");
DEFINE_bool(quiet,
            false,
            "No progress on stderr (errors and the final report still "
            "print).");
DEFINE_string(method,
              "",
              "HomotopyOptions::method: interior_point (the default of every "
              "problem) or augmented_lagrangian (default: the problem's).");
DEFINE_double(initial_relaxation,
              0.0,
              "HomotopyOptions::initial_relaxation (default: the problem's).");
DEFINE_double(final_relaxation,
              0.0,
              "HomotopyOptions::final_relaxation (default: the problem's).");
DEFINE_int32(max_iterations_per_stage,
             0,
             "HomotopyOptions::max_iterations_per_stage (default: the "
             "problem's).");
DEFINE_double(stage_iterations_per_knot,
              0.0,
              "HomotopyOptions::stage_iterations_per_knot (default: the "
              "problem's).");
DEFINE_int32(num_threads,
             0,
             "HomotopyOptions::num_threads (default: the problem's); "
             "refine: ShootingOptions::num_threads (default: 2).");
DEFINE_double(
    speed,
    0.0,
    "Average forward speed v of a half- or full-stride gait [sqrt(l0 g)] "
    "(default: the problem's).");
DEFINE_int32(restarts,
             0,
             "Generic starts to try; the usable result of lowest objective "
             "is kept (default: the problem's).");
DEFINE_int32(jobs,
             1,
             "Starts solved in parallel (each with num_threads "
             "threads); refine SWEEP_DIR: refinements solved in parallel.");
DEFINE_bool(limits,
            true,
            "Keep the problem's coordinate limits (--nolimits drops them).");
DEFINE_string(guess,
              "",
              "Generic initial guess: hold, standing, legs_crossing or "
              "linear_swing (default: the problem's).");
DEFINE_int32(intervals, 8, "refine: shooting intervals per contact phase.");
DEFINE_string(finer_intervals,
              "",
              "refine RESULT_DIR, refine SWEEP_DIR and sweep "
              "--reference=shooting: after the solve on --intervals, solve "
              "again on each of these grids, M1,M2,... (each a multiple of "
              "the previous), started exactly on the previous solution; "
              "refine writes the result after every grid and prints the "
              "objective per grid and its change, and writes every outer "
              "iteration to OUTPUT_DIR/checkpoint while a grid is solved "
              "(continue a stopped one with refine OUTPUT_DIR/checkpoint "
              "--intervals=M).");
DEFINE_int32(substeps,
             8,
             "refine: RK4 steps per shooting interval (use 2 or more: with "
             "one the optimum exploits the single step's error, which does "
             "not fall with the interval; docs/experiments/shooting_grids.md, "
             "RK4 steps per interval).");
DEFINE_int32(iterations_per_solve,
             ceres_gait::ShootingOptions().max_iterations_per_solve,
             "refine: iterations of the shooting reference's interior "
             "point per grid, or Ceres iterations per inner solve of the "
             "augmented Lagrangian (fewer: more frequent multiplier "
             "updates).");
DEFINE_double(finer_grid_smoothing,
              ceres_gait::ShootingOptions().finer_grid_smoothing,
              "refine: the softplus width of the positive power a solve on a "
              "finer grid starts from (ShootingOptions::finer_grid_smoothing, "
              "clamped to [1e-6, 1e-2]); the final 1e-6 continues the coarse "
              "optimum at its own smoothing.");
DEFINE_string(shooting_method,
              ceres_gait::ShootingOptions().method,
              "refine: the optimiser of the shooting reference "
              "(ShootingOptions::method): augmented_lagrangian (the outer "
              "loop of multipliers and penalties over Gauss-Newton solves) "
              "or interior_point (the work exact on slack rows, every "
              "condition a hard row, one interior-point solve).");
DEFINE_int32(newton_iterations,
             ceres_gait::ShootingOptions().newton_iterations,
             "refine: Newton steps with the whole Hessian of the augmented "
             "Lagrangian after each inner solve (0: Gauss-Newton only).");
DEFINE_bool(work_cost_per_stage,
            ceres_gait::ShootingOptions().work_cost_per_stage,
            "refine: the work cost as one residual per RK4 stage and input "
            "(the same objective as one per interval, "
            "--nowork_cost_per_stage, with a better Gauss-Newton model "
            "across the kink of the positive power).");
DEFINE_string(time_gauge,
              ceres_gait::ToString(ceres_gait::ShootingOptions().time_gauge),
              "refine: where a cyclic sequence starts: crossing (where the "
              "legs cross, as in collocation), middle (the middle of the "
              "phase it starts in) or auto (middle when that phase is a "
              "flight, crossing otherwise).");
DEFINE_string(node_spacing,
              ceres_gait::ToString(ceres_gait::ShootingOptions().node_spacing),
              "refine: where the shooting nodes lie in each phase: uniform, "
              "or cosine (Chebyshev points, clustered at the phase's ends; "
              "on the biped's walk it measured no gain).");
DEFINE_bool(interior_clearance,
            ceres_gait::ShootingOptions().interior_clearance,
            "refine: open feet above the ground at every RK4 step, not only "
            "at the shooting nodes.");
DEFINE_double(min_phase_duration,
              ceres_gait::ShootingOptions().min_phase_duration,
              "refine: lower bound of every phase's duration [sqrt(l0/g)]. A "
              "phase that the solve pushes down to it is reported (a walk "
              "whose double support ends there is a swap walk); raise it to "
              "hold each phase of the prescribed sequence at least this "
              "long.");
DEFINE_bool(end_contact_constraints,
            ceres_gait::ShootingOptions().end_contact_constraints,
            "refine: the contact inequalities of the nodes also at each "
            "phase's end state, before its impact or lift-off (without "
            "them, --noend_contact_constraints, a leaving stance foot may "
            "leave its friction cone there).");
DEFINE_string(sequence,
              "",
              "refine: a prescribed contact sequence instead of the result's, "
              "PHASE[:DURATION],... with PHASE flight, L, R, LR (biped) or "
              "stance (hopper); phases without a duration share the rest of "
              "the stride time. @RESULT_DIR takes another result's sequence, "
              "scaled to this stride time. Given with a shooting result, it "
              "starts a new solve of the sequence from that result's "
              "trajectory.");
DEFINE_string(reference,
              "none",
              "sweep: 'shooting' refines every apex height (Fig. 5), or "
              "every speed with the walking, the running and the swap-walking "
              "(L, R) sequence (Fig. 8), with the multiple-shooting reference "
              "(--intervals, "
              "--substeps apply); 'none' does not.");
DEFINE_string(
    loss,
    "",
    "Loss per residual group, GROUP:NAME:SCALE[,GROUP:NAME:SCALE...]; "
    "groups dynamics, contact, friction, boundary, limits, cost, "
    "tracking; names trivial, huber, soft_l1, cauchy, arctan, tukey "
    "(default: the problem's losses, else trivial).");
DEFINE_string(time_steps,
              "0.5,0.2,0.1,0.05,0.02",
              "compare: comma-separated time steps.");
DEFINE_string(schemes,
              "backward_euler,partial_trapezoid",
              "compare: comma-separated schemes.");

namespace ceres_gait {
namespace cli {
namespace {

bool IsBoolFlag(const std::string& name) {
  gflags::CommandLineFlagInfo info;
  return gflags::GetCommandLineFlagInfo(name.c_str(), &info) &&
         info.type == "bool";
}

// --verbose alone means --verbose=1.
const char* ImpliedValue(const std::string& name) {
  return name == "verbose" ? "1" : nullptr;
}

// Splits --name[=value] (or --noname for a bool) into the flag's name and
// value. False with *error for a flag of no command or a missing value.
bool SplitFlag(const std::string& arg,
               std::string* name,
               std::string* value,
               std::string* error) {
  const std::string body = arg.substr(2);
  const size_t equals = body.find('=');
  *name = body.substr(0, equals);
  if (equals != std::string::npos) {
    *value = body.substr(equals + 1);
  } else if (IsBoolFlag(*name) && AllFlagNames().count(*name)) {
    *value = "true";
  } else if (name->rfind("no", 0) == 0 && IsBoolFlag(name->substr(2)) &&
             AllFlagNames().count(name->substr(2))) {
    *name = name->substr(2);
    *value = "false";
  } else if (ImpliedValue(*name) != nullptr) {
    *value = ImpliedValue(*name);
  } else if (AllFlagNames().count(*name)) {
    *error = "--" + *name + " needs a value (--" + *name + "=...)";
    return false;
  }
  if (AllFlagNames().count(*name) == 0) {
    *error = "unknown flag --" + *name + " (see ceres_gait help)";
    return false;
  }
  return true;
}

}  // namespace

bool ParseCommandLine(int argc,
                      char** argv,
                      ParsedCommandLine* parsed,
                      std::string* error) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      parsed->help = true;
    } else if (arg == "--version") {
      parsed->version = true;
    } else if (arg.rfind("--", 0) != 0) {
      if (parsed->command.empty()) {
        parsed->command = arg;
      } else {
        parsed->positional.push_back(arg);
      }
    } else {
      std::string name, value;
      if (!SplitFlag(arg, &name, &value, error)) return false;
      if (gflags::SetCommandLineOption(name.c_str(), value.c_str()).empty()) {
        *error = "--" + name + "=" + value + ": not a valid value";
        return false;
      }
      parsed->set_flags.insert(name);
    }
  }
  const Command* command = FindCommand(parsed->command);
  if (command != nullptr && !parsed->help) {
    *error = ForeignFlagError(*command, parsed->set_flags);
    if (!error->empty()) return false;
  }
  return true;
}

bool ApplyProblemFlags(const std::set<std::string>& set_flags,
                       nlohmann::json* problem,
                       std::string* error) {
  const auto given = [&set_flags](const char* name) {
    return set_flags.count(name) > 0;
  };
  if (given("scheme")) {
    Scheme scheme;
    if (!SchemeFromString(FLAGS_scheme, &scheme)) {
      *error = "--scheme=" + FLAGS_scheme +
               ": expected backward_euler or partial_trapezoid";
      return false;
    }
    (*problem)["scheme"] = FLAGS_scheme;
  }
  if (given("h") && !(FLAGS_h > 0.0 && std::isfinite(FLAGS_h))) {
    *error = "--h=" + ShowNumber(FLAGS_h) + ": the time step must be > 0";
    return false;
  }
  if (given("duration") &&
      !(FLAGS_duration > 0.0 && std::isfinite(FLAGS_duration))) {
    *error = "--duration=" + ShowNumber(FLAGS_duration) + ": must be > 0";
    return false;
  }
  if (given("knots") && FLAGS_knots < 2) {
    *error = "--knots=" + std::to_string(FLAGS_knots) + ": must be >= 2";
    return false;
  }
  // Time grid: the flags given win; of the problem's settings, the duration
  // is kept before h, and knots follow from the other two. A free step given
  // as (knots, h) with only --knots changed keeps its duration too: h and its
  // bounds scale with (N0 - 1) / (N - 1).
  if (given("h") || given("duration") || given("knots")) {
    nlohmann::json time = problem->contains("time") ? (*problem)["time"]
                                                    : nlohmann::json::object();
    const bool free_step = time.value("free", false);
    if (given("knots") && !given("h") && !given("duration") && free_step &&
        time.contains("knots") && time["knots"].is_number_integer() &&
        time["knots"].get<int>() >= 2) {
      const double scale =
          (time["knots"].get<int>() - 1.0) / (FLAGS_knots - 1.0);
      for (const char* key : {"h", "h_min", "h_max"}) {
        if (time.contains(key) && time[key].is_number()) {
          time[key] = time[key].get<double>() * scale;
        }
      }
    }
    const int num_given = given("h") + given("duration") + given("knots");
    if (num_given < 3) {
      if (!given("knots")) time.erase("knots");
      if (given("knots") && !given("h") &&
          (given("duration") || time.contains("duration"))) {
        time.erase("h");
      }
      if (given("knots") && given("h")) time.erase("duration");
    }
    if (given("h")) time["h"] = FLAGS_h;
    if (given("duration")) time["duration"] = FLAGS_duration;
    if (given("knots")) time["knots"] = FLAGS_knots;
    (*problem)["time"] = time;
  }
  if (given("apex_height")) {
    if (!(FLAGS_apex_height > 0.0 && std::isfinite(FLAGS_apex_height))) {
      *error =
          "--apex_height=" + ShowNumber(FLAGS_apex_height) + ": must be > 0";
      return false;
    }
    (*problem)["initial_state"]["q"]["y"] = FLAGS_apex_height;
  }
  if (given("seed")) {
    if (FLAGS_seed < 0) {
      *error = "--seed=" + std::to_string(FLAGS_seed) + ": must be >= 0";
      return false;
    }
    (*problem)["seed"] = FLAGS_seed;
  }
  if (given("speed")) {
    if (!(FLAGS_speed > 0.0 && std::isfinite(FLAGS_speed))) {
      *error = "--speed=" + ShowNumber(FLAGS_speed) + ": must be > 0";
      return false;
    }
    const char* stride = problem->contains("half_stride")   ? "half_stride"
                         : problem->contains("full_stride") ? "full_stride"
                                                            : nullptr;
    if (stride == nullptr) {
      *error = "--speed: the problem is not a half- or full-stride gait";
      return false;
    }
    (*problem)[stride]["speed"] = FLAGS_speed;
  }
  if (given("restarts")) {
    if (FLAGS_restarts < 1) {
      *error =
          "--restarts=" + std::to_string(FLAGS_restarts) + ": must be >= 1";
      return false;
    }
    (*problem)["restarts"] = FLAGS_restarts;
  }
  if (given("limits") && !FLAGS_limits) problem->erase("coordinate_limits");
  if (given("loss")) {
    std::stringstream list(FLAGS_loss);
    std::string item;
    nlohmann::json& losses = (*problem)["losses"];
    if (!losses.is_object()) losses = nlohmann::json::object();
    bool any = false;
    while (std::getline(list, item, ',')) {
      ResidualGroup group;
      LossSpec loss;
      std::string why;
      if (!ParseGroupLoss(item, &group, &loss, &why)) {
        *error = "--loss=" + FLAGS_loss + ": " + why;
        return false;
      }
      losses[ToString(group)] = {{"name", loss.name}, {"scale", loss.scale}};
      any = true;
    }
    if (!any) {
      *error = "--loss=: expected GROUP:NAME:SCALE";
      return false;
    }
  }
  if (given("guess")) (*problem)["initial_guess"]["kind"] = FLAGS_guess;
  nlohmann::json& homotopy = (*problem)["homotopy"];
  if (!homotopy.is_object()) homotopy = nlohmann::json::object();
  if (given("method")) homotopy["method"] = FLAGS_method;
  if (given("initial_relaxation")) {
    homotopy["initial_relaxation"] = FLAGS_initial_relaxation;
  }
  if (given("final_relaxation")) {
    homotopy["final_relaxation"] = FLAGS_final_relaxation;
  }
  if (given("max_iterations_per_stage")) {
    homotopy["max_iterations_per_stage"] = FLAGS_max_iterations_per_stage;
  }
  if (given("stage_iterations_per_knot")) {
    homotopy["stage_iterations_per_knot"] = FLAGS_stage_iterations_per_knot;
  }
  if (given("num_threads")) homotopy["num_threads"] = FLAGS_num_threads;
  return true;
}

std::string OutputDirectory(const std::set<std::string>& set_flags,
                            const std::string& problem_name) {
  if (set_flags.count("output_dir") && !FLAGS_output_dir.empty()) {
    return FLAGS_output_dir;
  }
  return "out/" + problem_name;
}

int Verbosity() { return FLAGS_verbose; }

bool Quiet() { return FLAGS_quiet; }

bool JobsFlag(int* jobs, std::string* error) {
  if (FLAGS_jobs < 1 || FLAGS_jobs > 64) {
    *error = "--jobs=" + std::to_string(FLAGS_jobs) + ": must be in [1, 64]";
    return false;
  }
  *jobs = FLAGS_jobs;
  return true;
}

std::string InitialGuessPath() { return FLAGS_initial_guess; }

namespace {

// FROM:TO:STEP with 0 < FROM <= TO and STEP > 0, as a list (at most 1000).
bool ParseRange(const std::string& flag,
                const std::string& text,
                std::vector<double>* values,
                std::string* error) {
  std::vector<std::string> fields;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ':');) {
    fields.push_back(item);
  }
  double bounds[3];
  bool ok = fields.size() == 3;
  for (int i = 0; ok && i < 3; ++i) {
    char* end = nullptr;
    bounds[i] = std::strtod(fields[i].c_str(), &end);
    ok = !fields[i].empty() && *end == '\0' && std::isfinite(bounds[i]);
  }
  if (!ok || !(bounds[0] > 0.0) || !(bounds[2] > 0.0) ||
      bounds[1] < bounds[0]) {
    *error = "--" + flag + "=" + text +
             ": expected FROM:TO:STEP with 0 < FROM <= TO and STEP > 0";
    return false;
  }
  const double count = std::floor((bounds[1] - bounds[0]) / bounds[2] + 1e-9);
  if (count > 1000) {
    *error = "--" + flag + "=" + text + ": more than 1000 points";
    return false;
  }
  values->clear();
  for (int i = 0; i <= static_cast<int>(count); ++i) {
    // Rounded to 1e-9 so that 0.1 + 3 * 0.05 names the directory v0.25.
    values->push_back(std::round((bounds[0] + i * bounds[2]) * 1e9) / 1e9);
  }
  return true;
}

}  // namespace

bool SweepApexHeights(std::vector<double>* heights, std::string* error) {
  return ParseRange("apex_heights", FLAGS_apex_heights, heights, error);
}

bool SweepSpeeds(std::vector<double>* speeds, std::string* error) {
  return ParseRange("speeds", FLAGS_speeds, speeds, error);
}

bool DirectionsFlag(bool* upward, bool* downward, std::string* error) {
  *upward = *downward = false;
  for (const std::string& item : SplitCommas(FLAGS_directions)) {
    if (item == "up") {
      *upward = true;
    } else if (item == "down") {
      *downward = true;
    } else {
      *error = "--directions=" + FLAGS_directions + ": '" + item +
               "' is not up or down";
      return false;
    }
  }
  if (!*upward && !*downward) {
    *error = "--directions: give up, down or up,down";
    return false;
  }
  return true;
}

bool ShardFlag(int* index, int* count, std::string* error) {
  const size_t slash = FLAGS_shard.find('/');
  char* end_index = nullptr;
  char* end_count = nullptr;
  bool ok =
      slash != std::string::npos && slash > 0 && slash + 1 < FLAGS_shard.size();
  if (ok) {
    const std::string first = FLAGS_shard.substr(0, slash);
    const std::string second = FLAGS_shard.substr(slash + 1);
    *index = static_cast<int>(std::strtol(first.c_str(), &end_index, 10));
    *count = static_cast<int>(std::strtol(second.c_str(), &end_count, 10));
    // The range 1 <= I <= N is RunSpeedSweep's to check.
    ok = *end_index == '\0' && *end_count == '\0';
  }
  if (!ok) {
    *error = "--shard=" + FLAGS_shard + ": expected I/N with 1 <= I <= N";
    return false;
  }
  return true;
}

bool Merge() { return FLAGS_merge; }
std::string ParameterFlag() { return FLAGS_parameter; }

bool ValuesFlag(std::vector<double>* values, std::string* error) {
  if (FLAGS_values.find(':') != std::string::npos) {
    return ParseRange("values", FLAGS_values, values, error);
  }
  values->clear();
  for (const std::string& item : SplitCommas(FLAGS_values)) {
    char* end = nullptr;
    const double value = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(value)) {
      *error = "--values=" + FLAGS_values + ": '" + item + "' is not a number";
      return false;
    }
    values->push_back(value);
  }
  if (values->empty()) {
    *error = "--values: give at least one value";
    return false;
  }
  return true;
}
bool PenaltyFirstStartsFlag() { return FLAGS_penalty_first_starts; }
std::string SeedSweepFlag() { return FLAGS_seed_sweep; }

int RestartsFlag() { return FLAGS_restarts; }

std::string SequenceFlag() { return FLAGS_sequence; }

bool ShootingFlags(ShootingOptions* options, std::string* error) {
  if (FLAGS_intervals < 1) {
    *error =
        "--intervals=" + std::to_string(FLAGS_intervals) + ": must be >= 1";
    return false;
  }
  if (FLAGS_substeps < 1) {
    *error = "--substeps=" + std::to_string(FLAGS_substeps) + ": must be >= 1";
    return false;
  }
  if (!CheckShootingGrid(FLAGS_intervals, FLAGS_substeps, error)) return false;
  if (FLAGS_iterations_per_solve < 1) {
    *error =
        "--iterations_per_solve=" + std::to_string(FLAGS_iterations_per_solve) +
        ": must be >= 1";
    return false;
  }
  if (!(FLAGS_finer_grid_smoothing > 0.0) ||
      !std::isfinite(FLAGS_finer_grid_smoothing)) {
    *error =
        "--finer_grid_smoothing=" + ShowNumber(FLAGS_finer_grid_smoothing) +
        ": must be a finite width > 0";
    return false;
  }
  if (FLAGS_newton_iterations < 0) {
    *error = "--newton_iterations=" + std::to_string(FLAGS_newton_iterations) +
             ": must be >= 0";
    return false;
  }
  if (FLAGS_num_threads < 0) {
    *error =
        "--num_threads=" + std::to_string(FLAGS_num_threads) + ": must be >= 1";
    return false;
  }
  if (!(FLAGS_min_phase_duration > 0.0) ||
      !std::isfinite(FLAGS_min_phase_duration)) {
    *error = "--min_phase_duration=" + ShowNumber(FLAGS_min_phase_duration) +
             ": must be a finite duration > 0";
    return false;
  }
  if (FLAGS_shooting_method != "augmented_lagrangian" &&
      FLAGS_shooting_method != "interior_point") {
    *error = "--shooting_method=" + FLAGS_shooting_method +
             ": must be augmented_lagrangian or interior_point";
    return false;
  }
  options->method = FLAGS_shooting_method;
  // Ctrl-C or SIGTERM stops the interior point at its next iteration.
  options->stop_requested = StopFlag();
  if (FLAGS_num_threads > 0) options->num_threads = FLAGS_num_threads;
  options->min_phase_duration = FLAGS_min_phase_duration;
  options->newton_iterations = FLAGS_newton_iterations;
  options->interior_clearance = FLAGS_interior_clearance;
  options->end_contact_constraints = FLAGS_end_contact_constraints;
  options->work_cost_per_stage = FLAGS_work_cost_per_stage;
  if (!ParseTimeGauge(FLAGS_time_gauge, &options->time_gauge)) {
    *error = "--time_gauge=" + FLAGS_time_gauge +
             ": must be auto, crossing or middle";
    return false;
  }
  if (!ParseNodeSpacing(FLAGS_node_spacing, &options->node_spacing)) {
    *error =
        "--node_spacing=" + FLAGS_node_spacing + ": must be uniform or cosine";
    return false;
  }
  options->intervals_per_phase = FLAGS_intervals;
  options->substeps = FLAGS_substeps;
  options->max_iterations_per_solve = FLAGS_iterations_per_solve;
  options->finer_grid_smoothing = FLAGS_finer_grid_smoothing;
  return true;
}

bool FinerIntervalsFlag(std::vector<int>* intervals, std::string* error) {
  return FinerIntervalsFlag(FLAGS_intervals, intervals, error);
}

bool FinerIntervalsFlag(int previous_grid,
                        std::vector<int>* intervals,
                        std::string* error) {
  intervals->clear();
  if (FLAGS_finer_intervals.empty()) return true;
  int previous = previous_grid;
  for (const std::string& item : SplitCommas(FLAGS_finer_intervals)) {
    char* end = nullptr;
    const long value = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || value <= previous ||
        value % previous != 0 || value > 100000) {
      *error = "--finer_intervals=" + FLAGS_finer_intervals + ": '" + item +
               "' is not a multiple of the previous grid " +
               std::to_string(previous) + " larger than it";
      return false;
    }
    previous = static_cast<int>(value);
    intervals->push_back(previous);
  }
  return true;
}

bool ShootingReferenceFlag(bool* shooting_reference, std::string* error) {
  if (FLAGS_reference != "none" && FLAGS_reference != "shooting") {
    *error = "--reference=" + FLAGS_reference + ": expected none or shooting";
    return false;
  }
  *shooting_reference = FLAGS_reference == "shooting";
  return true;
}

bool ComparisonTimeSteps(std::vector<double>* steps, std::string* error) {
  steps->clear();
  for (const std::string& item : SplitCommas(FLAGS_time_steps)) {
    char* end = nullptr;
    const double value = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !(value > 0.0)) {
      *error = "--time_steps=" + FLAGS_time_steps + ": '" + item +
               "' is not a time step > 0";
      return false;
    }
    steps->push_back(value);
  }
  if (steps->empty()) {
    *error = "--time_steps: give at least one time step";
    return false;
  }
  return true;
}

bool SchemesFlag(std::vector<Scheme>* schemes, std::string* error) {
  schemes->clear();
  for (const std::string& name : SplitCommas(FLAGS_schemes)) {
    Scheme scheme;
    if (!SchemeFromString(name, &scheme)) {
      *error = "--schemes=" + FLAGS_schemes + ": '" + name +
               "' is not backward_euler or partial_trapezoid";
      return false;
    }
    schemes->push_back(scheme);
  }
  if (schemes->empty()) {
    *error = "--schemes: give at least one scheme";
    return false;
  }
  return true;
}

}  // namespace cli
}  // namespace ceres_gait
