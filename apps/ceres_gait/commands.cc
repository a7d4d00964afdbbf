#include "apps/ceres_gait/commands.h"

#include <map>
#include <sstream>

#include "ceres_gait/transcription/builtin_problems.h"
#include "gflags/gflags.h"

namespace ceres_gait {
namespace cli {
namespace {

using Names = std::vector<std::string>;

// The lists one after the other, each name once.
Names Join(std::initializer_list<Names> lists) {
  Names joined;
  std::set<std::string> seen;
  for (const Names& list : lists) {
    for (const std::string& name : list) {
      if (seen.insert(name).second) joined.push_back(name);
    }
  }
  return joined;
}

// The flags that override a setting of the problem file.
const Names kGridFlags = {"scheme", "h", "knots"};
const Names kProblemFlags = {"duration",
                             "seed",
                             "restarts",
                             "limits",
                             "guess",
                             "loss",
                             "method",
                             "initial_relaxation",
                             "final_relaxation",
                             "max_iterations_per_stage",
                             "stage_iterations_per_knot",
                             "num_threads"};
const Names kPointFlags = {"speed", "apex_height"};
// The options of the multiple-shooting reference.
const Names kShootingFlags = {"intervals",
                              "substeps",
                              "finer_intervals",
                              "iterations_per_solve",
                              "newton_iterations",
                              "shooting_method",
                              "finer_grid_smoothing",
                              "min_phase_duration",
                              "interior_clearance",
                              "end_contact_constraints",
                              "work_cost_per_stage",
                              "time_gauge",
                              "node_spacing",
                              "num_threads"};
// What a command that solves prints.
const Names kOutputFlags = {"output_dir", "quiet", "verbose"};

// Flags of another command with an equivalent in this one.
const std::map<std::string, std::map<std::string, std::string>>& Equivalents() {
  static const std::map<std::string, std::map<std::string, std::string>>
      equivalents = {
          {"sweep",
           {{"speed", "--speeds"},
            {"scheme", "--schemes"},
            {"apex_height", "--apex_heights"}}},
          {"atlas", {{"speed", "--speeds"}, {"scheme", "--schemes"}}},
          {"compare",
           {{"h", "--time_steps"},
            {"knots", "--time_steps"},
            {"scheme", "--schemes"}}},
      };
  return equivalents;
}

std::string ProblemNote() {
  return "PROBLEM is a built-in name (" + BuiltinProblemNames() +
         ") or a problem file, YAML or JSON (the schema: "
         "ceres_gait/transcription/problem_spec.h); every problem flag "
         "overrides the file's setting of that name.";
}

// `text` broken into lines of at most `width` characters, each indented by
// `indent` spaces.
std::string Wrapped(const std::string& text, int indent, int width = 78) {
  std::istringstream words(text);
  std::string result, line, word;
  while (words >> word) {
    if (!line.empty() &&
        indent + line.size() + 1 + word.size() > static_cast<size_t>(width)) {
      result += std::string(indent, ' ') + line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) result += std::string(indent, ' ') + line + "\n";
  return result;
}

// "--name=TYPE (default: value)" and the description, indented. A
// description that states its own default ("default: the problem's")
// replaces gflags's placeholder.
std::string FlagHelp(const std::string& name) {
  gflags::CommandLineFlagInfo info;
  if (!gflags::GetCommandLineFlagInfo(name.c_str(), &info)) return "";
  const bool own_default =
      info.description.find("(default: ") != std::string::npos;
  std::string line = "  --" + name;
  if (info.type == "bool") {
    line += info.default_value == "true"
                ? " (default: on; --no" + name + " turns it off)"
                : " (default: off)";
  } else {
    const std::string type = info.type == "string"   ? "TEXT"
                             : info.type == "double" ? "NUMBER"
                                                     : "INTEGER";
    line += "=" + type;
    if (!own_default) {
      line += " (default: " +
              (info.default_value.empty() ? "none" : info.default_value) + ")";
    }
  }
  return line + "\n" + Wrapped(info.description, 6);
}

}  // namespace

const std::vector<Command>& Commands() {
  static const std::vector<Command> commands = {
      {"solve",
       "solve PROBLEM [flags]",
       "solve a problem; write OUTPUT_DIR/result.json and trajectory.csv",
       "Solves PROBLEM from its generic starts (or --initial_guess) with "
       "the relaxation homotopy and writes the best result. " +
           ProblemNote(),
       Join({kGridFlags,
             kProblemFlags,
             kPointFlags,
             {"initial_guess", "jobs"},
             kOutputFlags})},
      {"check",
       "check FILE [flags]",
       "validate a problem file (YAML or JSON)",
       "Reads FILE (or a built-in name), applies the problem flags given "
       "and validates it, as solve would; writes nothing. " +
           ProblemNote(),
       Join({kGridFlags, kProblemFlags, kPointFlags})},
      {"compare",
       "compare hopper_passive [--time_steps=...] [--schemes=...] [flags]",
       "both schemes at several h against the analytic passive hopper",
       "Solves the passive hopper with each scheme and time step and "
       "compares it with the analytic solution; writes "
       "OUTPUT_DIR/comparison.json, analytic.csv and one result directory "
       "per run.",
       Join({kProblemFlags, {"time_steps", "schemes"}, kOutputFlags})},
      {"sweep",
       "sweep hopper_hop [--apex_heights=FROM:TO:STEP] [flags]\n"
       "  ceres_gait sweep biped [--speeds=FROM:TO:STEP] [--shard=I/N] "
       "[flags]\n"
       "  ceres_gait sweep --merge PART... --output_dir=DIR",
       "W vs apex height, or the optimal gait and COT vs speed",
       "An apex sweep solves every apex height, each warm-started from its "
       "neighbour; a speed sweep (a half- or full-stride problem) continues "
       "the "
       "gait up and down in speed from generic starts. With "
       "--reference=shooting every point is refined by multiple shooting "
       "(the shooting flags apply). --merge joins the sweep files of a "
       "sharded sweep.",
       Join({kProblemFlags,
             {"h",
              "knots",
              "apex_heights",
              "speeds",
              "directions",
              "penalty_first_starts",
              "seed_sweep",
              "schemes",
              "shard",
              "merge",
              "jobs",
              "reference"},
             kShootingFlags,
             kOutputFlags})},
      {"atlas",
       "atlas biped [--parameter=k_l] [--values=5,10,...] "
       "[--speeds=FROM:TO:STEP] [--shard=I/N] [flags]\n"
       "  ceres_gait atlas --merge PART... --output_dir=DIR",
       "the optimal gait and COT over speed x a model parameter",
       "Runs the speed sweep of a half- or full-stride problem at every "
       "value of a model parameter (the sweep flags apply) and writes "
       "OUTPUT_DIR/atlas.json with the gait map and its transitions "
       "(ceres_gait/studies/gait_atlas.h); each value's sweep is under "
       "OUTPUT_DIR/<parameter>_<value>/. Resumable: run it again to "
       "finish a stopped atlas. --shard splits the values; --merge joins "
       "the atlas files of the shards.",
       Join({kProblemFlags,
             {"h",
              "knots",
              "parameter",
              "values",
              "speeds",
              "directions",
              "penalty_first_starts",
              "schemes",
              "shard",
              "merge",
              "jobs"},
             kOutputFlags})},
      {"refine",
       "refine RESULT_DIR [flags]\n"
       "  ceres_gait refine SHOOTING_RESULT_DIR --intervals=M | "
       "--finer_intervals=M1,...\n"
       "  ceres_gait refine SWEEP_DIR [--jobs=J] [flags]",
       "multiple shooting with a result's contact sequence",
       "RESULT_DIR (a collocation result): multiple shooting with its "
       "contact sequence (or --sequence), its energetic error printed. "
       "SHOOTING_RESULT_DIR: continues a saved shooting result on a finer "
       "grid or other substeps, from its solution and multipliers. "
       "SWEEP_DIR: every speed of a biped sweep with the walking, the "
       "running and the swap-walking sequence. Each grid is written as it "
       "is solved, and every outer iteration to OUTPUT_DIR/checkpoint.",
       Join({kShootingFlags, {"sequence", "jobs"}, kOutputFlags})},
      {"plot",
       "plot DIR",
       "the figures of a result, sweep or comparison directory",
       "Runs the plotting script that matches DIR (scripts/).",
       {}},
      {"report",
       "report DIR",
       "DIR/report.html: one page with the tables, figures and animation",
       "Writes one self-contained page (no network access, figures "
       "embedded) for a result, a sweep or a comparison directory: the "
       "verdict and metrics, the gait and its contact schedule, the "
       "animated stride, the figures and the provenance (scripts/report.py).",
       {}},
      {"resimulate",
       "resimulate RESULT_DIR",
       "re-simulate a shooting result with the event-driven dynamics",
       "Does the shooting result do what its contact sequence says? A row "
       "per phase; exit 0 when the sequence is reproduced (up to grazes).",
       {}},
  };
  return commands;
}

const Command* FindCommand(const std::string& name) {
  for (const Command& command : Commands()) {
    if (command.name == name) return &command;
  }
  return nullptr;
}

const std::set<std::string>& AllFlagNames() {
  static const std::set<std::string> names = [] {
    std::set<std::string> all;
    for (const Command& command : Commands()) {
      all.insert(command.flags.begin(), command.flags.end());
    }
    return all;
  }();
  return names;
}

std::string ForeignFlagError(const Command& command,
                             const std::set<std::string>& set_flags) {
  const std::set<std::string> own(command.flags.begin(), command.flags.end());
  for (const std::string& flag : set_flags) {
    if (own.count(flag)) continue;
    std::string error = "--" + flag + " does not apply to " + command.name;
    const auto equivalents = Equivalents().find(command.name);
    if (equivalents != Equivalents().end() && equivalents->second.count(flag)) {
      error += " (" + command.name + " runs its own grid: use " +
               equivalents->second.at(flag) + ")";
    }
    return error + " (see ceres_gait help " + command.name + ")";
  }
  return "";
}

std::string GeneralHelp() {
  std::ostringstream help;
  help << "ceres_gait: optimal gaits and motions without a prescribed "
          "contact sequence.\n\nUsage:\n";
  for (const Command& command : Commands()) {
    help << "  ceres_gait " << command.synopsis << "\n      " << command.summary
         << "\n";
  }
  help << "  ceres_gait help COMMAND\n      the flags of COMMAND, with their "
          "defaults\n"
          "  ceres_gait --version\n      the version, the commit and the "
          "libraries\n\n"
       << Wrapped(ProblemNote(), 0) << "\n"
       << Wrapped(
              "Progress goes to stderr (--quiet: none; --verbose=1 the "
              "stage log, 2 also Ceres's iterations, 3 also Ceres's "
              "warnings, which are otherwise counted).",
              0)
       << "\n"
       << Wrapped(
              "SIGINT or SIGTERM stops a solve, sweep or refine: what "
              "was solved is written, the interrupted solve marked "
              "usable: false with message \"interrupted\"; a second "
              "signal ends the process at once.",
              0)
       << "\n"
       << Wrapped(
              "Exit codes: 0 usable; 1 solved but not usable (the "
              "result is written, marked usable: false); 2 usage or "
              "input error (nothing written); 3 runtime failure (a "
              "write failed, or interrupted).",
              0);
  return help.str();
}

std::string CommandHelp(const Command& command) {
  std::ostringstream help;
  help << "Usage: ceres_gait " << command.synopsis << "\n\n"
       << Wrapped(command.details, 0);
  if (command.flags.empty()) {
    help << "\nNo flags.\n";
    return help.str();
  }
  help << "\nFlags:\n";
  for (const std::string& name : command.flags) help << FlagHelp(name);
  return help.str();
}

}  // namespace cli
}  // namespace ceres_gait
