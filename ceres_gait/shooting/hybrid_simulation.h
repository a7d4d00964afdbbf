// SimulateHybrid: event-driven simulation of a model's hybrid dynamics, the
// accurate reference against which collocation results are judged.
//
// Phases: between events the set C of closed contacts is constant and the
// state x = (q, q') follows the constrained dynamics of
// ceres_gait/models/contact_dynamics.h, integrated by the Dormand-Prince 5(4)
// pair (ceres_gait/numerics/runge_kutta.h) with error control:
//
//   err = max_i |e_i| / (absolute_tolerance + relative_tolerance |x_i|),
//
// a step accepted when err <= 1, the next step h * min(5, max(0.2,
// 0.9 err^-1/5)).
//
// Events, located to event_time_tolerance by the Illinois variant of
// regula falsi on the event function along a single Dormand-Prince step of
// variable length from the start of the step that crossed it:
//   touchdown of open contact i  the normal gap phi_y,i falls to 0 from
//                                above: plastic impact (eqs. 9-10) closing
//                                C + {i}; a contact whose normal impulse
//                                comes out negative is released instead
//                                (a lift-off event at the same time);
//   lift-off of closed contact i the normal force lambda_y,i falls to 0 from
//                                above: C - {i}, no impact.
// After every event, closed contacts whose normal force is negative are
// released (a touchdown can unload another foot).
//
// The inputs are a feedback law tau(t, q, q'). Friction limits are not
// enforced: closed feet stick whatever the force ratio (each result reports
// the largest |lambda_x| / lambda_y seen, so a caller can check the cone).
#ifndef CERES_GAIT_SHOOTING_HYBRID_SIMULATION_H_
#define CERES_GAIT_SHOOTING_HYBRID_SIMULATION_H_

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "ceres_gait/models/contact_dynamics.h"
#include "ceres_gait/numerics/eigen_types.h"
#include "ceres_gait/numerics/runge_kutta.h"

namespace ceres_gait {

struct HybridSimulationOptions {
  // Local error tolerances of the Dormand-Prince steps. Tighten both for
  // more accurate event times (1e-12 / 1e-12 gives event times to ~1e-10 on
  // the passive hopper).
  double relative_tolerance = 1e-10;
  double absolute_tolerance = 1e-12;
  // First and largest step [sqrt(l0/g)].
  double initial_step = 1e-3;
  double max_step = 0.02;
  // Events are located to this time accuracy.
  double event_time_tolerance = 1e-13;
  // The simulation stops with an error after this many events or steps.
  int max_events = 1000;
  int max_steps = 10000000;
  // True: no events; the contacts closed0 stay closed over the whole
  // duration, whatever the gaps and forces do (the prescribed phase that a
  // shooting interval integrates; a caller inspects the samples for a foot
  // below the ground or pulling on it).
  bool hold_contacts = false;
};

struct HybridEvent {
  double t = 0.0;
  int contact = -1;
  enum class Kind { kTouchdown, kLiftoff } kind = Kind::kTouchdown;
};

template <typename Model>
struct HybridSimulationResult {
  static constexpr int kN = Model::kNumCoordinates;
  // Accepted step ends (and the two sides of every event), in time order.
  std::vector<double> t;
  std::vector<Vec<double, kN>> q, qd;
  std::vector<unsigned> closed;  // the closed set after each sample
  std::vector<HybridEvent> events;
  int num_steps = 0;
  int num_rejected_steps = 0;
  double max_friction_ratio = 0.0;  // max |lambda_x| / lambda_y, closed feet
  bool ok = false;
  std::string message;
};

template <typename Model>
using FeedbackLaw = std::function<Vec<double, Model::kNumInputs>(
    double t,
    const Vec<double, Model::kNumCoordinates>& q,
    const Vec<double, Model::kNumCoordinates>& qd)>;

namespace internal {

// Gap above which an opened contact is armed for touchdown [l0].
constexpr double kArmingGap = 1e-9;

template <typename Model>
struct PhaseDynamics {
  static constexpr int kN = Model::kNumCoordinates;
  using State = Vec<double, 2 * kN>;
  const Model& model;
  const FeedbackLaw<Model>& inputs;
  unsigned closed;

