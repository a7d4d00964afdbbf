// The residuals of the multiple-shooting reference (shooting/
// multiple_shooting.h). A phase p has a constant set C_p of closed contacts,
// a free duration T_p and M_p shooting intervals of length T_p / M_p (or
// graded: ceres_gait/shooting/node_spacing.h); each interval j has a node state
// s = (q, q') [2n] and the torques tau_j, tau_j+1 [nu] at its ends, between
// which the torque is linear (each phase has M_p + 1 torque nodes, so torques
// may jump at events). D [1] is the total duration sum_p T_p.
//
// FlowResidual: the base of the three residuals of an interval that share
// its flow (ShootingFlow, integrated once per evaluation): the constraint,
// the work cost and the impulse condition.
//
// ShootingInterval: one interval's flow map and what its end must match.
// The augmented state (q, q', W) is integrated by `substeps` RK4 steps
// (ceres_gait/numerics/runge_kutta.h) of the constrained dynamics of C_p
// (ceres_gait/models/contact_dynamics.h), with the positive work rate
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
// ShootingImpactImpulse: inequalities g <= 0 at a touchdown, one per foot
// that is closed before and after it: g = -Lambda_y,c, the normal impulse of
// the plastic impact (eqs. 9-10) at the interval's end e (before the impact)
// on a foot that was already down. A negative impulse would pull that foot
// onto the ground; the event-driven simulation releases it instead, so the
// prescribed sequence would not be what the dynamics does. And one per foot
// that the touchdown releases (closed before, open after: a swap L -> R):
// g = +Lambda_y,c of the impact with that foot kept closed as well. The
// simulation releases a foot only when that impulse would pull (and the
// plastic impact's complementarity has one solution), so a positive one
// means the foot stays down. Blocks: s [2n], tau_j [nu], tau_j+1 [nu],
// T_p [1] (the interval's flow, shared).
//
// ShootingIntervalInterior: inequalities g <= 0 between an interval's ends,
// from the same flow (ShootingOptions::interior_clearance): g = -phi_y,c
// after each RK4 step but the last, for each open contact c. The nodes alone
// let a swing foot dip below the ground between them. Blocks: s [2n], tau_j
// [nu], tau_j+1 [nu], T_p [1].
//
// ShootingEndContacts: the contact conditions at a phase's end state, before
// its impact or lift-off, with the end torque, that neither the nodes nor
// the event rows hold (ShootingOptions::end_contact_constraints): the
// normal-force and friction inequalities of the feet that stay closed, and
// lambda_x = 0 for a foot that lifts off. Blocks: as the interval's flow.
//
// TotalDuration: D - sum_p T_p = 0. Blocks: D [1], T_0 [1] ... T_P-1 [1].
//
// EqualDurations: T_a - T_b = 0 (ShootingOptions::time_gauge).
// Blocks: T_a [1], T_b [1].
//
// ShootingWorkCost: the same integration's work W of one interval as the
// cost, 1/2 r^2 = W (cost "positive_work") or W / (v D) (cost
// "cost_of_transport"), r = sqrt(2 (.) + eta); W > 0 (softplus). With the
// spec's work_terms, one residual per term w_l of W's RK4 quadrature (per
// step, stage and input: W = sum_l w_l), r_l = sqrt(2 w_l scale + eta):
// the same objective, and Gauss-Newton's model J^T J then holds the
// curvature of each smoothed power across its kink
// (c / (8 delta ln 2) grad P grad P^T at P = 0 for a term c softplus_delta(P),
// against the exact c / (4 delta)), where the one residual per interval
// gives a single rank-one term. Blocks: s [2n], tau_j [nu], tau_j+1 [nu],
// T_p [1], D [1].
#ifndef CERES_GAIT_RESIDUALS_SHOOTING_RESIDUALS_H_
#define CERES_GAIT_RESIDUALS_SHOOTING_RESIDUALS_H_

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <memory>
#include <mutex>
#include <vector>

#include "ceres/autodiff_cost_function.h"
#include "ceres/cost_function.h"
#include "ceres/jet.h"
#include "ceres/sized_cost_function.h"
#include "ceres_gait/models/contact_dynamics.h"
#include "ceres_gait/models/model_traits.h"
#include "ceres_gait/numerics/eigen_types.h"
#include "ceres_gait/numerics/runge_kutta.h"
#include "ceres_gait/numerics/smooth_functions.h"

