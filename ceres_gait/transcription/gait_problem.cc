#include "ceres_gait/transcription/gait_problem.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <utility>

#include "ceres/manifold.h"
#include "ceres_gait/models/continuous_coordinates.h"
#include "ceres_gait/models/model_dispatch.h"
#include "ceres_gait/models/model_parameters.h"
#include "ceres_gait/models/model_traits.h"
#include "ceres_gait/residuals/contact_complementarity.h"
#include "ceres_gait/residuals/coordinate_limits.h"
#include "ceres_gait/residuals/fixed_values.h"
#include "ceres_gait/residuals/friction_cone.h"
#include "ceres_gait/residuals/mirrored_periodicity.h"
#include "ceres_gait/residuals/no_slip.h"
#include "ceres_gait/residuals/periodic_state.h"
#include "ceres_gait/residuals/time_step_bounds.h"
#include "ceres_gait/transcription/generic_guess.h"
#include "ceres_gait/transcription/loss_functions.h"
#include "ceres_gait/transcription/metrics.h"
#include "ceres_gait/transcription/residual_factories.h"
#include "glog/logging.h"

namespace ceres_gait {

GaitProblem::GaitProblem(const ProblemSpec& spec,
                         const ModelDescription& model,
                         std::vector<bool> continuous_coordinates,
                         ModelFunctions functions,
                         int num_knots)
    : spec_(spec),
      model_(model),
      continuous_coordinates_(std::move(continuous_coordinates)),
      functions_(std::move(functions)),
      trajectory_(num_knots,
                  static_cast<int>(model.coordinates.size()),
                  static_cast<int>(model.inputs.size()),
                  static_cast<int>(model.contact_forces.size())) {
  ceres::Problem::Options options;
  options.enable_fast_removal = false;
  problem_ = std::make_unique<ceres::Problem>(options);
}

GroupViolation GaitProblem::ComplementarityViolation() const {
  GroupViolation worst;
  std::vector<double> gaps(num_contacts());
  for (int k = cyclic() ? 1 : 0; k < trajectory_.num_knots(); ++k) {
    functions_.contact_gaps(trajectory_.q(k), gaps.data());
    for (int c = 0; c < num_contacts(); ++c) {
      const double force = trajectory_.lambda(k)[normal_force_index(c)];
      double violation = std::max({0.0, -gaps[c], -force, gaps[c] * force});
      if (std::isnan(violation)) violation = INFINITY;
      if (worst.knot < 0 || violation > worst.max_violation) {
        worst = {violation, k, c};
      }
    }
  }
  return worst;
}

double GaitProblem::Objective() const {
  if (spec_.cost == "none") return 0.0;
  const double work = PositiveWork(
      trajectory_, model_.motor_coordinates, ResolvedWorkQuadrature(spec_));
  if (spec_.cost == "positive_work") return work;
  const double distance = Distance();
  return distance > 0.0 ? work / distance : INFINITY;
}

double GaitProblem::Distance() const {
  return trajectory_.q(trajectory_.num_knots() - 1)[0] - trajectory_.q(0)[0];
}

bool GaitProblem::InputsAt(int knot, double* tau, double* lambda) const {
  const int nu = trajectory_.num_inputs();
  const int nc = trajectory_.num_contact_forces();
  if (knot > 0) {
    std::copy(trajectory_.tau(knot), trajectory_.tau(knot) + nu, tau);
    std::copy(trajectory_.lambda(knot), trajectory_.lambda(knot) + nc, lambda);
    return true;
  }
  const int last = trajectory_.num_knots() - 1;
  if (spec_.periodic) return InputsAt(last, tau, lambda);
  if (!spec_.half_stride) return false;
  functions_.mirror_inputs(trajectory_.tau(last), tau);
  functions_.mirror_contact_forces(trajectory_.lambda(last), lambda);
  return true;
}

void GaitProblem::HoldTimeStep(bool hold) {
  if (!spec_.free_time_step) return;
  if (hold) {
    problem_->SetParameterBlockConstant(trajectory_.h());
  } else {
    problem_->SetParameterBlockVariable(trajectory_.h());
  }
}

std::vector<double> GaitProblem::Energies() const {
  std::vector<double> energies(trajectory_.num_knots());
  for (int k = 0; k < trajectory_.num_knots(); ++k) {
    energies[k] = functions_.energy(trajectory_.q(k), trajectory_.qd(k));
  }
  return energies;
}

std::vector<double> GaitProblem::ContactGaps(int knot) const {
  std::vector<double> gaps(num_contacts());
  functions_.contact_gaps(trajectory_.q(knot), gaps.data());
  return gaps;
}

namespace {

// Moves every q, q', tau and lambda entry by amplitude * U(-1, 1), with U
// from a std::mt19937 (whose sequence the C++ standard fixes) seeded by seed.
void PerturbReproducibly(int seed, double amplitude, Trajectory* trajectory) {
  std::mt19937 rng(static_cast<std::mt19937::result_type>(seed));
  const auto perturb = [&](double* values, int size) {
    for (int i = 0; i < size; ++i) {
      const double unit = 2.0 * (rng() / 4294967295.0) - 1.0;
      values[i] += amplitude * unit;
    }
  };
  for (int k = 0; k < trajectory->num_knots(); ++k) {
    perturb(trajectory->q(k), trajectory->num_coordinates());
    perturb(trajectory->qd(k), trajectory->num_coordinates());
    perturb(trajectory->tau(k), trajectory->num_inputs());
    perturb(trajectory->lambda(k), trajectory->num_contact_forces());
  }
}

// The loss-function group of a constraint group.
ResidualGroup LossGroupOf(ConstraintGroup group) {
  switch (group) {
    case ConstraintGroup::kDynamics:
      return ResidualGroup::kDynamics;
    case ConstraintGroup::kContact:
      return ResidualGroup::kContact;
    case ConstraintGroup::kBoundary:
      return ResidualGroup::kBoundary;
    case ConstraintGroup::kLimits:
      return ResidualGroup::kLimits;
    case ConstraintGroup::kFriction:
      return ResidualGroup::kFriction;
    case ConstraintGroup::kInterior:  // (multiple shooting only)
    case ConstraintGroup::kEndContact:
      return ResidualGroup::kContact;
  }
  return ResidualGroup::kDynamics;
}

// One ceres::LossFunction per residual group of a spec, created on first use
// and then shared by the group's blocks (the ceres::Problem owns it once a
// block uses it); nullptr for a trivial loss.
class GroupLossFunctions {
 public:
  explicit GroupLossFunctions(const GroupLosses& losses) : losses_(losses) {}
  ceres::LossFunction* For(ResidualGroup group) {
    auto found = created_.find(group);
    if (found == created_.end()) {
      found =
          created_.emplace(group, CreateLossFunction(LossOf(losses_, group)))
              .first;
    }
    return found->second;
  }

