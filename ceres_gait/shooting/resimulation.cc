// Phase-by-phase re-simulation of a shooting solution (resimulation.h).
#include "ceres_gait/shooting/resimulation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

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

// The contacts that close and that open where a phase ends (into the next
// phase; none after the last).
struct PhaseEnd {
  unsigned closing = 0;
  unsigned opening = 0;
};

// Whether `event` is one of those that open the next phase.
bool IsExpectedEvent(const HybridEvent& event, const PhaseEnd& end) {
  const bool touchdown = event.kind == HybridEvent::Kind::kTouchdown;
  return ((touchdown ? end.closing : end.opening) >> event.contact & 1u) != 0;
}

// Classifies the events of `phase`: before the window, expected inside it,
// extra inside it (up to the last expected event, or the window's end); the
// expected events in `at_end` (ExpectedEventsAtEnd) that were not seen count
// as matched at the phase's end.
void ClassifyEvents(const ResimulationOptions& options,
                    const PhaseEnd& end,
                    unsigned at_end,
                    int num_contacts,
                    ResimulatedPhase* phase) {
  unsigned matched = 0;
  double last_match = -1.0;
  for (const HybridEvent& event : phase->events) {
    const double offset = event.t - phase->duration;
    const unsigned bit = 1u << event.contact;
    if (offset < -options.event_window) {
      ++phase->unexpected_events;
    } else if (offset > options.event_window) {
      continue;
    } else if (IsExpectedEvent(event, end) && !(matched & bit)) {
      matched |= bit;
      ++phase->matched_events;
      phase->max_event_offset =
          std::max(phase->max_event_offset, std::abs(offset));
      last_match = std::max(last_match, offset);
    }
  }
  for (int c = 0; c < num_contacts; ++c) {
    if ((at_end >> c & 1u) && !(matched >> c & 1u)) {
      matched |= 1u << c;
      ++phase->matched_events;
      ++phase->events_at_end;
      last_match = std::max(last_match, 0.0);
    }
  }
  for (const HybridEvent& event : phase->events) {
    const double offset = event.t - phase->duration;
    if (offset >= -options.event_window &&
        offset <= (phase->matched_events == phase->expected_events
                       ? last_match + 1e-12
                       : options.event_window) &&
        !IsExpectedEvent(event, end)) {
      ++phase->extra_events;
    }
  }
}

// Where the worst of a re-simulation happened, in words: the first phase
// that does not reproduce its sequence, the deepest penetration, the
// strongest pull and the largest friction excess.
struct WorstPlaces {
  std::string first_failure;
  std::string deepest;
  std::string strongest;
  std::string slipping;
};

// Adds phase p, re-simulated and its events classified, to *resimulation:
// its verdict and its share of the maxima, with where they are in *worst.
void AddPhase(const ProblemSpec& spec,
              const ResimulationOptions& options,
              int p,
              ResimulatedPhase phase,
              Resimulation* resimulation,
              WorstPlaces* worst) {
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
    if (worst->first_failure.empty()) {
      worst->first_failure =
          "phase " + std::to_string(p) +
          (first != nullptr && phase.unexpected_events > 0
               ? std::string(": ") +
                     (first->kind == HybridEvent::Kind::kTouchdown
                          ? "touchdown of "
                          : "lift-off of ") +
                     ContactName(spec, first->contact) + " at " +
                     Time(first->t) + " of " + Time(phase.duration)
               : ": its end event not within " + Number(options.event_window));
    }
  }
  resimulation->max_deviation =
      std::max(resimulation->max_deviation, phase.deviation);
  resimulation->max_event_offset =
      std::max(resimulation->max_event_offset, phase.max_event_offset);
  // Keeps `value` in *largest, and where it is in *where, when it is larger.
  const auto keep_largest = [&](double value,
                                int contact,
                                double t,
                                double* largest,
                                std::string* where) {
    if (value > *largest) {
      *largest = value;
      *where = "phase " + std::to_string(p) + ", " +
               ContactName(spec, contact) + " at " + Time(t) + " of " +
               Time(phase.duration);
    }
  };
  keep_largest(-phase.lowest_gap,
               phase.lowest_gap_contact,
               phase.lowest_gap_time,
               &resimulation->max_penetration,
               &worst->deepest);
  keep_largest(-phase.lowest_normal_force,
               phase.lowest_normal_force_contact,
               phase.lowest_normal_force_time,
               &resimulation->max_pull,
               &worst->strongest);
  keep_largest(phase.friction_excess,
               phase.friction_excess_contact,
               phase.friction_excess_time,
               &resimulation->max_friction_excess,
               &worst->slipping);
  resimulation->extra_events += phase.extra_events;
  resimulation->events_at_end += phase.events_at_end;
  resimulation->phases.push_back(std::move(phase));
}

