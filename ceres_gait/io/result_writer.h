// Writing a solve's result directory: result.json (settings, model, verdict,
// metrics, stage log and the trajectory) and trajectory.csv (one row per
// knot), both written atomically.
//
// result.json keys:
//   problem   the full problem spec (every setting used, see problem_spec.h)
//   model     name, parameters, coordinates, inputs, contact_forces (names of
//             the lambda columns), continuous_coordinates
//   scheme, knots, h, usable, message, failed_constraint
//   metrics   positive_work (exact max(., 0), recomputed from the
//             solution), cost_of_transport (null where undefined),
//             distance, stride_time, speed (half-stride problems),
//             max_dynamics_defect, max_boundary_defect, max_limit_violation,
//             max_complementarity_violation, solve_time_s, ceres_iterations,
//             homotopy_stages, backoffs, final_relaxation,
//             final_objective_change (all of the returned point)
//   gait      the gait analysis (ceres_gait/analysis/gait_analysis.h): label,
//             stride_time (full stride), double_support_fraction,
//             flight_fraction, duty_factors, max_humps, footfall_order
//             (the contact of each stance in the order they begin),
//             alternating, stances (contact,
//             start_time, duration, peak_force, humps) and contact_schedule
//             (one string per contact, '#' in contact on an interval)
//   start     the start that won; starts: every start tried (description,
//             scheme_path, usable, objective, time_s, gait)
//   stages    one object per homotopy stage (index, relaxation, penalty,
//             ceres_iterations, ceres_termination, objective,
//             gradient_max_norm of the stage's last iterate, the violations,
//             backed_off, time_s)
//   trajectory  arrays t, q, qd, tau, lambda, energy, one row per knot; the
//             columns of q/qd, tau and lambda follow model.coordinates,
//             model.inputs and model.contact_forces. tau and lambda of row k
//             act on (t_{k-1}, t_k]; row 0's tau acts on no interval and is
//             null, except in a periodic problem, where row 0 repeats the
//             last row's tau and lambda (its interval is the last one).
#ifndef CERES_GAIT_IO_RESULT_WRITER_H_
#define CERES_GAIT_IO_RESULT_WRITER_H_

#include <string>
#include <vector>

#include "ceres_gait/analysis/gait_analysis.h"
#include "ceres_gait/homotopy/homotopy_solver.h"
#include "ceres_gait/homotopy/multi_start.h"
#include "ceres_gait/transcription/gait_problem.h"

namespace ceres_gait {

// The text of result.json.
std::string ResultJson(const GaitProblem& problem,
                       const HomotopySummary& summary,
                       const std::string& start = "",
                       const std::vector<StartRecord>& starts = {});

// The JSON text of result.json's "gait" object.
std::string GaitAnalysisJson(const GaitAnalysis& gait);

// The text of trajectory.csv: header t,q:<name>...,qd:<name>...,
// tau:<name>...,lambda:<name>...,energy.
std::string TrajectoryCsv(const GaitProblem& problem);

// Writes output_dir/result.json and output_dir/trajectory.csv, creating the
// directory. False with *error.
// `start` names the start that produced the result (result.json "start").
bool WriteResult(const GaitProblem& problem,
                 const HomotopySummary& summary,
                 const std::string& output_dir,
                 std::string* error,
                 const std::string& start = "",
                 const std::vector<StartRecord>& starts = {});

}  // namespace ceres_gait

#endif  // CERES_GAIT_IO_RESULT_WRITER_H_
