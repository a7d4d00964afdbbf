// Phase-by-phase re-simulation of a shooting solution (resimulation.h).
#include "shooting/resimulation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ceres_gait/model_parameters.h"
#include "models/hopper1d.h"
#include "models/planar_biped.h"

namespace ceres_gait {
namespace {

template <typename Model>
std::string ContactName(int contact) {
  if constexpr (Model::kNumContacts == 2) return contact == 0 ? "L" : "R";
  return "the foot";
}

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.2g", value);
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
  const int num_phases = static_cast<int>(solution.phases.size());
  const int m = solution.intervals_per_phase;
  const size_t num_rows = static_cast<size_t>(num_phases * m + 1);
  if (num_phases == 0 || m < 1 || solution.t.size() < num_rows ||
      solution.q.size() < num_rows || solution.qd.size() < num_rows ||
      solution.tau.size() + 1 < num_rows ||
      solution.tau_end.size() + 1 < num_rows ||
      solution.q.front().size() != static_cast<size_t>(kN)) {
    *error = "shooting solution: not a solution of model " + spec.model;
    return false;
  }
  HybridSimulationOptions simulation;
  simulation.relative_tolerance = options.relative_tolerance;
  simulation.absolute_tolerance = options.absolute_tolerance;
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
  std::string worst_phase;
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

    Vec<double, 2 * kN> x = state(p * m);
    unsigned closed = phase.closed;
    const auto simulate = [&](size_t row, double from, double length) {
      HybridSimulationResult<Model> result;
      const Vec<double, kN> q = x.template head<kN>();
      const Vec<double, kN> qd = x.template tail<kN>();
      const FeedbackLaw<Model> law = torque_law(row);
      const FeedbackLaw<Model> shifted =
          [&law, from](
              double s, const Vec<double, kN>& a, const Vec<double, kN>& b) {
            return law(s + from, a, b);
          };
      if (!SimulateHybrid(
              model, q, qd, closed, shifted, length, simulation, &result)) {
        *error = "re-simulation of phase " + std::to_string(p) + ": " +
                 result.message;
        return false;
      }
      const double offset = solution.t[row] + from - phase.start;
      for (HybridEvent event : result.events) {
        event.t += offset;
        phase.events.push_back(event);
      }
      x << result.q.back(), result.qd.back();
      closed = result.closed.back();
      return true;
    };
    for (int j = 0; j < m; ++j) {
      const size_t row = static_cast<size_t>(p * m + j);
      const size_t events_before = phase.events.size();
      if (!simulate(row, 0.0, solution.t[row + 1] - solution.t[row])) {
        return false;
      }
      // Compared while the simulation follows the phase: no event before
      // this interval, and in it only events inside the window of the
      // phase's end (the phase's own event a little early).
      bool on_course = events_before == 0;
      for (size_t e = events_before; e < phase.events.size(); ++e) {
        on_course = on_course &&
                    phase.events[e].t >= phase.duration - options.event_window;
      }
      if (!on_course) continue;
      // The node after this interval; at the phase's end it is after the
      // event's impact, so only its positions compare when a foot lands or
      // an event came early.
      const Vec<double, 2 * kN> node = state(row + 1);
      const int compared =
          (j + 1 == m && (closing != 0 || phase.events.size() > 0)) ? kN
                                                                    : 2 * kN;
      for (int i = 0; i < compared; ++i) {
        phase.deviation = std::max(phase.deviation, std::abs(x[i] - node[i]));
      }
    }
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
      if (!simulate(last, length, options.event_window)) return false;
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
      if (worst_phase.empty()) {
        const HybridEvent* first =
            phase.events.empty() ? nullptr : &phase.events.front();
        worst_phase =
            "phase " + std::to_string(p) +
            (first != nullptr && phase.unexpected_events > 0
                 ? std::string(": ") +
                       (first->kind == HybridEvent::Kind::kTouchdown
                            ? "touchdown of "
                            : "lift-off of ") +
                       ContactName<Model>(first->contact) + " at " +
                       Number(first->t) + " of " + Number(phase.duration)
                 : ": its end event not within " +
                       Number(options.event_window));
      }
    }
    resimulation->max_deviation =
        std::max(resimulation->max_deviation, phase.deviation);
    resimulation->max_event_offset =
        std::max(resimulation->max_event_offset, phase.max_event_offset);
    resimulation->extra_events += phase.extra_events;
    resimulation->phases.push_back(phase);
  }
  resimulation->summary =
      std::string(resimulation->sequence_reproduced
                      ? "sequence reproduced"
                      : "sequence NOT reproduced (" + worst_phase + ")") +
      ", events within " + Number(resimulation->max_event_offset) +
      " of the phase ends, state deviation at the nodes <= " +
      Number(resimulation->max_deviation) +
      (resimulation->extra_events > 0
           ? ", " + std::to_string(resimulation->extra_events) +
                 " extra event(s) at phase ends"
           : "");
  return true;
}

}  // namespace

bool ResimulateShootingSolution(const ProblemSpec& spec,
                                const ShootingSolution& solution,
                                const ResimulationOptions& options,
                                Resimulation* resimulation,
                                std::string* error) {
  if (spec.model == Hopper1D::Name()) {
    return ResimulateForModel<Hopper1D>(
        spec, solution, options, resimulation, error);
  }
  if (spec.model == PlanarBiped::Name()) {
    return ResimulateForModel<PlanarBiped>(
        spec, solution, options, resimulation, error);
  }
  *error = "model.name: '" + spec.model + "' has no event-driven simulation";
  return false;
}

}  // namespace ceres_gait
