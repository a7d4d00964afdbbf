// The multiple-shooting problem of one solve (ceres_gait/shooting/
// multiple_shooting.h) as a ceres::Problem with its augmented-Lagrangian
// constraints: the parameter memory (the blocks), and the residual blocks
// of the intervals, the boundary, the fixed initial values and the
// coordinate limits. BuildShootingProblem adds them in one fixed order: the
// order of the multipliers a solution records (ShootingSolution::
// multipliers) and of Ceres's residuals, on which the results depend.
//
// The blocks (notation: ceres_gait/residuals/shooting_interval_spec.h): a
// node s [2n] per interval (and a last one for a motion that is not cyclic),
// M + 1 torque nodes [nu] per phase (interval (p, j) runs from torque
// p (M + 1) + j to the next), the phase durations T_p [1] and the total
// duration D [1]; under the interior point (ShootingOptions::method) also
// the work slacks p [L] of every interval (AddWorkSlacks).
//
// Internal to the shooting: not part of the public API.
#ifndef CERES_GAIT_SHOOTING_SHOOTING_TRANSCRIPTION_H_
#define CERES_GAIT_SHOOTING_SHOOTING_TRANSCRIPTION_H_

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ceres/cost_function.h"
#include "ceres/manifold.h"
#include "ceres/problem.h"
#include "ceres_gait/models/model_catalog.h"
#include "ceres_gait/models/model_traits.h"
#include "ceres_gait/numerics/eigen_types.h"
#include "ceres_gait/residuals/closed_contact_state.h"
#include "ceres_gait/residuals/coordinate_limits.h"
#include "ceres_gait/residuals/equal_durations.h"
#include "ceres_gait/residuals/fixed_values.h"
#include "ceres_gait/residuals/shooting_end_contacts.h"
#include "ceres_gait/residuals/shooting_impact_impulse.h"
#include "ceres_gait/residuals/shooting_interval.h"
#include "ceres_gait/residuals/shooting_interval_flow.h"
#include "ceres_gait/residuals/shooting_interval_interior.h"
#include "ceres_gait/residuals/shooting_interval_spec.h"
#include "ceres_gait/residuals/shooting_node_constraints.h"
#include "ceres_gait/residuals/shooting_work_cost.h"
#include "ceres_gait/residuals/shooting_work_slack_rows.h"
#include "ceres_gait/residuals/total_duration.h"
#include "ceres_gait/shooting/multiple_shooting.h"
#include "ceres_gait/shooting/node_spacing.h"
#include "ceres_gait/solvers/constraint_set.h"
#include "ceres_gait/transcription/problem_spec.h"

