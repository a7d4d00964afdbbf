// Multiple shooting with a prescribed contact sequence: the accurate
// reference for a collocation result (the role MUSCOD plays in the paper).
//
// The contact sequence is an input: phases, each with a constant set of
// closed contacts, taken from a collocation result (ContactSequenceOf) or
// given explicitly. Each phase has a free duration and `intervals_per_phase`
// shooting intervals, integrated by fixed-step RK4 on the contact-
// constrained dynamics (ceres_gait/residuals/shooting_interval_flow.h; the
// residuals: ceres_gait/residuals/shooting_interval_spec.h); torques are
// linear over each interval and continuous within a phase. The problem's own
// conditions apply: its fixed initial values, locked coordinates, coordinate
// limits, its periodic or mirrored half-stride boundary with the average speed,
// and its cost (positive work W or cost of transport W / (v D)). Phase
// boundaries carry the event conditions (gap 0 at a touchdown, normal force 0
// at a lift-off) and the plastic impact map. Nodes must satisfy the unilateral
// conditions of their phase (open feet above ground, closed feet pushing,
// inside the friction cone).
//
// Open feet stay above the ground between the nodes as well (at every RK4
// step: interior_clearance).
//
// Two optimisers solve it (ShootingOptions::method). The default, the
// interior point, takes the work in exact epigraph form and every condition
// as a hard row of one NLP read off the residual blocks, and ends at a KKT
// point. The augmented Lagrangian, kept for comparison, makes every
// condition an augmented-Lagrangian constraint
// (ceres_gait/residuals/augmented_lagrangian_cost_function.h); its outer loop
// updates the multipliers, raises the penalty when the violation does not
// fall by 4x, and lowers the softplus smoothing delta of the work rate to its
// floor, until the violation is below `tolerance` at the final delta and the
// objective has settled. A solve that is feasible there but still creeps goes
// back to a larger delta once (max_smoothing_restarts). The penalty is raised
// only while the violation is above the tolerance.
#ifndef CERES_GAIT_SHOOTING_MULTIPLE_SHOOTING_H_
#define CERES_GAIT_SHOOTING_MULTIPLE_SHOOTING_H_

#include <atomic>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "ceres_gait/shooting/node_spacing.h"
#include "ceres_gait/transcription/problem_spec.h"
#include "ceres_gait/transcription/trajectory.h"