namespace ceres_gait {

enum class IntervalEnd { kContinue, kTransition, kPeriodic, kMirrored };

struct ShootingIntervalSpec {
  unsigned closed = 0;    // C_p
  double fraction = 1.0;  // interval length / T_p (1 / M_p when uniform)
  int substeps = 8;       // RK4 steps per interval
  // Whether the flow also records the gaps of the open contacts after every
  // RK4 step but the last (clearance between the nodes; NumInteriorGaps).
  bool interior_gaps = false;
  // Whether the flow also records the terms of W's RK4 quadrature
  // (NumWorkTerms), and the work cost has one residual per term.
  bool work_terms = false;
  IntervalEnd end = IntervalEnd::kContinue;
  unsigned next_closed = 0;  // C_p+1 (transition)
  double speed = 0.0;        // v (mirrored)
  int left_angle = -1;       // hip angle indices (mirrored; -1: no row)
  int right_angle = -1;
};

// The number of interior gaps an interval's flow records: phi_y of each open
// contact after each RK4 step but the last (spec.interior_gaps; the last
// step ends on the next node, which has conditions of its own).
template <typename Model>
int NumInteriorGaps(const ShootingIntervalSpec& spec) {
  if (!spec.interior_gaps) return 0;
  int open = 0;
  for (int c = 0; c < Model::kNumContacts; ++c) {
    open += !(spec.closed >> c & 1u);
  }
  return open * (spec.substeps - 1);
}

// The number of terms of W's RK4 quadrature an interval's flow records:
// per step, stage (k1 ... k4) and input (spec.work_terms).
template <typename Model>
int NumWorkTerms(const ShootingIntervalSpec& spec) {
  return spec.work_terms ? spec.substeps * 4 * Model::kNumInputs : 0;
}

// The flow of one interval: (q, q') after the interval and the positive work
// W over it, by `substeps` RK4 steps of the augmented state. The power is
// softplus_delta(tau u') (the cost), or max(tau u', 0) with `exact_power`
// (the reported work; delta is then unused). With `interior`, the interior
// gaps the spec asks for are appended to it (NumInteriorGaps). With
// `work_terms`, the terms of W's quadrature are appended to it, per step i,
// stage k and input m: (h / 6) b_k power_m(stage k of step i), b = (1, 2, 2,
// 1), whose sum is W (NumWorkTerms).
template <typename Model, typename T>
Vec<T, 2 * Model::kNumCoordinates + 1> IntegrateShootingInterval(
    const Model& model,
    const ShootingIntervalSpec& spec,
    const T& delta,
    const T* s,
    const Vec<T, Model::kNumInputs>& tau_start,
    const Vec<T, Model::kNumInputs>& tau_end,
    const T& duration,
    bool exact_power = false,
    std::vector<T>* interior = nullptr,
    std::vector<T>* work_terms = nullptr) {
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
      const T positive =
          exact_power ? max(motor_power, T(0.0)) : SoftPlus(motor_power, delta);
      if (work_terms != nullptr) work_terms->push_back(positive);
      power += positive;
    }
    dx[2 * kN] = power;
    return dx;
  };
  Augmented x;
  x.template head<2 * kN>() = ConstVecMap<T, 2 * kN>(s);
  x[2 * kN] = T(0.0);
  const T h = length / T(spec.substeps);
  constexpr int kStageTerms = 4 * Model::kNumInputs;
  const double stage_weights[4] = {1.0, 2.0, 2.0, 1.0};
  for (int i = 0; i < spec.substeps; ++i) {
    x = RungeKutta4Step<T, 2 * kN + 1>(rate, T(i) * h, x, h);
    if (work_terms != nullptr) {
      // The four rate evaluations of this step pushed their powers in order.
      T* step_terms = work_terms->data() + work_terms->size() - kStageTerms;
      for (int l = 0; l < kStageTerms; ++l) {
        step_terms[l] *= h * T(stage_weights[l / Model::kNumInputs] / 6.0);
      }
    }
    if (interior != nullptr && spec.interior_gaps && i + 1 < spec.substeps) {
      const Vec<T, Model::kNumContacts> phi =
          model.ContactGaps(Vec<T, kN>(x.template head<kN>()));
      for (int c = 0; c < Model::kNumContacts; ++c) {
        if (!(spec.closed >> c & 1u)) interior->push_back(phi[c]);
      }
    }
  }
  return x;
}

// The flow of one interval with its derivatives with respect to the
// parameters it depends on, p = (s [2n], tau_start [nu], tau_end [nu],
// T_p [1]), and the outputs the spec asks for with theirs: the interior gaps
// (NumInteriorGaps), then the work terms (NumWorkTerms;
// IntegrateShootingInterval). Shared by the
// residuals of an interval: the last evaluation, with and without
// derivatives, is kept, keyed by p and delta, so that the blocks integrate
// the interval once per evaluation of the problem. Thread-safe (Ceres may
// evaluate the blocks on different threads: the second waits and reuses).
template <typename Model>
class ShootingFlow {
 public:
  static constexpr int kN = Model::kNumCoordinates;
  static constexpr int kNu = Model::kNumInputs;
  static constexpr int kStates = 2 * kN + 1;            // (q, q', W)
  static constexpr int kInputs = 2 * kN + 2 * kNu + 1;  // p
  using Jacobian = Eigen::Matrix<double, kStates, kInputs, Eigen::RowMajor>;
  using OutputJacobian =
      Eigen::Matrix<double, Eigen::Dynamic, kInputs, Eigen::RowMajor>;

  ShootingFlow(const Model& model, const ShootingIntervalSpec& spec)
      : model_(model),
        spec_(spec),
        num_gaps_(NumInteriorGaps<Model>(spec)),
        num_outputs_(num_gaps_ + NumWorkTerms<Model>(spec)) {}

  const ShootingIntervalSpec& spec() const { return spec_; }
  const Model& model() const { return model_; }

