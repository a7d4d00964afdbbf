// ceres_gait_bench: how long a contact-implicit solve takes, how that grows
// with the number of knots, and how it compares with IPOPT on the same NLP.
//
// What it measures. A built-in problem (--problem) is transcribed for every
// (speed, scheme, N) of the grid and solved by every solver of --solvers:
//   ceres_gait  SolveHomotopy with HomotopyOptions::method interior_point,
//          the library's default: the interior-point core on the GaitNlp
//          (the NLP IPOPT solves below), the same epsilon schedule, stopping
//          rule (scaled KKT error 1e-8, constraint violation 1e-8), start,
//          threads and Hessian (forward differences of the exact Jacobians
//          per residual block, --hessian_differences; the dynamics blocks
//          difference their forward dynamics alone, --dynamics_hessian) as
//          IPOPT;
//   augmented_lagrangian  SolveHomotopy with method augmented_lagrangian
//          (augmented-Lagrangian constraints, Ceres trust-region stages,
//          the contact as a smoothed Fischer-Burmeister equality);
//   ipopt  SolveWithIpopt (bench/ipopt_gait_solver.h): the same NLP (same
//          model functions, knots, scheme, initial guess, cost, boundary
//          conditions, epsilon schedule) with the constraints exact and the
//          complementarity relaxed as phi lambda <= epsilon; built only when
//          Debian's coinor-libipopt-dev is found.
// Each row names the Hessian its solver used (column hessian):
// gauss_newton (augmented_lagrangian), exact_fd_fwd or exact_fd (forward or
// central differences of the exact Jacobians: ceres_gait, and ipopt with
// --ipopt_hessian=exact) or limited_memory (IPOPT's L-BFGS), and its
// continuation (column cont): mesh (SolveHomotopy's mesh continuation,
// HomotopyOptions::mesh_continuation_knots) or none. IPOPT has no mesh
// continuation, so when it is among the solvers every solver runs without
// (mesh_continuation_knots = 0), and the header says so.
// Default grids (--knots and --time_steps empty): hopper_passive at h in
// {0.1, 0.05, 0.02, 0.01, 0.005, 0.002} (N = T/h + 1 = 61 ... 3001);
// hopper_hop at N in {40, 100, 400, 1000, 4000, 10000}; biped at N in {40,
// 100, 200, 400, 1000, 2000} and the speeds of --speeds (default: the
// problem's). With --knots the duration is kept and h (and its bounds for a
// free step) scale with 1/(N-1). Each case is run --repetitions times, the
// problem rebuilt before every run so that every run starts from the same
// (generic default) initial guess; only the solve is timed (wall clock,
// std::chrono::steady_clock), not building the problem.
//
// Output (stdout): one row per (solver, speed, scheme, N) with
//   usable      whether every repetition ended with a usable solution, else
//               "k/n";
//   stages, iters, jac      homotopy stages, solver iterations and Jacobian
//               evaluations of the median run;
//   median, min, max        wall time [s] over the repetitions (for an even
//               count, the median is the lower middle run);
//   cost        the exact objective (W, or the COT) of the median run;
//   viol        its worst violation (dynamics, boundary, limits, friction,
//               complementarity; a usable point has <= 1e-6);
//   residual, Jacobian, linear solver, preprocessor   Ceres's time split of
//               the median run summed over stages, in s and in % of its
//               wall time (the rest is minimizer and homotopy bookkeeping);
//   ms/iter     the median run's wall time per iteration;
//   hessian     the Hessian its solver used (above);
//   cpu_s       the median run's process CPU time (std::clock: all threads;
//               on a loaded machine the wall time overstates the solve);
//   IPOPT rows are followed by the time of IPOPT's callbacks (f, g, their
//               Jacobians, the Hessian with --ipopt_hessian=exact).
// Then, per (solver, speed, scheme), the exponent p of time ~ N^p and of
// time-per-iteration ~ N^p (least squares on log time vs log N, with R^2)
// and the growth of time per knot from the smallest to the largest N; and
// where both solvers ran, the time ratio IPOPT / Ceres and the cost
// difference. Progress lines go to stderr. With --json=FILE the rows are
// also written as a JSON list of records (see WriteJson below).
// With --cross_starts=EPSILON (and both solvers), every case is solved once
// more by each solver from the other's solution (rows ceres_gait<ipopt and
// ipopt<ceres_gait, epsilon from EPSILON down) and, as controls, from its own
// (ceres_gait<ceres_gait, ipopt<ipopt): whether the two reach different local
// minima, or one of them stops short of a minimum the other finds. With
// --seeds, repetition r starts from the default start perturbed with seed r,
// and rows add the best and the median cost of the usable runs. With
// --time_limit=S, every solve runs in a child process stopped after S seconds
// (bench/time_limited_call.h): a case that reaches it is a row marked stopped
// (its time the limit, a lower bound, left out of the fits), and the larger
// grids of that solver, scheme and speed are skipped, so that the whole table
// (hopper N = 40 to 10000, biped N = 40 to 2000, both solvers) runs in bounded
// time.
//
// How to run it: a Release build, on an otherwise idle machine (the threads of
// --num_threads should have cores of their own):
//   build/bench/ceres_gait_bench --problem=hopper_hop --knots=40,100,400
//   build/bench/ceres_gait_bench --problem=biped --speeds=0.3 --knots=40
//       --solvers=ceres,ipopt --repetitions=3 --json=bench.json  (one line)
// The Ceres settings under test (--linear_solver, --sparse_linear_algebra,
// --trust_region_strategy, --max_iterations_per_stage, ...) override the
// problem's HomotopyOptions, for A/B comparisons in one run.
// Bad or unknown flags: a one-line error on stderr and exit code 2.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bench/time_limited_call.h"
#include "ceres_gait/homotopy/homotopy_solver.h"
#include "ceres_gait/homotopy/interior_point_homotopy.h"
#include "ceres_gait/numerics/number_text.h"
#include "ceres_gait/transcription/builtin_problems.h"
#include "ceres_gait/transcription/gait_problem.h"
#include "ceres_gait/transcription/problem_spec.h"
#include "ceres_gait/transcription/scheme.h"
#include "gflags/gflags.h"
#include "nlohmann/json.hpp"
#ifdef CERES_GAIT_HAVE_IPOPT
#include "bench/ipopt_gait_solver.h"
#endif

DEFINE_string(problem,
              "hopper_passive",
              "Built-in problem to time (hopper_passive, hopper_hop, biped, "
              "...).");
DEFINE_string(knots,
              "",
              "Comma-separated knot counts (default: the problem's grid, see "
              "the header); the duration is kept and h (and its bounds for a "
              "free step) scale with 1/(N-1).");
DEFINE_string(time_steps,
              "",
              "Comma-separated time steps h instead of --knots; each must "
              "divide the duration (knots = T/h + 1).");
DEFINE_string(speeds,
              "",
              "Comma-separated average speeds of a half-stride gait (default: "
              "the problem's).");
DEFINE_string(schemes,
              "backward_euler,partial_trapezoid",
              "Comma-separated schemes: backward_euler, partial_trapezoid.");
