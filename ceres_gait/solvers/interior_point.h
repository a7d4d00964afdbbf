// SolveInteriorPoint: a primal-dual interior-point method for an Nlp
// (solvers/nlp.h) in the style of Waechter & Biegler, "On the implementation
// of an interior-point filter line-search algorithm for large-scale
// nonlinear programming", Math. Program. 106 (2006) (IPOPT); the equation
// numbers below are that paper's.
//
// The problem. Fixed variables (x_L = x_U) are removed (held at their
// value). Every inequality row r (l_r < u_r) gets a slack s_r, so that with
// v = (x_free, s):
//   min f(x)  s.t.  d(v) = 0,  L <= v <= U,
//   d_r = c_r(x) - l_r (equalities),  d_r = c_r(x) - s_r (inequalities),
// the slacks' bounds being the rows' bounds. Bounds are relaxed by
// bound_relax_factor max(1, |bound|). Gradient-based scaling: f and each
// row c_r are multiplied by min(1, scaling_max_gradient / ||grad||_inf) at
// the starting point.
//
// The barrier problem (mu > 0, monotone Fiacco-McCormick):
//   min phi_mu(v) = f - mu sum ln(v_i - L_i) - mu sum ln(U_i - v_i)
//                   + kappa_d mu (sum_{lower only} (v_i - L_i)
//                                 + sum_{upper only} (U_i - v_i))
//   s.t. d(v) = 0,
// its primal-dual optimality conditions with multipliers y (rows), z_L, z_U:
//   grad f + J^T y - z_L + z_U = 0,  d = 0,
//   Z_L (V - L) e = mu e,  Z_U (U - V) e = mu e.
// The Newton step (eq. 13 after eliminating dz):
//   [ W + Sigma + delta_w I    J^T      ] [dv]     [grad phi_mu + J^T y]
//   [        J             -delta_c I   ] [dy] = - [        d          ]
//   Sigma = Z_L (V - L)^-1 + Z_U (U - V)^-1,
//   dz_L = mu (V - L)^-1 e - z_L - Z_L (V - L)^-1 dv,
//   dz_U = mu (U - V)^-1 e - z_U + Z_U (U - V)^-1 dv,
// W the Hessian of the Lagrangian f + y^T d (the Nlp's, sigma = 1). Inertia
// correction (Algorithm IC, section 3.1): the KKT matrix (KktSystem) must
// have inertia (n_v, m, 0); if not, delta_w is raised (first delta_w_first,
// or kappa_w_minus times the last; times kappa_w_plus_first, then
// kappa_w_plus, until delta_w_max); delta_c = delta_c_bar mu^kappa_c when
// the matrix is singular.
// Step sizes: the fraction-to-the-boundary rule (eq. 15) with tau =
// max(tau_min, 1 - mu) for v (alpha_max) and z (alpha_z, taken in full);
// y moves with the primal alpha.
// Line search: the filter of section 2.3 on (theta, phi_mu), theta =
// ||d||_1, with the switching condition (eq. 19), the Armijo condition (eq.
// 20), the sufficient decrease (eq. 18), the filter augmentation (eq. 22),
// up to max_soc second-order corrections (section 2.4) at the first trial
// and alpha_min (eq. 23). When the filter rejects every trial, a
// backtracking search on the l1 merit function phi_mu + nu ||d||_1 (nu large
// enough for descent; see PenaltyLineSearch) replaces IPOPT's restoration
// phase (option penalty_line_search: that search alone); if it fails too, a
// soft restoration step: the full step is taken if it reduces the
// primal-dual error E_mu by the factor soft_restoration_reduction;
// otherwise the solve ends.
// After multiplier_reset_iterations consecutive steps shorter than
// multiplier_reset_alpha, y is reset to the least-squares multipliers and the
// filter cleared (a heuristic in place of a restoration phase's exit).
// After each step z is kept within [mu / (kappa_sigma (v - L)), kappa_sigma
// mu / (v - L)] (eq. 16).
// Barrier update (eq. 7): when E_mu <= kappa_epsilon mu,
//   mu <- max(tolerance / 10, min(kappa_mu mu, mu^theta_mu)),
// the filter is reset (or, with barrier_target >= mu, the solve ends there);
// an Nlp whose row bounds follow mu (Nlp::BarrierChanged, e.g. a relaxation
// tied to the barrier) moves them, and the slacks are pushed into them.
// Convergence (eq. 5-6): the scaled error
//   E_0 = max(||grad f + J^T y - z||_inf / s_d, ||d||_inf,
//             ||Z (V - L) e||_inf / s_c) <= tolerance,
//   s_d = max(s_max, (||y||_1 + ||z||_1) / (m + n_z)) / s_max,
//   s_c = max(s_max, ||z||_1 / n_z) / s_max,  s_max = 100,
// and, unscaled, the worst row or bound violation of the Nlp <=
// constraint_violation_tolerance, the dual infeasibility <=
// dual_infeasibility_tolerance, the complementarity <=
// complementarity_tolerance. "Acceptable": the same with the acceptable_*
// tolerances at acceptable_iterations consecutive iterations.
//
// Start: x from the Nlp (or the warm start), pushed into the bounds by
// bound_push, bound_frac (eq. 14); s = c(x) pushed alike; z = bound_mult_init
// (or the warm start's, at least mult_bound_push); y the least-squares
// multipliers (dropped when ||y||_inf > constraint_multiplier_init_max) or
// the warm start's.
#ifndef CERES_GAIT_SOLVERS_INTERIOR_POINT_H_
#define CERES_GAIT_SOLVERS_INTERIOR_POINT_H_

