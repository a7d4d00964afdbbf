// The IPOPT peer of the homotopy solver (bench/ipopt_gait_solver.h): a
// Ipopt::TNLP over a built GaitProblem, the Scholtes contact rows per model,
// and the epsilon-stage loop.
//
// The NLP is read off the ceres::Problem and the ConstraintSet:
//   variables    the ambient entries of every non-constant parameter block,
//                in GetParameterBlocks order; x_L = x_U = value for the
//                entries a SubsetManifold holds (PlusJacobian row = 0) and
//                for a held time step; otherwise the block's Ceres bounds,
//                +-2e19 (IPOPT's infinity is 1e19) where none is set.
//   constraints  block after block of the ConstraintSet except the contact
//                group: the raw constraint CostFunction's values c or g
//                (g_L = g_U = 0, or -inf <= g <= 0); then per contact block
//                (q_k, lambda_k) the rows of ScholtesContact:
//                  s_i = phi_i(q) / h0 in [0, inf),
//                  s_i lambda_y,i in (-inf, epsilon / h0],
//                with lambda_y,i >= 0 as the variable's lower bound.
//                Then, with cost_formulation "slack", one row per work term
//                j (SlackWork): p_j - work_j in [0, inf).
//   objective    f = sum_j w_j p_j (slack) + sum_b 1/2 rho_b(|r_b|^2),
//                grad f = w_j + sum_b rho_b' J_b^T r_b (rho_b(s) = s without
//                a loss) over the residual blocks that are not in the
//                ConstraintSet and, with "slack", not a matched work block.
// Every Jacobian is the CostFunction's own, in ambient coordinates (not
// ceres::Problem::Evaluate's tangent-space one). The Jacobian of g is dense
// per (block, parameter block) pair, its structure built once. Callbacks
// write x into the problem's parameter memory (the Trajectory) and evaluate
// the cost functions on the blocks' own pointers, so the problem's relaxation
// and smoothing pointers apply as in a ceres::Solve.
#include "bench/ipopt_gait_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <memory>
#include <sstream>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "IpIpoptApplication.hpp"
#include "IpRegOptions.hpp"
#include "IpSolveStatistics.hpp"
#include "IpTNLP.hpp"
#include "ceres/autodiff_cost_function.h"
#include "ceres/cost_function.h"
#include "ceres/loss_function.h"
#include "ceres/manifold.h"
#include "ceres/problem.h"
#include "ceres_gait/models/hopper1d.h"
#include "ceres_gait/models/model_parameters.h"
#include "ceres_gait/models/planar_biped.h"
#include "ceres_gait/numerics/eigen_types.h"
#include "ceres_gait/solvers/constraint_set.h"
#include "ceres_gait/transcription/problem_spec.h"
#include "ceres_gait/transcription/trajectory.h"

namespace ceres_gait {
namespace {

// Bounds at or beyond IPOPT's nlp_lower/upper_bound_inf (1e19) are infinite.
constexpr double kInfinity = 2e19;

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

// The Scholtes rows of one knot: per contact i, with s_i = phi_i(q) / h0,
//   row 2 i     = s_i                  (>= 0)
//   row 2 i + 1 = s_i lambda_y,i       (<= epsilon / h0),
// phi_i = Model::ContactGaps(q)[i], lambda_y,i = lambda[NormalForceIndex(i)],
// h0 the gap scale of ContactComplementarity. epsilon is in the row's bound,
// not in the functor. Parameter blocks: q_k, lambda_k.
template <typename Model>
class ScholtesContact {
 public:
  static constexpr int kNumResiduals = 2 * Model::kNumContacts;

  ScholtesContact(const Model& model, double gap_scale)
      : model_(model), gap_scale_(gap_scale) {}

  template <typename T>
  bool operator()(const T* q_ptr, const T* lambda_ptr, T* rows) const {
    const Vec<T, Model::kNumCoordinates> q =
        ConstVecMap<T, Model::kNumCoordinates>(q_ptr);
    const Vec<T, Model::kNumContacts> gaps = model_.ContactGaps(q);
    const T inverse_scale(1.0 / gap_scale_);
    for (int i = 0; i < Model::kNumContacts; ++i) {
      const T scaled_gap = gaps[i] * inverse_scale;
      rows[2 * i] = scaled_gap;
      rows[2 * i + 1] = scaled_gap * lambda_ptr[Model::NormalForceIndex(i)];
    }
    return true;
  }

  static ceres::CostFunction* Create(const Model& model, double gap_scale) {
    return new ceres::AutoDiffCostFunction<ScholtesContact,
                                           kNumResiduals,
                                           Model::kNumCoordinates,
                                           Model::kNumContactForces>(
        new ScholtesContact(model, gap_scale));
  }

 private:
  Model model_;
  double gap_scale_;
};

// The model of `spec`, built as BuildGaitProblem builds it (the spec's
// parameter map applied onto the defaults).
template <typename Model>
bool CreateContactRowsForModel(const ProblemSpec& spec,
                               std::unique_ptr<ceres::CostFunction>* rows,
                               std::string* error) {
  typename Model::Parameters parameters;
  if (!ModelParametersOf(spec.model_parameters, &parameters, error)) {
    return false;
  }
  rows->reset(ScholtesContact<Model>::Create(Model(parameters), spec.h));
  return true;
}

bool CreateContactRows(const ProblemSpec& spec,
                       std::unique_ptr<ceres::CostFunction>* rows,
                       std::string* error) {
  if (spec.model == Hopper1D::Name()) {
    return CreateContactRowsForModel<Hopper1D>(spec, rows, error);
  }
  if (spec.model == PlanarBiped::Name()) {
    return CreateContactRowsForModel<PlanarBiped>(spec, rows, error);
  }
  *error = "model '" + spec.model + "' has no contact rows in the IPOPT peer";
  return false;
}

// The work of one slack row, for input i with motor coordinate u_i:
//   kDisplacement  tau_{k+1,i} (u_{k+1,i} - u_{k,i})  (a = q_k, b = q_k+1)
//   kStartPower    tau_{k+1,i} u'_{k,i}               (a = q'_k, b = q'_k+1)
//   kEndPower      tau_{k+1,i} u'_{k+1,i}             (the same blocks)
// times `scale`, and times h with the time-step block.
enum class WorkKind { kDisplacement, kStartPower, kEndPower };

// The row p - work >= 0 of one work term. Parameter blocks: a [n], b [n],
// tau_{k+1} [nu], (h [1],) p [1].
template <typename Model>
class SlackWork {
 public:
  SlackWork(WorkKind kind, int input, double scale)
      : kind_(kind),
        input_(input),
        motor_(Model::MotorCoordinates()[input]),
        scale_(scale) {}

  template <typename T>
  T Work(const T* a, const T* b, const T* tau) const {
    const T& torque = tau[input_];
    switch (kind_) {
      case WorkKind::kDisplacement:
        return T(scale_) * torque * (b[motor_] - a[motor_]);
      case WorkKind::kStartPower:
        return T(scale_) * torque * a[motor_];
      case WorkKind::kEndPower:
        break;
    }
    return T(scale_) * torque * b[motor_];
  }

