// SolveHomotopy: the outer loop that drives the contact relaxation epsilon to
// its final value, on the problem's grid after the coarser grids of mesh
// continuation, with the restarts from the solution, for either method of
// HomotopyOptions::method (docs/method.md section 4).
//
// "interior_point" (the default): the stages of SolveInteriorPointHomotopy
// (homotopy/interior_point_homotopy.h), each recorded as a HomotopyStage
// (iterations, termination, the scaled KKT error in gradient_max_norm, the
// same violation measures); usable when the final stage is a KKT point
// within every feasibility tolerance.
//
// "augmented_lagrangian": the equality constraints are enforced by
// augmented-Lagrangian penalties and multipliers.
// Each stage is one warm-started ceres::Solve on the same Problem; epsilon,
// the penalties and the multipliers change only between stages:
//   stage s: epsilon_s = max(initial * reduction^s, final); Solve; measure the
//            dynamics defect, boundary defect and complementarity violation;
//            y <- y + rho c.
// Once epsilon is final, polishing stages follow; rho grows (x penalty_growth,
// capped) only when a final-epsilon stage reduced the violation by less than
// 1 / stall_ratio. The loop stops when two consecutive final-epsilon stages
// are feasible and the objective settled, or after max_polish_stages.
// A free time step is held in stage 0 and released afterwards. A stage whose
// solve fails is retried from the previous stage's point with a smaller
// relaxation step (back-off). The driver keeps the best usable point it has
// seen and never returns a worse one.
//
// Usage mirrors ceres::Solve:
//   HomotopySummary summary;
//   SolveHomotopy(problem->spec().homotopy, problem.get(), &summary);
//   std::cout << summary.FullReport();
//   if (summary.IsSolutionUsable()) ...
#ifndef CERES_GAIT_HOMOTOPY_HOMOTOPY_SOLVER_H_
#define CERES_GAIT_HOMOTOPY_HOMOTOPY_SOLVER_H_

#include <string>
#include <vector>

#include "ceres_gait/solvers/constraint_set.h"
#include "ceres_gait/solvers/homotopy_options.h"
#include "ceres_gait/transcription/gait_problem.h"

namespace ceres_gait {

enum class HomotopyTermination {
  kNotRun,          // SolveHomotopy was not called
  kInvalidOptions,  // HomotopyOptions::IsValid failed; nothing was solved
  kConverged,       // feasible and settled at the final relaxation
  kNotConverged,    // ran out of stages; the last iterate is not usable
  kFailure,         // a Ceres solve failed (e.g. a non-finite evaluation)
  kInterrupted,     // HomotopyOptions::stop_requested; the point is not usable
};
const char* ToString(HomotopyTermination termination);

// What one stage did and where it left the iterate.
struct HomotopyStage {
  int index = -1;
  double relaxation = -1.0;
  double penalty = -1.0;
  int ceres_iterations = -1;
  std::string ceres_termination;
  double objective = -1.0;
  // How far the stage's inner solve is from stationary: Ceres's max norm of
  // the (projected) gradient of the stage's augmented-Lagrangian objective
  // at its last iterate (-1 when Ceres ran no iteration), or the interior
  // point's scaled KKT error.
  double gradient_max_norm = -1.0;
  // Worst violations after the stage (see GaitProblem and ConstraintSet).
  GroupViolation dynamics;
  GroupViolation boundary;
  GroupViolation limits;            // inequality bounds (h, coordinates)
  GroupViolation friction;          // friction cone and no-slip band
  GroupViolation contact_residual;  // relaxed FB residual at this epsilon
  GroupViolation complementarity;   // conditions (2), (3), (5): GaitProblem
  double time_in_seconds = -1.0;
  // The stage failed and was retried from the previous point with a smaller
  // relaxation step.
  bool backed_off = false;

  // The largest of the violations that decide usability: dynamics,
  // boundary, limits, friction and complementarity.
  double WorstViolation() const;
  // The one-line log of this stage.
  std::string Report() const;
};

struct HomotopySummary {
  // The method that solved: HomotopyOptions::method, or augmented_lagrangian
  // when the interior point cannot take the problem (a Ceres loss on a
  // constraint group: the NLP treats constraints as hard), and then why.
  std::string method;
  std::string method_fallback;
  HomotopyTermination termination = HomotopyTermination::kNotRun;
  std::string message = "SolveHomotopy was not called.";
  // Which constraint keeps the solution from being usable, and where
  // ("complementarity violation 3.1e-04 at knot 17 > 1e-06"); empty when
  // usable.
  std::string failed_constraint;
  std::vector<HomotopyStage> stages;
  // The returned point's violations and objective (the last stage's, unless
  // the driver went back to an earlier, better usable point).
  HomotopyStage final_point;
  int num_backoffs = 0;
  // Restarts from the solution (HomotopyOptions::max_restarts): how many ran
  // and how many were kept; their stages are in `stages`.
  int num_restarts = 0;
  int num_restarts_kept = 0;
  // Mesh continuation: the knots of every grid solved before this one,
  // coarsest first (empty without continuation), and how many homotopy
  // stages they took. Iterations, evaluations and times below include them.
  std::vector<int> coarse_knots;
  int num_coarse_stages = 0;
  double total_time_in_seconds = -1.0;
  int total_ceres_iterations = 0;
  // Cost and Jacobian evaluations of all Ceres solves.
  int total_residual_evaluations = 0;
  int total_jacobian_evaluations = 0;
  // Ceres's time split, summed over stages.
  double residual_evaluation_time_in_seconds = 0.0;
  double jacobian_evaluation_time_in_seconds = 0.0;
  double linear_solver_time_in_seconds = 0.0;
  double preprocessor_time_in_seconds = 0.0;
  // interior_point: the residual-evaluation time above is the NLP's f, c and
  // Jacobian evaluations, the linear-solver time the KKT factorisations and
  // solves, and this the Hessian's differences.
  double hessian_time_in_seconds = 0.0;
  // interior_point: KKT factorisations (with the inertia corrections' extra
  // ones), summed over stages.
  int num_factorizations = 0;
  // Relative change of the objective over the last stage.
  double final_objective_change = -1.0;
  bool usable = false;

  bool IsSolutionUsable() const { return usable; }
  // One line: termination, stages, iterations, time.
  std::string BriefReport() const;
  // The stage table and the verdict.
  std::string FullReport() const;
};

// With HomotopyOptions::mesh_continuation_knots > 0 and a larger grid, the
// problem is first solved on coarser grids (built from problem->spec()) and
// the result resampled as the starting point (see HomotopyOptions).
void SolveHomotopy(const HomotopyOptions& options,
                   GaitProblem* problem,
                   HomotopySummary* summary);

}  // namespace ceres_gait

#endif  // CERES_GAIT_HOMOTOPY_HOMOTOPY_SOLVER_H_
