// SolveWithIpopt: an IPOPT peer of the homotopy solver, for benchmark
// comparisons. It solves the same transcription as SolveHomotopy (the same
// model functions, knots, scheme, initial guess, cost and boundary
// conditions, read off the built GaitProblem and its ceres::Problem) as a
// constrained NLP with IPOPT's interior-point method instead of the
// augmented-Lagrangian / Levenberg-Marquardt loop:
//
//   min_x  f(x) = sum over work terms j of w_j p_j
//                 + sum over other cost residual blocks b of 1/2 rho_b(|r_b|^2)
//   s.t.   p_j - work_j(x) >= 0,  p_j >= 0   every work term j
//          c(x) = 0      every equality block of the ConstraintSet
//          g(x) <= 0     every inequality block
//          phi_i(q_k) / h0 >= 0,  lambda_y,i,k >= 0,
//          (phi_i(q_k) / h0) lambda_y,i,k <= epsilon / h0
//                        every contact i at every knot k with a contact block
//          x_L <= x <= x_U
//
// x: the ambient coordinates of every non-constant parameter block; the
// coordinates a ceres::SubsetManifold holds (locked coordinates) and a held
// time step are fixed variables (x_L = x_U); p: one slack per work term.
// The work terms are those of the spec's cost blocks
// (IpoptPeerOptions::cost_formulation "slack", the default): for every
// interval k and input i, cost positive_work with the displacement work
// (backward Euler): work = tau_{k+1,i} (u_{k+1,i} - u_{k,i}), w = 1; with the
// trapezoidal positive power (partial trapezoid): two terms,
// work = h/2 tau_{k+1,i} u'_{k,i} and h/2 tau_{k+1,i} u'_{k+1,i}, w = 1 each;
// cost_of_transport: work = tau_{k+1,i} u'_{k+1,i}, w = 1 / (v (N - 1))
// (backward Euler), or the powers at both knots with w = 1 / (2 v (N - 1))
// each (partial trapezoid). At a solution p_j = max(work_j, 0) wherever
// w_j > 0, so f is the exact W or COT: no smoothing. The Ceres cost blocks
// these replace (PositiveWorkCost, TrapezoidalPositiveWorkCost,
// PositivePowerCost, r = sqrt(2 w softplus_delta(.) + eta)) are matched by
// their parameter blocks and dropped; Build checks that they equal
// sum w_j max(work_j, 0) at the start (delta set to 1e-9 for the check).
// With cost_formulation "smoothed" those Ceres blocks are the cost as they
// are. The other cost residual blocks (tracking) are the residual blocks of
// the ceres::Problem that are not in the ConstraintSet (rho_b is the block's
// loss, identity when none). The contact conditions are
// the Scholtes relaxation of phi lambda = 0 (the Ceres side uses the smoothed
// Fischer-Burmeister equality FB(phi / h0, lambda; epsilon / h0) = 0 with the
// same h0, the spec's time step); both have phi lambda <= epsilon at a
// solution. First derivatives are exact (the residuals' own autodiff
// Jacobians in ambient coordinates). The Hessian of the Lagrangian is
// IPOPT's limited-memory quasi-Newton approximation, or, with
// IpoptPeerOptions::exact_hessian, central differences of those exact
// Jacobians block by block (not exact to round-off: see the option).
//
// epsilon follows the homotopy schedule of problem->spec().homotopy:
// epsilon_0 = initial_relaxation, epsilon_{s+1} = max(reduction epsilon_s,
// final_relaxation), one IPOPT solve per stage, each warm-started from the
// previous stage's primal and dual point; the contact and cost residuals
// read epsilon and the smoothing max(epsilon, smoothing_floor) from the
// problem, which are set per stage as SolveHomotopy does. As in
// SolveHomotopy, a free time step is held in stage 0.
//
// Measured (IPOPT 3.11.9, MUMPS, default options, a loaded 2-core machine):
// the passive hopper converges at every stage (158 iterations, 0.7 s; its
// trajectory equals the homotopy's to 2e-7). With cost_formulation
// "smoothed" and a positive-work cost the
// stages from epsilon = 1e-3 or 1e-4 on end in Restoration_Failed or at
// max_iter, so the result is not usable although its Ceres-side violations
// are ~5e-8: hopper_hop N = 40: 70 s, W = 0.1394 (homotopy: 0.1474, 0.6 s);
// N = 100: 163 s, W = 0.1425; N = 400: 406 s, W = 0.1457; biped N = 40:
// 486 s, COT 0.292 (homotopy from the same start: 0.749, 143 s). The cause
// is the cost smoothing: with delta held at 1e-2 every hopper_hop stage
// converges (193 iterations with exact_hessian), and lowering delta from
// that converged point fails again at 1e-3 or 1e-4 (smoothing_hold).
// With cost_formulation "slack" (the default) every final stage converges:
// hopper_hop N = 40 partial trapezoid: 8 stages, 353 iterations, 4.3 s,
// W = 0.13933 (homotopy 0.14743: another local optimum, -5.5 %); backward
// Euler: 199 iterations, 2.2 s, W = 0.466867 (homotopy 0.466870, the same
// trajectory to 4e-5); N = 100 partial trapezoid: usable, W = 0.14190
// (homotopy 0.14947), but stages epsilon = 1e-3 .. 1e-6 end at max_iter
// (12514 iterations, 335 s); biped N = 40 backward Euler: 10 stages, 1063
// iterations, 68 s, COT 0.3405. Violations 1e-8 .. 7e-8.
//
// Usage:
//   IpoptPeerSummary summary;
//   SolveWithIpopt(IpoptPeerOptions(), problem.get(), &summary);
//   if (summary.usable) ... problem->trajectory() holds the solution.
#ifndef CERES_GAIT_BENCH_IPOPT_GAIT_SOLVER_H_
#define CERES_GAIT_BENCH_IPOPT_GAIT_SOLVER_H_

