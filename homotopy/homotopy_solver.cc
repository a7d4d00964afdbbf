#include "homotopy/homotopy_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "ceres/solver.h"

namespace ceres_gait {
namespace {

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

ceres::Solver::Options StageSolverOptions(const HomotopyOptions& options,
                                          int num_knots) {
  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  solver.function_tolerance = 1e-14;
  solver.gradient_tolerance = 1e-14;
  solver.parameter_tolerance = 1e-14;
  solver.max_num_iterations =
      options.max_iterations_per_stage +
      static_cast<int>(options.stage_iterations_per_knot * num_knots);
  solver.num_threads = options.num_threads;
  solver.minimizer_progress_to_stdout = options.verbosity > 1;
  solver.logging_type =
      options.verbosity > 1 ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  return solver;
}

// The largest of the three violations that decide usability.
double WorstViolation(const HomotopyStage& stage) {
  return std::max({stage.dynamics.max_violation,
                   stage.boundary.max_violation,
                   stage.complementarity.max_violation});
}

bool Feasible(const HomotopyStage& stage, double tolerance) {
  return WorstViolation(stage) <= tolerance;
}

// "dynamics defect 2.1e-03 at knot 17 > 1e-06" for the worst failing group.
std::string FailedConstraint(const HomotopyStage& stage, double tolerance) {
  struct Entry {
    const char* what;
    const GroupViolation* violation;
  };
  const Entry entries[] = {
      {"dynamics defect", &stage.dynamics},
      {"boundary defect", &stage.boundary},
      {"complementarity violation", &stage.complementarity}};
  const Entry* worst = nullptr;
  for (const Entry& entry : entries) {
    if (entry.violation->max_violation > tolerance &&
        (worst == nullptr ||
         entry.violation->max_violation > worst->violation->max_violation)) {
      worst = &entry;
    }
  }
  if (worst == nullptr) return "";
  char line[160];
  std::snprintf(line,
                sizeof(line),
                "%s %.2e at knot %d > %.0e",
                worst->what,
                worst->violation->max_violation,
                worst->violation->knot,
                tolerance);
  return line;
}

double RelativeChange(double previous, double current) {
  const double change = std::abs(current - previous);
  return change <= 1e-12 ? 0.0 : change / std::max(std::abs(previous), 1e-12);
}

}  // namespace

const char* ToString(HomotopyTermination termination) {
  switch (termination) {
    case HomotopyTermination::kNotRun:
      return "NOT_RUN";
    case HomotopyTermination::kInvalidOptions:
      return "INVALID_OPTIONS";
    case HomotopyTermination::kConverged:
      return "CONVERGED";
    case HomotopyTermination::kNotConverged:
      return "NOT_CONVERGED";
    case HomotopyTermination::kFailure:
      return "FAILURE";
  }
  return "UNKNOWN";
}

std::string HomotopyStage::Report() const {
  char line[256];
  std::snprintf(line,
                sizeof(line),
                "stage %2d  eps %8.1e  rho %8.1e  iters %5d %-15s  "
                "objective %11.4e  dyn %8.1e  bnd %8.1e  compl %8.1e "
                "(knot %d)  %7.3f s",
                index,
                relaxation,
                penalty,
                ceres_iterations,
                ceres_termination.c_str(),
                objective,
                dynamics.max_violation,
                boundary.max_violation,
                complementarity.max_violation,
                complementarity.knot,
                time_in_seconds);
  return line;
}

std::string HomotopySummary::BriefReport() const {
  char line[256];
  std::snprintf(line,
                sizeof(line),
                "Homotopy: %s, %zu stages, %d Ceres iterations, %.3f s, %s",
                ToString(termination),
                stages.size(),
                total_ceres_iterations,
                total_time_in_seconds,
                usable ? "usable" : "NOT usable");
  return line;
}

std::string HomotopySummary::FullReport() const {
  std::ostringstream report;
  for (const HomotopyStage& stage : stages) report << stage.Report() << "\n";
  report << BriefReport() << "\n" << message << "\n";
  return report.str();
}

void SolveHomotopy(const HomotopyOptions& options,
                   GaitProblem* problem,
                   HomotopySummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  *summary = HomotopySummary();
  std::string error;
  if (!options.IsValid(&error)) {
    summary->termination = HomotopyTermination::kInvalidOptions;
    summary->message = error;
    summary->total_time_in_seconds = Seconds(start);
    return;
  }
  ConstraintSet* constraints = problem->mutable_constraints();
  const ceres::Solver::Options solver_options =
      StageSolverOptions(options, problem->trajectory().num_knots());

  double relaxation = options.initial_relaxation;
  double penalty = options.initial_penalty;
  constraints->SetPenalty(penalty);
  int final_stages = 0;
  bool failed = false;
  for (int index = 0;; ++index) {
    const auto stage_start = std::chrono::steady_clock::now();
    problem->SetRelaxation(relaxation);
    ceres::Solver::Summary ceres_summary;
    ceres::Solve(solver_options, problem->mutable_problem(), &ceres_summary);

    HomotopyStage stage;
    stage.index = index;
    stage.relaxation = relaxation;
    stage.penalty = penalty;
    stage.ceres_iterations = ceres_summary.num_successful_steps +
                             ceres_summary.num_unsuccessful_steps;
    stage.ceres_termination =
        ceres::TerminationTypeToString(ceres_summary.termination_type);
    stage.objective = problem->Objective();
    const auto violations = constraints->Violations();
    stage.dynamics = violations[static_cast<int>(ConstraintGroup::kDynamics)];
    stage.boundary = violations[static_cast<int>(ConstraintGroup::kBoundary)];
    stage.contact_residual =
        violations[static_cast<int>(ConstraintGroup::kContact)];
    stage.complementarity = problem->ComplementarityViolation();
    stage.time_in_seconds = Seconds(stage_start);

    summary->total_ceres_iterations += stage.ceres_iterations;
    summary->residual_evaluation_time_in_seconds +=
        ceres_summary.residual_evaluation_time_in_seconds;
    summary->jacobian_evaluation_time_in_seconds +=
        ceres_summary.jacobian_evaluation_time_in_seconds;
    summary->linear_solver_time_in_seconds +=
        ceres_summary.linear_solver_time_in_seconds;
    summary->preprocessor_time_in_seconds +=
        ceres_summary.preprocessor_time_in_seconds;
    if (options.verbosity > 0) std::cerr << stage.Report() << std::endl;

    const bool ceres_failed =
        ceres_summary.termination_type == ceres::FAILURE ||
        !problem->trajectory().AllFinite();
    const HomotopyStage* previous =
        summary->stages.empty() ? nullptr : &summary->stages.back();
    const bool at_final = relaxation <= options.final_relaxation;
    summary->stages.push_back(stage);
    if (ceres_failed) {
      failed = true;
      summary->message = "Ceres solve failed at stage " +
                         std::to_string(index) + ": " + ceres_summary.message;
      break;
    }
    if (!constraints->UpdateMultipliers()) {
      failed = true;
      summary->message = "a constraint could not be evaluated at stage " +
                         std::to_string(index);
      break;
    }
    if (!at_final) {
      relaxation = std::max(relaxation * options.relaxation_reduction,
                            options.final_relaxation);
      continue;
    }
    ++final_stages;
    const bool previous_final =
        previous != nullptr && previous->relaxation <= options.final_relaxation;
    if (previous_final) {
      summary->final_objective_change =
          RelativeChange(previous->objective, stage.objective);
      if (Feasible(stage, options.feasibility_tolerance) &&
          Feasible(*previous, options.feasibility_tolerance) &&
          summary->final_objective_change <= options.cost_change_tolerance) {
        break;
      }
      if (WorstViolation(stage) >
          options.stall_ratio * WorstViolation(*previous)) {
        penalty =
            std::min(penalty * options.penalty_growth, options.max_penalty);
        constraints->SetPenalty(penalty);
      }
    }
    if (final_stages >= options.max_polish_stages + 1) break;
  }

  const HomotopyStage& last = summary->stages.back();
  const HomotopyStage* before_last =
      summary->stages.size() >= 2 ? &summary->stages[summary->stages.size() - 2]
                                  : nullptr;
  const bool final_two = before_last != nullptr &&
                         before_last->relaxation <= options.final_relaxation &&
                         last.relaxation <= options.final_relaxation;
  summary->usable =
      !failed && final_two && Feasible(last, options.feasibility_tolerance) &&
      Feasible(*before_last, options.feasibility_tolerance) &&
      summary->final_objective_change <= options.cost_change_tolerance &&
      constraints->MultipliersFinite();
  summary->failed_constraint =
      FailedConstraint(last, options.feasibility_tolerance);
  if (failed) {
    summary->termination = HomotopyTermination::kFailure;
  } else if (summary->usable) {
    summary->termination = HomotopyTermination::kConverged;
    summary->message = "Converged: feasible at the final relaxation.";
  } else {
    summary->termination = HomotopyTermination::kNotConverged;
    if (!summary->failed_constraint.empty()) {
      summary->message = "Not usable: " + summary->failed_constraint;
    } else if (!constraints->MultipliersFinite()) {
      summary->message = "Not usable: non-finite multipliers";
    } else {
      summary->message = "Not usable: the objective still changed by " +
                         std::to_string(summary->final_objective_change) +
                         " over the last stage";
    }
  }
  summary->total_time_in_seconds = Seconds(start);
}

}  // namespace ceres_gait
