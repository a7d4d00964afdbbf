// HomotopyOptions: the settings of the outer relaxation / augmented-Lagrangian
// loop (docs/method.md section 4), in the style of ceres::Solver::Options.
//
// Tuning guide. The defaults solve the hopper problems. If a solve ends
// "not usable" with the complementarity violation stuck near epsilon, lower
// final_relaxation; if the dynamics defect stalls, raise initial_penalty or
// max_polish_stages; if intermediate stages are slow, lower
// max_iterations_per_stage (intermediate stages need not converge).
#ifndef CERES_GAIT_SOLVERS_HOMOTOPY_OPTIONS_H_
#define CERES_GAIT_SOLVERS_HOMOTOPY_OPTIONS_H_

#include <atomic>
#include <functional>
#include <string>

#include "ceres/types.h"
#include "ceres_gait/solvers/kkt_system.h"

namespace ceres_gait {

// What HomotopyOptions::progress is told after each stage: which solve it
// belongs to and what the stage reached.
struct HomotopyProgress {
  std::string label;  // HomotopyOptions::progress_label
  int num_knots = 0;  // the grid of the stage (coarser under mesh continuation)
  int stage = 0;      // the stage's index on its grid
  double relaxation = 0.0;
  int ceres_iterations = 0;
  double objective = 0.0;
  double worst_violation = 0.0;  // HomotopyStage::WorstViolation
  double time_in_seconds = 0.0;  // of the stage
  bool backed_off = false;
};

struct HomotopyOptions {
  // ---- the method of every stage --------------------------------------------
  // "interior_point" (the default): each relaxation stage is one solve of the
  // constrained NLP read off the same residual blocks (transcription/
  // gait_nlp.h: dynamics, boundary, limits and friction as constraints, the
  // contact as Scholtes rows (phi / h0) lambda <= epsilon / h0, the positive
  // work as exact slacks) by the primal-dual interior point (solvers/
  // interior_point.h), warm-started from the last stage's primal-dual point
  // (homotopy/interior_point_homotopy.h). Usable: the final stage is a KKT
  // point (scaled KKT error <= 1e-8) and every violation below is <=
  // feasibility_tolerance. The penalty, back-off, Ceres linear-solver and
  // function-tolerance options do not apply to it.
  // "augmented_lagrangian": each stage one ceres::Solve of the least-squares
  // problem with augmented-Lagrangian penalties and multipliers (Gauss-Newton
  // steps; the contact as a smoothed Fischer-Burmeister equality). Measured
  // (biped, N = 40, default start): docs/experiments/interior_point.md.
  std::string method = "interior_point";
  // interior_point only: "augmented_lagrangian" solves stage 0 (epsilon_0, h
  // held) by the augmented Lagrangian first (two Ceres solves at epsilon_0,
  // its soft constraints free to leave the start's contact pattern), then
  // the whole schedule by the interior point from that point. Measured on
  // the biped (backward Euler, N = 40, default start): v = 0.25 walking COT
  // 0.0334 instead of a hop at 0.434, but v = 1.0 a run at 0.271 instead of
  // 0.149 (docs/experiments/interior_point.md); the sweep tries both.
  // "interior_point" (the default): every stage by the interior point.
  std::string first_stage = "interior_point";
  // interior_point only: kappa > 0 ties the relaxation to the barrier
  // parameter mu after stage 0: stage 0 (epsilon_0, h held) runs until mu =
  // epsilon_0 / kappa, then one interior-point solve lets epsilon =
  // max(final_relaxation, min(epsilon_0, kappa mu)) follow mu down, then
  // one stage at final_relaxation (homotopy/interior_point_homotopy.h). 0
  // (or initial_relaxation / kappa at or below 1e-9, the barrier's floor):
  // one interior-point solve per epsilon of the schedule. Measured (biped,
  // N = 40, v = 0.3 and 1.0, both schemes, default start; hopper_hop): 2-3.4
  // times fewer iterations than one solve per epsilon, the same or a lower
  // cost; kappa = 10 and 100 gave higher costs in two of the four biped
  // cases (docs/experiments/interior_point.md).
  double relaxation_per_barrier = 30.0;
  // interior_point only: the elimination order of the KKT matrix
  // (solvers/kkt_system.h). "primal_first" (the default): AMD on the
  // variables, each constraint row after its last variable; "matched_pairs":
  // each row paired with one of its variables, AMD on the pairs (2 times
  // faster factorisations on the biped, less accurate solves; the main
  // job's sweep 1.5 times faster, 6 of its 8 optima costlier); "amd": AMD on
  // the whole matrix (least fill, least accurate).
  // docs/experiments/interior_point.md.
  std::string kkt_ordering = "primal_first";
  // interior_point only: the Hessian of the Lagrangian's differences of the
  // exact Jacobians, "forward" (the default; half the time of central, the
  // same optima) or "central" (GaitNlpOptions::hessian_differences).
  std::string hessian_differences = "forward";
  // interior_point only: "own" (the default): each dynamics block computes
  // its Hessian itself, differencing the forward dynamics alone over each of
  // its evaluations' own (q, q') (residuals/dynamics_cost_function.h);
  // "differenced": the block's gradient is differenced over all its
  // variables like every other block's (GaitNlpOptions::
  // own_block_hessians). Measured: docs/experiments/interior_point.md,
  // "The dynamics' own Hessian".
  std::string dynamics_hessian = "own";
  // ---- relaxation schedule ------------------------------------------------
  // epsilon of stage 0 (complementarity phi * lambda = epsilon). Larger
  // values smooth the first stage more; lower it when warm-starting from a
  // nearly converged point.
  double initial_relaxation = 1e-2;
  // The last epsilon. The contact error of a solution is proportional to it:
  // 1e-9 gives ~1e-6 agreement with an exact simulation of the hopper.
  double final_relaxation = 1e-9;
  // epsilon_{s+1} = relaxation_reduction * epsilon_s, in (0, 1). Closer to 1
  // means more, easier stages.
  double relaxation_reduction = 0.1;

