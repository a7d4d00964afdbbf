// SolveInteriorPointHomotopy (ceres_gait/homotopy/interior_point_homotopy.h):
// the interior-point core run over the relaxation stages
// (relaxation_stages.h), each warm-started from the last.
#include "ceres_gait/homotopy/interior_point_homotopy.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

#include "ceres_gait/homotopy/relaxation_stages.h"
#include "ceres_gait/numerics/seconds_since.h"
#include "ceres_gait/transcription/trajectory.h"

namespace ceres_gait {
namespace {

// The interior-point options of stage `index`: stage 0 at most at
// first_stage_mu_per_relaxation epsilon_0, warm stages at
// warm_start_mu_init, a stage that follows the barrier at relaxation /
// relaxation_per_barrier; every stage but the last at most
// intermediate_stage_max_iterations iterations.
InteriorPointOptions StageOptions(const InteriorPointHomotopyOptions& options,
                                  const RelaxationStage& plan,
                                  int index,
                                  bool last) {
  InteriorPointOptions stage = options.interior_point;
  if (!last) {
    stage.max_iterations = std::min(stage.max_iterations,
                                    options.intermediate_stage_max_iterations);
  }
  if (index > 0) {
    stage.mu_init = options.warm_start_mu_init;
    stage.bound_push = options.warm_start_bound_push;
    stage.bound_frac = options.warm_start_bound_push;
    stage.mult_bound_push = options.warm_start_mult_bound_push;
  }
  if (plan.follows_barrier) {
    stage.mu_init = plan.relaxation / options.relaxation_per_barrier;
  }
  stage.barrier_target = plan.barrier_target;
  if (index == 0 && options.first_stage_mu_per_relaxation > 0.0) {
    // Not below the barrier's floor, where mu would never be updated.
    stage.mu_init = std::max(
        stage.tolerance / 10.0,
        std::min(stage.mu_init,
                 options.first_stage_mu_per_relaxation * plan.relaxation));
  }
  return stage;
}

void AddTimes(const InteriorPointSummary& stage,
              InteriorPointHomotopySummary* summary) {
  summary->iterations += stage.iterations;
  summary->evaluation_time_s += stage.evaluation_time_s;
  summary->hessian_time_s += stage.hessian_time_s;
  summary->factorization_time_s += stage.factorization_time_s;
  summary->line_search_time_s += stage.line_search_time_s;
  summary->num_factorizations += stage.num_factorizations;
  summary->num_inertia_corrections += stage.num_inertia_corrections;
  summary->num_soft_restoration_steps += stage.num_soft_restoration_steps;
  summary->num_slacks = stage.num_slacks;
  summary->kkt_nonzeros = stage.kkt_nonzeros;
  summary->factor_nonzeros = stage.factor_nonzeros;
}

// The stages of `plan` (RunRelaxationStages), each warm-started from the
// last; returns the last stage's interior-point summary.
InteriorPointSummary RunStages(const InteriorPointHomotopyOptions& options,
                               const HomotopyOptions& homotopy,
                               const std::vector<RelaxationStage>& plan,
                               GaitNlp* nlp,
                               GaitProblem* problem,
                               InteriorPointHomotopySummary* summary) {
  PrimalDualPoint point;
  InteriorPointSummary stage_summary;
  const auto solve = [&](int index, const RelaxationStage& planned) {
    const auto start = std::chrono::steady_clock::now();
    PrimalDualPoint next;
    const bool last = index + 1 == static_cast<int>(plan.size());
    SolveInteriorPoint(StageOptions(options, planned, index, last),
                       nlp,
                       index == 0 ? nullptr : &point,
                       &next,
                       &stage_summary);
    AddTimes(stage_summary, summary);
    InteriorPointHomotopyStage stage;
    stage.relaxation = nlp->relaxation();
    stage.follows_barrier = planned.follows_barrier;
    stage.termination = stage_summary.termination;
    stage.iterations = stage_summary.iterations;
    stage.objective = problem->Objective();
    std::string failed;
    stage.max_violation =
        MeasureViolation(*problem, homotopy.feasibility_tolerance, &failed);
    stage.kkt_error = stage_summary.kkt_error;
    stage.time_s = SecondsSince(start);
    summary->stage_reports.push_back(stage);
    summary->stages = index + 1;
    if (options.verbose)
      std::printf("%s\n", stage_summary.BriefReport().c_str());
    if (next.x.empty() || !problem->trajectory().AllFinite()) {
      summary->no_finite_point = true;
      summary->message = "stage " + std::to_string(index) + ": " +
                         stage_summary.message + " (no finite point; stopped)";
      return false;
    }
    if ((options.on_stage && !options.on_stage(stage)) ||
        stage_summary.termination == InteriorPointTermination::kInterrupted) {
      summary->interrupted = true;
      summary->message =
          "interrupted after stage " + std::to_string(index) + " (stopped)";
      return false;
    }
    point = std::move(next);
    return true;
  };
  RunRelaxationStages(plan, nlp, problem, solve);
  return stage_summary;
}

}  // namespace

void SolveInteriorPointHomotopy(const InteriorPointHomotopyOptions& options,
                                GaitProblem* problem,
                                InteriorPointHomotopySummary* summary) {
  SolveInteriorPointHomotopy(
      options, problem->spec().homotopy, problem, summary);
}

void SolveInteriorPointHomotopy(const InteriorPointHomotopyOptions& options,
                                const HomotopyOptions& homotopy,
                                GaitProblem* problem,
                                InteriorPointHomotopySummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  *summary = InteriorPointHomotopySummary();
  const std::string schedule_error = RelaxationScheduleError(homotopy);
  if (!schedule_error.empty()) {
    summary->message = schedule_error;
    return;
  }
  if (!(std::isfinite(options.relaxation_per_barrier) &&
        options.relaxation_per_barrier >= 0.0) ||
      !(std::isfinite(options.first_stage_mu_per_relaxation) &&
        options.first_stage_mu_per_relaxation >= 0.0)) {
    summary->message =
        "relaxation_per_barrier and first_stage_mu_per_relaxation must be "
        "finite and >= 0";
    return;
  }
  if (options.intermediate_stage_max_iterations < 1) {
    summary->message = "intermediate_stage_max_iterations must be >= 1";
    return;
  }
  GaitNlpOptions nlp_options = options.nlp;
  if (nlp_options.num_threads <= 0)
    nlp_options.num_threads = homotopy.num_threads;
  GaitNlp nlp(nlp_options, problem);
  std::string error;
  if (!nlp.Build(&error)) {
    summary->nlp_unsupported = true;
    summary->message = "cannot build the NLP: " + error;
    return;
  }
  summary->num_variables = nlp.num_variables();
  summary->num_rows = nlp.num_rows();
  RelaxationPlanOptions plan_options;
  plan_options.hold_time_step_in_first_stage =
      options.hold_time_step_in_first_stage;
  plan_options.relaxation_per_barrier = options.relaxation_per_barrier;
  // The barrier's floor (InteriorPoint's: tolerance / 10).
  plan_options.barrier_floor = options.interior_point.tolerance / 10.0;
  const std::vector<RelaxationStage> plan =
      PlanRelaxationStages(homotopy, plan_options);
  const InteriorPointSummary last =
      RunStages(options, homotopy, plan, &nlp, problem, summary);
  summary->objective = problem->Objective();
  summary->max_violation = MeasureViolation(
      *problem, homotopy.feasibility_tolerance, &summary->failed_constraint);
  summary->kkt_error = last.kkt_error;
  const bool final_stage = summary->stages == static_cast<int>(plan.size());
  const double kkt_tolerance =
      last.termination == InteriorPointTermination::kAcceptable
          ? options.interior_point.acceptable_tolerance
          : options.interior_point.tolerance;
  summary->usable = final_stage && last.IsSolutionUsable() &&
                    last.kkt_error <= kkt_tolerance &&
                    summary->failed_constraint.empty() &&
                    problem->trajectory().AllFinite();
  if (!summary->no_finite_point && !summary->interrupted) {
    char line[160];
    std::snprintf(line,
                  sizeof(line),
                  "interior point %s at epsilon %.1e, KKT error %.1e",
                  ToString(last.termination),
                  problem->relaxation(),
                  last.kkt_error);
    summary->message = line;
  }
  if (!summary->failed_constraint.empty()) {
    summary->message += "; not usable: " + summary->failed_constraint;
  }
  summary->time_s = SecondsSince(start);
}

std::string InteriorPointHomotopySummary::FullReport() const {
  std::ostringstream report;
  char line[256];
  for (size_t s = 0; s < stage_reports.size(); ++s) {
    const InteriorPointHomotopyStage& stage = stage_reports[s];
    std::snprintf(line,
                  sizeof(line),
                  "stage %2zu  eps %8.1e  iters %5d %-20s objective %11.4e  "
                  "violation %8.1e  KKT %8.1e  %7.3f s\n",
                  s,
                  stage.relaxation,
                  stage.iterations,
                  ToString(stage.termination),
                  stage.objective,
                  stage.max_violation,
                  stage.kkt_error,
                  stage.time_s);
    report << line;
  }
  std::snprintf(line,
                sizeof(line),
                "interior point homotopy: %d stages, %d iterations, %.3f s "
                "(evaluation %.3f, Hessian %.3f, factorization %.3f, line "
                "search %.3f), %s\n",
                stages,
                iterations,
                time_s,
                evaluation_time_s,
                hessian_time_s,
                factorization_time_s,
                line_search_time_s,
                usable ? "usable" : "NOT usable");
  report << line << message << "\n";
  return report.str();
}

}  // namespace ceres_gait
