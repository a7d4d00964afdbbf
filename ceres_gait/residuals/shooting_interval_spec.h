// What one interval of the multiple-shooting reference
// (ceres_gait/shooting/multiple_shooting.h) is, shared by its residuals: the
// phase's contacts, the interval's share of the phase, the integrator's steps
// and the kind of its end.
//
// The notation of the shooting residuals. A phase p has a constant set C_p
// of closed contacts, a free duration T_p and M_p shooting intervals of
// length T_p / M_p (or graded: ceres_gait/shooting/node_spacing.h); each
// interval j has a node state s = (q, q') [2n] and the torques tau_j,
// tau_j+1 [nu] at its ends, between which the torque is linear (each phase
// has M_p + 1 torque nodes, so torques may jump at events). D [1] is the
// total duration sum_p T_p. Units are the model's: s in those of its
// coordinates and their rates, tau in its torques and forces, T_p and D in
// its time.
//
// The residuals, one per file:
//   ceres_gait/residuals/shooting_interval_flow.h      the interval's flow
//   ceres_gait/residuals/shooting_flow_residual.h      their common base
//   ceres_gait/residuals/shooting_interval.h           continuity, events
//   ceres_gait/residuals/shooting_work_cost.h          the positive work
//   ceres_gait/residuals/shooting_work_slack_rows.h    the same, exact
//   ceres_gait/residuals/shooting_impact_impulse.h     impulses at touchdown
//   ceres_gait/residuals/shooting_interval_interior.h  clearance in between
//   ceres_gait/residuals/shooting_end_contacts.h       a phase's end state
//   ceres_gait/residuals/shooting_node_constraints.h   a node's contacts
//   ceres_gait/residuals/closed_contact_state.h        a node on the ground
//   ceres_gait/residuals/total_duration.h              D = sum_p T_p
//   ceres_gait/residuals/equal_durations.h             the time gauge
#ifndef CERES_GAIT_RESIDUALS_SHOOTING_INTERVAL_SPEC_H_
#define CERES_GAIT_RESIDUALS_SHOOTING_INTERVAL_SPEC_H_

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
  // Whether those terms are the raw powers (h / 6) b_k tau_m u_m' instead of
  // their softplus (the rows of the work slacks, ShootingWorkSlackRows).
  bool raw_work_terms = false;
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

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_SHOOTING_INTERVAL_SPEC_H_