  // Smoothing delta of the positive-work cost: max(epsilon, smoothing_floor).
  // Its bias is at most delta log 2 per cost term; lower the floor when W is
  // tiny.
  double smoothing_floor = 1e-6;
  // A stage whose Ceres solve fails (or leaves a non-finite point) is retried
  // from the previous stage's point with epsilon halfway (geometrically)
  // between the two, at most this many times in a row.
  int max_backoffs = 4;

  // ---- penalties and multipliers -------------------------------------------
  // rho of every constraint group at stage 0. Raise it when a problem with a
  // cost trades feasibility for cost in the first stages.
  double initial_penalty = 1e3;
  // rho is multiplied by penalty_growth at a final-epsilon stage that is not
  // feasible and whose violation fell by less than the factor 1 /
  // stall_ratio.
  double penalty_growth = 10.0;
  double stall_ratio = 0.25;
  // Upper limit of rho: larger values make Levenberg-Marquardt stall.
  double max_penalty = 1e6;

  // ---- stages
  // ---------------------------------------------------------------- Stages at
  // the final epsilon after the schedule has reached it, used to polish the
  // multipliers and to confirm convergence (two consecutive feasible stages
  // with a settled cost are required).
  int max_polish_stages = 6;
  // Ceres iterations per stage: max_iterations_per_stage
  // + stage_iterations_per_knot * knots. The iterations a stage needs grow
  // with the grid (the passive hopper at N = 3001 needed 1237 in one stage
  // and converged with a cap of 10000, not with 1000). Intermediate stages
  // ending at this limit are normal.
  int max_iterations_per_stage = 1000;
  double stage_iterations_per_knot = 1.0;

