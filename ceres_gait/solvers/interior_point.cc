// SolveInteriorPoint (ceres_gait/solvers/interior_point.h): the primal-dual
// interior-point iteration on the slack-extended, scaled problem in v =
// (x_free, s). All vectors of the iteration are in v-space and scaled units;
// the Nlp's units appear only in Setup, the convergence test and Finish.
// The step's length (fraction to the boundary, filter, second-order
// corrections, the l1 merit and soft restoration) is in
// interior_point_line_search.cc.
#include "ceres_gait/solvers/interior_point.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <utility>

#include "Eigen/Core"
#include "ceres_gait/numerics/seconds_since.h"
#include "ceres_gait/solvers/interior_point_iteration.h"
#include "ceres_gait/solvers/kkt_system.h"

namespace ceres_gait {
namespace interior_point_internal {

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
  std::vector<bool> bounded(nv_);
  for (int k = 0; k < nv_; ++k) bounded[k] = has_lower_[k] || has_upper_[k];
  kkt_.Analyze(nv_,
               m_,
               hessian_rows_,
               hessian_columns_,
               jacobian_rows_,
               jacobian_columns_,
               options_.kkt_ordering,
               bounded);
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
  for (int k = 0; k < nx_; ++k) {
    if (has_lower_[k]) lower_[k] = RelaxedBound(lower_[k], -1.0);
    if (has_upper_[k]) upper_[k] = RelaxedBound(upper_[k], 1.0);
  }
  ScaleSlackBounds();
  return true;
}

// The rows' offsets (equalities: row_scale l) and the slacks' bounds, the
// rows' bounds scaled and relaxed, from row_lower_, row_upper_.
void InteriorPoint::ScaleSlackBounds() {
  row_offset_ = VectorXd::Zero(m_);
  for (int r = 0; r < m_; ++r) {
    if (slack_of_row_[r] < 0) row_offset_[r] = row_scale_[r] * row_lower_[r];
  }
  for (int k = 0; k < ns_; ++k) {
    const int r = slack_row_[k];
    if (has_lower_[nx_ + k]) {
      lower_[nx_ + k] = RelaxedBound(row_scale_[r] * row_lower_[r], -1.0);
    }
    if (has_upper_[nx_ + k]) {
      upper_[nx_ + k] = RelaxedBound(row_scale_[r] * row_upper_[r], 1.0);
    }
  }
}

// A bound moved outwards (direction -1 for a lower, +1 for an upper bound)
// by bound_relax_factor max(1, |bound|).
double InteriorPoint::RelaxedBound(double bound, double direction) const {
  return bound + direction * options_.bound_relax_factor *
                     std::max(1.0, std::abs(bound));
}

// row_lower_, row_upper_ from the Nlp (its variable bounds stay as read).
void InteriorPoint::ReadRowBounds() {
  std::vector<double> x_lower(n_), x_upper(n_);
  nlp_->Bounds(
      x_lower.data(), x_upper.data(), row_lower_.data(), row_upper_.data());
}

// Nlp::BarrierChanged at the current mu; when the row bounds moved, the
// slacks' bounds follow, the slacks are pushed into them and d is
// re-evaluated. False when the Nlp cannot be evaluated there.
bool InteriorPoint::FollowBarrier() {
  if (!nlp_->BarrierChanged(mu_)) return true;
  ReadRowBounds();
  ScaleSlackBounds();
  VectorXd slacks = it_.v;
  PushIntoBounds(options_.bound_push, options_.bound_frac, &slacks);
  it_.v.tail(ns_) = slacks.tail(ns_);
  if (!EvaluateValues(it_.v, &f_, &d_)) return false;
  theta_ = m_ > 0 ? d_.lpNorm<1>() : 0.0;
  theta_max_ = std::max(theta_max_, 1e4 * std::max(1.0, theta_));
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
  if (nlp_->BarrierChanged(options_.mu_init)) ReadRowBounds();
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

// Eq. (7): while E_mu <= kappa_epsilon mu, decrease mu and reset the filter;
// row bounds that follow mu (Nlp::BarrierChanged) move with it. False when
// the Nlp cannot be evaluated at the moved slacks.
bool InteriorPoint::UpdateBarrier(const Errors& errors) {
  const double mu_min = options_.tolerance / 10.0;
  Errors current = errors;
  while ((current.scaled <= options_.kappa_epsilon * mu_ || tiny_step_) &&
         mu_ > mu_min) {
    if (mu_ <= options_.barrier_target &&
        current.scaled <= options_.kappa_epsilon * mu_) {
      barrier_target_reached_ = true;
      return true;
    }
    const double mu = std::max(
        mu_min,
        std::min(options_.kappa_mu * mu_, std::pow(mu_, options_.theta_mu)));
    tiny_step_ = false;
    if (mu == mu_) break;
    mu_ = mu;
    tau_ = std::max(options_.tau_min, 1.0 - mu_);
    filter_.clear();
    if (!FollowBarrier()) return false;
    current = ComputeErrors(it_, gradient_, d_, mu_);
  }
  return true;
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

// ---- The filter line search -------------------------------------------------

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
    if (!UpdateBarrier(ComputeErrors(it_, gradient_, d_, mu_))) {
      summary_->termination = Termination::kEvaluationFailed;
      break;
    }
    if (barrier_target_reached_) {
      summary_->termination = Termination::kBarrierTargetReached;
      break;
    }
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

}  // namespace interior_point_internal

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
  if (!(barrier_target >= 0.0)) return fail("barrier_target must be >= 0");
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
    case InteriorPointTermination::kBarrierTargetReached:
      return "BARRIER_TARGET_REACHED";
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
  interior_point_internal::InteriorPoint solver(options, nlp, summary);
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
  summary->time_s = SecondsSince(start);
  summary->message = ToString(summary->termination);
}

}  // namespace ceres_gait
