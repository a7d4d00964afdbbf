// Limits on what an input may ask for, checked before any work starts: the
// documented size limits of a problem and of a shooting grid, the memory a
// collocation solve of a problem needs against the memory this process can
// have, and whether an output directory can be written. Each check returns
// false with a one-line *error naming the field or flag.
#ifndef CERES_GAIT_IO_INPUT_LIMITS_H_
#define CERES_GAIT_IO_INPUT_LIMITS_H_

#include <cstdint>
#include <string>

#include "ceres_gait/transcription/problem_spec.h"

namespace ceres_gait {

// The documented limits. A problem has at most kMaxKnots knots; a shooting
// grid at most kMaxShootingIntervals intervals per phase and kMaxSubsteps RK4
// steps per interval, and at most kMaxShootingStepsPerPhase RK4 steps per
// phase in all.
constexpr int kMaxKnots = 1000000;
constexpr int kMaxShootingIntervals = 100000;
constexpr int kMaxSubsteps = 10000;
constexpr int64_t kMaxShootingStepsPerPhase = 10000000;

// The bytes a collocation solve of `spec` needs, estimated from its knots and
// the variables per knot of its model (measured: about 100 kB per knot on the
// biped, 10 kB on the hopper, with a margin). 0 for an unknown model.
double EstimatedSolveBytes(const ProblemSpec& spec);

// The bytes this process can still allocate: the memory the system reports
// available, bounded by the address-space and data limits (ulimit -v, -d).
// Infinity when none of them is known.
double AvailableMemoryBytes();

// "1.5 GB": a byte count for messages.
std::string FormatBytes(double bytes);

// Checks spec.knots against kMaxKnots and EstimatedSolveBytes(spec), times
// `solves_at_once` solves in parallel, against AvailableMemoryBytes(). The
// message names time.knots and gives the estimate.
bool CheckProblemSize(const ProblemSpec& spec,
                      int solves_at_once,
                      std::string* error);

// Checks a shooting grid (the --intervals and --substeps flags).
bool CheckShootingGrid(int intervals_per_phase,
                       int substeps,
                       std::string* error);

// Checks that `directory` is a directory this process can write into, or
// can be created: refuses an existing file, a path through a file and a
// directory without write permission. Creates nothing. `what` names the
// setting in the message (e.g. "--output_dir").
bool CheckOutputDirectory(const std::string& directory,
                          const std::string& what,
                          std::string* error);

}  // namespace ceres_gait

#endif  // CERES_GAIT_IO_INPUT_LIMITS_H_
