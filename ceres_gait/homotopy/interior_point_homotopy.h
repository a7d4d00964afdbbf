// SolveInteriorPointHomotopy: the relaxation homotopy epsilon -> 0 with the
// library's interior-point core (solvers/interior_point.h) on the GaitNlp of
// the problem (transcription/gait_nlp.h: the same residual blocks as the
// Ceres path, the contact as Scholtes rows (phi / h0) lambda <= epsilon / h0,
// the positive work as exact slacks).
//
// Stages: epsilon_0 = initial_relaxation, epsilon_{s+1} = max(reduction
// epsilon_s, final_relaxation) (RelaxationSchedule of problem->spec()
// .homotopy, as the IPOPT peer uses it); each stage one interior-point solve
// warm-started from the last stage's primal-dual point (x, y, z) with mu_0 =
// warm_start_mu_init and bound pushes warm_start_bound_push. With
// relaxation_per_barrier (the default) epsilon instead follows the barrier
// parameter after stage 0: three solves in all (below). A free time step
// is held in stage 0 (as SolveHomotopy does). The problem's relaxation and
// smoothing are set per stage, so the Ceres-side measures read the stage.
//
// Verdict: usable when the final stage ran and converged (or reached the
// acceptable level), its scaled KKT error is <= InteriorPointOptions::
// tolerance (acceptable_tolerance when acceptable), and the Ceres-side
// violations (ConstraintSet::Violations for dynamics, boundary, limits and
// friction; GaitProblem::ComplementarityViolation) are all <= the spec's
// homotopy.feasibility_tolerance. The solution is left in
// problem->trajectory().
//
// Usage:
//   InteriorPointHomotopySummary summary;
//   SolveInteriorPointHomotopy(InteriorPointHomotopyOptions(), problem.get(),
//                              &summary);
//   if (summary.usable) ... problem->trajectory() holds the solution.
#ifndef CERES_GAIT_HOMOTOPY_INTERIOR_POINT_HOMOTOPY_H_
#define CERES_GAIT_HOMOTOPY_INTERIOR_POINT_HOMOTOPY_H_

#include <functional>
#include <string>
#include <vector>

#include "ceres_gait/solvers/interior_point.h"
#include "ceres_gait/transcription/gait_nlp.h"
#include "ceres_gait/transcription/gait_problem.h"

