// SolveInteriorPointHomotopy (ceres_gait/homotopy/interior_point_homotopy.h):
// the epsilon-stage loop over the interior-point core.
#include "ceres_gait/homotopy/interior_point_homotopy.h"

#include <chrono>
#include <cstdio>
#include <sstream>
#include <utility>

#include "ceres_gait/transcription/trajectory.h"

namespace ceres_gait {
namespace {

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

// The interior-point options of stage `index`.
InteriorPointOptions StageOptions(const InteriorPointHomotopyOptions& options,
                                  int index) {
  InteriorPointOptions stage = options.interior_point;
  if (index > 0) {
    stage.mu_init = options.warm_start_mu_init;
    stage.bound_push = options.warm_start_bound_push;
    stage.bound_frac = options.warm_start_bound_push;
    stage.mult_bound_push = options.warm_start_mult_bound_push;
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
  summary->num_inertia_corrections += stage.num_inertia_corrections;
  summary->num_soft_restoration_steps += stage.num_soft_restoration_steps;
  summary->num_slacks = stage.num_slacks;
  summary->kkt_nonzeros = stage.kkt_nonzeros;
  summary->factor_nonzeros = stage.factor_nonzeros;
}

// The stages; returns the last stage's interior-point summary.
InteriorPointSummary RunStages(const InteriorPointHomotopyOptions& options,
                               const HomotopyOptions& homotopy,
                               GaitNlp* nlp,
                               GaitProblem* problem,
                               InteriorPointHomotopySummary* summary) {
  const std::vector<std::pair<double, double>> schedule =
      RelaxationSchedule(homotopy, 0.0);
  PrimalDualPoint point;
  InteriorPointSummary stage_summary;
  for (size_t index = 0; index < schedule.size(); ++index) {
    const auto start = std::chrono::steady_clock::now();
    const double relaxation = schedule[index].first;
    problem->SetRelaxation(relaxation);
    problem->SetSmoothing(schedule[index].second);
    nlp->SetStage(relaxation,
                  index == 0 && options.hold_time_step_in_first_stage);
    PrimalDualPoint next;
    SolveInteriorPoint(StageOptions(options, static_cast<int>(index)),
                       nlp,
                       index == 0 ? nullptr : &point,
                       &next,
                       &stage_summary);
    AddTimes(stage_summary, summary);
    InteriorPointHomotopyStage stage;
    stage.relaxation = relaxation;
    stage.termination = stage_summary.termination;
    stage.iterations = stage_summary.iterations;
    stage.objective = problem->Objective();
    std::string failed;
    stage.max_violation =
        MeasureViolation(*problem, homotopy.feasibility_tolerance, &failed);
    stage.kkt_error = stage_summary.kkt_error;
    stage.time_s = Seconds(start);
    summary->stage_reports.push_back(stage);
    summary->stages = static_cast<int>(index) + 1;
    if (options.verbose)
      std::printf("%s\n", stage_summary.BriefReport().c_str());
    if (next.x.empty() || !problem->trajectory().AllFinite()) {
      summary->no_finite_point = true;
      summary->message = "stage " + std::to_string(index) + ": " +
                         stage_summary.message + " (no finite point; stopped)";
      break;
    }
    if ((options.on_stage && !options.on_stage(stage)) ||
        stage_summary.termination == InteriorPointTermination::kInterrupted) {
      summary->interrupted = true;
      summary->message =
          "interrupted after stage " + std::to_string(index) + " (stopped)";
      break;
    }
    point = std::move(next);
  }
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
  if (!(homotopy.initial_relaxation > 0.0) ||
      !(homotopy.final_relaxation > 0.0) ||
      !(homotopy.relaxation_reduction > 0.0 &&
        homotopy.relaxation_reduction < 1.0)) {
    summary->message = "the spec's relaxation schedule is not valid";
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
  const InteriorPointSummary last =
      RunStages(options, homotopy, &nlp, problem, summary);
  summary->objective = problem->Objective();
  summary->max_violation = MeasureViolation(
      *problem, homotopy.feasibility_tolerance, &summary->failed_constraint);
  summary->kkt_error = last.kkt_error;
  const int num_stages =
      static_cast<int>(RelaxationSchedule(homotopy, 0.0).size());
  const bool final_stage = summary->stages == num_stages;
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
  summary->time_s = Seconds(start);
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