  // x = (q_e, q'_e, W) at p; with `jacobian`, also dx/dp; with `outputs`
  // (and `output_jacobian`), the interior gaps and the work terms (and their
  // dp).
  void Evaluate(const double* s,
                const double* tau_start,
                const double* tau_end,
                double duration,
                double delta,
                Vec<double, kStates>* x,
                Jacobian* jacobian,
                Eigen::VectorXd* outputs = nullptr,
                OutputJacobian* output_jacobian = nullptr) {
    Key key;
    std::copy(s, s + 2 * kN, key.begin());
    std::copy(tau_start, tau_start + kNu, key.begin() + 2 * kN);
    std::copy(tau_end, tau_end + kNu, key.begin() + 2 * kN + kNu);
    key[kInputs - 1] = duration;
    key[kInputs] = delta;
    std::lock_guard<std::mutex> lock(mutex_);
    if (jacobian == nullptr) {
      if (!(values_cached_ && key == values_key_)) {
        std::vector<double> recorded;
        values_ = Integrate<double>(
            s, tau_start, tau_end, duration, delta, &recorded);
        values_outputs_ = Eigen::Map<const Eigen::VectorXd>(
            recorded.data(), static_cast<int>(recorded.size()));
        values_key_ = key;
        values_cached_ = true;
      }
      *x = values_;
      if (outputs != nullptr) *outputs = values_outputs_;
      return;
    }
    if (!(cached_ && key == key_)) {
      using J = ceres::Jet<double, kInputs>;
      std::array<J, kInputs> p;
      for (int i = 0; i < kInputs; ++i) p[i] = J(key[i], i);
      std::vector<J> recorded;
      const Vec<J, kStates> flow = Integrate<J>(p.data(),
                                                p.data() + 2 * kN,
                                                p.data() + 2 * kN + kNu,
                                                p[kInputs - 1],
                                                J(delta),
                                                &recorded);
      for (int i = 0; i < kStates; ++i) {
        value_[i] = flow[i].a;
        jacobian_.row(i) = flow[i].v.transpose();
      }
      outputs_.resize(num_outputs_);
      output_jacobian_.resize(num_outputs_, kInputs);
      for (int i = 0; i < num_outputs_; ++i) {
        outputs_[i] = recorded[i].a;
        output_jacobian_.row(i) = recorded[i].v.transpose();
      }
      key_ = key;
      cached_ = true;
    }
    *x = value_;
    *jacobian = jacobian_;
    if (outputs != nullptr) *outputs = outputs_;
    if (output_jacobian != nullptr) *output_jacobian = output_jacobian_;
  }

 private:
  using Key = std::array<double, kInputs + 1>;

  // The flow, with the outputs (gaps, then work terms) in *recorded.
  template <typename T>
  Vec<T, kStates> Integrate(const T* s,
                            const T* tau_start,
                            const T* tau_end,
                            const T& duration,
                            const T& delta,
                            std::vector<T>* recorded) const {
    recorded->reserve(num_outputs_);
    std::vector<T> work_terms;
    const Vec<T, kStates> x =
        IntegrateShootingInterval(model_,
                                  spec_,
                                  delta,
                                  s,
                                  Vec<T, kNu>(ConstVecMap<T, kNu>(tau_start)),
                                  Vec<T, kNu>(ConstVecMap<T, kNu>(tau_end)),
                                  duration,
                                  /*exact_power=*/false,
                                  num_gaps_ > 0 ? recorded : nullptr,
                                  spec_.work_terms ? &work_terms : nullptr);
    recorded->insert(recorded->end(), work_terms.begin(), work_terms.end());
    return x;
  }

  Model model_;
  ShootingIntervalSpec spec_;
  int num_gaps_;
  int num_outputs_;
  std::mutex mutex_;
  // The last evaluation with derivatives.
  bool cached_ = false;
  Key key_;
  Vec<double, kStates> value_;
  Jacobian jacobian_;
  Eigen::VectorXd outputs_;
  OutputJacobian output_jacobian_;
  // The last evaluation without.
  bool values_cached_ = false;
  Key values_key_;
  Vec<double, kStates> values_;
  Eigen::VectorXd values_outputs_;
};

// The base of the residuals that share an interval's flow (its constraint,
// its work cost, its impulse condition): parameter blocks 0-3 are the flow's
// inputs p = (s, tau_start, tau_end, T_p), then the residual's own blocks.
template <typename Model>
class FlowResidual : public ceres::CostFunction {
 public:
  using Flow = ShootingFlow<Model>;
  using FlowDerivative =
      Eigen::Matrix<double, Eigen::Dynamic, Flow::kInputs, Eigen::RowMajor>;

 protected:
  // `smoothing` points at delta > 0 (the flow's work rate), read at every
  // evaluation.
  FlowResidual(std::shared_ptr<Flow> flow,
               const double* smoothing,
               int num_residuals,
               std::initializer_list<int> own_blocks)
      : flow_(std::move(flow)), smoothing_(smoothing) {
    set_num_residuals(num_residuals);
    constexpr int kN = Model::kNumCoordinates;
    constexpr int kNu = Model::kNumInputs;
    for (int size : {2 * kN, kNu, kNu, 1}) {
      mutable_parameter_block_sizes()->push_back(size);
    }
    for (int size : own_blocks) {
      mutable_parameter_block_sizes()->push_back(size);
    }
  }

  // The flow x = (q_e, q'_e, W) at the parameters, with dx/dp when any
  // Jacobian is requested, and the flow's outputs (with theirs) when
  // `outputs` is given; returns whether a Jacobian is requested.
  bool EvaluateFlow(
      double const* const* parameters,
      double** jacobians,
      Vec<double, Flow::kStates>* x,
      typename Flow::Jacobian* flow_jacobian,
      Eigen::VectorXd* outputs = nullptr,
      typename Flow::OutputJacobian* output_jacobian = nullptr) const {
    const int blocks = static_cast<int>(parameter_block_sizes().size());
    const bool any_jacobian =
        jacobians != nullptr &&
        std::any_of(jacobians, jacobians + blocks, [](double* j) {
          return j != nullptr;
        });
    flow_->Evaluate(parameters[0],
                    parameters[1],
                    parameters[2],
                    parameters[3][0],
                    *smoothing_,
                    x,
                    any_jacobian ? flow_jacobian : nullptr,
                    outputs,
                    any_jacobian ? output_jacobian : nullptr);
    return any_jacobian;
  }

