// GaitNlp: the constrained NLP of a built GaitProblem (an Nlp, solvers/nlp.h),
// read off the same residual blocks the Ceres path solves, so that the
// library's interior-point core and the bench's IPOPT peer solve the
// identical problem:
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
// x: the ambient coordinates of every non-constant parameter block, in
// GetParameterBlocks order; the coordinates a ceres::SubsetManifold holds
// (locked coordinates) and a held time step are fixed variables (x_L = x_U);
// p: one slack per work term, after the parameter blocks.
// The work terms are those of the spec's cost blocks
// (GaitNlpOptions::cost_formulation "slack", the default): for every
// interval k and input i, cost positive_work with the displacement work
// (backward Euler): work = tau_{k+1,i} (u_{k+1,i} - u_{k,i}), w = 1; with the
// trapezoidal positive power (partial trapezoid): two terms,
// work = h/2 tau_{k+1,i} u'_{k,i} and h/2 tau_{k+1,i} u'_{k+1,i}, w = 1 each;
// cost_of_transport: work = tau_{k+1,i} u'_{k+1,i}, w = 1 / (v (N - 1))
// (backward Euler), or the powers at both knots with w = 1 / (2 v (N - 1))
// each (partial trapezoid). At a solution p_j = max(work_j, 0) wherever
// w_j > 0, so f is the exact W or COT: no smoothing. The Ceres cost blocks
// these replace (PositiveWorkCost, TrapezoidalPositiveWorkCost,
// PositivePowerCost) are matched by their parameter blocks and dropped; Build
// checks that they equal sum w_j max(work_j, 0) at the start (delta set to
// 1e-9 for the check). With cost_formulation "smoothed" those Ceres blocks
// are the cost as they are. The other cost residual blocks (tracking) are the
// residual blocks of the ceres::Problem that are not in the ConstraintSet
// (rho_b is the block's loss, identity when none). The contact conditions
// are the Scholtes relaxation of phi lambda = 0 (the Ceres side uses the
// smoothed Fischer-Burmeister equality FB(phi / h0, lambda; epsilon / h0) = 0
// with the same h0, the spec's time step); both have phi lambda <= epsilon at
// a solution.
//
// Derivatives: the Jacobian is the residuals' own autodiff Jacobian in
// ambient coordinates (dense per (block, parameter block) pair). The Hessian
// of the Lagrangian sigma f + y^T c is assembled per residual block b over
// its free variables by central differences of the block's exact gradient
// G_b = J_b^T w_b (w_b: the rows' multipliers, or rho_b' r_b for a cost):
//   H_b e_j ~ (G_b(x + d_j e_j) - G_b(x - d_j e_j)) / (2 d_j),
//   d_j = hessian_step max(1, |x_j|),
// for j in P_b, the block's variables outside the largest set A_b in which
// its rows are jointly affine (r_b = a(x_P) + B(x_P) x_A, so H_b[A, A] = 0;
// GaitNlpOptions::exploit_linearity); H_b[i, j] for i in A_b, j in P_b from
// column j, symmetrised where both are in P_b; the dense lower triangle of
// every block (2 |P_b| gradient evaluations; blocks whose weight is zero
// are skipped). A dynamics block computes its own H_b instead
// (GaitNlpOptions::own_block_hessians): differences of the forward dynamics
// alone, each of its evaluations over its own (q, q')
// (ceres_gait/residuals/dynamics_cost_function.h).
//
// Built from a ceres::Problem and its ConstraintSet alone (the second
// constructor; the multiple shooting's interior point), the NLP has no
// Scholtes rows and no work slacks of its own: every block of the set is a
// row of its kind and every other residual block a cost term.
//
// Callbacks write x into the problem's parameter memory (the Trajectory) and
// evaluate the cost functions on the blocks' own pointers, so the problem's
// relaxation and smoothing pointers apply as in a ceres::Solve.
#ifndef CERES_GAIT_TRANSCRIPTION_GAIT_NLP_H_
#define CERES_GAIT_TRANSCRIPTION_GAIT_NLP_H_