#include <atomic>
#include <string>
#include <vector>

#include "ceres_gait/solvers/kkt_system.h"
#include "ceres_gait/solvers/nlp.h"

namespace ceres_gait {

struct InteriorPointOptions {
  // Termination ------------------------------------------------------------
  // The scaled KKT error E_0 (IPOPT tol).
  double tolerance = 1e-8;
  // Unscaled worst violation of a row or variable bound of the Nlp (IPOPT
  // constr_viol_tol is 1e-4; the bench holds both methods to 1e-8).
  double constraint_violation_tolerance = 1e-8;
  // Unscaled dual infeasibility and complementarity (IPOPT dual_inf_tol,
  // compl_inf_tol).
  double dual_infeasibility_tolerance = 1.0;
  double complementarity_tolerance = 1e-4;
  // Acceptable termination: these tolerances at acceptable_iterations
  // consecutive iterations (0: off). IPOPT's defaults.
  double acceptable_tolerance = 1e-6;
  double acceptable_constraint_violation_tolerance = 1e-2;
  int acceptable_iterations = 15;
  int max_iterations = 3000;

  // Barrier ----------------------------------------------------------------
  // mu of the first iteration (IPOPT mu_init; warm-started stages use a
  // small value, e.g. 1e-6).
  double mu_init = 0.1;
  // > 0: the solve ends (kBarrierTargetReached) once it has solved the
  // barrier problem of a mu <= barrier_target (E_mu <= kappa_epsilon mu)
  // instead of driving mu to tolerance / 10 (IPOPT mu_target is another
  // idea: it keeps mu there). 0: off.
  double barrier_target = 0.0;
  double kappa_epsilon = 10.0;
  double kappa_mu = 0.2;
  double theta_mu = 1.5;
  double tau_min = 0.99;
  // z safeguard (eq. 16).
  double kappa_sigma = 1e10;
  // Damping of one-sided bounds in phi_mu.
  double kappa_d = 1e-5;

  // Starting point ---------------------------------------------------------
  // Push of x and s into their bounds (eq. 14: kappa_1, kappa_2); warm
  // starts use 1e-9.
  double bound_push = 1e-2;
  double bound_frac = 1e-2;
  // z of a cold start, and the floor of a warm start's z.
  double bound_mult_init = 1.0;
  double mult_bound_push = 1e-9;
  double constraint_multiplier_init_max = 1e3;
  // Relative relaxation of every bound.
  double bound_relax_factor = 1e-8;
  // Gradient-based scaling of f and every row (0: off).
  double scaling_max_gradient = 100.0;

  // Line search (section 2.3) ----------------------------------------------
  double gamma_theta = 1e-5;
  double gamma_phi = 1e-8;
  double delta = 1.0;
  double s_theta = 1.1;
  double s_phi = 2.3;
  double eta_phi = 1e-8;
  double alpha_min_frac = 0.05;
  int max_soc = 4;
  double kappa_soc = 0.99;
  // The l1 merit function instead of the filter (true), or only as the
  // fallback when the filter rejects every trial (false).
  bool penalty_line_search = false;
  // Soft restoration: accept the full step when E_mu falls by this factor.
  double soft_restoration_reduction = 0.9999;
  // Consecutive soft restoration steps before the solve ends.
  int max_soft_restoration_steps = 10;
  // After multiplier_reset_iterations consecutive steps with alpha <
  // multiplier_reset_alpha, y is reset to the least-squares multipliers (0
  // when they exceed constraint_multiplier_init_max) and the filter cleared
  // (0: never).
  int multiplier_reset_iterations = 5;
  double multiplier_reset_alpha = 1e-2;