  // Ceres's function_tolerance of every stage: a stage ends when an
  // iteration lowers the cost by less than this fraction of it. (Gradient and
  // parameter tolerances are 1e-14.) Stages need not converge: the usable
  // test judges feasibility and the settled objective across stages. 1e-8
  // against the former 1e-14 (bench/, hopper_hop N = 40 / 100): 37 % / 55 %
  // fewer iterations with backward Euler, 16 % / 11 % with the partial
  // trapezoid, W the same to five digits; docs/experiments/benchmarks.md.
  double stage_function_tolerance = 1e-8;
  // Ceres's function_tolerance of the stages above the final epsilon, when
  // larger than stage_function_tolerance (0: the same). Those stages only
  // carry the point towards the next epsilon; the final-epsilon stages keep
  // stage_function_tolerance and decide the objective.
  double intermediate_function_tolerance = 0.0;

  // ---- mesh continuation ------------------------------------------------
  // A problem with more knots than mesh_continuation_knots is first solved
  // on a coarser grid over the same duration (its knots times
  // mesh_coarsening, or mesh_continuation_knots when that would be less
  // than twice as many; coarser levels recurse), and the finer grid starts from
  // that solution resampled, its relaxation schedule beginning at
  // mesh_initial_relaxation (clamped to [final_relaxation,
  // initial_relaxation]). When a coarse level is not usable, the finer grid is
  // solved from its own initial guess with the whole schedule. 0 turns mesh
  // continuation off (the default: on the passive hopper a coarse grid is
  // another simulation, and the fine grid did not recover at N = 1201 and
  // 3001). hopper_hop.json sets 100 and biped.json 40: hopper_hop with the
  // partial trapezoid went from not usable (629 s) to usable in 48 s at
  // N = 4000, the biped at N = 100 from COT 0.45-0.57 to 0.03-0.18
  // (docs/experiments/benchmarks.md). Problems with tracking measurements
  // (which name knots) are never coarsened. mesh_initial_relaxation under
  // the interior point (docs/experiments/interior_point.md): hopper_hop
  // starts its fine grid at 1e-2 (the whole tied schedule, warm-started):
  // at N = 400 and 1000, 1.5-2.9 times fewer iterations than at 1e-9 and the
  // same or a lower W; on the biped at N = 100, 1e-9 reached the lower COT
  // in three of four cases, so biped.json keeps the default.
  int mesh_continuation_knots = 0;
  double mesh_coarsening = 0.25;
  double mesh_initial_relaxation = 1e-9;

  // ---- restarts from the solution -------------------------------------------
  // After a usable solution, up to max_restarts restarts of the schedule from
  // it: the multipliers set to zero, the penalty back to initial_penalty and
  // epsilon from restart_relaxation (clamped to [final_relaxation,
  // initial_relaxation]) down, without mesh continuation. A restart is kept
  // when it is usable and lowers the objective by more than restart_gain
  // (relative); the first that does not ends the restarts, and the point it
  // started from is returned. Why: the polishing stages settle (the cost
  // changes by less than cost_change_tolerance per stage) where the
  // objective can still be lowered: on the biped (v = 1.0, backward Euler,
  // N = 40, from the default start) five restarts lowered the COT from 0.2472
  // to 0.2236 at 3x the iterations, and IPOPT started from such a point
  // (seed 1, COT 0.2530) reached 0.2045; on hopper_hop no restart found a lower
  // W (docs/experiments/benchmarks.md). 0 (the default) turns them off.
  int max_restarts = 0;
  double restart_relaxation = 1e-8;
  double restart_gain = 1e-3;

  // ---- the usable test
  // --------------------------------------------------------- Largest dynamics
  // defect, boundary defect and complementarity violation (normalised units) of
  // a usable solution.
  double feasibility_tolerance = 1e-6;
  // Largest relative change of the objective over the last stage of a usable
  // solution (objectives below 1e-6 count as 1e-6).
  double cost_change_tolerance = 1e-4;

