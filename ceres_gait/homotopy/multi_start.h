// Solving a problem from several starts and keeping the best usable result.
//
// Local minima are the rule in contact-implicit optimisation (hopper: a few
// percent apart; biped: 3x apart, docs/method.md, "Local minima and starts").
// The starts tried:
//   - with an initial guess: that guess only;
//   - otherwise ProblemSpec::restarts generic starts (GenericStartSpec): start
//     i cycles through the guess kinds (for legged models legs_crossing,
//     linear_swing, standing, beginning with the spec's kind; on a
//     four-legged model each swinging kind with the swing pairings lateral,
//     diagonal and fore_aft, the spec's first), then through
//     stride times (the spec's h times 1, 1.6, 0.65, within [h_min, h_max]),
//     then through perturbation seeds. None encodes a contact schedule;
//   - for the partial trapezoidal scheme when ProblemSpec::scheme_continuation
//     is set, each start is also solved with backward Euler first and the
//     partial trapezoidal problem started from that solution (with
//     ProblemSpec::continuation_only, only from it). Measured on
//     hopper_stand (N = 40): from the default start the partial trapezoidal
//     scheme settled on a hop with W = 0.058; from the backward-Euler
//     solution it stands still with W ~ 1e-9.
// Starts are independent and run `jobs` at a time on threads, each solve
// with the problem's num_threads Ceres threads (a share of them changed the
// result: Ceres sums in another order). The result does not depend on
// `jobs`: starts are ranked by IsBetterResult, ties by start number.
#ifndef CERES_GAIT_HOMOTOPY_MULTI_START_H_
#define CERES_GAIT_HOMOTOPY_MULTI_START_H_

#include <memory>
#include <string>
#include <vector>

#include "ceres_gait/homotopy/homotopy_solver.h"
#include "ceres_gait/transcription/gait_problem.h"

namespace ceres_gait {

// What one start reached (for result.json's "starts").
struct StartRecord {
  std::string description;  // e.g. "legs_crossing, h 0.048, seed 0"
  std::string scheme_path;  // "direct" or "backward_euler_solution"
  bool usable = false;
  double objective = 0.0;
  double time_in_seconds = 0.0;
  std::string gait_label;
};

struct MultiStartResult {
  std::unique_ptr<GaitProblem> problem;
  HomotopySummary summary;
  // Which start won: "initial_guess", or the winning generic start's
  // description, with " (from the backward-Euler solution)" when the partial
  // trapezoidal scheme was continued from it.
  std::string start;
  // Every start tried, in start order.
  std::vector<StartRecord> starts;
  // Total solve time over all starts [s] (CPU-side sum, not wall time).
  double total_time_in_seconds = 0.0;
  // Wall time of the whole multi-start [s].
  double wall_time_in_seconds = 0.0;
};

// True when `candidate` beats `incumbent` (null: no incumbent): usable beats
// not usable, then the lower objective.
bool IsBetterResult(const MultiStartResult& candidate,
                    const MultiStartResult* incumbent);

// The spec of generic start `index` (0-based) of `spec`, as described above.
ProblemSpec GenericStartSpec(const ProblemSpec& spec, int index);
// A short description of a generic start's spec.
std::string DescribeStart(const ProblemSpec& start);

// False with *error when the problem cannot be built (bad spec or guess);
// otherwise *result holds the best start's problem and summary.
bool SolveFromStarts(const ProblemSpec& spec,
                     const Trajectory* initial_guess,
                     int verbosity,
                     MultiStartResult* result,
                     std::string* error,
                     int jobs = 1);

}  // namespace ceres_gait

#endif  // CERES_GAIT_HOMOTOPY_MULTI_START_H_