#include <map>
#include <string>
#include <vector>

#include "ceres_gait/transcription/gait_nlp.h"
#include "ceres_gait/transcription/gait_problem.h"

namespace ceres_gait {

struct IpoptPeerOptions {
  // The positive-work cost. "slack": one slack p >= 0 per work term with the
  // row p - work >= 0 and the linear objective sum w p (exact, no
  // smoothing; smoothing_hold does not apply). "smoothed": the Ceres cost
  // blocks r = sqrt(2 w softplus_delta(work) + eta) as 1/2 r^2, delta per
  // stage as below.
  std::string cost_formulation = "slack";
  // "slack": each slack starts at max(work, 0) + slack_margin.
  double slack_margin = 1e-3;
  // IPOPT max_iter of every epsilon stage.
  int max_iterations_per_stage = 3000;
  // IPOPT tol (scaled NLP error) and constr_viol_tol (unscaled constraint
  // violation, the units of the Ceres-side violation measures).
  double tolerance = 1e-8;
  double constraint_violation_tolerance = 1e-8;
  // false: hessian_approximation limited-memory. true: the Hessian of the
  // Lagrangian by differences of the exact Jacobians, per residual block over
  // its own variables, the GaitNlp's (hessian_differences, as the library's
  // core uses it: forward by default, n_b + 1 Jacobian evaluations of a
  // block with n_b variables; central: 2 n_b, step hessian_step * max(1,
  // |x_j|)). Not exact
  // to round-off: IPOPT's derivative_test second-order found no entry off by
  // more than 1e-5 (relative) at the hopper_hop start, but the error grows
  // like step^2 / delta^2 with the cost smoothing delta. Measured: fewer
  // iterations on the passive hopper (124 vs 158), no help on hopper_hop.
  bool exact_hessian = false;
  std::string hessian_differences = GaitNlpOptions().hessian_differences;
  // The dynamics blocks' own Hessian (GaitNlpOptions::own_block_hessians).
  bool own_block_hessians = GaitNlpOptions().own_block_hessians;
  double hessian_step = 1e-5;
  // IPOPT print_level (0: silent).
  int print_level = 0;
  // IPOPT mu_strategy: "monotone" or "adaptive". Measured: adaptive saved
  // 7 % of the iterations on the passive hopper and doubled the time on
  // hopper_hop (N = 40, neither usable), so monotone.
  std::string mu_strategy = "monotone";
  // IPOPT limited_memory_max_history (with exact_hessian = false).
  int limited_memory_max_history = 6;
  // Warm start of stages s > 0: warm_start_bound_push,
  // warm_start_mult_bound_push (and the same for the slack variants), and
  // mu_init of the warm-started stages.
  double warm_start_bound_push = 1e-9;
  double warm_start_mult_bound_push = 1e-9;
  double warm_start_mu_init = 1e-6;
  // The smoothing delta of the positive-work cost per stage. 0: as
  // SolveHomotopy, delta = max(epsilon, smoothing_floor). > 0: delta is held
  // at max(smoothing_hold, smoothing_floor) while epsilon falls, then falls
  // by relaxation_reduction per extra stage at the final epsilon down to the
  // same final max(final_relaxation, smoothing_floor): the same final NLP by
  // another path. Why: with delta following epsilon, IPOPT stalled from
  // epsilon = 1e-4 on (hopper_hop, N = 40: the softplus curvature 1 / delta
  // at every interval with zero power).
  double smoothing_hold = 0.0;
  // Hold a free time step in stage 0 (as SolveHomotopy does).
  bool hold_time_step_in_first_stage = true;
  // Further IPOPT options by name ("print_timing_statistics" -> "yes",
  // "bound_relax_factor" -> "0"), set after the ones above; the value is
  // parsed as the option's registered type. An unknown name or a bad value
  // ends the solve with a message.
  std::map<std::string, std::string> ipopt_options;
};

// What one epsilon stage did.
struct IpoptPeerStage {
  double relaxation = 0;
  double smoothing = 0;  // delta of the positive-work cost; 0: slack
  std::string status;    // IPOPT's ApplicationReturnStatus
  int iterations = 0;
  double objective = 0;      // problem->Objective() after the stage
  double max_violation = 0;  // Ceres-side measures after the stage
  double time_s = 0;
};

struct IpoptPeerSummary {
  // The same feasibility test as the Ceres side (dynamics, boundary, limits,
  // friction and complementarity violations <= the spec's
  // homotopy.feasibility_tolerance) and IPOPT converged at the final stage
  // (Solve_Succeeded or Solved_To_Acceptable_Level).
  bool usable = false;
  // IPOPT's final status, and the failed constraint if not usable.
  std::string message;
  int stages = 0;
  // IPOPT iterations summed over stages.
  int iterations = 0;
  // Evaluations of the constraints c, g (with f) and of their Jacobian (with
  // grad f), summed over stages; Hessian evaluations with exact_hessian.
  int function_evaluations = 0, jacobian_evaluations = 0;
  int hessian_evaluations = 0;
  // problem->Objective() (exact, unsmoothed) at the returned point.
  double objective = 0;
  // Worst of the dynamics, boundary, limits, friction and complementarity
  // violations, Ceres-side measures.
  double max_violation = 0;
  // "complementarity violation 3.1e-04 at knot 17 > 1e-06"; empty when
  // feasible.
  std::string failed_constraint;
  // Wall time of the whole solve [s], and the part spent in the callbacks
  // (residual and Jacobian evaluations).
  double time_s = 0;
  double evaluation_time_s = 0;
  // The NLP's size.
  int num_variables = 0, num_fixed_variables = 0, num_constraints = 0;
  int num_jacobian_nonzeros = 0;
  // Slack variables (and rows) of the work terms; 0 with "smoothed".
  int num_work_slacks = 0;
  std::vector<IpoptPeerStage> stage_reports;

  // The stage table, one line per stage, and the verdict.
  std::string FullReport() const;
};

// Solves `problem` (built by BuildGaitProblem, its trajectory holding the
// initial guess) with IPOPT over the same epsilon schedule as
// problem->spec().homotopy, and leaves the solution in problem's trajectory.
// The problem's relaxation and smoothing are left at the last stage's values.
// Errors (a structure IPOPT cannot take, a failed or non-finite evaluation,
// an IPOPT failure) are reported in summary->message.
void SolveWithIpopt(const IpoptPeerOptions& options,
                    GaitProblem* problem,
                    IpoptPeerSummary* summary);

}  // namespace ceres_gait

#endif  // CERES_GAIT_BENCH_IPOPT_GAIT_SOLVER_H_