DEFINE_string(solvers,
              "ceres_gait",
              "Comma-separated solvers: ceres_gait (the library's default "
              "method), augmented_lagrangian, ipopt (when built with it).");
DEFINE_int32(repetitions, 3, "Solves per case, >= 1.");
DEFINE_bool(seeds,
            false,
            "Start repetition r (0, 1, ...) from the problem's initial guess "
            "perturbed with seed r (0: unperturbed; ProblemSpec::seed), so "
            "that the repetitions sample local minima; rows then also give "
            "the best and the median cost over the usable runs.");
DEFINE_int32(num_threads,
             0,
             "HomotopyOptions::num_threads (Ceres threads), >= 1 (0, the "
             "default: the problem's).");
DEFINE_string(linear_solver,
              "",
              "HomotopyOptions::linear_solver: sparse_normal_cholesky or "
              "sparse_schur (default: the problem's).");
DEFINE_string(sparse_linear_algebra,
              "",
              "HomotopyOptions::sparse_linear_algebra: suite_sparse, "
              "eigen_sparse or cx_sparse (default: the problem's).");
DEFINE_string(trust_region_strategy,
              "",
              "HomotopyOptions::trust_region_strategy: levenberg_marquardt or "
              "dogleg (default: the problem's).");
DEFINE_int32(max_iterations_per_stage,
             -1,
             "HomotopyOptions::max_iterations_per_stage (default: the "
             "problem's).");
DEFINE_int32(max_polish_stages,
             -1,
             "HomotopyOptions::max_polish_stages (default: the problem's).");
DEFINE_double(stage_iterations_per_knot,
              -1.0,
              "HomotopyOptions::stage_iterations_per_knot (default: the "
              "problem's).");
DEFINE_double(relaxation_reduction,
              -1.0,
              "HomotopyOptions::relaxation_reduction (default: the "
              "problem's).");
DEFINE_double(stage_function_tolerance,
              -1.0,
              "HomotopyOptions::stage_function_tolerance (default: the "
              "problem's).");
DEFINE_double(intermediate_function_tolerance,
              -1.0,
              "HomotopyOptions::intermediate_function_tolerance (default: "
              "the problem's).");
DEFINE_int32(mesh_continuation_knots,
             -1,
             "HomotopyOptions::mesh_continuation_knots (0: off; default: the "
             "problem's).");
DEFINE_double(mesh_initial_relaxation,
              -1.0,
              "HomotopyOptions::mesh_initial_relaxation (default: the "
              "problem's).");
DEFINE_double(relaxation_per_barrier,
              -1.0,
              "HomotopyOptions::relaxation_per_barrier (0: one interior-point "
              "solve per epsilon, as the IPOPT peer; default: the "
              "problem's).");
DEFINE_string(kkt_ordering,
              "",
              "HomotopyOptions::kkt_ordering: primal_first, matched_pairs or "
              "amd (default: the problem's).");
DEFINE_int32(max_restarts,
             -1,
             "HomotopyOptions::max_restarts (default: the problem's).");
DEFINE_double(cost_change_tolerance,
              -1.0,
              "HomotopyOptions::cost_change_tolerance (default: the "
              "problem's).");
DEFINE_double(initial_penalty,
              -1.0,
              "HomotopyOptions::initial_penalty (default: the problem's).");
DEFINE_string(ipopt_hessian,
              "limited_memory",
              "The IPOPT peer's Hessian of the Lagrangian: limited_memory "
              "(quasi-Newton) or exact (central differences of the exact "
              "Jacobians, IpoptPeerOptions::exact_hessian).");
DEFINE_string(hessian_differences,
              "forward",
              "The exact Hessian's differences of the exact Jacobians, for "
              "the interior-point core and IPOPT's exact Hessian alike: "
              "forward or central (GaitNlpOptions::hessian_differences).");
DEFINE_string(dynamics_hessian,
              "",
              "HomotopyOptions::dynamics_hessian, for the interior-point core "
              "and IPOPT's exact Hessian alike: own or differenced (default: "
              "the problem's).");
DEFINE_double(cross_starts,
              0.0,
              "> 0: where both solvers ran a case, also solve it once more "
              "with each solver started from the other's solution (rows "
              "ceres_gait<ipopt and ipopt<ceres_gait) and from its own "
              "(ceres_gait<ceres_gait, "
              "ipopt<ipopt: the controls), over an epsilon schedule that "
              "begins at this relaxation. Does each solver keep the other's "
              "optimum, or descend from it?");
DEFINE_double(time_limit,
              0.0,
              "> 0: stop each solve after this many seconds of wall time (it "
              "runs in a child process); the case is reported as stopped and "
              "the larger grids of its solver, scheme and speed are skipped. "
              "0: no limit. Not with --cross_starts.");
DEFINE_string(json,
              "",
              "Optional: also write the rows to this file as a JSON list.");

namespace {

using ceres_gait::ShowNumber;
using ceres_gait::SplitCommas;

constexpr int kUsageError = 2;

const std::vector<std::string>& BenchFlags() {
  static const std::vector<std::string> flags = {
      "problem",
      "knots",
      "time_steps",
      "speeds",
      "schemes",
      "solvers",
      "repetitions",
      "seeds",
      "num_threads",
      "linear_solver",
      "sparse_linear_algebra",
      "trust_region_strategy",
      "max_iterations_per_stage",
      "max_polish_stages",
      "stage_iterations_per_knot",
      "relaxation_reduction",
      "initial_penalty",
      "cost_change_tolerance",
      "max_restarts",
      "stage_function_tolerance",
      "intermediate_function_tolerance",
      "mesh_continuation_knots",
      "mesh_initial_relaxation",
      "relaxation_per_barrier",
      "kkt_ordering",
      "ipopt_hessian",
      "hessian_differences",
      "dynamics_hessian",
      "cross_starts",
      "time_limit",
      "json"};
  return flags;
}

[[noreturn]] void UsageError(const std::string& message) {
  std::cerr << "ceres_gait_bench: " << message << "\n";
  std::exit(kUsageError);
}

void PrintHelp() {
  std::cout << "ceres_gait_bench: solve time vs the number of knots, per "
               "solver, speed and scheme.\n"
            << "Usage: ceres_gait_bench [flags]\n";
  for (const std::string& name : BenchFlags()) {
    gflags::CommandLineFlagInfo info;
    gflags::GetCommandLineFlagInfo(name.c_str(), &info);
    std::cout << "  --" << name << " (" << info.description
              << ") default: " << info.default_value << "\n";
  }
}

bool IsBenchFlag(const std::string& name) {
  const auto& flags = BenchFlags();
  return std::find(flags.begin(), flags.end(), name) != flags.end();
}

bool IsBoolFlag(const std::string& name) {
  gflags::CommandLineFlagInfo info;
  return IsBenchFlag(name) &&
         gflags::GetCommandLineFlagInfo(name.c_str(), &info) &&
         info.type == "bool";
}

// Checks every argument before gflags sees it, so that an unknown flag or a
// bad value is a one-line error with exit code 2 (gflags itself would print
// its own message and exit with 1). Only this program's flags are accepted.
void CheckArguments(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-help" || arg == "-h" ||
        arg == "--helpshort") {
      PrintHelp();
      std::exit(0);
    }
    if (arg.size() < 2 || arg[0] != '-') {
      UsageError("unexpected argument '" + arg + "' (no positional " +
                 "arguments; see --help)");
    }
    const std::string body = arg.substr(arg[1] == '-' ? 2 : 1);
    const size_t equals = body.find('=');
    std::string name = body.substr(0, equals);
    // --noseeds: a boolean flag set to false, as gflags accepts it.
    const bool negated = equals == std::string::npos && !IsBenchFlag(name) &&
                         name.rfind("no", 0) == 0 && IsBoolFlag(name.substr(2));
    if (negated) name = name.substr(2);
    if (!IsBenchFlag(name)) {
      UsageError("unknown flag '" + arg + "' (see --help)");
    }
    std::string value;
    if (negated) {
      value = "false";
    } else if (equals != std::string::npos) {
      value = body.substr(equals + 1);
    } else if (IsBoolFlag(name)) {
      value = "true";  // --seeds
    } else if (i + 1 < argc) {
      value = argv[++i];  // "--flag value", as gflags accepts it
    } else {
      UsageError("--" + name + " needs a value (--" + name + "=...)");
    }
    if (gflags::SetCommandLineOption(name.c_str(), value.c_str()).empty()) {
      UsageError("--" + name + "=" + value + ": not a valid value");
    }
  }
}