#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "ceres/cost_function.h"
#include "ceres/loss_function.h"
#include "ceres_gait/solvers/homotopy_options.h"
#include "ceres_gait/solvers/nlp.h"
#include "ceres_gait/transcription/gait_problem.h"

namespace ceres_gait {

struct GaitNlpOptions {
  // The positive-work cost. "slack": one slack p >= 0 per work term with the
  // row p - work >= 0 and the linear objective sum w p (exact, no
  // smoothing). "smoothed": the Ceres cost blocks r = sqrt(2 w
  // softplus_delta(work) + eta) as 1/2 r^2, delta as the problem's smoothing.
  std::string cost_formulation = "slack";
  // "slack": each slack starts at max(work, 0) + slack_margin.
  double slack_margin = 1e-3;
  // The central-difference step of the Hessian, hessian_step * max(1, |x_j|).
  // Not exact to round-off: the error grows like step^2 times the third
  // derivatives (and like step^2 / delta^2 with the cost smoothing delta).
  double hessian_step = 1e-5;
  // "forward" (the default): (G_b(x + d_j e_j) - G_b(x)) / d_j with d_j =
  // 1.5e-8 max(1, |x_j|), |P_b| + 1 evaluations per block, error O(d_j)
  // relative; "central": the formula below, 2 |P_b| evaluations, error
  // O(hessian_step^2). Measured (biped N = 40, v = 0.3 and 1.0, both
  // schemes; hopper_hop): forward takes half the Hessian time and reached
  // the same optimum (or, biped PT v = 0.3, a cheaper one) in as many or
  // fewer iterations; docs/experiments/interior_point.md.
  std::string hessian_differences = "forward";
  // Perturb only P_b, the variables outside the largest set in which the
  // block's rows are jointly affine (found greedily at Build; the rest of
  // the Hessian block is zero there and follows by symmetry). In the
  // backward-Euler dynamics q_k, q'_k, tau_{k+1} and lambda_{k+1} enter
  // affinely given (q_{k+1}, q'_{k+1}, h). false: P_b = every variable.
  bool exploit_linearity = true;
  // Ask a constraint block that computes its own Hessian of w^T r
  // (ceres_gait/residuals/weighted_residual_hessian.h: the dynamics
  // defects, which difference the forward dynamics alone and each of its
  // two evaluations over its own coordinates) for it, with the rule above;
  // false: difference its gradient like every other block's. Measured:
  // docs/experiments/interior_point.md, "The dynamics' own Hessian".
  bool own_block_hessians = true;
  // Threads of the Hessian's differences (over residual blocks, from 32
  // blocks on); 0: the problem's homotopy.num_threads, the threads the
  // Ceres path uses.
  int num_threads = 0;
};

// Defined in gait_nlp.cc.
struct GaitNlpTerm;
struct GaitNlpWorkTerm;
enum class GaitNlpRowKind;

class GaitNlp final : public Nlp {
 public:
  GaitNlp(const GaitNlpOptions& options, GaitProblem* problem);
  // The NLP of a transcription that is only a ceres::Problem and its
  // ConstraintSet (the multiple shooting): every block of the set is a row,
  // equality or inequality as its kind (contact blocks too), every other
  // residual block a cost term; cost_formulation must be "smoothed" (the
  // work slacks need a GaitProblem) and nothing is held at SetStage. The
  // Hessian runs on options.num_threads threads (0: one).
  GaitNlp(const GaitNlpOptions& options,
          ceres::Problem* problem,
          const ConstraintSet* constraints);
  ~GaitNlp() override;

  // Reads the NLP off the problem. False with *error when it has a part the
  // NLP cannot take (a manifold other than SubsetManifold, a loss on a
  // constraint, an unknown model or cost, the slack formulation without a
  // GaitProblem).
  bool Build(std::string* error);

