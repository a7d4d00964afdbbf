#include "ceres_gait/studies/passive_comparison.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "ceres_gait/analysis/passive_hopper_analytic.h"
#include "ceres_gait/homotopy/homotopy_solver.h"
#include "ceres_gait/io/atomic_file.h"
#include "ceres_gait/io/provenance.h"
#include "ceres_gait/io/result_writer.h"
#include "ceres_gait/models/model_parameters.h"
#include "ceres_gait/transcription/gait_problem.h"
#include "nlohmann/json.hpp"

namespace ceres_gait {
namespace {

std::string RunDirectory(Scheme scheme, double h) {
  std::ostringstream name;
  name << ToString(scheme) << "_h" << h;
  return name.str();
}

std::string AnalyticCsv(const PassiveHopperAnalytic& analytic, double spacing) {
  std::vector<double> times;
  const int count = static_cast<int>(std::ceil(analytic.duration() / spacing));
  for (int i = 0; i <= count; ++i) {
    times.push_back(std::min(i * spacing, analytic.duration()));
  }
  std::ostringstream csv;
  csv.precision(12);
  csv << "t,y,l,yd,ld,foot_gap,foot_velocity,lambda_y,energy,in_contact\n";
  const auto write = [&csv](const PassiveHopperState& s, double t) {
    csv << t << "," << s.y << "," << s.l << "," << s.yd << "," << s.ld << ","
        << s.foot_gap << "," << s.foot_velocity << "," << s.lambda_y << ","
        << s.energy << "," << (s.in_contact ? 1 : 0) << "\n";
  };
  size_t next_event = 0;
  const auto& events = analytic.events();
  for (double t : times) {
    // Both sides of every event that lies before t.
    while (next_event < events.size() && events[next_event].t <= t) {
      const double te = events[next_event].t;
      write(analytic.StateBefore(te), te);
      write(analytic.StateAt(te), te);
      ++next_event;
    }
    write(analytic.StateAt(t), t);
  }
  return csv.str();
}

}  // namespace

bool RunPassiveComparison(const PassiveComparisonOptions& options,
                          std::vector<PassiveComparisonRun>* runs,
                          std::string* error) {
  const ProblemSpec& base = options.problem;
  Hopper1DParameters parameters;
  if (base.model != Hopper1D::Name() ||
      !ApplyParameterMap(base.model_parameters, &parameters, error)) {
    *error = "compare: the problem must use model hopper1d";
    return false;
  }
  if (base.initial_q.count("y") == 0) {
    *error = "compare: initial_state.q.y is needed for the analytic solution";
    return false;
  }
  PassiveHopperAnalytic analytic;
  if (!PassiveHopperAnalytic::Create(parameters,
                                     base.initial_q.at("y"),
                                     base.duration,
                                     &analytic,
                                     error)) {
    *error = "compare: " + *error;
    return false;
  }
  std::vector<ProblemSpec> specs;
  for (Scheme scheme : options.schemes) {
    for (double h : options.time_steps) {
      ProblemSpec spec = base;
      spec.scheme = scheme;
      if (!SetTimeStep(h, &spec, error)) {
        *error = "compare: " + *error;
        return false;
      }
      specs.push_back(spec);
    }
  }

  runs->clear();
  nlohmann::json entries = nlohmann::json::array();
  for (const ProblemSpec& spec : specs) {
    std::unique_ptr<GaitProblem> problem;
    if (!BuildGaitProblem(spec, nullptr, &problem, error)) return false;
    HomotopyOptions homotopy = spec.homotopy;
    homotopy.verbosity = options.verbosity;
    HomotopySummary summary;
    SolveHomotopy(homotopy, problem.get(), &summary);

    PassiveComparisonRun run;
    run.scheme = spec.scheme;
    run.h = spec.h;
    run.knots = spec.knots;
    run.directory = RunDirectory(spec.scheme, spec.h);
    run.usable = summary.IsSolutionUsable();
    run.message = summary.message;
    run.stages = static_cast<int>(summary.stages.size());
    run.ceres_iterations = summary.total_ceres_iterations;
    run.solve_time_s = summary.total_time_in_seconds;
    const Trajectory& trajectory = problem->trajectory();
    const std::vector<double> energies = problem->Energies();
    const double e0 = energies[0];
    const int report_knot = std::min(
        spec.knots - 1,
        static_cast<int>(std::round(options.energy_report_time / spec.h)));
    run.energy_ratio = energies[report_knot] / e0;
    run.analytic_energy_ratio =
        analytic.StateAt(trajectory.time(report_knot)).energy /
        analytic.StateAt(0.0).energy;
    run.min_energy_ratio = run.max_energy_ratio = 1.0;
    for (int k = 0; k < spec.knots; ++k) {
      const PassiveHopperState exact = analytic.StateAt(trajectory.time(k));
      run.max_height_error = std::max(run.max_height_error,
                                      std::abs(trajectory.q(k)[0] - exact.y));
      run.max_energy_error = std::max(
          run.max_energy_error, std::abs(energies[k] - exact.energy) / e0);
      run.min_energy_ratio = std::min(run.min_energy_ratio, energies[k] / e0);
      run.max_energy_ratio = std::max(run.max_energy_ratio, energies[k] / e0);
    }
    if (!WriteResult(*problem,
                     summary,
                     options.output_dir + "/" + run.directory,
                     error)) {
      return false;
    }
    entries.push_back({{"scheme", ToString(run.scheme)},
                       {"h", run.h},
                       {"knots", run.knots},
                       {"directory", run.directory},
                       {"usable", run.usable},
                       {"message", run.message},
                       {"stages", run.stages},
                       {"ceres_iterations", run.ceres_iterations},
                       {"solve_time_s", run.solve_time_s},
                       {"max_height_error", run.max_height_error},
                       {"energy_report_time", options.energy_report_time},
                       {"energy_ratio", run.energy_ratio},
                       {"analytic_energy_ratio", run.analytic_energy_ratio},
                       {"max_energy_error", run.max_energy_error},
                       {"min_energy_ratio", run.min_energy_ratio},
                       {"max_energy_ratio", run.max_energy_ratio}});
    runs->push_back(run);
    if (options.verbosity > 0) {
      std::cerr << run.directory << ": " << summary.BriefReport() << "\n";
    }
  }
  nlohmann::json comparison = {{"problem", base.name},
                               {"duration", base.duration},
                               {"analytic_csv", "analytic.csv"},
                               {"runs", entries}};
  AddProvenance(&comparison);
  return WriteFileAtomically(options.output_dir + "/analytic.csv",
                             AnalyticCsv(analytic, options.analytic_spacing),
                             error) &&
         WriteFileAtomically(options.output_dir + "/comparison.json",
                             comparison.dump(1) + "\n",
                             error);
}

std::string PassiveComparisonTable(
    const std::vector<PassiveComparisonRun>& runs, double energy_report_time) {
  std::ostringstream table;
  char line[256];
  std::snprintf(line,
                sizeof(line),
                "%-18s %5s %5s %-6s %6s %6s %8s %11s %9s %9s %11s %9s\n",
                "scheme",
                "h",
                "knots",
                "usable",
                "stages",
                "iters",
                "time_s",
                "max|y-y_a|",
                "E/E0",
                "E_a/E0",
                "max|E-E_a|",
                "max E/E0");
  table << line;
  for (const PassiveComparisonRun& run : runs) {
    std::snprintf(line,
                  sizeof(line),
                  "%-18s %5.3g %5d %-6s %6d %6d %8.3f %11.2e %9.4f %9.4f "
                  "%11.4f %9.4f\n",
                  ToString(run.scheme),
                  run.h,
                  run.knots,
                  run.usable ? "yes" : "NO",
                  run.stages,
                  run.ceres_iterations,
                  run.solve_time_s,
                  run.max_height_error,
                  run.energy_ratio,
                  run.analytic_energy_ratio,
                  run.max_energy_error,
                  run.max_energy_ratio);
    table << line;
  }
  std::snprintf(line,
                sizeof(line),
                "E/E0 and E_a/E0: energy at t = %g relative to t = 0 (solve, "
                "analytic); max|E-E_a| relative to E0, over all knots.\n",
                energy_report_time);
  table << line;
  return table.str();
}

}  // namespace ceres_gait
