// The relaxation homotopy's stages on a GaitNlp, and the one loop that runs
// them: the library's interior point (interior_point_homotopy.h) and any
// other NLP solver that is run stage by stage (the IPOPT peer of bench/)
// share the plan and the loop; only the solve of a stage is theirs.
//
// The plan (PlanRelaxationStages): the spec's schedule (RelaxationSchedule:
// epsilon_0 = initial_relaxation, epsilon_{s+1} = max(reduction epsilon_s,
// final_relaxation), with its smoothing), the time step held in stage 0;
// or, with relaxation_per_barrier kappa > 0 and epsilon_0 / kappa above the
// barrier's floor, three solves: epsilon_0 until the barrier problem at mu =
// epsilon_0 / kappa is solved, one in which epsilon follows mu down
// (GaitNlp::RelaxWithBarrier), and one at the final epsilon.
//
// The loop (RunRelaxationStages): before each stage the problem's relaxation
// and smoothing and the NLP's stage (relaxation, held time step, barrier
// following) are set; the caller's solve then solves it and says whether to
// go on.
//
// Usage:
//   const std::vector<RelaxationStage> plan = PlanRelaxationStages(
//       problem->spec().homotopy, RelaxationPlanOptions());
//   RunRelaxationStages(plan, &nlp, problem.get(),
//                       [&](int index, const RelaxationStage& stage) {
//                         ... solve nlp; return true to go on ...
//                       });
#ifndef CERES_GAIT_HOMOTOPY_RELAXATION_STAGES_H_
#define CERES_GAIT_HOMOTOPY_RELAXATION_STAGES_H_

#include <functional>
#include <string>
#include <vector>

#include "ceres_gait/solvers/homotopy_options.h"
#include "ceres_gait/transcription/gait_nlp.h"
#include "ceres_gait/transcription/gait_problem.h"

namespace ceres_gait {

// One solve of the homotopy.
struct RelaxationStage {
  // epsilon of the solve (the largest, when it follows the barrier) and the
  // smoothing delta of the cost.
  double relaxation = 0.0;
  double smoothing = 0.0;
  // A free time step held at its value (x_L = x_U).
  bool hold_time_step = false;
  // epsilon = min(relaxation, max(lowest, barrier_ratio mu)) follows the
  // solver's barrier parameter down (GaitNlp::RelaxWithBarrier).
  bool follows_barrier = false;
  double barrier_ratio = 0.0;
  double lowest = 0.0;
  // > 0: the solve hands over to the next stage once its barrier problem at
  // this mu is solved (InteriorPointOptions::barrier_target).
  double barrier_target = 0.0;
};

struct RelaxationPlanOptions {
  // delta >= smoothing_floor at every stage (RelaxationSchedule's floor; 0:
  // delta = epsilon).
  double smoothing_floor = 0.0;
  // Hold a free time step in stage 0 (as SolveHomotopy does).
  bool hold_time_step_in_first_stage = true;
  // kappa above (0: one solve per epsilon of the schedule) and the floor of
  // the solver's barrier parameter, below which mu cannot fall.
  double relaxation_per_barrier = 0.0;
  double barrier_floor = 0.0;
};

// "" when homotopy's schedule (initial and final relaxation > 0, reduction
// in (0, 1)) can be planned, else why not.
std::string RelaxationScheduleError(const HomotopyOptions& homotopy);

std::vector<RelaxationStage> PlanRelaxationStages(
    const HomotopyOptions& homotopy, const RelaxationPlanOptions& options);

// Sets up each stage of `plan` in turn (the problem's relaxation and
// smoothing, nlp->SetStage, and RelaxWithBarrier for a stage that follows
// the barrier) and calls solve(index, stage); stops after the first solve
// that returns false. Returns the number of stages solved.
int RunRelaxationStages(
    const std::vector<RelaxationStage>& plan,
    GaitNlp* nlp,
    GaitProblem* problem,
    const std::function<bool(int, const RelaxationStage&)>& solve);

}  // namespace ceres_gait

#endif  // CERES_GAIT_HOMOTOPY_RELAXATION_STAGES_H_