namespace ceres_gait {
namespace internal {

// The closed set of a phase after the mirror of a half stride (the legs
// swapped); `closed` itself for a model without a mirror.
template <typename Model>
unsigned MirrorClosedSet(unsigned closed) {
  if constexpr (HasMirror<Model>::value) {
    Vec<double, Model::kNumContactForces> indicator =
        Vec<double, Model::kNumContactForces>::Zero();
    for (int c = 0; c < Model::kNumContacts; ++c) {
      if (closed >> c & 1u) indicator[Model::NormalForceIndex(c)] = 1.0;
    }
    const Vec<double, Model::kNumContactForces> mirrored =
        Model::MirrorContactForces(indicator);
    unsigned out = 0;
    for (int c = 0; c < Model::kNumContacts; ++c) {
      if (std::abs(mirrored[Model::NormalForceIndex(c)]) > 0.5) out |= 1u << c;
    }
    return out;
  } else {
    return closed;
  }
}

// The contacts closed at node 0 of a cyclic sequence that never land in the
// cycle: closed in every phase (for a half stride: they and their mirrors).
template <typename Model>
unsigned StanceWithoutTouchdown(const ProblemSpec& spec,
                                const std::vector<ShootingPhase>& phases) {
  unsigned always = phases.front().closed;
  for (const ShootingPhase& phase : phases) {
    always &= phase.closed;
    if (spec.half_stride) always &= MirrorClosedSet<Model>(phase.closed);
  }
  return always;
}

// Whether the motion ends where it starts (periodic, or a half stride that
// ends in the mirror of its start).
inline bool IsCyclic(const ProblemSpec& spec) {
  return spec.periodic || spec.half_stride;
}

// Whether the spec fixes values at node 0.
inline bool StartIsFixed(const ProblemSpec& spec) {
  return !spec.initial_q.empty() || !spec.initial_qd.empty();
}

// Whether a cyclic sequence with nothing fixed at node 0 starts in the
// middle of the phase that joins across the boundary (T_0 = T_last,
// EqualDurations; ShootingOptions::time_gauge) rather than at the legs'
// crossing.
inline bool StartsInMiddleOfPhase(const ProblemSpec& spec,
                                  const std::vector<ShootingPhase>& phases,
                                  const ShootingOptions& options) {
  if (!IsCyclic(spec) || phases.size() < 2 || StartIsFixed(spec)) {
    return false;
  }
  return options.time_gauge == TimeGauge::kMiddleOfPhase ||
         (options.time_gauge == TimeGauge::kAutomatic &&
          (!spec.half_stride || phases.front().closed == 0));
}

// The time gauge applied, as ShootingSolution::time_gauge names it, for a
// start in the middle of a phase or not (StartsInMiddleOfPhase).
inline std::string AppliedTimeGauge(const ProblemSpec& spec,
                                    bool centre_start) {
  return StartIsFixed(spec) || !IsCyclic(spec) ? "fixed"
         : centre_start                        ? "middle"
         : spec.half_stride                    ? "crossing"
                                               : "none";
}

// The entries of a node that ProblemSpec::locked_coordinates hold on every
// node (a coordinate and its rate), in increasing order.
template <typename Model>
std::vector<int> LockedNodeEntries(const ProblemSpec& spec,
                                   const ModelDescription& description) {
  constexpr int kN = Model::kNumCoordinates;
  std::vector<int> locked;
  for (const std::string& name : spec.locked_coordinates) {
    const int i = IndexOf(description.coordinates, name);
    locked.push_back(i);
    locked.push_back(kN + i);
  }
  std::sort(locked.begin(), locked.end());
  return locked;
}

// The problem of one solve: what it is built from, its parameter memory
// (which `problem` refers to: it must not move), the problem and its
// constraints.
template <typename Model>
struct ShootingTranscription {
  static constexpr int kN = Model::kNumCoordinates;
  static constexpr int kNu = Model::kNumInputs;

  // The phases last their guessed durations (at least
  // options.min_phase_duration); `smoothing` points at the softplus width of
  // the work rate, which the flow residuals read at every evaluation.
  ShootingTranscription(const ProblemSpec& spec,
                        const ModelDescription& description,
                        const std::vector<ShootingPhase>& phases,
                        const ShootingOptions& options,
                        const typename Model::Parameters& parameters,
                        const double* smoothing)
      : spec(spec),
        description(description),
        phases(phases),
        options(options),
        parameters(parameters),
        model(parameters),
        num_phases(static_cast<int>(phases.size())),
        m(options.intervals_per_phase),
        cyclic(IsCyclic(spec)),
        centre_start(StartsInMiddleOfPhase(spec, phases, options)),
        num_nodes(num_phases * m + (cyclic ? 0 : 1)),
        nodes(num_nodes, std::vector<double>(2 * kN)),
        torques(num_phases * (m + 1), std::vector<double>(kNu)),
        durations(num_phases),
        locked(LockedNodeEntries<Model>(spec, description)),
        smoothing(smoothing),
        exact_work(options.method == "interior_point") {
    for (int p = 0; p < num_phases; ++p) {
      durations[p] = std::max(phases[p].duration, options.min_phase_duration);
      total_duration += durations[p];
    }
    constraints.set_boundary_scale(1.0);
    constraints.SetPenalty(options.initial_penalty);
  }
  ShootingTranscription(const ShootingTranscription&) = delete;
  ShootingTranscription& operator=(const ShootingTranscription&) = delete;