  template <typename T>
  bool operator()(
      const T* a, const T* b, const T* tau, const T* p, T* row) const {
    row[0] = p[0] - Work(a, b, tau);
    return true;
  }

  template <typename T>
  bool operator()(const T* a,
                  const T* b,
                  const T* tau,
                  const T* h,
                  const T* p,
                  T* row) const {
    row[0] = p[0] - h[0] * Work(a, b, tau);
    return true;
  }

  static ceres::CostFunction* Create(WorkKind kind,
                                     int input,
                                     double scale,
                                     bool with_time_step) {
    constexpr int n = Model::kNumCoordinates;
    constexpr int nu = Model::kNumInputs;
    if (with_time_step) {
      return new ceres::AutoDiffCostFunction<SlackWork, 1, n, n, nu, 1, 1>(
          new SlackWork(kind, input, scale));
    }
    return new ceres::AutoDiffCostFunction<SlackWork, 1, n, n, nu, 1>(
        new SlackWork(kind, input, scale));
  }

 private:
  WorkKind kind_;
  int input_;
  int motor_;
  double scale_;
};

// One work term of the slack formulation: its row (parameter blocks without
// the slack) and its weight in the objective.
struct WorkTerm {
  std::unique_ptr<ceres::CostFunction> row;
  std::vector<double*> parameters;
  double weight = 0.0;
};

// The work terms of problem's cost, and the parameter blocks of the Ceres
// cost block of every (interval, input), as BuildGaitProblem adds them
// (ceres_gait/transcription/gait_problem.cc, residual_factories.h): cost
// positive_work with the displacement quadrature: PositiveWorkCost (q_k, q_k+1,
// tau_k+1), w = 1; with the trapezoidal power: TrapezoidalPositiveWorkCost
// (q'_k, q'_k+1, tau_k+1, h) = h/2 (max(P_k, 0) + max(P_k+1, 0)), w = 1;
// cost_of_transport: PositivePowerCost (q'_k, q'_k+1, tau_k+1), w = 1 / (v
// (N - 1)) times the shares (0, 1) (displacement) or (1/2, 1/2).
template <typename Model>
void CreateWorkTermsForModel(GaitProblem* problem,
                             std::vector<WorkTerm>* terms,
                             std::vector<std::vector<double*>>* ceres_blocks) {
  const ProblemSpec& spec = problem->spec();
  if (spec.cost == "none") return;
  Trajectory* trajectory = problem->mutable_trajectory();
  const int num_knots = trajectory->num_knots();
  const bool displacement =
      ResolvedWorkQuadrature(spec) == WorkQuadrature::kDisplacement;
  const auto add = [terms](WorkKind kind,
                           int input,
                           double scale,
                           bool with_time_step,
                           const std::vector<double*>& parameters,
                           double weight) {
    WorkTerm term;
    term.row.reset(
        SlackWork<Model>::Create(kind, input, scale, with_time_step));
    term.parameters = parameters;
    term.weight = weight;
    terms->push_back(std::move(term));
  };
  for (int k = 0; k + 1 < num_knots; ++k) {
    for (int i = 0; i < Model::kNumInputs; ++i) {
      if (spec.cost == "cost_of_transport") {
        const double weight = 1.0 / (spec.speed * (num_knots - 1));
        const std::vector<double*> blocks = {
            trajectory->qd(k), trajectory->qd(k + 1), trajectory->tau(k + 1)};
        ceres_blocks->push_back(blocks);
        if (displacement) {
          add(WorkKind::kEndPower, i, 1.0, false, blocks, weight);
        } else {
          add(WorkKind::kStartPower, i, 1.0, false, blocks, 0.5 * weight);
          add(WorkKind::kEndPower, i, 1.0, false, blocks, 0.5 * weight);
        }
      } else if (displacement) {
        const std::vector<double*> blocks = {
            trajectory->q(k), trajectory->q(k + 1), trajectory->tau(k + 1)};
        ceres_blocks->push_back(blocks);
        add(WorkKind::kDisplacement, i, 1.0, false, blocks, 1.0);
      } else {
        const std::vector<double*> blocks = {trajectory->qd(k),
                                             trajectory->qd(k + 1),
                                             trajectory->tau(k + 1),
                                             trajectory->h()};
        ceres_blocks->push_back(blocks);
        add(WorkKind::kStartPower, i, 0.5, true, blocks, 1.0);
        add(WorkKind::kEndPower, i, 0.5, true, blocks, 1.0);
      }
    }
  }
}

bool CreateWorkTerms(GaitProblem* problem,
                     std::vector<WorkTerm>* terms,
                     std::vector<std::vector<double*>>* ceres_blocks,
                     std::string* error) {
  const ProblemSpec& spec = problem->spec();
  if (spec.cost != "none" && spec.cost != "positive_work" &&
      spec.cost != "cost_of_transport") {
    *error = "cost '" + spec.cost + "' has no slack formulation";
    return false;
  }
  if (spec.model == Hopper1D::Name()) {
    CreateWorkTermsForModel<Hopper1D>(problem, terms, ceres_blocks);
    return true;
  }
  if (spec.model == PlanarBiped::Name()) {
    CreateWorkTermsForModel<PlanarBiped>(problem, terms, ceres_blocks);
    return true;
  }
  *error = "model '" + spec.model + "' has no work rows in the IPOPT peer";
  return false;
}

enum class RowKind {
  kEquality,         // c = 0
  kInequality,       // g <= 0
  kScaledGap,        // phi / h0 >= 0
  kGapForceProduct,  // (phi / h0) lambda <= epsilon / h0
  kSlackExcess       // p - work >= 0
};

// One residual block of the NLP: a cost term or a block of constraint rows.
struct Term {
  const ceres::CostFunction* function = nullptr;
  const ceres::LossFunction* loss = nullptr;  // cost terms; null: identity
  std::vector<double*> parameters;
  std::vector<int> offsets;  // first variable of each block; -1: constant
  int first_row = 0;         // constraint terms: first row of g
  int first_jacobian = 0;    // constraint terms: first nonzero of jac g
  // The Hessian: the term's variables that are not held for good, and the
  // first nonzero of its dense lower triangle.
  std::vector<int> variables;
  int first_hessian = 0;
  // Scratch: one row-major num_residuals x block size Jacobian per block.
  std::vector<std::vector<double>> jacobians;
  std::vector<double*> jacobian_pointers;
  std::vector<double> values;
};

bool AllFinite(const double* values, int size) {
  for (int i = 0; i < size; ++i) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
}

class GaitNlp final : public Ipopt::TNLP {
 public:
  explicit GaitNlp(const IpoptPeerOptions& options, GaitProblem* problem)
      : options_(options), problem_(problem) {}

  // Reads the NLP off the problem. False with *error when it has a part the
  // peer cannot take (a manifold other than SubsetManifold, a loss on a
  // constraint, an unknown model).
  bool Build(std::string* error);

  // The relaxation of the next solve and whether the time step is held.
  void SetStage(double relaxation, bool hold_time_step) {
    relaxation_ = relaxation;
    hold_time_step_ = hold_time_step;
  }

