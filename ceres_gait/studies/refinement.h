// What a refinement of a collocation result by multiple shooting
// (ceres_gait/studies/refine.h) works on and produces: the collocation
// result it refines, the grids it solves and the refinement itself, as its
// result file (ceres_gait/studies/refinement_file.h) records them.
#ifndef CERES_GAIT_STUDIES_REFINEMENT_H_
#define CERES_GAIT_STUDIES_REFINEMENT_H_

#include <string>
#include <vector>

#include "ceres_gait/shooting/multiple_shooting.h"
#include "ceres_gait/shooting/resimulation.h"
#include "ceres_gait/transcription/problem_spec.h"
#include "ceres_gait/transcription/trajectory.h"

namespace ceres_gait {

// A collocation result read back for refinement.
struct CollocationResult {
  std::string file;  // its result.json
  ProblemSpec spec;
  Trajectory trajectory;   // at the result's knots
  double objective = 0.0;  // metrics.positive_work or cost_of_transport
};

// One grid of a refinement (RefineOnFinerGrids): the solve on
// intervals_per_phase intervals per phase.
struct GridLevel {
  int intervals_per_phase = 0;
  int substeps = 0;  // RK4 steps per interval
  double objective = 0.0;
  bool usable = false;
  double max_violation = 0.0;
  double stationarity = 0.0;  // ShootingSolution::stationarity
  int outer_iterations = 0;
  int ceres_iterations = 0;
  double time_s = 0.0;
};

struct Refinement {
  std::string collocation_path;
  // The shooting result the solve started from (ShootingTrajectoryOnKnots)
  // when it prescribed another sequence than that result's; empty: it
  // started from the collocation result.
  std::string start_path;
  ProblemSpec spec;  // the collocation result's problem
  // The prescribed sequence as given to RefineCollocationResult; empty: the
  // result's own.
  std::string sequence_text;
  std::vector<ShootingPhase> sequence;
  double collocation_objective = 0.0;
  ShootingSolution shooting;
  // |W_collocation - W_shooting| / W_shooting.
  double energetic_error = 0.0;
  // The grids solved, coarse to fine; `shooting` is the last.
  std::vector<GridLevel> grids;
  // `shooting` re-simulated phase by phase by the event-driven simulation
  // (ceres_gait/shooting/resimulation.h); resimulation_error says why not when
  // it could not be.
  Resimulation resimulation;
  std::string resimulation_error;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_STUDIES_REFINEMENT_H_
