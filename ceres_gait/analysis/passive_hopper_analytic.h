// PassiveHopperAnalytic: the semi-analytic event solution of the passive 1-D
// hopper (ceres_gait/models/hopper1d.h), used as an exact reference for the
// trajectory optimiser and the simulators. The leg motor is locked (u_l = 0,
// u_l' = 0) and the leg is undamped (zeta_l = 0). The hopper is dropped from
// rest at height y(0) = y0 with the spring unloaded (l(0) = l0, l'(0) = 0).
// Every phase is a closed-form expression (polynomials, cos and sin); only the
// event times are found numerically, as roots of closed-form functions (a
// fine scan for the first sign change, with a check of the minima between
// scan points so that grazing events are not skipped, then bisection to full
// double precision). The result is exact to rounding, which makes it a check
// of both the contact model and the transcription.
//
// Notation: M = m_mb + m3, mu = m_mb m3 / M, F = k_l (l0 - l) the spring force,
// y_f = y - l the foot-centre height, phi = y_f - r_foot the foot gap, and
// tau = t - t_k the time since the start of the current phase.
//
// Flight (phi > 0, lambda_y = 0). The centre of mass Y = y - (m3 / M) l
// falls ballistically and the leg length oscillates about l0 (both bodies
// feel gravity equally, so the spring is unloaded at equilibrium):
//   Y(tau) = Y_k + V_k tau - g tau^2 / 2,         V_k = y'_k - (m3 / M) l'_k,
//   l(tau) = l0 + a cos(w_f tau) + (b / w_f) sin(w_f tau),
//   a = l_k - l0,  b = l'_k,  w_f = sqrt(k_l / mu),
//   y = Y + (m3 / M) l,  y_f = Y - (m_mb / M) l.
// The gap is evaluated in a form that is accurate near a lift-off, where it
// starts as c tau^3:
//   phi(tau) = phi_k + v_k tau - g tau^2 / 2
//              + (m_mb / M) [b (tau - sin(w_f tau) / w_f)
//                            + 2 a sin^2(w_f tau / 2)],
// with v_k = y'_k - l'_k the foot velocity at the start of the phase.
//
// Touchdown: the first tau > 0 at which phi falls to 0 from above. The impact
// is plastic: y' is continuous and the foot stops, l'+ = y'-; the energy
// falls by the foot's kinetic energy m3 (y'- - l'-)^2 / 2.
//
// Stance (phi = 0, foot at rest, l = y - r_foot). The main body is a harmonic
// oscillator m_mb y'' = -m_mb g + k_l (l0 - l):
//   y(tau) = y_eq + a cos(w_s tau) + (b / w_s) sin(w_s tau),
//   y_eq = l0 + r_foot - m_mb g / k_l,  a = y_k - y_eq,  b = y'_k,
//   w_s = sqrt(k_l / m_mb),
// and the contact force is the one that holds the foot in equilibrium,
//   lambda_y = m3 g + k_l (l0 - l) = M g - k_l (y - y_eq).
// If lambda_y <= 0 right after an impact, the foot leaves again at once (a
// zero-length stance: a lift-off at the touchdown time).
//
// Lift-off: the first tau > 0 at which lambda_y falls to 0 (the spring is
// then in tension, l = l0 + m3 g / k_l). y' is continuous and the foot starts
// at rest on the ground (l' = y'), so the next flight starts with phi = 0 and
// an internal foot oscillation; the first scan point is a small step after
// the lift-off and a touchdown is accepted only after phi has been positive,
// so the lift-off itself is not taken for a touchdown.
//
// Energy, foot gap and foot velocity follow Hopper1D (KineticEnergy and
// PotentialEnergy with u_l = 0).
#ifndef CERES_GAIT_ANALYSIS_PASSIVE_HOPPER_ANALYTIC_H_
#define CERES_GAIT_ANALYSIS_PASSIVE_HOPPER_ANALYTIC_H_

#include <string>
#include <vector>

#include "ceres_gait/models/hopper1d.h"

namespace ceres_gait {

struct PassiveHopperState {
  double t = 0.0;
  double y = 0.0;              // main-body height
  double l = 0.0;              // leg length
  double yd = 0.0;             // y'
  double ld = 0.0;             // l'
  double lambda_y = 0.0;       // contact force (0 in flight)
  double foot_gap = 0.0;       // y - l - r_foot
  double foot_velocity = 0.0;  // y' - l'
  double energy = 0.0;         // Hopper1D kinetic + potential energy
  bool in_contact = false;
};

struct PassiveHopperEvent {
  double t = 0.0;
  enum class Kind { kTouchdown, kLiftoff } kind = Kind::kTouchdown;
};

class PassiveHopperAnalytic {
 public:
  // Builds the solution on [0, duration] for the hopper dropped from rest at
  // y(0) = initial_height with l(0) = l0. Returns false (with *error, when
  // non-null) when the parameters are invalid, zeta_l != 0, the duration is
  // not positive and finite, the foot does not start above the ground
  // (initial_height <= l0 + r_foot) or the events accumulate (more than
  // kMaxEvents).
  static bool Create(const Hopper1DParameters& p,
                     double initial_height,
                     double duration,
                     PassiveHopperAnalytic* out,
                     std::string* error);

  static constexpr int kMaxEvents = 100000;

  // All events in [0, duration], in time order. A zero-length stance appears
  // as a touchdown and a lift-off at the same time.
  const std::vector<PassiveHopperEvent>& events() const { return events_; }

  // The exact state at time t, clamped to [0, duration]. Right-continuous at
  // events: at a touchdown time it returns the after-impact values.
  PassiveHopperState StateAt(double t) const;
  // The left limit of the state at t (the before-impact values at a
  // touchdown time); equal to StateAt(t) away from events.
  PassiveHopperState StateBefore(double t) const;

  const Hopper1DParameters& parameters() const { return parameters_; }
  double initial_height() const { return initial_height_; }
  double duration() const { return duration_; }
  double flight_frequency() const { return flight_frequency_; }  // w_f
  double stance_frequency() const { return stance_frequency_; }  // w_s

 private:
  // One phase of motion, described by its state at t_begin (after any
  // impact at t_begin).
  struct Phase {
    double t_begin = 0.0;
    double t_end = 0.0;
    bool in_contact = false;
    double y = 0.0;
    double l = 0.0;
    double yd = 0.0;
    double ld = 0.0;
    // Foot gap at t_begin: exactly 0 for a flight that starts on the ground.
    double gap = 0.0;
  };

  // The state of `phase` at t = phase.t_begin + tau.
  PassiveHopperState Evaluate(const Phase& phase, double tau) const;
  // Foot gap and foot velocity of a flight phase, and contact force and its
  // rate of a stance phase: the event function of the phase and its
  // derivative.
  double EventFunction(const Phase& phase, double tau) const;
  double EventFunctionRate(const Phase& phase, double tau) const;
  // The first tau in (0, tau_max] at which the event function falls to 0
  // from above, or a negative value when there is none.
  double FindEvent(const Phase& phase, double tau_max) const;
  bool Build(std::string* error);

  Hopper1DParameters parameters_;
  double initial_height_ = 0.0;
  double duration_ = 0.0;
  double flight_frequency_ = 0.0;
  double stance_frequency_ = 0.0;
  double scan_step_ = 0.0;
  std::vector<Phase> phases_;
  std::vector<PassiveHopperEvent> events_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_ANALYSIS_PASSIVE_HOPPER_ANALYTIC_H_