// Resimulation::summary of the phases added (mu < 0: a model without
// friction).
std::string Summary(const Resimulation& r,
                    const WorstPlaces& worst,
                    double mu) {
  return std::string(r.sequence_reproduced ? "sequence reproduced"
                     : r.reproduced_up_to_grazes
                         ? "sequence reproduced up to grazes (first: " +
                               worst.first_failure + ")"
                         : "sequence NOT reproduced (" + worst.first_failure +
                               ")") +
         ", events within " + Number(r.max_event_offset) +
         " of the phase ends" +
         (r.events_at_end > 0 ? " (" + std::to_string(r.events_at_end) +
                                    " at a phase end without crossing)"
                              : std::string()) +
         (r.extra_events > 0 ? ", " + std::to_string(r.extra_events) +
                                   " extra event(s) at phase ends"
                             : "") +
         "; contacts held: state deviation at the nodes <= " +
         Number(r.max_deviation) +
         ", swing feet <= " + Number(r.max_penetration) + " below the ground" +
         (worst.deepest.empty() ? "" : " (" + worst.deepest + ")") +
         ", stance feet pull <= " + Number(r.max_pull) +
         (worst.strongest.empty() ? "" : " (" + worst.strongest + ")") +
         (mu < 0.0 ? std::string()
          : r.max_friction_excess > 0.0
              ? ", outside the friction cone by <= " +
                    Number(r.max_friction_excess) +
                    (worst.slipping.empty() ? "" : " (" + worst.slipping + ")")
              : std::string(", inside the friction cone"));
}

// Re-simulates the phases of a shooting solution of Model one at a time, each
// from its first node: held (its contacts kept closed) and with events.
template <typename Model>
class PhaseResimulator {
 public:
  // mu: the friction coefficient of the ground (-1: a model without
  // friction). *error says why a simulation failed.
  PhaseResimulator(const Model& model,
                   double mu,
                   const ShootingSolution& solution,
                   const ResimulationOptions& options,
                   std::string* error)
      : model_(model),
        mu_(mu),
        solution_(solution),
        options_(options),
        error_(error),
        m_(solution.intervals_per_phase) {
    simulation_.relative_tolerance = options.relative_tolerance;
    simulation_.absolute_tolerance = options.absolute_tolerance;
    held_ = simulation_;
    held_.hold_contacts = true;
    held_.max_step = options.sample_step;
  }

  // Re-simulates phase p into *phase, its events classified.
  bool Resimulate(int p, ResimulatedPhase* phase) {
    const int num_phases = static_cast<int>(solution_.phases.size());
    phase->closed = solution_.phases[p].closed;
    phase->start = solution_.t[p * m_];
    phase->duration = solution_.phases[p].duration;
    const unsigned next =
        p + 1 < num_phases ? solution_.phases[p + 1].closed : phase->closed;
    PhaseEnd end;
    end.closing = next & ~phase->closed;
    end.opening = phase->closed & ~next;
    for (int c = 0; c < kC; ++c) {
      phase->expected_events += ((end.closing | end.opening) >> c) & 1u;
    }
    if (!SimulateHeld(p, end, phase)) return false;
    unsigned at_end = 0;
    if (!SimulateWithEvents(p, end, phase, &at_end)) return false;
    ClassifyEvents(options_, end, at_end, kC, phase);
    return true;
  }

 private:
  static constexpr int kN = Model::kNumCoordinates;
  static constexpr int kNu = Model::kNumInputs;
  static constexpr int kC = Model::kNumContacts;
  using State = Vec<double, 2 * kN>;

  State NodeState(size_t row) const {
    State x;
    for (int i = 0; i < kN; ++i) {
      x[i] = solution_.q[row][i];
      x[kN + i] = solution_.qd[row][i];
    }
    return x;
  }

  double IntervalLength(size_t row) const {
    return solution_.t[row + 1] - solution_.t[row];
  }

