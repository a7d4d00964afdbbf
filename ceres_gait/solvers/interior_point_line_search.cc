// InteriorPoint (solvers/interior_point_iteration.h): the step length of an
// iteration. The fraction-to-the-boundary rule (eq. 15), the z safeguard
// (eq. 16), the filter line search with its switching, Armijo and
// sufficient-decrease conditions (eqs. 18-22) and second-order corrections
// (section 2.4), the l1-merit backtracking and the soft restoration step
// that replace IPOPT's restoration phase, and the multiplier reset after
// short steps (the formulas: solvers/interior_point.h).
#include <algorithm>
#include <cmath>
#include <limits>

#include "ceres_gait/numerics/seconds_since.h"
#include "ceres_gait/solvers/interior_point_iteration.h"

namespace ceres_gait {
namespace interior_point_internal {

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
      SecondsSince(start) - (summary_->evaluation_time_s - evaluation) -
      (summary_->factorization_time_s - factorization);
  return stepped;
}

}  // namespace interior_point_internal
}  // namespace ceres_gait
