// Live progress on stderr, and the counting of Ceres's warnings.
//
// A solve prints one line per homotopy stage, IPOPT-style under a header:
//   solve                     knots stage  epsilon iters   objective violation
//   time [s] start 1                      40     3  1.0e-05
//   215  2.4710e-01   3.1e-07      0.412
// (the label names the start, the backward-Euler path, a restart); refine
// prints one line per outer iteration of the shooting solve and one per
// grid. --quiet turns them off. Ceres's and glog's warnings ("CHOLMOD
// warning: Matrix not positive definite", thousands on a biped shooting
// solve) are counted, not printed, unless --verbose=3; errors always print.
#ifndef CERES_GAIT_APPS_CERES_GAIT_PROGRESS_H_
#define CERES_GAIT_APPS_CERES_GAIT_PROGRESS_H_

#include <functional>

#include "ceres_gait/shooting/multiple_shooting.h"
#include "ceres_gait/solvers/homotopy_options.h"

namespace ceres_gait {
namespace cli {

// A HomotopyOptions::progress that prints the lines above on stderr; safe
// to call from several solves at once (one line at a time, one header).
std::function<void(const HomotopyProgress&)> StageProgressToStderr();

// One line on stderr for an outer iteration of a shooting solve (a
// checkpoint: ShootingOptions::checkpoint).
void PrintOuterIteration(const ShootingSolution& iterate);

// Routes glog (Ceres's logging): with show_warnings everything at INFO and
// above goes to stderr; otherwise only errors, and warnings are counted.
void SetUpLogging(bool show_warnings);

// The warnings counted since SetUpLogging(false).
int NumHiddenWarnings();

}  // namespace cli
}  // namespace ceres_gait

#endif  // CERES_GAIT_APPS_CERES_GAIT_PROGRESS_H_