  // Writes dr/dp [rows x (2n + 2 nu + 1)] into the requested Jacobians of
  // blocks 0-3.
  void WriteFlowJacobians(const FlowDerivative& d_p, double** jacobians) const {
    int column = 0;
    for (int block = 0; block < 4; ++block) {
      const int size = parameter_block_sizes()[block];
      if (jacobians[block] != nullptr) {
        Eigen::Map<Eigen::Matrix<double,
                                 Eigen::Dynamic,
                                 Eigen::Dynamic,
                                 Eigen::RowMajor>>(
            jacobians[block], d_p.rows(), size) = d_p.middleCols(column, size);
      }
      column += size;
    }
  }

  const Flow& flow() const { return *flow_; }

 private:
  std::shared_ptr<Flow> flow_;
  const double* smoothing_;
};

// Whether the n values are all finite (a residual block's return value).
inline bool AllFinite(const double* values, int n) {
  return std::all_of(
      values, values + n, [](double value) { return std::isfinite(value); });
}

// The residuals of an interval's end (see the file comment) from the flow
// x = (q_e, q'_e, W), the end torque, the next (or first) node and D.
template <typename Model, typename T>
void ShootingEndResiduals(const Model& model,
                          const ShootingIntervalSpec& spec,
                          const Vec<T, 2 * Model::kNumCoordinates + 1>& x,
                          const Vec<T, Model::kNumInputs>& tau,
                          const T* s_next,
                          const T* total_duration,
                          T* r) {
  constexpr int kN = Model::kNumCoordinates;
  constexpr int kC = Model::kNumContacts;
  Vec<T, kN> q_end = x.template head<kN>();
  Vec<T, kN> qd_end = x.template segment<kN>(kN);
  int row = 2 * kN;
  switch (spec.end) {
    case IntervalEnd::kContinue:
      for (int i = 0; i < kN; ++i) {
        r[i] = s_next[i] - q_end[i];
        r[kN + i] = s_next[kN + i] - qd_end[i];
      }
      break;
    case IntervalEnd::kTransition: {
      const unsigned closing = spec.next_closed & ~spec.closed;
      const unsigned opening = spec.closed & ~spec.next_closed;
      const Vec<T, kC> gaps = model.ContactGaps(q_end);
      Vec<T, Model::kNumContactForces> lambda =
          Vec<T, Model::kNumContactForces>::Zero();
      if (opening != 0) {
        lambda =
            ConstrainedDynamics(model, q_end, qd_end, tau, spec.closed).lambda;
      }
      for (int c = 0; c < kC; ++c) {
        if (closing >> c & 1u) r[row++] = gaps[c];
        if (opening >> c & 1u) r[row++] = lambda[Model::NormalForceIndex(c)];
      }
      if (closing != 0) {
        qd_end = ImpactMap(model, q_end, qd_end, spec.next_closed).first;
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
        r[0] = q_end[0] - s_next[0] - T(spec.speed) * total_duration[0];
        for (int i = 1; i < kN; ++i) r[i] = q_end[i] - q_mirror[i];
        for (int i = 0; i < kN; ++i) r[kN + i] = qd_end[i] - qd_mirror[i];
        if (spec.left_angle >= 0) {
          r[row++] = q_end[spec.left_angle] - q_end[spec.right_angle];
        }
      }
      break;
  }
}

// One interval's constraint rows. The flow is differentiated with Jets over
// the 2n + 2 nu + 1 parameters it depends on (not over all blocks: a Jet
// over the next node and D as well made the interval 3x slower); the end
// rows are then differentiated once more over (x, tau_end) and, apart, over
// (s_next, D), on which they depend directly.
template <typename Model>
class ShootingInterval final : public FlowResidual<Model> {
 public:
  static constexpr int kN = Model::kNumCoordinates;
  static constexpr int kNu = Model::kNumInputs;
  static constexpr int kC = Model::kNumContacts;
  using Flow = ShootingFlow<Model>;
  using Base = FlowResidual<Model>;

  // Own blocks: s_next (or s_first) [2n], D [1].
  ShootingInterval(std::shared_ptr<Flow> flow, const double* smoothing)
      : Base(flow, smoothing, Rows(flow->spec()), {2 * kN, 1}) {}

  static int Rows(const ShootingIntervalSpec& spec) {
    int rows = 2 * kN;
    if (spec.end == IntervalEnd::kTransition) {
      for (int c = 0; c < kC; ++c) {
        rows += ((spec.closed ^ spec.next_closed) >> c) & 1u;
      }
    }
    if (spec.end == IntervalEnd::kMirrored && spec.left_angle >= 0) rows += 1;
    return rows;
  }

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    constexpr int kStates = Flow::kStates;
    const int rows = this->num_residuals();
    const Flow& flow = this->flow();
    Vec<double, Flow::kStates> x;
    typename Flow::Jacobian flow_jacobian;
    const bool any_jacobian =
        this->EvaluateFlow(parameters, jacobians, &x, &flow_jacobian);
    const Vec<double, kNu> tau = ConstVecMap<double, kNu>(parameters[2]);
    if (!any_jacobian) {
      ShootingEndResiduals(flow.model(),
                           flow.spec(),
                           x,
                           tau,
                           parameters[4],
                           parameters[5],
                           residuals);
      return AllFinite(residuals, rows);
    }
    // d r / d (x, tau_end), with s_next and D held.
    {
      using J = ceres::Jet<double, kStates + kNu>;
      Vec<J, kStates> xj;
      for (int i = 0; i < kStates; ++i) xj[i] = J(x[i], i);
      Vec<J, kNu> tauj;
      for (int i = 0; i < kNu; ++i) tauj[i] = J(tau[i], kStates + i);
      std::array<J, 2 * kN + 1> held;
      for (int i = 0; i < 2 * kN; ++i) held[i] = J(parameters[4][i]);
      held[2 * kN] = J(parameters[5][0]);
      std::vector<J> r(rows);
      ShootingEndResiduals(flow.model(),
                           flow.spec(),
                           xj,
                           tauj,
                           held.data(),
                           held.data() + 2 * kN,
                           r.data());
      Eigen::Matrix<double, Eigen::Dynamic, kStates + kNu, Eigen::RowMajor> end(
          rows, kStates + kNu);
      for (int i = 0; i < rows; ++i) {
        residuals[i] = r[i].a;
        end.row(i) = r[i].v.transpose();
      }
      // Chain rule into the blocks s, tau_start, tau_end, T; tau_end also
      // enters directly.
      this->WriteFlowJacobians(end.template leftCols<kStates>() * flow_jacobian,
                               jacobians);
      if (jacobians[2] != nullptr) {
        Eigen::Map<Eigen::Matrix<double,
                                 Eigen::Dynamic,
                                 Eigen::Dynamic,
                                 Eigen::RowMajor>>(jacobians[2], rows, kNu) +=
            end.template rightCols<kNu>();
      }
    }
    // d r / d (s_next, D), with x and tau_end held.
    if (jacobians[4] != nullptr || jacobians[5] != nullptr) {
      using J = ceres::Jet<double, 2 * kN + 1>;
      Vec<J, kStates> xj;
      for (int i = 0; i < kStates; ++i) xj[i] = J(x[i]);
      Vec<J, kNu> tauj;
      for (int i = 0; i < kNu; ++i) tauj[i] = J(tau[i]);
      std::array<J, 2 * kN + 1> free;
      for (int i = 0; i < 2 * kN; ++i) free[i] = J(parameters[4][i], i);
      free[2 * kN] = J(parameters[5][0], 2 * kN);
      std::vector<J> r(rows);
      ShootingEndResiduals(flow.model(),
                           flow.spec(),
                           xj,
                           tauj,
                           free.data(),
                           free.data() + 2 * kN,
                           r.data());
      for (int i = 0; i < rows; ++i) {
        if (jacobians[4] != nullptr) {
          for (int k = 0; k < 2 * kN; ++k) {
            jacobians[4][i * 2 * kN + k] = r[i].v[k];
          }
        }
        if (jacobians[5] != nullptr) jacobians[5][i] = r[i].v[2 * kN];
      }
    }
    return AllFinite(residuals, rows);
  }

  static ceres::CostFunction* Create(const Model& model,
                                     const ShootingIntervalSpec& spec,
                                     const double* smoothing,
                                     std::shared_ptr<Flow> flow = nullptr) {
    if (flow == nullptr) flow = std::make_shared<Flow>(model, spec);
    return new ShootingInterval(std::move(flow), smoothing);
  }
};

