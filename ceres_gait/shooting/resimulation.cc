// Phase-by-phase re-simulation of a shooting solution (resimulation.h).
#include "ceres_gait/shooting/resimulation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "ceres_gait/models/model_dispatch.h"
#include "ceres_gait/models/model_parameters.h"
#include "ceres_gait/models/model_traits.h"
#include "ceres_gait/shooting/solution_shape.h"

namespace ceres_gait {
namespace {

// Small quantities: two digits.
std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.2g", value);
  return text;
}

// Times within a phase: four digits.
std::string Time(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.4g", value);
  return text;
}

template <typename Model>
bool ResimulateForModel(const ProblemSpec& spec,
                        const ShootingSolution& solution,
                        const ResimulationOptions& options,
                        Resimulation* resimulation,
                        std::string* error) {
  constexpr int kN = Model::kNumCoordinates;
  constexpr int kNu = Model::kNumInputs;
  constexpr int kC = Model::kNumContacts;
  typename Model::Parameters parameters;
  if (!ModelParametersOf(spec.model_parameters, &parameters, error)) {
    return false;
  }
  const Model model(parameters);
  // The friction coefficient of the ground (-1: a model without friction).
  double mu = -1.0;
  if constexpr (HasFriction<Model>::value) mu = parameters.mu;
  if (!CheckShootingSolutionShape(solution, kN, kNu, error)) {
    *error = "shooting solution of model " + spec.model + ": " + *error;
    return false;
  }
  const int num_phases = static_cast<int>(solution.phases.size());
  const int m = solution.intervals_per_phase;
  HybridSimulationOptions simulation;
  simulation.relative_tolerance = options.relative_tolerance;
  simulation.absolute_tolerance = options.absolute_tolerance;
  HybridSimulationOptions held = simulation;
  held.hold_contacts = true;
  held.max_step = options.sample_step;
  const auto state = [&](size_t row) {
    Vec<double, 2 * kN> x;
    for (int i = 0; i < kN; ++i) {
      x[i] = solution.q[row][i];
      x[kN + i] = solution.qd[row][i];
    }
    return x;
  };
  // The linear torque of interval `row`, at time s from its start (s may run
  // past its end: extrapolated).
  const auto torque_law = [&](size_t row) {
    const double length = solution.t[row + 1] - solution.t[row];
    return FeedbackLaw<Model>([&solution, row, length](double s,
                                                       const Vec<double, kN>&,
                                                       const Vec<double, kN>&) {
      const double a = s / length;
      Vec<double, kNu> tau;
      for (int u = 0; u < kNu; ++u) {
        tau[u] = (1 - a) * solution.tau[row][u] + a * solution.tau_end[row][u];
      }
      return tau;
    });
  };

  *resimulation = Resimulation();
  resimulation->sequence_reproduced = true;
  resimulation->reproduced_up_to_grazes = true;
  std::string worst_phase;
  // Where the deepest penetration, the strongest pull and the largest
  // friction excess are.
  std::string deepest, strongest, slipping;
  const auto where = [&spec](int p, int contact, double t, double of) {
    return "phase " + std::to_string(p) + ", " + ContactName(spec, contact) +
           " at " + Time(t) + " of " + Time(of);
  };
  for (int p = 0; p < num_phases; ++p) {
    ResimulatedPhase phase;
    phase.closed = solution.phases[p].closed;
    phase.start = solution.t[p * m];
    phase.duration = solution.phases[p].duration;
    const unsigned next =
        p + 1 < num_phases ? solution.phases[p + 1].closed : phase.closed;
    const unsigned closing = next & ~phase.closed;
    const unsigned opening = phase.closed & ~next;
    for (int c = 0; c < kC; ++c) {
      phase.expected_events += ((closing | opening) >> c) & 1u;
    }

    // Simulates interval `row` from `from` into it for `length` with
    // `how`, from x with the contacts `closed`; moves x and closed to the
    // end, and the events, with times from the phase's start, to the phase.
    Vec<double, 2 * kN> x;
    unsigned closed = 0;
    const auto simulate = [&](size_t row,
                              double from,
                              double length,
                              const HybridSimulationOptions& how,
                              HybridSimulationResult<Model>* result) {
      const FeedbackLaw<Model> law = torque_law(row);
      const FeedbackLaw<Model> shifted =
          [&law, from](
              double s, const Vec<double, kN>& a, const Vec<double, kN>& b) {
            return law(s + from, a, b);
          };
      if (!SimulateHybrid(model,
                          Vec<double, kN>(x.template head<kN>()),
                          Vec<double, kN>(x.template tail<kN>()),
                          closed,
                          shifted,
                          length,
                          how,
                          result)) {
        *error = "re-simulation of phase " + std::to_string(p) + ": " +
                 result->message;
        return false;
      }
      const double offset = solution.t[row] + from - phase.start;
      for (HybridEvent event : result->events) {
        event.t += offset;
        phase.events.push_back(event);
      }
      x << result->q.back(), result->qd.back();
      closed = result->closed.back();
      return true;
    };

    // 1. Held: the deviation at the nodes, the lowest gap and force, the
    // largest friction excess.
    phase.lowest_gap = std::numeric_limits<double>::infinity();
    phase.lowest_normal_force = std::numeric_limits<double>::infinity();
    phase.friction_excess = -std::numeric_limits<double>::infinity();
    x = state(p * m);
    closed = phase.closed;
    for (int j = 0; j < m; ++j) {
      const size_t row = static_cast<size_t>(p * m + j);
      HybridSimulationResult<Model> result;
      if (!simulate(
              row, 0.0, solution.t[row + 1] - solution.t[row], held, &result)) {
        return false;
      }
      const FeedbackLaw<Model> law = torque_law(row);
      for (size_t i = 0; i < result.t.size(); ++i) {
        const double t = solution.t[row] + result.t[i] - phase.start;
        const Vec<double, kC> gaps = model.ContactGaps(result.q[i]);
        Vec<double, Model::kNumContactForces> lambda =
            Vec<double, Model::kNumContactForces>::Zero();
        if (phase.closed != 0) {
          lambda =
              ConstrainedDynamics(model,
                                  result.q[i],
                                  result.qd[i],
                                  law(result.t[i], result.q[i], result.qd[i]),
                                  phase.closed)
                  .lambda;
        }
        for (int c = 0; c < kC; ++c) {
          if (phase.closed >> c & 1u) {
            const double normal = lambda[Model::NormalForceIndex(c)];
            if (normal < phase.lowest_normal_force) {
              phase.lowest_normal_force = normal;
              phase.lowest_normal_force_contact = c;
              phase.lowest_normal_force_time = t;
            }
            const int tangential = Model::TangentialForceIndex(c);
            if (tangential >= 0 && mu >= 0.0) {
              const double excess = std::abs(lambda[tangential]) - mu * normal;
              if (excess > phase.friction_excess) {
                phase.friction_excess = excess;
                phase.friction_excess_contact = c;
                phase.friction_excess_time = t;
              }
            }
          } else if (gaps[c] < phase.lowest_gap) {
            phase.lowest_gap = gaps[c];
            phase.lowest_gap_contact = c;
            phase.lowest_gap_time = t;
          }
        }
      }
      // The node after this interval; at the phase's end it follows the
      // impact when a foot lands, so only its positions compare.
      const Vec<double, 2 * kN> node = state(row + 1);
      const int compared = (j + 1 == m && closing != 0) ? kN : 2 * kN;
      for (int i = 0; i < compared; ++i) {
        phase.deviation = std::max(phase.deviation, std::abs(x[i] - node[i]));
      }
    }
    if (phase.lowest_gap_contact < 0) phase.lowest_gap = 0.0;
    if (phase.lowest_normal_force_contact < 0) phase.lowest_normal_force = 0.0;
    if (phase.friction_excess_contact < 0) phase.friction_excess = 0.0;

    // 2. With events.
    x = state(p * m);
    closed = phase.closed;
    for (int j = 0; j < m; ++j) {
      const size_t row = static_cast<size_t>(p * m + j);
      HybridSimulationResult<Model> result;
      if (!simulate(row,
                    0.0,
                    solution.t[row + 1] - solution.t[row],
                    simulation,
                    &result)) {
        return false;
      }
    }
    // The expected events the phase's end state is at (end_event_tolerance),
    // before the simulation looks past the end.
    const size_t last_row = static_cast<size_t>(p * m + m - 1);
    const Vec<double, kN> q_end = x.template head<kN>();
    const Vec<double, kN> qd_end = x.template tail<kN>();
    const unsigned at_end = ExpectedEventsAtEnd(
        model,
        q_end,
        qd_end,
        torque_law(last_row)(
            solution.t[last_row + 1] - solution.t[last_row], q_end, qd_end),
        closed,
        closing,
        opening,
        options.end_event_tolerance);
    // Whether an event is one of those that open the next phase.
    const auto expected = [&](const HybridEvent& event) {
      const bool touchdown = event.kind == HybridEvent::Kind::kTouchdown;
      return ((touchdown ? closing : opening) >> event.contact & 1u) != 0;
    };
    // Look past the end for the events not yet seen.
    int seen_so_far = 0;
    for (const HybridEvent& event : phase.events) {
      seen_so_far += expected(event);
    }
    if (seen_so_far < phase.expected_events) {
      const size_t last = static_cast<size_t>(p * m + m - 1);
      const double length = solution.t[last + 1] - solution.t[last];
      HybridSimulationResult<Model> result;
      if (!simulate(last, length, options.event_window, simulation, &result)) {
        return false;
      }
    }
    // Classify: before the window, expected inside it, extra inside it (up
    // to the last expected event, or the window's end).
    unsigned matched = 0;
    double last_match = -1.0;
    for (const HybridEvent& event : phase.events) {
      const double offset = event.t - phase.duration;
      const unsigned bit = 1u << event.contact;
      if (offset < -options.event_window) {
        ++phase.unexpected_events;
      } else if (offset > options.event_window) {
        continue;
      } else if (expected(event) && !(matched & bit)) {
        matched |= bit;
        ++phase.matched_events;
        phase.max_event_offset =
            std::max(phase.max_event_offset, std::abs(offset));
        last_match = std::max(last_match, offset);
      }
    }
    for (int c = 0; c < kC; ++c) {
      if ((at_end >> c & 1u) && !(matched >> c & 1u)) {
        matched |= 1u << c;
        ++phase.matched_events;
        ++phase.events_at_end;
        last_match = std::max(last_match, 0.0);
      }
    }
    for (const HybridEvent& event : phase.events) {
      const double offset = event.t - phase.duration;
      if (offset >= -options.event_window &&
          offset <= (phase.matched_events == phase.expected_events
                         ? last_match + 1e-12
                         : options.event_window) &&
          !expected(event)) {
        ++phase.extra_events;
      }
    }
    if (phase.unexpected_events > 0 ||
        phase.matched_events < phase.expected_events) {
      resimulation->sequence_reproduced = false;
      // A graze: the first event, before the window, is a swing foot's
      // touchdown, and held, the swing feet stay within graze_depth of the
      // ground.
      const HybridEvent* first =
          phase.events.empty() ? nullptr : &phase.events.front();
      phase.grazed = phase.unexpected_events > 0 &&
                     first->kind == HybridEvent::Kind::kTouchdown &&
                     -phase.lowest_gap <= options.graze_depth;
      if (!phase.grazed) resimulation->reproduced_up_to_grazes = false;
      if (worst_phase.empty()) {
        worst_phase = "phase " + std::to_string(p) +
                      (first != nullptr && phase.unexpected_events > 0
                           ? std::string(": ") +
                                 (first->kind == HybridEvent::Kind::kTouchdown
                                      ? "touchdown of "
                                      : "lift-off of ") +
                                 ContactName(spec, first->contact) + " at " +
                                 Time(first->t) + " of " + Time(phase.duration)
                           : ": its end event not within " +
                                 Number(options.event_window));
      }
    }
    resimulation->max_deviation =
        std::max(resimulation->max_deviation, phase.deviation);
    resimulation->max_event_offset =
        std::max(resimulation->max_event_offset, phase.max_event_offset);
    if (-phase.lowest_gap > resimulation->max_penetration) {
      resimulation->max_penetration = -phase.lowest_gap;
      deepest = where(
          p, phase.lowest_gap_contact, phase.lowest_gap_time, phase.duration);
    }
    if (-phase.lowest_normal_force > resimulation->max_pull) {
      resimulation->max_pull = -phase.lowest_normal_force;
      strongest = where(p,
                        phase.lowest_normal_force_contact,
                        phase.lowest_normal_force_time,
                        phase.duration);
    }
    if (phase.friction_excess > resimulation->max_friction_excess) {
      resimulation->max_friction_excess = phase.friction_excess;
      slipping = where(p,
                       phase.friction_excess_contact,
                       phase.friction_excess_time,
                       phase.duration);
    }
    resimulation->extra_events += phase.extra_events;
    resimulation->events_at_end += phase.events_at_end;
    resimulation->phases.push_back(phase);
  }
  resimulation->summary =
      std::string(
          resimulation->sequence_reproduced ? "sequence reproduced"
          : resimulation->reproduced_up_to_grazes
              ? "sequence reproduced up to grazes (first: " + worst_phase + ")"
              : "sequence NOT reproduced (" + worst_phase + ")") +
      ", events within " + Number(resimulation->max_event_offset) +
      " of the phase ends" +
      (resimulation->events_at_end > 0
           ? " (" + std::to_string(resimulation->events_at_end) +
                 " at a phase end without crossing)"
           : std::string()) +
      (resimulation->extra_events > 0
           ? ", " + std::to_string(resimulation->extra_events) +
                 " extra event(s) at phase ends"
           : "") +
      "; contacts held: state deviation at the nodes <= " +
      Number(resimulation->max_deviation) +
      ", swing feet <= " + Number(resimulation->max_penetration) +
      " below the ground" + (deepest.empty() ? "" : " (" + deepest + ")") +
      ", stance feet pull <= " + Number(resimulation->max_pull) +
      (strongest.empty() ? "" : " (" + strongest + ")") +
      (mu < 0.0 ? std::string()
       : resimulation->max_friction_excess > 0.0
           ? ", outside the friction cone by <= " +
                 Number(resimulation->max_friction_excess) +
                 (slipping.empty() ? "" : " (" + slipping + ")")
           : std::string(", inside the friction cone"));
  return true;
}

}  // namespace

std::string ResimulationVerdict(bool sequence_reproduced,
                                bool reproduced_up_to_grazes,
                                double max_penetration) {
  if (sequence_reproduced) return "reproduced";
  if (!reproduced_up_to_grazes) return "NOT reproduced";
  return "reproduced up to grazes (" + Number(max_penetration) + " deep)";
}

bool ResimulateShootingSolution(const ProblemSpec& spec,
                                const ShootingSolution& solution,
                                const ResimulationOptions& options,
                                Resimulation* resimulation,
                                std::string* error) {
  return DispatchOnModel(
      spec.model,
      [&](auto tag) {
        using Model = typename decltype(tag)::type;
        return ResimulateForModel<Model>(
            spec, solution, options, resimulation, error);
      },
      error);
}

}  // namespace ceres_gait