  // The relaxation epsilon of the next solve and whether the time step is
  // held (x_L = x_U = its current value).
  void SetStage(double relaxation, bool hold_time_step) {
    relaxation_ = stage_relaxation_ = relaxation;
    hold_time_step_ = hold_time_step;
    relaxation_per_barrier_ = 0.0;
  }
  // Ties epsilon of the next solve to the barrier parameter mu of the
  // solver (BarrierChanged): epsilon = min(the stage's, max(lowest,
  // ratio mu)), the problem's relaxation with it (ratio 0: epsilon is the
  // stage's). Call after SetStage.
  void RelaxWithBarrier(double ratio, double lowest) {
    relaxation_per_barrier_ = ratio;
    lowest_relaxation_ = lowest;
  }
  // The relaxation of the last evaluation's rows.
  double relaxation() const { return relaxation_; }

  int num_held() const;
  int num_work_slacks() const { return static_cast<int>(slacks_.size()); }
  int function_evaluations() const { return function_evaluations_; }
  int jacobian_evaluations() const { return jacobian_evaluations_; }
  int hessian_evaluations() const { return hessian_evaluations_; }
  // Seconds in the evaluations, and the part in HessianValues.
  double evaluation_time() const { return evaluation_time_; }
  double hessian_time() const { return hessian_time_; }
  // The last evaluation that failed, if any ("" otherwise).
  const std::string& evaluation_error() const { return evaluation_error_; }

  // ---- Nlp ----------------------------------------------------------------
  int num_variables() const override { return static_cast<int>(x_.size()); }
  int num_rows() const override { return static_cast<int>(row_kinds_.size()); }
  int num_jacobian_nonzeros() const override { return num_jacobian_nonzeros_; }
  int num_hessian_nonzeros() const override { return num_hessian_nonzeros_; }
  void Bounds(double* x_lower,
              double* x_upper,
              double* row_lower,
              double* row_upper) const override;
  // The current point: the initial guess, then the last FinalizeSolution.
  void StartingPoint(double* x) const override;
  bool Objective(const double* x, double* f) override;
  bool Gradient(const double* x, double* gradient) override;
  bool Rows(const double* x, double* c) override;
  void JacobianStructure(int* rows, int* columns) const override;
  bool JacobianValues(const double* x, double* values) override;
  void HessianStructure(int* rows, int* columns) const override;
  bool HessianValues(const double* x,
                     double sigma,
                     const double* y,
                     double* values) override;
  // Keeps x as the current point and writes it into the parameter blocks.
  void FinalizeSolution(const double* x) override;
  bool BarrierChanged(double mu) override;

 private:
  using Term = GaitNlpTerm;
  using WorkTerm = GaitNlpWorkTerm;
  using RowKind = GaitNlpRowKind;
  // A private copy of one term's parameter values (TermHessian).
  struct TermPoint {
    std::vector<std::vector<double>> values;
    std::vector<const double*> pointers;
    std::vector<double*> entries;  // entries[j]: local variable j's copy
  };
  struct VariableBlock {
    double* values;
    int size;
    int offset;
  };

  bool AddVariables(std::string* error);
  bool AddSlackVariables(std::vector<std::vector<double*>>* ceres_blocks,
                         std::string* error);
  bool AddContactRows(const std::vector<double*>& parameters,
                      std::string* error);
  Term MakeTerm(const ceres::CostFunction* function,
                std::vector<double*> parameters) const;
  void AddRows(Term term, RowKind kind_even, RowKind kind_odd);
  bool AddConstraintRows(std::string* error);
  bool AddCostTerms(const std::vector<std::vector<double*>>& ceres_blocks,
                    std::string* error);
  void BuildHessianStructure();
  // Writes x into the parameter blocks.
  void Scatter(const double* x);
  // Evaluates `term` at the parameter blocks' current values into
  // term->values (and its Jacobians when asked). False on a failed or
  // non-finite evaluation (recorded in evaluation_error_).
  bool EvaluateTerm(Term* term,
                    bool with_jacobians,
                    const double* const* parameters = nullptr);
  // The gradient of the term's scalar w^T values (constraint rows, weights
  // `weights`) or of 1/2 rho(|r|^2) (cost terms, weights null), over
  // term.variables, into `gradient`.
  bool TermGradient(Term* term,
                    const double* weights,
                    std::vector<double>* gradient,
                    const double* const* parameters = nullptr);
  // The term's Hessian block (times `scale`) into values + first_hessian.
  bool TermHessian(Term* term,
                   const double* weights,
                   double scale,
                   double* values);
  bool HessianColumn(Term* term,
                     const double* weights,
                     double scale,
                     int j,
                     const std::vector<double>& center,
                     TermPoint* point,
                     std::vector<double>* column);
  bool OwnTermHessian(const Term& term,
                      const double* weights,
                      double scale,
                      double* values);
  void CopyTermPoint(const Term& term, TermPoint* point) const;
  void FindPerturbedVariables();
  bool JointlyAffine(Term* term, const std::vector<int>& affine);
  bool AffineColumns(Term* term,
                     const std::vector<int>& affine,
                     std::vector<double>* columns);
  double* VariablePointer(int variable) const;
  // cost_formulation "slack": checks the work terms against the replaced
  // Ceres cost blocks (`replaced`, on `replaced_parameters`) at the current
  // point and starts the slacks at max(work, 0) + slack_margin.
  bool CheckAndStartSlacks(
      const std::vector<const ceres::CostFunction*>& replaced,
      std::vector<std::vector<double*>>* replaced_parameters,
      std::string* error);

