// The shape check of a shooting solution: whether its rows have the widths
// of a model before anything indexes them. A solution read back from a
// result.json (ReadShootingResult) is checked by the reader for its counts
// and its numbers, not against a model; the re-simulation
// (ResimulateShootingSolution) and a new solve started from the solution
// (RefineCollocationResult with a shooting result) need every row of the
// model's width.
#ifndef CERES_GAIT_SHOOTING_SOLUTION_SHAPE_H_
#define CERES_GAIT_SHOOTING_SOLUTION_SHAPE_H_

#include <string>

#include "ceres_gait/shooting/multiple_shooting.h"

namespace ceres_gait {

// True when `solution` has phases, a grid of intervals_per_phase >= 1
// intervals per phase and, with R = phases * intervals_per_phase + 1 rows
// (the nodes and the end): R times; R states q and qd of num_coordinates
// values each; and, on every row before the end (one per interval), the
// torques tau and tau_end of num_inputs values each. Else false with a
// one-line *error naming the first field that does not fit, e.g.
// "qd[7]: 6 values, the model has 7".
bool CheckShootingSolutionShape(const ShootingSolution& solution,
                                int num_coordinates,
                                int num_inputs,
                                std::string* error);

}  // namespace ceres_gait

#endif  // CERES_GAIT_SHOOTING_SOLUTION_SHAPE_H_
