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
  constexpr int kN = Model::kNumCoordinates;
  constexpr int kC = Model::kNumContacts;
  using State = Vec<double, 2 * kN>;
  using internal::kArmingGap;
  *result = HybridSimulationResult<Model>();
  unsigned closed = closed0;
  State x;
  x << q0, qd0;
  double t = 0.0;
  const auto record = [&]() {
    result->t.push_back(t);
    result->q.push_back(x.template head<kN>());
    result->qd.push_back(x.template tail<kN>());
    result->closed.push_back(closed);
  };
  // Event functions: gap of open contacts, normal force of closed ones.
  const auto event_values = [&](double time, const State& state) {
    const Vec<double, kN> q = state.template head<kN>();
    const Vec<double, kN> qd = state.template tail<kN>();
    const Vec<double, kC> gaps = model.ContactGaps(q);
    Vec<double, Model::kNumContactForces> lambda =
        Vec<double, Model::kNumContactForces>::Zero();
    if (closed != 0) {
      lambda =
          ConstrainedDynamics(model, q, qd, inputs(time, q, qd), closed).lambda;
    }
    Vec<double, kC> values;
    for (int c = 0; c < kC; ++c) {
      values[c] =
          (closed >> c & 1u) ? lambda[Model::NormalForceIndex(c)] : gaps[c];
    }
    return values;
  };
  // Releases closed contacts with a negative normal force at the state.
  const auto release_pulling_contacts = [&]() {
    for (int pass = 0; pass < kC && closed != 0; ++pass) {
      const Vec<double, kC> values = event_values(t, x);
      bool released = false;
      for (int c = 0; c < kC; ++c) {
        if ((closed >> c & 1u) && values[c] < 0.0) {
          closed &= ~(1u << c);
          result->events.push_back({t, c, HybridEvent::Kind::kLiftoff});
          released = true;
        }
      }
      if (!released) break;
    }
  };

  // An open contact can touch down only after its gap has been clearly
  // positive since it opened (a lift-off leaves the gap at 0).
  unsigned armed = 0;
  const auto arm = [&]() {
    const Vec<double, kC> gaps =
        model.ContactGaps(Vec<double, kN>(x.template head<kN>()));
    for (int c = 0; c < kC; ++c) {
      if (closed >> c & 1u) {
        armed &= ~(1u << c);
      } else if (gaps[c] > kArmingGap) {
        armed |= 1u << c;
      }
    }
  };
  record();
  if (!options.hold_contacts) release_pulling_contacts();
  arm();
  double h = std::min(options.initial_step, duration);
  while (t < duration) {
    if (result->num_steps >= options.max_steps) {
      result->message = "more than max_steps steps";
      return false;
    }
    h = std::min({h, options.max_step, duration - t});
    const internal::PhaseDynamics<Model> f{model, inputs, closed};
    const auto step = DormandPrinceStep<double, 2 * kN>(f, t, x, h);
    double error = 0.0;
    for (int i = 0; i < 2 * kN; ++i) {
      const double scale = options.absolute_tolerance +
                           options.relative_tolerance *
                               std::max(std::abs(x[i]), std::abs(step.x[i]));
      error = std::max(error, std::abs(step.error[i]) / scale);
    }
    if (!std::isfinite(error)) {
      result->message =
          "the dynamics are not finite at t = " + std::to_string(t);
      return false;
    }
    const double factor = std::min(
        5.0, std::max(0.2, 0.9 * std::pow(std::max(error, 1e-16), -0.2)));
    if (error > 1.0) {
      ++result->num_rejected_steps;
      h *= factor;
      if (h < 1e-14) {
        result->message = "step size underflow at t = " + std::to_string(t);
        return false;
      }
      continue;
    }
    ++result->num_steps;
    // An event: some function positive at the step start and <= 0 at its end.
    int crossing = -1;
    double crossing_time = t + h;
    State crossing_state = step.x;
    const Vec<double, kC> before =
        options.hold_contacts ? Vec<double, kC>::Zero() : event_values(t, x);
    const Vec<double, kC> after = options.hold_contacts
                                      ? Vec<double, kC>::Zero()
                                      : event_values(t + h, step.x);
    for (int c = 0; c < kC; ++c) {
      if (!(before[c] > 0.0 && after[c] <= 0.0)) continue;
      if (!(closed >> c & 1u) && !(armed >> c & 1u)) continue;
      // Illinois regula falsi on s in (0, h].
      double a = 0.0, b = h, ga = before[c], gb = after[c];
      State xb = step.x;
      int side = 0;
      for (int iteration = 0;
           iteration < 200 && b - a > options.event_time_tolerance;
           ++iteration) {
        double s = b - gb * (b - a) / (gb - ga);
        if (!(s > a && s < b)) s = 0.5 * (a + b);
        const State xs = DormandPrinceStep<double, 2 * kN>(f, t, x, s).x;
        const double gs = event_values(t + s, xs)[c];
        if (gs > 0.0) {
          a = s;
          ga = gs;
          if (side == -1) gb *= 0.5;
          side = -1;
        } else {
          b = s;
          gb = gs;
          xb = xs;
          if (side == 1) ga *= 0.5;
          side = 1;
        }
      }
      if (t + b < crossing_time) {
        crossing = c;
        crossing_time = t + b;
        crossing_state = xb;
      }
    }
    t = crossing_time;
    x = crossing_state;
    if (crossing < 0) {
      record();
      arm();
      h *= factor;
      continue;
    }
    record();  // the left side of the event
    if (static_cast<int>(result->events.size()) >= options.max_events) {
      result->message = "more than max_events events";
      return false;
    }
    if (closed >> crossing & 1u) {
      closed &= ~(1u << crossing);
      result->events.push_back({t, crossing, HybridEvent::Kind::kLiftoff});
    } else {
      unsigned after_impact = closed | (1u << crossing);
      result->events.push_back({t, crossing, HybridEvent::Kind::kTouchdown});
      // Plastic impact; contacts that would pull are released.
      for (int pass = 0; pass <= kC; ++pass) {
        const auto [qd_after, impulse] =
            ImpactMap(model,
                      Vec<double, kN>(x.template head<kN>()),
                      Vec<double, kN>(x.template tail<kN>()),
                      after_impact);
        bool pulling = false;
        for (int c = 0; c < kC; ++c) {
          if ((after_impact >> c & 1u) &&
              impulse[Model::NormalForceIndex(c)] < 0.0 && c != crossing) {
            after_impact &= ~(1u << c);
            pulling = true;
          }
        }
        if (!pulling || pass == kC) {
          x.template tail<kN>() = qd_after;
          break;
        }
      }
      // The feet the impact released leave at the touchdown.
      for (int c = 0; c < kC; ++c) {
        if ((closed >> c & 1u) && !(after_impact >> c & 1u)) {
          result->events.push_back({t, c, HybridEvent::Kind::kLiftoff});
        }
      }
      closed = after_impact;
    }
    release_pulling_contacts();
    arm();
    record();  // the right side
    h = std::max(h * 0.1, 1e-8);
  }
  // Largest friction ratio over the samples.
  for (size_t i = 0; i < result->t.size(); ++i) {
    if (result->closed[i] == 0) continue;
    const auto lambda =
        ConstrainedDynamics(model,
                            result->q[i],
                            result->qd[i],
                            inputs(result->t[i], result->q[i], result->qd[i]),
                            result->closed[i])
            .lambda;
    for (int c = 0; c < kC; ++c) {
      const int tangential = Model::TangentialForceIndex(c);
      if (tangential < 0 || !(result->closed[i] >> c & 1u)) continue;
      const double normal = lambda[Model::NormalForceIndex(c)];
      if (normal > 0.0) {
        result->max_friction_ratio = std::max(
            result->max_friction_ratio, std::abs(lambda[tangential]) / normal);
      }
    }
  }
  result->ok = true;
  result->message = "simulated to t = " + std::to_string(t);
  return true;
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_SHOOTING_HYBRID_SIMULATION_H_
