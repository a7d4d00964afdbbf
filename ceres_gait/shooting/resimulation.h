// Re-simulating a multiple-shooting solution with the event-driven
// simulation (ceres_gait/shooting/hybrid_simulation.h): does the dynamics,
// driven by the solution's torques, do what the prescribed sequence says?
//
// Phase by phase: from the shooting node at the start of phase p (after the
// impact that opens it), each interval of the phase is simulated in turn
// from the simulation's own state, under the interval's linear torque
// tau(t) = (1 - a) tau_j + a tau_j+1, a = (t - t_j) / (t_j+1 - t_j), with
// Dormand-Prince 5(4). Restarting every phase at its node keeps the
// open-loop divergence of an unstable gait (a walk) to one phase. Each phase
// is simulated twice:
//
// 1. With its contacts held (HybridSimulationOptions::hold_contacts): the
//    dynamics the shooting intervals integrate, sampled at least every
//    `sample_step`. Reported: the state deviation
//
//      deviation = max over the phase's nodes of max_i |x_sim,i - x_node,i|
//
//    (x = (q, q'), at every node of the phase after the first, positions
//    only at a last node that follows an impact), the lowest gap phi_y of
//    the open feet (negative: a swing foot below the ground between the
//    points where the shooting holds clearance), the lowest normal force
//    lambda_y of the closed feet (negative: a stance foot pulling on the
//    ground) and the largest friction excess |lambda_x| - mu lambda_y of
//    the closed feet (positive: a stance foot outside its friction cone
//    between the nodes, where the shooting holds the cone), each with its
//    foot and time.
// 2. With event location, as the hybrid dynamics would run.
//
// Events: the phase must end with the event that opens the next phase (the
// touchdowns of the feet that close, the lift-offs of the feet that open;
// none where the last phase of a cyclic sequence joins the first). An event
// earlier than `event_window` before the phase's end is unexpected: the
// sequence is not what the dynamics does (a swing foot that scuffs, a stance
// foot that lifts off early). When the expected event has not happened by
// the phase's end, the simulation goes on past it with the last interval's
// torque extrapolated, for at most `event_window`. Each expected event's
// time against the phase's end is its offset (negative: early). Any other
// event inside the window (e.g. a foot that an impact unloads and the
// simulation releases) is listed as extra. A phase whose first event is an
// unexpected touchdown of a swing foot, and whose swing feet the held
// simulation keeps within `graze_depth` below the ground, is grazed: the
// sequence is then reproduced up to grazes. An expected event that the
// simulation does not cross but that the phase ends at (a foot landing with
// no approach velocity, whose gap goes to zero without crossing) is matched
// at the end (ExpectedEventsAtEnd).
#ifndef CERES_GAIT_SHOOTING_RESIMULATION_H_
#define CERES_GAIT_SHOOTING_RESIMULATION_H_

#include <cmath>
#include <string>
#include <vector>

#include "ceres_gait/models/contact_dynamics.h"
#include "ceres_gait/shooting/hybrid_simulation.h"
#include "ceres_gait/shooting/multiple_shooting.h"
#include "ceres_gait/transcription/problem_spec.h"

