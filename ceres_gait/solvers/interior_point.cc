// SolveInteriorPoint (ceres_gait/solvers/interior_point.h): the primal-dual
// interior-point iteration on the slack-extended, scaled problem in v =
// (x_free, s). All vectors of the iteration are in v-space and scaled units;
// the Nlp's units appear only in Setup, the convergence test and Finish.
#include "ceres_gait/solvers/interior_point.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <utility>

#include "Eigen/Core"
#include "ceres_gait/solvers/kkt_system.h"

namespace ceres_gait {
namespace {

using Eigen::VectorXd;
constexpr double kMachineEpsilon = std::numeric_limits<double>::epsilon();
constexpr double kScalingMax = 100.0;  // s_max of eq. (6)
// A pivot below this times the largest marks the KKT matrix singular.
constexpr double kSingularPivot = 1e-14;

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

// Adds the seconds since construction to *total on destruction.
class ScopedTimer {
 public:
  explicit ScopedTimer(double* total)
      : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() { *total_ += Seconds(start_); }

 private:
  double* total_;
  std::chrono::steady_clock::time_point start_;
};

bool Finite(const VectorXd& v) { return v.allFinite(); }

// The parts of the KKT error at a point (scaled units, eq. 5).
struct Errors {
  double dual = 0.0;             // ||grad f + J^T y - z_L + z_U||_inf
  double primal = 0.0;           // ||d||_inf
  double complementarity = 0.0;  // ||Z (V - L) e - mu e||_inf
  double scaled = 0.0;           // E_mu
};

// A primal-dual iterate in v-space.
struct Iterate {
  VectorXd v, y, z_lower, z_upper;
};

// A step: dv, dy, and the bound multipliers' dz.
struct Step {
  VectorXd v, y, z_lower, z_upper;
};

class InteriorPoint {
 public:
  InteriorPoint(const InteriorPointOptions& options,
                Nlp* nlp,
                InteriorPointSummary* summary)
      : options_(options), nlp_(nlp), summary_(summary) {}

  bool Setup(std::string* error);
  bool Initialize(const PrimalDualPoint* warm_start, std::string* error);
  void Run();
  void Finish(PrimalDualPoint* solution);

 private:
  // ---- the problem in v-space --------------------------------------------
  void SetupVariables();
  void SetupPatterns();
  bool ComputeScaling(std::string* error);
  void ScatterX(const VectorXd& v);
  bool EvaluateValues(const VectorXd& v, double* f, VectorXd* d);
  bool EvaluateDerivatives(const VectorXd& v);
  bool EvaluateHessian(const VectorXd& v, const VectorXd& y);
  VectorXd JacobianTransposeTimes(const VectorXd& y) const;
  // ---- the barrier problem -----------------------------------------------
  double Barrier(const VectorXd& v, double f) const;
  VectorXd BarrierGradient(const VectorXd& v) const;
  VectorXd Sigma(const Iterate& it) const;
  Errors ComputeErrors(const Iterate& it,
                       const VectorXd& gradient,
                       const VectorXd& d,
                       double mu) const;
  bool Converged(const Errors& errors,
                 double tolerance,
                 double violation,
                 double violation_tolerance) const;
  double UnscaledViolation(const VectorXd& v, const VectorXd& d) const;
  void PushIntoBounds(double push, double frac, VectorXd* v) const;
  bool InitializeMultipliers(const PrimalDualPoint* warm_start);
  void LeastSquaresMultipliers(VectorXd* y);
  void UpdateBarrier(const Errors& errors);
  // ---- the step ----------------------------------------------------------
  bool FactorizeWithInertiaCorrection();
  void SolveKkt(const VectorXd& rhs_v, const VectorXd& rhs_y, Step* step);
  void BoundMultiplierSteps(const Iterate& it, Step* step) const;
  double FractionToBoundary(const VectorXd& x,
                            const VectorXd& dx,
                            const VectorXd& lower,
                            const VectorXd& upper,
                            double tau) const;
  double FractionToBoundaryZ(const Iterate& it, const Step& step) const;
  void SafeguardZ(Iterate* it) const;
  // ---- the line search ---------------------------------------------------
  bool SearchStep(const Step& step, double alpha_max, double* alpha);
  void ResetMultipliersAfterShortSteps(double alpha);
  bool LineSearch(const Step& step, double alpha_max, double* alpha);
  bool TrySecondOrderCorrection(const Step& step,
                                double alpha,
                                const VectorXd& trial_d);
  bool Acceptable(double theta, double phi, double alpha, bool* f_type) const;
  bool InFilter(double theta, double phi) const;
  void Accept(const VectorXd& v, double f, const VectorXd& d, bool f_type);
  bool SoftRestoration(const Step& step, double alpha_max, double alpha_z);
  double CurvatureAlong(const VectorXd& dv) const;
  bool PenaltyLineSearch(const Step& step, double alpha_max, double* alpha);
  void PrintIteration(const Errors& errors, double alpha) const;

  const InteriorPointOptions& options_;
  Nlp* nlp_;
  InteriorPointSummary* summary_;

  int n_ = 0, m_ = 0;              // the Nlp's sizes
  int nx_ = 0, ns_ = 0, nv_ = 0;   // free variables, slacks, v
  std::vector<int> free_;          // v index -> Nlp variable
  std::vector<int> slack_row_;     // slack index -> row
  std::vector<int> slack_of_row_;  // row -> slack index or -1
  std::vector<double> x_lower_, x_upper_, row_lower_, row_upper_;  // Nlp's
  std::vector<double> x_;   // the Nlp's x, fixed entries at their value
  VectorXd lower_, upper_;  // bounds of v (relaxed, scaled); +-inf: none
  std::vector<bool> has_lower_, has_upper_;
  VectorXd row_offset_;  // scaled l_r for equality rows, 0 otherwise
  double f_scale_ = 1.0;
  VectorXd row_scale_;
  // Jacobian entries kept (free columns): their Nlp entry, row, v column;
  // then one -1 per slack.
  std::vector<int> jacobian_source_, jacobian_rows_, jacobian_columns_;
  std::vector<int> hessian_source_, hessian_rows_, hessian_columns_;
  std::vector<double> nlp_jacobian_, nlp_hessian_, nlp_gradient_, nlp_rows_;
  std::vector<double> nlp_y_;
  std::vector<double> jacobian_values_, hessian_values_;
  KktSystem kkt_;

