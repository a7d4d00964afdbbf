#include "ceres_gait/shooting/multiple_shooting.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "ceres/jet.h"
#include "ceres/solver.h"
#include "ceres_gait/models/contact_dynamics.h"
#include "ceres_gait/models/model_catalog.h"
#include "ceres_gait/models/model_dispatch.h"
#include "ceres_gait/models/model_parameters.h"
#include "ceres_gait/models/model_traits.h"
#include "ceres_gait/numerics/eigen_types.h"
#include "ceres_gait/residuals/shooting_interval_flow.h"
#include "ceres_gait/residuals/shooting_interval_spec.h"
#include "ceres_gait/shooting/node_spacing.h"
#include "ceres_gait/shooting/shooting_interior_point.h"
#include "ceres_gait/shooting/shooting_outer_loop.h"
#include "ceres_gait/shooting/shooting_start.h"
#include "ceres_gait/shooting/shooting_transcription.h"
#include "ceres_gait/solvers/constraint_set.h"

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
  if (method != "augmented_lagrangian" && method != "interior_point") {
    return fail("method '" + method +
                "' (expected augmented_lagrangian or interior_point)");
  }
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

using internal::AdvanceOuterLoop;
using internal::AppliedTimeGauge;
using internal::BuildShootingProblem;
using internal::InnerSolverOptions;
using internal::InteriorPointShootingResult;
using internal::MirrorClosedSet;
using internal::OuterLoopMessage;
using internal::OuterLoopState;
using internal::PrintOuterIteration;
using internal::PrintStart;
using internal::ResumesCheckpoint;
using internal::ShootingTranscription;
using internal::SolveInner;
using internal::SolveShootingWithInteriorPoint;
using internal::StartCounters;
using internal::StartFromCoarse;
using internal::StartOnCoarseSolution;
using internal::StartOnCollocation;
using internal::TransferMultipliers;
using internal::WorstViolation;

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

// The exact positive work (max, not softplus) of the current point, with 4x
// the substeps.
template <typename Model>
double ExactWork(const ShootingTranscription<Model>& t) {
  constexpr int kN = Model::kNumCoordinates;
  constexpr int kNu = Model::kNumInputs;
  double work = 0.0;
  for (int p = 0; p < t.num_phases; ++p) {
    for (int j = 0; j < t.m; ++j) {
      const int index = p * t.m + j;
      work += ExactIntervalWork(
          t.model,
          Vec<double, 2 * kN>(
              ConstVecMap<double, 2 * kN>(t.nodes[index].data())),
          Vec<double, kNu>(ConstVecMap<double, kNu>(t.torque(p, j))),
          Vec<double, kNu>(ConstVecMap<double, kNu>(t.torque(p, j + 1))),
          t.durations[p] * IntervalFraction(t.options.node_spacing, t.m, j),
          t.phases[p].closed,
          4 * t.options.substeps);
    }
  }
  return work;
}

// The objective of the current point in the problem's terms: the exact
// work, or the cost of transport.
template <typename Model>
double Objective(const ShootingTranscription<Model>& t) {
  const double work = ExactWork(t);
  return t.spec.cost == "cost_of_transport"
             ? work / (t.spec.speed * t.total_duration)
             : work;
}

// Appends the sample at time t to the solution: the node state s, the
// torques at the start and the end of its interval, and the contact forces
// of the constrained dynamics of `closed` at s and tau.
template <typename Model>
void AddSample(const Model& model,
               double t,
               const std::vector<double>& s,
               const std::vector<double>& tau,
               const std::vector<double>& tau_end,
               unsigned closed,
               ShootingSolution* solution) {
  constexpr int kN = Model::kNumCoordinates;
  constexpr int kNu = Model::kNumInputs;
  const Vec<double, kN> q = ConstVecMap<double, kN>(s.data());
  const Vec<double, kN> qd = ConstVecMap<double, kN>(s.data() + kN);
  const Vec<double, kNu> torque = ConstVecMap<double, kNu>(tau.data());
  const auto lambda = ConstrainedDynamics(model, q, qd, torque, closed).lambda;
  solution->t.push_back(t);
  solution->q.emplace_back(q.data(), q.data() + kN);
  solution->qd.emplace_back(qd.data(), qd.data() + kN);
  solution->tau.push_back(tau);
  solution->tau_end.push_back(tau_end);
  solution->lambda.emplace_back(lambda.data(), lambda.data() + lambda.size());
  solution->closed.push_back(closed);
}