  State operator()(double t, const State& x) const {
    const Vec<double, kN> q = x.template head<kN>();
    const Vec<double, kN> qd = x.template tail<kN>();
    State rate;
    rate.template head<kN>() = qd;
    rate.template tail<kN>() =
        ConstrainedDynamics(model, q, qd, inputs(t, q, qd), closed)
            .acceleration;
    return rate;
  }
};

// One simulation of SimulateHybrid: the state between events, the steps, the
// event search and the event maps, writing the samples and events to
// *result as they are reached.
template <typename Model>
class HybridSimulator {
 public:
  HybridSimulator(const Model& model,
                  const FeedbackLaw<Model>& inputs,
                  const HybridSimulationOptions& options,
                  HybridSimulationResult<Model>* result)
      : model_(model), inputs_(inputs), options_(options), result_(result) {}

  // SimulateHybrid's simulation from (q0, q'0) with `closed0` closed.
  bool Run(const Vec<double, Model::kNumCoordinates>& q0,
           const Vec<double, Model::kNumCoordinates>& qd0,
           unsigned closed0,
           double duration) {
    *result_ = HybridSimulationResult<Model>();
    closed_ = closed0;
    x_ << q0, qd0;
    t_ = 0.0;
    Record();
    if (!options_.hold_contacts) ReleasePullingContacts();
    Arm();
    double h = std::min(options_.initial_step, duration);
    while (t_ < duration) {
      if (result_->num_steps >= options_.max_steps) {
        return Fail("more than max_steps steps");
      }
      h = std::min({h, options_.max_step, duration - t_});
      const PhaseDynamics<Model> f{model_, inputs_, closed_};
      const auto step = DormandPrinceStep<double, 2 * kN>(f, t_, x_, h);
      const double error = ScaledError(step.x, step.error);
      if (!std::isfinite(error)) {
        return Fail("the dynamics are not finite at t = " + std::to_string(t_));
      }
      const double factor = std::min(
          5.0, std::max(0.2, 0.9 * std::pow(std::max(error, 1e-16), -0.2)));
      if (error > 1.0) {
        ++result_->num_rejected_steps;
        h *= factor;
        if (h < 1e-14) {
          return Fail("step size underflow at t = " + std::to_string(t_));
        }
        continue;
      }
      ++result_->num_steps;
      const Crossing crossing = FirstCrossing(f, h, step.x);
      t_ = crossing.time;
      x_ = crossing.state;
      if (crossing.contact < 0) {
        Record();
        Arm();
        h *= factor;
        continue;
      }
      Record();  // the left side of the event
      if (static_cast<int>(result_->events.size()) >= options_.max_events) {
        return Fail("more than max_events events");
      }
      if (closed_ >> crossing.contact & 1u) {
        closed_ &= ~(1u << crossing.contact);
        result_->events.push_back(
            {t_, crossing.contact, HybridEvent::Kind::kLiftoff});
      } else {
        Touchdown(crossing.contact);
      }
      ReleasePullingContacts();
      Arm();
      Record();  // the right side
      h = std::max(h * 0.1, 1e-8);
    }
    RecordMaxFrictionRatio();
    result_->ok = true;
    result_->message = "simulated to t = " + std::to_string(t_);
    return true;
  }

 private:
  static constexpr int kN = Model::kNumCoordinates;
  static constexpr int kC = Model::kNumContacts;
  using State = Vec<double, 2 * kN>;

  // The event that ends a step first: the contact (-1: none) and the time
  // and state at which it happens (the step's end without an event).
  struct Crossing {
    int contact = -1;
    double time = 0.0;
    State state;
  };

  bool Fail(const std::string& message) {
    result_->message = message;
    return false;
  }