// The positive numbers of a comma-separated flag value.
std::vector<double> PositiveNumbers(const std::string& flag,
                                    const std::string& text) {
  std::vector<double> values;
  for (const std::string& item : SplitCommas(text)) {
    char* end = nullptr;
    const double value = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !(value > 0.0) ||
        !std::isfinite(value)) {
      UsageError("--" + flag + "=" + text + ": '" + item +
                 "' is not a number > 0");
    }
    values.push_back(value);
  }
  return values;
}

std::vector<double> TimeSteps(double duration) {
  std::vector<double> steps = PositiveNumbers("time_steps", FLAGS_time_steps);
  for (double h : steps) {
    const double rounded = std::round(duration / h);
    if (rounded < 1.0 || std::abs(duration - h * rounded) > 1e-9 * duration) {
      UsageError("--time_steps: h = " + ShowNumber(h) +
                 " does not divide the " +
                 "duration T = " + ShowNumber(duration));
    }
  }
  return steps;
}

std::vector<int> KnotCounts(const std::string& text) {
  std::vector<int> counts;
  for (const std::string& item : SplitCommas(text)) {
    char* end = nullptr;
    const long knots = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || knots < 2 || knots > 1000000) {
      UsageError("--knots=" + text + ": '" + item +
                 "' is not a knot count >= 2");
    }
    counts.push_back(static_cast<int>(knots));
  }
  return counts;
}

// The grid of the issue that this benchmark answers, per built-in problem.
std::string DefaultKnots(const std::string& problem) {
  if (problem == "hopper_hop") return "40,100,400,1000,4000,10000";
  if (problem == "biped") return "40,100,200,400,1000,2000";
  return "";
}

std::vector<ceres_gait::Scheme> Schemes() {
  std::vector<ceres_gait::Scheme> schemes;
  for (const std::string& item : SplitCommas(FLAGS_schemes)) {
    ceres_gait::Scheme scheme;
    if (!ceres_gait::SchemeFromString(item, &scheme)) {
      UsageError("--schemes=" + FLAGS_schemes + ": '" + item +
                 "' is not backward_euler or partial_trapezoid");
    }
    schemes.push_back(scheme);
  }
  if (schemes.empty()) UsageError("--schemes: no schemes given");
  return schemes;
}

bool HaveIpopt() {
#ifdef CERES_GAIT_HAVE_IPOPT
  return true;
#else
  return false;
#endif
}

std::vector<std::string> Solvers() {
  std::vector<std::string> solvers;
  for (const std::string& item : SplitCommas(FLAGS_solvers)) {
    if (item != "augmented_lagrangian" && item != "ceres_gait" &&
        item != "ipopt") {
      UsageError("--solvers=" + FLAGS_solvers + ": '" + item +
                 "' is not ceres_gait, augmented_lagrangian or ipopt");
    }
    if (item == "ipopt" && !HaveIpopt()) {
      UsageError(
          "--solvers: this build has no IPOPT (install "
          "coinor-libipopt-dev and reconfigure)");
    }
    solvers.push_back(item);
  }
  if (solvers.empty()) UsageError("--solvers: no solvers given");
  return solvers;
}

// The flags that override the problem's HomotopyOptions.
void ApplySolverFlags(ceres_gait::HomotopyOptions* options) {
  if (FLAGS_num_threads > 0) options->num_threads = FLAGS_num_threads;
  options->verbosity = 0;
  if (!FLAGS_linear_solver.empty()) {
    options->linear_solver = FLAGS_linear_solver;
  }
  if (!FLAGS_sparse_linear_algebra.empty()) {
    options->sparse_linear_algebra = FLAGS_sparse_linear_algebra;
  }
  if (!FLAGS_trust_region_strategy.empty()) {
    options->trust_region_strategy = FLAGS_trust_region_strategy;
  }
  if (FLAGS_max_iterations_per_stage >= 0) {
    options->max_iterations_per_stage = FLAGS_max_iterations_per_stage;
  }
  if (FLAGS_max_polish_stages >= 0) {
    options->max_polish_stages = FLAGS_max_polish_stages;
  }
  if (FLAGS_stage_iterations_per_knot >= 0.0) {
    options->stage_iterations_per_knot = FLAGS_stage_iterations_per_knot;
  }
  if (FLAGS_relaxation_reduction >= 0.0) {
    options->relaxation_reduction = FLAGS_relaxation_reduction;
  }
  if (FLAGS_stage_function_tolerance >= 0.0) {
    options->stage_function_tolerance = FLAGS_stage_function_tolerance;
  }
  if (FLAGS_intermediate_function_tolerance >= 0.0) {
    options->intermediate_function_tolerance =
        FLAGS_intermediate_function_tolerance;
  }
  if (FLAGS_mesh_continuation_knots >= 0) {
    options->mesh_continuation_knots = FLAGS_mesh_continuation_knots;
  }
  if (FLAGS_mesh_initial_relaxation >= 0.0) {
    options->mesh_initial_relaxation = FLAGS_mesh_initial_relaxation;
  }
  if (FLAGS_max_restarts >= 0) {
    options->max_restarts = FLAGS_max_restarts;
  }
  if (FLAGS_relaxation_per_barrier >= 0.0) {
    options->relaxation_per_barrier = FLAGS_relaxation_per_barrier;
  }
  if (!FLAGS_kkt_ordering.empty()) {
    options->kkt_ordering = FLAGS_kkt_ordering;
  }
  options->hessian_differences = FLAGS_hessian_differences;
  if (!FLAGS_dynamics_hessian.empty()) {
    options->dynamics_hessian = FLAGS_dynamics_hessian;
  }
  if (FLAGS_cost_change_tolerance >= 0.0) {
    options->cost_change_tolerance = FLAGS_cost_change_tolerance;
  }
  if (FLAGS_initial_penalty >= 0.0) {
    options->initial_penalty = FLAGS_initial_penalty;
  }
  std::string error;
  if (!options->IsValid(&error)) UsageError(error);
}