// The phases and the samples of the current point: one per node in time
// order, then the end (node 0 again for a cyclic problem, its mirror for a
// half stride, advanced by the distance; else the last node).
template <typename Model>
void RecordSamples(const ShootingTranscription<Model>& t,
                   ShootingSolution* solution) {
  constexpr int kN = Model::kNumCoordinates;
  solution->phases = t.phases;
  for (int p = 0; p < t.num_phases; ++p) {
    solution->phases[p].duration = t.durations[p];
  }
  solution->total_duration = t.total_duration;
  solution->t.clear();
  solution->q.clear();
  solution->qd.clear();
  solution->tau.clear();
  solution->lambda.clear();
  solution->tau_end.clear();
  solution->closed.clear();
  double time = 0.0;
  for (int p = 0; p < t.num_phases; ++p) {
    for (int j = 0; j < t.m; ++j) {
      const int index = p * t.m + j;
      AddSample(t.model,
                time,
                t.nodes[index],
                t.torques[p * (t.m + 1) + j],
                t.torques[p * (t.m + 1) + j + 1],
                t.phases[p].closed,
                solution);
      time += t.durations[p] * IntervalFraction(t.options.node_spacing, t.m, j);
    }
  }
  std::vector<double> end = t.nodes[t.cyclic ? 0 : t.num_nodes - 1];
  if constexpr (HasMirror<Model>::value) {
    if (t.spec.half_stride) {
      const Vec<double, kN> q =
          Model::Mirror(Vec<double, kN>(ConstVecMap<double, kN>(end.data())));
      const Vec<double, kN> qd = Model::Mirror(
          Vec<double, kN>(ConstVecMap<double, kN>(end.data() + kN)));
      for (int i = 0; i < kN; ++i) {
        end[i] = q[i];
        end[kN + i] = qd[i];
      }
      end[0] += t.spec.speed * t.total_duration;
    }
  }
  AddSample(t.model,
            time,
            end,
            t.torques.back(),
            t.torques.back(),
            t.phases.back().closed,
            solution);
}

// The solution at the current point after outer_done outer iterations:
// done (converged), or not; still_solving: a checkpoint of a solve that
// goes on (ShootingOptions::checkpoint).
template <typename Model>
void RecordSolution(const ShootingTranscription<Model>& t,
                    const OuterLoopState& loop,
                    bool done,
                    bool still_solving,
                    int outer_done,
                    std::chrono::steady_clock::time_point start_time,
                    ShootingSolution* solution) {
  solution->outer_iterations = outer_done;
  solution->loop = {still_solving,
                    loop.smoothing,
                    loop.previous_violation,
                    loop.previous_objective,
                    loop.creeping};
  solution->intervals_per_phase = t.m;
  solution->node_spacing = t.options.node_spacing;
  solution->penalty = loop.penalty;
  solution->multipliers.clear();
  for (const ConstraintSet::Block& block : t.constraints.blocks()) {
    solution->multipliers.push_back(
        {static_cast<int>(block.group), block.knot, block.cost->multipliers()});
  }
  RecordSamples(t, solution);
  solution->positive_work = ExactWork(t);
  solution->distance = solution->q.back()[0] - solution->q.front()[0];
  solution->cost_of_transport =
      solution->distance > 0.0 ? solution->positive_work / solution->distance
                               : INFINITY;
  solution->objective = t.spec.cost == "cost_of_transport"
                            ? solution->cost_of_transport
                            : solution->positive_work;
  std::string where;
  solution->max_violation = WorstViolation(t.constraints, &where);
  solution->worst_constraint = where;
  solution->usable = done;
  solution->message = OuterLoopMessage(t.options,
                                       loop,
                                       done,
                                       still_solving,
                                       outer_done,
                                       solution->max_violation,
                                       where);
  solution->time_s = std::chrono::duration<double>(
                         std::chrono::steady_clock::now() - start_time)
                         .count();
}

// ShootingOptions::method "interior_point": one interior-point solve of the
// built problem (SolveShootingWithInteriorPoint), then the solution. A
// checkpoint it continues (of either method) starts it from that
// checkpoint's point. Stopped (ShootingOptions::stop_requested), it hands
// the point it reached to options.checkpoint first.
template <typename Model>
void RunInteriorPoint(std::chrono::steady_clock::time_point start_time,
                      ShootingTranscription<Model>* t,
                      OuterLoopState* loop,
                      ShootingSolution* solution) {
  const InteriorPointShootingResult result = SolveShootingWithInteriorPoint(
      t->options, &t->problem, t->constraints, solution);
  loop->converged = result.converged;
  loop->smoothing = t->options.final_smoothing;
  ++loop->outer;
  if (result.interrupted && t->options.checkpoint) {
    RecordSolution(*t, *loop, false, true, loop->outer, start_time, solution);
    solution->message = "Checkpoint of the interior point, " + result.message +
                        ", still solving.";
    t->options.checkpoint(*solution);
  }
  RecordSolution(
      *t, *loop, result.converged, false, loop->outer, start_time, solution);
  std::ostringstream message;
  if (result.converged) {
    message << "Converged (interior point): max violation "
            << solution->max_violation << ".";
  } else {
    message << "Not converged (interior point): "
            << (result.message.empty() ? "infeasible" : result.message)
            << "; max violation " << solution->max_violation << " ("
            << solution->worst_constraint << ").";
  }
  solution->message = message.str();
  solution->interrupted = result.interrupted;
}

