// Re-simulating a multiple-shooting solution with the event-driven
// simulation (shooting/hybrid_simulation.h): does the dynamics, driven by
// the solution's torques, do what the prescribed sequence says?
//
// Phase by phase: from the shooting node at the start of phase p (after the
// impact that opens it), each interval of the phase is simulated in turn
// from the simulation's own state, under the interval's linear torque
// tau(t) = (1 - a) tau_j + a tau_j+1, a = (t - t_j) / (t_j+1 - t_j), with
// Dormand-Prince 5(4) and event location. Restarting every phase at its node
// keeps the open-loop divergence of an unstable gait (a walk) to one phase;
// within a phase it is the state deviation reported:
//
//   deviation = max over the phase's nodes of max_i |x_sim,i - x_node,i|
//
// (x = (q, q'), at every node of the phase after the first, and at the end
// of the phase before its event).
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
// simulation releases) is listed as extra.
#ifndef CERES_GAIT_SHOOTING_RESIMULATION_H_
#define CERES_GAIT_SHOOTING_RESIMULATION_H_

#include <string>
#include <vector>

#include "ceres_gait/problem_spec.h"
#include "shooting/hybrid_simulation.h"
#include "shooting/multiple_shooting.h"

namespace ceres_gait {

struct ResimulationOptions {
  // Local error tolerances of the simulation (HybridSimulationOptions).
  double relative_tolerance = 1e-10;
  double absolute_tolerance = 1e-12;
  // How far from a phase's end its events may be [sqrt(l0/g)], and how far
  // past the end the simulation looks for them.
  double event_window = 1e-2;
};

struct ResimulatedPhase {
  unsigned closed = 0;  // the phase's contacts
  double start = 0.0;   // its start time in the solution
  double duration = 0.0;
  double deviation = 0.0;  // the state deviation at its nodes
  // Events seen, with times from the phase's start, in time order.
  std::vector<HybridEvent> events;
  int expected_events = 0;        // opening the next phase
  int matched_events = 0;         // of those, seen inside the window
  double max_event_offset = 0.0;  // largest |t_event - duration| of those
  int unexpected_events = 0;      // before the window
  int extra_events = 0;           // inside the window, not expected
};

struct Resimulation {
  std::vector<ResimulatedPhase> phases;
  double max_deviation = 0.0;
  double max_event_offset = 0.0;
  // Every expected event seen inside its window and no unexpected one.
  bool sequence_reproduced = false;
  int extra_events = 0;
  // One line: what agreed and what did not, with the worst phase.
  std::string summary;
};

// Re-simulates `solution`, a shooting solution of `spec`. False with *error
// for a solution of another model, or a simulation that fails (its message).
bool ResimulateShootingSolution(const ProblemSpec& spec,
                                const ShootingSolution& solution,
                                const ResimulationOptions& options,
                                Resimulation* resimulation,
                                std::string* error);

}  // namespace ceres_gait

#endif  // CERES_GAIT_SHOOTING_RESIMULATION_H_
