// The relaxation homotopy's stage plan and loop (ceres_gait/homotopy/
// relaxation_stages.h).
#include "ceres_gait/homotopy/relaxation_stages.h"

#include <utility>

namespace ceres_gait {

std::string RelaxationScheduleError(const HomotopyOptions& homotopy) {
  if (!(homotopy.initial_relaxation > 0.0) ||
      !(homotopy.final_relaxation > 0.0) ||
      !(homotopy.relaxation_reduction > 0.0 &&
        homotopy.relaxation_reduction < 1.0)) {
    return "the spec's relaxation schedule is not valid";
  }
  return "";
}

std::vector<RelaxationStage> PlanRelaxationStages(
    const HomotopyOptions& homotopy, const RelaxationPlanOptions& options) {
  const std::vector<std::pair<double, double>> schedule =
      RelaxationSchedule(homotopy, options.smoothing_floor);
  std::vector<RelaxationStage> plan;
  for (size_t index = 0; index < schedule.size(); ++index) {
    RelaxationStage stage;
    stage.relaxation = schedule[index].first;
    stage.smoothing = schedule[index].second;
    stage.hold_time_step = index == 0 && options.hold_time_step_in_first_stage;
    plan.push_back(stage);
  }
  // epsilon follows mu only where mu has room to fall: from epsilon_0 /
  // kappa above the barrier's floor; a schedule that starts lower (a
  // restart or continuation from epsilon = 1e-8) keeps its stages.
  const double ratio = options.relaxation_per_barrier;
  if (!(ratio > 0.0) || schedule.size() < 2 ||
      !(plan[0].relaxation / ratio > options.barrier_floor)) {
    return plan;
  }
  plan.resize(1);
  plan[0].barrier_target = plan[0].relaxation / ratio;
  RelaxationStage follow;
  follow.relaxation = plan[0].relaxation;
  follow.smoothing = schedule.back().second;
  follow.follows_barrier = true;
  follow.barrier_ratio = ratio;
  follow.lowest = schedule.back().first;
  plan.push_back(follow);
  RelaxationStage last;
  last.relaxation = schedule.back().first;
  last.smoothing = schedule.back().second;
  plan.push_back(last);
  return plan;
}

int RunRelaxationStages(
    const std::vector<RelaxationStage>& plan,
    GaitNlp* nlp,
    GaitProblem* problem,
    const std::function<bool(int, const RelaxationStage&)>& solve) {
  int solved = 0;
  for (const RelaxationStage& stage : plan) {
    problem->SetRelaxation(stage.relaxation);
    problem->SetSmoothing(stage.smoothing);
    nlp->SetStage(stage.relaxation, stage.hold_time_step);
    if (stage.follows_barrier) {
      nlp->RelaxWithBarrier(stage.barrier_ratio, stage.lowest);
    }
    const bool go_on = solve(solved, stage);
    ++solved;
    if (!go_on) break;
  }
  return solved;
}

}  // namespace ceres_gait