// What one solve reports, whichever solver ran it. The time split is Ceres's
// and NaN for IPOPT.
struct Figures {
  bool usable = false;
  double cost = NAN;
  double max_violation = NAN;
  int stages = 0;
  int iterations = 0;
  int jacobian_evaluations = 0;
  double residual_s = NAN;
  double jacobian_s = NAN;
  double linear_solver_s = NAN;
  double preprocessor_s = NAN;
  // IPOPT only: the time in its callbacks (f, g, their Jacobians and, with
  // --ipopt_hessian=exact, the Hessian); the rest is IPOPT and MUMPS.
  double callbacks_s = NAN;
  // ceres_gait only: the interior point's split (f, c, J evaluations; the
  // Hessian; KKT assembly, factorisation and solves; the line search outside
  // evaluations) and the final scaled KKT error.
  double evaluation_s = NAN;
  double hessian_s = NAN;
  double factorization_s = NAN;
  double line_search_s = NAN;
  double kkt_error = NAN;
  int factorizations = 0;
  // The Hessian and the continuation the solver used (see the header).
  std::string hessian;
  std::string continuation = "none";
  std::string message;
  // Stopped at --time_limit (the wall time is then the limit).
  bool stopped = false;
};

struct Run {
  double wall_s = 0.0;
  double cpu_s = 0.0;  // process CPU time of the solve (all threads)
  Figures figures;
  ceres_gait::Trajectory solution;
};

struct Case {
  std::string solver;
  ceres_gait::ProblemSpec spec;
  // Cross starts: the row's label ("ceres_gait<ipopt") and the point the solve
  // starts from instead of the problem's initial guess.
  std::string label;
  const ceres_gait::Trajectory* start = nullptr;
};

struct Row {
  std::string solver;
  ceres_gait::Scheme scheme;
  double speed = 0.0;  // 0 for a problem without a gait speed
  double h = 0.0;
  int knots = 0;
  int num_usable = 0;
  int repetitions = 0;
  double median_s = 0.0;
  double median_cpu_s = 0.0;  // the median run's CPU time
  double min_s = 0.0;
  double max_s = 0.0;
  Figures median;  // the median run's
  // The exact cost of every usable run, in run order.
  std::vector<double> usable_costs;
  ceres_gait::Trajectory solution;  // the median run's

  bool usable() const { return num_usable == repetitions; }
  double ms_per_iteration() const {
    return median.iterations > 0 ? 1e3 * median_s / median.iterations : NAN;
  }
  bool SameCaseAs(const Row& other) const {
    return scheme == other.scheme && speed == other.speed &&
           knots == other.knots;
  }
};

// The figures of a SolveHomotopy run of either method.
Figures HomotopyFigures(const ceres_gait::HomotopySummary& summary) {
  Figures figures;
  figures.usable = summary.IsSolutionUsable();
  figures.cost = summary.final_point.objective;
  figures.max_violation = summary.final_point.WorstViolation();
  figures.stages = static_cast<int>(summary.stages.size());
  figures.iterations = summary.total_ceres_iterations;
  figures.jacobian_evaluations = summary.total_jacobian_evaluations;
  figures.message = summary.BriefReport();
  if (!summary.failed_constraint.empty()) {
    figures.message += ": " + summary.failed_constraint;
  }
  figures.continuation = summary.coarse_knots.empty() ? "none" : "mesh";
  if (summary.method == "interior_point") {
    figures.evaluation_s = summary.residual_evaluation_time_in_seconds;
    figures.hessian_s = summary.hessian_time_in_seconds;
    figures.factorization_s = summary.linear_solver_time_in_seconds;
    figures.kkt_error = summary.final_point.gradient_max_norm;
    figures.factorizations = summary.num_factorizations;
    figures.hessian =
        FLAGS_hessian_differences == "forward" ? "exact_fd_fwd" : "exact_fd";
    return figures;
  }
  figures.residual_s = summary.residual_evaluation_time_in_seconds;
  figures.jacobian_s = summary.jacobian_evaluation_time_in_seconds;
  figures.linear_solver_s = summary.linear_solver_time_in_seconds;
  figures.preprocessor_s = summary.preprocessor_time_in_seconds;
  figures.hessian = "gauss_newton";
  return figures;
}

// Builds and solves the case once; exits with 1 if the problem cannot be
// built.
Run SolveOnce(const Case& c) {
  std::unique_ptr<ceres_gait::GaitProblem> problem;
  std::string error;
  if (!ceres_gait::BuildGaitProblem(c.spec, nullptr, &problem, &error)) {
    std::cerr << "ceres_gait_bench: cannot build " << FLAGS_problem.c_str()
              << " (" << ceres_gait::ToString(c.spec.scheme)
              << ", N = " << c.spec.knots << "): " << error << "\n";
    std::exit(1);
  }
  if (c.start != nullptr) {
    problem->mutable_trajectory()->CopyValuesFrom(*c.start);
  }
  Run run;
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  const auto cpu_seconds = [cpu_start]() {
    return static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  };
  if (c.solver == "ceres_gait" || c.solver == "augmented_lagrangian") {
    ceres_gait::HomotopyOptions options = c.spec.homotopy;
    options.method =
        c.solver == "ceres_gait" ? "interior_point" : "augmented_lagrangian";
    ceres_gait::HomotopySummary summary;
    ceres_gait::SolveHomotopy(options, problem.get(), &summary);
    run.wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    run.cpu_s = cpu_seconds();
    run.figures = HomotopyFigures(summary);
    run.solution = problem->trajectory();
    return run;
  }
#ifdef CERES_GAIT_HAVE_IPOPT
  ceres_gait::IpoptPeerOptions options;
  options.exact_hessian = FLAGS_ipopt_hessian == "exact";
  options.hessian_differences = c.spec.homotopy.hessian_differences;
  options.own_block_hessians = c.spec.homotopy.dynamics_hessian == "own";
  ceres_gait::IpoptPeerSummary summary;
  ceres_gait::SolveWithIpopt(options, problem.get(), &summary);
  run.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  run.cpu_s = cpu_seconds();
  run.figures.usable = summary.usable;
  run.figures.cost = summary.objective;
  run.figures.max_violation = summary.max_violation;
  run.figures.stages = summary.stages;
  run.figures.iterations = summary.iterations;
  run.figures.jacobian_evaluations = summary.jacobian_evaluations;
  run.figures.callbacks_s = summary.evaluation_time_s;
  run.figures.message = summary.message;
  run.figures.hessian = !options.exact_hessian ? "limited_memory"
                        : options.hessian_differences == "forward"
                            ? "exact_fd_fwd"
                            : "exact_fd";
  run.solution = problem->trajectory();
#endif
  return run;
}