  // The torque node j of phase p (j = 0 .. M).
  double* torque(int p, int j) { return torques[p * (m + 1) + j].data(); }
  const double* torque(int p, int j) const {
    return torques[p * (m + 1) + j].data();
  }
  // The friction coefficient of the model (0 without friction).
  double mu() const {
    double mu = 0.0;
    if constexpr (HasFriction<Model>::value) mu = parameters.mu;
    return mu;
  }

  const ProblemSpec& spec;
  const ModelDescription& description;
  const std::vector<ShootingPhase>& phases;
  const ShootingOptions& options;
  const typename Model::Parameters parameters;
  const Model model;
  const int num_phases;
  const int m;  // intervals per phase
  const bool cyclic;
  const bool centre_start;  // StartsInMiddleOfPhase
  const int num_nodes;
  std::vector<std::vector<double>> nodes;
  std::vector<std::vector<double>> torques;
  std::vector<double> durations;
  double total_duration = 0.0;
  const std::vector<int> locked;  // LockedNodeEntries
  const double* smoothing;
  // With exact_work (the interior point): the work slacks p [L] of every
  // interval, sized by BuildShootingProblem before any block takes their
  // memory (ShootingWorkSlackRows).
  bool exact_work = false;
  std::vector<std::vector<double>> work_slacks;
  ceres::Problem problem;
  ConstraintSet constraints;
};

// The nodes (with the locked entries set and held, and x of node 0 held on
// a half stride), the phase durations (bounded below by
// options.min_phase_duration) and the total duration, in that order.
template <typename Model>
void AddParameterBlocks(ShootingTranscription<Model>* t) {
  constexpr int kN = Model::kNumCoordinates;
  const ProblemSpec& spec = t->spec;
  // A half stride fixes the average speed, not where the stride is: every
  // condition is invariant under a translation in x (coordinate 0 of a
  // legged model), so x at node 0 is held at its initial value (a gauge).
  bool pin_x = false;
  if constexpr (HasLegs<Model>::value) {
    pin_x = t->options.pin_translation && spec.half_stride &&
            !spec.initial_q.count(t->description.coordinates[0]) &&
            std::find(t->locked.begin(), t->locked.end(), 0) == t->locked.end();
  }
  for (int node = 0; node < t->num_nodes; ++node) {
    t->problem.AddParameterBlock(t->nodes[node].data(), 2 * kN);
    for (int i : t->locked) {
      t->nodes[node][i] =
          i < kN ? spec.initial_q.at(t->description.coordinates[i]) : 0.0;
    }
    std::vector<int> held = t->locked;
    if (node == 0 && pin_x) held.insert(held.begin(), 0);
    if (!held.empty()) {
      t->problem.SetManifold(t->nodes[node].data(),
                             new ceres::SubsetManifold(2 * kN, held));
    }
  }
  for (int p = 0; p < t->num_phases; ++p) {
    t->problem.AddParameterBlock(&t->durations[p], 1);
    t->problem.SetParameterLowerBound(
        &t->durations[p], 0, t->options.min_phase_duration);
  }
  t->problem.AddParameterBlock(&t->total_duration, 1);
}

// What interval j of phase p is, and in *next the node its end must match:
// the next one, or node 0 at the end of a cyclic motion.
template <typename Model>
ShootingIntervalSpec IntervalSpecOf(const ShootingTranscription<Model>& t,
                                    int p,
                                    int j,
                                    int* next) {
  const ShootingOptions& options = t.options;
  const int m = t.m;
  ShootingIntervalSpec interval;
  interval.closed = t.phases[p].closed;
  interval.fraction = IntervalFraction(options.node_spacing, m, j);
  interval.substeps = options.substeps;
  interval.interior_gaps = options.interior_clearance;
  interval.work_terms = options.work_cost_per_stage || t.exact_work;
  interval.raw_work_terms = t.exact_work;
  *next = p * m + j + 1;
  if (j + 1 < m) {
    interval.end = IntervalEnd::kContinue;
  } else if (p + 1 < t.num_phases) {
    interval.end = IntervalEnd::kTransition;
    interval.next_closed = t.phases[p + 1].closed;
  } else if (t.spec.periodic) {
    interval.end = IntervalEnd::kPeriodic;
    *next = 0;
  } else if (t.spec.half_stride) {
    if constexpr (HasLegs<Model>::value) {
      interval.end = IntervalEnd::kMirrored;
      interval.speed = t.spec.speed;
      if (!t.centre_start) {
        interval.left_angle = Model::AlphaIndex(0);
        interval.right_angle = Model::AlphaIndex(1);
      }
      *next = 0;
    }
  } else {
    interval.end = IntervalEnd::kContinue;
  }
  return interval;
}

// The constraints on the flow of interval j of phase p alone, those its
// spec has rows for: a touchdown's impulses, the end contacts of a phase's
// last interval (options.end_contact_constraints: inequalities, and a
// lift-off's lambda_x = 0), the interior clearance; in that order.
template <typename Model>
void AddFlowConstraints(const ShootingIntervalSpec& interval,
                        const std::shared_ptr<ShootingFlow<Model>>& flow,
                        int p,
                        int j,
                        ShootingTranscription<Model>* t) {
  const int index = p * t->m + j;
  const std::vector<double*> flow_blocks = {t->nodes[index].data(),
                                            t->torque(p, j),
                                            t->torque(p, j + 1),
                                            &t->durations[p]};
  const auto add = [&](ceres::CostFunction* constraint,
                       ConstraintGroup group,
                       ConstraintKind kind) {
    t->constraints.AddConstraint(
        constraint, group, index, flow_blocks, &t->problem, kind);
  };
  if (ShootingImpactImpulse<Model>::Rows(interval) > 0) {
    add(ShootingImpactImpulse<Model>::Create(
            t->model, interval, t->smoothing, flow),
        ConstraintGroup::kContact,
        ConstraintKind::kInequality);
  }
  if (t->options.end_contact_constraints && j + 1 == t->m) {
    for (const auto& [which, kind] :
         {std::pair(EndContactRows::kInequalities, ConstraintKind::kInequality),
          std::pair(EndContactRows::kLiftOffTangential,
                    ConstraintKind::kEquality)}) {
      if (ShootingEndContacts<Model>::Rows(interval, which) == 0) continue;
      add(ShootingEndContacts<Model>::Create(
              t->model, interval, t->mu(), which, t->smoothing, flow),
          ConstraintGroup::kEndContact,
          kind);
    }
  }
  if (ShootingIntervalInterior<Model>::Rows(interval) > 0) {
    add(ShootingIntervalInterior<Model>::Create(
            t->model, interval, t->smoothing, flow),
        ConstraintGroup::kInterior,
        ConstraintKind::kInequality);
  }
}

// The exact work of interval j of phase p (ShootingWorkSlackRows): its
// slacks p [L] >= 0, started at max(scale w_l, 0) at the current point; the
// rows scale w_l - p_l <= 0; the cost sum_l p_l.
template <typename Model>
void AddWorkSlacks(const ShootingIntervalSpec& interval,
                   const std::shared_ptr<ShootingFlow<Model>>& flow,
                   int p,
                   int j,
                   ShootingTranscription<Model>* t) {
  const int index = p * t->m + j;
  std::vector<double>& slacks = t->work_slacks[index];
  slacks.assign(NumWorkTerms<Model>(interval), 0.0);
  const int size = static_cast<int>(slacks.size());
  t->problem.AddParameterBlock(slacks.data(), size);
  for (int l = 0; l < size; ++l) {
    t->problem.SetParameterLowerBound(slacks.data(), l, 0.0);
  }
  const std::vector<double*> blocks = {t->nodes[index].data(),
                                       t->torque(p, j),
                                       t->torque(p, j + 1),
                                       &t->durations[p],
                                       &t->total_duration,
                                       slacks.data()};
  ceres::CostFunction* rows = ShootingWorkSlackRows<Model>::Create(
      t->model,
      interval,
      t->smoothing,
      t->spec.cost == "cost_of_transport" ? t->spec.speed : 0.0,
      flow);
  // At p = 0 the rows are the scaled work terms.
  std::vector<double> works(size, 0.0);
  if (rows->Evaluate(blocks.data(), works.data(), nullptr)) {
    for (int l = 0; l < size; ++l) slacks[l] = std::max(works[l], 0.0);
  }
  t->constraints.AddConstraint(rows,
                               ConstraintGroup::kWork,
                               index,
                               blocks,
                               &t->problem,
                               ConstraintKind::kInequality);
  t->problem.AddResidualBlock(new SlackSumCost(size), nullptr, {slacks.data()});
}

// The blocks of interval j of phase p: its end's rows, its start node's
// contact inequalities, the constraints on its flow and its work cost
// (unless the spec's cost is "none"), in that order.
template <typename Model>
void AddInterval(int p, int j, ShootingTranscription<Model>* t) {
  const int index = p * t->m + j;
  int next = 0;
  const ShootingIntervalSpec interval = IntervalSpecOf(*t, p, j, &next);
  // The constraint and the work cost share one integration.
  const auto flow = std::make_shared<ShootingFlow<Model>>(t->model, interval);
  // The interior point's Hessian differences every block of the interval at
  // the same perturbed points of the flow's inputs: keep them all.
  if (t->exact_work) {
    flow->set_jacobian_cache_size(2 * ShootingFlow<Model>::kInputs + 2);
  }
  t->constraints.AddConstraint(
      ShootingInterval<Model>::Create(t->model, interval, t->smoothing, flow),
      ConstraintGroup::kDynamics,
      index,
      {t->nodes[index].data(),
       t->torque(p, j),
       t->torque(p, j + 1),
       &t->durations[p],
       t->nodes[next].data(),
       &t->total_duration},
      &t->problem);
  t->constraints.AddConstraint(ShootingNodeConstraints<Model>::Create(
                                   t->model, t->phases[p].closed, t->mu()),
                               ConstraintGroup::kContact,
                               index,
                               {t->nodes[index].data(), t->torque(p, j)},
                               &t->problem,
                               ConstraintKind::kInequality);
  AddFlowConstraints(interval, flow, p, j, t);
  if (t->spec.cost != "none" && t->exact_work) {
    AddWorkSlacks(interval, flow, p, j, t);
  } else if (t->spec.cost != "none") {
    t->problem.AddResidualBlock(
        ShootingWorkCost<Model>::Create(
            t->model,
            interval,
            t->smoothing,
            t->spec.cost == "cost_of_transport" ? t->spec.speed : 0.0,
            flow),
        nullptr,
        {t->nodes[index].data(),
         t->torque(p, j),
         t->torque(p, j + 1),
         &t->durations[p],
         &t->total_duration});
  }
}

// The boundary: D = sum_p T_p, the time gauge of a start in the middle of a
// phase, the contacts of a start in stance, and the fixed initial values
// (those not locked), in that order.
template <typename Model>
void AddBoundaryConditions(ShootingTranscription<Model>* t) {
  constexpr int kN = Model::kNumCoordinates;
  const ProblemSpec& spec = t->spec;
  std::vector<double*> blocks = {&t->total_duration};
  for (double& duration : t->durations) blocks.push_back(&duration);
  t->constraints.AddConstraint(new TotalDuration(t->num_phases),
                               ConstraintGroup::kBoundary,
                               0,
                               blocks,
                               &t->problem);
  // With nothing fixed at node 0 the start may lie anywhere along the phase
  // that joins across the boundary: it is held in its middle.
  if (t->centre_start) {
    t->constraints.AddConstraint(
        new EqualDurations,
        ConstraintGroup::kBoundary,
        0,
        {&t->durations[0], &t->durations[t->num_phases - 1]},
        &t->problem);
  }
  // A sequence that starts in stance starts on the ground, at rest there.
  // On a cyclic problem that follows from the boundary for every foot that
  // lands somewhere in the cycle (its touchdown row and impact put it on the
  // ground at rest, the constrained dynamics keep it there, and the
  // periodic or mirrored end carries that to node 0): the rows are then
  // redundant, and inconsistent with the end rows by the integration error.
  const unsigned pinned = t->cyclic
                              ? StanceWithoutTouchdown<Model>(spec, t->phases)
                              : t->phases.front().closed;
  if (pinned != 0) {
    t->constraints.AddConstraint(
        ClosedContactState<Model>::Create(t->model, pinned),
        ConstraintGroup::kBoundary,
        0,
        {t->nodes[0].data()},
        &t->problem);
  }
  // Fixed initial values.
  const auto is_locked = [t](int i) {
    return std::find(t->locked.begin(), t->locked.end(), i) != t->locked.end();
  };
  std::vector<std::pair<int, double>> fixed;
  for (const auto& [name, value] : spec.initial_q) {
    const int i = IndexOf(t->description.coordinates, name);
    if (!is_locked(i)) fixed.emplace_back(i, value);
  }
  for (const auto& [name, value] : spec.initial_qd) {
    const int i = IndexOf(t->description.coordinates, name);
    if (!is_locked(kN + i)) fixed.emplace_back(kN + i, value);
  }
  if (!fixed.empty()) {
    t->constraints.AddConstraint(FixedValues<2 * kN>::Create(fixed),
                                 ConstraintGroup::kBoundary,
                                 0,
                                 {t->nodes[0].data()},
                                 &t->problem);
  }
}

// The spec's coordinate limits at every node.
template <typename Model>
void AddCoordinateLimits(ShootingTranscription<Model>* t) {
  constexpr int kN = Model::kNumCoordinates;
  if (t->spec.coordinate_limits.empty()) return;
  std::vector<typename CoordinateLimits<2 * kN>::Limit> limits;
  for (const auto& [name, range] : t->spec.coordinate_limits) {
    limits.push_back({IndexOf(t->description.coordinates, name),
                      0.5 * (range.first + range.second),
                      0.5 * (range.second - range.first)});
  }
  for (int node = 0; node < t->num_nodes; ++node) {
    t->constraints.AddConstraint(CoordinateLimits<2 * kN>::Create(limits),
                                 ConstraintGroup::kLimits,
                                 node,
                                 {t->nodes[node].data()},
                                 &t->problem,
                                 ConstraintKind::kInequality);
  }
}

// The whole problem on the parameter memory as it stands (the start): the
// parameter blocks, then every interval's blocks in time order, the
// boundary and the limits.
template <typename Model>
void BuildShootingProblem(ShootingTranscription<Model>* t) {
  AddParameterBlocks(t);
  if (t->exact_work) t->work_slacks.resize(t->num_phases * t->m);
  for (int p = 0; p < t->num_phases; ++p) {
    for (int j = 0; j < t->m; ++j) AddInterval(p, j, t);
  }
  AddBoundaryConditions(t);
  AddCoordinateLimits(t);
}

}  // namespace internal
}  // namespace ceres_gait

#endif  // CERES_GAIT_SHOOTING_SHOOTING_TRANSCRIPTION_H_
