// The residuals of the multiple-shooting reference (shooting/
// multiple_shooting.h). A phase p has a constant set C_p of closed contacts,
// a free duration T_p and M_p shooting intervals of length T_p / M_p; each
// interval j has a node state s = (q, q') [2n] and the torques tau_j,
// tau_j+1 [nu] at its ends, between which the torque is linear (each phase
// has M_p + 1 torque nodes, so torques may jump at events). D [1] is the
// total duration sum_p T_p.
//
// ShootingInterval: one interval's flow map and what its end must match.
// The augmented state (q, q', W) is integrated by `substeps` RK4 steps
// (shooting/runge_kutta.h) of the constrained dynamics of C_p
// (shooting/contact_dynamics.h), with the positive work rate
//   W' = sum_i softplus_delta(tau_i u_i'),  u_i the motor of input i,
// so that the end state e = (q_e, q'_e) and the work W are exact up to the
// integrator's error. Residuals, by the kind of the interval's end:
//   continue    r[0:2n] = s_next - e                  (continuity)
//   transition  r[0:2n] = s_next - (q_e, q'_e+), with q'_e+ the plastic
//               impact of C_p+1 (eqs. 9-10) when a contact closes; then one
//               event row per contact that changes: the gap phi_y,c(q_e) for
//               a touchdown, the normal force lambda_y,c(e; C_p) for a
//               lift-off (the event conditions);
//   periodic    r[0:2n] = e - s_first                  (last interval)
//   mirrored    r = (q_e[j] - Mirror(q_first)[j], j >= 1;
//                    q'_e - Mirror(q'_first);
//                    x_e - x_first - v D;
//                    alpha_L(e) - alpha_R(e))          (half stride)
// Parameter blocks: s [2n], tau_j [nu], tau_j+1 [nu], T_p [1], s_next (or
// s_first) [2n], D [1]. The lift-off force uses tau_j+1.
//
// ShootingNodeConstraints: inequalities g <= 0 at a node: -phi_y of open
// contacts, -lambda_y of closed ones (lambda of the constrained dynamics at
// (s, tau)), and the friction half-planes +-lambda_x - mu lambda_y of closed
// feet with friction. Blocks: s [2n], tau [nu].
//
// ClosedContactState: a node on the ground: phi_y,c(q) = 0 and the
// contact-point velocity (J q')_rows = 0 for each closed contact c (the first
// node of a sequence that starts in stance). Blocks: s [2n].
//
// TotalDuration: D - sum_p T_p = 0. Blocks: D [1], T_0 [1] ... T_P-1 [1].
//
// ShootingWorkCost: the same integration's work W of one interval as the
// cost, 1/2 r^2 = W (cost "positive_work") or W / (v D) (cost
// "cost_of_transport"), r = sqrt(2 (.) + eta); W > 0 (softplus). Blocks:
// s [2n], tau_j [nu], tau_j+1 [nu], T_p [1], D [1].
#ifndef CERES_GAIT_SHOOTING_SHOOTING_RESIDUALS_H_
#define CERES_GAIT_SHOOTING_SHOOTING_RESIDUALS_H_

#include <cmath>
#include <vector>

#include "ceres/autodiff_cost_function.h"
#include "models/eigen_types.h"
#include "models/model_traits.h"
#include "residuals/smooth_functions.h"
#include "shooting/contact_dynamics.h"
#include "shooting/runge_kutta.h"