  // Inertia correction (section 3.1) ---------------------------------------
  double delta_w_first = 1e-4;
  double delta_w_min = 1e-20;
  double delta_w_max = 1e40;
  double kappa_w_minus = 1.0 / 3.0;
  double kappa_w_plus = 8.0;
  double kappa_w_plus_first = 100.0;
  double delta_c_bar = 1e-8;
  // After an iteration that needed delta_w > 0, start the next one's
  // correction at kappa_w_minus times that delta_w instead of trying
  // delta_w = 0 first (IPOPT tries 0 every iteration). Saves a
  // factorisation per iteration where the Hessian stays indefinite.
  bool inertia_memory = true;
  double kappa_c = 0.25;
  // Static regularisation of every factorisation, delta_w += primal_
  // regularization and delta_c += dual_regularization, so that the KKT
  // matrix is quasi-definite once W + Sigma is positive definite and factors
  // in any order (an unbounded variable that enters linearly has a zero
  // diagonal); iterative refinement against the matrix without it (up to
  // refinement_steps solves) removes its effect on the step. 0 and 0: the
  // plain method (IPOPT's), which needs delta_w > 0 whenever a pivot is zero.
  double primal_regularization = 1e-8;
  double dual_regularization = 1e-8;
  int refinement_steps = 10;
  // The KKT ordering (kkt_system.h). Measured on the biped (N = 40, v =
  // 0.3, backward Euler): kPrimalFirst 270 iterations, COT 0.03945, factor
  // nonzeros 374k (232k since the slack rows go first); kAmd (131k) 428
  // iterations and another local optimum, COT 0.05578: its dual-first
  // pivots (-delta_c) lose accuracy the refinement does not recover.
  // kMatchedPairs factorises 2 times faster (biped, 6.0 against 12.0 ms,
  // the same iterations and optimum at v = 0.3) but its solves are less
  // accurate (unrefined residual 12 times larger, a few refinements stall
  // above 1e-8); where the paths part, its optima were cheaper in 15 and
  // costlier in 17 of 32 comparisons, among them 6 of the main job's 8
  // sweep points, its sweep 1.5 times faster
  // (docs/experiments/interior_point.md).
  KktOrdering kkt_ordering = KktOrdering::kPrimalFirst;

  // Print one line per iteration to stdout.
  bool verbose = false;
  // When set (read before every iteration), the solve stops with
  // kInterrupted at its current point. Not owned.
  const std::atomic<bool>* stop_requested = nullptr;

  bool IsValid(std::string* error) const;
};

// A primal-dual point in the Nlp's own units: x [n], y [m] (rows), z_lower,
// z_upper [n] (bounds of x; 0 where a bound is absent). The multipliers
// follow the Lagrangian f + y^T c - z_lower^T (x - x_L) + z_upper^T (x -
// x_U): y_r > 0 at an active upper row bound.
struct PrimalDualPoint {
  std::vector<double> x, y, z_lower, z_upper;
};

enum class InteriorPointTermination {
  kConverged,             // E_0 and the unscaled tests below tolerance
  kAcceptable,            // the acceptable tolerances held long enough
  kMaxIterations,         //
  kLineSearchFailed,      // no acceptable step, soft restoration failed
  kFactorizationFailed,   // delta_w beyond delta_w_max
  kEvaluationFailed,      // the Nlp failed at the start or a multiplier step
  kInterrupted,           // InteriorPointOptions::stop_requested was set
  kBarrierTargetReached,  // the barrier problem at barrier_target solved
  kInvalidInput,          // options, sizes or bounds
};
const char* ToString(InteriorPointTermination termination);

struct InteriorPointSummary {
  InteriorPointTermination termination =
      InteriorPointTermination::kInvalidInput;
  std::string message = "SolveInteriorPoint was not called.";
  int iterations = 0;
  // Unscaled objective, worst row/bound violation, dual infeasibility,
  // complementarity at the returned point; the scaled KKT error E_0; the
  // final mu.
  double objective = 0.0;
  double constraint_violation = 0.0;
  double dual_infeasibility = 0.0;
  double complementarity = 0.0;
  double kkt_error = 0.0;
  double mu = 0.0;
  int num_factorizations = 0;
  int num_inertia_corrections = 0;  // iterations with delta_w > 0
  int num_second_order_corrections = 0;
  int num_soft_restoration_steps = 0;
  int num_penalty_steps = 0;  // filter failures taken by the l1 merit
  int num_multiplier_resets = 0;
  int num_function_evaluations = 0;  // f and c at trial points
  // Wall time [s]: all, the Nlp's f / grad f / c / J evaluations, its
  // Hessian, the KKT assembly + factorisation + solves, and the line search
  // outside evaluations.
  double time_s = 0.0;
  double evaluation_time_s = 0.0;
  double hessian_time_s = 0.0;
  double factorization_time_s = 0.0;
  double line_search_time_s = 0.0;
  // Sizes: free variables, slacks, rows, KKT and factor nonzeros.
  int num_free_variables = 0, num_slacks = 0, num_rows = 0;
  int kkt_nonzeros = 0, factor_nonzeros = 0;

  bool IsSolutionUsable() const {
    return termination == InteriorPointTermination::kConverged ||
           termination == InteriorPointTermination::kAcceptable;
  }
  // One line: termination, iterations, objective, errors, time split.
  std::string BriefReport() const;
};

// Solves `nlp` from warm_start (null: the Nlp's StartingPoint, y and z as
// above) and writes the final point into *solution (also when not
// converged: the last iterate) and nlp->FinalizeSolution.
void SolveInteriorPoint(const InteriorPointOptions& options,
                        Nlp* nlp,
                        const PrimalDualPoint* warm_start,
                        PrimalDualPoint* solution,
                        InteriorPointSummary* summary);

}  // namespace ceres_gait

#endif  // CERES_GAIT_SOLVERS_INTERIOR_POINT_H_
