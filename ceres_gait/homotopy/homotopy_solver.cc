// SolveHomotopy (ceres_gait/homotopy/homotopy_solver.h): the one outer loop
// of the collocation. It dispatches each grid to its method (the interior
// point: interior_point_grid.h; the augmented Lagrangian's stage loop with
// its back-off: here), and runs the mesh continuation and the restarts from
// the solution around them, for both.
#include "ceres_gait/homotopy/homotopy_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <unordered_set>

#include "ceres/ordered_groups.h"
#include "ceres/solver.h"
#include "ceres_gait/homotopy/homotopy_stage_record.h"
#include "ceres_gait/homotopy/interior_point_grid.h"
#include "ceres_gait/numerics/seconds_since.h"

namespace ceres_gait {
namespace {

using homotopy_internal::Measure;
using homotopy_internal::RelativeChange;
using homotopy_internal::ReportProgress;
using homotopy_internal::SolveOnGridWithInteriorPoint;

ceres::Solver::Options StageSolverOptions(const HomotopyOptions& options,
                                          int num_knots) {
  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = options.trust_region_strategy == "dogleg"
                                          ? ceres::DOGLEG
                                          : ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = options.linear_solver == "sparse_schur"
                                  ? ceres::SPARSE_SCHUR
                                  : ceres::SPARSE_NORMAL_CHOLESKY;
  // IsValid() has accepted the name.
  ParseSparseLinearAlgebra(options.sparse_linear_algebra,
                           &solver.sparse_linear_algebra_library_type);
  solver.function_tolerance = options.stage_function_tolerance;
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

// The elimination ordering of SPARSE_SCHUR: the contact-force blocks lambda_k
// first (no residual holds two of them, so they form an independent set),
// every other variable block second. Ceres drops constant blocks from a user
// ordering, so it is rebuilt before every Solve (a held h changes the set).
std::shared_ptr<ceres::ParameterBlockOrdering> ForceEliminationOrdering(
    GaitProblem* problem) {
  ceres::Problem* ceres_problem = problem->mutable_problem();
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  std::vector<double*> blocks;
  ceres_problem->GetParameterBlocks(&blocks);
  std::unordered_set<const double*> forces;
  Trajectory* trajectory = problem->mutable_trajectory();
  if (trajectory->num_contact_forces() > 0) {
    for (int k = 0; k < trajectory->num_knots(); ++k) {
      forces.insert(trajectory->lambda(k));
    }
  }
  for (double* block : blocks) {
    if (ceres_problem->IsParameterBlockConstant(block)) continue;
    ordering->AddElementToGroup(block, forces.count(block) > 0 ? 0 : 1);
  }
  return ordering;
}

bool Feasible(const HomotopyStage& stage, double tolerance) {
  return stage.WorstViolation() <= tolerance;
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
      {"limit violation", &stage.limits},
      {"friction violation", &stage.friction},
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
    case HomotopyTermination::kInterrupted:
      return "INTERRUPTED";
  }
  return "UNKNOWN";
}

double HomotopyStage::WorstViolation() const {
  return std::max({dynamics.max_violation,
                   boundary.max_violation,
                   limits.max_violation,
                   friction.max_violation,
                   complementarity.max_violation});
}

std::string HomotopyStage::Report() const {
  char line[256];
  std::snprintf(line,
                sizeof(line),
                "stage %2d  eps %8.1e  rho %8.1e  iters %5d %-15s  "
                "objective %11.4e  grad %8.1e  dyn %8.1e  bnd %8.1e  lim %8.1e "
                " fric %8.1e  "
                "compl %8.1e (knot %d)  %7.3f s",
                index,
                relaxation,
                penalty,
                ceres_iterations,
                ceres_termination.c_str(),
                objective,
                gradient_max_norm,
                dynamics.max_violation,
                boundary.max_violation,
                limits.max_violation,
                friction.max_violation,
                complementarity.max_violation,
                complementarity.knot,
                time_in_seconds);
  return line;
}

std::string HomotopySummary::BriefReport() const {
  char line[256];
  std::snprintf(line,
                sizeof(line),
                "Homotopy (%s): %s, %zu stages, %d iterations, %.3f s, %s",
                method.empty() ? "not run" : method.c_str(),
                ToString(termination),
                stages.size(),
                total_ceres_iterations,
                total_time_in_seconds,
                usable ? "usable" : "NOT usable");
  std::string report = line;
  if (num_restarts > 0) {
    report += " (" + std::to_string(num_restarts_kept) + " of " +
              std::to_string(num_restarts) + " restarts kept)";
  }
  if (coarse_knots.empty()) return report;
  std::string mesh = " (after mesh continuation on";
  for (int knots : coarse_knots) mesh += " " + std::to_string(knots);
  mesh += " knots, " + std::to_string(num_coarse_stages) + " stages)";
  return report + mesh;
}

std::string HomotopySummary::FullReport() const {
  std::ostringstream report;
  for (const HomotopyStage& stage : stages) report << stage.Report() << "\n";
  report << BriefReport() << "\n" << message << "\n";
  if (!method_fallback.empty()) {
    report << "interior point not used: " << method_fallback << "\n";
  }
  return report.str();
}

namespace {

// Everything a stage changes: the iterate, the multipliers, the penalty.
struct Snapshot {
  Trajectory trajectory;
  std::vector<double> multipliers;
  double penalty = 0.0;
};

Snapshot Save(const GaitProblem& problem, double penalty) {
  return {problem.trajectory(), problem.constraints().Multipliers(), penalty};
}

void Restore(const Snapshot& snapshot, GaitProblem* problem) {
  problem->mutable_trajectory()->CopyValuesFrom(snapshot.trajectory);
  problem->mutable_constraints()->SetMultipliers(snapshot.multipliers);
  problem->mutable_constraints()->SetPenalty(snapshot.penalty);
}

// Aborts a Ceres solve once HomotopyOptions::stop_requested is set.
class StopWhenRequested : public ceres::IterationCallback {
 public:
  explicit StopWhenRequested(const HomotopyOptions& options)
      : options_(options) {}
  ceres::CallbackReturnType operator()(
      const ceres::IterationSummary& /*summary*/) override {
    return options_.StopRequested() ? ceres::SOLVER_ABORT
                                    : ceres::SOLVER_CONTINUE;
  }