namespace ceres_gait {

enum class IntervalEnd { kContinue, kTransition, kPeriodic, kMirrored };

struct ShootingIntervalSpec {
  unsigned closed = 0;    // C_p
  double fraction = 1.0;  // interval length / T_p = 1 / M_p
  int substeps = 8;       // RK4 steps per interval
  IntervalEnd end = IntervalEnd::kContinue;
  unsigned next_closed = 0;  // C_p+1 (transition)
  double speed = 0.0;        // v (mirrored)
  int left_angle = -1;       // hip angle indices (mirrored)
  int right_angle = -1;
};

// The flow of one interval: (q, q') after the interval and the positive work
// W over it, by `substeps` RK4 steps of the augmented state. The power is
// softplus_delta(tau u') (the cost), or max(tau u', 0) with `exact_power`
// (the reported work; delta is then unused).
template <typename Model, typename T>
Vec<T, 2 * Model::kNumCoordinates + 1> IntegrateShootingInterval(
    const Model& model,
    const ShootingIntervalSpec& spec,
    const T& delta,
    const T* s,
    const Vec<T, Model::kNumInputs>& tau_start,
    const Vec<T, Model::kNumInputs>& tau_end,
    const T& duration,
    bool exact_power = false) {
  using std::max;
  constexpr int kN = Model::kNumCoordinates;
  using Augmented = Vec<T, 2 * kN + 1>;
  const std::array<int, Model::kNumInputs> motors = Model::MotorCoordinates();
  const T length = duration * T(spec.fraction);
  const auto rate = [&](const T& t, const Augmented& x) {
    const Vec<T, Model::kNumInputs> tau =
        tau_start + (t / length) * (tau_end - tau_start);
    const Vec<T, kN> q = x.template head<kN>();
    const Vec<T, kN> qd = x.template segment<kN>(kN);
    Augmented dx;
    dx.template head<kN>() = qd;
    dx.template segment<kN>(kN) =
        ConstrainedDynamics(model, q, qd, tau, spec.closed).acceleration;
    T power(0.0);
    for (int i = 0; i < Model::kNumInputs; ++i) {
      const T motor_power = tau[i] * qd[motors[i]];
      power +=
          exact_power ? max(motor_power, T(0.0)) : SoftPlus(motor_power, delta);
    }
    dx[2 * kN] = power;
    return dx;
  };
  Augmented x;
  x.template head<2 * kN>() = ConstVecMap<T, 2 * kN>(s);
  x[2 * kN] = T(0.0);
  const T h = length / T(spec.substeps);
  for (int i = 0; i < spec.substeps; ++i) {
    x = RungeKutta4Step<T, 2 * kN + 1>(rate, T(i) * h, x, h);
  }
  return x;
}

template <typename Model>
class ShootingInterval {
 public:
  static constexpr int kN = Model::kNumCoordinates;
  static constexpr int kNu = Model::kNumInputs;
  static constexpr int kC = Model::kNumContacts;

  // `smoothing` points at delta > 0, read at every evaluation.
  ShootingInterval(const Model& model,
                   const ShootingIntervalSpec& spec,
                   const double* smoothing)
      : model_(model), spec_(spec), smoothing_(smoothing) {}

  int num_residuals() const {
    int rows = 2 * kN;
    if (spec_.end == IntervalEnd::kTransition) {
      for (int c = 0; c < kC; ++c) {
        rows += ((spec_.closed ^ spec_.next_closed) >> c) & 1u;
      }
    }
    if (spec_.end == IntervalEnd::kMirrored) rows += 1;
    return rows;
  }

  template <typename T>
  bool operator()(const T* s,
                  const T* tau_start_ptr,
                  const T* tau_end_ptr,
                  const T* duration,
                  const T* s_next,
                  const T* total_duration,
                  T* r) const {
    const Vec<T, kNu> tau_start = ConstVecMap<T, kNu>(tau_start_ptr);
    const Vec<T, kNu> tau = ConstVecMap<T, kNu>(tau_end_ptr);
    const Vec<T, 2 * kN + 1> x = IntegrateShootingInterval(
        model_, spec_, T(*smoothing_), s, tau_start, tau, duration[0]);
    Vec<T, kN> q_end = x.template head<kN>();
    Vec<T, kN> qd_end = x.template segment<kN>(kN);
    int row = 2 * kN;
    switch (spec_.end) {
      case IntervalEnd::kContinue:
        for (int i = 0; i < kN; ++i) {
          r[i] = s_next[i] - q_end[i];
          r[kN + i] = s_next[kN + i] - qd_end[i];
        }
        break;
      case IntervalEnd::kTransition: {
        const unsigned closing = spec_.next_closed & ~spec_.closed;
        const unsigned opening = spec_.closed & ~spec_.next_closed;
        const Vec<T, kC> gaps = model_.ContactGaps(q_end);
        Vec<T, Model::kNumContactForces> lambda;
        if (opening != 0) {
          lambda = ConstrainedDynamics(model_, q_end, qd_end, tau, spec_.closed)
                       .lambda;
        }
        for (int c = 0; c < kC; ++c) {
          if (closing >> c & 1u) r[row++] = gaps[c];
          if (opening >> c & 1u) r[row++] = lambda[Model::NormalForceIndex(c)];
        }
        if (closing != 0) {
          qd_end = ImpactMap(model_, q_end, qd_end, spec_.next_closed).first;
        }
        for (int i = 0; i < kN; ++i) {
          r[i] = s_next[i] - q_end[i];
          r[kN + i] = s_next[kN + i] - qd_end[i];
        }
        break;
      }
      case IntervalEnd::kPeriodic:
        for (int i = 0; i < kN; ++i) {
          r[i] = q_end[i] - s_next[i];
          r[kN + i] = qd_end[i] - s_next[kN + i];
        }
        break;
      case IntervalEnd::kMirrored:
        if constexpr (HasMirror<Model>::value) {
          const Vec<T, kN> q_mirror =
              Model::Mirror(Vec<T, kN>(ConstVecMap<T, kN>(s_next)));
          const Vec<T, kN> qd_mirror =
              Model::Mirror(Vec<T, kN>(ConstVecMap<T, kN>(s_next + kN)));
          r[0] = q_end[0] - s_next[0] - T(spec_.speed) * total_duration[0];
          for (int i = 1; i < kN; ++i) r[i] = q_end[i] - q_mirror[i];
          for (int i = 0; i < kN; ++i) r[kN + i] = qd_end[i] - qd_mirror[i];
          r[row++] = q_end[spec_.left_angle] - q_end[spec_.right_angle];
        } else {
          return false;
        }
        break;
    }
    return true;
  }

