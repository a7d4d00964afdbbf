#include "ceres_gait/shooting/multiple_shooting.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>
#include <utility>

#include "ceres/ceres.h"
#include "ceres_gait/models/contact_dynamics.h"
#include "ceres_gait/models/model_catalog.h"
#include "ceres_gait/models/model_dispatch.h"
#include "ceres_gait/models/model_parameters.h"
#include "ceres_gait/models/model_traits.h"
#include "ceres_gait/numerics/fixed_size_cholesky.h"
#include "ceres_gait/numerics/runge_kutta.h"
#include "ceres_gait/residuals/augmented_lagrangian_cost_function.h"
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
#include "ceres_gait/residuals/total_duration.h"
#include "ceres_gait/solvers/constraint_set.h"
#include "ceres_gait/solvers/newton_minimizer.h"

namespace ceres_gait {

const char* ToString(TimeGauge gauge) {
  switch (gauge) {
    case TimeGauge::kLegCrossing:
      return "crossing";
    case TimeGauge::kMiddleOfPhase:
      return "middle";
    case TimeGauge::kAutomatic:
      break;
  }
  return "auto";
}

bool ParseTimeGauge(const std::string& text, TimeGauge* gauge) {
  for (TimeGauge g : {TimeGauge::kAutomatic,
                      TimeGauge::kLegCrossing,
                      TimeGauge::kMiddleOfPhase}) {
    if (text == ToString(g)) {
      *gauge = g;
      return true;
    }
  }
  return false;
}

bool ShootingOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& what) {
    *error = "shooting options: " + what;
    return false;
  };
  if (intervals_per_phase < 1) return fail("intervals_per_phase must be >= 1");
  if (substeps < 1) return fail("substeps must be >= 1");
  if (!(contact_threshold > 0.0)) return fail("contact_threshold must be > 0");
  if (!(final_smoothing > 0.0 && initial_smoothing >= final_smoothing)) {
    return fail("need initial_smoothing >= final_smoothing > 0");
  }
  if (!(initial_penalty > 0.0 && max_penalty >= initial_penalty)) {
    return fail("need max_penalty >= initial_penalty > 0");
  }
  if (!(finer_grid_smoothing > 0.0)) {
    return fail("finer_grid_smoothing must be > 0");
  }
  if (!(smoothing_violation > 0.0)) {
    return fail("smoothing_violation must be > 0");
  }
  if (!(tolerance > 0.0)) return fail("tolerance must be > 0");
  if (!(objective_tolerance > 0.0)) {
    return fail("objective_tolerance must be > 0");
  }
  if (!(creep_tolerance > 0.0)) return fail("creep_tolerance must be > 0");
  if (creep_outer_iterations < 1) {
    return fail("creep_outer_iterations must be >= 1");
  }
  if (max_smoothing_restarts < 0) {
    return fail("max_smoothing_restarts must be >= 0");
  }
  if (max_outer_iterations < 1) {
    return fail("max_outer_iterations must be >= 1");
  }
  if (newton_iterations < 0) return fail("newton_iterations must be >= 0");
  if (max_iterations_per_solve < 1) {
    return fail("max_iterations_per_solve must be >= 1");
  }
  if (num_threads < 1) return fail("num_threads must be >= 1");
  if (!(min_phase_duration > 0.0) || !std::isfinite(min_phase_duration)) {
    return fail("min_phase_duration must be finite and > 0");
  }
  return true;
}