namespace ceres_gait {

struct ResimulationOptions {
  // Local error tolerances of the simulation (HybridSimulationOptions).
  double relative_tolerance = 1e-10;
  double absolute_tolerance = 1e-12;
  // How far from a phase's end its events may be [sqrt(l0/g)], and how far
  // past the end the simulation looks for them.
  double event_window = 1e-2;
  // How far below the ground [l0] a swing foot of the held simulation may
  // go for an unexpected touchdown to count as a graze: the optimum skims
  // the ground with its swing foot, and between the RK4 points where the
  // shooting holds clearance it dips by about a h^2 / 8 (h the RK4 step, a
  // the foot's vertical acceleration); the event-driven simulation takes
  // such a touch for a touchdown.
  double graze_depth = 1e-4;
  // Largest step of the held simulation [sqrt(l0/g)]: the lowest gap and
  // force are those at its samples.
  double sample_step = 1e-3;
  // An expected event that the simulation does not cross but ends the phase
  // at: the landing foot within this of the ground [l0], or the leaving
  // foot's normal force within this of zero [m0 g]. The optimum lands a
  // foot with no approach velocity where it can (an impact loses energy):
  // measured on the biped's v = 1.0 run on 64 intervals, the foot ended its
  // flight 3.8e-10 above the ground and never crossed.
  double end_event_tolerance = 1e-6;
};

struct ResimulatedPhase {
  unsigned closed = 0;  // the phase's contacts
  double start = 0.0;   // its start time in the solution
  double duration = 0.0;
  double deviation = 0.0;  // the state deviation at its nodes (held)
  // The lowest gap of an open foot and the lowest normal force of a closed
  // one in the held simulation, with foot and time from the phase's start
  // (foot -1: the phase has no open, or no closed, foot).
  double lowest_gap = 0.0;
  int lowest_gap_contact = -1;
  double lowest_gap_time = 0.0;
  double lowest_normal_force = 0.0;
  int lowest_normal_force_contact = -1;
  double lowest_normal_force_time = 0.0;
  // The largest |lambda_x| - mu lambda_y of a closed foot (foot -1: none
  // closed, or a model without friction).
  double friction_excess = 0.0;
  int friction_excess_contact = -1;
  double friction_excess_time = 0.0;
  // Events seen, with times from the phase's start, in time order.
  std::vector<HybridEvent> events;
  int expected_events = 0;        // opening the next phase
  int matched_events = 0;         // of those, seen inside the window
  double max_event_offset = 0.0;  // largest |t_event - duration| of those
  int unexpected_events = 0;      // before the window
  int extra_events = 0;           // inside the window, not expected
  // Of the matched events, those the phase ends at without crossing
  // (ResimulationOptions::end_event_tolerance).
  int events_at_end = 0;
  // Not reproduced, but the first event is an unexpected touchdown of a
  // swing foot, and held, the phase's swing feet stay within graze_depth
  // of the ground.
  bool grazed = false;
};

struct Resimulation {
  std::vector<ResimulatedPhase> phases;
  double max_deviation = 0.0;
  double max_event_offset = 0.0;
  // Over the phases: the deepest swing foot below the ground and the
  // strongest pull of a stance foot, max(0, -lowest), in the held simulation.
  double max_penetration = 0.0;
  double max_pull = 0.0;
  // The largest friction excess of a stance foot, max(0, excess), held.
  double max_friction_excess = 0.0;
  // Every expected event seen inside its window and no unexpected one.
  bool sequence_reproduced = false;
  // Every phase reproduced or grazed.
  bool reproduced_up_to_grazes = false;
  int extra_events = 0;
  int events_at_end = 0;  // ResimulatedPhase::events_at_end, summed
  // One line: what agreed and what did not, with the worst phase.
  std::string summary;
};

// The expected events (touchdowns of the contacts in `closing`, lift-offs
// of those in `opening`) that the state (q, q') with the contacts `closed`
// and torques tau is at: an open contact of `closing` within `tolerance` of
// the ground, or a closed contact of `opening` whose normal force of the
// constrained dynamics is within `tolerance` of zero. One bit per contact.
template <typename Model>
unsigned ExpectedEventsAtEnd(const Model& model,
                             const Vec<double, Model::kNumCoordinates>& q,
                             const Vec<double, Model::kNumCoordinates>& qd,
                             const Vec<double, Model::kNumInputs>& tau,
                             unsigned closed,
                             unsigned closing,
                             unsigned opening,
                             double tolerance) {
  const auto gaps = model.ContactGaps(q);
  Vec<double, Model::kNumContactForces> lambda =
      Vec<double, Model::kNumContactForces>::Zero();
  if (closed != 0) {
    lambda = ConstrainedDynamics(model, q, qd, tau, closed).lambda;
  }
  unsigned at_end = 0;
  for (int c = 0; c < Model::kNumContacts; ++c) {
    const bool open = !(closed >> c & 1u);
    const bool landed =
        (closing >> c & 1u) && open && std::abs(gaps[c]) <= tolerance;
    const bool left = (opening >> c & 1u) && !open &&
                      std::abs(lambda[Model::NormalForceIndex(c)]) <= tolerance;
    if (landed || left) at_end |= 1u << c;
  }
  return at_end;
}

// A few words on the outcome: "reproduced", "reproduced up to grazes
// (1.2e-05 deep)" with the deepest penetration, or "NOT reproduced".
std::string ResimulationVerdict(bool sequence_reproduced,
                                bool reproduced_up_to_grazes,
                                double max_penetration);

// Re-simulates `solution`, a shooting solution of `spec`. False with *error
// for a solution of another model, or a simulation that fails (its message).
bool ResimulateShootingSolution(const ProblemSpec& spec,
                                const ShootingSolution& solution,
                                const ResimulationOptions& options,
                                Resimulation* resimulation,
                                std::string* error);

}  // namespace ceres_gait

#endif  // CERES_GAIT_SHOOTING_RESIMULATION_H_