  static ceres::CostFunction* Create(const Model& model,
                                     const ShootingIntervalSpec& spec,
                                     const double* smoothing) {
    auto* functor = new ShootingInterval(model, spec, smoothing);
    const int rows = functor->num_residuals();
    return new ceres::AutoDiffCostFunction<ShootingInterval,
                                           ceres::DYNAMIC,
                                           2 * kN,
                                           kNu,
                                           kNu,
                                           1,
                                           2 * kN,
                                           1>(functor, rows);
  }

 private:
  Model model_;
  ShootingIntervalSpec spec_;
  const double* smoothing_;
};

template <typename Model>
class ShootingNodeConstraints {
 public:
  static constexpr int kN = Model::kNumCoordinates;
  static constexpr int kC = Model::kNumContacts;

  ShootingNodeConstraints(const Model& model, unsigned closed, double mu)
      : model_(model), closed_(closed), mu_(mu) {}

  int num_residuals() const {
    int rows = 0;
    for (int c = 0; c < kC; ++c) {
      rows += 1;
      if ((closed_ >> c & 1u) && Model::TangentialForceIndex(c) >= 0) {
        rows += 2;
      }
    }
    return rows;
  }

  template <typename T>
  bool operator()(const T* s, const T* tau, T* g) const {
    const Vec<T, kN> q = ConstVecMap<T, kN>(s);
    const Vec<T, kN> qd = ConstVecMap<T, kN>(s + kN);
    const Vec<T, kC> gaps = model_.ContactGaps(q);
    Vec<T, Model::kNumContactForces> lambda;
    if (closed_ != 0) {
      lambda =
          ConstrainedDynamics(
              model_,
              q,
              qd,
              Vec<T, Model::kNumInputs>(ConstVecMap<T, Model::kNumInputs>(tau)),
              closed_)
              .lambda;
    }
    int row = 0;
    for (int c = 0; c < kC; ++c) {
      if (!(closed_ >> c & 1u)) {
        g[row++] = -gaps[c];
        continue;
      }
      const T normal = lambda[Model::NormalForceIndex(c)];
      g[row++] = -normal;
      const int tangential = Model::TangentialForceIndex(c);
      if (tangential >= 0) {
        g[row++] = lambda[tangential] - T(mu_) * normal;
        g[row++] = -lambda[tangential] - T(mu_) * normal;
      }
    }
    return true;
  }

  static ceres::CostFunction* Create(const Model& model,
                                     unsigned closed,
                                     double mu) {
    auto* functor = new ShootingNodeConstraints(model, closed, mu);
    const int rows = functor->num_residuals();
    return new ceres::AutoDiffCostFunction<ShootingNodeConstraints,
                                           ceres::DYNAMIC,
                                           2 * kN,
                                           Model::kNumInputs>(functor, rows);
  }

 private:
  Model model_;
  unsigned closed_;
  double mu_;
};

template <typename Model>
class ClosedContactState {
 public:
  static constexpr int kN = Model::kNumCoordinates;