 private:
  const HomotopyOptions& options_;
};

// The state of the stage loop of one grid (SolveOnGrid).
struct GridLoop {
  double penalty = 0.0;
  // The relaxation of the last successful stage (a virtual one before stage
  // 0), the point it left, and the relaxation to try next.
  double previous_relaxation = 0.0;
  Snapshot previous_point;
  double relaxation = 0.0;
  int consecutive_backoffs = 0;
  int final_stages = 0;
  bool failed = false;
  bool interrupted = false;
  // The best usable point seen: feasible at the final relaxation in two
  // consecutive stages with a settled objective.
  std::unique_ptr<Snapshot> best_usable;
  HomotopyStage best_usable_stage;
  // Copies, not pointers into summary->stages (which reallocates).
  std::unique_ptr<HomotopyStage> last_good;
};

// Sets the relaxation and smoothing of the loop's next stage and runs its
// Ceres solve.
void SolveStage(const HomotopyOptions& options,
                const ceres::Solver::Options& solver_options,
                const GridLoop& loop,
                GaitProblem* problem,
                ceres::Solver::Summary* ceres_summary) {
  problem->SetRelaxation(loop.relaxation);
  problem->SetSmoothing(std::max(loop.relaxation, options.smoothing_floor));
  // A free h is held until the first stage has succeeded (a retried first
  // stage holds it too).
  problem->HoldTimeStep(loop.last_good == nullptr);
  ceres::Solver::Options stage_options = solver_options;
  if (loop.relaxation > options.final_relaxation) {
    stage_options.function_tolerance =
        std::max(options.stage_function_tolerance,
                 options.intermediate_function_tolerance);
  }
  if (stage_options.linear_solver_type == ceres::SPARSE_SCHUR) {
    stage_options.linear_solver_ordering = ForceEliminationOrdering(problem);
  }
  ceres::Solve(stage_options, problem->mutable_problem(), ceres_summary);
}

// The record of a stage just solved, its effort added to *summary.
HomotopyStage RecordStage(int index,
                          const GridLoop& loop,
                          const ceres::Solver::Summary& ceres_summary,
                          const GaitProblem& problem,
                          HomotopySummary* summary) {
  HomotopyStage stage;
  stage.index = index;
  stage.relaxation = loop.relaxation;
  stage.penalty = loop.penalty;
  // Both counts are -1 when Ceres failed before its first iteration.
  stage.ceres_iterations = std::max(0, ceres_summary.num_successful_steps) +
                           std::max(0, ceres_summary.num_unsuccessful_steps);
  stage.ceres_termination =
      ceres::TerminationTypeToString(ceres_summary.termination_type);
  if (!ceres_summary.iterations.empty()) {
    stage.gradient_max_norm = ceres_summary.iterations.back().gradient_max_norm;
  }
  Measure(problem, &stage);
  summary->total_ceres_iterations += stage.ceres_iterations;
  summary->total_residual_evaluations +=
      std::max(0, ceres_summary.num_residual_evaluations);
  summary->total_jacobian_evaluations +=
      std::max(0, ceres_summary.num_jacobian_evaluations);
  summary->residual_evaluation_time_in_seconds +=
      ceres_summary.residual_evaluation_time_in_seconds;
  summary->jacobian_evaluation_time_in_seconds +=
      ceres_summary.jacobian_evaluation_time_in_seconds;
  summary->linear_solver_time_in_seconds +=
      ceres_summary.linear_solver_time_in_seconds;
  summary->preprocessor_time_in_seconds +=
      ceres_summary.preprocessor_time_in_seconds;
  return stage;
}

// A failed stage: back to the previous point, and either a smaller
// relaxation step next or, after max_backoffs in a row, the end of the loop
// (true).
bool BackOff(const HomotopyOptions& options,
             const std::string& ceres_message,
             HomotopyStage* stage,
             GridLoop* loop,
             GaitProblem* problem,
             HomotopySummary* summary) {
  stage->backed_off = loop->consecutive_backoffs < options.max_backoffs;
  summary->stages.push_back(*stage);
  ReportProgress(options, problem->trajectory().num_knots(), *stage);
  Restore(loop->previous_point, problem);
  loop->penalty = loop->previous_point.penalty;
  if (!stage->backed_off) {
    loop->failed = true;
    summary->message = "stage " + std::to_string(stage->index) + " failed " +
                       std::to_string(loop->consecutive_backoffs + 1) +
                       " times in a row: " + ceres_message;
    return true;
  }
  ++loop->consecutive_backoffs;
  ++summary->num_backoffs;
  loop->relaxation = std::sqrt(loop->previous_relaxation * loop->relaxation);
  return false;
}

// After a successful stage: the next relaxation, or at the final one the
// usable test and the penalty update. True when the loop ends.
bool Advance(const HomotopyOptions& options,
             const HomotopyStage& stage,
             GridLoop* loop,
             GaitProblem* problem,
             HomotopySummary* summary) {
  const std::unique_ptr<HomotopyStage> previous = std::move(loop->last_good);
  loop->last_good = std::make_unique<HomotopyStage>(stage);
  loop->previous_relaxation = loop->relaxation;
  loop->previous_point = Save(*problem, loop->penalty);
  if (loop->relaxation > options.final_relaxation) {
    loop->relaxation = std::max(loop->relaxation * options.relaxation_reduction,
                                options.final_relaxation);
    return false;
  }
  ++loop->final_stages;
  const bool previous_final =
      previous != nullptr && previous->relaxation <= options.final_relaxation;
  if (previous_final) {
    summary->final_objective_change =
        RelativeChange(previous->objective, stage.objective);
    const bool usable =
        Feasible(stage, options.feasibility_tolerance) &&
        Feasible(*previous, options.feasibility_tolerance) &&
        summary->final_objective_change <= options.cost_change_tolerance;
    if (usable && (loop->best_usable == nullptr ||
                   stage.objective <= loop->best_usable_stage.objective)) {
      loop->best_usable = std::make_unique<Snapshot>(loop->previous_point);
      loop->best_usable_stage = stage;
    }
    if (usable) return true;
    // Raise rho only for feasibility: a feasible point whose objective
    // still drifts needs iterations, not a stiffer penalty (at rho = 1e6
    // the biped's cost crept by 1e-4 per 1000 iterations).
    if (!Feasible(stage, options.feasibility_tolerance) &&
        stage.WorstViolation() >
            options.stall_ratio * previous->WorstViolation()) {
      loop->penalty =
          std::min(loop->penalty * options.penalty_growth, options.max_penalty);
      problem->mutable_constraints()->SetPenalty(loop->penalty);
    }
  }
  return loop->final_stages >= options.max_polish_stages + 1;
}

// The returned point (the last one, unless an earlier usable point is
// better, or the last one is not usable) and the verdict.
void FinishGrid(const HomotopyOptions& options,
                const GridLoop& loop,
                GaitProblem* problem,
                HomotopySummary* summary) {
  summary->final_point =
      loop.last_good != nullptr ? *loop.last_good : HomotopyStage();
  const bool last_is_best =
      loop.best_usable != nullptr && loop.last_good != nullptr &&
      loop.last_good->index == loop.best_usable_stage.index;
  if (loop.best_usable != nullptr && !last_is_best) {
    Restore(*loop.best_usable, problem);
    summary->final_point = loop.best_usable_stage;
  }
  if (loop.last_good == nullptr) Measure(*problem, &summary->final_point);
  summary->usable = loop.best_usable != nullptr;
  summary->failed_constraint =
      FailedConstraint(summary->final_point, options.feasibility_tolerance);
  if (summary->usable) {
    summary->termination = HomotopyTermination::kConverged;
    summary->message =
        last_is_best ? "Converged: feasible at the final relaxation."
                     : "Converged: returned the best usable point (stage " +
                           std::to_string(loop.best_usable_stage.index) + ").";
  } else if (loop.failed) {
    summary->termination = HomotopyTermination::kFailure;
  } else {
    summary->termination = HomotopyTermination::kNotConverged;
    if (!summary->failed_constraint.empty()) {
      summary->message = "Not usable: " + summary->failed_constraint;
    } else {
      summary->message = "Not usable: the objective still changed by " +
                         std::to_string(summary->final_objective_change) +
                         " over the last stage";
    }
  }
}

void SolveOnGrid(const HomotopyOptions& options,
                 GaitProblem* problem,
                 HomotopySummary* summary);
void AddEffort(const HomotopySummary& other, HomotopySummary* summary);

// HomotopyOptions::first_stage "augmented_lagrangian": stage 0 by the
// augmented Lagrangian (epsilon_0 as the final relaxation, one polishing
// stage), its stages and effort added to *summary; the problem keeps the
// point it reached, usable or not.
void SolveFirstStageWithAugmentedLagrangian(const HomotopyOptions& options,
                                            GaitProblem* problem,
                                            HomotopySummary* summary) {
  HomotopyOptions first = options;
  first.method = "augmented_lagrangian";
  first.final_relaxation = options.initial_relaxation;
  first.max_polish_stages = 1;
  first.max_restarts = 0;
  HomotopySummary stage;
  SolveOnGrid(first, problem, &stage);
  summary->stages = stage.stages;
  AddEffort(stage, summary);
}

// The homotopy on the problem's own grid, from its current point.
void SolveOnGrid(const HomotopyOptions& options,
                 GaitProblem* problem,
                 HomotopySummary* summary) {
  summary->method = options.method;
  if (options.method == "interior_point" &&
      options.first_stage == "augmented_lagrangian") {
    SolveFirstStageWithAugmentedLagrangian(options, problem, summary);
  }
  if (options.method == "interior_point") {
    std::string reason;
    if (SolveOnGridWithInteriorPoint(options, problem, summary, &reason)) {
      return;
    }
    summary->method = "augmented_lagrangian";
    summary->method_fallback = reason;
    if (options.verbosity > 0) {
      std::cerr << "interior point: " << reason
                << "; solving with augmented_lagrangian" << std::endl;
    }
  }
  const auto start = std::chrono::steady_clock::now();
  const int num_knots = problem->trajectory().num_knots();
  ceres::Solver::Options solver_options =
      StageSolverOptions(options, num_knots);
  StopWhenRequested stop_when_requested(options);
  if (options.stop_requested != nullptr) {
    solver_options.callbacks.push_back(&stop_when_requested);
  }
  GridLoop loop;
  loop.penalty = options.initial_penalty;
  problem->mutable_constraints()->SetPenalty(loop.penalty);
  loop.previous_relaxation =
      options.initial_relaxation / options.relaxation_reduction;
  loop.previous_point = Save(*problem, loop.penalty);
  loop.relaxation = options.initial_relaxation;

  for (int index = 0;; ++index) {
    if (options.StopRequested()) break;
    const auto stage_start = std::chrono::steady_clock::now();
    ceres::Solver::Summary ceres_summary;
    SolveStage(options, solver_options, loop, problem, &ceres_summary);
    HomotopyStage stage =
        RecordStage(index, loop, ceres_summary, *problem, summary);
    stage.time_in_seconds = SecondsSince(stage_start);
    if (options.StopRequested()) {
      // The aborted stage is logged; the point of the last completed one
      // is returned.
      summary->stages.push_back(stage);
      Restore(loop.previous_point, problem);
      break;
    }
    const bool stage_failed =
        ceres_summary.termination_type == ceres::FAILURE ||
        !problem->trajectory().AllFinite() ||
        !problem->mutable_constraints()->UpdateMultipliers() ||
        !problem->constraints().MultipliersFinite();
    if (stage_failed) {
      if (BackOff(options,
                  ceres_summary.message,
                  &stage,
                  &loop,
                  problem,
                  summary)) {
        break;
      }
      continue;
    }
    loop.consecutive_backoffs = 0;
    summary->stages.push_back(stage);
    ReportProgress(options, num_knots, stage);
    if (Advance(options, stage, &loop, problem, summary)) break;
  }
  problem->HoldTimeStep(false);
  FinishGrid(options, loop, problem, summary);
  summary->total_time_in_seconds = SecondsSince(start);
}

// Adds the work of `other` (iterations, evaluations, Ceres's time split,
// back-offs) to `summary`.
void AddEffort(const HomotopySummary& other, HomotopySummary* summary) {
  summary->total_ceres_iterations += other.total_ceres_iterations;
  summary->total_residual_evaluations += other.total_residual_evaluations;
  summary->total_jacobian_evaluations += other.total_jacobian_evaluations;
  summary->residual_evaluation_time_in_seconds +=
      other.residual_evaluation_time_in_seconds;
  summary->jacobian_evaluation_time_in_seconds +=
      other.jacobian_evaluation_time_in_seconds;
  summary->linear_solver_time_in_seconds += other.linear_solver_time_in_seconds;
  summary->hessian_time_in_seconds += other.hessian_time_in_seconds;
  summary->num_factorizations += other.num_factorizations;
  summary->preprocessor_time_in_seconds += other.preprocessor_time_in_seconds;
  summary->num_backoffs += other.num_backoffs;
}

// Restarts from a usable solution (HomotopyOptions::max_restarts): each one
// zeroes the multipliers, resets the penalty and runs the schedule again
// from restart_relaxation; it is kept while it stays usable and lowers the
// objective by more than restart_gain. The stages of every restart are
// appended to summary->stages (numbered on), kept or not.
void RestartFromSolution(const HomotopyOptions& options,
                         GaitProblem* problem,
                         HomotopySummary* summary) {
  HomotopyOptions restart_options = options;
  restart_options.initial_relaxation =
      std::min(std::max(options.restart_relaxation, options.final_relaxation),
               options.initial_relaxation);
  ConstraintSet* constraints = problem->mutable_constraints();
  for (int r = 0; r < options.max_restarts && summary->IsSolutionUsable();
       ++r) {
    const Snapshot kept =
        Save(*problem, *constraints->penalty(ConstraintGroup::kDynamics));
    constraints->SetMultipliers(
        std::vector<double>(kept.multipliers.size(), 0.0));
    HomotopySummary restart;
    restart_options.progress_label =
        options.progress_label + " restart " + std::to_string(r + 1);
    SolveOnGrid(restart_options, problem, &restart);
    ++summary->num_restarts;
    AddEffort(restart, summary);
    const int offset = static_cast<int>(summary->stages.size());
    for (HomotopyStage stage : restart.stages) {
      stage.index += offset;
      summary->stages.push_back(stage);
    }
    const double previous = summary->final_point.objective;
    const bool gained =
        restart.IsSolutionUsable() &&
        restart.final_point.objective <
            previous - options.restart_gain * std::abs(previous);
    if (options.verbosity > 0) {
      std::cerr << "restart " << r + 1 << ": objective " << previous << " -> "
                << restart.final_point.objective
                << (restart.IsSolutionUsable() ? "" : " (not usable)")
                << (gained ? ", kept" : ", not kept") << std::endl;
    }
    if (!gained) {
      Restore(kept, problem);
      break;
    }
    ++summary->num_restarts_kept;
    summary->final_point = restart.final_point;
    summary->final_point.index += offset;
    summary->final_objective_change = restart.final_objective_change;
    summary->message = "Converged: feasible at the final relaxation, after " +
                       std::to_string(summary->num_restarts_kept) +
                       " restart(s).";
  }
}

// The knots of the next coarser grid of mesh continuation, or 0 when
// `problem` is not coarsened.
int CoarserKnots(const HomotopyOptions& options, const GaitProblem& problem) {
  const int knots = problem.trajectory().num_knots();
  if (options.mesh_continuation_knots <= 0 ||
      knots <= options.mesh_continuation_knots ||
      !problem.spec().tracking.empty()) {
    return 0;
  }
  // A level less than twice the coarsest would only add a level of almost
  // the same size: go to the coarsest directly.
  const int coarser =
      static_cast<int>(std::lround((knots - 1) * options.mesh_coarsening)) + 1;
  return coarser < 2 * options.mesh_continuation_knots
             ? options.mesh_continuation_knots
             : coarser;
}

// Mesh continuation: solves the problem on a grid of `coarse_knots` knots
// over the same duration (h and its bounds scaled), starting from the
// problem's point resampled; when that is usable, its solution resampled
// becomes the problem's point and true is returned (otherwise the point is
// left as it was). *coarse holds what the coarse solve did either way.
bool SolveOnCoarserGrid(const HomotopyOptions& options,
                        int coarse_knots,
                        GaitProblem* problem,
                        HomotopySummary* coarse) {
  const int knots = problem->trajectory().num_knots();
  ProblemSpec spec = problem->spec();
  SetKnots(coarse_knots, &spec);
  const Trajectory guess = problem->trajectory().Resampled(coarse_knots);
  std::unique_ptr<GaitProblem> coarse_problem;
  std::string error;
  if (!BuildGaitProblem(spec, &guess, &coarse_problem, &error)) {
    coarse->message = "mesh continuation: cannot build the grid of " +
                      std::to_string(coarse_knots) + " knots: " + error;
    return false;
  }
  // Restarts polish the returned solution only, not the coarse levels.
  HomotopyOptions coarse_options = options;
  coarse_options.max_restarts = 0;
  SolveHomotopy(coarse_options, coarse_problem.get(), coarse);
  if (!coarse->IsSolutionUsable()) return false;
  problem->mutable_trajectory()->CopyValuesFrom(
      coarse_problem->trajectory().Resampled(knots));
  return true;
}

}  // namespace

void SolveHomotopy(const HomotopyOptions& options,
                   GaitProblem* problem,
                   HomotopySummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  *summary = HomotopySummary();
  std::string error;
  if (!options.IsValid(&error)) {
    summary->termination = HomotopyTermination::kInvalidOptions;
    summary->message = error;
    summary->total_time_in_seconds = SecondsSince(start);
    return;
  }
  HomotopyOptions grid_options = options;
  HomotopySummary coarse;
  const int coarse_knots = CoarserKnots(options, *problem);
  if (coarse_knots > 0) {
    // On failure the problem's point is untouched: its own initial guess.
    if (SolveOnCoarserGrid(options, coarse_knots, problem, &coarse)) {
      grid_options.initial_relaxation = std::min(
          std::max(options.mesh_initial_relaxation, options.final_relaxation),
          options.initial_relaxation);
    }
    if (options.verbosity > 0) {
      std::cerr << "mesh continuation: " << coarse_knots << " knots "
                << (coarse.IsSolutionUsable() ? "usable" : "NOT usable")
                << ", now " << problem->trajectory().num_knots() << " knots"
                << std::endl;
    }
  }
  SolveOnGrid(grid_options, problem, summary);
  RestartFromSolution(options, problem, summary);
  if (coarse_knots > 0) {
    summary->coarse_knots = coarse.coarse_knots;
    summary->coarse_knots.push_back(coarse_knots);
    summary->num_coarse_stages =
        coarse.num_coarse_stages + static_cast<int>(coarse.stages.size());
    AddEffort(coarse, summary);
  }
  if (options.StopRequested()) {
    summary->termination = HomotopyTermination::kInterrupted;
    summary->usable = false;
    summary->message = "interrupted";
  }
  summary->total_time_in_seconds = SecondsSince(start);
}

}  // namespace ceres_gait
