// atlas.json of a gait atlas (ceres_gait/studies/gait_atlas.h): writing it,
// and reading it back for `ceres_gait atlas --merge` and the plotting script
// (scripts/plot_atlas.py).
//
// Keys:
//   problem        the problem's name
//   parameter      the model parameter of the second axis, e.g. "k_l"
//   problem_value  its value in the problem without the atlas
//   wall_time_s    of the run that wrote the file (merged: the sum)
//   rows           one object per value, by value: value, directory (of its
//                  speed sweep, relative to the file; its sweep.json is the
//                  full record of every point and candidate)
//   points         the map, one object per value, scheme and speed: value,
//                  scheme, speed, usable, label, cost_of_transport (null
//                  when undefined), double_support_fraction,
//                  flight_fraction, humps, directory (the winning result,
//                  relative to the file)
//   transitions    one object per value and scheme, a list as in sweep.json
//                  (ceres_gait/studies/speed_sweep_file.h): {value, scheme,
//                  from, to, speed_below, speed_above, speed}
// The reader takes rows (and the format version) from the file and every
// row's points from its sweep.json, so that a resumed or merged atlas always
// shows what its sweeps hold; points and transitions are written for readers
// of the one file.
#ifndef CERES_GAIT_STUDIES_GAIT_ATLAS_FILE_H_
#define CERES_GAIT_STUDIES_GAIT_ATLAS_FILE_H_

#include <string>

#include "ceres_gait/studies/gait_atlas.h"

namespace ceres_gait {

std::string GaitAtlasJson(const GaitAtlasResult& result);

// False with a one-line *error naming the file and the field when the file
// or one of its rows' sweep files cannot be read.
bool ReadGaitAtlasFile(const std::string& path,
                       GaitAtlasResult* result,
                       std::string* error);

}  // namespace ceres_gait

#endif  // CERES_GAIT_STUDIES_GAIT_ATLAS_FILE_H_