  // The linear torque of interval `row`, at time s from its start (s may run
  // past its end: extrapolated).
  FeedbackLaw<Model> TorqueLaw(size_t row) const {
    const double length = IntervalLength(row);
    return FeedbackLaw<Model>([this, row, length](double s,
                                                  const Vec<double, kN>&,
                                                  const Vec<double, kN>&) {
      const double a = s / length;
      Vec<double, kNu> tau;
      for (int u = 0; u < kNu; ++u) {
        tau[u] =
            (1 - a) * solution_.tau[row][u] + a * solution_.tau_end[row][u];
      }
      return tau;
    });
  }

  // Simulates interval `row` of phase p from `from` into it for `length`
  // with `how`, from x_ with the contacts closed_; moves x_ and closed_ to
  // the end, and the events, with times from the phase's start, to *phase.
  bool SimulateInterval(int p,
                        size_t row,
                        double from,
                        double length,
                        const HybridSimulationOptions& how,
                        ResimulatedPhase* phase,
                        HybridSimulationResult<Model>* result) {
    const FeedbackLaw<Model> law = TorqueLaw(row);
    const FeedbackLaw<Model> shifted = [&law, from](double s,
                                                    const Vec<double, kN>& a,
                                                    const Vec<double, kN>& b) {
      return law(s + from, a, b);
    };
    if (!SimulateHybrid(model_,
                        Vec<double, kN>(x_.template head<kN>()),
                        Vec<double, kN>(x_.template tail<kN>()),
                        closed_,
                        shifted,
                        length,
                        how,
                        result)) {
      *error_ = "re-simulation of phase " + std::to_string(p) + ": " +
                result->message;
      return false;
    }
    const double offset = solution_.t[row] + from - phase->start;
    for (HybridEvent event : result->events) {
      event.t += offset;
      phase->events.push_back(event);
    }
    x_ << result->q.back(), result->qd.back();
    closed_ = result->closed.back();
    return true;
  }

  // Simulates phase p from its first node with its contacts, interval by
  // interval with `how`, calling after_interval(j, row, result) after
  // interval j (the solution's row `row`).
  template <typename AfterInterval>
  bool SimulateIntervals(int p,
                         const HybridSimulationOptions& how,
                         ResimulatedPhase* phase,
                         const AfterInterval& after_interval) {
    x_ = NodeState(p * m_);
    closed_ = phase->closed;
    for (int j = 0; j < m_; ++j) {
      const size_t row = static_cast<size_t>(p * m_ + j);
      HybridSimulationResult<Model> result;
      if (!SimulateInterval(
              p, row, 0.0, IntervalLength(row), how, phase, &result)) {
        return false;
      }
      after_interval(j, row, result);
    }
    return true;
  }

  // 1. Held: the deviation at the nodes, the lowest gap and force, the
  // largest friction excess.
  bool SimulateHeld(int p, const PhaseEnd& end, ResimulatedPhase* phase) {
    phase->lowest_gap = std::numeric_limits<double>::infinity();
    phase->lowest_normal_force = std::numeric_limits<double>::infinity();
    phase->friction_excess = -std::numeric_limits<double>::infinity();
    const auto inspect =
        [&](int j, size_t row, const HybridSimulationResult<Model>& result) {
          InspectHeldSamples(row, result, phase);
          // The node after this interval; at the phase's end it follows the
          // impact when a foot lands, so only its positions compare.
          const State node = NodeState(row + 1);
          const int compared = (j + 1 == m_ && end.closing != 0) ? kN : 2 * kN;
          for (int i = 0; i < compared; ++i) {
            phase->deviation =
                std::max(phase->deviation, std::abs(x_[i] - node[i]));
          }
        };
    if (!SimulateIntervals(p, held_, phase, inspect)) return false;
    if (phase->lowest_gap_contact < 0) phase->lowest_gap = 0.0;
    if (phase->lowest_normal_force_contact < 0) {
      phase->lowest_normal_force = 0.0;
    }
    if (phase->friction_excess_contact < 0) phase->friction_excess = 0.0;
    return true;
  }

