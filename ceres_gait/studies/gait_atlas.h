// The gait atlas: the optimal gait and its cost of transport over speed x one
// model parameter (the biped's leg stiffness k_l, its hip stiffness k_alpha,
// or any other field of the model's parameters). At every value of the
// parameter it runs one speed sweep (ceres_gait/studies/speed_sweep.h) with
// that value, with all of the sweep's starts, chains and neighbour passes,
// and then reads off, per value, which gait wins at each speed and where
// the transitions between gaits lie. No value is seeded from another: each
// row of the atlas is the sweep a user would run with that model.
//
// Layout of output_dir:
//   atlas.json                    the atlas (ceres_gait/studies/
//                                 gait_atlas_file.h); a shard writes
//                                 atlas_shard<i>of<n>.json
//   <parameter>_<value>/          the speed sweep of that value (its
//                                 sweep.json and candidate directories)
// Resumable: each value's sweep resumes its candidates (a candidate with a
// readable result.json of the same scheme, speed and knots is read, not
// solved), so a stopped atlas run again solves only what is missing. Once
// problem.homotopy.stop_requested is set no further value starts.
//
// Sharding: shard i of n (1-based) takes the i-th of n contiguous blocks of
// the sorted values (each value's sweep whole); `MergeGaitAtlases` joins the
// parts' atlas files.
#ifndef CERES_GAIT_STUDIES_GAIT_ATLAS_H_
#define CERES_GAIT_STUDIES_GAIT_ATLAS_H_

#include <string>
#include <vector>

#include "ceres_gait/studies/speed_sweep.h"

namespace ceres_gait {

struct GaitAtlasOptions {
  // The speed sweep run at every value: its problem, speeds, schemes,
  // starts and jobs. Its output_dir, shard and progress are the atlas's.
  SpeedSweepOptions sweep;
  // The model parameter of the second axis (a field of the problem model's
  // parameters, e.g. "k_l"), and its values (sorted and deduplicated; each
  // must be a valid value of that field).
  std::string parameter = "k_l";
  std::vector<double> values;
  // Shard shard_index of shard_count (1-based) of the values.
  int shard_index = 1;
  int shard_count = 1;
  std::string output_dir = "out/biped_atlas";
  // One line per value (elapsed time and an estimate of the rest) and one
  // per solve on stderr.
  bool progress = true;
};

// The speed sweep at one value of the parameter.
struct GaitAtlasRow {
  double value = 0.0;
  std::string directory;  // of its sweep, relative to the atlas file
  SpeedSweepResult sweep;
};

struct GaitAtlasResult {
  std::string problem;
  std::string parameter;
  // The parameter's value in the problem without the atlas (the model's
  // default or the problem file's), for the figure's reference line.
  double problem_value = 0.0;
  std::vector<GaitAtlasRow> rows;  // by value
  double wall_time_s = 0.0;
};

// The directory of a value's sweep: "<parameter>_<value>" (e.g. "k_l_12.5").
std::string GaitAtlasRowDirectory(const std::string& parameter, double value);

// False with a one-line *error on bad input (an unknown parameter, a value
// the model rejects, a bad shard) before anything is written, or on an I/O
// failure; points that are not usable are reported in their sweeps. Writes
// the atlas file.
bool RunGaitAtlas(const GaitAtlasOptions& options,
                  GaitAtlasResult* result,
                  std::string* error);

// Joins atlas files (paths of files, or directories whose atlas.json /
// atlas_shard*.json are read) into output_dir/atlas.json. The parts must be
// of the same problem and parameter; a value found in several parts keeps
// the part read last. Row directories are rewritten relative to output_dir.
bool MergeGaitAtlases(const std::vector<std::string>& parts,
                      const std::string& output_dir,
                      GaitAtlasResult* result,
                      std::string* error);

// Per scheme, a map with one line per speed and one column per value: the
// winning gait's short name and its COT ("W 0.0337"; "-" where the point is
// not usable), then each value's transitions; then the short names shown
// (W walking, E elastic_walking, R running, S skipping, H hopping, T
// standing, O other; the quadruped's Wk walk, Tr trot, Pa pace, Bd bound, HB
// half_bound, TG transverse_gallop, RG rotary_gallop, Pr pronk); as printed
// by the CLI.
std::string GaitAtlasTable(const GaitAtlasResult& result);

}  // namespace ceres_gait

#endif  // CERES_GAIT_STUDIES_GAIT_ATLAS_H_