  // The current iterate and its values.
  Iterate it_;
  double f_ = 0.0;
  VectorXd d_, gradient_;  // d(v), grad f (v-space)
  double mu_ = 0.1, tau_ = 0.99;
  double delta_w_last_ = 0.0;
  bool last_iteration_corrected_ = false;
  double delta_w_ = 0.0;
  std::vector<std::pair<double, double>> filter_;
  double theta_max_ = 0.0, theta_min_ = 0.0;
  double penalty_ = 0.0;  // nu of the l1 merit function
  // The line search's reference values at the current iterate.
  double theta_ = 0.0, phi_ = 0.0, directional_ = 0.0;
  Step accepted_step_;  // the step taken (SOC: the corrected one)
  int acceptable_count_ = 0;
  int soft_restoration_count_ = 0;
  int short_steps_ = 0;  // consecutive steps with alpha < reset_alpha
  bool tiny_step_ = false;
};

// ---- Setup ------------------------------------------------------------------

bool InteriorPoint::Setup(std::string* error) {
  n_ = nlp_->num_variables();
  m_ = nlp_->num_rows();
  x_lower_.resize(n_);
  x_upper_.resize(n_);
  row_lower_.resize(m_);
  row_upper_.resize(m_);
  nlp_->Bounds(
      x_lower_.data(), x_upper_.data(), row_lower_.data(), row_upper_.data());
  for (int j = 0; j < n_; ++j) {
    if (!(x_lower_[j] <= x_upper_[j])) {
      *error = "variable " + std::to_string(j) + " has x_L > x_U";
      return false;
    }
  }
  for (int r = 0; r < m_; ++r) {
    if (!(row_lower_[r] <= row_upper_[r])) {
      *error = "row " + std::to_string(r) + " has l > u";
      return false;
    }
  }
  SetupVariables();
  SetupPatterns();
  summary_->num_free_variables = nx_;
  summary_->num_slacks = ns_;
  summary_->num_rows = m_;
  return true;
}

// v = (x_free, s); the bounds of v before scaling (ComputeScaling scales
// and relaxes them).
void InteriorPoint::SetupVariables() {
  free_.clear();
  for (int j = 0; j < n_; ++j) {
    if (x_lower_[j] != x_upper_[j]) free_.push_back(j);
  }
  nx_ = static_cast<int>(free_.size());
  slack_of_row_.assign(m_, -1);
  slack_row_.clear();
  for (int r = 0; r < m_; ++r) {
    if (row_lower_[r] != row_upper_[r]) {
      slack_of_row_[r] = static_cast<int>(slack_row_.size());
      slack_row_.push_back(r);
    }
  }
  ns_ = static_cast<int>(slack_row_.size());
  nv_ = nx_ + ns_;
  lower_.resize(nv_);
  upper_.resize(nv_);
  for (int k = 0; k < nx_; ++k) {
    lower_[k] = x_lower_[free_[k]];
    upper_[k] = x_upper_[free_[k]];
  }
  for (int k = 0; k < ns_; ++k) {
    lower_[nx_ + k] = row_lower_[slack_row_[k]];
    upper_[nx_ + k] = row_upper_[slack_row_[k]];
  }
  has_lower_.resize(nv_);
  has_upper_.resize(nv_);
  for (int k = 0; k < nv_; ++k) {
    has_lower_[k] = lower_[k] > -kNlpInfiniteBound;
    has_upper_[k] = upper_[k] < kNlpInfiniteBound;
  }
  x_.assign(n_, 0.0);
  for (int j = 0; j < n_; ++j) {
    if (x_lower_[j] == x_upper_[j]) x_[j] = x_lower_[j];
  }
}

// The Jacobian and Hessian entries on free variables, in v-space, and the
// KKT pattern.
void InteriorPoint::SetupPatterns() {
  std::vector<int> v_of(n_, -1);
  for (int k = 0; k < nx_; ++k) v_of[free_[k]] = k;
  const int nj = nlp_->num_jacobian_nonzeros();
  std::vector<int> rows(nj), columns(nj);
  nlp_->JacobianStructure(rows.data(), columns.data());
  for (int e = 0; e < nj; ++e) {
    if (v_of[columns[e]] < 0) continue;
    jacobian_source_.push_back(e);
    jacobian_rows_.push_back(rows[e]);
    jacobian_columns_.push_back(v_of[columns[e]]);
  }
  for (int k = 0; k < ns_; ++k) {
    jacobian_rows_.push_back(slack_row_[k]);
    jacobian_columns_.push_back(nx_ + k);
  }
  const int nh = nlp_->num_hessian_nonzeros();
  rows.resize(nh);
  columns.resize(nh);
  nlp_->HessianStructure(rows.data(), columns.data());
  for (int e = 0; e < nh; ++e) {
    if (v_of[rows[e]] < 0 || v_of[columns[e]] < 0) continue;
    hessian_source_.push_back(e);
    hessian_rows_.push_back(std::max(v_of[rows[e]], v_of[columns[e]]));
    hessian_columns_.push_back(std::min(v_of[rows[e]], v_of[columns[e]]));
  }
  nlp_jacobian_.resize(nj);
  nlp_hessian_.resize(nh);
  nlp_gradient_.resize(n_);
  nlp_rows_.resize(m_);
  nlp_y_.resize(m_);
  jacobian_values_.assign(jacobian_rows_.size(), -1.0);  // slacks: -1
  hessian_values_.resize(hessian_rows_.size());
  ScopedTimer timer(&summary_->factorization_time_s);
  kkt_.Analyze(nv_,
               m_,
               hessian_rows_,
               hessian_columns_,
               jacobian_rows_,
               jacobian_columns_,
               options_.kkt_ordering);
  summary_->kkt_nonzeros = kkt_.matrix_nonzeros();
}

// Gradient-based scaling at x_ (the pushed start): f_scale = min(1, g_max /
// ||grad f||_inf), row_scale_r = min(1, g_max / ||grad c_r||_inf); then the
// bounds of v scaled (slacks) and relaxed.
bool InteriorPoint::ComputeScaling(std::string* error) {
  row_scale_ = VectorXd::Ones(m_);
  f_scale_ = 1.0;
  if (options_.scaling_max_gradient > 0.0) {
    ScopedTimer timer(&summary_->evaluation_time_s);
    if (!nlp_->Gradient(x_.data(), nlp_gradient_.data()) ||
        !nlp_->JacobianValues(x_.data(), nlp_jacobian_.data())) {
      *error = "the Nlp cannot be evaluated at the starting point";
      return false;
    }
    double max_gradient = 0.0;
    for (int j : free_) {
      max_gradient = std::max(max_gradient, std::abs(nlp_gradient_[j]));
    }
    const double g_max = options_.scaling_max_gradient;
    if (max_gradient > g_max) f_scale_ = g_max / max_gradient;
    VectorXd row_max = VectorXd::Zero(m_);
    for (size_t e = 0; e < jacobian_source_.size(); ++e) {
      const double value = std::abs(nlp_jacobian_[jacobian_source_[e]]);
      row_max[jacobian_rows_[e]] = std::max(row_max[jacobian_rows_[e]], value);
    }
    for (int r = 0; r < m_; ++r) {
      if (row_max[r] > g_max) row_scale_[r] = g_max / row_max[r];
    }
  }
  row_offset_ = VectorXd::Zero(m_);
  for (int r = 0; r < m_; ++r) {
    if (slack_of_row_[r] < 0) row_offset_[r] = row_scale_[r] * row_lower_[r];
  }
  for (int k = 0; k < ns_; ++k) {
    const double scale = row_scale_[slack_row_[k]];
    if (has_lower_[nx_ + k]) lower_[nx_ + k] *= scale;
    if (has_upper_[nx_ + k]) upper_[nx_ + k] *= scale;
  }
  const double relax = options_.bound_relax_factor;
  for (int k = 0; k < nv_; ++k) {
    if (has_lower_[k]) lower_[k] -= relax * std::max(1.0, std::abs(lower_[k]));
    if (has_upper_[k]) upper_[k] += relax * std::max(1.0, std::abs(upper_[k]));
  }
  return true;
}

// ---- Evaluations ------------------------------------------------------------

void InteriorPoint::ScatterX(const VectorXd& v) {
  for (int k = 0; k < nx_; ++k) x_[free_[k]] = v[k];
}

// The scaled f and d at v.
bool InteriorPoint::EvaluateValues(const VectorXd& v, double* f, VectorXd* d) {
  ScopedTimer timer(&summary_->evaluation_time_s);
  ++summary_->num_function_evaluations;
  ScatterX(v);
  double value = 0.0;
  if (!nlp_->Objective(x_.data(), &value) ||
      !nlp_->Rows(x_.data(), nlp_rows_.data()) || !std::isfinite(value)) {
    return false;
  }
  *f = f_scale_ * value;
  d->resize(m_);
  for (int r = 0; r < m_; ++r) {
    (*d)[r] = row_scale_[r] * nlp_rows_[r] - row_offset_[r];
    if (slack_of_row_[r] >= 0) (*d)[r] -= v[nx_ + slack_of_row_[r]];
  }
  return Finite(*d);
}

// gradient_ and jacobian_values_ at v.
bool InteriorPoint::EvaluateDerivatives(const VectorXd& v) {
  ScopedTimer timer(&summary_->evaluation_time_s);
  ScatterX(v);
  if (!nlp_->Gradient(x_.data(), nlp_gradient_.data()) ||
      !nlp_->JacobianValues(x_.data(), nlp_jacobian_.data())) {
    return false;
  }
  gradient_ = VectorXd::Zero(nv_);
  for (int k = 0; k < nx_; ++k) {
    gradient_[k] = f_scale_ * nlp_gradient_[free_[k]];
  }
  for (size_t e = 0; e < jacobian_source_.size(); ++e) {
    jacobian_values_[e] =
        row_scale_[jacobian_rows_[e]] * nlp_jacobian_[jacobian_source_[e]];
  }
  return Finite(gradient_) &&
         std::all_of(jacobian_values_.begin(),
                     jacobian_values_.end(),
                     [](double value) { return std::isfinite(value); });
}

// W of the scaled Lagrangian f_scale f + sum_r y_r row_scale_r c_r.
bool InteriorPoint::EvaluateHessian(const VectorXd& v, const VectorXd& y) {
  ScopedTimer timer(&summary_->hessian_time_s);
  ScatterX(v);
  for (int r = 0; r < m_; ++r) nlp_y_[r] = row_scale_[r] * y[r];
  if (!nlp_->HessianValues(
          x_.data(), f_scale_, nlp_y_.data(), nlp_hessian_.data())) {
    return false;
  }
  for (size_t e = 0; e < hessian_source_.size(); ++e) {
    hessian_values_[e] = nlp_hessian_[hessian_source_[e]];
  }
  return std::all_of(hessian_values_.begin(),
                     hessian_values_.end(),
                     [](double value) { return std::isfinite(value); });
}

VectorXd InteriorPoint::JacobianTransposeTimes(const VectorXd& y) const {
  VectorXd result = VectorXd::Zero(nv_);
  for (size_t e = 0; e < jacobian_values_.size(); ++e) {
    result[jacobian_columns_[e]] += jacobian_values_[e] * y[jacobian_rows_[e]];
  }
  return result;
}

// ---- The barrier problem ----------------------------------------------------

double InteriorPoint::Barrier(const VectorXd& v, double f) const {
  double phi = f;
  const double damping = options_.kappa_d * mu_;
  for (int k = 0; k < nv_; ++k) {
    if (has_lower_[k]) {
      phi -= mu_ * std::log(v[k] - lower_[k]);
      if (!has_upper_[k]) phi += damping * (v[k] - lower_[k]);
    }
    if (has_upper_[k]) {
      phi -= mu_ * std::log(upper_[k] - v[k]);
      if (!has_lower_[k]) phi += damping * (upper_[k] - v[k]);
    }
  }
  return phi;
}

VectorXd InteriorPoint::BarrierGradient(const VectorXd& v) const {
  VectorXd gradient = gradient_;
  const double damping = options_.kappa_d * mu_;
  for (int k = 0; k < nv_; ++k) {
    if (has_lower_[k]) {
      gradient[k] -= mu_ / (v[k] - lower_[k]);
      if (!has_upper_[k]) gradient[k] += damping;
    }
    if (has_upper_[k]) {
      gradient[k] += mu_ / (upper_[k] - v[k]);
      if (!has_lower_[k]) gradient[k] -= damping;
    }
  }
  return gradient;
}

VectorXd InteriorPoint::Sigma(const Iterate& it) const {
  VectorXd sigma = VectorXd::Zero(nv_);
  for (int k = 0; k < nv_; ++k) {
    if (has_lower_[k]) sigma[k] += it.z_lower[k] / (it.v[k] - lower_[k]);
    if (has_upper_[k]) sigma[k] += it.z_upper[k] / (upper_[k] - it.v[k]);
  }
  return sigma;
}

// E_mu of eq. (5) with the scalings s_d, s_c of eq. (6).
Errors InteriorPoint::ComputeErrors(const Iterate& it,
                                    const VectorXd& gradient,
                                    const VectorXd& d,
                                    double mu) const {
  Errors errors;
  const VectorXd dual =
      gradient + JacobianTransposeTimes(it.y) - it.z_lower + it.z_upper;
  errors.dual = dual.lpNorm<Eigen::Infinity>();
  errors.primal = m_ > 0 ? d.lpNorm<Eigen::Infinity>() : 0.0;
  double z_norm = 0.0;
  int num_bounds = 0;
  for (int k = 0; k < nv_; ++k) {
    if (has_lower_[k]) {
      errors.complementarity =
          std::max(errors.complementarity,
                   std::abs(it.z_lower[k] * (it.v[k] - lower_[k]) - mu));
      z_norm += std::abs(it.z_lower[k]);
      ++num_bounds;
    }
    if (has_upper_[k]) {
      errors.complementarity =
          std::max(errors.complementarity,
                   std::abs(it.z_upper[k] * (upper_[k] - it.v[k]) - mu));
      z_norm += std::abs(it.z_upper[k]);
      ++num_bounds;
    }
  }
  const double y_norm = m_ > 0 ? it.y.lpNorm<1>() : 0.0;
  const double s_d =
      std::max(kScalingMax, (y_norm + z_norm) / std::max(1, m_ + num_bounds)) /
      kScalingMax;
  const double s_c =
      std::max(kScalingMax, z_norm / std::max(1, num_bounds)) / kScalingMax;
  errors.scaled = std::max(
      {errors.dual / s_d, errors.primal, errors.complementarity / s_c});
  return errors;
}

// The unscaled constraint violation as IPOPT measures it: the worst |d_r| /
// row_scale_r (rows against their slacks, which lie within the relaxed
// bounds) and the worst bound violation of x against the relaxed bounds.
double InteriorPoint::UnscaledViolation(const VectorXd& v,
                                        const VectorXd& d) const {
  double violation = 0.0;
  for (int r = 0; r < m_; ++r) {
    violation = std::max(violation, std::abs(d[r]) / row_scale_[r]);
  }
  for (int k = 0; k < nx_; ++k) {
    if (has_lower_[k]) violation = std::max(violation, lower_[k] - v[k]);
    if (has_upper_[k]) violation = std::max(violation, v[k] - upper_[k]);
  }
  return violation;
}

// The scaled error and the unscaled tests (dual infeasibility and
// complementarity unscaled by f_scale).
bool InteriorPoint::Converged(const Errors& errors,
                              double tolerance,
                              double violation,
                              double violation_tolerance) const {
  return errors.scaled <= tolerance && violation <= violation_tolerance &&
         errors.dual / f_scale_ <= options_.dual_infeasibility_tolerance &&
         errors.complementarity / f_scale_ <=
             options_.complementarity_tolerance;
}

// ---- The starting point -----------------------------------------------------

// Eq. (14): v into [L + p_L, U - p_U], p_L = min(push max(1, |L|), frac (U -
// L)) (the frac term only with both bounds), likewise p_U.
void InteriorPoint::PushIntoBounds(double push,
                                   double frac,
                                   VectorXd* v) const {
  for (int k = 0; k < v->size(); ++k) {
    double& value = (*v)[k];
    if (has_lower_[k] && has_upper_[k]) {
      const double width = upper_[k] - lower_[k];
      const double p_lower =
          std::min(push * std::max(1.0, std::abs(lower_[k])), frac * width);
      const double p_upper =
          std::min(push * std::max(1.0, std::abs(upper_[k])), frac * width);
      if (lower_[k] + p_lower > upper_[k] - p_upper) {
        value = 0.5 * (lower_[k] + upper_[k]);
      } else {
        value = std::clamp(value, lower_[k] + p_lower, upper_[k] - p_upper);
      }
    } else if (has_lower_[k]) {
      value = std::max(value,
                       lower_[k] + push * std::max(1.0, std::abs(lower_[k])));
    } else if (has_upper_[k]) {
      value = std::min(value,
                       upper_[k] - push * std::max(1.0, std::abs(upper_[k])));
    }
  }
}

bool InteriorPoint::Initialize(const PrimalDualPoint* warm_start,
                               std::string* error) {
  std::vector<double> x0(n_);
  if (warm_start != nullptr) {
    if (static_cast<int>(warm_start->x.size()) != n_) {
      *error = "the warm start's x has the wrong size";
      return false;
    }
    x0 = warm_start->x;
  } else {
    nlp_->StartingPoint(x0.data());
  }
  it_.v = VectorXd::Zero(nv_);
  for (int k = 0; k < nx_; ++k) it_.v[k] = x0[free_[k]];
  // The x part first (unscaled bounds), so that the scaling is computed at
  // the point the iteration starts from.
  VectorXd x_part = it_.v.head(nx_);
  PushIntoBounds(options_.bound_push, options_.bound_frac, &x_part);
  it_.v.head(nx_) = x_part;
  ScatterX(it_.v);
  if (!ComputeScaling(error)) return false;
  if (!EvaluateValues(it_.v, &f_, &d_)) {
    *error = "the Nlp cannot be evaluated at the starting point";
    return false;
  }
  // s = the scaled rows (d was computed with s = 0), pushed.
  for (int k = 0; k < ns_; ++k) it_.v[nx_ + k] = d_[slack_row_[k]];
  PushIntoBounds(options_.bound_push, options_.bound_frac, &it_.v);
  if (!EvaluateValues(it_.v, &f_, &d_) || !EvaluateDerivatives(it_.v)) {
    *error = "the Nlp cannot be evaluated at the starting point";
    return false;
  }
  mu_ = options_.mu_init;
  tau_ = std::max(options_.tau_min, 1.0 - mu_);
  theta_ = m_ > 0 ? d_.lpNorm<1>() : 0.0;
  theta_max_ = 1e4 * std::max(1.0, theta_);
  theta_min_ = 1e-4 * std::max(1.0, theta_);
  if (!InitializeMultipliers(warm_start)) {
    *error = "the warm start's multipliers have the wrong size";
    return false;
  }
  return true;
}

// z: the warm start's (scaled by f_scale, floored at mult_bound_push) or
// bound_mult_init; slack bounds from the warm y (stationarity in s: -y -
// z_L + z_U = 0). y: the warm start's (times f_scale / row_scale) or the
// least-squares multipliers of [I J^T; J 0] [w; y] = [-(grad f - z); 0].
bool InteriorPoint::InitializeMultipliers(const PrimalDualPoint* warm_start) {
  it_.z_lower = VectorXd::Zero(nv_);
  it_.z_upper = VectorXd::Zero(nv_);
  it_.y = VectorXd::Zero(m_);
  const double floor = options_.mult_bound_push;
  if (warm_start != nullptr) {
    if (static_cast<int>(warm_start->y.size()) != m_ ||
        static_cast<int>(warm_start->z_lower.size()) != n_ ||
        static_cast<int>(warm_start->z_upper.size()) != n_) {
      return false;
    }
    for (int r = 0; r < m_; ++r) {
      it_.y[r] = f_scale_ * warm_start->y[r] / row_scale_[r];
    }
    for (int k = 0; k < nv_; ++k) {
      double z_lower = 0.0, z_upper = 0.0;
      if (k < nx_) {
        z_lower = f_scale_ * warm_start->z_lower[free_[k]];
        z_upper = f_scale_ * warm_start->z_upper[free_[k]];
      } else {
        const double y = it_.y[slack_row_[k - nx_]];
        z_lower = std::max(-y, 0.0);
        z_upper = std::max(y, 0.0);
      }
      if (has_lower_[k]) it_.z_lower[k] = std::max(z_lower, floor);
      if (has_upper_[k]) it_.z_upper[k] = std::max(z_upper, floor);
    }
    return true;
  }
  for (int k = 0; k < nv_; ++k) {
    if (has_lower_[k]) it_.z_lower[k] = options_.bound_mult_init;
    if (has_upper_[k]) it_.z_upper[k] = options_.bound_mult_init;
  }
  if (m_ > 0) LeastSquaresMultipliers(&it_.y);
  return true;
}

// y of [I J^T; J 0] [w; y] = [-(grad f - z_L + z_U); 0] at the current point;
// *y is left as it is when the system is singular or ||y||_inf exceeds
// constraint_multiplier_init_max.
void InteriorPoint::LeastSquaresMultipliers(VectorXd* y) {
  bool factorized = false;
  {
    ScopedTimer timer(&summary_->factorization_time_s);
    const VectorXd ones = VectorXd::Ones(nv_);
    ++summary_->num_factorizations;
    factorized = kkt_.Factorize(nullptr,
                                jacobian_values_.data(),
                                ones.data(),
                                options_.primal_regularization,
                                options_.dual_regularization);
  }
  if (!factorized) return;
  Step step;
  SolveKkt(-(gradient_ - it_.z_lower + it_.z_upper), VectorXd::Zero(m_), &step);
  if (Finite(step.y) && step.y.lpNorm<Eigen::Infinity>() <=
                            options_.constraint_multiplier_init_max) {
    *y = step.y;
  }
}

// Eq. (7): while E_mu <= kappa_epsilon mu, decrease mu and reset the filter.
void InteriorPoint::UpdateBarrier(const Errors& errors) {
  const double mu_min = options_.tolerance / 10.0;
  Errors current = errors;
  while ((current.scaled <= options_.kappa_epsilon * mu_ || tiny_step_) &&
         mu_ > mu_min) {
    const double mu = std::max(
        mu_min,
        std::min(options_.kappa_mu * mu_, std::pow(mu_, options_.theta_mu)));
    tiny_step_ = false;
    if (mu == mu_) break;
    mu_ = mu;
    tau_ = std::max(options_.tau_min, 1.0 - mu_);
    filter_.clear();
    current = ComputeErrors(it_, gradient_, d_, mu_);
  }
}

// ---- The step ---------------------------------------------------------------

// Algorithm IC: delta_w = 0 first; delta_c = delta_c_bar mu^kappa_c when K
// is singular; then delta_w from delta_w_first (or kappa_w_minus times the
// last one) growing by kappa_w_plus_first / kappa_w_plus until the inertia
// is (n_v, m, 0).
bool InteriorPoint::FactorizeWithInertiaCorrection() {
  ScopedTimer timer(&summary_->factorization_time_s);
  const VectorXd sigma = Sigma(it_);
  const double static_w = options_.primal_regularization;
  double delta_c = options_.dual_regularization;
  delta_w_ = 0.0;
  // Singular: a zero pivot, or (no dual regularisation) one below
  // kSingularPivot times the largest.
  const auto factorize = [&]() {
    ++summary_->num_factorizations;
    return kkt_.Factorize(hessian_values_.data(),
                          jacobian_values_.data(),
                          sigma.data(),
                          static_w + delta_w_,
                          delta_c) &&
           (delta_c > 0.0 || !kkt_.NearlySingular(kSingularPivot));
  };
  const auto singular_delta_c = [&]() {
    return options_.dual_regularization +
           options_.delta_c_bar * std::pow(mu_, options_.kappa_c);
  };
  // With inertia_memory, an iteration after one that needed delta_w > 0
  // starts at kappa_w_minus times it (no try at delta_w = 0).
  const bool start_corrected =
      options_.inertia_memory && last_iteration_corrected_ &&
      options_.kappa_w_minus * delta_w_last_ >= options_.delta_w_min;
  last_iteration_corrected_ = false;
  if (!start_corrected) {
    bool regular = factorize();
    if (!regular) {
      delta_c = singular_delta_c();
      regular = factorize();
    }
    if (regular && kkt_.InertiaIsCorrect()) return true;
  }
  ++summary_->num_inertia_corrections;
  last_iteration_corrected_ = true;
  bool regular = false;
  delta_w_ = delta_w_last_ == 0.0
                 ? options_.delta_w_first
                 : std::max(options_.delta_w_min,
                            options_.kappa_w_minus * delta_w_last_);
  while (true) {
    regular = factorize();
    if (!regular && delta_c <= options_.dual_regularization) {
      delta_c = singular_delta_c();
      regular = factorize();
    }
    if (regular && kkt_.InertiaIsCorrect()) {
      delta_w_last_ = delta_w_;
      return true;
    }
    delta_w_ *= delta_w_last_ == 0.0 ? options_.kappa_w_plus_first
                                     : options_.kappa_w_plus;
    if (delta_w_ > options_.delta_w_max) return false;
  }
}

void InteriorPoint::SolveKkt(const VectorXd& rhs_v,
                             const VectorXd& rhs_y,
                             Step* step) {
  ScopedTimer timer(&summary_->factorization_time_s);
  VectorXd rhs(nv_ + m_), solution;
  rhs << rhs_v, rhs_y;
  kkt_.Solve(rhs,
             &solution,
             options_.refinement_steps,
             options_.primal_regularization,
             options_.dual_regularization);
  step->v = solution.head(nv_);
  step->y = solution.tail(m_);
}

// dz of the header, from dv.
void InteriorPoint::BoundMultiplierSteps(const Iterate& it, Step* step) const {
  step->z_lower = VectorXd::Zero(nv_);
  step->z_upper = VectorXd::Zero(nv_);
  for (int k = 0; k < nv_; ++k) {
    if (has_lower_[k]) {
      const double gap = it.v[k] - lower_[k];
      step->z_lower[k] =
          (mu_ - it.z_lower[k] * gap - it.z_lower[k] * step->v[k]) / gap;
    }
    if (has_upper_[k]) {
      const double gap = upper_[k] - it.v[k];
      step->z_upper[k] =
          (mu_ - it.z_upper[k] * gap + it.z_upper[k] * step->v[k]) / gap;
    }
  }
}

// Eq. (15): the largest alpha in (0, 1] with x + alpha dx >= (1 - tau) (x -
// lower) + lower and likewise below upper (a bound at +-inf is none).
double InteriorPoint::FractionToBoundary(const VectorXd& x,
                                         const VectorXd& dx,
                                         const VectorXd& lower,
                                         const VectorXd& upper,
                                         double tau) const {
  double alpha = 1.0;
  for (int k = 0; k < x.size(); ++k) {
    if (dx[k] < 0.0 && lower[k] > -kNlpInfiniteBound) {
      alpha = std::min(alpha, -tau * (x[k] - lower[k]) / dx[k]);
    }
    if (dx[k] > 0.0 && upper[k] < kNlpInfiniteBound) {
      alpha = std::min(alpha, tau * (upper[k] - x[k]) / dx[k]);
    }
  }
  return alpha;
}

double InteriorPoint::FractionToBoundaryZ(const Iterate& it,
                                          const Step& step) const {
  const VectorXd zero = VectorXd::Zero(nv_);
  const VectorXd none = VectorXd::Constant(nv_, kNlpInfinity);
  return std::min(
      FractionToBoundary(it.z_lower, step.z_lower, zero, none, tau_),
      FractionToBoundary(it.z_upper, step.z_upper, zero, none, tau_));
}

// Eq. (16).
void InteriorPoint::SafeguardZ(Iterate* it) const {
  const double kappa = options_.kappa_sigma;
  for (int k = 0; k < nv_; ++k) {
    if (has_lower_[k]) {
      const double gap = it->v[k] - lower_[k];
      it->z_lower[k] =
          std::clamp(it->z_lower[k], mu_ / (kappa * gap), kappa * mu_ / gap);
    }
    if (has_upper_[k]) {
      const double gap = upper_[k] - it->v[k];
      it->z_upper[k] =
          std::clamp(it->z_upper[k], mu_ / (kappa * gap), kappa * mu_ / gap);
    }
  }
}

// ---- The filter line search -------------------------------------------------

bool InteriorPoint::InFilter(double theta, double phi) const {
  for (const auto& [theta_j, phi_j] : filter_) {
    if (theta >= theta_j && phi >= phi_j) return true;
  }
  return false;
}

// Eq. (18)-(20) and the filter; *f_type: the Armijo case (no augmentation).
bool InteriorPoint::Acceptable(double theta,
                               double phi,
                               double alpha,
                               bool* f_type) const {
  *f_type = false;
  if (!std::isfinite(phi) || !std::isfinite(theta)) return false;
  if (theta > theta_max_ || InFilter(theta, phi)) return false;
  const bool switching =
      directional_ < 0.0 &&
      alpha * std::pow(-directional_, options_.s_phi) >
          options_.delta * std::pow(theta_, options_.s_theta);
  if (theta_ <= theta_min_ && switching) {
    *f_type = true;
    const double slack = 10.0 * kMachineEpsilon * std::abs(phi_);
    return phi - phi_ - slack <= options_.eta_phi * alpha * directional_;
  }
  return theta <= (1.0 - options_.gamma_theta) * theta_ ||
         phi <= phi_ - options_.gamma_phi * theta_;
}

// Eq. (22) unless f-type; the iterate moves to v.
void InteriorPoint::Accept(const VectorXd& v,
                           double f,
                           const VectorXd& d,
                           bool f_type) {
  if (!f_type) {
    filter_.emplace_back((1.0 - options_.gamma_theta) * theta_,
                         phi_ - options_.gamma_phi * theta_);
  }
  it_.v = v;
  f_ = f;
  d_ = d;
}

bool InteriorPoint::LineSearch(const Step& step,
                               double alpha_max,
                               double* alpha_out) {
  theta_ = m_ > 0 ? d_.lpNorm<1>() : 0.0;
  phi_ = Barrier(it_.v, f_);
  directional_ = BarrierGradient(it_.v).dot(step.v);
  // Eq. (23).
  const double gamma_alpha = options_.alpha_min_frac;
  double alpha_min = gamma_alpha * options_.gamma_theta;
  if (directional_ < 0.0) {
    alpha_min = std::min(options_.gamma_theta,
                         options_.gamma_phi * theta_ / -directional_);
    if (theta_ <= theta_min_) {
      alpha_min = std::min(alpha_min,
                           options_.delta * std::pow(theta_, options_.s_theta) /
                               std::pow(-directional_, options_.s_phi));
    }
    alpha_min *= gamma_alpha;
  }
  double f_trial = 0.0;
  VectorXd d_trial;
  bool first = true;
  for (double alpha = alpha_max; alpha >= alpha_min; alpha *= 0.5) {
    const VectorXd v_trial = it_.v + alpha * step.v;
    const bool evaluated = EvaluateValues(v_trial, &f_trial, &d_trial);
    if (evaluated) {
      const double theta = m_ > 0 ? d_trial.lpNorm<1>() : 0.0;
      bool f_type = false;
      if (Acceptable(theta, Barrier(v_trial, f_trial), alpha, &f_type)) {
        accepted_step_ = step;
        Accept(v_trial, f_trial, d_trial, f_type);
        *alpha_out = alpha;
        return true;
      }
      if (first && theta >= theta_ &&
          TrySecondOrderCorrection(step, alpha, d_trial)) {
        *alpha_out = 1.0;  // accepted_step_ holds alpha_soc dv_soc
        return true;
      }
    }
    first = false;
  }
  return false;
}

// Section 2.4: d_soc = alpha d(v) + d(v + alpha dv), then alpha_soc d_soc +
// d(v_soc) for the next, while theta falls by kappa_soc. accepted_step_ is
// the correction times its alpha_soc.
bool InteriorPoint::TrySecondOrderCorrection(const Step& step,
                                             double alpha,
                                             const VectorXd& trial_d) {
  VectorXd d_soc = alpha * d_ + trial_d;
  double theta_old = theta_;
  const VectorXd rhs_v =
      -(BarrierGradient(it_.v) + JacobianTransposeTimes(it_.y));
  for (int p = 0; p < options_.max_soc; ++p) {
    ++summary_->num_second_order_corrections;
    Step soc;
    SolveKkt(rhs_v, -d_soc, &soc);
    const double alpha_soc =
        FractionToBoundary(it_.v, soc.v, lower_, upper_, tau_);
    const VectorXd v_soc = it_.v + alpha_soc * soc.v;
    double f_soc = 0.0;
    VectorXd d_trial;
    if (!EvaluateValues(v_soc, &f_soc, &d_trial)) return false;
    const double theta = m_ > 0 ? d_trial.lpNorm<1>() : 0.0;
    bool f_type = false;
    if (Acceptable(theta, Barrier(v_soc, f_soc), alpha_soc, &f_type)) {
      BoundMultiplierSteps(it_, &soc);
      accepted_step_.v = alpha_soc * soc.v;
      accepted_step_.y = alpha_soc * soc.y;
      accepted_step_.z_lower = soc.z_lower;
      accepted_step_.z_upper = soc.z_upper;
      Accept(v_soc, f_soc, d_trial, f_type);
      return true;
    }
    if (theta > options_.kappa_soc * theta_old) return false;
    theta_old = theta;
    d_soc = alpha_soc * d_soc + d_trial;
  }
  (void)step;
  return false;
}

// dv^T (W + Sigma + delta_w I) dv.
double InteriorPoint::CurvatureAlong(const VectorXd& dv) const {
  double curvature = 0.0;
  for (size_t e = 0; e < hessian_values_.size(); ++e) {
    const int i = hessian_rows_[e], j = hessian_columns_[e];
    curvature += (i == j ? 1.0 : 2.0) * hessian_values_[e] * dv[i] * dv[j];
  }
  const VectorXd sigma = Sigma(it_);
  return curvature + (sigma.array() + options_.primal_regularization + delta_w_)
                         .matrix()
                         .dot(dv.cwiseProduct(dv));
}

// Backtracking on the l1 merit function M = phi_mu + nu ||d||_1 (Nocedal &
// Wright, Numerical Optimization, 2nd ed., eq. 18.36): nu >= (grad phi^T dv
// + 1/2 max(0, dv^T (W + Sigma) dv)) / ((1 - rho) ||d||_1), rho = 0.1, never
// decreasing, so that the directional derivative D = grad phi^T dv - nu
// ||d||_1 is negative; Armijo M(v + alpha dv) <= M(v) + eta_phi alpha D.
// Used when the filter rejects every trial (or always, with
// penalty_line_search). The filter is reset when it succeeds.
bool InteriorPoint::PenaltyLineSearch(const Step& step,
                                      double alpha_max,
                                      double* alpha_out) {
  const double theta = m_ > 0 ? d_.lpNorm<1>() : 0.0;
  const double phi = Barrier(it_.v, f_);
  const double directional = BarrierGradient(it_.v).dot(step.v);
  if (theta > 0.0) {
    const double bound =
        (directional + 0.5 * std::max(0.0, CurvatureAlong(step.v))) /
        (0.9 * theta);
    if (penalty_ < bound) penalty_ = bound + 1e-4 * std::max(1.0, bound);
  }
  const double merit = phi + penalty_ * theta;
  const double derivative = directional - penalty_ * theta;
  double f_trial = 0.0;
  VectorXd d_trial;
  for (double alpha = alpha_max; alpha >= 1e-16 * alpha_max; alpha *= 0.5) {
    const VectorXd v_trial = it_.v + alpha * step.v;
    if (!EvaluateValues(v_trial, &f_trial, &d_trial)) continue;
    const double trial = Barrier(v_trial, f_trial) +
                         penalty_ * (m_ > 0 ? d_trial.lpNorm<1>() : 0.0);
    const double slack = 10.0 * kMachineEpsilon * std::abs(merit);
    if (std::isfinite(trial) &&
        trial - merit - slack <=
            options_.eta_phi * alpha * std::min(derivative, 0.0)) {
      accepted_step_ = step;
      theta_ = theta;
      phi_ = phi;
      Accept(v_trial, f_trial, d_trial, /*f_type=*/true);
      filter_.clear();
      *alpha_out = alpha;
      return true;
    }
  }
  return false;
}

// IPOPT's soft restoration: the full step when E_mu falls by
// soft_restoration_reduction. The derivatives are then those of the new
// point (restored when the step is refused).
bool InteriorPoint::SoftRestoration(const Step& step,
                                    double alpha_max,
                                    double alpha_z) {
  if (++soft_restoration_count_ > options_.max_soft_restoration_steps) {
    return false;
  }
  const Errors before = ComputeErrors(it_, gradient_, d_, mu_);
  Iterate trial = it_;
  trial.v += alpha_max * step.v;
  trial.y += alpha_max * step.y;
  trial.z_lower += alpha_z * step.z_lower;
  trial.z_upper += alpha_z * step.z_upper;
  double f_trial = 0.0;
  VectorXd d_trial;
  const VectorXd saved_gradient = gradient_;
  const std::vector<double> saved_jacobian = jacobian_values_;
  if (EvaluateValues(trial.v, &f_trial, &d_trial) &&
      EvaluateDerivatives(trial.v)) {
    const Errors after = ComputeErrors(trial, gradient_, d_trial, mu_);
    if (after.scaled <= options_.soft_restoration_reduction * before.scaled) {
      it_ = trial;
      SafeguardZ(&it_);
      f_ = f_trial;
      d_ = d_trial;
      filter_.clear();
      return true;
    }
  }
  gradient_ = saved_gradient;
  jacobian_values_ = saved_jacobian;
  return false;
}

// ---- The iteration ----------------------------------------------------------

void InteriorPoint::Run() {
  using Termination = InteriorPointTermination;
  summary_->termination = Termination::kMaxIterations;
  for (int iteration = 0;; ++iteration) {
    const Errors errors = ComputeErrors(it_, gradient_, d_, 0.0);
    const double violation = UnscaledViolation(it_.v, d_);
    if (Converged(errors,
                  options_.tolerance,
                  violation,
                  options_.constraint_violation_tolerance)) {
      summary_->termination = Termination::kConverged;
      break;
    }
    if (options_.acceptable_iterations > 0 &&
        Converged(errors,
                  options_.acceptable_tolerance,
                  violation,
                  options_.acceptable_constraint_violation_tolerance)) {
      if (++acceptable_count_ >= options_.acceptable_iterations) {
        summary_->termination = Termination::kAcceptable;
        break;
      }
    } else {
      acceptable_count_ = 0;
    }
    if (iteration >= options_.max_iterations) break;
    if (options_.stop_requested != nullptr && options_.stop_requested->load()) {
      summary_->termination = Termination::kInterrupted;
      break;
    }
    UpdateBarrier(ComputeErrors(it_, gradient_, d_, mu_));
    if (!EvaluateHessian(it_.v, it_.y)) {
      summary_->termination = Termination::kEvaluationFailed;
      break;
    }
    if (!FactorizeWithInertiaCorrection()) {
      summary_->termination = Termination::kFactorizationFailed;
      break;
    }
    Step step;
    SolveKkt(
        -(BarrierGradient(it_.v) + JacobianTransposeTimes(it_.y)), -d_, &step);
    BoundMultiplierSteps(it_, &step);
    const double alpha_max =
        FractionToBoundary(it_.v, step.v, lower_, upper_, tau_);
    const double alpha_z = FractionToBoundaryZ(it_, step);
    double alpha = alpha_max;
    bool stepped = SearchStep(step, alpha_max, &alpha);
    ++summary_->iterations;
    if (!stepped) {
      if (!SoftRestoration(step, alpha_max, alpha_z)) {
        summary_->termination = Termination::kLineSearchFailed;
        break;
      }
      ++summary_->num_soft_restoration_steps;
      if (options_.verbose) PrintIteration(errors, -alpha_max);
      continue;
    }
    soft_restoration_count_ = 0;
    const double alpha_z_accepted = FractionToBoundaryZ(it_, accepted_step_);
    it_.y += alpha * accepted_step_.y;
    it_.z_lower += alpha_z_accepted * accepted_step_.z_lower;
    it_.z_upper += alpha_z_accepted * accepted_step_.z_upper;
    SafeguardZ(&it_);
    if (!EvaluateDerivatives(it_.v)) {
      summary_->termination = Termination::kEvaluationFailed;
      break;
    }
    ResetMultipliersAfterShortSteps(alpha);
    if (options_.verbose) PrintIteration(errors, alpha);
  }
}

// After multiplier_reset_iterations consecutive steps with alpha <
// multiplier_reset_alpha, y is reset to the least-squares multipliers at the
// current point (or to 0 when those exceed constraint_multiplier_init_max)
// and the filter is cleared: short steps with growing y (and a delta_w
// growing with it) is how the first stage stalls from a poor start.
void InteriorPoint::ResetMultipliersAfterShortSteps(double alpha) {
  if (options_.multiplier_reset_iterations <= 0 || m_ == 0) return;
  short_steps_ = alpha < options_.multiplier_reset_alpha ? short_steps_ + 1 : 0;
  if (short_steps_ < options_.multiplier_reset_iterations) return;
  short_steps_ = 0;
  ++summary_->num_multiplier_resets;
  VectorXd y = VectorXd::Zero(m_);
  LeastSquaresMultipliers(&y);
  it_.y = y;
  filter_.clear();
}

// The step along `step` from the line search (the filter, then the l1 merit
// function); a tiny step (relative to the point) is taken in full, and mu
// falls. The line search's own time (outside evaluations and KKT solves) is
// added to the summary.
bool InteriorPoint::SearchStep(const Step& step,
                               double alpha_max,
                               double* alpha) {
  tiny_step_ = true;
  for (int k = 0; k < nv_ && tiny_step_; ++k) {
    tiny_step_ = std::abs(step.v[k]) <=
                 10.0 * kMachineEpsilon * (1.0 + std::abs(it_.v[k]));
  }
  const double evaluation = summary_->evaluation_time_s;
  const double factorization = summary_->factorization_time_s;
  const auto start = std::chrono::steady_clock::now();
  bool stepped = false;
  *alpha = alpha_max;
  if (tiny_step_) {
    double f_trial = 0.0;
    VectorXd d_trial;
    const VectorXd v_trial = it_.v + alpha_max * step.v;
    stepped = EvaluateValues(v_trial, &f_trial, &d_trial);
    if (stepped) {
      accepted_step_ = step;
      Accept(v_trial, f_trial, d_trial, true);
    }
  } else {
    stepped =
        !options_.penalty_line_search && LineSearch(step, alpha_max, alpha);
    if (!stepped) {
      if (!options_.penalty_line_search) ++summary_->num_penalty_steps;
      stepped = PenaltyLineSearch(step, alpha_max, alpha);
    }
  }
  summary_->line_search_time_s +=
      Seconds(start) - (summary_->evaluation_time_s - evaluation) -
      (summary_->factorization_time_s - factorization);
  return stepped;
}

void InteriorPoint::PrintIteration(const Errors& errors, double alpha) const {
  std::printf(
      "%4d  f %14.7e  theta %8.2e  dual %8.2e  compl %8.2e  mu %8.2e  "
      "delta_w %8.1e  alpha %8.2e\n",
      summary_->iterations,
      f_ / f_scale_,
      m_ > 0 ? d_.lpNorm<1>() : 0.0,
      errors.dual,
      errors.complementarity,
      mu_,
      delta_w_,
      alpha);
}

// The final point in the Nlp's units: y = row_scale y~ / f_scale, z = z~ /
// f_scale (free variables; 0 for fixed ones).
void InteriorPoint::Finish(PrimalDualPoint* solution) {
  ScatterX(it_.v);
  const Errors errors = ComputeErrors(it_, gradient_, d_, 0.0);
  summary_->objective = f_ / f_scale_;
  summary_->constraint_violation = UnscaledViolation(it_.v, d_);
  summary_->dual_infeasibility = errors.dual / f_scale_;
  summary_->complementarity = errors.complementarity / f_scale_;
  summary_->kkt_error = errors.scaled;
  summary_->mu = mu_;
  summary_->factor_nonzeros = kkt_.factor_nonzeros();
  solution->x = x_;
  solution->y.resize(m_);
  for (int r = 0; r < m_; ++r) {
    solution->y[r] = row_scale_[r] * it_.y[r] / f_scale_;
  }
  solution->z_lower.assign(n_, 0.0);
  solution->z_upper.assign(n_, 0.0);
  for (int k = 0; k < nx_; ++k) {
    solution->z_lower[free_[k]] = it_.z_lower[k] / f_scale_;
    solution->z_upper[free_[k]] = it_.z_upper[k] / f_scale_;
  }
  nlp_->FinalizeSolution(x_.data());
}

}  // namespace

bool InteriorPointOptions::IsValid(std::string* error) const {
  const auto fail = [error](const char* what) {
    *error = std::string("Invalid InteriorPointOptions: ") + what;
    return false;
  };
  if (!(tolerance > 0.0)) return fail("tolerance must be > 0");
  if (!(constraint_violation_tolerance > 0.0)) {
    return fail("constraint_violation_tolerance must be > 0");
  }
  if (max_iterations < 0) return fail("max_iterations must be >= 0");
  if (!(mu_init > 0.0)) return fail("mu_init must be > 0");
  if (!(kappa_mu > 0.0 && kappa_mu < 1.0)) {
    return fail("kappa_mu must be in (0, 1)");
  }
  if (!(theta_mu > 1.0 && theta_mu < 2.0)) {
    return fail("theta_mu must be in (1, 2)");
  }
  if (!(tau_min > 0.0 && tau_min < 1.0))
    return fail("tau_min must be in (0, 1)");
  if (!(bound_push > 0.0 && bound_frac > 0.0 && bound_frac <= 0.5)) {
    return fail("bound_push must be > 0 and bound_frac in (0, 0.5]");
  }
  if (!(delta_w_first > 0.0 && kappa_w_plus > 1.0)) {
    return fail("delta_w_first must be > 0 and kappa_w_plus > 1");
  }
  return true;
}

const char* ToString(InteriorPointTermination termination) {
  switch (termination) {
    case InteriorPointTermination::kConverged:
      return "CONVERGED";
    case InteriorPointTermination::kAcceptable:
      return "ACCEPTABLE";
    case InteriorPointTermination::kMaxIterations:
      return "MAX_ITERATIONS";
    case InteriorPointTermination::kLineSearchFailed:
      return "LINE_SEARCH_FAILED";
    case InteriorPointTermination::kFactorizationFailed:
      return "FACTORIZATION_FAILED";
    case InteriorPointTermination::kEvaluationFailed:
      return "EVALUATION_FAILED";
    case InteriorPointTermination::kInterrupted:
      return "INTERRUPTED";
    case InteriorPointTermination::kInvalidInput:
      break;
  }
  return "INVALID_INPUT";
}

std::string InteriorPointSummary::BriefReport() const {
  char line[400];
  std::snprintf(line,
                sizeof(line),
                "interior point: %s, %d iterations, %d factorizations, %d "
                "inertia corrections, f %.8e, violation %.1e, KKT error "
                "%.1e, mu %.1e, %.3f s (evaluation %.3f, Hessian %.3f, "
                "factorization %.3f, line search %.3f)",
                ToString(termination),
                iterations,
                num_factorizations,
                num_inertia_corrections,
                objective,
                constraint_violation,
                kkt_error,
                mu,
                time_s,
                evaluation_time_s,
                hessian_time_s,
                factorization_time_s,
                line_search_time_s);
  return line;
}

void SolveInteriorPoint(const InteriorPointOptions& options,
                        Nlp* nlp,
                        const PrimalDualPoint* warm_start,
                        PrimalDualPoint* solution,
                        InteriorPointSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  *summary = InteriorPointSummary();
  std::string error;
  if (!options.IsValid(&error)) {
    summary->message = error;
    return;
  }
  InteriorPoint solver(options, nlp, summary);
  if (!solver.Setup(&error)) {
    summary->message = error;
    return;
  }
  if (!solver.Initialize(warm_start, &error)) {
    summary->termination = InteriorPointTermination::kEvaluationFailed;
    summary->message = error;
    return;
  }
  solver.Run();
  solver.Finish(solution);
  summary->time_s = Seconds(start);
  summary->message = ToString(summary->termination);
}

}  // namespace ceres_gait