  void Record() {
    result_->t.push_back(t_);
    result_->q.push_back(x_.template head<kN>());
    result_->qd.push_back(x_.template tail<kN>());
    result_->closed.push_back(closed_);
  }

  // The step's error estimate relative to the tolerances at its two ends.
  double ScaledError(const State& step_end, const State& step_error) const {
    double error = 0.0;
    for (int i = 0; i < 2 * kN; ++i) {
      const double scale = options_.absolute_tolerance +
                           options_.relative_tolerance *
                               std::max(std::abs(x_[i]), std::abs(step_end[i]));
      error = std::max(error, std::abs(step_error[i]) / scale);
    }
    return error;
  }

  // Event functions: gap of open contacts, normal force of closed ones.
  Vec<double, kC> EventValues(double time, const State& state) const {
    const Vec<double, kN> q = state.template head<kN>();
    const Vec<double, kN> qd = state.template tail<kN>();
    const Vec<double, kC> gaps = model_.ContactGaps(q);
    Vec<double, Model::kNumContactForces> lambda =
        Vec<double, Model::kNumContactForces>::Zero();
    if (closed_ != 0) {
      lambda = ConstrainedDynamics(model_, q, qd, inputs_(time, q, qd), closed_)
                   .lambda;
    }
    Vec<double, kC> values;
    for (int c = 0; c < kC; ++c) {
      values[c] =
          (closed_ >> c & 1u) ? lambda[Model::NormalForceIndex(c)] : gaps[c];
    }
    return values;
  }

  // Releases closed contacts with a negative normal force at the state.
  void ReleasePullingContacts() {
    for (int pass = 0; pass < kC && closed_ != 0; ++pass) {
      const Vec<double, kC> values = EventValues(t_, x_);
      bool released = false;
      for (int c = 0; c < kC; ++c) {
        if ((closed_ >> c & 1u) && values[c] < 0.0) {
          closed_ &= ~(1u << c);
          result_->events.push_back({t_, c, HybridEvent::Kind::kLiftoff});
          released = true;
        }
      }
      if (!released) break;
    }
  }

  // An open contact can touch down only after its gap has been clearly
  // positive since it opened (a lift-off leaves the gap at 0).
  void Arm() {
    const Vec<double, kC> gaps =
        model_.ContactGaps(Vec<double, kN>(x_.template head<kN>()));
    for (int c = 0; c < kC; ++c) {
      if (closed_ >> c & 1u) {
        armed_ &= ~(1u << c);
      } else if (gaps[c] > kArmingGap) {
        armed_ |= 1u << c;
      }
    }
  }

  // An event: some function positive at the start of the step of length h
  // from (t_, x_) and <= 0 at its end, step_end; the earliest of them.
  Crossing FirstCrossing(const PhaseDynamics<Model>& f,
                         double h,
                         const State& step_end) const {
    Crossing first{-1, t_ + h, step_end};
    if (options_.hold_contacts) return first;
    const Vec<double, kC> before = EventValues(t_, x_);
    const Vec<double, kC> after = EventValues(t_ + h, step_end);
    for (int c = 0; c < kC; ++c) {
      if (!(before[c] > 0.0 && after[c] <= 0.0)) continue;
      if (!(closed_ >> c & 1u) && !(armed_ >> c & 1u)) continue;
      State state = step_end;
      const double s = LocateEvent(f, c, h, before[c], after[c], &state);
      if (t_ + s < first.time) first = {c, t_ + s, state};
    }
    return first;
  }