  // ---- Ceres ----------------------------------------------------------------
  // Threads for Jacobian evaluation and the linear solver. The hopper
  // problem files set 1: their residual blocks are so cheap that a second
  // thread slowed every hopper grid up to N = 1000 by 10-50 % (hopper_hop BE
  // N = 40: 0.065 s with 1, 0.086 s with 2) and broke even at N = 4000; on the
  // biped two threads save 20-35 % per iteration
  // (docs/experiments/benchmarks.md).
  int num_threads = 2;
  // Sparse library of the SPARSE_NORMAL_CHOLESKY linear solver:
  // "suite_sparse" (CHOLMOD), "eigen_sparse" (Eigen's simplicial Cholesky;
  // biped.json's: it once factorised the biped's normal equations at N = 40
  // in half CHOLMOD's time, though on 2026-12-21 the two were equal) or
  // "cx_sparse" (CXSparse, where the installed Ceres has it: 5-15 % fewer
  // instructions per iteration than CHOLMOD on hopper_hop at N <= 100;
  // Ceres 2.2 removes it). docs/experiments/benchmarks.md.
  std::string sparse_linear_algebra = "suite_sparse";
  // Linear solver of the trust-region step: "sparse_normal_cholesky" (J^T J
  // factorised whole) or "sparse_schur" (the per-knot contact-force blocks
  // lambda_k eliminated first, then the reduced camera-style system;
  // docs/experiments/benchmarks.md has the measured comparison).
  std::string linear_solver = "sparse_normal_cholesky";
  // Trust-region strategy of every stage: "dogleg" (Powell's dogleg) or
  // "levenberg_marquardt". Measured with bench/ (hopper_hop, N = 40): the
  // partial trapezoid reached W = 0.1395 with dogleg and 0.1488 with
  // Levenberg-Marquardt, whose optimality phase creeps and passes the settled
  // test early; IPOPT on the same NLP converged to 0.1393. Backward Euler:
  // the same W (0.46687) in 481 instead of 776 iterations.
  // docs/experiments/benchmarks.md, "Why dogleg".
  std::string trust_region_strategy = "dogleg";
  // Print one log line per stage (and Ceres's progress when > 1).
  int verbosity = 0;

  // ---- progress and interruption --------------------------------------------
  // Called after every stage (on every grid of mesh continuation and in
  // every restart), from the thread that solves; a caller that solves
  // several problems at once must make it thread-safe. It only observes:
  // the solve is the same with or without it. Empty (the default): none.
  std::function<void(const HomotopyProgress&)> progress;
  // HomotopyProgress::label of this solve, e.g. "start 2" (default: empty).
  std::string progress_label;
  // When it points to a flag that becomes true (a signal handler's), the
  // running Ceres solve is aborted at its next iteration, no further stage
  // starts, the point of the last completed stage is kept and the summary
  // says kInterrupted, not usable, message "interrupted". The flag is only
  // read. Null (the default): never interrupted.
  const std::atomic<bool>* stop_requested = nullptr;
  // True once stop_requested is set.
  bool StopRequested() const {
    return stop_requested != nullptr && stop_requested->load();
  }

  bool IsValid(std::string* error) const;
};

// The Ceres library named by HomotopyOptions::sparse_linear_algebra (its
// lower-case Ceres name, e.g. "suite_sparse"); false if there is none of that
// name or the installed Ceres was built without it.
bool ParseSparseLinearAlgebra(const std::string& name,
                              ceres::SparseLinearAlgebraLibraryType* type);

// The ordering named by HomotopyOptions::kkt_ordering ("primal_first",
// "matched_pairs", "amd"); false for any other name.
bool ParseKktOrdering(const std::string& name, KktOrdering* ordering);

}  // namespace ceres_gait

#endif  // CERES_GAIT_SOLVERS_HOMOTOPY_OPTIONS_H_