namespace ceres_gait {

// Where a cyclic shooting problem starts (ShootingOptions::time_gauge):
//   kLegCrossing    where the legs cross: the mirrored end's
//                   alpha_L = alpha_R row, the collocation's gauge (a
//                   periodic problem then has no gauge). It puts the
//                   crossing in the phase the sequence starts in.
//   kMiddleOfPhase  the middle of the joined phase: T_0 = T_last
//                   (EqualDurations), without the crossing row.
//   kAutomatic      the middle of the phase when that phase is a flight (a
//                   half stride of a run taken from a collocation that
//                   crosses in flight) or the problem has no crossing row,
//                   the crossing otherwise.
// Measured on the biped (8 intervals, RK4 4;
// docs/experiments/shooting_optimality.md and shooting_grids.md): with the
// crossing gauge, the running sequence flight, L, flight pushed its first
// flight to min_phase_duration and stopped infeasible on the crossing row at v
// = 0.25 and 0.5, and settled at COT 0.097179 at v = 1.0; held in the middle of
// the flight, all three converged (v = 1.0: 0.082955). The v = 0.25 walk (L,
// LR, R) converged with the crossing gauge (0.016924) and still crept after 40
// outer iterations in the middle one (0.01737).
enum class TimeGauge { kAutomatic, kLegCrossing, kMiddleOfPhase };
const char* ToString(TimeGauge gauge);  // "auto", "crossing", "middle"
bool ParseTimeGauge(const std::string& text, TimeGauge* gauge);

struct ShootingSolution;

struct ShootingOptions {
  // The optimiser. "interior_point" (the default): the work in exact
  // epigraph form (a slack per term of its RK4 quadrature, no softplus) and
  // every condition a hard row of the NLP read off the same residual blocks
  // (transcription/gait_nlp.h), solved by one run of the primal-dual
  // interior point (solvers/interior_point.h;
  // shooting/shooting_interior_point.h). Converged: a KKT point (scaled
  // error <= 1e-8) with the worst violation <= tolerance. The penalty,
  // smoothing, creep and Newton options do not apply to it;
  // max_iterations_per_solve caps its iterations, and `checkpoint` is called
  // once, when stop_requested ends it. "augmented_lagrangian": the outer
  // loop described above, with Gauss-Newton inner solves. Measured against
  // each other (the interior point 16-60 times fewer iterations, 1.1-3.3
  // times faster on the biped's references, a KKT point where the outer
  // loop stalled on the v = 0.5 walk) in
  // docs/experiments/shooting_interior_point.md.
  std::string method = "interior_point";
  // Shooting intervals per phase. More intervals: more accurate torques
  // (piecewise constant) and easier convergence, larger problems.
  int intervals_per_phase = 8;
  // Where the nodes lie in each phase (ceres_gait/shooting/node_spacing.h):
  // uniform, or clustered at the phase's ends (cosine), where the walks' motor
  // impulses are.
  NodeSpacing node_spacing = NodeSpacing::kUniform;
  // RK4 steps per interval. The integration error falls as substeps^-4.
  int substeps = 8;
  // A collocation interval is in contact for a foot whose normal force
  // exceeds this [m0 g] (ContactSequenceOf).
  double contact_threshold = 1e-3;
  // Softplus width delta of the positive power: from initial to final.
  double initial_smoothing = 1e-2;
  double final_smoothing = 1e-6;
  // The smoothing a solve on a finer grid starts from
  // (SolveMultipleShootingOnFinerGrid; clamped to [final, initial]). Started
  // at the final 1e-6, where max(P, 0) is nearly a kink, the solve crept
  // (hopper_hop, 8 -> 16 intervals: W -0.06 % in 20 outer iterations, still
  // falling); from 1e-3 it settled 1.06 % lower in 5. On the biped's
  // v = 0.25 walk (64 -> 128 cosine intervals) it went the other way: from
  // 1e-3 the solve left the coarse optimum and was 0.45 % above it after 6
  // outer iterations, from 1e-6 it settled 0.001 % below it in 2
  // (docs/experiments/shooting_reference.md, "Nested start on a finer grid").
  double finer_grid_smoothing = 1e-3;
  // A solve that stays feasible at the final smoothing while its objective
  // falls by more than creep_tolerance (relative) per outer iteration, for
  // creep_outer_iterations outer iterations in a row, goes back to
  // finer_grid_smoothing, at most max_smoothing_restarts times: the creep
  // along the kink (measured on the biped's v = 0.25 walk: COT -0.8 % over 7
  // outer iterations at 1e-6, -0.06 % to -0.25 % each; the v = 1.0 run,
  // which settles, fell by 1e-5 per outer iteration).
  double creep_tolerance = 1e-4;
  int creep_outer_iterations = 3;
  int max_smoothing_restarts = 1;
  // delta is lowered (x 0.1 per outer iteration) only while the violation is
  // below this.
  double smoothing_violation = 1e-5;
  // Augmented-Lagrangian penalty: initial value and cap.
  double initial_penalty = 1e4;
  double max_penalty = 1e10;
  // Largest constraint violation of a converged solution.
  double tolerance = 1e-8;
  // Relative change of the objective over the last outer iteration of a
  // converged solution. The optimality phase creeps (measured on hopper_hop:
  // W falls by ~1e-6 relative per outer iteration near the optimum), far
  // below the 1e-3 at which the reference is compared.
  double objective_tolerance = 1e-5;
  int max_outer_iterations = 40;
  int max_iterations_per_solve = 1000;
  // Newton steps (ceres_gait/solvers/newton_minimizer.h: the whole Hessian of
  // the augmented Lagrangian, with the multiplier-weighted curvature of the
  // constraints that Gauss-Newton drops) after each inner solve. 0:
  // Gauss-Newton only. Where the work rate is smooth they end the inner
  // solve at a gradient of 1e-9 to 1e-7 where Gauss-Newton stopped at 1e-6
  // to 1e-3; at smoothing 1e-4 and below (the kink of max(P, 0)) they do
  // not converge and change W by less than 1e-4 (hopper_hop,
  // docs/experiments/shooting_optimality.md, "Newton steps").
  int newton_iterations = 0;
  // Open contacts above the ground after every RK4 step inside an interval,
  // not only at the nodes (ShootingIntervalInterior): without it a swing foot
  // may dip below the ground between two nodes.
  bool interior_clearance = true;
  // The contact conditions of the nodes also at the end state of each
  // phase's last interval, before its impact or lift-off, where no other
  // row holds them (ShootingEndContacts): feet that stay closed push and
  // stay inside their friction cones; a foot that lifts off has no
  // tangential force left. Without them a leaving stance foot is free at its
  // last instant: every walk and run reference solved without them leaves
  // its friction cone there by 0.025-0.038
  // (docs/experiments/shooting_optimality.md and shooting_grids.md). On by
  // default; results that do not record it were solved without it.
  bool end_contact_constraints = true;
  // The work cost as one residual per RK4 stage and input (the square root
  // of each term of W's quadrature) instead of one per interval: the same
  // objective, with the curvature of each smoothed power across its kink in
  // Gauss-Newton's model (ShootingWorkCost). With one residual per interval
  // the inner solves ended at their iteration cap with gradients of 1e-3 to
  // 1e-2 and the biped's walk crept for 40 outer iterations; per stage they
  // end on the function tolerance at 1e-5 to 1e-7 while the power is smooth,
  // the walk settles in 11 outer iterations and the run at v = 1.0 lands
  // 23 % lower (docs/experiments/shooting_optimality.md and shooting_grids.md).
  bool work_cost_per_stage = true;
  int num_threads = 2;
  // 0: quiet; 1: the sequence, the initial violations and one line per
  // outer iteration on stderr; 2: also Ceres's iteration log on stdout.
  int verbosity = 0;
  // Lower bound of every phase duration [sqrt(l0/g)]; finite, > 0.
  double min_phase_duration = 1e-3;
  // Move the interpolated collocation state of every node onto the contact
  // constraints of its phase (closed feet on the ground, at rest) before
  // the solve.
  bool project_initial_guess = true;
  // The augmented Lagrangian calls it after every outer iteration that does
  // not end the solve, with the solution at that point: not usable, its
  // message "Checkpoint after outer iteration k, still solving: ...", and
  // the penalty, smoothing and multipliers the next outer iteration starts
  // from. The interior point calls it once, when stop_requested ends the
  // solve, with the point it stopped at. On the biped a grid of 128
  // intervals per phase takes hours; a caller that writes each checkpoint
  // (the CLI's refine: OUTPUT_DIR/checkpoint) leaves a stopped solve
  // something to continue from. Empty (the default): none.
  std::function<void(const ShootingSolution&)> checkpoint;
  // Once set, the interior point stops at its next iteration
  // (InteriorPointOptions::stop_requested), hands its point to `checkpoint`
  // and returns it not usable. The augmented Lagrangian does not read it
  // (its caller stops it from `checkpoint`). Not owned; null: never.
  const std::atomic<bool>* stop_requested = nullptr;
  // Hold x at node 0 of a half stride (the translation gauge).
  bool pin_translation = true;
  // The time gauge of a cyclic sequence that starts inside a phase (its
  // first and last phases join across the boundary) with nothing fixed at
  // node 0: every condition and the cost are invariant under a shift of the
  // start along the motion (TimeGauge).
  TimeGauge time_gauge = TimeGauge::kAutomatic;