  int num_variables() const { return static_cast<int>(x_.size()); }
  int num_held() const {
    return static_cast<int>(std::count(held_.begin(), held_.end(), true));
  }
  int num_constraints() const { return static_cast<int>(row_kinds_.size()); }
  int num_jacobian_nonzeros() const { return num_jacobian_nonzeros_; }
  int num_work_slacks() const { return static_cast<int>(slacks_.size()); }
  int function_evaluations() const { return function_evaluations_; }
  int jacobian_evaluations() const { return jacobian_evaluations_; }
  int hessian_evaluations() const { return hessian_evaluations_; }
  double evaluation_time() const { return evaluation_time_; }
  bool finalized() const { return finalized_; }
  void ResetFinalized() { finalized_ = false; }
  // The last evaluation that failed, if any ("" otherwise).
  const std::string& evaluation_error() const { return evaluation_error_; }

  // ---- Ipopt::TNLP --------------------------------------------------------
  bool get_nlp_info(Ipopt::Index& n,
                    Ipopt::Index& m,
                    Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n,
                       Ipopt::Number* x_l,
                       Ipopt::Number* x_u,
                       Ipopt::Index m,
                       Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n,
                          bool init_x,
                          Ipopt::Number* x,
                          bool init_z,
                          Ipopt::Number* z_L,
                          Ipopt::Number* z_U,
                          Ipopt::Index m,
                          bool init_lambda,
                          Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n,
              const Ipopt::Number* x,
              bool new_x,
              Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n,
                   const Ipopt::Number* x,
                   bool new_x,
                   Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n,
              const Ipopt::Number* x,
              bool new_x,
              Ipopt::Index m,
              Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n,
                  const Ipopt::Number* x,
                  bool new_x,
                  Ipopt::Index m,
                  Ipopt::Index nele_jac,
                  Ipopt::Index* iRow,
                  Ipopt::Index* jCol,
                  Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n,
              const Ipopt::Number* x,
              bool new_x,
              Ipopt::Number obj_factor,
              Ipopt::Index m,
              const Ipopt::Number* lambda,
              bool new_lambda,
              Ipopt::Index nele_hess,
              Ipopt::Index* iRow,
              Ipopt::Index* jCol,
              Ipopt::Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status,
                         Ipopt::Index n,
                         const Ipopt::Number* x,
                         const Ipopt::Number* z_L,
                         const Ipopt::Number* z_U,
                         Ipopt::Index m,
                         const Ipopt::Number* g,
                         const Ipopt::Number* lambda,
                         Ipopt::Number obj_value,
                         const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;

 private:
  struct VariableBlock {
    double* values;
    int size;
    int offset;
  };

  // Writes x into the parameter blocks.
  void Scatter(const double* x);
  // Evaluates `term` at the parameter blocks' current values into
  // term->values (and its Jacobians when asked). False on a failed or
  // non-finite evaluation (recorded in evaluation_error_).
  bool EvaluateTerm(Term* term, bool with_jacobians);
  // The gradient of the term's scalar w^T values (constraint rows, weights
  // `weights`) or of 1/2 rho(|r|^2) (cost terms, weights null), over
  // term.variables, into `gradient`.
  bool TermGradient(Term* term,
                    const double* weights,
                    std::vector<double>* gradient);
  double* VariablePointer(int variable) const;
  // cost_formulation "slack": checks the work terms against the replaced
  // Ceres cost blocks (`replaced`, on `replaced_parameters`) at the current
  // point and starts the slacks at max(work, 0) + slack_margin.
  bool CheckAndStartSlacks(
      const std::vector<const ceres::CostFunction*>& replaced,
      std::vector<std::vector<double*>>* replaced_parameters,
      std::string* error);

  IpoptPeerOptions options_;
  GaitProblem* problem_;
  std::unique_ptr<ceres::CostFunction> contact_rows_;
  double gap_scale_ = 1.0;

  std::vector<VariableBlock> blocks_;
  std::vector<int> block_of_variable_;
  std::vector<double> lower_, upper_;
  std::vector<bool> held_;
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
  bool hold_time_step_ = false;
  // The current primal-dual point: the initial guess, then each solve's.
  std::vector<double> x_, z_lower_, z_upper_, multipliers_;
  bool finalized_ = false;

  int function_evaluations_ = 0;
  int jacobian_evaluations_ = 0;
  int hessian_evaluations_ = 0;
  double evaluation_time_ = 0.0;
  std::string evaluation_error_;
};

bool GaitNlp::Build(std::string* error) {
  ceres::Problem* ceres_problem = problem_->mutable_problem();
  if (!CreateContactRows(problem_->spec(), &contact_rows_, error)) return false;
  gap_scale_ = problem_->spec().h;

  // Variables.
  std::vector<double*> parameter_blocks;
  ceres_problem->GetParameterBlocks(&parameter_blocks);
  std::unordered_map<const double*, int> offset_of;
  for (double* values : parameter_blocks) {
    if (ceres_problem->IsParameterBlockConstant(values)) continue;
    const int size = ceres_problem->ParameterBlockSize(values);
    const int offset = static_cast<int>(x_.size());
    std::vector<bool> held(size, false);
    if (ceres_problem->HasManifold(values)) {
      const ceres::Manifold* manifold = ceres_problem->GetManifold(values);
      if (dynamic_cast<const ceres::SubsetManifold*>(manifold) == nullptr) {
        *error =
            "a parameter block has a manifold other than "
            "ceres::SubsetManifold";
        return false;
      }
      // The held coordinates are the zero rows of d Plus(x, delta) /
      // d delta (ambient x tangent, row-major).
      const int tangent_size = manifold->TangentSize();
      std::vector<double> jacobian(size * tangent_size);
      manifold->PlusJacobian(values, jacobian.data());
      for (int i = 0; i < size; ++i) {
        held[i] = std::all_of(jacobian.begin() + i * tangent_size,
                              jacobian.begin() + (i + 1) * tangent_size,
                              [](double v) { return v == 0.0; });
      }
    }
    for (int i = 0; i < size; ++i) {
      x_.push_back(values[i]);
      block_of_variable_.push_back(static_cast<int>(blocks_.size()));
      held_.push_back(held[i]);
      if (held[i]) {
        lower_.push_back(values[i]);
        upper_.push_back(values[i]);
      } else {
        lower_.push_back(std::max(
            -kInfinity, ceres_problem->GetParameterLowerBound(values, i)));
        upper_.push_back(std::min(
            kInfinity, ceres_problem->GetParameterUpperBound(values, i)));
      }
    }
    offset_of[values] = offset;
    blocks_.push_back({values, size, offset});
  }
  if (problem_->spec().free_time_step) {
    const auto found = offset_of.find(problem_->mutable_trajectory()->h());
    if (found != offset_of.end()) time_step_variable_ = found->second;
  }

  // The slack variables, after the parameter blocks: p_j >= 0.
  const bool slack = options_.cost_formulation == "slack";
  if (!slack && options_.cost_formulation != "smoothed") {
    *error = "cost_formulation '" + options_.cost_formulation +
             "' (expected slack or smoothed)";
    return false;
  }
  // The Ceres work blocks the slack rows replace, by parameter blocks (a
  // multiset: the inputs of one interval share them).
  std::map<std::vector<double*>, int> work_blocks;
  int num_work_blocks = 0;
  if (slack) {
    std::vector<std::vector<double*>> ceres_blocks;
    if (!CreateWorkTerms(problem_, &work_terms_, &ceres_blocks, error)) {
      return false;
    }
    for (const std::vector<double*>& blocks : ceres_blocks) {
      ++work_blocks[blocks];
    }
    num_work_blocks = static_cast<int>(ceres_blocks.size());
    slacks_.assign(work_terms_.size(), 0.0);
    for (double& value : slacks_) {
      const int offset = static_cast<int>(x_.size());
      x_.push_back(value);
      block_of_variable_.push_back(static_cast<int>(blocks_.size()));
      held_.push_back(false);
      lower_.push_back(0.0);
      upper_.push_back(kInfinity);
      offset_of[&value] = offset;
      blocks_.push_back({&value, 1, offset});
    }
  }

  const auto make_term = [&offset_of](const ceres::CostFunction* function,
                                      std::vector<double*> parameters) {
    Term term;
    term.function = function;
    term.parameters = std::move(parameters);
    const std::vector<int32_t>& sizes = function->parameter_block_sizes();
    for (size_t p = 0; p < term.parameters.size(); ++p) {
      const auto found = offset_of.find(term.parameters[p]);
      const int offset = found == offset_of.end() ? -1 : found->second;
      term.offsets.push_back(offset);
      term.jacobians.emplace_back(
          offset < 0 ? 0 : function->num_residuals() * sizes[p]);
      term.jacobian_pointers.push_back(
          offset < 0 ? nullptr : term.jacobians.back().data());
    }
    term.values.resize(function->num_residuals());
    return term;
  };

  // Constraint rows, and which residual blocks are constraints.
  std::unordered_set<const ceres::CostFunction*> constraint_functions;
  int num_rows = 0;
  const auto add_rows = [&](Term term, RowKind kind_even, RowKind kind_odd) {
    term.first_row = num_rows;
    term.first_jacobian = num_jacobian_nonzeros_;
    const int rows = term.function->num_residuals();
    for (int r = 0; r < rows; ++r) {
      row_kinds_.push_back(r % 2 == 0 ? kind_even : kind_odd);
    }
    num_rows += rows;
    int row_width = 0;
    for (size_t p = 0; p < term.offsets.size(); ++p) {
      if (term.offsets[p] >= 0) {
        row_width += term.function->parameter_block_sizes()[p];
      }
    }
    num_jacobian_nonzeros_ += rows * row_width;
    constraints_.push_back(std::move(term));
  };
  for (const ConstraintSet::Block& block : problem_->constraints().blocks()) {
    constraint_functions.insert(block.cost);
    if (block.group == ConstraintGroup::kContact) {
      add_rows(make_term(contact_rows_.get(), block.parameters),
               RowKind::kScaledGap,
               RowKind::kGapForceProduct);
      // lambda_y >= 0 on the normal force of every contact.
      const auto found = offset_of.find(block.parameters[1]);
      if (found == offset_of.end()) {
        *error = "a contact block's lambda is not a variable";
        return false;
      }
      for (int c = 0; c < problem_->num_contacts(); ++c) {
        const int variable = found->second + problem_->normal_force_index(c);
        if (!held_[variable]) {
          lower_[variable] = std::max(lower_[variable], 0.0);
        }
      }
      continue;
    }
    const RowKind kind = block.cost->kind() == ConstraintKind::kEquality
                             ? RowKind::kEquality
                             : RowKind::kInequality;
    add_rows(
        make_term(&block.cost->constraint(), block.parameters), kind, kind);
  }
  // The work rows p_j - work_j >= 0 and the objective sum w_j p_j.
  for (size_t j = 0; j < work_terms_.size(); ++j) {
    std::vector<double*> parameters = work_terms_[j].parameters;
    parameters.push_back(&slacks_[j]);
    add_rows(make_term(work_terms_[j].row.get(), std::move(parameters)),
             RowKind::kSlackExcess,
             RowKind::kSlackExcess);
    linear_costs_.emplace_back(offset_of.at(&slacks_[j]),
                               work_terms_[j].weight);
  }

  // Cost terms: the residual blocks that are not constraints.
  std::vector<ceres::ResidualBlockId> residual_blocks;
  ceres_problem->GetResidualBlocks(&residual_blocks);
  std::vector<const ceres::CostFunction*> replaced;  // matched work blocks
  std::vector<std::vector<double*>> replaced_parameters;
  for (ceres::ResidualBlockId id : residual_blocks) {
    const ceres::CostFunction* function =
        ceres_problem->GetCostFunctionForResidualBlock(id);
    const ceres::LossFunction* loss =
        ceres_problem->GetLossFunctionForResidualBlock(id);
    if (constraint_functions.count(function) > 0) {
      if (loss != nullptr) {
        *error =
            "a constraint block has a loss function; the IPOPT peer "
            "treats constraints as hard and cannot take it";
        return false;
      }
      continue;
    }
    std::vector<double*> parameters;
    ceres_problem->GetParameterBlocksForResidualBlock(id, &parameters);
    const auto work_block = work_blocks.find(parameters);
    if (work_block != work_blocks.end() && work_block->second > 0) {
      if (loss != nullptr) {
        *error =
            "the cost group has a loss function; cost_formulation slack "
            "cannot take it (use smoothed)";
        return false;
      }
      --work_block->second;
      replaced.push_back(function);
      replaced_parameters.push_back(std::move(parameters));
      continue;
    }
    Term term = make_term(function, std::move(parameters));
    term.loss = loss;
    costs_.push_back(std::move(term));
  }

  if (static_cast<int>(replaced.size()) != num_work_blocks) {
    *error = "found " + std::to_string(replaced.size()) + " of the " +
             std::to_string(num_work_blocks) +
             " positive-work cost blocks in the ceres::Problem";
    return false;
  }
  if (slack && !CheckAndStartSlacks(replaced, &replaced_parameters, error)) {
    return false;
  }

  // The Hessian's structure: the dense lower triangle of every term over its
  // variables that are not held for good.
  for (std::vector<Term>* terms : {&constraints_, &costs_}) {
    for (Term& term : *terms) {
      const std::vector<int32_t>& sizes =
          term.function->parameter_block_sizes();
      for (size_t p = 0; p < term.offsets.size(); ++p) {
        if (term.offsets[p] < 0) continue;
        for (int j = 0; j < sizes[p]; ++j) {
          const int variable = term.offsets[p] + j;
          if (!held_[variable]) term.variables.push_back(variable);
        }
      }
      term.first_hessian = num_hessian_nonzeros_;
      const int size = static_cast<int>(term.variables.size());
      num_hessian_nonzeros_ += size * (size + 1) / 2;
    }
  }
  z_lower_.assign(x_.size(), 0.0);
  z_upper_.assign(x_.size(), 0.0);
  multipliers_.assign(row_kinds_.size(), 0.0);
  return true;
}

// At the current point: work_j from the rows with p_j = 0; the check
// sum_b 1/2 |r_b|^2 of the replaced Ceres blocks (delta = 1e-9, each block's
// bias <= delta log 2 + eta / 2 per softplus) = sum_j w_j max(work_j, 0);
// then p_j = max(work_j, 0) + slack_margin.
bool GaitNlp::CheckAndStartSlacks(
    const std::vector<const ceres::CostFunction*>& replaced,
    std::vector<std::vector<double*>>* replaced_parameters,
    std::string* error) {
  std::fill(slacks_.begin(), slacks_.end(), 0.0);
  double slack_cost = 0.0;
  std::vector<double> works(slacks_.size());
  for (size_t j = 0; j < work_terms_.size(); ++j) {
    std::vector<double*> parameters = work_terms_[j].parameters;
    parameters.push_back(&slacks_[j]);
    double row = 0.0;
    if (!work_terms_[j].row->Evaluate(parameters.data(), &row, nullptr) ||
        !std::isfinite(row)) {
      *error = "a work row is not finite at the initial guess";
      return false;
    }
    works[j] = -row;
    slack_cost += work_terms_[j].weight * std::max(works[j], 0.0);
  }
  const double saved_smoothing = problem_->smoothing();
  problem_->SetSmoothing(1e-9);
  double ceres_cost = 0.0;
  bool ok = true;
  for (size_t b = 0; b < replaced.size(); ++b) {
    double r = 0.0;
    ok = ok &&
         replaced[b]->Evaluate((*replaced_parameters)[b].data(), &r, nullptr) &&
         std::isfinite(r);
    ceres_cost += 0.5 * r * r;
  }
  problem_->SetSmoothing(saved_smoothing);
  const double tolerance =
      1e-6 * (1.0 + std::abs(slack_cost)) + 2e-9 * work_terms_.size();
  if (!ok || !(std::abs(ceres_cost - slack_cost) <= tolerance)) {
    char line[200];
    std::snprintf(line,
                  sizeof(line),
                  "the slack work terms (%.9g) do not match the Ceres cost "
                  "blocks (%.9g) at the initial guess",
                  slack_cost,
                  ceres_cost);
    *error = line;
    return false;
  }
  for (size_t j = 0; j < slacks_.size(); ++j) {
    slacks_[j] = std::max(works[j], 0.0) + options_.slack_margin;
    x_[linear_costs_[j].first] = slacks_[j];
  }
  return true;
}

double* GaitNlp::VariablePointer(int variable) const {
  const VariableBlock& block = blocks_[block_of_variable_[variable]];
  return block.values + (variable - block.offset);
}

void GaitNlp::Scatter(const double* x) {
  for (const VariableBlock& block : blocks_) {
    std::copy(x + block.offset, x + block.offset + block.size, block.values);
  }
}

bool GaitNlp::EvaluateTerm(Term* term, bool with_jacobians) {
  const bool ok = term->function->Evaluate(
      term->parameters.data(),
      term->values.data(),
      with_jacobians ? term->jacobian_pointers.data() : nullptr);
  bool finite = ok && AllFinite(term->values.data(),
                                static_cast<int>(term->values.size()));
  if (finite && with_jacobians) {
    for (const std::vector<double>& jacobian : term->jacobians) {
      finite = finite &&
               AllFinite(jacobian.data(), static_cast<int>(jacobian.size()));
    }
  }
  if (!finite) {
    evaluation_error_ = ok ? "non-finite residual or Jacobian value"
                           : "a cost function's Evaluate returned false";
  }
  return finite;
}

bool GaitNlp::TermGradient(Term* term,
                           const double* weights,
                           std::vector<double>* gradient) {
  if (!EvaluateTerm(term, /*with_jacobians=*/true)) return false;
  const int rows = static_cast<int>(term->values.size());
  // Row weights: the constraint multipliers, or rho'(|r|^2) r for a cost.
  std::vector<double> row_weights(rows);
  if (weights != nullptr) {
    std::copy(weights, weights + rows, row_weights.begin());
  } else {
    double scale = 1.0;
    if (term->loss != nullptr) {
      double squared_norm = 0.0;
      for (double r : term->values) squared_norm += r * r;
      double rho[3];
      term->loss->Evaluate(squared_norm, rho);
      scale = rho[1];
    }
    for (int r = 0; r < rows; ++r) row_weights[r] = scale * term->values[r];
  }
  gradient->assign(term->variables.size(), 0.0);
  const std::vector<int32_t>& sizes = term->function->parameter_block_sizes();
  int local = 0;
  for (size_t p = 0; p < term->offsets.size(); ++p) {
    if (term->offsets[p] < 0) continue;
    const std::vector<double>& jacobian = term->jacobians[p];
    for (int j = 0; j < sizes[p]; ++j) {
      if (held_[term->offsets[p] + j]) continue;
      double sum = 0.0;
      for (int r = 0; r < rows; ++r) {
        sum += jacobian[r * sizes[p] + j] * row_weights[r];
      }
      (*gradient)[local++] = sum;
    }
  }
  return true;
}

bool GaitNlp::get_nlp_info(Ipopt::Index& n,
                           Ipopt::Index& m,
                           Ipopt::Index& nnz_jac_g,
                           Ipopt::Index& nnz_h_lag,
                           IndexStyleEnum& index_style) {
  n = num_variables();
  m = num_constraints();
  nnz_jac_g = num_jacobian_nonzeros_;
  nnz_h_lag = options_.exact_hessian ? num_hessian_nonzeros_ : 0;
  index_style = C_STYLE;
  return true;
}

bool GaitNlp::get_bounds_info(Ipopt::Index n,
                              Ipopt::Number* x_l,
                              Ipopt::Number* x_u,
                              Ipopt::Index m,
                              Ipopt::Number* g_l,
                              Ipopt::Number* g_u) {
  std::copy(lower_.begin(), lower_.end(), x_l);
  std::copy(upper_.begin(), upper_.end(), x_u);
  if (hold_time_step_ && time_step_variable_ >= 0) {
    x_l[time_step_variable_] = x_u[time_step_variable_] =
        x_[time_step_variable_];
  }
  for (int row = 0; row < m; ++row) {
    switch (row_kinds_[row]) {
      case RowKind::kEquality:
        g_l[row] = g_u[row] = 0.0;
        break;
      case RowKind::kInequality:
        g_l[row] = -kInfinity;
        g_u[row] = 0.0;
        break;
      case RowKind::kScaledGap:
        g_l[row] = 0.0;
        g_u[row] = kInfinity;
        break;
      case RowKind::kGapForceProduct:
        g_l[row] = -kInfinity;
        g_u[row] = relaxation_ / gap_scale_;
        break;
      case RowKind::kSlackExcess:
        g_l[row] = 0.0;
        g_u[row] = kInfinity;
        break;
    }
  }
  (void)n;
  return true;
}

bool GaitNlp::get_starting_point(Ipopt::Index n,
                                 bool init_x,
                                 Ipopt::Number* x,
                                 bool init_z,
                                 Ipopt::Number* z_L,
                                 Ipopt::Number* z_U,
                                 Ipopt::Index m,
                                 bool init_lambda,
                                 Ipopt::Number* lambda) {
  if (init_x) std::copy(x_.begin(), x_.end(), x);
  if (init_z) {
    std::copy(z_lower_.begin(), z_lower_.end(), z_L);
    std::copy(z_upper_.begin(), z_upper_.end(), z_U);
  }
  if (init_lambda) std::copy(multipliers_.begin(), multipliers_.end(), lambda);
  (void)n;
  (void)m;
  return true;
}

bool GaitNlp::eval_f(Ipopt::Index /*n*/,
                     const Ipopt::Number* x,
                     bool /*new_x*/,
                     Ipopt::Number& obj_value) {
  const auto start = std::chrono::steady_clock::now();
  Scatter(x);
  double f = 0.0;
  bool ok = true;
  for (Term& term : costs_) {
    if (!EvaluateTerm(&term, /*with_jacobians=*/false)) {
      ok = false;
      break;
    }
    double squared_norm = 0.0;
    for (double r : term.values) squared_norm += r * r;
    if (term.loss != nullptr) {
      double rho[3];
      term.loss->Evaluate(squared_norm, rho);
      f += 0.5 * rho[0];
    } else {
      f += 0.5 * squared_norm;
    }
  }
  for (const auto& [variable, weight] : linear_costs_) {
    f += weight * x[variable];
  }
  obj_value = f;
  evaluation_time_ += Seconds(start);
  return ok && std::isfinite(f);
}

bool GaitNlp::eval_grad_f(Ipopt::Index n,
                          const Ipopt::Number* x,
                          bool /*new_x*/,
                          Ipopt::Number* grad_f) {
  const auto start = std::chrono::steady_clock::now();
  Scatter(x);
  std::fill(grad_f, grad_f + n, 0.0);
  std::vector<double> gradient;
  bool ok = true;
  for (Term& term : costs_) {
    if (!TermGradient(&term, nullptr, &gradient)) {
      ok = false;
      break;
    }
    for (size_t j = 0; j < term.variables.size(); ++j) {
      grad_f[term.variables[j]] += gradient[j];
    }
  }
  for (const auto& [variable, weight] : linear_costs_) {
    grad_f[variable] += weight;
  }
  evaluation_time_ += Seconds(start);
  return ok;
}

bool GaitNlp::eval_g(Ipopt::Index /*n*/,
                     const Ipopt::Number* x,
                     bool /*new_x*/,
                     Ipopt::Index /*m*/,
                     Ipopt::Number* g) {
  const auto start = std::chrono::steady_clock::now();
  ++function_evaluations_;
  Scatter(x);
  bool ok = true;
  for (Term& term : constraints_) {
    if (!EvaluateTerm(&term, /*with_jacobians=*/false)) {
      ok = false;
      break;
    }
    std::copy(term.values.begin(), term.values.end(), g + term.first_row);
  }
  evaluation_time_ += Seconds(start);
  return ok;
}

bool GaitNlp::eval_jac_g(Ipopt::Index /*n*/,
                         const Ipopt::Number* x,
                         bool /*new_x*/,
                         Ipopt::Index /*m*/,
                         Ipopt::Index /*nele_jac*/,
                         Ipopt::Index* iRow,
                         Ipopt::Index* jCol,
                         Ipopt::Number* values) {
  // Nonzeros term after term, row after row, then block after block (the
  // same order for the structure and the values).
  if (values == nullptr) {
    for (const Term& term : constraints_) {
      int nonzero = term.first_jacobian;
      const std::vector<int32_t>& sizes =
          term.function->parameter_block_sizes();
      for (int r = 0; r < term.function->num_residuals(); ++r) {
        for (size_t p = 0; p < term.offsets.size(); ++p) {
          if (term.offsets[p] < 0) continue;
          for (int j = 0; j < sizes[p]; ++j) {
            iRow[nonzero] = term.first_row + r;
            jCol[nonzero] = term.offsets[p] + j;
            ++nonzero;
          }
        }
      }
    }
    return true;
  }
  const auto start = std::chrono::steady_clock::now();
  ++jacobian_evaluations_;
  Scatter(x);
  bool ok = true;
  for (Term& term : constraints_) {
    if (!EvaluateTerm(&term, /*with_jacobians=*/true)) {
      ok = false;
      break;
    }
    int nonzero = term.first_jacobian;
    const std::vector<int32_t>& sizes = term.function->parameter_block_sizes();
    for (int r = 0; r < term.function->num_residuals(); ++r) {
      for (size_t p = 0; p < term.offsets.size(); ++p) {
        if (term.offsets[p] < 0) continue;
        const double* row = term.jacobians[p].data() + r * sizes[p];
        std::copy(row, row + sizes[p], values + nonzero);
        nonzero += sizes[p];
      }
    }
  }
  evaluation_time_ += Seconds(start);
  return ok;
}

// H = obj_factor sum_cost H_b + sum_constraint sum_r lambda_r H_{b,r}, per
// term by central differences of its exact gradient G_b:
//   H_b e_j ~ (G_b(x + delta_j e_j) - G_b(x - delta_j e_j)) / (2 delta_j),
//   delta_j = hessian_step max(1, |x_j|),
// symmetrised, the lower triangle over the term's variables.
bool GaitNlp::eval_h(Ipopt::Index /*n*/,
                     const Ipopt::Number* x,
                     bool /*new_x*/,
                     Ipopt::Number obj_factor,
                     Ipopt::Index /*m*/,
                     const Ipopt::Number* lambda,
                     bool /*new_lambda*/,
                     Ipopt::Index /*nele_hess*/,
                     Ipopt::Index* iRow,
                     Ipopt::Index* jCol,
                     Ipopt::Number* values) {
  if (!options_.exact_hessian) return false;
  if (values == nullptr) {
    for (std::vector<Term>* terms : {&constraints_, &costs_}) {
      for (const Term& term : *terms) {
        int nonzero = term.first_hessian;
        for (size_t a = 0; a < term.variables.size(); ++a) {
          for (size_t b = 0; b <= a; ++b) {
            iRow[nonzero] = std::max(term.variables[a], term.variables[b]);
            jCol[nonzero] = std::min(term.variables[a], term.variables[b]);
            ++nonzero;
          }
        }
      }
    }
    return true;
  }
  const auto start = std::chrono::steady_clock::now();
  ++hessian_evaluations_;
  Scatter(x);
  std::fill(values, values + num_hessian_nonzeros_, 0.0);
  std::vector<double> plus, minus, weights, hessian;
  bool ok = true;
  for (std::vector<Term>* terms : {&constraints_, &costs_}) {
    const bool is_cost = terms == &costs_;
    for (Term& term : *terms) {
      if (!ok) break;
      // The term's weight: obj_factor for a cost, its rows' multipliers for
      // a constraint; an all-zero weight contributes nothing.
      const int rows = term.function->num_residuals();
      const double* row_weights = nullptr;
      if (!is_cost) {
        row_weights = lambda + term.first_row;
        if (std::all_of(row_weights, row_weights + rows, [](double w) {
              return w == 0.0;
            })) {
          continue;
        }
      } else if (obj_factor == 0.0) {
        continue;
      }
      const int size = static_cast<int>(term.variables.size());
      hessian.assign(size * size, 0.0);
      for (int j = 0; j < size && ok; ++j) {
        double* entry = VariablePointer(term.variables[j]);
        const double saved = *entry;
        const double step =
            options_.hessian_step * std::max(1.0, std::abs(saved));
        *entry = saved + step;
        ok = TermGradient(&term, row_weights, &plus);
        *entry = saved - step;
        ok = ok && TermGradient(&term, row_weights, &minus);
        *entry = saved;
        if (!ok) break;
        const double scale = (is_cost ? obj_factor : 1.0) / (2.0 * step);
        for (int i = 0; i < size; ++i) {
          hessian[i * size + j] = scale * (plus[i] - minus[i]);
        }
      }
      if (!ok) break;
      int nonzero = term.first_hessian;
      for (int a = 0; a < size; ++a) {
        for (int b = 0; b <= a; ++b) {
          values[nonzero++] =
              0.5 * (hessian[a * size + b] + hessian[b * size + a]);
        }
      }
    }
  }
  evaluation_time_ += Seconds(start);
  return ok;
}

void GaitNlp::finalize_solution(Ipopt::SolverReturn /*status*/,
                                Ipopt::Index n,
                                const Ipopt::Number* x,
                                const Ipopt::Number* z_L,
                                const Ipopt::Number* z_U,
                                Ipopt::Index m,
                                const Ipopt::Number* /*g*/,
                                const Ipopt::Number* lambda,
                                Ipopt::Number /*obj_value*/,
                                const Ipopt::IpoptData* /*ip_data*/,
                                Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) {
  finalized_ = true;
  std::copy(x, x + n, x_.begin());
  if (z_L != nullptr) std::copy(z_L, z_L + n, z_lower_.begin());
  if (z_U != nullptr) std::copy(z_U, z_U + n, z_upper_.begin());
  if (lambda != nullptr) std::copy(lambda, lambda + m, multipliers_.begin());
  Scatter(x_.data());
}

const char* StatusName(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "Unknown_Status";
}

bool Converged(Ipopt::ApplicationReturnStatus status) {
  return status == Ipopt::Solve_Succeeded ||
         status == Ipopt::Solved_To_Acceptable_Level;
}

// The Ceres-side measures at the problem's current point: the worst violation
// and, when it exceeds `tolerance`, "<what> <value> at knot <k> > <tol>".
double MeasureViolation(const GaitProblem& problem,
                        double tolerance,
                        std::string* failed_constraint) {
  const auto violations = problem.constraints().Violations();
  struct Entry {
    const char* what;
    GroupViolation violation;
  };
  const Entry entries[] = {
      {"dynamics defect",
       violations[static_cast<int>(ConstraintGroup::kDynamics)]},
      {"boundary defect",
       violations[static_cast<int>(ConstraintGroup::kBoundary)]},
      {"limit violation",
       violations[static_cast<int>(ConstraintGroup::kLimits)]},
      {"friction violation",
       violations[static_cast<int>(ConstraintGroup::kFriction)]},
      {"complementarity violation", problem.ComplementarityViolation()}};
  const Entry* worst = nullptr;
  for (const Entry& entry : entries) {
    if (worst == nullptr ||
        entry.violation.max_violation > worst->violation.max_violation) {
      worst = &entry;
    }
  }
  failed_constraint->clear();
  if (worst->violation.max_violation > tolerance ||
      std::isnan(worst->violation.max_violation)) {
    char line[160];
    std::snprintf(line,
                  sizeof(line),
                  "%s %.2e at knot %d > %.0e",
                  worst->what,
                  worst->violation.max_violation,
                  worst->violation.knot,
                  tolerance);
    *failed_constraint = line;
  }
  return worst->violation.max_violation;
}

void SetOptions(const IpoptPeerOptions& options, Ipopt::OptionsList* list) {
  list->SetIntegerValue("print_level", options.print_level);
  list->SetStringValue("sb", "yes");  // no banner
  list->SetStringValue("linear_solver", "mumps");
  list->SetNumericValue("tol", options.tolerance);
  list->SetNumericValue("constr_viol_tol",
                        options.constraint_violation_tolerance);
  list->SetIntegerValue("max_iter", options.max_iterations_per_stage);
  list->SetStringValue("mu_strategy", options.mu_strategy);
  if (options.exact_hessian) {
    list->SetStringValue("hessian_approximation", "exact");
  } else {
    list->SetStringValue("hessian_approximation", "limited-memory");
    list->SetIntegerValue("limited_memory_max_history",
                          options.limited_memory_max_history);
  }
}

// options.ipopt_options, each as its registered type. False with *error on
// an unknown name or a value IPOPT refuses.
bool SetExtraOptions(const IpoptPeerOptions& options,
                     Ipopt::IpoptApplication* app,
                     std::string* error) {
  for (const auto& [name, value] : options.ipopt_options) {
    const Ipopt::SmartPtr<const Ipopt::RegisteredOption> option =
        app->RegOptions()->GetOption(name);
    if (!Ipopt::IsValid(option)) {
      *error = "unknown IPOPT option '" + name + "'";
      return false;
    }
    bool ok = false;
    char* end = nullptr;
    switch (option->Type()) {
      case Ipopt::OT_Number: {
        const double number = std::strtod(value.c_str(), &end);
        ok = !value.empty() && *end == '\0' &&
             app->Options()->SetNumericValue(name, number);
        break;
      }
      case Ipopt::OT_Integer: {
        const long integer = std::strtol(value.c_str(), &end, 10);
        ok = !value.empty() && *end == '\0' &&
             app->Options()->SetIntegerValue(name, static_cast<int>(integer));
        break;
      }
      default:
        ok = app->Options()->SetStringValue(name, value);
        break;
    }
    if (!ok) {
      *error = "IPOPT option " + name + " = '" + value + "' is not valid";
      return false;
    }
  }
  return true;
}

void SetWarmStartOptions(const IpoptPeerOptions& options,
                         Ipopt::OptionsList* list) {
  list->SetStringValue("warm_start_init_point", "yes");
  list->SetNumericValue("warm_start_bound_push", options.warm_start_bound_push);
  list->SetNumericValue("warm_start_bound_frac", options.warm_start_bound_push);
  list->SetNumericValue("warm_start_slack_bound_push",
                        options.warm_start_bound_push);
  list->SetNumericValue("warm_start_slack_bound_frac",
                        options.warm_start_bound_push);
  list->SetNumericValue("warm_start_mult_bound_push",
                        options.warm_start_mult_bound_push);
  list->SetNumericValue("mu_init", options.warm_start_mu_init);
}

// The (epsilon, smoothing delta) of every stage. epsilon: initial_relaxation,
// times relaxation_reduction per stage, down to final_relaxation (a value
// within a relative 1e-9 of it counts as it: 1e-2 * 0.1^9 is
// 1.0000000000000003e-11 in floating point). delta: max(epsilon,
// smoothing_floor) as in SolveHomotopy; with smoothing_hold > 0, max(hold,
// floor) until epsilon is final, then times relaxation_reduction per extra
// stage at the final epsilon down to max(final_relaxation, floor).
std::vector<std::pair<double, double>> StageSchedule(
    const HomotopyOptions& homotopy, double smoothing_hold) {
  std::vector<std::pair<double, double>> schedule;
  const double final_smoothing =
      std::max(homotopy.final_relaxation, homotopy.smoothing_floor);
  double relaxation = homotopy.initial_relaxation;
  while (true) {
    const double smoothing =
        smoothing_hold > 0.0
            ? std::max({smoothing_hold, homotopy.smoothing_floor})
            : std::max(relaxation, homotopy.smoothing_floor);
    schedule.emplace_back(relaxation, smoothing);
    if (relaxation <= homotopy.final_relaxation) break;
    relaxation = std::max(relaxation * homotopy.relaxation_reduction,
                          homotopy.final_relaxation);
    if (relaxation <= homotopy.final_relaxation * (1.0 + 1e-9)) {
      relaxation = homotopy.final_relaxation;
    }
  }
  double smoothing = schedule.back().second;
  while (smoothing > final_smoothing * (1.0 + 1e-9)) {
    smoothing =
        std::max(smoothing * homotopy.relaxation_reduction, final_smoothing);
    schedule.emplace_back(homotopy.final_relaxation, smoothing);
  }
  return schedule;
}

void Solve(const IpoptPeerOptions& options,
           GaitProblem* problem,
           IpoptPeerSummary* summary) {
  const HomotopyOptions& homotopy = problem->spec().homotopy;
  if (!(homotopy.initial_relaxation > 0.0) ||
      !(homotopy.final_relaxation > 0.0) ||
      !(homotopy.relaxation_reduction > 0.0 &&
        homotopy.relaxation_reduction < 1.0)) {
    summary->message = "the spec's relaxation schedule is not valid";
    return;
  }
  Ipopt::SmartPtr<GaitNlp> nlp = new GaitNlp(options, problem);
  std::string error;
  if (!nlp->Build(&error)) {
    summary->message = "cannot build the NLP: " + error;
    return;
  }
  summary->num_variables = nlp->num_variables();
  summary->num_fixed_variables = nlp->num_held();
  summary->num_constraints = nlp->num_constraints();
  summary->num_jacobian_nonzeros = nlp->num_jacobian_nonzeros();
  summary->num_work_slacks = nlp->num_work_slacks();
  const bool slack = options.cost_formulation == "slack";

  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  SetOptions(options, Ipopt::GetRawPtr(app->Options()));
  if (!SetExtraOptions(options, Ipopt::GetRawPtr(app), &error)) {
    summary->message = error;
    return;
  }
  // An empty file name: no ipopt.opt is read.
  Ipopt::ApplicationReturnStatus status = app->Initialize(std::string());
  if (status != Ipopt::Solve_Succeeded) {
    summary->message =
        std::string("IPOPT Initialize failed: ") + StatusName(status);
    return;
  }

  const std::vector<std::pair<double, double>> schedule =
      StageSchedule(homotopy, slack ? 0.0 : options.smoothing_hold);
  for (size_t index = 0; index < schedule.size(); ++index) {
    const auto stage_start = std::chrono::steady_clock::now();
    const double relaxation = schedule[index].first;
    problem->SetRelaxation(relaxation);
    problem->SetSmoothing(schedule[index].second);
    nlp->SetStage(relaxation,
                  index == 0 && options.hold_time_step_in_first_stage);
    if (index == 1) {
      SetWarmStartOptions(options, Ipopt::GetRawPtr(app->Options()));
      SetExtraOptions(options, Ipopt::GetRawPtr(app), &error);  // they win
    }
    nlp->ResetFinalized();
    status = app->OptimizeTNLP(Ipopt::GetRawPtr(nlp));

    IpoptPeerStage stage;
    stage.relaxation = relaxation;
    stage.smoothing = slack ? 0.0 : schedule[index].second;
    stage.status = StatusName(status);
    if (Ipopt::IsValid(app->Statistics())) {
      stage.iterations = app->Statistics()->IterationCount();
    }
    summary->iterations += stage.iterations;
    stage.objective = problem->Objective();
    std::string failed;
    stage.max_violation =
        MeasureViolation(*problem, homotopy.feasibility_tolerance, &failed);
    stage.time_s = Seconds(stage_start);
    summary->stage_reports.push_back(stage);
    summary->stages = static_cast<int>(index) + 1;
    char line[128];
    if (slack) {
      std::snprintf(line,
                    sizeof(line),
                    "IPOPT %s at epsilon %.1e (slack work cost)",
                    stage.status.c_str(),
                    relaxation);
    } else {
      std::snprintf(line,
                    sizeof(line),
                    "IPOPT %s at epsilon %.1e, smoothing %.1e",
                    stage.status.c_str(),
                    relaxation,
                    stage.smoothing);
    }
    summary->message = line;
    if (!nlp->finalized()) {
      summary->message += " (no solution returned; stopped)";
      if (!nlp->evaluation_error().empty()) {
        summary->message +=
            "; last evaluation error: " + nlp->evaluation_error();
      }
      break;
    }
    if (!problem->trajectory().AllFinite()) {
      summary->message += " (non-finite point; stopped)";
      break;
    }
  }
  summary->function_evaluations = nlp->function_evaluations();
  summary->jacobian_evaluations = nlp->jacobian_evaluations();
  summary->hessian_evaluations = nlp->hessian_evaluations();
  summary->evaluation_time_s = nlp->evaluation_time();

  summary->objective = problem->Objective();
  summary->max_violation = MeasureViolation(
      *problem, homotopy.feasibility_tolerance, &summary->failed_constraint);
  const bool final_stage = summary->stages == static_cast<int>(schedule.size());
  summary->usable = final_stage && nlp->finalized() && Converged(status) &&
                    summary->failed_constraint.empty() &&
                    problem->trajectory().AllFinite();
  if (!summary->failed_constraint.empty()) {
    summary->message += "; not usable: " + summary->failed_constraint;
  }
}

}  // namespace

std::string IpoptPeerSummary::FullReport() const {
  std::ostringstream report;
  char line[256];
  for (size_t s = 0; s < stage_reports.size(); ++s) {
    const IpoptPeerStage& stage = stage_reports[s];
    std::snprintf(line,
                  sizeof(line),
                  "stage %2zu  eps %8.1e  delta %8.1e  iters %5d %-28s "
                  "objective %11.4e  violation %8.1e  %7.3f s\n",
                  s,
                  stage.relaxation,
                  stage.smoothing,
                  stage.iterations,
                  stage.status.c_str(),
                  stage.objective,
                  stage.max_violation,
                  stage.time_s);
    report << line;
  }
  std::snprintf(line,
                sizeof(line),
                "IPOPT peer: %d stages, %d iterations, %d g / %d jac / %d "
                "hess evaluations, %.3f s (%.3f s in callbacks), %s\n",
                stages,
                iterations,
                function_evaluations,
                jacobian_evaluations,
                hessian_evaluations,
                time_s,
                evaluation_time_s,
                usable ? "usable" : "NOT usable");
  report << line << message << "\n";
  return report.str();
}

void SolveWithIpopt(const IpoptPeerOptions& options,
                    GaitProblem* problem,
                    IpoptPeerSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  *summary = IpoptPeerSummary();
  try {
    Solve(options, problem, summary);
  } catch (const Ipopt::IpoptException& exception) {
    summary->usable = false;
    summary->message = "IPOPT exception: " + exception.Message();
  } catch (const std::exception& exception) {
    summary->usable = false;
    summary->message = std::string("exception: ") + exception.what();
  } catch (...) {
    summary->usable = false;
    summary->message = "unknown exception";
  }
  summary->time_s = Seconds(start);
}

}  // namespace ceres_gait