// The inequalities of a closed foot c, g <= 0: -lambda_y and, with
// friction, the half-planes +-lambda_x - mu lambda_y. Written from g[0];
// returns the number of rows (ClosedFootRows).
template <typename Model>
int ClosedFootRows(int c) {
  return Model::TangentialForceIndex(c) >= 0 ? 3 : 1;
}
template <typename Model, typename T>
int WriteClosedFootRows(const Vec<T, Model::kNumContactForces>& lambda,
                        int c,
                        double mu,
                        T* g) {
  const T normal = lambda[Model::NormalForceIndex(c)];
  g[0] = -normal;
  const int tangential = Model::TangentialForceIndex(c);
  if (tangential < 0) return 1;
  g[1] = lambda[tangential] - T(mu) * normal;
  g[2] = -lambda[tangential] - T(mu) * normal;
  return 3;
}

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
      rows += closed_ >> c & 1u ? ClosedFootRows<Model>(c) : 1;
    }
    return rows;
  }

  template <typename T>
  bool operator()(const T* s, const T* tau, T* g) const {
    const Vec<T, kN> q = ConstVecMap<T, kN>(s);
    const Vec<T, kN> qd = ConstVecMap<T, kN>(s + kN);
    const Vec<T, kC> gaps = model_.ContactGaps(q);
    Vec<T, Model::kNumContactForces> lambda =
        Vec<T, Model::kNumContactForces>::Zero();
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
      if (closed_ >> c & 1u) {
        row += WriteClosedFootRows<Model>(lambda, c, mu_, g + row);
      } else {
        g[row++] = -gaps[c];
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
class ShootingWorkCost final : public FlowResidual<Model> {
 public:
  static constexpr int kN = Model::kNumCoordinates;
  using Flow = ShootingFlow<Model>;
  using Base = FlowResidual<Model>;

  // speed > 0: cost of transport W / (v D); speed 0: the work W itself.
  // Own block: D [1].
  ShootingWorkCost(std::shared_ptr<Flow> flow,
                   const double* smoothing,
                   double speed,
                   double regularization = 1e-10)
      : Base(flow, smoothing, Rows(flow->spec()), {1}),
        num_gaps_(NumInteriorGaps<Model>(flow->spec())),
        speed_(speed),
        regularization_(regularization) {}

  // One residual, or one per work term (spec.work_terms).
  static int Rows(const ShootingIntervalSpec& spec) {
    return spec.work_terms ? NumWorkTerms<Model>(spec) : 1;
  }

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    const int rows = this->num_residuals();
    const bool per_term = this->flow().spec().work_terms;
    Vec<double, Flow::kStates> x;
    typename Flow::Jacobian flow_jacobian;
    Eigen::VectorXd outputs;
    typename Flow::OutputJacobian output_jacobian;
    const bool any_jacobian =
        per_term
            ? this->EvaluateFlow(parameters,
                                 jacobians,
                                 &x,
                                 &flow_jacobian,
                                 &outputs,
                                 &output_jacobian)
            : this->EvaluateFlow(parameters, jacobians, &x, &flow_jacobian);
    // The works w_l whose residuals these are, and their dp.
    const Eigen::VectorXd works =
        per_term ? Eigen::VectorXd(outputs.segment(num_gaps_, rows))
                 : Eigen::VectorXd::Constant(1, x[2 * kN]);
    const double total = parameters[4][0];
    const double scale = speed_ > 0.0 ? 1.0 / (speed_ * total) : 1.0;
    for (int l = 0; l < rows; ++l) {
      residuals[l] = std::sqrt(2.0 * works[l] * scale + regularization_);
    }
    if (!AllFinite(residuals, rows)) return false;
    if (!any_jacobian) return true;
    // dr/dw = scale / r and dr/dD = -w scale / (D r) of r = sqrt(2 w scale +
    // eta).
    const Eigen::ArrayXd d_work =
        scale / Eigen::Map<const Eigen::ArrayXd>(residuals, rows);
    typename Base::FlowDerivative d_p =
        per_term ? typename Base::FlowDerivative(
                       output_jacobian.middleRows(num_gaps_, rows))
                 : typename Base::FlowDerivative(flow_jacobian.row(2 * kN));
    d_p.array().colwise() *= d_work;
    this->WriteFlowJacobians(d_p, jacobians);
    if (jacobians[4] != nullptr) {
      for (int l = 0; l < rows; ++l) {
        jacobians[4][l] =
            speed_ > 0.0 ? -works[l] * scale / total / residuals[l] : 0.0;
      }
    }
    return true;
  }

  static ceres::CostFunction* Create(const Model& model,
                                     const ShootingIntervalSpec& spec,
                                     const double* smoothing,
                                     double speed,
                                     std::shared_ptr<Flow> flow = nullptr) {
    if (flow == nullptr) flow = std::make_shared<Flow>(model, spec);
    return new ShootingWorkCost(std::move(flow), smoothing, speed);
  }

 private:
  int num_gaps_;  // the flow's outputs before its work terms
  double speed_;
  double regularization_;
};

template <typename Model>
class ShootingImpactImpulse final : public FlowResidual<Model> {
 public:
  static constexpr int kN = Model::kNumCoordinates;
  static constexpr int kC = Model::kNumContacts;
  using Flow = ShootingFlow<Model>;
  using Base = FlowResidual<Model>;

  // No own blocks.
  ShootingImpactImpulse(std::shared_ptr<Flow> flow, const double* smoothing)
      : Base(flow, smoothing, Rows(flow->spec()), {}) {}

  // The feet that stay closed through a touchdown, and those it releases
  // (none: no rows).
  static unsigned StayingClosed(const ShootingIntervalSpec& spec) {
    if (!HasTouchdown(spec)) return 0u;
    return spec.closed & spec.next_closed;
  }
  static unsigned Released(const ShootingIntervalSpec& spec) {
    if (!HasTouchdown(spec)) return 0u;
    return spec.closed & ~spec.next_closed;
  }
  static int Rows(const ShootingIntervalSpec& spec) {
    int rows = 0;
    for (int c = 0; c < kC; ++c) {
      rows += ((StayingClosed(spec) | Released(spec)) >> c) & 1u;
    }
    return rows;
  }

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    Vec<double, Flow::kStates> x;
    typename Flow::Jacobian flow_jacobian;
    const bool any_jacobian =
        this->EvaluateFlow(parameters, jacobians, &x, &flow_jacobian);
    const int rows = this->num_residuals();
    if (!any_jacobian) {
      Impulses<double>(x.template head<2 * kN>(), residuals);
      return AllFinite(residuals, rows);
    }
    // d g / d (q_e, q'_e), then the chain rule through the flow.
    using J = ceres::Jet<double, 2 * kN>;
    Vec<J, 2 * kN> end;
    for (int i = 0; i < 2 * kN; ++i) end[i] = J(x[i], i);
    std::array<J, kC> g;
    Impulses<J>(end, g.data());
    Eigen::Matrix<double, Eigen::Dynamic, 2 * kN, Eigen::RowMajor> dg(rows,
                                                                      2 * kN);
    for (int i = 0; i < rows; ++i) {
      residuals[i] = g[i].a;
      dg.row(i) = g[i].v.transpose();
    }
    this->WriteFlowJacobians(dg * flow_jacobian.template topRows<2 * kN>(),
                             jacobians);
    return AllFinite(residuals, rows);
  }

  static ceres::CostFunction* Create(const Model& model,
                                     const ShootingIntervalSpec& spec,
                                     const double* smoothing,
                                     std::shared_ptr<Flow> flow = nullptr) {
    if (flow == nullptr) flow = std::make_shared<Flow>(model, spec);
    return new ShootingImpactImpulse(std::move(flow), smoothing);
  }

 private:
  static bool HasTouchdown(const ShootingIntervalSpec& spec) {
    return spec.end == IntervalEnd::kTransition &&
           (spec.next_closed & ~spec.closed) != 0u;
  }

  // g_c = -Lambda_y,c for the feet that stay closed, then g_c = +Lambda_y,c
  // (with them kept closed) for the feet released, each in contact order.
  template <typename T>
  void Impulses(const Vec<T, 2 * kN>& end, T* g) const {
    const ShootingIntervalSpec& spec = this->flow().spec();
    const Vec<T, kN> q = end.template head<kN>();
    const Vec<T, kN> qd = end.template tail<kN>();
    int row = 0;
    if (StayingClosed(spec) != 0u) {
      const Vec<T, Model::kNumContactForces> impulse =
          ImpactMap(this->flow().model(), q, qd, spec.next_closed).second;
      for (int c = 0; c < kC; ++c) {
        if (StayingClosed(spec) >> c & 1u) {
          g[row++] = -impulse[Model::NormalForceIndex(c)];
        }
      }
    }
    if (Released(spec) != 0u) {
      const Vec<T, Model::kNumContactForces> impulse =
          ImpactMap(this->flow().model(), q, qd, spec.next_closed | spec.closed)
              .second;
      for (int c = 0; c < kC; ++c) {
        if (Released(spec) >> c & 1u) {
          g[row++] = impulse[Model::NormalForceIndex(c)];
        }
      }
    }
  }
};