  // True once stop_requested is set.
  bool StopRequested() const {
    return stop_requested != nullptr && stop_requested->load();
  }

  bool IsValid(std::string* error) const;
};

struct ShootingPhase {
  unsigned closed = 0;    // bit c: contact c closed
  double duration = 0.0;  // guess on input, solution on output
};

struct ShootingSolution {
  std::vector<ShootingPhase> phases;
  // Per node, in time order, plus the end of the last interval: time, state,
  // the torque at the node (the last row: the last phase's end torque), the
  // contact forces of the constrained dynamics and the closed set.
  std::vector<double> t;
  std::vector<std::vector<double>> q, qd, tau, lambda;
  // The torque at the end of the interval that starts at each node (torques
  // are linear over an interval and may jump at a phase boundary).
  std::vector<std::vector<double>> tau_end;
  std::vector<unsigned> closed;
  // The exact positive work W = sum of integral max(tau u', 0) dt,
  // re-integrated with 4x the substeps, and W / distance.
  double positive_work = 0.0;
  double cost_of_transport = 0.0;
  double distance = 0.0;
  double total_duration = 0.0;
  // The objective in the problem's terms (W, or the cost of transport).
  double objective = 0.0;
  bool usable = false;
  // Ended by ShootingOptions::stop_requested before it converged (never
  // usable): a rerun solves it again.
  bool interrupted = false;
  std::string message;
  // The worst constraint violation of the solution, and where.
  double max_violation = 0.0;
  std::string worst_constraint;
  // The optimiser that produced it (ShootingOptions::method).
  std::string method = "augmented_lagrangian";
  // Outer iterations (interior_point: 1, its one solve) and the inner
  // iterations over all of them (Ceres's, or the interior point's).
  int outer_iterations = 0;
  int ceres_iterations = 0;
  double time_s = 0.0;
  // The largest gradient entry of the last inner solve's objective at its
  // end: with the multipliers updated from that point, the stationarity of
  // the Lagrangian (interior_point: the scaled KKT error at its end). On the
  // kink of max(P, 0) smoothed to 1e-6 it stays at a few 1e-3 at a settled
  // optimum (measured on every grid of hopper_hop and the biped), so it is
  // reported, not tested: the settled objective is the convergence test.
  double stationarity = 0.0;
  // The objective (exact positive work) and the worst violation of the
  // start, before the first inner solve.
  double initial_objective = 0.0;
  double initial_violation = 0.0;
  // The time gauge applied (ShootingOptions::time_gauge): "crossing",
  // "middle", "fixed" (values fixed at node 0, or a motion that is not
  // cyclic) or "none" (a periodic motion under kLegCrossing).
  std::string time_gauge;
  // How often the smoothing went back up (ShootingOptions::
  // max_smoothing_restarts).
  int smoothing_restarts = 0;
  // Accepted Newton steps over the solve (ShootingOptions::
  // newton_iterations).
  int newton_steps = 0;