  // The lowest gap of an open foot, the lowest normal force and the largest
  // friction excess of a closed one at the samples of the held simulation
  // of interval `row`.
  void InspectHeldSamples(size_t row,
                          const HybridSimulationResult<Model>& result,
                          ResimulatedPhase* phase) const {
    const FeedbackLaw<Model> law = TorqueLaw(row);
    for (size_t i = 0; i < result.t.size(); ++i) {
      const double t = solution_.t[row] + result.t[i] - phase->start;
      const Vec<double, kC> gaps = model_.ContactGaps(result.q[i]);
      Vec<double, Model::kNumContactForces> lambda =
          Vec<double, Model::kNumContactForces>::Zero();
      if (phase->closed != 0) {
        lambda =
            ConstrainedDynamics(model_,
                                result.q[i],
                                result.qd[i],
                                law(result.t[i], result.q[i], result.qd[i]),
                                phase->closed)
                .lambda;
      }
      for (int c = 0; c < kC; ++c) {
        if (phase->closed >> c & 1u) {
          const double normal = lambda[Model::NormalForceIndex(c)];
          if (normal < phase->lowest_normal_force) {
            phase->lowest_normal_force = normal;
            phase->lowest_normal_force_contact = c;
            phase->lowest_normal_force_time = t;
          }
          const int tangential = Model::TangentialForceIndex(c);
          if (tangential >= 0 && mu_ >= 0.0) {
            const double excess = std::abs(lambda[tangential]) - mu_ * normal;
            if (excess > phase->friction_excess) {
              phase->friction_excess = excess;
              phase->friction_excess_contact = c;
              phase->friction_excess_time = t;
            }
          }
        } else if (gaps[c] < phase->lowest_gap) {
          phase->lowest_gap = gaps[c];
          phase->lowest_gap_contact = c;
          phase->lowest_gap_time = t;
        }
      }
    }
  }

  // 2. With events, looking past the phase's end for the expected events
  // not yet seen; *at_end: the expected events the phase's end state is at
  // (end_event_tolerance), before the simulation looks past the end.
  bool SimulateWithEvents(int p,
                          const PhaseEnd& end,
                          ResimulatedPhase* phase,
                          unsigned* at_end) {
    const auto nothing = [](int, size_t, const HybridSimulationResult<Model>&) {
    };
    if (!SimulateIntervals(p, simulation_, phase, nothing)) return false;
    const size_t last_row = static_cast<size_t>(p * m_ + m_ - 1);
    const Vec<double, kN> q_end = x_.template head<kN>();
    const Vec<double, kN> qd_end = x_.template tail<kN>();
    *at_end = ExpectedEventsAtEnd(
        model_,
        q_end,
        qd_end,
        TorqueLaw(last_row)(IntervalLength(last_row), q_end, qd_end),
        closed_,
        end.closing,
        end.opening,
        options_.end_event_tolerance);
    int seen_so_far = 0;
    for (const HybridEvent& event : phase->events) {
      seen_so_far += IsExpectedEvent(event, end);
    }
    if (seen_so_far < phase->expected_events) {
      HybridSimulationResult<Model> result;
      if (!SimulateInterval(p,
                            last_row,
                            IntervalLength(last_row),
                            options_.event_window,
                            simulation_,
                            phase,
                            &result)) {
        return false;
      }
    }
    return true;
  }

  const Model& model_;
  const double mu_;
  const ShootingSolution& solution_;
  const ResimulationOptions& options_;
  std::string* error_;
  const int m_;                         // intervals per phase
  HybridSimulationOptions simulation_;  // with events
  HybridSimulationOptions held_;        // contacts held, sampled
  // Where the simulation of the current phase has got to.
  State x_;
  unsigned closed_ = 0;
};

template <typename Model>
bool ResimulateForModel(const ProblemSpec& spec,
                        const ShootingSolution& solution,
                        const ResimulationOptions& options,
                        Resimulation* resimulation,
                        std::string* error) {
  typename Model::Parameters parameters;
  if (!ModelParametersOf(spec.model_parameters, &parameters, error)) {
    return false;
  }
  const Model model(parameters);
  // The friction coefficient of the ground (-1: a model without friction).
  double mu = -1.0;
  if constexpr (HasFriction<Model>::value) mu = parameters.mu;
  if (!CheckShootingSolutionShape(
          solution, Model::kNumCoordinates, Model::kNumInputs, error)) {
    *error = "shooting solution of model " + spec.model + ": " + *error;
    return false;
  }
  PhaseResimulator<Model> resimulator(model, mu, solution, options, error);
  *resimulation = Resimulation();
  resimulation->sequence_reproduced = true;
  resimulation->reproduced_up_to_grazes = true;
  WorstPlaces worst;
  for (int p = 0; p < static_cast<int>(solution.phases.size()); ++p) {
    ResimulatedPhase phase;
    if (!resimulator.Resimulate(p, &phase)) return false;
    AddPhase(spec, options, p, std::move(phase), resimulation, &worst);
  }
  resimulation->summary = Summary(*resimulation, worst, mu);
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
