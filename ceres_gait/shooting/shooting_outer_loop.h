// The model-independent steps of the augmented-Lagrangian outer loop of a
// multiple-shooting solve (ceres_gait/shooting/multiple_shooting.h, which
// describes the loop): the inner solve, the measures of the current point,
// the update of the multipliers, the penalty and the softplus smoothing
// after each inner solve, and the solution's message. The model's part (the
// exact work, the samples) is in multiple_shooting.cc.
//
// Internal to the shooting: not part of the public API.
#ifndef CERES_GAIT_SHOOTING_SHOOTING_OUTER_LOOP_H_
#define CERES_GAIT_SHOOTING_SHOOTING_OUTER_LOOP_H_

#include <limits>
#include <string>
#include <vector>

#include "ceres/problem.h"
#include "ceres/solver.h"
#include "ceres_gait/shooting/multiple_shooting.h"
#include "ceres_gait/solvers/constraint_set.h"

namespace ceres_gait {
namespace internal {

// What the outer loop carries from one outer iteration to the next.
struct OuterLoopState {
  // The softplus width delta of the work rate, which the flow residuals read
  // through a pointer at every evaluation, and the penalty of every group.
  double smoothing = 0.0;
  double penalty = 0.0;
  // The violation and the objective after the last outer iteration
  // (infinite before the first).
  double previous_violation = std::numeric_limits<double>::infinity();
  double previous_objective = std::numeric_limits<double>::infinity();
  // Outer iterations in a row feasible at the final smoothing with the
  // objective still falling (the creep), and the last relative change of
  // the objective.
  int creeping = 0;
  double last_change = std::numeric_limits<double>::infinity();
  // Outer iterations done, and whether the last one converged.
  int outer = 0;
  bool converged = false;
};

// Whether `coarse` (null: a start from the collocation) is a checkpoint
// continued on its own grid of m intervals per phase, whose outer loop goes
// on from the state it stopped in (ShootingSolution::loop).
bool ResumesCheckpoint(const ShootingSolution* coarse, int m);

// The smoothing and the penalty a solve on a finer grid (or a continued
// checkpoint) starts from: the coarse solution's, clamped to the options'
// ranges. Sets the penalty of `constraints`; the multipliers are the
// caller's (TransferMultipliers).
void StartFromCoarse(const ShootingSolution& coarse,
                     const ShootingOptions& options,
                     bool resumed,
                     ConstraintSet* constraints,
                     OuterLoopState* loop);

// The counters of `solution` at the start of the loop: zero, or the
// checkpoint's when it is `resumed`, with the loop state it stopped in.
void StartCounters(const ShootingSolution* coarse,
                   bool resumed,
                   OuterLoopState* loop,
                   ShootingSolution* solution);

// The Ceres options of each inner solve.
ceres::Solver::Options InnerSolverOptions(const ShootingOptions& options);

// The largest violation over the groups of `constraints`, and in *where the
// group, node and row where it is.
double WorstViolation(const ConstraintSet& constraints, std::string* where);

// One inner solve of `problem`: Ceres, then the Newton steps the options ask
// for; counts the iterations and records the stationarity in `solution`.
// Returns Ceres's summary.
ceres::Solver::Summary SolveInner(const ShootingOptions& options,
                                  const ceres::Solver::Options& solver,
                                  ceres::Problem* problem,
                                  ShootingSolution* solution);

// With verbosity >= 1: the sequence, the start's objective and its worst
// violation per group, on stderr.
void PrintStart(const ProblemSpec& spec,
                const std::vector<ShootingPhase>& phases,
                const ShootingOptions& options,
                double initial_objective,
                const ConstraintSet& constraints);

// With verbosity >= 1: one line for the outer iteration that ended at
// `violation` (at `where`) and objective `value`, on stderr.
void PrintOuterIteration(const ShootingOptions& options,
                         const OuterLoopState& loop,
                         double violation,
                         const std::string& where,
                         double value,
                         double stationarity,
                         const ceres::Solver::Summary& summary);

// After an inner solve that ended at `violation` and objective `value`:
// true, with the multipliers updated, when the solve has converged
// (feasible at the final smoothing with a settled objective); otherwise
// updates the multipliers, raises the penalty when the violation did not
// fall by 4x, and lowers the smoothing (or raises it again on a creep,
// counted in solution->smoothing_restarts), and returns false.
bool AdvanceOuterLoop(const ShootingOptions& options,
                      double violation,
                      double value,
                      ConstraintSet* constraints,
                      OuterLoopState* loop,
                      ShootingSolution* solution);

// The solution's message after outer_done outer iterations: converged
// (done), a checkpoint of a solve that goes on (still_solving), or not
// converged, with the worst violation and where it is.
std::string OuterLoopMessage(const ShootingOptions& options,
                             const OuterLoopState& loop,
                             bool done,
                             bool still_solving,
                             int outer_done,
                             double max_violation,
                             const std::string& where);

}  // namespace internal
}  // namespace ceres_gait

#endif  // CERES_GAIT_SHOOTING_SHOOTING_OUTER_LOOP_H_