 private:
  GroupLosses losses_;
  std::map<ResidualGroup, ceres::LossFunction*> created_;
};

// Adds one augmented-Lagrangian constraint block to the problem and the set,
// under its group's loss.
void AddConstraint(ceres::CostFunction* constraint,
                   ConstraintGroup group,
                   int knot,
                   std::vector<double*> parameters,
                   GroupLossFunctions* losses,
                   ceres::Problem* problem,
                   ConstraintSet* constraints,
                   ConstraintKind kind = ConstraintKind::kEquality) {
  constraints->AddConstraint(constraint,
                             group,
                             knot,
                             std::move(parameters),
                             problem,
                             kind,
                             losses->For(LossGroupOf(group)));
}

template <typename Model>
bool BuildForModel(const ProblemSpec& spec,
                   const ModelDescription& description,
                   const Trajectory* initial_guess,
                   std::unique_ptr<GaitProblem>* out,
                   std::string* error) {
  constexpr int kN = Model::kNumCoordinates;
  typename Model::Parameters parameters;
  if (!ModelParametersOf(spec.model_parameters, &parameters, error)) {
    return false;
  }
  const Model model(parameters);
  const std::array<bool, kN> continuous = DetectContinuousCoordinates(model);

  GaitProblem::ModelFunctions functions;
  functions.contact_gaps = [model](const double* q, double* gaps) {
    const Vec<double, Model::kNumContacts> values =
        model.ContactGaps(Vec<double, kN>(ConstVecMap<double, kN>(q)));
    std::copy(values.data(), values.data() + Model::kNumContacts, gaps);
  };
  functions.energy = [model](const double* q, const double* qd) {
    const Vec<double, kN> position = ConstVecMap<double, kN>(q);
    const Vec<double, kN> velocity = ConstVecMap<double, kN>(qd);
    return model.KineticEnergy(position, velocity) +
           model.PotentialEnergy(position);
  };
  for (int c = 0; c < Model::kNumContacts; ++c) {
    functions.normal_force_indices.push_back(Model::NormalForceIndex(c));
  }
  if constexpr (HasMirror<Model>::value) {
    functions.mirror_inputs = [](const double* in, double* out) {
      using Inputs = Vec<double, Model::kNumInputs>;
      VecMap<double, Model::kNumInputs> mirrored(out);
      mirrored = Model::MirrorInputs(
          Inputs(ConstVecMap<double, Model::kNumInputs>(in)));
    };
    functions.mirror_contact_forces = [](const double* in, double* out) {
      using Forces = Vec<double, Model::kNumContactForces>;
      VecMap<double, Model::kNumContactForces> mirrored(out);
      mirrored = Model::MirrorContactForces(
          Forces(ConstVecMap<double, Model::kNumContactForces>(in)));
    };
  }

  auto problem = std::make_unique<GaitProblem>(
      spec,
      description,
      std::vector<bool>(continuous.begin(), continuous.end()),
      std::move(functions),
      spec.knots);
  Trajectory* trajectory = problem->mutable_trajectory();
  const int num_knots = spec.knots;

  for (size_t i = 0; i < spec.tracking.size(); ++i) {
    const CoordinateMeasurementSpec& measurement = spec.tracking[i];
    if (measurement.knot < 0 || measurement.knot >= num_knots ||
        IndexOf(description.coordinates, measurement.coordinate) < 0) {
      *error = "tracking[" + std::to_string(i) +
               "]: " + measurement.coordinate + " at knot " +
               std::to_string(measurement.knot) + " is not on the grid of " +
               std::to_string(num_knots) + " knots";
      return false;
    }
  }

  // Indices of the fixed initial entries and of the locked coordinates.
  std::vector<int> locked;
  for (const std::string& name : spec.locked_coordinates) {
    locked.push_back(IndexOf(description.coordinates, name));
  }
  std::sort(locked.begin(), locked.end());
  std::vector<std::pair<int, double>> fixed_q, fixed_qd;
  for (const auto& [name, value] : spec.initial_q) {
    const int index = IndexOf(description.coordinates, name);
    if (!std::binary_search(locked.begin(), locked.end(), index)) {
      fixed_q.emplace_back(index, value);
    }
  }
  for (const auto& [name, value] : spec.initial_qd) {
    const int index = IndexOf(description.coordinates, name);
    if (std::binary_search(locked.begin(), locked.end(), index)) {
      if (value != 0.0) {
        *error = "initial_state.qd." + name +
                 ": a locked coordinate has zero velocity";
        return false;
      }
    } else {
      fixed_qd.emplace_back(index, value);
    }
  }

  // Initial guess.
  if (initial_guess != nullptr) {
    if (!initial_guess->SameShape(*trajectory)) {
      *error = "initial guess: shape differs from the problem (" +
               std::to_string(initial_guess->num_knots()) + " knots, " +
               std::to_string(num_knots) + " expected)";
      return false;
    }
    if (!initial_guess->AllFinite()) {
      *error = "initial guess: contains a non-finite value";
      return false;
    }
    trajectory->CopyValuesFrom(*initial_guess);
  }
  // A free step starts from the warm start's step, inside the bounds.
  *trajectory->h() =
      initial_guess == nullptr || !spec.free_time_step
          ? spec.h
          : std::clamp(initial_guess->h_value(), spec.h_min, spec.h_max);
  if (initial_guess == nullptr) {
    Vec<double, kN> q0 = model.NominalConfiguration();
    Vec<double, kN> qd0 = Vec<double, kN>::Zero();
    for (const auto& [index, value] : fixed_q) q0[index] = value;
    for (const auto& [index, value] : fixed_qd) qd0[index] = value;
    FillGenericGuess<Model>(spec, q0, qd0, trajectory);
  }
  if (spec.seed > 0)
    PerturbReproducibly(spec.seed, spec.seed_perturbation, trajectory);
  for (int k = 0; k < num_knots; ++k) {
    for (int index : locked) {
      trajectory->q(k)[index] =
          spec.initial_q.at(description.coordinates[index]);
      trajectory->qd(k)[index] = 0.0;
    }
  }

  ceres::Problem* ceres_problem = problem->mutable_problem();
  ConstraintSet* constraints = problem->mutable_constraints();
  GroupLossFunctions losses(spec.losses);
  constraints->set_boundary_scale(num_knots - 1);
  constraints->SetPenalty(spec.homotopy.initial_penalty);
  problem->SetRelaxation(spec.homotopy.initial_relaxation);

  // Parameter blocks.
  for (int k = 0; k < num_knots; ++k) {
    for (double* block : {trajectory->q(k), trajectory->qd(k)}) {
      ceres_problem->AddParameterBlock(block, kN);
      if (static_cast<int>(locked.size()) == kN) {
        ceres_problem->SetParameterBlockConstant(block);
      } else if (!locked.empty()) {
        ceres_problem->SetManifold(block,
                                   new ceres::SubsetManifold(kN, locked));
      }
    }
    if (k > 0 || !problem->cyclic()) {
      ceres_problem->AddParameterBlock(trajectory->lambda(k),
                                       Model::kNumContactForces);
    }
    if (k > 0) {
      ceres_problem->AddParameterBlock(trajectory->tau(k), Model::kNumInputs);
    }
  }
  ceres_problem->AddParameterBlock(trajectory->h(), 1);
  if (!spec.free_time_step) {
    ceres_problem->SetParameterBlockConstant(trajectory->h());
  }

  // Dynamics, one block per interval.
  for (int k = 0; k + 1 < num_knots; ++k) {
    AddConstraint(CreateDynamicsResidual(model, spec.scheme, continuous),
                  ConstraintGroup::kDynamics,
                  k + 1,
                  trajectory->IntervalBlocks(k),
                  &losses,
                  ceres_problem,
                  constraints);
  }
  // Contact complementarity, one block per knot. In a cyclic problem knot 0
  // is knot N-1 (or its mirror), whose block already holds it; lambda_0 then
  // acts on no interval and is not a variable (a lone FB residual on it has a
  // vanishing gradient for large lambda and left knot 0 "in contact" with
  // phi lambda = 9e-4 on hopper_stand).
  for (int k = problem->cyclic() ? 1 : 0; k < num_knots; ++k) {
    AddConstraint(ContactComplementarity<Model>::Create(
                      model, problem->relaxation_pointer(), spec.h),
                  ConstraintGroup::kContact,
                  k,
                  {trajectory->q(k), trajectory->lambda(k)},
                  &losses,
                  ceres_problem,
                  constraints);
    if constexpr (HasFriction<Model>::value) {
      AddConstraint(FrictionCone<Model>::Create(model.parameters().mu),
                    ConstraintGroup::kFriction,
                    k,
                    {trajectory->lambda(k)},
                    &losses,
                    ceres_problem,
                    constraints,
                    ConstraintKind::kInequality);
      AddConstraint(
          NoSlip<Model>::Create(
              model, problem->relaxation_pointer(), spec.no_slip_floor),
          ConstraintGroup::kFriction,
          k,
          {trajectory->q(k), trajectory->qd(k), trajectory->lambda(k)},
          &losses,
          ceres_problem,
          constraints,
          ConstraintKind::kInequality);
    }
  }
  // Coordinate ranges at every knot.
  if (!spec.coordinate_limits.empty()) {
    std::vector<typename CoordinateLimits<kN>::Limit> limits;
    for (const auto& [name, range] : spec.coordinate_limits) {
      limits.push_back({IndexOf(description.coordinates, name),
                        0.5 * (range.first + range.second),
                        0.5 * (range.second - range.first)});
    }
    for (int k = 0; k < num_knots; ++k) {
      AddConstraint(CoordinateLimits<kN>::Create(limits),
                    ConstraintGroup::kLimits,
                    k,
                    {trajectory->q(k)},
                    &losses,
                    ceres_problem,
                    constraints,
                    ConstraintKind::kInequality);
    }
  }
  // Fixed initial state.
  if (!fixed_q.empty()) {
    AddConstraint(FixedValues<kN>::Create(fixed_q),
                  ConstraintGroup::kBoundary,
                  0,
                  {trajectory->q(0)},
                  &losses,
                  ceres_problem,
                  constraints);
  }
  if (!fixed_qd.empty()) {
    AddConstraint(FixedValues<kN>::Create(fixed_qd),
                  ConstraintGroup::kBoundary,
                  0,
                  {trajectory->qd(0)},
                  &losses,
                  ceres_problem,
                  constraints);
  }
  if (spec.periodic) {
    const int last = num_knots - 1;
    AddConstraint(PeriodicState<Model>::Create(),
                  ConstraintGroup::kBoundary,
                  last,
                  {trajectory->q(0),
                   trajectory->qd(0),
                   trajectory->q(last),
                   trajectory->qd(last)},
                  &losses,
                  ceres_problem,
                  constraints);
  }
  if (spec.half_stride) {
    if constexpr (HasMirror<Model>::value && HasLegs<Model>::value) {
      const int last = num_knots - 1;
      AddConstraint(MirroredPeriodicity<Model>::Create(spec.speed,
                                                       num_knots,
                                                       Model::AlphaIndex(0),
                                                       Model::AlphaIndex(1)),
                    ConstraintGroup::kBoundary,
                    last,
                    {trajectory->q(0),
                     trajectory->qd(0),
                     trajectory->q(last),
                     trajectory->qd(last),
                     trajectory->h()},
                    &losses,
                    ceres_problem,
                    constraints);
    } else {
      *error = "half_stride: model " + description.name +
               " has no left/right mirror";
      return false;
    }
  }
  if (spec.free_time_step) {
    AddConstraint(TimeStepBounds::Create(spec.h_min, spec.h_max, spec.h),
                  ConstraintGroup::kLimits,
                  0,
                  {trajectory->h()},
                  &losses,
                  ceres_problem,
                  constraints,
                  ConstraintKind::kInequality);
  }
  // Cost: positive work (or its cost-of-transport share) per interval and
  // input, under the cost group's loss.
  if (spec.cost != "none") {
    const WorkQuadrature quadrature = ResolvedWorkQuadrature(spec);
    const bool displacement = quadrature == WorkQuadrature::kDisplacement;
    for (int k = 0; k + 1 < num_knots; ++k) {
      for (int i = 0; i < Model::kNumInputs; ++i) {
        ceres::LossFunction* loss = losses.For(ResidualGroup::kCost);
        if (spec.cost == "cost_of_transport") {
          ceres_problem->AddResidualBlock(CreateCostOfTransportResidual<Model>(
                                              quadrature,
                                              i,
                                              spec.speed,
                                              num_knots,
                                              problem->smoothing_pointer()),
                                          loss,
                                          trajectory->qd(k),
                                          trajectory->qd(k + 1),
                                          trajectory->tau(k + 1));
        } else if (displacement) {
          ceres_problem->AddResidualBlock(
              CreatePositiveWorkResidual<Model>(
                  quadrature, i, 1.0, problem->smoothing_pointer()),
              loss,
              trajectory->q(k),
              trajectory->q(k + 1),
              trajectory->tau(k + 1));
        } else {
          ceres_problem->AddResidualBlock(
              CreatePositiveWorkResidual<Model>(
                  quadrature, i, 1.0, problem->smoothing_pointer()),
              loss,
              trajectory->qd(k),
              trajectory->qd(k + 1),
              trajectory->tau(k + 1),
              trajectory->h());
        }
      }
    }
  }
  // Tracking: one measurement residual per entry, under the tracking loss.
  for (const CoordinateMeasurementSpec& measurement : spec.tracking) {
    ceres_problem->AddResidualBlock(
        CreateCoordinateMeasurementResidual<Model>(
            IndexOf(description.coordinates, measurement.coordinate),
            measurement.value,
            measurement.sigma),
        losses.For(ResidualGroup::kTracking),
        trajectory->q(measurement.knot));
  }
  *out = std::move(problem);
  return true;
}

}  // namespace

bool BuildGaitProblem(const ProblemSpec& spec,
                      const Trajectory* initial_guess,
                      std::unique_ptr<GaitProblem>* problem,
                      std::string* error) {
  ModelDescription description;
  if (!FindModelDescription(spec.model, &description)) {
    *error = "model.name: '" + spec.model + "' is not a known model";
    return false;
  }
  if (spec.knots < 2 || !(spec.h > 0.0)) {
    *error = "time: the spec needs knots >= 2 and h > 0";
    return false;
  }
  return DispatchOnModel(
      spec.model,
      [&](auto tag) {
        using Model = typename decltype(tag)::type;
        return BuildForModel<Model>(
            spec, description, initial_guess, problem, error);
      },
      error);
}

}  // namespace ceres_gait