// A NaN as JSON null and back (nlohmann writes NaN as null).
double NumberOrNan(const nlohmann::json& value) {
  return value.is_number() ? value.get<double>() : NAN;
}

// SolveOnce under --time_limit, in a child process (CallWithTimeLimit): the
// figures come back as JSON, without the solution (so no --cross_starts).
Run SolveWithinTimeLimit(const Case& c) {
  if (!(FLAGS_time_limit > 0.0)) return SolveOnce(c);
  const auto figures_json = [&c]() {
    const Run run = SolveOnce(c);
    const Figures& f = run.figures;
    return nlohmann::json{{"wall_s", run.wall_s},
                          {"cpu_s", run.cpu_s},
                          {"usable", f.usable},
                          {"cost", f.cost},
                          {"max_violation", f.max_violation},
                          {"stages", f.stages},
                          {"iterations", f.iterations},
                          {"jacobian_evaluations", f.jacobian_evaluations},
                          {"residual_s", f.residual_s},
                          {"jacobian_s", f.jacobian_s},
                          {"linear_solver_s", f.linear_solver_s},
                          {"preprocessor_s", f.preprocessor_s},
                          {"callbacks_s", f.callbacks_s},
                          {"evaluation_s", f.evaluation_s},
                          {"hessian_s", f.hessian_s},
                          {"factorization_s", f.factorization_s},
                          {"line_search_s", f.line_search_s},
                          {"kkt_error", f.kkt_error},
                          {"factorizations", f.factorizations},
                          {"hessian", f.hessian},
                          {"continuation", f.continuation},
                          {"continuation", f.continuation},
                          {"message", f.message}}
        .dump();
  };
  std::string output;
  double elapsed_s = 0.0;
  const ceres_gait::TimeLimitedOutcome outcome = ceres_gait::CallWithTimeLimit(
      figures_json, FLAGS_time_limit, &output, &elapsed_s);
  Run run;
  run.wall_s = elapsed_s;
  Figures& f = run.figures;
  if (outcome == ceres_gait::TimeLimitedOutcome::kTimedOut) {
    f.stopped = true;
    f.message =
        "stopped at the time limit (" + ShowNumber(FLAGS_time_limit) + " s)";
    return run;
  }
  if (outcome == ceres_gait::TimeLimitedOutcome::kFailed) {
    f.message = "the solve's process failed: " + output;
    return run;
  }
  try {
    const nlohmann::json j = nlohmann::json::parse(output);
    run.wall_s = j.at("wall_s").get<double>();
    run.cpu_s = j.at("cpu_s").get<double>();
    f.usable = j.at("usable").get<bool>();
    f.cost = NumberOrNan(j.at("cost"));
    f.max_violation = NumberOrNan(j.at("max_violation"));
    f.stages = j.at("stages").get<int>();
    f.iterations = j.at("iterations").get<int>();
    f.jacobian_evaluations = j.at("jacobian_evaluations").get<int>();
    f.residual_s = NumberOrNan(j.at("residual_s"));
    f.jacobian_s = NumberOrNan(j.at("jacobian_s"));
    f.linear_solver_s = NumberOrNan(j.at("linear_solver_s"));
    f.preprocessor_s = NumberOrNan(j.at("preprocessor_s"));
    f.callbacks_s = NumberOrNan(j.at("callbacks_s"));
    f.evaluation_s = NumberOrNan(j.at("evaluation_s"));
    f.hessian_s = NumberOrNan(j.at("hessian_s"));
    f.factorization_s = NumberOrNan(j.at("factorization_s"));
    f.line_search_s = NumberOrNan(j.at("line_search_s"));
    f.kkt_error = NumberOrNan(j.at("kkt_error"));
    f.factorizations = j.at("factorizations").get<int>();
    f.hessian = j.at("hessian").get<std::string>();
    f.continuation = j.at("continuation").get<std::string>();
    f.message = j.at("message").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    f.message = std::string("the solve's figures are unreadable: ") + e.what();
  }
  return run;
}

// Solves the case `repetitions` times (fewer when one is stopped at
// --time_limit: the others would be too).
Row Measure(const Case& c, int repetitions) {
  Row row;
  row.solver = c.label.empty() ? c.solver : c.label;
  row.scheme = c.spec.scheme;
  row.speed = c.spec.half_stride ? c.spec.speed : 0.0;
  row.h = c.spec.h;
  row.knots = c.spec.knots;
  row.repetitions = repetitions;
  std::vector<Run> runs;
  for (int r = 0; r < repetitions; ++r) {
    Case seeded = c;
    if (FLAGS_seeds && c.start == nullptr) seeded.spec.seed = r;
    runs.push_back(SolveWithinTimeLimit(seeded));
    const Run& run = runs.back();
    if (run.figures.usable) {
      ++row.num_usable;
      row.usable_costs.push_back(run.figures.cost);
    }
    std::fprintf(stderr,
                 "  %-20s %-17s v=%-5g N=%-5d run %d/%d: %8.3f s, %s%s\n",
                 row.solver.c_str(),
                 ceres_gait::ToString(row.scheme),
                 row.speed,
                 row.knots,
                 r + 1,
                 repetitions,
                 run.wall_s,
                 run.figures.usable ? "usable" : "NOT usable: ",
                 run.figures.usable ? "" : run.figures.message.c_str());
    if (run.figures.stopped) {
      row.repetitions = r + 1;
      break;
    }
  }
  std::vector<int> order(runs.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&runs](int a, int b) {
    return runs[a].wall_s < runs[b].wall_s;
  });
  row.min_s = runs[order.front()].wall_s;
  row.max_s = runs[order.back()].wall_s;
  const Run& median = runs[order[(order.size() - 1) / 2]];
  row.median = median.figures;
  row.median_s = median.wall_s;
  row.median_cpu_s = median.cpu_s;
  row.solution = median.solution;
  return row;
}

// Each solver started from the other's solution of the same case and from
// its own (one run each), over an epsilon schedule from --cross_starts down
// to the problem's final relaxation, without mesh continuation. The case's
// rows are rows[first_row...]. Empty unless both solvers ran.
std::vector<Row> CrossStarts(const ceres_gait::ProblemSpec& point,
                             const std::vector<Row>& rows,
                             size_t first_row) {
  const Row* ceres = nullptr;
  const Row* ipopt = nullptr;
  for (size_t i = first_row; i < rows.size(); ++i) {
    if (rows[i].solver == "ceres_gait") ceres = &rows[i];
    if (rows[i].solver == "ipopt") ipopt = &rows[i];
  }
  std::vector<Row> cross;
  if (ceres == nullptr || ipopt == nullptr) return cross;
  ceres_gait::ProblemSpec spec = point;
  spec.homotopy.initial_relaxation =
      std::max(FLAGS_cross_starts, spec.homotopy.final_relaxation);
  spec.homotopy.mesh_continuation_knots = 0;
  // The restarts from the solver's own solution are the controls: they show
  // how far a restart alone moves a point that the solver already accepted.
  const std::vector<Case> cases = {
      {"ceres_gait", spec, "ceres_gait<ipopt", &ipopt->solution},
      {"ipopt", spec, "ipopt<ceres_gait", &ceres->solution},
      {"ceres_gait", spec, "ceres_gait<ceres_gait", &ceres->solution},
      {"ipopt", spec, "ipopt<ipopt", &ipopt->solution},
  };
  for (const Case& c : cases) cross.push_back(Measure(c, 1));
  return cross;
}

