// ceres_gait_bench: how the solve time of a contact-implicit simulation grows
// with the number of knots.
//
// What it measures. The built-in problem "hopper_passive" (the passive 1D
// hopper dropped from y = 1.3, duration T = 6) is transcribed and solved with
// SolveHomotopy for every (scheme, h) of the grid, by default both schemes
// (backward_euler, partial_trapezoid) and h in {0.1, 0.05, 0.02, 0.01, 0.005,
// 0.002}, i.e. N = round(T/h) + 1 = 61 ... 3001 knots. Each case is run
// --repetitions times; the problem is rebuilt before every run so that every
// run starts from the same (default) initial guess. Only SolveHomotopy is
// timed (wall clock, std::chrono::steady_clock); building the problem is not.
//
// Output (stdout): one row per (scheme, h) with
//   usable      whether every repetition ended with a usable solution
//               (HomotopySummary::IsSolutionUsable), else "k/n" usable;
//   stages, iterations   homotopy stages and Ceres iterations of the median
//               run;
//   median, min, max     wall time of the whole solve [s] over repetitions
//               (for an even count, the median is the lower middle run);
//   residual, Jacobian, linear solver, preprocessor   Ceres's time split of
//               the median run, summed over stages, in s and in % of its wall
//               time (the rest is minimizer and homotopy bookkeeping);
//   ms/iter     the median run's wall time per Ceres iteration.
// After the table, per scheme, the exponent p of time ~ N^p and of
// time-per-iteration ~ N^p, fitted by least squares on log time vs log N over
// the rows of that scheme (with the coefficient of determination R^2).
// Progress lines go to stderr. With --json=FILE the rows are also written as
// a JSON list of records (see WriteJson below).
//
// How to run it: a Release build, on an otherwise idle machine (the threads of
// --num_threads should have cores of their own):
//   build/bench/ceres_gait_bench [--repetitions=5]
//   build/bench/ceres_gait_bench --schemes=partial_trapezoid
//       --time_steps=0.1,0.01 --json=bench.json     (one line)
// Bad or unknown flags: a one-line error on stderr and exit code 2.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "ceres_gait/builtin_problems.h"
#include "ceres_gait/gait_problem.h"
#include "ceres_gait/problem_spec.h"
#include "ceres_gait/scheme.h"
#include "gflags/gflags.h"
#include "homotopy/homotopy_solver.h"
#include "nlohmann/json.hpp"

DEFINE_string(time_steps,
              "0.1,0.05,0.02,0.01,0.005,0.002",
              "Comma-separated time steps h; each must divide the duration "
              "T = 6 (knots = T/h + 1).");
DEFINE_string(schemes,
              "backward_euler,partial_trapezoid",
              "Comma-separated schemes: backward_euler, partial_trapezoid.");
DEFINE_int32(repetitions, 3, "Solves per (scheme, h), >= 1.");
DEFINE_string(problem,
              "hopper_passive",
              "Built-in problem to time (hopper_passive, hopper_hop, ...).");
DEFINE_string(knots,
              "",
              "Comma-separated knot counts; when given, replaces "
              "--time_steps: the duration is kept and h (and its bounds for "
              "a free step) scale with 1/(N-1).");
DEFINE_int32(num_threads,
             2,
             "HomotopyOptions::num_threads (Ceres threads), >= 1.");
DEFINE_string(json,
              "",
              "Optional: also write the rows to this file as a JSON list.");

