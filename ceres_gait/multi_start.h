// Solving a problem from several starts and keeping the best usable result.
//
// Local minima are the rule in contact-implicit optimisation (hopper: a few
// percent apart; DESIGN.md section 5.5). The starts tried are: the given
// initial guess (or the generic default), and, for the partial trapezoidal
// scheme when ProblemSpec::scheme_continuation is set, the backward-Euler
// solution of the same problem (solved first from the same start). Measured
// on hopper_stand (N = 40): from the default start the partial trapezoidal
// scheme settled on a hop with W = 0.058; from the backward-Euler solution it
// stands still with W ~ 1e-9.
#ifndef CERES_GAIT_CERES_GAIT_MULTI_START_H_
#define CERES_GAIT_CERES_GAIT_MULTI_START_H_

#include <memory>
#include <string>

#include "ceres_gait/gait_problem.h"
#include "homotopy/homotopy_solver.h"

namespace ceres_gait {

struct MultiStartResult {
  std::unique_ptr<GaitProblem> problem;
  HomotopySummary summary;
  // "initial_guess", "default" or "backward_euler_solution".
  std::string start;
  // Total solve time over all starts [s].
  double total_time_in_seconds = 0.0;
};

// True when `candidate` beats `incumbent` (null: no incumbent): usable beats
// not usable, then the lower objective.
bool IsBetterResult(const MultiStartResult& candidate,
                    const MultiStartResult* incumbent);

// False with *error when the problem cannot be built (bad spec or guess);
// otherwise *result holds the best start's problem and summary (usable beats
// not usable, then the lower objective).
bool SolveFromStarts(const ProblemSpec& spec,
                     const Trajectory* initial_guess,
                     int verbosity,
                     MultiStartResult* result,
                     std::string* error);

}  // namespace ceres_gait

#endif  // CERES_GAIT_CERES_GAIT_MULTI_START_H_