  // Illinois regula falsi for the zero of event function c on s in (0, h],
  // where it falls from value_before to value_after: returns the end s of
  // the last bracket, with *state the state there (left alone when the
  // bracket never shrinks from the right).
  double LocateEvent(const PhaseDynamics<Model>& f,
                     int c,
                     double h,
                     double value_before,
                     double value_after,
                     State* state) const {
    double a = 0.0, b = h, ga = value_before, gb = value_after;
    int side = 0;
    for (int iteration = 0;
         iteration < 200 && b - a > options_.event_time_tolerance;
         ++iteration) {
      double s = b - gb * (b - a) / (gb - ga);
      if (!(s > a && s < b)) s = 0.5 * (a + b);
      const State xs = DormandPrinceStep<double, 2 * kN>(f, t_, x_, s).x;
      const double gs = EventValues(t_ + s, xs)[c];
      if (gs > 0.0) {
        a = s;
        ga = gs;
        if (side == -1) gb *= 0.5;
        side = -1;
      } else {
        b = s;
        gb = gs;
        *state = xs;
        if (side == 1) ga *= 0.5;
        side = 1;
      }
    }
    return b;
  }

  // The touchdown of open contact `contact` at (t_, x_): a plastic impact in
  // which contacts that would pull are released (lift-off events at the same
  // time).
  void Touchdown(int contact) {
    unsigned after_impact = closed_ | (1u << contact);
    result_->events.push_back({t_, contact, HybridEvent::Kind::kTouchdown});
    for (int pass = 0; pass <= kC; ++pass) {
      const auto [qd_after, impulse] =
          ImpactMap(model_,
                    Vec<double, kN>(x_.template head<kN>()),
                    Vec<double, kN>(x_.template tail<kN>()),
                    after_impact);
      bool pulling = false;
      for (int c = 0; c < kC; ++c) {
        if ((after_impact >> c & 1u) &&
            impulse[Model::NormalForceIndex(c)] < 0.0 && c != contact) {
          after_impact &= ~(1u << c);
          pulling = true;
        }
      }
      if (!pulling || pass == kC) {
        x_.template tail<kN>() = qd_after;
        break;
      }
    }
    // The feet the impact released leave at the touchdown.
    for (int c = 0; c < kC; ++c) {
      if ((closed_ >> c & 1u) && !(after_impact >> c & 1u)) {
        result_->events.push_back({t_, c, HybridEvent::Kind::kLiftoff});
      }
    }
    closed_ = after_impact;
  }

  // Largest friction ratio over the samples.
  void RecordMaxFrictionRatio() {
    for (size_t i = 0; i < result_->t.size(); ++i) {
      if (result_->closed[i] == 0) continue;
      const auto lambda =
          ConstrainedDynamics(
              model_,
              result_->q[i],
              result_->qd[i],
              inputs_(result_->t[i], result_->q[i], result_->qd[i]),
              result_->closed[i])
              .lambda;
      for (int c = 0; c < kC; ++c) {
        const int tangential = Model::TangentialForceIndex(c);
        if (tangential < 0 || !(result_->closed[i] >> c & 1u)) continue;
        const double normal = lambda[Model::NormalForceIndex(c)];
        if (normal > 0.0) {
          result_->max_friction_ratio =
              std::max(result_->max_friction_ratio,
                       std::abs(lambda[tangential]) / normal);
        }
      }
    }
  }

  const Model& model_;
  const FeedbackLaw<Model>& inputs_;
  const HybridSimulationOptions& options_;
  HybridSimulationResult<Model>* result_;
  unsigned closed_ = 0;
  // The open contacts that may touch down (Arm).
  unsigned armed_ = 0;
  State x_;
  double t_ = 0.0;
};

}  // namespace internal

// Simulates from (q0, q'0) with the contacts `closed0` closed, over
// [0, duration]. Returns result->ok; on failure result->message says why and
// the samples up to there are kept.
template <typename Model>
bool SimulateHybrid(const Model& model,
                    const Vec<double, Model::kNumCoordinates>& q0,
                    const Vec<double, Model::kNumCoordinates>& qd0,
                    unsigned closed0,
                    const FeedbackLaw<Model>& inputs,
                    double duration,
                    const HybridSimulationOptions& options,
                    HybridSimulationResult<Model>* result) {
  return internal::HybridSimulator<Model>(model, inputs, options, result)
      .Run(q0, qd0, closed0, duration);
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_SHOOTING_HYBRID_SIMULATION_H_