template <typename Model>
class ShootingIntervalInterior final : public FlowResidual<Model> {
 public:
  using Flow = ShootingFlow<Model>;
  using Base = FlowResidual<Model>;

  // No own blocks.
  ShootingIntervalInterior(std::shared_ptr<Flow> flow, const double* smoothing)
      : Base(flow, smoothing, Rows(flow->spec()), {}) {}

  static int Rows(const ShootingIntervalSpec& spec) {
    return NumInteriorGaps<Model>(spec);
  }

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    const int rows = this->num_residuals();
    Vec<double, Flow::kStates> x;
    typename Flow::Jacobian flow_jacobian;
    Eigen::VectorXd outputs;  // the gaps first
    typename Flow::OutputJacobian output_jacobian;
    const bool any_jacobian = this->EvaluateFlow(
        parameters, jacobians, &x, &flow_jacobian, &outputs, &output_jacobian);
    for (int l = 0; l < rows; ++l) residuals[l] = -outputs[l];
    if (any_jacobian) {
      this->WriteFlowJacobians(-output_jacobian.topRows(rows), jacobians);
    }
    return AllFinite(residuals, rows);
  }

  static ceres::CostFunction* Create(const Model& model,
                                     const ShootingIntervalSpec& spec,
                                     const double* smoothing,
                                     std::shared_ptr<Flow> flow = nullptr) {
    if (flow == nullptr) flow = std::make_shared<Flow>(model, spec);
    return new ShootingIntervalInterior(std::move(flow), smoothing);
  }
};