// The augmented-Lagrangian outer loop on the built problem, from the start
// or from where the checkpoint `coarse` stopped (ResumesCheckpoint), until
// it converges or reaches options.max_outer_iterations; records the
// solution (and the checkpoints the options ask for).
template <typename Model>
void RunOuterLoop(const ShootingSolution* coarse,
                  std::chrono::steady_clock::time_point start_time,
                  ShootingTranscription<Model>* t,
                  OuterLoopState* loop,
                  ShootingSolution* solution) {
  const ShootingOptions& options = t->options;
  const bool resumed = ResumesCheckpoint(coarse, t->m);
  {
    std::string where;
    solution->initial_violation = WorstViolation(t->constraints, &where);
    solution->initial_objective = Objective(*t);
  }
  PrintStart(
      t->spec, t->phases, options, solution->initial_objective, t->constraints);
  StartCounters(coarse, resumed, loop, solution);
  solution->method = options.method;
  if (options.method == "interior_point") {
    RunInteriorPoint(start_time, t, loop, solution);
    return;
  }
  // The penalty, smoothing and multipliers the loop goes on from.
  if (coarse != nullptr) {
    StartFromCoarse(*coarse, options, resumed, &t->constraints, loop);
    TransferMultipliers(*coarse, t->m, &t->constraints);
  }
  const ceres::Solver::Options solver = InnerSolverOptions(options);
  for (; loop->outer < options.max_outer_iterations; ++loop->outer) {
    const ceres::Solver::Summary summary =
        SolveInner(options, solver, &t->problem, solution);
    std::string where;
    const double violation = WorstViolation(t->constraints, &where);
    const double value = Objective(*t);
    PrintOuterIteration(options,
                        *loop,
                        violation,
                        where,
                        value,
                        solution->stationarity,
                        summary);
    if (AdvanceOuterLoop(
            options, violation, value, &t->constraints, loop, solution)) {
      ++loop->outer;
      break;
    }
    if (options.checkpoint && loop->outer + 1 < options.max_outer_iterations) {
      RecordSolution(
          *t, *loop, false, true, loop->outer + 1, start_time, solution);
      options.checkpoint(*solution);
    }
  }
  RecordSolution(
      *t, *loop, loop->converged, false, loop->outer, start_time, solution);
}

// The solve for one model: the problem built on the start (the collocation
// trajectory, or the coarse solution; the other is null), then the outer
// loop.
template <typename Model>
bool SolveForModel(const ProblemSpec& spec,
                   const ModelDescription& description,
                   const Trajectory* collocation,
                   const ShootingSolution* coarse,
                   const std::vector<ShootingPhase>& phases,
                   const ShootingOptions& options,
                   ShootingSolution* solution,
                   std::string* error) {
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
  OuterLoopState loop;
  loop.smoothing = options.initial_smoothing;
  loop.penalty = options.initial_penalty;
  ShootingTranscription<Model> t(
      spec, description, phases, options, parameters, &loop.smoothing);
  solution->time_gauge = AppliedTimeGauge(spec, t.centre_start);
  if (coarse != nullptr) {
    // The durations are the coarse solution's (its phases).
    StartOnCoarseSolution(
        t.model, *coarse, options.substeps, t.durations, &t.nodes, &t.torques);
  } else {
    StartOnCollocation(t.model,
                       *collocation,
                       phases,
                       options,
                       t.durations,
                       &t.nodes,
                       &t.torques);
  }
  BuildShootingProblem(&t);
  RunOuterLoop(coarse, start_time, &t, &loop, solution);
  return true;
}

// Whether the shooting can be built for Model: its widest Jets carry an
// interval's start state, duration and both ends' inputs
// (ShootingFlow::kInputs = 2 n + 2 n_u + 1 components), and the contact
// dynamics factor n x n matrices of them, which Eigen holds on the stack
// only up to EIGEN_STACK_ALLOCATION_LIMIT bytes. The quadruped (n = 19,
// n_u = 8: 158 KiB) is beyond it.
template <typename Model>
constexpr bool ShootingFitsOnTheStack() {
  constexpr int kN = Model::kNumCoordinates;
  return kN * kN * sizeof(ceres::Jet<double, ShootingFlow<Model>::kInputs>) <=
         EIGEN_STACK_ALLOCATION_LIMIT;
}

// SolveForModel for the model `spec` names, from the collocation
// trajectory or the coarse solution (the other is null); an error for a
// model the shooting cannot be built for (ShootingFitsOnTheStack).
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
  if (spec.full_stride) {
    *error = "multiple shooting: a full_stride problem has no shooting yet";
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
        if constexpr (ShootingFitsOnTheStack<Model>()) {
          return SolveForModel<Model>(spec,
                                      description,
                                      collocation,
                                      coarse,
                                      phases,
                                      options,
                                      solution,
                                      error);
        } else {
          *error = "multiple shooting: not available for model " + spec.model +
                   " (" + std::to_string(num_coordinates) +
                   " coordinates: its automatic derivatives exceed Eigen's "
                   "fixed-size limit)";
          return false;
        }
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