namespace {

constexpr int kUsageError = 2;

const std::vector<std::string>& BenchFlags() {
  static const std::vector<std::string> flags = {"time_steps",
                                                 "schemes",
                                                 "problem",
                                                 "knots",
                                                 "repetitions",
                                                 "num_threads",
                                                 "json"};
  return flags;
}

[[noreturn]] void UsageError(const std::string& message) {
  std::cerr << "ceres_gait_bench: " << message << "\n";
  std::exit(kUsageError);
}

void PrintHelp() {
  std::cout << "ceres_gait_bench: solve time of " << FLAGS_problem.c_str()
            << " vs the number of knots, per scheme.\n"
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
    const std::string name = body.substr(0, equals);
    if (!IsBenchFlag(name)) {
      UsageError("unknown flag '" + arg + "' (see --help)");
    }
    std::string value;
    if (equals != std::string::npos) {
      value = body.substr(equals + 1);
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

std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) items.push_back(item);
  return items;
}

std::string Show(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::vector<double> TimeSteps(double duration) {
  std::vector<double> steps;
  for (const std::string& item : SplitCommas(FLAGS_time_steps)) {
    char* end = nullptr;
    const double h = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !(h > 0.0) || !std::isfinite(h)) {
      UsageError("--time_steps=" + FLAGS_time_steps + ": '" + item +
                 "' is not a time step > 0");
    }
    const double intervals = duration / h;
    const double rounded = std::round(intervals);
    if (rounded < 1.0 || std::abs(duration - h * rounded) > 1e-9 * duration) {
      UsageError("--time_steps: h = " + item + " does not divide the " +
                 "duration T = " + Show(duration));
    }
    steps.push_back(h);
  }
  if (steps.empty()) UsageError("--time_steps: no time steps given");
  return steps;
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

struct Run {
  double wall_s = 0.0;
  ceres_gait::HomotopySummary summary;
};

struct Row {
  ceres_gait::Scheme scheme;
  double h = 0.0;
  int knots = 0;
  int num_usable = 0;
  int repetitions = 0;
  double median_s = 0.0;
  double min_s = 0.0;
  double max_s = 0.0;
  Run median;  // the median run

  bool usable() const { return num_usable == repetitions; }
  double ms_per_iteration() const {
    const int iterations = median.summary.total_ceres_iterations;
    return iterations > 0 ? 1e3 * median_s / iterations : NAN;
  }
};

// Builds and solves `spec` once; exits with 1 if the problem cannot be built.
Run SolveOnce(const ceres_gait::ProblemSpec& spec) {
  std::unique_ptr<ceres_gait::GaitProblem> problem;
  std::string error;
  if (!ceres_gait::BuildGaitProblem(spec, nullptr, &problem, &error)) {
    std::cerr << "ceres_gait_bench: cannot build " << FLAGS_problem.c_str()
              << " (" << ceres_gait::ToString(spec.scheme) << ", h = " << spec.h
              << "): " << error << "\n";
    std::exit(1);
  }
  Run run;
  const auto start = std::chrono::steady_clock::now();
  ceres_gait::SolveHomotopy(spec.homotopy, problem.get(), &run.summary);
  const auto stop = std::chrono::steady_clock::now();
  run.wall_s = std::chrono::duration<double>(stop - start).count();
  return run;
}

// `spec` with `knots` knots over the same duration: h, h_min and h_max scale
// with (N0 - 1) / (N - 1).
ceres_gait::ProblemSpec WithKnots(ceres_gait::ProblemSpec spec, int knots) {
  const double scale = (spec.knots - 1.0) / (knots - 1.0);
  spec.knots = knots;
  spec.h *= scale;
  spec.h_min *= scale;
  spec.h_max *= scale;
  return spec;
}

// Solves `spec` (its scheme and grid already set) `repetitions` times.
Row Measure(const ceres_gait::ProblemSpec& spec, int repetitions) {
  const ceres_gait::Scheme scheme = spec.scheme;
  const double h = spec.h;
  Row row;
  row.scheme = scheme;
  row.h = h;
  row.knots = spec.knots;
  row.repetitions = repetitions;
  std::vector<Run> runs;
  for (int r = 0; r < repetitions; ++r) {
    runs.push_back(SolveOnce(spec));
    const Run& run = runs.back();
    if (run.summary.IsSolutionUsable()) ++row.num_usable;
    std::fprintf(stderr,
                 "  %-17s h=%-6g N=%-5d run %d/%d: %8.3f s, %s%s\n",
                 ceres_gait::ToString(scheme),
                 h,
                 spec.knots,
                 r + 1,
                 repetitions,
                 run.wall_s,
                 run.summary.IsSolutionUsable() ? "usable" : "NOT usable: ",
                 run.summary.IsSolutionUsable()
                     ? ""
                     : run.summary.BriefReport().c_str());
  }
  std::vector<int> order(runs.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&runs](int a, int b) {
    return runs[a].wall_s < runs[b].wall_s;
  });
  row.min_s = runs[order.front()].wall_s;
  row.max_s = runs[order.back()].wall_s;
  row.median = runs[order[(order.size() - 1) / 2]];
  row.median_s = row.median.wall_s;
  return row;
}

std::string SecondsAndPercent(double seconds, double wall) {
  char text[64];
  std::snprintf(text,
                sizeof(text),
                "%8.3f (%4.1f%%)",
                seconds,
                wall > 0.0 ? 100.0 * seconds / wall : 0.0);
  return text;
}

// The table is printed row by row as the cases finish, so that an interrupted
// run keeps the rows it has measured.
void PrintHeader(int repetitions, int num_threads) {
  std::printf(
      "\n%s: wall time of SolveHomotopy over %d repetition(s), %d thread(s); "
      "time split of the median run [s (%% of its wall time)]\n\n",
      FLAGS_problem.c_str(),
      repetitions,
      num_threads);
  std::printf("%-17s %6s %5s %6s %6s %6s %9s %9s %9s %16s %16s %16s %16s %8s\n",
              "scheme",
              "h",
              "knots",
              "usable",
              "stages",
              "iters",
              "median_s",
              "min_s",
              "max_s",
              "residual",
              "jacobian",
              "linear_solver",
              "preprocessor",
              "ms/iter");
  std::fflush(stdout);
}

void PrintRow(const Row& row) {
  {
    const ceres_gait::HomotopySummary& s = row.median.summary;
    const std::string usable = row.usable()
                                   ? "yes"
                                   : std::to_string(row.num_usable) + "/" +
                                         std::to_string(row.repetitions);
    std::printf(
        "%-17s %6g %5d %6s %6d %6d %9.3f %9.3f %9.3f %16s %16s %16s %16s "
        "%8.3f\n",
        ceres_gait::ToString(row.scheme),
        row.h,
        row.knots,
        usable.c_str(),
        static_cast<int>(s.stages.size()),
        s.total_ceres_iterations,
        row.median_s,
        row.min_s,
        row.max_s,
        SecondsAndPercent(s.residual_evaluation_time_in_seconds, row.median_s)
            .c_str(),
        SecondsAndPercent(s.jacobian_evaluation_time_in_seconds, row.median_s)
            .c_str(),
        SecondsAndPercent(s.linear_solver_time_in_seconds, row.median_s)
            .c_str(),
        SecondsAndPercent(s.preprocessor_time_in_seconds, row.median_s).c_str(),
        row.ms_per_iteration());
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

void PrintFits(const std::vector<Row>& rows,
               const std::vector<ceres_gait::Scheme>& schemes) {
  std::printf(
      "\nScaling with the number of knots N (least squares on log "
      "time vs log N):\n");
  std::vector<ceres_gait::Scheme> done;
  for (ceres_gait::Scheme scheme : schemes) {
    if (std::find(done.begin(), done.end(), scheme) != done.end()) continue;
    done.push_back(scheme);
    std::vector<double> knots, time, time_per_iteration;
    int num_unusable = 0;
    for (const Row& row : rows) {
      if (row.scheme != scheme) continue;
      knots.push_back(row.knots);
      time.push_back(row.median_s);
      time_per_iteration.push_back(row.ms_per_iteration());
      if (!row.usable()) ++num_unusable;
    }
    std::printf(
        "  %-17s time ~ N^p: %s;  time/iteration ~ N^p: %s  [%zu "
        "rows%s]\n",
        ceres_gait::ToString(scheme),
        ShowFit(FitPowerLaw(knots, time)).c_str(),
        ShowFit(FitPowerLaw(knots, time_per_iteration)).c_str(),
        knots.size(),
        num_unusable > 0 ? (", " + std::to_string(num_unusable) +
                            " of them not usable in every run")
                               .c_str()
                         : "");
  }
}

// The rows as a JSON list of records: {problem, scheme, h, knots, solver,
// time_s (median), time_min_s, time_max_s, usable (every repetition), stages,
// iterations, residual_s, jacobian_s, linear_solver_s, preprocessor_s}; the
// counts and the time split are those of the median run.
bool WriteJson(const std::string& path,
               const std::vector<Row>& rows,
               std::string* error) {
  nlohmann::json records = nlohmann::json::array();
  for (const Row& row : rows) {
    const ceres_gait::HomotopySummary& s = row.median.summary;
    records.push_back({
        {"problem", FLAGS_problem.c_str()},
        {"scheme", ceres_gait::ToString(row.scheme)},
        {"h", row.h},
        {"knots", row.knots},
        {"solver", "ceres"},
        {"time_s", row.median_s},
        {"time_min_s", row.min_s},
        {"time_max_s", row.max_s},
        {"usable", row.usable()},
        {"stages", static_cast<int>(s.stages.size())},
        {"iterations", s.total_ceres_iterations},
        {"residual_s", s.residual_evaluation_time_in_seconds},
        {"jacobian_s", s.jacobian_evaluation_time_in_seconds},
        {"linear_solver_s", s.linear_solver_time_in_seconds},
        {"preprocessor_s", s.preprocessor_time_in_seconds},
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
  if (FLAGS_num_threads < 1) {
    UsageError("--num_threads=" + std::to_string(FLAGS_num_threads) +
               ": must be >= 1");
  }

  ceres_gait::ProblemSpec spec;
  std::string error;
  if (!ceres_gait::LoadProblem(FLAGS_problem.c_str(), &spec, &error)) {
    std::cerr << "ceres_gait_bench: " << error << "\n";
    return 1;
  }
  spec.homotopy.num_threads = FLAGS_num_threads;
  spec.homotopy.verbosity = 0;
  std::vector<int> knot_counts;
  for (const std::string& item : SplitCommas(FLAGS_knots)) {
    char* end = nullptr;
    const long knots = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || knots < 2 || knots > 1000000) {
      UsageError("--knots=" + FLAGS_knots + ": '" + item +
                 "' is not a knot count >= 2");
    }
    knot_counts.push_back(static_cast<int>(knots));
  }
  const std::vector<double> steps =
      knot_counts.empty() ? TimeSteps(spec.duration) : std::vector<double>();
  const std::vector<ceres_gait::Scheme> schemes = Schemes();

  PrintHeader(FLAGS_repetitions, FLAGS_num_threads);
  std::vector<Row> rows;
  for (ceres_gait::Scheme scheme : schemes) {
    ceres_gait::ProblemSpec scheme_spec = spec;
    scheme_spec.scheme = scheme;
    std::vector<ceres_gait::ProblemSpec> grid;
    for (int knots : knot_counts) grid.push_back(WithKnots(scheme_spec, knots));
    for (double h : steps) {
      ceres_gait::ProblemSpec step_spec = scheme_spec;
      if (!ceres_gait::SetTimeStep(h, &step_spec, &error)) UsageError(error);
      grid.push_back(step_spec);
    }
    for (const ceres_gait::ProblemSpec& point : grid) {
      rows.push_back(Measure(point, FLAGS_repetitions));
      PrintRow(rows.back());
    }
  }
  PrintFits(rows, schemes);

  if (!FLAGS_json.empty()) {
    if (!WriteJson(FLAGS_json, rows, &error)) {
      std::cerr << "ceres_gait_bench: " << error << "\n";
      return 1;
    }
    std::printf("\nWrote %zu rows to %s\n", rows.size(), FLAGS_json.c_str());
  }
  return 0;
}
