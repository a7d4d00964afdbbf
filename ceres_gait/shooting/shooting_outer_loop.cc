#include "ceres_gait/shooting/shooting_outer_loop.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "ceres_gait/solvers/newton_minimizer.h"

namespace ceres_gait {
namespace internal {

namespace {

// Feasible at the final smoothing while the objective still falls
// (ShootingOptions::creep_tolerance): the creep along the kink of
// max(P, 0). The smoothing goes back up and is lowered again from there.
// Otherwise it is lowered while the point is nearly feasible.
void UpdateSmoothing(const ShootingOptions& options,
                     double violation,
                     double value,
                     double objective_before,
                     OuterLoopState* loop,
                     ShootingSolution* solution) {
  const bool falling =
      objective_before - value > options.creep_tolerance * std::abs(value);
  loop->creeping = violation <= options.tolerance &&
                           loop->smoothing <= options.final_smoothing && falling
                       ? loop->creeping + 1
                       : 0;
  if (loop->creeping >= options.creep_outer_iterations &&
      solution->smoothing_restarts < options.max_smoothing_restarts) {
    loop->smoothing = std::clamp(options.finer_grid_smoothing,
                                 options.final_smoothing,
                                 options.initial_smoothing);
    ++solution->smoothing_restarts;
    loop->creeping = 0;
    if (options.verbosity >= 1) {
      std::fprintf(stderr,
                   "  still falling at the final smoothing: smoothing "
                   "back to %.1e\n",
                   loop->smoothing);
    }
  } else if (violation < options.smoothing_violation) {
    // Sharpen the work rate only near feasibility: with an infeasible
    // point a sharp max(.) lets the solve trade violation for work.
    loop->smoothing = std::max(0.1 * loop->smoothing, options.final_smoothing);
  }
}

}  // namespace

bool ResumesCheckpoint(const ShootingSolution* coarse, int m) {
  return coarse != nullptr && coarse->loop.in_progress &&
         coarse->intervals_per_phase == m;
}

void StartFromCoarse(const ShootingSolution& coarse,
                     const ShootingOptions& options,
                     bool resumed,
                     ConstraintSet* constraints,
                     OuterLoopState* loop) {
  loop->smoothing =
      std::clamp(resumed ? coarse.loop.smoothing : options.finer_grid_smoothing,
                 options.final_smoothing,
                 options.initial_smoothing);
  loop->penalty =
      std::clamp(coarse.penalty, options.initial_penalty, options.max_penalty);
  constraints->SetPenalty(loop->penalty);
}

void StartCounters(const ShootingSolution* coarse,
                   bool resumed,
                   OuterLoopState* loop,
                   ShootingSolution* solution) {
  solution->ceres_iterations = 0;
  solution->stationarity = INFINITY;
  solution->smoothing_restarts = 0;
  solution->newton_steps = 0;
  if (resumed) {
    loop->previous_violation = coarse->loop.last_violation;
    loop->previous_objective = coarse->loop.last_objective;
    loop->creeping = coarse->loop.creeping;
    loop->outer = coarse->outer_iterations;
    solution->ceres_iterations = coarse->ceres_iterations;
    solution->smoothing_restarts = coarse->smoothing_restarts;
    solution->newton_steps = coarse->newton_steps;
  }
}

ceres::Solver::Options InnerSolverOptions(const ShootingOptions& options) {
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = options.max_iterations_per_solve;
  solver.num_threads = options.num_threads;
  solver.minimizer_progress_to_stdout = options.verbosity >= 2;
  solver.function_tolerance = 1e-12;
  solver.gradient_tolerance = 1e-12;
  solver.parameter_tolerance = 1e-12;
  return solver;
}

double WorstViolation(const ConstraintSet& constraints, std::string* where) {
  const auto violations = constraints.Violations();
  int group = 0;
  for (int g = 1; g < kNumConstraintGroups; ++g) {
    if (violations[g].max_violation > violations[group].max_violation) {
      group = g;
    }
  }
  *where = std::string(ToString(static_cast<ConstraintGroup>(group))) +
           " at node " + std::to_string(violations[group].knot) + ", row " +
           std::to_string(violations[group].row);
  return violations[group].max_violation;
}

ceres::Solver::Summary SolveInner(const ShootingOptions& options,
                                  const ceres::Solver::Options& solver,
                                  ceres::Problem* problem,
                                  ShootingSolution* solution) {
  ceres::Solver::Summary summary;
  ceres::Solve(solver, problem, &summary);
  solution->ceres_iterations += static_cast<int>(summary.iterations.size());
  if (!summary.iterations.empty()) {
    solution->stationarity = summary.iterations.back().gradient_max_norm;
  }
  if (options.newton_iterations > 0) {
    NewtonOptions newton;
    newton.max_iterations = options.newton_iterations;
    newton.num_threads = options.num_threads;
    NewtonSummary newton_summary;
    if (MinimizeWithNewtonSteps(problem, newton, &newton_summary)) {
      solution->newton_steps += newton_summary.iterations;
      solution->stationarity = newton_summary.gradient_max_norm;
    }
    if (options.verbosity >= 1) {
      std::fprintf(stderr,
                   "  Newton: %d steps, cost %.9e -> %.9e, gradient %.1e, "
                   "%d groups: %s\n",
                   newton_summary.iterations,
                   newton_summary.initial_cost,
                   newton_summary.final_cost,
                   newton_summary.gradient_max_norm,
                   newton_summary.colours,
                   newton_summary.message.c_str());
    }
  }
  return summary;
}

void PrintStart(const ProblemSpec& spec,
                const std::vector<ShootingPhase>& phases,
                const ShootingOptions& options,
                double initial_objective,
                const ConstraintSet& constraints) {
  if (options.verbosity < 1) return;
  std::fprintf(stderr,
               "sequence: %s\n  initial objective %.6f\n",
               DescribeContactSequence(spec, phases).c_str(),
               initial_objective);
  const auto violations = constraints.Violations();
  for (int g = 0; g < kNumConstraintGroups; ++g) {
    std::fprintf(stderr,
                 "  initial %s violation: %.3e at node %d, row %d\n",
                 ToString(static_cast<ConstraintGroup>(g)),
                 violations[g].max_violation,
                 violations[g].knot,
                 violations[g].row);
  }
}

void PrintOuterIteration(const ShootingOptions& options,
                         const OuterLoopState& loop,
                         double violation,
                         const std::string& where,
                         double value,
                         double stationarity,
                         const ceres::Solver::Summary& summary) {
  if (options.verbosity < 1) return;
  std::fprintf(stderr,
               "outer %d: max violation %.3e (%s), objective %.6f, "
               "penalty %.1e, smoothing %.1e, stationarity %.1e, %d Ceres "
               "iterations: %s\n",
               loop.outer,
               violation,
               where.c_str(),
               value,
               loop.penalty,
               loop.smoothing,
               stationarity,
               static_cast<int>(summary.iterations.size()),
               summary.message.c_str());
}

bool AdvanceOuterLoop(const ShootingOptions& options,
                      double violation,
                      double value,
                      ConstraintSet* constraints,
                      OuterLoopState* loop,
                      ShootingSolution* solution) {
  const bool settled =
      std::abs(value - loop->previous_objective) <=
      options.objective_tolerance * std::max(std::abs(value), 1e-12);
  if (violation <= options.tolerance &&
      loop->smoothing <= options.final_smoothing && settled) {
    loop->converged = true;
    // The multipliers of the solution (for a start on a finer grid).
    constraints->UpdateMultipliers();
    return true;
  }
  const double objective_before = loop->previous_objective;
  loop->last_change = std::abs(value - loop->previous_objective) /
                      std::max(std::abs(value), 1e-12);
  loop->previous_objective = value;
  constraints->UpdateMultipliers();
  if (violation > options.tolerance &&
      violation > 0.25 * loop->previous_violation) {
    loop->penalty = std::min(10.0 * loop->penalty, options.max_penalty);
    constraints->SetPenalty(loop->penalty);
  }
  loop->previous_violation = violation;
  UpdateSmoothing(options, violation, value, objective_before, loop, solution);
  return false;
}

std::string OuterLoopMessage(const ShootingOptions& options,
                             const OuterLoopState& loop,
                             bool done,
                             bool still_solving,
                             int outer_done,
                             double max_violation,
                             const std::string& where) {
  std::ostringstream message;
  if (done) {
    message << "Converged: max violation " << max_violation << " after "
            << outer_done << " outer iterations.";
  } else if (still_solving) {
    message << "Checkpoint after outer iteration " << outer_done
            << ", still solving: max violation " << max_violation << " ("
            << where << "), smoothing " << loop.smoothing << ".";
  } else {
    message << "Not converged after " << outer_done
            << " outer iterations: max violation " << max_violation << " ("
            << where << "), smoothing " << loop.smoothing;
    if (max_violation <= options.tolerance &&
        loop.smoothing <= options.final_smoothing) {
      // Feasible: what failed is the settled test.
      message << "; feasible, but the objective still changed by "
              << loop.last_change << " (relative) in the last outer iteration";
    }
    message << ".";
  }
  return message.str();
}

}  // namespace internal
}  // namespace ceres_gait