// ShootingEndContacts: the contact conditions at the end state of a phase's
// last interval, before its impact or lift-off, with the interval's end
// torque, that no other block holds. With lambda = the constrained dynamics'
// contact forces of the phase's closed set at x_e = the flow's (q_e, q'_e):
//
//   feet that stay closed (kInequalities):
//     -lambda_y <= 0,  lambda_x - mu lambda_y <= 0,  -lambda_x - mu lambda_y <=
//     0
//   feet that lift off at the phase's end (kLiftOffTangential, equalities):
//     lambda_x = 0
//   open feet, only where the end state is no other node's (an acyclic
//   problem's last interval; kInequalities):
//     -phi_y <= 0
//
// The nodes hold the node constraints with each interval's start torque, but
// a phase's end state is no node of that phase (the node there is the next
// phase's start, after the impact), so without this block a stance foot may
// leave its friction cone at its last instant (DESIGN.md section 7.18).
// Left out, because other rows hold them exactly: an open foot's gap (the
// positions do not jump, so it is the next node's gap, or the touchdown
// event phi_y = 0), and a leaving foot's -lambda_y (the lift-off event
// lambda_y = 0 at the same state and torque). With lambda_y = 0 the cone
// leaves only lambda_x = 0, one equality instead of two opposed
// inequalities. Rows repeated, or three rows in a plane of two, make the
// active constraints' Jacobian rank-deficient at the solution.
// dg/dp = dg/dx dx_e/dp + dg/dtau_end dtau_end/dp, the first factors by
// automatic differentiation.
enum class EndContactRows { kInequalities, kLiftOffTangential };

template <typename Model>
class ShootingEndContacts final : public FlowResidual<Model> {
 public:
  using Flow = ShootingFlow<Model>;
  using Base = FlowResidual<Model>;
  static constexpr int kN = Model::kNumCoordinates;
  static constexpr int kC = Model::kNumContacts;
  static constexpr int kNu = Model::kNumInputs;
  static constexpr int kVariables = 2 * kN + kNu;  // (x_e, tau_end)
  // At most -lambda_y and two friction rows per contact.
  static constexpr int kMaxRows = 3 * kC;