namespace {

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

// Whether a cyclic sequence ends in the contact state it starts in (after
// the mirror for a half stride); any sequence of a problem that is not
// cyclic does.
template <typename Model>
bool SequenceCloses(const ProblemSpec& spec,
                    const std::vector<ShootingPhase>& phases) {
  if (spec.half_stride) {
    return phases.front().closed ==
           MirrorClosedSet<Model>(phases.back().closed);
  }
  return !spec.periodic || phases.front().closed == phases.back().closed;
}

template <typename Model>
bool SequenceForModel(const ProblemSpec& spec,
                      const Trajectory& collocation,
                      const ShootingOptions& options,
                      std::vector<ShootingPhase>* phases,
                      std::string* error) {
  const int n = collocation.num_knots();
  if (n < 2) {
    *error = "the collocation trajectory has no interval";
    return false;
  }
  phases->clear();
  for (int k = 1; k < n; ++k) {
    unsigned closed = 0;
    for (int c = 0; c < Model::kNumContacts; ++c) {
      if (collocation.lambda(k)[Model::NormalForceIndex(c)] >
          options.contact_threshold) {
        closed |= 1u << c;
      }
    }
    if (phases->empty() || phases->back().closed != closed) {
      phases->push_back({closed, 0.0});
    }
    phases->back().duration += collocation.h_value();
  }
  // A cyclic sequence may start inside a phase (the first and the last run
  // then have the same contacts and join continuously), but not at an event.
  if (!SequenceCloses<Model>(spec, *phases)) {
    *error = std::string("contact sequence: the ") +
             (spec.half_stride ? "half stride" : "periodic motion") +
             " starts and ends in different contact states (an event at the "
             "boundary), which shooting does not support";
    return false;
  }
  return true;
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

// Moves a node of a phase with the contacts `closed` onto their constraint
// manifold: the gaps of closed feet to 0 (minimum-norm Gauss-Newton steps in
// the metric of M) and then their contact-point velocity to 0 (the plastic
// impact map, the M-orthogonal projection). The interpolated collocation
// state is close to, but not on, that manifold (backward Euler holds the
// gap at the knots, so the continuous-time normal velocity of a stance foot
// is off by O(h)).
template <typename Model>
void ProjectOntoContacts(const Model& model,
                         unsigned closed,
                         std::vector<double>* node) {
  constexpr int kN = Model::kNumCoordinates;
  if (closed == 0) return;
  Vec<double, kN> q = ConstVecMap<double, kN>(node->data());
  std::vector<int> normal_rows;
  std::vector<int> contacts;
  for (int c = 0; c < Model::kNumContacts; ++c) {
    if (closed >> c & 1u) {
      normal_rows.push_back(Model::NormalForceIndex(c));
      contacts.push_back(c);
    }
  }
  const int m = static_cast<int>(contacts.size());
  for (int iteration = 0; iteration < 5; ++iteration) {
    const Vec<double, Model::kNumContacts> gaps = model.ContactGaps(q);
    Eigen::VectorXd gap(m);
    for (int i = 0; i < m; ++i) gap[i] = gaps[contacts[i]];
    if (gap.cwiseAbs().maxCoeff() < 1e-13) break;
    const FixedSizeCholesky<double, kN> factor(model.MassMatrix(q));
    const auto closed_jacobian = ClosedJacobian(model, q, factor, normal_rows);
    const Eigen::MatrixXd delassus =
        closed_jacobian.jacobian * closed_jacobian.inverse_mass_jt;
    q -= closed_jacobian.inverse_mass_jt * delassus.llt().solve(gap);
  }
  const Vec<double, kN> qd =
      ImpactMap(model,
                q,
                Vec<double, kN>(ConstVecMap<double, kN>(node->data() + kN)),
                closed)
          .first;
  std::copy(q.data(), q.data() + kN, node->begin());
  std::copy(qd.data(), qd.data() + kN, node->begin() + kN);
}

// Linear interpolation of the collocation trajectory at time t.
void Interpolate(const Trajectory& trajectory,
                 double t,
                 std::vector<double>* q,
                 std::vector<double>* qd) {
  const int n = trajectory.num_knots();
  const int nq = trajectory.num_coordinates();
  const double h = trajectory.h_value();
  const double position = std::clamp(t / h, 0.0, n - 1.0);
  const int k = std::min(static_cast<int>(position), n - 2);
  const double a = position - k;
  q->resize(nq);
  qd->resize(nq);
  for (int i = 0; i < nq; ++i) {
    (*q)[i] = (1 - a) * trajectory.q(k)[i] + a * trajectory.q(k + 1)[i];
    (*qd)[i] = (1 - a) * trajectory.qd(k)[i] + a * trajectory.qd(k + 1)[i];
  }
}

// The exact positive work of one interval: the interval's integration with
// max(P, 0) as the power.
template <typename Model>
double ExactIntervalWork(const Model& model,
                         const Vec<double, 2 * Model::kNumCoordinates>& s,
                         const Vec<double, Model::kNumInputs>& tau_start,
                         const Vec<double, Model::kNumInputs>& tau_end,
                         double length,
                         unsigned closed,
                         int substeps) {
  ShootingIntervalSpec spec;
  spec.closed = closed;
  spec.fraction = 1.0;
  spec.substeps = substeps;
  return IntegrateShootingInterval(
      model,
      spec,
      0.0,
      s.data(),
      tau_start,
      tau_end,
      length,
      /*exact_power=*/true)[2 * Model::kNumCoordinates];
}

// The start of a finer grid on the coarse solution: coarse interval J of
// phase p becomes fine intervals J r ... J r + r - 1 (r = fine / coarse
// intervals per phase; the grids share their node spacing, which nests).
// Their torque nodes sample the coarse interval's
// linear torque, and their nodes are the coarse node integrated along it
// with the fine grid's substeps, so that the start is feasible up to the
// integration error.
template <typename Model>
void StartOnCoarseSolution(const Model& model,
                           const ShootingSolution& coarse,
                           int substeps,
                           const std::vector<double>& durations,
                           std::vector<std::vector<double>>* nodes,
                           std::vector<std::vector<double>>* torques) {
  constexpr int kN = Model::kNumCoordinates;
  constexpr int kNu = Model::kNumInputs;
  const int num_phases = static_cast<int>(coarse.phases.size());
  const int coarse_m = coarse.intervals_per_phase;
  const int m = static_cast<int>(torques->size()) / num_phases - 1;
  const int r = m / coarse_m;
  const NodeSpacing spacing = coarse.node_spacing;
  for (int p = 0; p < num_phases; ++p) {
    for (int big = 0; big < coarse_m; ++big) {
      const int c = p * coarse_m + big;
      const Vec<double, kNu> tau_a =
          ConstVecMap<double, kNu>(coarse.tau[c].data());
      const Vec<double, kNu> tau_b =
          ConstVecMap<double, kNu>(coarse.tau_end[c].data());
      Vec<double, 2 * kN> s;
      s.template head<kN>() = ConstVecMap<double, kN>(coarse.q[c].data());
      s.template tail<kN>() = ConstVecMap<double, kN>(coarse.qd[c].data());
      // Where fine node j lies in coarse interval `big` (0 to 1).
      const double big_start = NodeFraction(spacing, coarse_m, big);
      const double big_length = IntervalFraction(spacing, coarse_m, big);
      const auto within = [&](int j) {
        return (NodeFraction(spacing, m, j) - big_start) / big_length;
      };
      for (int i = 0; i < r; ++i) {
        const int j = big * r + i;
        const Vec<double, kNu> start = tau_a + within(j) * (tau_b - tau_a);
        const Vec<double, kNu> end =
            i + 1 == r
                ? tau_b
                : Vec<double, kNu>(tau_a + within(j + 1) * (tau_b - tau_a));
        const double length = durations[p] * IntervalFraction(spacing, m, j);
        std::copy(start.data(),
                  start.data() + kNu,
                  (*torques)[p * (m + 1) + j].begin());
        if (j + 1 == m) {
          std::copy(end.data(),
                    end.data() + kNu,
                    (*torques)[p * (m + 1) + m].begin());
        }
        std::copy(s.data(), s.data() + 2 * kN, (*nodes)[p * m + j].begin());
        ShootingIntervalSpec interval;
        interval.closed = coarse.phases[p].closed;
        interval.fraction = 1.0;
        interval.substeps = substeps;
        s = IntegrateShootingInterval(model,
                                      interval,
                                      /*delta=*/1.0,  // (the work is unused)
                                      s.data(),
                                      start,
                                      end,
                                      length)
                .template head<2 * kN>();
      }
    }
  }
  // A motion that is not cyclic has a last node of its own.
  if (static_cast<int>(nodes->size()) > num_phases * m) {
    std::copy(
        coarse.q.back().begin(), coarse.q.back().end(), nodes->back().begin());
    std::copy(coarse.qd.back().begin(),
              coarse.qd.back().end(),
              nodes->back().begin() + kN);
  }
}

// The coarse solution's multipliers on the finer grid's blocks (see
// SolveMultipleShootingOnFinerGrid). Blocks are matched by group, node and
// their order among the blocks of that group and node; a block whose
// coarse partner has another size keeps 0.
void TransferMultipliers(const ShootingSolution& coarse,
                         int m,
                         ConstraintSet* constraints) {
  const int coarse_m = coarse.intervals_per_phase;
  const int r = m / coarse_m;
  std::map<std::pair<int, int>, std::vector<const std::vector<double>*>>
      coarse_blocks;
  for (const auto& block : coarse.multipliers) {
    coarse_blocks[{block.group, block.node}].push_back(&block.values);
  }
  std::map<std::pair<int, int>, int> seen;
  for (const ConstraintSet::Block& block : constraints->blocks()) {
    const int group = static_cast<int>(block.group);
    const int order = seen[{group, block.knot}]++;
    const int p = block.knot / m;
    const int j = block.knot % m;
    bool same_time = true;  // the block sits at a time the coarse grid has
    if (block.group == ConstraintGroup::kContact) {
      // Order 0: the node's inequalities (at its start); 1: a touchdown's
      // impulse condition (at its end).
      same_time = order == 0 ? j % r == 0 : (j + 1) % r == 0;
    } else if (block.group == ConstraintGroup::kLimits) {
      same_time = j % r == 0;
    }
    // The continuity multipliers are the costate, continuous in time: every
    // fine interval takes those of the coarse interval it lies in.
    const int coarse_node = block.group == ConstraintGroup::kBoundary
                                ? block.knot
                                : p * coarse_m + j / r;
    const auto found = coarse_blocks.find({group, coarse_node});
    std::vector<double>* target = block.cost->mutable_multipliers();
    if (!same_time || found == coarse_blocks.end() ||
        order >= static_cast<int>(found->second.size()) ||
        found->second[order]->size() != target->size()) {
      continue;
    }
    *target = *found->second[order];
  }
}

template <typename Model>
bool SolveForModel(const ProblemSpec& spec,
                   const ModelDescription& description,
                   const Trajectory* collocation,
                   const ShootingSolution* coarse,
                   const std::vector<ShootingPhase>& phases,
                   const ShootingOptions& options,
                   ShootingSolution* solution,
                   std::string* error) {
  constexpr int kN = Model::kNumCoordinates;
  constexpr int kNu = Model::kNumInputs;
  if (!SequenceCloses<Model>(spec, phases)) {
    *error =
        "contact sequence: a cyclic motion must start in the contact state "
        "it ends in (after the mirror for a half stride)";
    return false;
  }
  const auto start_time = std::chrono::steady_clock::now();
  typename Model::Parameters parameters;
  if (!ModelParametersOf(spec.model_parameters, &parameters, error)) {
    return false;
  }
  const Model model(parameters);
  const int num_phases = static_cast<int>(phases.size());
  const int m = options.intervals_per_phase;
  const bool cyclic = spec.periodic || spec.half_stride;
  const int num_intervals = num_phases * m;
  // The time gauge (ShootingOptions::time_gauge).
  const bool start_fixed = !spec.initial_q.empty() || !spec.initial_qd.empty();
  bool centre_start = false;
  if (cyclic && num_phases >= 2 && !start_fixed) {
    centre_start = options.time_gauge == TimeGauge::kMiddleOfPhase ||
                   (options.time_gauge == TimeGauge::kAutomatic &&
                    (!spec.half_stride || phases.front().closed == 0));
  }
  solution->time_gauge = start_fixed || !cyclic ? "fixed"
                         : centre_start         ? "middle"
                         : spec.half_stride     ? "crossing"
                                                : "none";
  const int num_nodes = num_intervals + (cyclic ? 0 : 1);

  // Parameter memory.
  std::vector<std::vector<double>> nodes(num_nodes,
                                         std::vector<double>(2 * kN));
  // Torque nodes: M + 1 per phase; interval (p, j) runs from torque
  // p (M + 1) + j to the next.
  std::vector<std::vector<double>> torques(num_phases * (m + 1),
                                           std::vector<double>(kNu));
  const auto torque = [&](int p, int j) {
    return torques[p * (m + 1) + j].data();
  };
  std::vector<double> durations(num_phases);
  double total_duration = 0.0;
  for (int p = 0; p < num_phases; ++p) {
    durations[p] = std::max(phases[p].duration, options.min_phase_duration);
    total_duration += durations[p];
  }
  if (coarse != nullptr) {
    // The durations above are the coarse solution's (its phases).
    StartOnCoarseSolution(
        model, *coarse, options.substeps, durations, &nodes, &torques);
  } else {
    // Initial guess: the collocation trajectory at the node times.
    const Trajectory& guess = *collocation;
    double phase_start = 0.0;
    std::vector<double> q, qd;
    for (int p = 0; p < num_phases; ++p) {
      for (int j = 0; j <= m; ++j) {
        const double t =
            phase_start +
            durations[p] * NodeFraction(options.node_spacing, m, j);
        if (j < m) {
          const int index = p * m + j;
          Interpolate(guess, t, &q, &qd);
          std::copy(q.begin(), q.end(), nodes[index].begin());
          std::copy(qd.begin(), qd.end(), nodes[index].begin() + kN);
          if (options.project_initial_guess) {
            ProjectOntoContacts(model, phases[p].closed, &nodes[index]);
          }
        }
        // The collocation torque of the interval that holds t (inside the
        // phase: a little after its start, a little before its end).
        const double inside =
            t + (j == m
                     ? -0.25 * IntervalFraction(options.node_spacing, m, j - 1)
                     : 0.25 * IntervalFraction(options.node_spacing, m, j)) *
                    durations[p];
        const int knot =
            std::clamp(static_cast<int>(std::ceil(inside / guess.h_value())),
                       1,
                       guess.num_knots() - 1);
        std::copy(guess.tau(knot), guess.tau(knot) + kNu, torque(p, j));
      }
      phase_start += durations[p];
    }
    if (!cyclic) {
      Interpolate(guess, phase_start, &q, &qd);
      std::copy(q.begin(), q.end(), nodes.back().begin());
      std::copy(qd.begin(), qd.end(), nodes.back().begin() + kN);
    }
  }

  double smoothing = options.initial_smoothing;
  ceres::Problem problem;
  ConstraintSet constraints;
  constraints.set_boundary_scale(1.0);
  constraints.SetPenalty(options.initial_penalty);

  // Locked coordinates: held on every node.
  std::vector<int> locked;
  for (const std::string& name : spec.locked_coordinates) {
    const int i = IndexOf(description.coordinates, name);
    locked.push_back(i);
    locked.push_back(kN + i);
  }
  std::sort(locked.begin(), locked.end());
  // A half stride fixes the average speed, not where the stride is: every
  // condition is invariant under a translation in x (coordinate 0 of a
  // legged model), so x at node 0 is held at its initial value (a gauge).
  bool pin_x = false;
  if constexpr (HasLegs<Model>::value) {
    pin_x = options.pin_translation && spec.half_stride &&
            !spec.initial_q.count(description.coordinates[0]) &&
            std::find(locked.begin(), locked.end(), 0) == locked.end();
  }
  for (int node = 0; node < num_nodes; ++node) {
    problem.AddParameterBlock(nodes[node].data(), 2 * kN);
    for (int i : locked) {
      nodes[node][i] =
          i < kN ? spec.initial_q.at(description.coordinates[i]) : 0.0;
    }
    std::vector<int> held = locked;
    if (node == 0 && pin_x) held.insert(held.begin(), 0);
    if (!held.empty()) {
      problem.SetManifold(nodes[node].data(),
                          new ceres::SubsetManifold(2 * kN, held));
    }
  }
  for (int p = 0; p < num_phases; ++p) {
    problem.AddParameterBlock(&durations[p], 1);
    problem.SetParameterLowerBound(
        &durations[p], 0, options.min_phase_duration);
  }
  problem.AddParameterBlock(&total_duration, 1);

  // Intervals.
  for (int p = 0; p < num_phases; ++p) {
    for (int j = 0; j < m; ++j) {
      const int index = p * m + j;
      ShootingIntervalSpec interval;
      interval.closed = phases[p].closed;
      interval.fraction = IntervalFraction(options.node_spacing, m, j);
      interval.substeps = options.substeps;
      interval.interior_gaps = options.interior_clearance;
      interval.work_terms = options.work_cost_per_stage;
      int next = index + 1;
      if (j + 1 < m) {
        interval.end = IntervalEnd::kContinue;
      } else if (p + 1 < num_phases) {
        interval.end = IntervalEnd::kTransition;
        interval.next_closed = phases[p + 1].closed;
      } else if (spec.periodic) {
        interval.end = IntervalEnd::kPeriodic;
        next = 0;
      } else if (spec.half_stride) {
        if constexpr (HasLegs<Model>::value) {
          interval.end = IntervalEnd::kMirrored;
          interval.speed = spec.speed;
          if (!centre_start) {
            interval.left_angle = Model::AlphaIndex(0);
            interval.right_angle = Model::AlphaIndex(1);
          }
          next = 0;
        }
      } else {
        interval.end = IntervalEnd::kContinue;
      }
      // The constraint and the work cost share one integration.
      const auto flow = std::make_shared<ShootingFlow<Model>>(model, interval);
      constraints.AddConstraint(
          ShootingInterval<Model>::Create(model, interval, &smoothing, flow),
          ConstraintGroup::kDynamics,
          index,
          {nodes[index].data(),
           torque(p, j),
           torque(p, j + 1),
           &durations[p],
           nodes[next].data(),
           &total_duration},
          &problem);
      double mu = 0.0;
      if constexpr (HasFriction<Model>::value) mu = parameters.mu;
      constraints.AddConstraint(
          ShootingNodeConstraints<Model>::Create(model, phases[p].closed, mu),
          ConstraintGroup::kContact,
          index,
          {nodes[index].data(), torque(p, j)},
          &problem,
          ConstraintKind::kInequality);
      // The inequalities on the interval's flow alone.
      const std::vector<double*> flow_blocks = {
          nodes[index].data(), torque(p, j), torque(p, j + 1), &durations[p]};
      if (ShootingImpactImpulse<Model>::Rows(interval) > 0) {
        constraints.AddConstraint(ShootingImpactImpulse<Model>::Create(
                                      model, interval, &smoothing, flow),
                                  ConstraintGroup::kContact,
                                  index,
                                  flow_blocks,
                                  &problem,
                                  ConstraintKind::kInequality);
      }
      if (options.end_contact_constraints && j + 1 == m) {
        for (const auto& [which, kind] :
             {std::pair(EndContactRows::kInequalities,
                        ConstraintKind::kInequality),
              std::pair(EndContactRows::kLiftOffTangential,
                        ConstraintKind::kEquality)}) {
          if (ShootingEndContacts<Model>::Rows(interval, which) == 0) continue;
          constraints.AddConstraint(
              ShootingEndContacts<Model>::Create(
                  model, interval, mu, which, &smoothing, flow),
              ConstraintGroup::kEndContact,
              index,
              flow_blocks,
              &problem,
              kind);
        }
      }
      if (ShootingIntervalInterior<Model>::Rows(interval) > 0) {
        constraints.AddConstraint(ShootingIntervalInterior<Model>::Create(
                                      model, interval, &smoothing, flow),
                                  ConstraintGroup::kInterior,
                                  index,
                                  flow_blocks,
                                  &problem,
                                  ConstraintKind::kInequality);
      }
      if (spec.cost != "none") {
        problem.AddResidualBlock(
            ShootingWorkCost<Model>::Create(
                model,
                interval,
                &smoothing,
                spec.cost == "cost_of_transport" ? spec.speed : 0.0,
                flow),
            nullptr,
            {nodes[index].data(),
             torque(p, j),
             torque(p, j + 1),
             &durations[p],
             &total_duration});
      }
    }
  }
  {
    std::vector<double*> blocks = {&total_duration};
    for (double& duration : durations) blocks.push_back(&duration);
    constraints.AddConstraint(new TotalDuration(num_phases),
                              ConstraintGroup::kBoundary,
                              0,
                              blocks,
                              &problem);
  }
  // With nothing fixed at node 0 the start may lie anywhere along the phase
  // that joins across the boundary: it is held in its middle.
  if (centre_start) {
    constraints.AddConstraint(new EqualDurations,
                              ConstraintGroup::kBoundary,
                              0,
                              {&durations[0], &durations[num_phases - 1]},
                              &problem);
  }
  // A sequence that starts in stance starts on the ground, at rest there.
  // On a cyclic problem that follows from the boundary for every foot that
  // lands somewhere in the cycle (its touchdown row and impact put it on the
  // ground at rest, the constrained dynamics keep it there, and the
  // periodic or mirrored end carries that to node 0): the rows are then
  // redundant, and inconsistent with the end rows by the integration error.
  {
    const unsigned pinned = cyclic ? StanceWithoutTouchdown<Model>(spec, phases)
                                   : phases.front().closed;
    if (pinned != 0) {
      constraints.AddConstraint(
          ClosedContactState<Model>::Create(model, pinned),
          ConstraintGroup::kBoundary,
          0,
          {nodes[0].data()},
          &problem);
    }
  }
  // Fixed initial values.
  std::vector<std::pair<int, double>> fixed;
  for (const auto& [name, value] : spec.initial_q) {
    const int i = IndexOf(description.coordinates, name);
    if (std::find(locked.begin(), locked.end(), i) == locked.end()) {
      fixed.emplace_back(i, value);
    }
  }
  for (const auto& [name, value] : spec.initial_qd) {
    const int i = IndexOf(description.coordinates, name);
    if (std::find(locked.begin(), locked.end(), kN + i) == locked.end()) {
      fixed.emplace_back(kN + i, value);
    }
  }
  if (!fixed.empty()) {
    constraints.AddConstraint(FixedValues<2 * kN>::Create(fixed),
                              ConstraintGroup::kBoundary,
                              0,
                              {nodes[0].data()},
                              &problem);
  }
  // Coordinate limits at every node.
  if (!spec.coordinate_limits.empty()) {
    std::vector<typename CoordinateLimits<2 * kN>::Limit> limits;
    for (const auto& [name, range] : spec.coordinate_limits) {
      limits.push_back({IndexOf(description.coordinates, name),
                        0.5 * (range.first + range.second),
                        0.5 * (range.second - range.first)});
    }
    for (int node = 0; node < num_nodes; ++node) {
      constraints.AddConstraint(CoordinateLimits<2 * kN>::Create(limits),
                                ConstraintGroup::kLimits,
                                node,
                                {nodes[node].data()},
                                &problem,
                                ConstraintKind::kInequality);
    }
  }

  double penalty = options.initial_penalty;
  // A checkpoint continued on its own grid: the outer loop goes on from the
  // state it stopped in (ShootingSolution::loop).
  const bool resumed = coarse != nullptr && coarse->loop.in_progress &&
                       coarse->intervals_per_phase == m;
  if (coarse != nullptr) {
    smoothing = std::clamp(
        resumed ? coarse->loop.smoothing : options.finer_grid_smoothing,
        options.final_smoothing,
        options.initial_smoothing);
    penalty = std::clamp(
        coarse->penalty, options.initial_penalty, options.max_penalty);
    constraints.SetPenalty(penalty);
    TransferMultipliers(*coarse, m, &constraints);
  }

  // The augmented-Lagrangian loop.
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = options.max_iterations_per_solve;
  solver.num_threads = options.num_threads;
  solver.minimizer_progress_to_stdout = options.verbosity >= 2;
  solver.function_tolerance = 1e-12;
  solver.gradient_tolerance = 1e-12;
  solver.parameter_tolerance = 1e-12;
  double previous_violation = INFINITY;
  double previous_objective = INFINITY;
  // The exact positive work (max, not softplus) of the current point.
  const auto exact_work = [&]() {
    double work = 0.0;
    for (int p = 0; p < num_phases; ++p) {
      for (int j = 0; j < m; ++j) {
        const int index = p * m + j;
        work += ExactIntervalWork(
            model,
            Vec<double, 2 * kN>(
                ConstVecMap<double, 2 * kN>(nodes[index].data())),
            Vec<double, kNu>(ConstVecMap<double, kNu>(torque(p, j))),
            Vec<double, kNu>(ConstVecMap<double, kNu>(torque(p, j + 1))),
            durations[p] * IntervalFraction(options.node_spacing, m, j),
            phases[p].closed,
            4 * options.substeps);
      }
    }
    return work;
  };
  const auto objective = [&]() {
    const double work = exact_work();
    return spec.cost == "cost_of_transport"
               ? work / (spec.speed * total_duration)
               : work;
  };
  // The largest violation over the groups, and where it is.
  const auto worst = [&](std::string* where) {
    const auto violations = constraints.Violations();
    int group = 0;
    for (int g = 1; g < kNumConstraintGroups; ++g) {
      if (violations[g].max_violation > violations[group].max_violation) {
        group = g;
      }
    }
    *where = std::string(ToString(static_cast<ConstraintGroup>(group))) +
             " at node " + std::to_string(violations[group].knot) + ", row " +
             std::to_string(violations[group].row);
    return violations[group].max_violation;
  };
  {
    std::string where;
    solution->initial_violation = worst(&where);
    solution->initial_objective = objective();
  }
  if (options.verbosity >= 1) {
    std::fprintf(stderr,
                 "sequence: %s\n  initial objective %.6f\n",
                 DescribeContactSequence(spec, phases).c_str(),
                 solution->initial_objective);
    const auto violations = constraints.Violations();
    for (int g = 0; g < kNumConstraintGroups; ++g) {
      std::fprintf(stderr,
                   "  initial %s violation: %.3e at node %d, row %d\n",
                   ToString(static_cast<ConstraintGroup>(g)),
                   violations[g].max_violation,
                   violations[g].knot,
                   violations[g].row);
    }
  }
  bool converged = false;
  solution->ceres_iterations = 0;
  solution->stationarity = INFINITY;
  solution->smoothing_restarts = 0;
  solution->newton_steps = 0;
  // Outer iterations in a row feasible at the final smoothing with the
  // objective still falling (the creep), and the last relative change.
  int creeping = 0;
  double last_change = INFINITY;
  int outer = 0;
  if (resumed) {
    previous_violation = coarse->loop.last_violation;
    previous_objective = coarse->loop.last_objective;
    creeping = coarse->loop.creeping;
    outer = coarse->outer_iterations;
    solution->ceres_iterations = coarse->ceres_iterations;
    solution->smoothing_restarts = coarse->smoothing_restarts;
    solution->newton_steps = coarse->newton_steps;
  }
  // The solution at the current point after outer_done outer iterations:
  // done (converged), or not; still_solving: a checkpoint of a solve that
  // goes on (ShootingOptions::checkpoint).
  const auto record = [&](bool done, bool still_solving, int outer_done) {
    solution->outer_iterations = outer_done;
    solution->loop = {still_solving,
                      smoothing,
                      previous_violation,
                      previous_objective,
                      creeping};
    solution->intervals_per_phase = m;
    solution->node_spacing = options.node_spacing;
    solution->penalty = penalty;
    solution->multipliers.clear();
    for (const ConstraintSet::Block& block : constraints.blocks()) {
      solution->multipliers.push_back({static_cast<int>(block.group),
                                       block.knot,
                                       block.cost->multipliers()});
    }

    // The solution.
    solution->phases = phases;
    for (int p = 0; p < num_phases; ++p)
      solution->phases[p].duration = durations[p];
    solution->total_duration = total_duration;
    solution->t.clear();
    solution->q.clear();
    solution->qd.clear();
    solution->tau.clear();
    solution->lambda.clear();
    solution->tau_end.clear();
    solution->closed.clear();
    double t = 0.0;
    const auto add_sample = [&](const std::vector<double>& s,
                                const std::vector<double>& tau,
                                const std::vector<double>& tau_end,
                                unsigned closed) {
      const Vec<double, kN> q = ConstVecMap<double, kN>(s.data());
      const Vec<double, kN> qd = ConstVecMap<double, kN>(s.data() + kN);
      const Vec<double, kNu> torque = ConstVecMap<double, kNu>(tau.data());
      const auto lambda =
          ConstrainedDynamics(model, q, qd, torque, closed).lambda;
      solution->t.push_back(t);
      solution->q.emplace_back(q.data(), q.data() + kN);
      solution->qd.emplace_back(qd.data(), qd.data() + kN);
      solution->tau.push_back(tau);
      solution->tau_end.push_back(tau_end);
      solution->lambda.emplace_back(lambda.data(),
                                    lambda.data() + lambda.size());
      solution->closed.push_back(closed);
    };
    for (int p = 0; p < num_phases; ++p) {
      for (int j = 0; j < m; ++j) {
        const int index = p * m + j;
        add_sample(nodes[index],
                   torques[p * (m + 1) + j],
                   torques[p * (m + 1) + j + 1],
                   phases[p].closed);
        t += durations[p] * IntervalFraction(options.node_spacing, m, j);
      }
    }
    // The end: node 0 again for a cyclic problem (its mirror for a half
    // stride, advanced by the distance), else the last node.
    {
      std::vector<double> end = nodes[cyclic ? 0 : num_nodes - 1];
      if constexpr (HasMirror<Model>::value) {
        if (spec.half_stride) {
          const Vec<double, kN> q = Model::Mirror(
              Vec<double, kN>(ConstVecMap<double, kN>(end.data())));
          const Vec<double, kN> qd = Model::Mirror(
              Vec<double, kN>(ConstVecMap<double, kN>(end.data() + kN)));
          for (int i = 0; i < kN; ++i) {
            end[i] = q[i];
            end[kN + i] = qd[i];
          }
          end[0] += spec.speed * total_duration;
        }
      }
      add_sample(end, torques.back(), torques.back(), phases.back().closed);
    }
    solution->positive_work = exact_work();
    solution->distance = solution->q.back()[0] - solution->q.front()[0];
    solution->cost_of_transport =
        solution->distance > 0.0 ? solution->positive_work / solution->distance
                                 : INFINITY;
    solution->objective = spec.cost == "cost_of_transport"
                              ? solution->cost_of_transport
                              : solution->positive_work;
    std::string where;
    solution->max_violation = worst(&where);
    solution->worst_constraint = where;
    solution->usable = done;
    std::ostringstream message;
    if (done) {
      message << "Converged: max violation " << solution->max_violation
              << " after " << outer_done << " outer iterations.";
    } else if (still_solving) {
      message << "Checkpoint after outer iteration " << outer_done
              << ", still solving: max violation " << solution->max_violation
              << " (" << where << "), smoothing " << smoothing << ".";
    } else {
      message << "Not converged after " << outer_done
              << " outer iterations: max violation " << solution->max_violation
              << " (" << where << "), smoothing " << smoothing;
      if (solution->max_violation <= options.tolerance &&
          smoothing <= options.final_smoothing) {
        // Feasible: what failed is the settled test.
        message << "; feasible, but the objective still changed by "
                << last_change << " (relative) in the last outer iteration";
      }
      message << ".";
    }
    solution->message = message.str();
    solution->time_s = std::chrono::duration<double>(
                           std::chrono::steady_clock::now() - start_time)
                           .count();
  };
  for (; outer < options.max_outer_iterations; ++outer) {
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
    solution->ceres_iterations += static_cast<int>(summary.iterations.size());
    if (!summary.iterations.empty()) {
      solution->stationarity = summary.iterations.back().gradient_max_norm;
    }
    if (options.newton_iterations > 0) {
      NewtonOptions newton;
      newton.max_iterations = options.newton_iterations;
      newton.num_threads = options.num_threads;
      NewtonSummary newton_summary;
      if (MinimizeWithNewtonSteps(&problem, newton, &newton_summary)) {
        solution->newton_steps += newton_summary.iterations;
        solution->stationarity = newton_summary.gradient_max_norm;
      }
      if (options.verbosity >= 1) {
        std::fprintf(stderr,
                     "  Newton: %d steps, cost %.9e -> %.9e, gradient %.1e, "
                     "%d groups: %s\n",
                     newton_summary.iterations,
                     newton_summary.initial_cost,
                     newton_summary.final_cost,
                     newton_summary.gradient_max_norm,
                     newton_summary.colours,
                     newton_summary.message.c_str());
      }
    }
    std::string where;
    const double violation = worst(&where);
    const double value = objective();
    if (options.verbosity >= 1) {
      std::fprintf(stderr,
                   "outer %d: max violation %.3e (%s), objective %.6f, "
                   "penalty %.1e, smoothing %.1e, stationarity %.1e, %d Ceres "
                   "iterations: %s\n",
                   outer,
                   violation,
                   where.c_str(),
                   value,
                   penalty,
                   smoothing,
                   solution->stationarity,
                   static_cast<int>(summary.iterations.size()),
                   summary.message.c_str());
    }
    const bool settled =
        std::abs(value - previous_objective) <=
        options.objective_tolerance * std::max(std::abs(value), 1e-12);
    if (violation <= options.tolerance &&
        smoothing <= options.final_smoothing && settled) {
      converged = true;
      // The multipliers of the solution (for a start on a finer grid).
      constraints.UpdateMultipliers();
      ++outer;
      break;
    }
    const double objective_before = previous_objective;
    last_change =
        std::abs(value - previous_objective) / std::max(std::abs(value), 1e-12);
    previous_objective = value;
    constraints.UpdateMultipliers();
    if (violation > options.tolerance &&
        violation > 0.25 * previous_violation) {
      penalty = std::min(10.0 * penalty, options.max_penalty);
      constraints.SetPenalty(penalty);
    }
    previous_violation = violation;
    // Feasible at the final smoothing while the objective still falls
    // (ShootingOptions::creep_tolerance): the creep along the kink of
    // max(P, 0). The smoothing goes back up and is lowered again from there.
    const bool falling =
        objective_before - value > options.creep_tolerance * std::abs(value);
    creeping = violation <= options.tolerance &&
                       smoothing <= options.final_smoothing && falling
                   ? creeping + 1
                   : 0;
    if (creeping >= options.creep_outer_iterations &&
        solution->smoothing_restarts < options.max_smoothing_restarts) {
      smoothing = std::clamp(options.finer_grid_smoothing,
                             options.final_smoothing,
                             options.initial_smoothing);
      ++solution->smoothing_restarts;
      creeping = 0;
      if (options.verbosity >= 1) {
        std::fprintf(stderr,
                     "  still falling at the final smoothing: smoothing "
                     "back to %.1e\n",
                     smoothing);
      }
    } else if (violation < options.smoothing_violation) {
      // Sharpen the work rate only near feasibility: with an infeasible
      // point a sharp max(.) lets the solve trade violation for work.
      smoothing = std::max(0.1 * smoothing, options.final_smoothing);
    }
    if (options.checkpoint && outer + 1 < options.max_outer_iterations) {
      record(false, true, outer + 1);
      options.checkpoint(*solution);
    }
  }
  record(converged, false, outer);
  return true;
}

// SolveForModel for the model `spec` names, from the collocation
// trajectory or the coarse solution (the other is null).
bool SolveForNamedModel(const ProblemSpec& spec,
                        const Trajectory* collocation,
                        const ShootingSolution* coarse,
                        const std::vector<ShootingPhase>& phases,
                        const ShootingOptions& options,
                        ShootingSolution* solution,
                        std::string* error) {
  ModelDescription description;
  if (!FindModelDescription(spec.model, &description)) {
    *error = "model.name: '" + spec.model + "' is not a known model";
    return false;
  }
  const size_t num_coordinates = description.coordinates.size();
  if (coarse != nullptr && (coarse->q.front().size() != num_coordinates ||
                            coarse->qd.front().size() != num_coordinates)) {
    *error = "coarse shooting solution: not a solution of model " + spec.model;
    return false;
  }
  if (collocation != nullptr &&
      (static_cast<int>(num_coordinates) != collocation->num_coordinates() ||
       !collocation->AllFinite())) {
    *error = "initial guess: not a finite trajectory of model " + spec.model;
    return false;
  }
  return DispatchOnModel(
      spec.model,
      [&](auto tag) {
        using Model = typename decltype(tag)::type;
        return SolveForModel<Model>(spec,
                                    description,
                                    collocation,
                                    coarse,
                                    phases,
                                    options,
                                    solution,
                                    error);
      },
      error);
}

}  // namespace

bool ContactSequenceOf(const ProblemSpec& spec,
                       const Trajectory& collocation,
                       const ShootingOptions& options,
                       std::vector<ShootingPhase>* phases,
                       std::string* error) {
  return DispatchOnModel(
      spec.model,
      [&](auto tag) {
        using Model = typename decltype(tag)::type;
        return SequenceForModel<Model>(
            spec, collocation, options, phases, error);
      },
      error);
}

bool SolveMultipleShooting(const ProblemSpec& spec,
                           const Trajectory& collocation,
                           const std::vector<ShootingPhase>& phases,
                           const ShootingOptions& options,
                           ShootingSolution* solution,
                           std::string* error) {
  if (!options.IsValid(error)) return false;
  if (phases.empty()) {
    *error = "contact sequence: no phase";
    return false;
  }
  for (const ShootingPhase& phase : phases) {
    if (!(phase.duration > 0.0) || !std::isfinite(phase.duration)) {
      *error = "contact sequence: every phase needs a duration > 0";
      return false;
    }
  }
  return SolveForNamedModel(
      spec, &collocation, nullptr, phases, options, solution, error);
}

bool SolveMultipleShootingOnFinerGrid(const ProblemSpec& spec,
                                      const ShootingSolution& coarse,
                                      const ShootingOptions& options,
                                      ShootingSolution* solution,
                                      std::string* error) {
  if (!options.IsValid(error)) return false;
  const int coarse_m = coarse.intervals_per_phase;
  const int m = options.intervals_per_phase;
  if (coarse_m < 1 || m % coarse_m != 0) {
    *error = "shooting options: intervals_per_phase " + std::to_string(m) +
             " is not a multiple of the coarse solution's " +
             std::to_string(coarse_m);
    return false;
  }
  if (options.node_spacing != coarse.node_spacing) {
    *error = std::string("shooting options: node_spacing ") +
             ToString(options.node_spacing) + " is not the coarse solution's " +
             ToString(coarse.node_spacing) +
             " (a finer grid continues only on nodes that nest)";
    return false;
  }
  // One sample per node and one for the end.
  const size_t num_samples = coarse.phases.size() * coarse_m + 1;
  if (coarse.phases.empty() || coarse.q.size() != num_samples ||
      coarse.qd.size() != num_samples || coarse.tau.size() != num_samples ||
      coarse.tau_end.size() != num_samples) {
    *error = "coarse shooting solution: not a solution on " +
             std::to_string(coarse_m) + " intervals per phase";
    return false;
  }
  return SolveForNamedModel(
      spec, nullptr, &coarse, coarse.phases, options, solution, error);
}

std::string ContactName(const ProblemSpec& spec, int contact) {
  ModelDescription model;
  FindModelDescription(spec.model, &model);
  return 0 <= contact && contact < static_cast<int>(model.contacts.size())
             ? model.contacts[contact]
             : "foot";
}

std::string ContactSetName(const ProblemSpec& spec, unsigned closed) {
  ModelDescription model;
  FindModelDescription(spec.model, &model);
  return ContactSetName(model, closed);
}

std::string DescribeContactSequence(const ProblemSpec& spec,
                                    const std::vector<ShootingPhase>& phases) {
  std::ostringstream out;
  for (size_t p = 0; p < phases.size(); ++p) {
    if (p > 0) out << " | ";
    out << ContactSetName(spec, phases[p].closed) << " " << phases[p].duration;
  }
  return out.str();
}

std::vector<int> PhasesAtLowerBound(const std::vector<ShootingPhase>& phases,
                                    double min_phase_duration) {
  std::vector<int> at_bound;
  for (size_t p = 0; p < phases.size(); ++p) {
    if (phases[p].duration <= 1.01 * min_phase_duration) {
      at_bound.push_back(static_cast<int>(p));
    }
  }
  return at_bound;
}

std::string DescribePhasesAtLowerBound(const ProblemSpec& spec,
                                       const std::vector<ShootingPhase>& phases,
                                       double min_phase_duration) {
  const std::vector<int> at_bound =
      PhasesAtLowerBound(phases, min_phase_duration);
  if (at_bound.empty()) return "";
  std::ostringstream out;
  out << (at_bound.size() == 1 ? "phase " : "phases ");
  for (size_t i = 0; i < at_bound.size(); ++i) {
    if (i > 0) out << ", ";
    out << at_bound[i] << " ("
        << ContactSetName(spec, phases[at_bound[i]].closed) << ")";
  }
  out << " at the lower bound of a phase's duration (" << min_phase_duration
      << "): the sequence is ";
  // The phases left, a phase that repeats its predecessor's contacts merged
  // with it (L | LR | L without LR is one stance of L).
  std::vector<unsigned> left;
  for (size_t p = 0; p < phases.size(); ++p) {
    if (std::find(at_bound.begin(), at_bound.end(), static_cast<int>(p)) !=
        at_bound.end()) {
      continue;
    }
    if (left.empty() || left.back() != phases[p].closed) {
      left.push_back(phases[p].closed);
    }
  }
  for (size_t i = 0; i < left.size(); ++i) {
    out << (i > 0 ? " | " : "") << ContactSetName(spec, left[i]);
  }
  if (left.empty()) out << "empty";
  out << (at_bound.size() == 1 ? " without it" : " without them");
  return out.str();
}

}  // namespace ceres_gait