namespace ceres_gait {

struct InteriorPointHomotopyStage;

struct InteriorPointHomotopyOptions {
  // The NLP (cost formulation, slack margin, Hessian step).
  GaitNlpOptions nlp;
  // The interior point of every stage; stages after the first override
  // mu_init, bound_push, bound_frac and mult_bound_push with the warm-start
  // values below, stage 0's mu_init is capped by
  // first_stage_mu_per_relaxation, the stage that follows the barrier starts
  // at epsilon_0 / relaxation_per_barrier, and barrier_target is set per
  // stage (a caller's value is not used). max_iterations is per stage.
  InteriorPointOptions interior_point;
  double warm_start_mu_init = 1e-6;
  // Stage 0 starts at mu = min(interior_point.mu_init, this times epsilon_0)
  // (0: interior_point.mu_init), and at least the barrier's floor
  // (tolerance / 10). A schedule that begins at a small epsilon
  // (a warm start from 1e-6, a restart or continuation from 1e-8, a fine
  // grid from 1e-9) begins near complementarity, which a barrier far above
  // epsilon pushes away from. Measured (biped PT v = 0.3 and 1.0 from the
  // backward-Euler solution at epsilon_0 = 1e-8): 92 and 499 iterations
  // instead of 1197 and 1723, COT 0.02779 and 0.11452 instead of 0.04400
  // and 0.11717; an epsilon_0 of 1e-2 keeps mu_0 = 0.1.
  double first_stage_mu_per_relaxation = 10.0;
  double warm_start_bound_push = 1e-9;
  double warm_start_mult_bound_push = 1e-9;
  // kappa > 0: stage 0 (epsilon_0, h held) ends once its barrier problem at
  // mu = epsilon_0 / kappa is solved (InteriorPointOptions::barrier_target);
  // then one interior-point solve from mu_0 = epsilon_0 / kappa in which
  // epsilon = max(final, min(epsilon_0, kappa mu)) follows mu down
  // (GaitNlp::RelaxWithBarrier); then one stage at the final epsilon (the
  // barrier's floor, tolerance / 10, leaves the first at kappa times it).
  // 0, or epsilon_0 / kappa at or below the barrier's floor (a schedule
  // from 1e-8): one solve per epsilon of the schedule. HomotopyOptions::
  // relaxation_per_barrier has the measurement.
  double relaxation_per_barrier = 30.0;
  // Hold a free time step in stage 0 (as SolveHomotopy does).
  bool hold_time_step_in_first_stage = true;
  // Iterations of every stage but the last, at most (>= 1; the last keeps
  // interior_point.max_iterations). An intermediate stage need not
  // converge: the next one starts from where it stopped. Measured on the
  // biped speed sweeps at N = 40: stages that converged took at most 829
  // iterations, while the interior point started from an augmented-
  // Lagrangian stage 0 (the sweep's generic_al_first) sometimes stalled in
  // its first stage, infeasible, for all 3,000 (92 s of the 442 s default
  // sweep; 9 stages and 679 of 946 s of interior-point time in the first 44
  // solves at k_l = 5), and the next stage converged from there. With the
  // cap the default sweep took 345 s and found the same 50 points
  // (docs/experiments/interior_point.md, "Capped intermediate stages").
  int intermediate_stage_max_iterations = 1000;
  // Print one line per stage to stdout.
  bool verbose = false;
  // Called after every stage (the problem holds the stage's point); false
  // stops the homotopy there. May be empty.
  std::function<bool(const InteriorPointHomotopyStage&)> on_stage;
};

// What one epsilon stage did.
struct InteriorPointHomotopyStage {
  double relaxation = 0.0;       // at the stage's end
  bool follows_barrier = false;  // epsilon followed mu down to `relaxation`
  InteriorPointTermination termination =
      InteriorPointTermination::kInvalidInput;
  int iterations = 0;
  double objective = 0.0;      // problem->Objective() after the stage
  double max_violation = 0.0;  // Ceres-side measures after the stage
  double kkt_error = 0.0;      // scaled KKT error E_0 at the stage's end
  double time_s = 0.0;
};

struct InteriorPointHomotopySummary {
  bool usable = false;
  std::string message = "SolveInteriorPointHomotopy was not called.";
  // "complementarity violation 3.1e-04 at knot 17 > 1e-06"; empty when
  // feasible.
  std::string failed_constraint;
  // Why the stages ended before the schedule's last, if they did: the NLP
  // cannot take the problem (nothing was solved; message says why), a stage
  // left no finite point, or on_stage or stop_requested stopped them.
  bool nlp_unsupported = false;
  bool no_finite_point = false;
  bool interrupted = false;
  int stages = 0;
  int iterations = 0;          // summed over stages
  double objective = 0.0;      // problem->Objective(), exact
  double max_violation = 0.0;  // worst Ceres-side violation
  double kkt_error = 0.0;      // final stage's scaled KKT error
  // Wall time [s] of the whole solve and its split summed over stages
  // (InteriorPointSummary's: evaluation, Hessian, factorisation, line
  // search).
  double time_s = 0.0;
  double evaluation_time_s = 0.0;
  double hessian_time_s = 0.0;
  double factorization_time_s = 0.0;
  double line_search_time_s = 0.0;
  int num_factorizations = 0;
  int num_inertia_corrections = 0;
  int num_soft_restoration_steps = 0;
  // The NLP's size and the KKT matrix's (last stage).
  int num_variables = 0, num_rows = 0, num_slacks = 0;
  int kkt_nonzeros = 0, factor_nonzeros = 0;
  std::vector<InteriorPointHomotopyStage> stage_reports;

  // The stage table, one line per stage, and the verdict.
  std::string FullReport() const;
};

// The schedule, the feasibility tolerance and the threads from `homotopy`
// (the overload without it: problem->spec().homotopy).
void SolveInteriorPointHomotopy(const InteriorPointHomotopyOptions& options,
                                const HomotopyOptions& homotopy,
                                GaitProblem* problem,
                                InteriorPointHomotopySummary* summary);
void SolveInteriorPointHomotopy(const InteriorPointHomotopyOptions& options,
                                GaitProblem* problem,
                                InteriorPointHomotopySummary* summary);

}  // namespace ceres_gait

#endif  // CERES_GAIT_HOMOTOPY_INTERIOR_POINT_HOMOTOPY_H_
