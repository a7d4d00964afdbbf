// The passive-hopper comparison (paper section III-A, Figs. 2-3): the
// passive hopper problem solved with both schemes at several time steps, each
// against the analytic event solution
// (ceres_gait/analysis/passive_hopper_analytic.h).
//
// Writes into output_dir: one result directory per run
// (<scheme>_h<h>/result.json, trajectory.csv), analytic.csv (the analytic
// solution on a fine grid, both sides of every event) and comparison.json
// (one entry per run with the figures below), and returns the table rows.
#ifndef CERES_GAIT_STUDIES_PASSIVE_COMPARISON_H_
#define CERES_GAIT_STUDIES_PASSIVE_COMPARISON_H_

#include <string>
#include <vector>

#include "ceres_gait/transcription/problem_spec.h"

namespace ceres_gait {

struct PassiveComparisonOptions {
  // The problem (normally the built-in hopper_passive); its scheme and h are
  // replaced per run, its duration is kept.
  ProblemSpec problem;
  // Time steps to run; each must divide the duration.
  std::vector<double> time_steps = {0.5, 0.2, 0.1, 0.05, 0.02};
  std::vector<Scheme> schemes = {Scheme::kBackwardEuler,
                                 Scheme::kPartialTrapezoid};
  std::string output_dir = "out/hopper_passive_comparison";
  // Time at which the energy ratio of the table is read (the paper's Fig. 3
  // quotes the loss at about t = 2).
  double energy_report_time = 2.0;
  // Spacing of analytic.csv.
  double analytic_spacing = 1e-3;
  int verbosity = 0;
};

struct PassiveComparisonRun {
  Scheme scheme = Scheme::kBackwardEuler;
  double h = 0.0;
  int knots = 0;
  std::string directory;  // relative to output_dir
  bool usable = false;
  std::string message;
  int stages = 0;
  int ceres_iterations = 0;
  double solve_time_s = 0.0;
  // max over knots of |y_k - y_analytic(t_k)|
  double max_height_error = 0.0;
  // E(t)/E0 at the knot nearest energy_report_time, and the analytic value.
  double energy_ratio = 0.0;
  double analytic_energy_ratio = 0.0;
  // max over knots of |E_k - E_analytic(t_k)| / E0, and the range of E_k/E0.
  double max_energy_error = 0.0;
  double min_energy_ratio = 0.0;
  double max_energy_ratio = 0.0;
};

// Runs every (scheme, h) pair. Returns false with *error on input or I/O
// errors (before anything is written when the input is bad); a run that is
// not usable is reported in its row, not as an error.
bool RunPassiveComparison(const PassiveComparisonOptions& options,
                          std::vector<PassiveComparisonRun>* runs,
                          std::string* error);

// The table printed by `ceres_gait compare`.
std::string PassiveComparisonTable(
    const std::vector<PassiveComparisonRun>& runs, double energy_report_time);

}  // namespace ceres_gait

#endif  // CERES_GAIT_STUDIES_PASSIVE_COMPARISON_H_
