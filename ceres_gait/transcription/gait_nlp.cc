// GaitNlp (ceres_gait/transcription/gait_nlp.h): the NLP of a built
// GaitProblem, the Scholtes contact rows and the slack work rows per model.
//
// The NLP is read off the ceres::Problem and the ConstraintSet:
//   variables    the ambient entries of every non-constant parameter block,
//                in the order the residual blocks use them; x_L = x_U = value
//                for the entries a SubsetManifold holds (PlusJacobian row = 0)
//                and for a held time step; otherwise the block's Ceres bounds,
//                +-kNlpInfinity where none is set.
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
// per (block, parameter block) pair, its structure built once. The Hessian
// is in gait_nlp_hessian.cc.
#include "ceres_gait/transcription/gait_nlp.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <unordered_set>

#include "ceres/autodiff_cost_function.h"
#include "ceres/manifold.h"
#include "ceres/problem.h"
#include "ceres_gait/models/model_dispatch.h"
#include "ceres_gait/models/model_parameters.h"
#include "ceres_gait/numerics/eigen_types.h"
#include "ceres_gait/numerics/seconds_since.h"
#include "ceres_gait/solvers/constraint_set.h"
#include "ceres_gait/transcription/gait_nlp_term.h"
#include "ceres_gait/transcription/problem_spec.h"
#include "ceres_gait/transcription/trajectory.h"