  GaitNlpOptions options_;
  GaitProblem* problem_ = nullptr;  // null: a problem and a ConstraintSet
  ceres::Problem* ceres_problem_;
  const ConstraintSet* constraint_set_;
  int hessian_threads_;  // GaitNlpOptions::num_threads, resolved
  std::unique_ptr<ceres::CostFunction> contact_rows_;
  double gap_scale_ = 1.0;

  std::vector<VariableBlock> blocks_;
  std::vector<int> block_of_variable_;
  std::vector<double> lower_, upper_;
  std::vector<bool> held_;
  std::unordered_map<const double*, int> offset_of_;
  int time_step_variable_ = -1;
  std::vector<Term> constraints_;
  std::vector<Term> costs_;
  // cost_formulation "slack": the work terms' rows (owned), the slack
  // variables' memory (one per term, a variable block each; never resized
  // after Build took pointers) and the linear objective sum w_j x[p_j].
  std::vector<WorkTerm> work_terms_;
  std::vector<double> slacks_;
  std::vector<std::pair<int, double>> linear_costs_;
  std::vector<RowKind> row_kinds_;
  int num_jacobian_nonzeros_ = 0;
  int num_hessian_nonzeros_ = 0;

  double relaxation_ = 1.0;
  double stage_relaxation_ = 1.0;
  double relaxation_per_barrier_ = 0.0;
  double lowest_relaxation_ = 0.0;
  bool hold_time_step_ = false;
  // The current point: the initial guess, then each solve's.
  std::vector<double> x_;

  int function_evaluations_ = 0;
  int jacobian_evaluations_ = 0;
  int hessian_evaluations_ = 0;
  double evaluation_time_ = 0.0;
  double hessian_time_ = 0.0;
  std::string evaluation_error_;
  std::mutex error_mutex_;  // evaluation_error_ under the parallel Hessian
};

// The (epsilon, smoothing delta) of every relaxation stage. epsilon:
// initial_relaxation, times relaxation_reduction per stage, down to
// final_relaxation (a value within a relative 1e-9 of it counts as it:
// 1e-2 * 0.1^9 is 1.0000000000000003e-11 in floating point). delta:
// max(epsilon, smoothing_floor) as in SolveHomotopy; with smoothing_hold > 0,
// max(hold, floor) until epsilon is final, then times relaxation_reduction
// per extra stage at the final epsilon down to max(final_relaxation, floor).
std::vector<std::pair<double, double>> RelaxationSchedule(
    const HomotopyOptions& homotopy, double smoothing_hold);

// The Ceres-side measures at the problem's current point (dynamics, boundary,
// limits, friction and complementarity violations): the worst violation and,
// when it exceeds `tolerance`, "<what> <value> at knot <k> > <tol>" in
// *failed_constraint (cleared otherwise).
double MeasureViolation(const GaitProblem& problem,
                        double tolerance,
                        std::string* failed_constraint);

}  // namespace ceres_gait

#endif  // CERES_GAIT_TRANSCRIPTION_GAIT_NLP_H_