// The lowest and the median (lower middle) cost over the usable runs; NaN
// when none was usable.
double BestCost(const Row& row) {
  if (row.usable_costs.empty()) return NAN;
  return *std::min_element(row.usable_costs.begin(), row.usable_costs.end());
}

double MedianCost(const Row& row) {
  if (row.usable_costs.empty()) return NAN;
  std::vector<double> costs = row.usable_costs;
  std::sort(costs.begin(), costs.end());
  return costs[(costs.size() - 1) / 2];
}

std::string SecondsAndPercent(double seconds, double wall) {
  if (!std::isfinite(seconds)) return "-";
  char text[64];
  std::snprintf(text,
                sizeof(text),
                "%8.3f (%4.1f%%)",
                seconds,
                wall > 0.0 ? 100.0 * seconds / wall : 0.0);
  return text;
}

// `value` in the printf `format`, or "-" where it is NaN (a solve stopped at
// --time_limit has no cost, violation or time per iteration).
std::string FormattedOrDash(const char* format, double value) {
  if (!std::isfinite(value)) return "-";
  char text[32];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

// The table is printed row by row as the cases finish, so that an interrupted
// run keeps the rows it has measured.
void PrintHeader(int repetitions, int num_threads) {
  std::printf(
      "\n%s: wall time of the solve over %d repetition(s), %d thread(s) "
      "(Ceres, and the NLP's Hessian for ceres_gait and ipopt alike), IPOPT "
      "Hessian %s; time split of the median run [s (%% of its wall "
      "time)]\n\n",
      FLAGS_problem.c_str(),
      repetitions,
      num_threads,
      FLAGS_ipopt_hessian.c_str());
  std::printf(
      "%-20s %-17s %5s %9s %5s %6s %6s %6s %6s %9s %9s %9s %11s %8s %16s %16s "
      "%16s %16s %8s %14s %5s %8s\n",
      "solver",
      "scheme",
      "speed",
      "h",
      "knots",
      "usable",
      "stages",
      "iters",
      "jac",
      "median_s",
      "min_s",
      "max_s",
      "cost",
      "viol",
      "residual",
      "jacobian",
      "linear_solver",
      "preprocessor",
      "ms/iter",
      "hessian",
      "cont",
      "cpu_s");
  std::fflush(stdout);
}

void PrintRow(const Row& row) {
  const Figures& f = row.median;
  const std::string usable = row.usable()
                                 ? "yes"
                                 : std::to_string(row.num_usable) + "/" +
                                       std::to_string(row.repetitions);
  std::printf(
      "%-20s %-17s %5g %9.3g %5d %6s %6d %6d %6d %9.3f %9.3f %9.3f %11s "
      "%8s %16s %16s %16s %16s %8s %14s %5s %8.3f\n",
      row.solver.c_str(),
      ceres_gait::ToString(row.scheme),
      row.speed,
      row.h,
      row.knots,
      usable.c_str(),
      f.stages,
      f.iterations,
      f.jacobian_evaluations,
      row.median_s,
      row.min_s,
      row.max_s,
      FormattedOrDash("%.5g", f.cost).c_str(),
      FormattedOrDash("%.1e", f.max_violation).c_str(),
      SecondsAndPercent(f.residual_s, row.median_s).c_str(),
      SecondsAndPercent(f.jacobian_s, row.median_s).c_str(),
      SecondsAndPercent(f.linear_solver_s, row.median_s).c_str(),
      SecondsAndPercent(f.preprocessor_s, row.median_s).c_str(),
      FormattedOrDash("%.3f", row.ms_per_iteration()).c_str(),
      f.hessian.empty() ? "-" : f.hessian.c_str(),
      f.continuation.c_str(),
      row.median_cpu_s);
  if (f.stopped) {
    std::printf("       (stopped at the time limit: more than %s s)\n",
                ShowNumber(FLAGS_time_limit).c_str());
  }
  if (std::isfinite(f.callbacks_s)) {
    std::printf("       (IPOPT callbacks: %s of the median run)\n",
                SecondsAndPercent(f.callbacks_s, row.median_s).c_str());
  }
  if (std::isfinite(f.hessian_s)) {
    std::printf(
        "       (interior point: evaluation %s, Hessian %s, factorization "
        "%s in %d (%.2f ms each), line search %s; KKT error %s)\n",
        SecondsAndPercent(f.evaluation_s, row.median_s).c_str(),
        SecondsAndPercent(f.hessian_s, row.median_s).c_str(),
        SecondsAndPercent(f.factorization_s, row.median_s).c_str(),
        f.factorizations,
        f.factorizations > 0 ? 1e3 * f.factorization_s / f.factorizations : 0.0,
        SecondsAndPercent(f.line_search_s, row.median_s).c_str(),
        FormattedOrDash("%.1e", f.kkt_error).c_str());
  }
  if (FLAGS_seeds && row.repetitions > 1) {
    std::string costs;
    for (double cost : row.usable_costs) {
      char text[32];
      std::snprintf(text, sizeof(text), " %.5g", cost);
      costs += text;
    }
    std::printf(
        "       (seeds 0-%d: %d usable, cost best %.5g, median %.5g;%s)\n",
        row.repetitions - 1,
        row.num_usable,
        BestCost(row),
        MedianCost(row),
        costs.c_str());
  }
  std::fflush(stdout);
}

struct Fit {
  int points = 0;
  double exponent = NAN;
  double r_squared = NAN;
};

// Least squares of log(y) on log(x) over the points with x, y > 0.
Fit FitPowerLaw(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> lx, ly;
  for (size_t i = 0; i < x.size(); ++i) {
    if (x[i] > 0.0 && y[i] > 0.0 && std::isfinite(y[i])) {
      lx.push_back(std::log(x[i]));
      ly.push_back(std::log(y[i]));
    }
  }
  Fit fit;
  fit.points = static_cast<int>(lx.size());
  if (fit.points < 2) return fit;
  double mx = 0.0, my = 0.0;
  for (int i = 0; i < fit.points; ++i) {
    mx += lx[i];
    my += ly[i];
  }
  mx /= fit.points;
  my /= fit.points;
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (int i = 0; i < fit.points; ++i) {
    sxx += (lx[i] - mx) * (lx[i] - mx);
    sxy += (lx[i] - mx) * (ly[i] - my);
    syy += (ly[i] - my) * (ly[i] - my);
  }
  if (!(sxx > 0.0)) return fit;  // all points at the same N
  fit.exponent = sxy / sxx;
  fit.r_squared = syy > 0.0 ? sxy * sxy / (sxx * syy) : 1.0;
  return fit;
}

std::string ShowFit(const Fit& fit) {
  if (!std::isfinite(fit.exponent)) return "n/a (needs two or more N)";
  char text[64];
  std::snprintf(
      text, sizeof(text), "p = %.2f (R^2 = %.3f)", fit.exponent, fit.r_squared);
  return text;
}

// Per (solver, speed, scheme): the power laws, and how much the time per knot
// grew from the smallest to the largest N.
void PrintFits(const std::vector<Row>& rows) {
  std::printf(
      "\nScaling with the number of knots N (least squares on log "
      "time vs log N; growth = (time/N at the largest N) / (time/N at the "
      "smallest)):\n");
  std::vector<const Row*> seen;
  for (const Row& first : rows) {
    const bool done =
        std::any_of(seen.begin(), seen.end(), [&first](const Row* other) {
          return other->solver == first.solver &&
                 other->scheme == first.scheme && other->speed == first.speed;
        });
    if (done) continue;
    seen.push_back(&first);
    std::vector<double> knots, time, time_per_iteration;
    const Row* smallest = nullptr;
    const Row* largest = nullptr;
    int num_unusable = 0;
    for (const Row& row : rows) {
      if (row.solver != first.solver || row.scheme != first.scheme ||
          row.speed != first.speed || row.median.stopped) {
        continue;
      }
      knots.push_back(row.knots);
      time.push_back(row.median_s);
      time_per_iteration.push_back(row.ms_per_iteration());
      if (!row.usable()) ++num_unusable;
      if (smallest == nullptr || row.knots < smallest->knots) smallest = &row;
      if (largest == nullptr || row.knots > largest->knots) largest = &row;
    }
    if (smallest == nullptr) continue;  // every row stopped at --time_limit
    char growth[96] = "time/N: one N only";
    if (largest->knots > smallest->knots) {
      std::snprintf(growth,
                    sizeof(growth),
                    "time/N grew %.2fx from N = %d to %d",
                    (largest->median_s / largest->knots) /
                        (smallest->median_s / smallest->knots),
                    smallest->knots,
                    largest->knots);
    }
    std::printf(
        "  %-20s %-17s v=%-5g time ~ N^%s; time/iteration ~ N^%s; "
        "%s  [%zu rows%s]\n",
        first.solver.c_str(),
        ceres_gait::ToString(first.scheme),
        first.speed,
        ShowFit(FitPowerLaw(knots, time)).c_str(),
        ShowFit(FitPowerLaw(knots, time_per_iteration)).c_str(),
        growth,
        knots.size(),
        num_unusable > 0 ? (", " + std::to_string(num_unusable) +
                            " of them not usable in every run")
                               .c_str()
                         : "");
  }
}

// The second solver's time over the first's (IPOPT's over Ceres's). A solve
// stopped at --time_limit took longer than its time, so the ratio is a
// bound: "> r" when only the second stopped, "< r" when only the first did,
// "-" when both did.
std::string ShowTimeRatio(const Row& first, const Row& second) {
  if (first.median.stopped && second.median.stopped) return "-";
  char text[32];
  std::snprintf(text,
                sizeof(text),
                "%s%.2f",
                second.median.stopped  ? "> "
                : first.median.stopped ? "< "
                                       : "",
                second.median_s / first.median_s);
  return text;
}

// (ceres - ipopt) / |ipopt| in percent, or "-" where either has no cost (a
// stopped or failed solve).
std::string ShowCostDifference(double ceres_cost, double ipopt_cost) {
  return FormattedOrDash(
      "%+.2f%%", 100.0 * (ceres_cost - ipopt_cost) / std::abs(ipopt_cost));
}

// Where solvers `a` and `b` ran the same case: b's time over a's, and the
// cost difference relative to b's.
void PrintComparison(const std::vector<Row>& rows,
                     const std::string& a,
                     const std::string& b) {
  bool printed_header = false;
  for (const Row& first : rows) {
    if (first.solver != a) continue;
    for (const Row& second : rows) {
      if (second.solver != b || !second.SameCaseAs(first)) continue;
      if (!printed_header) {
        std::printf(
            "\n%s against %s on the same case (time ratio > 1: %s faster; "
            "cost difference (%s - %s) / %s of the median runs, and of the "
            "best usable runs; STOPPED: at --time_limit, so its time is a "
            "lower bound):\n",
            a.c_str(),
            b.c_str(),
            a.c_str(),
            a.c_str(),
            b.c_str(),
            b.c_str());
        const std::string a_s = a + "_s", b_s = b + "_s", ratio = b + "/" + a;
        std::printf("  %-17s %5s %6s %8s %8s %12s %10s %10s %7s %7s\n",
                    "scheme",
                    "speed",
                    "knots",
                    a_s.c_str(),
                    b_s.c_str(),
                    ratio.c_str(),
                    "cost_diff",
                    "best_diff",
                    a.c_str(),
                    b.c_str());
        printed_header = true;
      }
      std::printf(
          "  %-17s %5g %6d %8.3f %8.3f %12s %10s %10s %7s %7s\n",
          ceres_gait::ToString(first.scheme),
          first.speed,
          first.knots,
          first.median_s,
          second.median_s,
          ShowTimeRatio(first, second).c_str(),
          ShowCostDifference(first.median.cost, second.median.cost).c_str(),
          ShowCostDifference(BestCost(first), BestCost(second)).c_str(),
          first.median.stopped ? "STOPPED"
          : first.usable()     ? "usable"
                               : "NOT",
          second.median.stopped ? "STOPPED"
          : second.usable()     ? "usable"
                                : "NOT");
    }
  }
}

nlohmann::json Number(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json();
}

// The rows as a JSON list of records: {problem, speed, scheme, knots, h,
// solver, time_s (median), cpu_s (the median run's CPU time), time_min_s,
// time_max_s, usable (every
// repetition), cost, max_violation, stages, iterations,
// jacobian_evaluations, residual_s, jacobian_s, linear_solver_s,
// preprocessor_s, callbacks_s, evaluation_s, hessian_s, factorization_s,
// line_search_s, kkt_error, hessian, usable_costs (the cost of every usable
// repetition)}; the figures are those of the median run, the
// Ceres time split null for the others, callbacks_s (IPOPT's time in its
// callbacks) null for the others, the interior point's split and KKT error
// null but for ceres_gait.
bool WriteJson(const std::string& path,
               const std::vector<Row>& rows,
               std::string* error) {
  nlohmann::json records = nlohmann::json::array();
  for (const Row& row : rows) {
    const Figures& f = row.median;
    records.push_back({
        {"problem", FLAGS_problem.c_str()},
        {"speed", row.speed},
        {"scheme", ceres_gait::ToString(row.scheme)},
        {"knots", row.knots},
        {"h", row.h},
        {"solver", row.solver},
        {"time_s", row.median_s},
        {"cpu_s", row.median_cpu_s},
        {"time_min_s", row.min_s},
        {"time_max_s", row.max_s},
        {"usable", row.usable()},
        {"cost", Number(f.cost)},
        {"max_violation", Number(f.max_violation)},
        {"stages", f.stages},
        {"iterations", f.iterations},
        {"jacobian_evaluations", f.jacobian_evaluations},
        {"residual_s", Number(f.residual_s)},
        {"jacobian_s", Number(f.jacobian_s)},
        {"linear_solver_s", Number(f.linear_solver_s)},
        {"preprocessor_s", Number(f.preprocessor_s)},
        {"callbacks_s", Number(f.callbacks_s)},
        {"evaluation_s", Number(f.evaluation_s)},
        {"hessian_s", Number(f.hessian_s)},
        {"factorization_s", Number(f.factorization_s)},
        {"line_search_s", Number(f.line_search_s)},
        {"kkt_error", Number(f.kkt_error)},
        {"factorizations", f.factorizations},
        {"hessian", f.hessian},
        {"usable_costs", row.usable_costs},
        {"stopped_at_time_limit", f.stopped},
    });
  }
  std::ofstream out(path);
  out << records.dump(2) << "\n";
  out.close();
  if (!out) {
    *error = "cannot write " + path;
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  gflags::SetUsageMessage("ceres_gait_bench [flags]; see --help");
  CheckArguments(argc, argv);
  gflags::ParseCommandLineFlags(&argc, &argv, /*remove_flags=*/true);
  if (argc > 1)
    UsageError(std::string("unexpected argument '") + argv[1] + "'");

  if (FLAGS_repetitions < 1) {
    UsageError("--repetitions=" + std::to_string(FLAGS_repetitions) +
               ": must be >= 1");
  }
  if (FLAGS_num_threads < 0) {
    UsageError("--num_threads=" + std::to_string(FLAGS_num_threads) +
               ": must be >= 1 (0: the problem's)");
  }
  if (FLAGS_ipopt_hessian != "limited_memory" &&
      FLAGS_ipopt_hessian != "exact") {
    UsageError("--ipopt_hessian=" + FLAGS_ipopt_hessian +
               ": must be limited_memory or exact");
  }
  if (FLAGS_hessian_differences != "central" &&
      FLAGS_hessian_differences != "forward") {
    UsageError("--hessian_differences=" + FLAGS_hessian_differences +
               ": must be central or forward");
  }
  if (!(FLAGS_cross_starts >= 0.0)) {
    UsageError("--cross_starts=" + std::to_string(FLAGS_cross_starts) +
               ": must be >= 0");
  }
  if (!FLAGS_knots.empty() && !FLAGS_time_steps.empty()) {
    UsageError("--knots and --time_steps: give one of them");
  }
  if (!(FLAGS_time_limit >= 0.0)) {
    UsageError("--time_limit=" + std::to_string(FLAGS_time_limit) +
               ": must be >= 0 (0: no limit)");
  }
  if (FLAGS_time_limit > 0.0 && FLAGS_cross_starts > 0.0) {
    UsageError(
        "--time_limit and --cross_starts: the cross starts need the "
        "solutions, which a time-limited solve does not bring back");
  }
  const std::vector<std::string> solvers = Solvers();
  const std::vector<ceres_gait::Scheme> schemes = Schemes();

  ceres_gait::ProblemSpec spec;
  std::string error;
  if (!ceres_gait::LoadProblem(FLAGS_problem.c_str(), &spec, &error)) {
    std::cerr << "ceres_gait_bench: " << error << "\n";
    return 1;
  }
  ApplySolverFlags(&spec.homotopy);
  if (std::find(solvers.begin(), solvers.end(), "ipopt") != solvers.end() &&
      spec.homotopy.mesh_continuation_knots > 0) {
    // Every solver gets the same continuation, and IPOPT has none.
    spec.homotopy.mesh_continuation_knots = 0;
    std::printf(
        "(IPOPT is among the solvers: every solver runs without mesh "
        "continuation)\n");
  }

  std::vector<double> speeds = {spec.speed};
  if (!FLAGS_speeds.empty()) {
    if (!spec.half_stride) {
      UsageError("--speeds: " + FLAGS_problem + " is not a half-stride gait");
    }
    speeds = PositiveNumbers("speeds", FLAGS_speeds);
  }
  std::vector<int> knot_counts;
  std::vector<double> steps;
  if (!FLAGS_time_steps.empty()) {
    steps = TimeSteps(spec.duration);
  } else if (!FLAGS_knots.empty()) {
    knot_counts = KnotCounts(FLAGS_knots);
  } else if (!DefaultKnots(FLAGS_problem).empty()) {
    knot_counts = KnotCounts(DefaultKnots(FLAGS_problem));
  } else {
    FLAGS_time_steps = "0.1,0.05,0.02,0.01,0.005,0.002";
    steps = TimeSteps(spec.duration);
  }

  PrintHeader(FLAGS_repetitions, spec.homotopy.num_threads);
  std::vector<Row> rows;
  for (double speed : speeds) {
    for (ceres_gait::Scheme scheme : schemes) {
      ceres_gait::ProblemSpec scheme_spec = spec;
      scheme_spec.speed = speed;
      scheme_spec.scheme = scheme;
      std::vector<ceres_gait::ProblemSpec> grid;
      for (int knots : knot_counts) {
        ceres_gait::ProblemSpec knot_spec = scheme_spec;
        ceres_gait::SetKnots(knots, &knot_spec);
        grid.push_back(knot_spec);
      }
      for (double h : steps) {
        ceres_gait::ProblemSpec step_spec = scheme_spec;
        if (!ceres_gait::SetTimeStep(h, &step_spec, &error)) UsageError(error);
        grid.push_back(step_spec);
      }
      // The solvers stopped at --time_limit on a smaller grid of this
      // scheme and speed, and where.
      std::vector<std::pair<std::string, int>> stopped;
      for (const ceres_gait::ProblemSpec& point : grid) {
        const size_t first_row = rows.size();
        for (const std::string& solver : solvers) {
          const auto earlier = std::find_if(
              stopped.begin(), stopped.end(), [&solver](const auto& entry) {
                return entry.first == solver;
              });
          if (earlier != stopped.end()) {
            std::printf("%-20s %-17s %5g %9s %5d skipped: stopped at N = %d\n",
                        solver.c_str(),
                        ceres_gait::ToString(scheme),
                        point.half_stride ? point.speed : 0.0,
                        "",
                        point.knots,
                        earlier->second);
            continue;
          }
          rows.push_back(
              Measure({solver, point, "", nullptr}, FLAGS_repetitions));
          PrintRow(rows.back());
          if (rows.back().median.stopped) {
            stopped.emplace_back(solver, point.knots);
          }
        }
        if (FLAGS_cross_starts > 0.0) {
          const std::vector<Row> cross = CrossStarts(point, rows, first_row);
          for (const Row& row : cross) {
            rows.push_back(row);
            PrintRow(rows.back());
          }
        }
      }
    }
  }
  PrintFits(rows);
  PrintComparison(rows, "augmented_lagrangian", "ipopt");
  PrintComparison(rows, "ceres_gait", "ipopt");
  PrintComparison(rows, "ceres_gait", "augmented_lagrangian");

  if (!FLAGS_json.empty()) {
    if (!WriteJson(FLAGS_json, rows, &error)) {
      std::cerr << "ceres_gait_bench: " << error << "\n";
      return 1;
    }
    std::printf("\nWrote %zu rows to %s\n", rows.size(), FLAGS_json.c_str());
  }
  return 0;
}