  ShootingEndContacts(std::shared_ptr<Flow> flow,
                      const double* smoothing,
                      double mu,
                      EndContactRows which)
      : Base(flow, smoothing, Rows(flow->spec(), which), {}),
        mu_(mu),
        which_(which) {}

  static int Rows(const ShootingIntervalSpec& spec, EndContactRows which) {
    int rows = 0;
    for (int c = 0; c < kC; ++c) {
      switch (RowsOf(spec, which, c)) {
        case ContactRows::kNone:
          break;
        case ContactRows::kGap:
        case ContactRows::kTangentialForce:
          rows += 1;
          break;
        case ContactRows::kClosedFoot:
          rows += ClosedFootRows<Model>(c);
          break;
      }
    }
    return rows;
  }

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    const int rows = this->num_residuals();
    Vec<double, Flow::kStates> x;
    typename Flow::Jacobian flow_jacobian;
    const bool any_jacobian =
        this->EvaluateFlow(parameters, jacobians, &x, &flow_jacobian);
    using J = ceres::Jet<double, kVariables>;
    Vec<J, 2 * kN> end;
    for (int i = 0; i < 2 * kN; ++i) end[i] = J(x[i], i);
    Vec<J, kNu> tau;
    for (int i = 0; i < kNu; ++i) tau[i] = J(parameters[2][i], 2 * kN + i);
    std::array<J, kMaxRows> g;
    Conditions(end, tau, g.data());
    for (int r = 0; r < rows; ++r) residuals[r] = g[r].a;
    if (any_jacobian) {
      typename Base::FlowDerivative d_p =
          Base::FlowDerivative::Zero(rows, Flow::kInputs);
      for (int r = 0; r < rows; ++r) {
        const Eigen::Matrix<double, 1, 2 * kN> d_x =
            g[r].v.template head<2 * kN>().transpose();
        d_p.row(r) = d_x * flow_jacobian.template topRows<2 * kN>();
        d_p.row(r).template segment<kNu>(2 * kN + kNu) +=
            g[r].v.template tail<kNu>().transpose();
      }
      this->WriteFlowJacobians(d_p, jacobians);
    }
    return AllFinite(residuals, rows);
  }

  static ceres::CostFunction* Create(const Model& model,
                                     const ShootingIntervalSpec& spec,
                                     double mu,
                                     EndContactRows which,
                                     const double* smoothing,
                                     std::shared_ptr<Flow> flow = nullptr) {
    if (flow == nullptr) flow = std::make_shared<Flow>(model, spec);
    return new ShootingEndContacts(std::move(flow), smoothing, mu, which);
  }

 private:
  // What the block holds for contact c (the cases of the header comment).
  enum class ContactRows { kNone, kGap, kClosedFoot, kTangentialForce };
  static ContactRows RowsOf(const ShootingIntervalSpec& spec,
                            EndContactRows which,
                            int c) {
    const bool closed = spec.closed >> c & 1u;
    const bool leaving = spec.end == IntervalEnd::kTransition && closed &&
                         !(spec.next_closed >> c & 1u);
    if (which == EndContactRows::kLiftOffTangential) {
      return leaving && Model::TangentialForceIndex(c) >= 0
                 ? ContactRows::kTangentialForce
                 : ContactRows::kNone;
    }
    if (!closed) {
      return spec.end == IntervalEnd::kContinue ? ContactRows::kGap
                                                : ContactRows::kNone;
    }
    return leaving ? ContactRows::kNone : ContactRows::kClosedFoot;
  }

  // The rows of Rows(spec, which_), in contact order.
  template <typename T>
  void Conditions(const Vec<T, 2 * kN>& end,
                  const Vec<T, kNu>& tau,
                  T* g) const {
    const ShootingIntervalSpec& spec = this->flow().spec();
    const Vec<T, kN> q = end.template head<kN>();
    const Vec<T, kN> qd = end.template tail<kN>();
    const Vec<T, kC> gaps = this->flow().model().ContactGaps(q);
    Vec<T, Model::kNumContactForces> lambda =
        Vec<T, Model::kNumContactForces>::Zero();
    if (spec.closed != 0u) {
      lambda =
          ConstrainedDynamics(this->flow().model(), q, qd, tau, spec.closed)
              .lambda;
    }
    int row = 0;
    for (int c = 0; c < kC; ++c) {
      switch (RowsOf(spec, which_, c)) {
        case ContactRows::kNone:
          break;
        case ContactRows::kGap:
          g[row++] = -gaps[c];
          break;
        case ContactRows::kClosedFoot:
          row += WriteClosedFootRows<Model>(lambda, c, mu_, g + row);
          break;
        case ContactRows::kTangentialForce:
          g[row++] = lambda[Model::TangentialForceIndex(c)];
          break;
      }
    }
  }

  double mu_;
  EndContactRows which_;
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

// EqualDurations: r = T_a - T_b. Blocks: T_a [1], T_b [1].
class EqualDurations final : public ceres::SizedCostFunction<1, 1, 1> {
 public:
  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    residuals[0] = parameters[0][0] - parameters[1][0];
    if (jacobians != nullptr) {
      if (jacobians[0] != nullptr) jacobians[0][0] = 1.0;
      if (jacobians[1] != nullptr) jacobians[1][0] = -1.0;
    }
    return true;
  }
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_SHOOTING_RESIDUALS_H_
