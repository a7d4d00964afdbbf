// sweep.json of a speed sweep (ceres_gait/studies/speed_sweep.h): writing it,
// and reading it back for `ceres_gait sweep --merge` and the plotting script.
//
// Keys:
//   problem      the problem's name
//   parameter    "speed"
//   wall_time_s  of the run that wrote the file (merged: the sum)
//   points       one object per scheme and speed: scheme, speed, knots,
//                usable, message, cost_of_transport, positive_work,
//                stride_time and stride_length (full stride), gait {label,
//                double_support_fraction, flight_fraction,
//                double_support_time, flight_time, humps}, solve_time_s (all
//                candidates), start (the winner), directory (the winner's
//                result directory, relative to the file), candidates [{start,
//                directory, usable, cost_of_transport, label, solve_time_s,
//                reused}], energetic_error (null without a reference of
//                its gait; ceres_gait/studies/speed_sweep_reference.h)
//   transitions  per scheme, a list of {from, to, speed_below, speed_above,
//                speed, flight_fraction_below, flight_fraction_above,
//                abrupt_flight} (ceres_gait/analysis/gait_transitions.h)
//   reference    only in a refined sweep: per speed and gait {speed, gait,
//                usable, message, cost_of_transport, penalty, time_s (all
//                grids), directory, refined, sequence_from, reused,
//                resimulation, phases_at_lower_bound, grids [{
//                intervals_per_phase, substeps, cost_of_transport, usable}]
//                coarse to fine}
#ifndef CERES_GAIT_STUDIES_SPEED_SWEEP_FILE_H_
#define CERES_GAIT_STUDIES_SPEED_SWEEP_FILE_H_

#include <string>

#include "ceres_gait/studies/speed_sweep.h"

namespace ceres_gait {

std::string SpeedSweepJson(const SpeedSweepResult& result);

// Reads a sweep file written by SpeedSweepJson. False with a one-line
// *error naming the file and the field.
bool ReadSpeedSweepFile(const std::string& path,
                        SpeedSweepResult* result,
                        std::string* error);

}  // namespace ceres_gait

#endif  // CERES_GAIT_STUDIES_SPEED_SWEEP_FILE_H_