  // What a solve on a finer grid starts from
  // (SolveMultipleShootingOnFinerGrid): the grid, the penalty the solve ended
  // with, and the multipliers of every constraint block in the order the blocks
  // were added, with the block's group (ConstraintGroup) and node.
  struct BlockMultipliers {
    int group = 0;
    int node = 0;
    std::vector<double> values;
  };
  int intervals_per_phase = 0;
  NodeSpacing node_spacing = NodeSpacing::kUniform;
  double penalty = 0.0;
  std::vector<BlockMultipliers> multipliers;

  // The outer loop's state when the solve handed this solution over. A
  // checkpoint (in_progress: ShootingOptions::checkpoint) continued on its
  // own grid by SolveMultipleShootingOnFinerGrid goes on from it exactly,
  // counting on from its outer_iterations, ceres_iterations and
  // smoothing_restarts: the smoothing the next outer iteration starts from,
  // the violation and objective of the last one (infinite before the first),
  // and the outer iterations in a row that crept.
  struct LoopState {
    bool in_progress = false;
    double smoothing = 0.0;
    double last_violation = std::numeric_limits<double>::infinity();
    double last_objective = std::numeric_limits<double>::infinity();
    int creeping = 0;
  };
  LoopState loop;
};

// The contact sequence of a collocation trajectory of `spec`: interval
// (t_k-1, t_k] is in contact for contact c when lambda_k's normal force
// exceeds options.contact_threshold; runs of equal sets are phases, with the
// run's duration. False with *error when the trajectory has no interval or
// the sequence does not close (a cyclic problem must end where it starts,
// after the mirror for a half stride).
bool ContactSequenceOf(const ProblemSpec& spec,
                       const Trajectory& collocation,
                       const ShootingOptions& options,
                       std::vector<ShootingPhase>* phases,
                       std::string* error);

// Solves the shooting problem of `spec` with the contact sequence `phases`,
// from the initial guess `collocation` (interpolated at the nodes). Returns
// false with *error on invalid input; a solve that does not converge returns
// true with solution->usable false and a message naming the constraint.
bool SolveMultipleShooting(const ProblemSpec& spec,
                           const Trajectory& collocation,
                           const std::vector<ShootingPhase>& phases,
                           const ShootingOptions& options,
                           ShootingSolution* solution,
                           std::string* error);

// Solves the same shooting problem on options.intervals_per_phase
// intervals per phase, a multiple of coarse.intervals_per_phase, started
// exactly on the coarse solution `coarse` of `spec` (same sequence): each
// coarse interval is split, the new nodes integrated along it under its
// linear torque, which the finer grid holds exactly. So the start is
// feasible up to the integration error and has the coarse objective. The
// softplus smoothing starts at options.finer_grid_smoothing, the penalty at
// coarse.penalty, and the multipliers at the
// coarse ones: an interval's continuity multipliers (the costate) from the
// coarse interval it lies in where the rows match (not for the new
// intervals before an event, whose coarse interval has the event rows too),
// a node's or an event's multipliers from the coarse node or event at the
// same time, 0 elsewhere. A checkpoint (coarse.loop.in_progress) on
// the same grid continues its outer loop where it stopped (coarse.loop), so
// that the continued solve ends where the uninterrupted one would have.
// False with *error for a coarse solution of another grid or sequence.
bool SolveMultipleShootingOnFinerGrid(const ProblemSpec& spec,
                                      const ShootingSolution& coarse,
                                      const ShootingOptions& options,
                                      ShootingSolution* solution,
                                      std::string* error);

// The name of contact `contact` of the spec's model, as result.json writes
// it: "L", "R" for the biped, "foot" for the hopper.
std::string ContactName(const ProblemSpec& spec, int contact);

// The name of a phase's closed set as sequences are written and parsed
// (ParseContactSequence): "flight", "stance" (the hopper), or the biped's
// closed feet ("L", "R", "LR").
std::string ContactSetName(const ProblemSpec& spec, unsigned closed);

// "flight 0.71 | stance 0.52 | flight 0.71" style description of a sequence,
// with the contact names of the model ("L", "R" for the biped).
std::string DescribeContactSequence(const ProblemSpec& spec,
                                    const std::vector<ShootingPhase>& phases);

// The phases whose duration is at min_phase_duration (within 1 %): the solve
// has pushed them to the bound, and the prescribed sequence has degenerated
// to the one without them. Measured on the biped
// (docs/experiments/shooting_optimality.md and shooting_grids.md): a walk whose
// double support shrinks to the bound is a swap walk, a run whose flights do is
// a swap walk with two short flights.
std::vector<int> PhasesAtLowerBound(const std::vector<ShootingPhase>& phases,
                                    double min_phase_duration);

// "" when no phase is at the bound; else, e.g., "phase 1 (LR) at the lower
// bound of a phase's duration (0.001): the sequence is L | R without it".
std::string DescribePhasesAtLowerBound(const ProblemSpec& spec,
                                       const std::vector<ShootingPhase>& phases,
                                       double min_phase_duration);

}  // namespace ceres_gait

#endif  // CERES_GAIT_SHOOTING_MULTIPLE_SHOOTING_H_