namespace ceres_gait {

namespace {

constexpr double kInfinity = kNlpInfinity;
bool AllFinite(const double* values, int size) {
  for (int i = 0; i < size; ++i) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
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
  return DispatchOnModel(
      spec.model,
      [&](auto tag) {
        using Model = typename decltype(tag)::type;
        return CreateContactRowsForModel<Model>(spec, rows, error);
      },
      error);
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
                             std::vector<GaitNlpWorkTerm>* terms,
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
    GaitNlpWorkTerm term;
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
                     std::vector<GaitNlpWorkTerm>* terms,
                     std::vector<std::vector<double*>>* ceres_blocks,
                     std::string* error) {
  const ProblemSpec& spec = problem->spec();
  if (spec.cost != "none" && spec.cost != "positive_work" &&
      spec.cost != "cost_of_transport") {
    *error = "cost '" + spec.cost + "' has no slack formulation";
    return false;
  }
  return DispatchOnModel(
      spec.model,
      [&](auto tag) {
        using Model = typename decltype(tag)::type;
        CreateWorkTermsForModel<Model>(problem, terms, ceres_blocks);
        return true;
      },
      error);
}

}  // namespace

GaitNlp::GaitNlp(const GaitNlpOptions& options, GaitProblem* problem)
    : options_(options),
      problem_(problem),
      ceres_problem_(problem->mutable_problem()),
      constraint_set_(&problem->constraints()),
      hessian_threads_(std::max(1,
                                options.num_threads > 0
                                    ? options.num_threads
                                    : problem->spec().homotopy.num_threads)) {}

GaitNlp::GaitNlp(const GaitNlpOptions& options,
                 ceres::Problem* problem,
                 const ConstraintSet* constraints)
    : options_(options),
      ceres_problem_(problem),
      constraint_set_(constraints),
      hessian_threads_(std::max(1, options.num_threads)) {}

GaitNlp::~GaitNlp() = default;

int GaitNlp::num_held() const {
  return static_cast<int>(std::count(held_.begin(), held_.end(), true));
}

bool GaitNlp::Build(std::string* error) {
  if (options_.cost_formulation != "slack" &&
      options_.cost_formulation != "smoothed") {
    *error = "cost_formulation '" + options_.cost_formulation +
             "' (expected slack or smoothed)";
    return false;
  }
  if (problem_ == nullptr && options_.cost_formulation == "slack") {
    *error =
        "cost_formulation slack needs a GaitProblem (its work terms); a "
        "transcription without one takes smoothed";
    return false;
  }
  if (problem_ != nullptr) {
    if (!CreateContactRows(problem_->spec(), &contact_rows_, error)) {
      return false;
    }
    gap_scale_ = problem_->spec().h;
  }
  if (!AddVariables(error)) return false;
  std::vector<std::vector<double*>> ceres_blocks;
  if (options_.cost_formulation == "slack" &&
      !AddSlackVariables(&ceres_blocks, error)) {
    return false;
  }
  if (!AddConstraintRows(error)) return false;
  if (!AddCostTerms(ceres_blocks, error)) return false;
  BuildHessianStructure();
  FindPerturbedVariables();
  return true;
}

namespace {

// The parameter blocks in the order the residual blocks first use them (the
// order they were added), then any others. Not GetParameterBlocks' order,
// which follows the blocks' addresses: a second solve in the same process
// would number the variables differently and round differently.
std::vector<double*> ParameterBlocksInResidualOrder(
    const ceres::Problem& problem) {
  std::vector<ceres::ResidualBlockId> residual_blocks;
  problem.GetResidualBlocks(&residual_blocks);
  std::vector<double*> ordered;
  std::unordered_set<const double*> seen;
  for (ceres::ResidualBlockId id : residual_blocks) {
    std::vector<double*> blocks;
    problem.GetParameterBlocksForResidualBlock(id, &blocks);
    for (double* block : blocks) {
      if (seen.insert(block).second) ordered.push_back(block);
    }
  }
  std::vector<double*> all;
  problem.GetParameterBlocks(&all);
  for (double* block : all) {
    if (seen.insert(block).second) ordered.push_back(block);
  }
  return ordered;
}

}  // namespace

// The ambient entries of every non-constant parameter block; held: the zero
// rows of d Plus(x, delta) / d delta of a SubsetManifold.
bool GaitNlp::AddVariables(std::string* error) {
  ceres::Problem* ceres_problem = ceres_problem_;
  for (double* values : ParameterBlocksInResidualOrder(*ceres_problem)) {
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
    offset_of_[values] = offset;
    blocks_.push_back({values, size, offset});
  }
  if (problem_ != nullptr && problem_->spec().free_time_step) {
    const auto found = offset_of_.find(problem_->mutable_trajectory()->h());
    if (found != offset_of_.end()) time_step_variable_ = found->second;
  }
  return true;
}

// The slack variables p_j >= 0, after the parameter blocks, and the
// parameter blocks of the Ceres work blocks they replace.
bool GaitNlp::AddSlackVariables(std::vector<std::vector<double*>>* ceres_blocks,
                                std::string* error) {
  if (!CreateWorkTerms(problem_, &work_terms_, ceres_blocks, error)) {
    return false;
  }
  slacks_.assign(work_terms_.size(), 0.0);
  for (double& value : slacks_) {
    const int offset = static_cast<int>(x_.size());
    x_.push_back(value);
    block_of_variable_.push_back(static_cast<int>(blocks_.size()));
    held_.push_back(false);
    lower_.push_back(0.0);
    upper_.push_back(kInfinity);
    offset_of_[&value] = offset;
    blocks_.push_back({&value, 1, offset});
  }
  return true;
}

GaitNlp::Term GaitNlp::MakeTerm(const ceres::CostFunction* function,
                                std::vector<double*> parameters) const {
  Term term;
  term.function = function;
  term.parameters = std::move(parameters);
  const std::vector<int32_t>& sizes = function->parameter_block_sizes();
  for (size_t p = 0; p < term.parameters.size(); ++p) {
    const auto found = offset_of_.find(term.parameters[p]);
    const int offset = found == offset_of_.end() ? -1 : found->second;
    term.offsets.push_back(offset);
    term.jacobians.emplace_back(
        offset < 0 ? 0 : function->num_residuals() * sizes[p]);
    term.jacobian_pointers.push_back(offset < 0 ? nullptr
                                                : term.jacobians.back().data());
  }
  term.values.resize(function->num_residuals());
  return term;
}

void GaitNlp::AddRows(Term term, RowKind kind_even, RowKind kind_odd) {
  term.first_row = num_rows();
  term.first_jacobian = num_jacobian_nonzeros_;
  const int rows = term.function->num_residuals();
  for (int r = 0; r < rows; ++r) {
    row_kinds_.push_back(r % 2 == 0 ? kind_even : kind_odd);
  }
  int row_width = 0;
  for (size_t p = 0; p < term.offsets.size(); ++p) {
    if (term.offsets[p] >= 0) {
      row_width += term.function->parameter_block_sizes()[p];
    }
  }
  num_jacobian_nonzeros_ += rows * row_width;
  constraints_.push_back(std::move(term));
}

// The Scholtes rows of one contact block (q_k, lambda_k), and lambda_y >= 0
// on the normal force of every contact.
bool GaitNlp::AddContactRows(const std::vector<double*>& parameters,
                             std::string* error) {
  AddRows(MakeTerm(contact_rows_.get(), parameters),
          RowKind::kScaledGap,
          RowKind::kGapForceProduct);
  const auto found = offset_of_.find(parameters[1]);
  if (found == offset_of_.end()) {
    *error = "a contact block's lambda is not a variable";
    return false;
  }
  for (int c = 0; c < problem_->num_contacts(); ++c) {
    const int variable = found->second + problem_->normal_force_index(c);
    if (!held_[variable]) lower_[variable] = std::max(lower_[variable], 0.0);
  }
  return true;
}

// Block after block of the ConstraintSet, then the work rows p_j - work_j >=
// 0 and the objective sum w_j p_j.
bool GaitNlp::AddConstraintRows(std::string* error) {
  for (const ConstraintSet::Block& block : constraint_set_->blocks()) {
    // The collocation's contact blocks are its complementarity, read as
    // Scholtes rows; another transcription's (the shooting's event and
    // node conditions) are rows of their kind.
    if (block.group == ConstraintGroup::kContact && problem_ != nullptr) {
      if (!AddContactRows(block.parameters, error)) return false;
      continue;
    }
    const RowKind kind = block.cost->kind() == ConstraintKind::kEquality
                             ? RowKind::kEquality
                             : RowKind::kInequality;
    AddRows(MakeTerm(&block.cost->constraint(), block.parameters), kind, kind);
  }
  for (size_t j = 0; j < work_terms_.size(); ++j) {
    std::vector<double*> parameters = work_terms_[j].parameters;
    parameters.push_back(&slacks_[j]);
    AddRows(MakeTerm(work_terms_[j].row.get(), std::move(parameters)),
            RowKind::kSlackExcess,
            RowKind::kSlackExcess);
    linear_costs_.emplace_back(offset_of_.at(&slacks_[j]),
                               work_terms_[j].weight);
  }
  return true;
}

// Cost terms: the residual blocks that are not constraints and not a work
// block the slack rows replace (matched by parameter blocks, a multiset: the
// inputs of one interval share them).
bool GaitNlp::AddCostTerms(
    const std::vector<std::vector<double*>>& ceres_blocks, std::string* error) {
  ceres::Problem* ceres_problem = ceres_problem_;
  std::unordered_set<const ceres::CostFunction*> constraint_functions;
  for (const ConstraintSet::Block& block : constraint_set_->blocks()) {
    constraint_functions.insert(block.cost);
  }
  std::map<std::vector<double*>, int> work_blocks;
  for (const std::vector<double*>& blocks : ceres_blocks) ++work_blocks[blocks];
  std::vector<ceres::ResidualBlockId> residual_blocks;
  ceres_problem->GetResidualBlocks(&residual_blocks);
  std::vector<const ceres::CostFunction*> replaced;
  std::vector<std::vector<double*>> replaced_parameters;
  for (ceres::ResidualBlockId id : residual_blocks) {
    const ceres::CostFunction* function =
        ceres_problem->GetCostFunctionForResidualBlock(id);
    const ceres::LossFunction* loss =
        ceres_problem->GetLossFunctionForResidualBlock(id);
    if (constraint_functions.count(function) > 0) {
      if (loss != nullptr) {
        *error =
            "a constraint block has a loss function; the NLP treats "
            "constraints as hard and cannot take it";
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
    Term term = MakeTerm(function, std::move(parameters));
    term.loss = loss;
    costs_.push_back(std::move(term));
  }
  if (replaced.size() != ceres_blocks.size()) {
    *error = "found " + std::to_string(replaced.size()) + " of the " +
             std::to_string(ceres_blocks.size()) +
             " positive-work cost blocks in the ceres::Problem";
    return false;
  }
  return work_terms_.empty() ||
         CheckAndStartSlacks(replaced, &replaced_parameters, error);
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

bool GaitNlp::EvaluateTerm(Term* term,
                           bool with_jacobians,
                           const double* const* parameters) {
  const bool ok = term->function->Evaluate(
      parameters != nullptr ? parameters : term->parameters.data(),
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
    std::lock_guard<std::mutex> lock(error_mutex_);
    evaluation_error_ = ok ? "non-finite residual or Jacobian value"
                           : "a cost function's Evaluate returned false";
  }
  return finite;
}

bool GaitNlp::TermGradient(Term* term,
                           const double* weights,
                           std::vector<double>* gradient,
                           const double* const* parameters) {
  if (!EvaluateTerm(term, /*with_jacobians=*/true, parameters)) return false;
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

void GaitNlp::Bounds(double* x_lower,
                     double* x_upper,
                     double* row_lower,
                     double* row_upper) const {
  std::copy(lower_.begin(), lower_.end(), x_lower);
  std::copy(upper_.begin(), upper_.end(), x_upper);
  if (hold_time_step_ && time_step_variable_ >= 0) {
    x_lower[time_step_variable_] = x_upper[time_step_variable_] =
        x_[time_step_variable_];
  }
  for (int row = 0; row < num_rows(); ++row) {
    switch (row_kinds_[row]) {
      case RowKind::kEquality:
        row_lower[row] = row_upper[row] = 0.0;
        break;
      case RowKind::kInequality:
        row_lower[row] = -kInfinity;
        row_upper[row] = 0.0;
        break;
      case RowKind::kScaledGap:
      case RowKind::kSlackExcess:
        row_lower[row] = 0.0;
        row_upper[row] = kInfinity;
        break;
      case RowKind::kGapForceProduct:
        row_lower[row] = -kInfinity;
        row_upper[row] = relaxation_ / gap_scale_;
        break;
    }
  }
}

bool GaitNlp::BarrierChanged(double mu) {
  if (!(relaxation_per_barrier_ > 0.0)) return false;
  const double relaxation =
      std::min(stage_relaxation_,
               std::max(lowest_relaxation_, relaxation_per_barrier_ * mu));
  if (relaxation == relaxation_) return false;
  relaxation_ = relaxation;
  if (problem_ != nullptr) problem_->SetRelaxation(relaxation_);
  return true;
}

void GaitNlp::StartingPoint(double* x) const {
  std::copy(x_.begin(), x_.end(), x);
}

bool GaitNlp::Objective(const double* x, double* f) {
  const auto start = std::chrono::steady_clock::now();
  Scatter(x);
  double sum = 0.0;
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
      sum += 0.5 * rho[0];
    } else {
      sum += 0.5 * squared_norm;
    }
  }
  for (const auto& [variable, weight] : linear_costs_) {
    sum += weight * x[variable];
  }
  *f = sum;
  evaluation_time_ += SecondsSince(start);
  return ok && std::isfinite(sum);
}

bool GaitNlp::Gradient(const double* x, double* gradient) {
  const auto start = std::chrono::steady_clock::now();
  Scatter(x);
  std::fill(gradient, gradient + num_variables(), 0.0);
  std::vector<double> term_gradient;
  bool ok = true;
  for (Term& term : costs_) {
    if (!TermGradient(&term, nullptr, &term_gradient)) {
      ok = false;
      break;
    }
    for (size_t j = 0; j < term.variables.size(); ++j) {
      gradient[term.variables[j]] += term_gradient[j];
    }
  }
  for (const auto& [variable, weight] : linear_costs_) {
    gradient[variable] += weight;
  }
  evaluation_time_ += SecondsSince(start);
  return ok;
}

bool GaitNlp::Rows(const double* x, double* c) {
  const auto start = std::chrono::steady_clock::now();
  ++function_evaluations_;
  Scatter(x);
  bool ok = true;
  for (Term& term : constraints_) {
    if (!EvaluateTerm(&term, /*with_jacobians=*/false)) {
      ok = false;
      break;
    }
    std::copy(term.values.begin(), term.values.end(), c + term.first_row);
  }
  evaluation_time_ += SecondsSince(start);
  return ok;
}

// Nonzeros term after term, row after row, then block after block (the same
// order for the structure and the values).
void GaitNlp::JacobianStructure(int* rows, int* columns) const {
  for (const Term& term : constraints_) {
    int nonzero = term.first_jacobian;
    const std::vector<int32_t>& sizes = term.function->parameter_block_sizes();
    for (int r = 0; r < term.function->num_residuals(); ++r) {
      for (size_t p = 0; p < term.offsets.size(); ++p) {
        if (term.offsets[p] < 0) continue;
        for (int j = 0; j < sizes[p]; ++j) {
          rows[nonzero] = term.first_row + r;
          columns[nonzero] = term.offsets[p] + j;
          ++nonzero;
        }
      }
    }
  }
}

bool GaitNlp::JacobianValues(const double* x, double* values) {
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
  evaluation_time_ += SecondsSince(start);
  return ok;
}

void GaitNlp::FinalizeSolution(const double* x) {
  std::copy(x, x + num_variables(), x_.begin());
  Scatter(x_.data());
}

std::vector<std::pair<double, double>> RelaxationSchedule(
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

}  // namespace ceres_gait