  ClosedContactState(const Model& model, unsigned closed)
      : model_(model), rows_(ClosedForceRows<Model>(closed)), closed_(closed) {}

  int num_residuals() const {
    int contacts = 0;
    for (int c = 0; c < Model::kNumContacts; ++c) contacts += closed_ >> c & 1u;
    return contacts + static_cast<int>(rows_.size());
  }

  template <typename T>
  bool operator()(const T* s, T* r) const {
    const Vec<T, kN> q = ConstVecMap<T, kN>(s);
    const Vec<T, kN> qd = ConstVecMap<T, kN>(s + kN);
    const Vec<T, Model::kNumContacts> gaps = model_.ContactGaps(q);
    // Evaluated here: an auto product would refer to the temporary Jacobian.
    const Vec<T, Model::kNumContactForces> velocity =
        model_.ContactJacobian(q) * qd;
    int row = 0;
    for (int c = 0; c < Model::kNumContacts; ++c) {
      if (closed_ >> c & 1u) r[row++] = gaps[c];
    }
    for (int force_row : rows_) r[row++] = velocity[force_row];
    return true;
  }

  static ceres::CostFunction* Create(const Model& model, unsigned closed) {
    auto* functor = new ClosedContactState(model, closed);
    const int rows = functor->num_residuals();
    return new ceres::AutoDiffCostFunction<ClosedContactState,
                                           ceres::DYNAMIC,
                                           2 * kN>(functor, rows);
  }

 private:
  Model model_;
  std::vector<int> rows_;
  unsigned closed_;
};

template <typename Model>
class ShootingWorkCost {
 public:
  static constexpr int kN = Model::kNumCoordinates;

  // speed > 0: cost of transport W / (v D); speed 0: the work W itself.
  ShootingWorkCost(const Model& model,
                   const ShootingIntervalSpec& spec,
                   const double* smoothing,
                   double speed,
                   double regularization = 1e-10)
      : model_(model),
        spec_(spec),
        smoothing_(smoothing),
        speed_(speed),
        regularization_(regularization) {}

  template <typename T>
  bool operator()(const T* s,
                  const T* tau_start,
                  const T* tau_end,
                  const T* duration,
                  const T* total_duration,
                  T* r) const {
    using std::sqrt;
    using Inputs = Vec<T, Model::kNumInputs>;
    const T work = IntegrateShootingInterval(
        model_,
        spec_,
        T(*smoothing_),
        s,
        Inputs(ConstVecMap<T, Model::kNumInputs>(tau_start)),
        Inputs(ConstVecMap<T, Model::kNumInputs>(tau_end)),
        duration[0])[2 * kN];
    const T value =
        speed_ > 0.0 ? work / (T(speed_) * total_duration[0]) : work;
    r[0] = sqrt(T(2.0) * value + T(regularization_));
    return true;
  }

  static ceres::CostFunction* Create(const Model& model,
                                     const ShootingIntervalSpec& spec,
                                     const double* smoothing,
                                     double speed) {
    return new ceres::AutoDiffCostFunction<ShootingWorkCost,
                                           1,
                                           2 * kN,
                                           Model::kNumInputs,
                                           Model::kNumInputs,
                                           1,
                                           1>(
        new ShootingWorkCost(model, spec, smoothing, speed));
  }

 private:
  Model model_;
  ShootingIntervalSpec spec_;
  const double* smoothing_;
  double speed_;
  double regularization_;
};

// TotalDuration: r = D - sum_p T_p. Blocks: D [1], T_0 [1], ..., T_P-1 [1].
class TotalDuration final : public ceres::CostFunction {
 public:
  explicit TotalDuration(int num_phases) {
    set_num_residuals(1);
    for (int p = 0; p <= num_phases; ++p) {
      mutable_parameter_block_sizes()->push_back(1);
    }
  }
  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    const int blocks = static_cast<int>(parameter_block_sizes().size());
    residuals[0] = parameters[0][0];
    for (int p = 1; p < blocks; ++p) residuals[0] -= parameters[p][0];
    if (jacobians != nullptr) {
      for (int p = 0; p < blocks; ++p) {
        if (jacobians[p] != nullptr) jacobians[p][0] = p == 0 ? 1.0 : -1.0;
      }
    }
    return true;
  }
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_SHOOTING_SHOOTING_RESIDUALS_H_
