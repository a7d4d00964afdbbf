// Reading the trajectory of an earlier result.json, for warm starts
// (--initial_guess=RESULT_DIR) and sweeps.
#ifndef CERES_GAIT_IO_RESULT_READER_H_
#define CERES_GAIT_IO_RESULT_READER_H_

#include <string>

#include "ceres_gait/models/model_catalog.h"
#include "ceres_gait/transcription/trajectory.h"

namespace ceres_gait {

// Reads RESULT_DIR/result.json (or the file itself when `path` names a
// .json file) and fills *trajectory with its q, q', tau, lambda and h. The
// result must be of `model` (same coordinates, inputs and contact forces).
// When num_knots differs from the result's, the trajectory is resampled
// linearly in normalised time t / t_end (h scales accordingly). Returns false
// with a one-line *error naming the file and the field for a missing or
// malformed file, a different model or a non-finite value.
bool ReadInitialGuess(const std::string& path,
                      const ModelDescription& model,
                      int num_knots,
                      Trajectory* trajectory,
                      std::string* error);

}  // namespace ceres_gait

#endif  // CERES_GAIT_IO_RESULT_READER_H_
