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
#include "ceres_gait/residuals/coordinate_limits.h"
#include "ceres_gait/transcription/generic_guess.h"
#include "ceres_gait/transcription/loss_functions.h"
#include "ceres_gait/transcription/metrics.h"
#include "ceres_gait/transcription/residual_factories.h"
#include "ceres_gait/transcription/trajectory_blocks.h"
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
  if (spec_.periodic || spec_.full_stride) return InputsAt(last, tau, lambda);
  if (!spec_.half_stride) return false;
  functions_.mirror_inputs(trajectory_.tau(last), tau);
  functions_.mirror_contact_forces(trajectory_.lambda(last), lambda);
  return true;
}

std::vector<int> GaitProblem::MirroredContacts() const {
  if (!spec_.half_stride) return {};
  // Mirror force vectors that mark each contact's normal force with its
  // contact number, and read where each mark lands.
  const int nc = trajectory_.num_contact_forces();
  std::vector<double> marks(nc, -1.0), mirrored(nc);
  for (int c = 0; c < num_contacts(); ++c) marks[normal_force_index(c)] = c;
  functions_.mirror_contact_forces(marks.data(), mirrored.data());
  std::vector<int> partners(num_contacts());
  for (int c = 0; c < num_contacts(); ++c) {
    partners[c] = static_cast<int>(mirrored[normal_force_index(c)]);
  }
  return partners;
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
    case ConstraintGroup::kWork:  // (multiple shooting only)
      return ResidualGroup::kCost;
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

// The problem under construction and the per-group losses its blocks share.
struct GaitProblemAssembly {
  GaitProblem* problem;
  GroupLossFunctions* losses;

  const ProblemSpec& spec() const { return problem->spec(); }
  const ModelDescription& description() const { return problem->model(); }
  Trajectory* trajectory() const { return problem->mutable_trajectory(); }
  ceres::LossFunction* LossFor(ConstraintGroup group) const {
    return losses->For(LossGroupOf(group));
  }
  // Adds one augmented-Lagrangian constraint block to the problem and its
  // constraint set, under its group's loss.
  void AddConstraint(ceres::CostFunction* constraint,
                     ConstraintGroup group,
                     int knot,
                     std::vector<double*> parameters,
                     ConstraintKind kind = ConstraintKind::kEquality) const {
    problem->mutable_constraints()->AddConstraint(constraint,
                                                  group,
                                                  knot,
                                                  std::move(parameters),
                                                  problem->mutable_problem(),
                                                  kind,
                                                  LossFor(group));
  }
};

// The coordinates the spec locks and the initial entries it fixes, as
// indices into q.
struct InitialStateIndices {
  std::vector<int> locked;  // ascending
  // (index, value) of the fixed initial q and q' entries of coordinates that
  // are not locked (a locked coordinate holds its initial q at every knot).
  std::vector<std::pair<int, double>> fixed_q;
  std::vector<std::pair<int, double>> fixed_qd;
};

// The model functions the GaitProblem evaluates after building, bound to
// `model`.
template <typename Model>
GaitProblem::ModelFunctions BindModelFunctions(const Model& model) {
  constexpr int kN = Model::kNumCoordinates;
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
  return functions;
}

// False with *error when a tracking entry is off the grid or names no
// coordinate of the model.
bool CheckTracking(const ProblemSpec& spec,
                   const ModelDescription& description,
                   std::string* error) {
  for (size_t i = 0; i < spec.tracking.size(); ++i) {
    const CoordinateMeasurementSpec& measurement = spec.tracking[i];
    if (measurement.knot < 0 || measurement.knot >= spec.knots ||
        IndexOf(description.coordinates, measurement.coordinate) < 0) {
      *error = "tracking[" + std::to_string(i) +
               "]: " + measurement.coordinate + " at knot " +
               std::to_string(measurement.knot) + " is not on the grid of " +
               std::to_string(spec.knots) + " knots";
      return false;
    }
  }
  return true;
}

// The locked coordinates and fixed initial entries of `spec`; false with
// *error when a locked coordinate is given a nonzero initial velocity.
bool ResolveInitialState(const ProblemSpec& spec,
                         const ModelDescription& description,
                         InitialStateIndices* indices,
                         std::string* error) {
  std::vector<int>& locked = indices->locked;
  for (const std::string& name : spec.locked_coordinates) {
    locked.push_back(IndexOf(description.coordinates, name));
  }
  std::sort(locked.begin(), locked.end());
  const auto is_locked = [&locked](int index) {
    return std::binary_search(locked.begin(), locked.end(), index);
  };
  for (const auto& [name, value] : spec.initial_q) {
    const int index = IndexOf(description.coordinates, name);
    if (!is_locked(index)) indices->fixed_q.emplace_back(index, value);
  }
  for (const auto& [name, value] : spec.initial_qd) {
    const int index = IndexOf(description.coordinates, name);
    if (!is_locked(index)) {
      indices->fixed_qd.emplace_back(index, value);
    } else if (value != 0.0) {
      *error = "initial_state.qd." + name +
               ": a locked coordinate has zero velocity";
      return false;
    }
  }
  return true;
}

// Writes the initial guess into the problem's trajectory: `initial_guess`
// when non-null (false with *error unless it has the problem's shape and is
// finite), otherwise the generic guess of the spec from the nominal
// configuration with the fixed initial entries; then the seeded perturbation,
// and the locked coordinates at their initial values at rest.
template <typename Model>
bool SetInitialGuess(const Model& model,
                     const InitialStateIndices& initial_state,
                     const Trajectory* initial_guess,
                     GaitProblem* problem,
                     std::string* error) {
  constexpr int kN = Model::kNumCoordinates;
  const ProblemSpec& spec = problem->spec();
  Trajectory* trajectory = problem->mutable_trajectory();
  if (initial_guess != nullptr) {
    if (!initial_guess->SameShape(*trajectory)) {
      *error = "initial guess: shape differs from the problem (" +
               std::to_string(initial_guess->num_knots()) + " knots, " +
               std::to_string(spec.knots) + " expected)";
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
    for (const auto& [index, value] : initial_state.fixed_q) q0[index] = value;
    for (const auto& [index, value] : initial_state.fixed_qd) {
      qd0[index] = value;
    }
    FillGenericGuess<Model>(spec, q0, qd0, trajectory);
  }
  if (spec.seed > 0) {
    PerturbReproducibly(spec.seed, spec.seed_perturbation, trajectory);
  }
  const std::vector<std::string>& coordinates = problem->model().coordinates;
  for (int k = 0; k < spec.knots; ++k) {
    for (int index : initial_state.locked) {
      trajectory->q(k)[index] = spec.initial_q.at(coordinates[index]);
      trajectory->qd(k)[index] = 0.0;
    }
  }
  return true;
}

// Adds the parameter blocks in the order the solver sees them: per knot q_k,
// q'_k, lambda_k (not lambda_0 of a cyclic problem), tau_k (k >= 1); then h,
// constant unless the spec frees it. The `locked` coordinates are held by a
// ceres::SubsetManifold on every q and q' block (the whole block constant
// when every coordinate is locked).
template <typename Model>
void AddParameterBlocks(const std::vector<int>& locked, GaitProblem* problem) {
  constexpr int kN = Model::kNumCoordinates;
  ceres::Problem* ceres_problem = problem->mutable_problem();
  Trajectory* trajectory = problem->mutable_trajectory();
  for (int k = 0; k < trajectory->num_knots(); ++k) {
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
  if (!problem->spec().free_time_step) {
    ceres_problem->SetParameterBlockConstant(trajectory->h());
  }
}

// The motion model through the embedding entry AddTrajectoryBlocks, as exact
// constraints of the problem's set: dynamics per interval, then per knot the
// contact complementarity (gap scale h0 = the spec's h) and, for models with
// friction, the friction cone and no slip.
template <typename Model>
void AddMotionModel(const Model& model,
                    const std::array<bool, Model::kNumCoordinates>& continuous,
                    const GaitProblemAssembly& assembly) {
  const ProblemSpec& spec = assembly.spec();
  GaitProblem* problem = assembly.problem;
  TrajectoryBlocksOptions<Model> options;
  options.scheme = spec.scheme;
  options.has_continuous_coordinates = true;
  options.continuous = continuous;
  options.relaxation = problem->relaxation_pointer();
  options.gap_scale = spec.h;
  // In a cyclic problem knot 0 is knot N-1 (or its mirror), whose block
  // already holds it; lambda_0 then acts on no interval and is not a variable
  // (a lone FB residual on it has a vanishing gradient for large lambda and
  // left knot 0 "in contact" with phi lambda = 9e-4 on hopper_stand).
  options.first_contact_knot = problem->cyclic() ? 1 : 0;
  options.dynamics_loss = assembly.LossFor(ConstraintGroup::kDynamics);
  options.contact_loss = assembly.LossFor(ConstraintGroup::kContact);
  if constexpr (HasFriction<Model>::value) {
    // Created only for a model whose friction blocks will own it.
    options.friction_loss = assembly.LossFor(ConstraintGroup::kFriction);
  }
  options.no_slip_floor = spec.no_slip_floor;
  options.constraints = problem->mutable_constraints();
  TrajectoryBlocks blocks;
  AddTrajectoryBlocks(model,
                      options,
                      problem->mutable_trajectory(),
                      problem->mutable_problem(),
                      &blocks);
}

// The coordinate ranges of the spec as inequalities on every q_k.
template <typename Model>
void AddCoordinateLimits(const GaitProblemAssembly& assembly) {
  const ProblemSpec& spec = assembly.spec();
  if (spec.coordinate_limits.empty()) return;
  std::vector<typename CoordinateLimits<Model::kNumCoordinates>::Limit> limits;
  for (const auto& [name, range] : spec.coordinate_limits) {
    limits.push_back({IndexOf(assembly.description().coordinates, name),
                      0.5 * (range.first + range.second),
                      0.5 * (range.second - range.first)});
  }
  Trajectory* trajectory = assembly.trajectory();
  for (int k = 0; k < spec.knots; ++k) {
    assembly.AddConstraint(CreateCoordinateLimitsConstraint<Model>(limits),
                           ConstraintGroup::kLimits,
                           k,
                           {trajectory->q(k)},
                           ConstraintKind::kInequality);
  }
}

// The boundary conditions: the fixed initial q and q' entries on knot 0, the
// periodicity of a periodic problem, the advanced periodicity of a full
// stride and the mirrored periodicity of a half stride (false with *error for
// a model without a left/right mirror).
template <typename Model>
bool AddBoundaryConditions(const InitialStateIndices& initial_state,
                           const GaitProblemAssembly& assembly,
                           std::string* error) {
  const ProblemSpec& spec = assembly.spec();
  Trajectory* trajectory = assembly.trajectory();
  const int last = spec.knots - 1;
  if (!initial_state.fixed_q.empty()) {
    assembly.AddConstraint(
        CreateFixedValuesResidual<Model>(initial_state.fixed_q),
        ConstraintGroup::kBoundary,
        0,
        {trajectory->q(0)});
  }
  if (!initial_state.fixed_qd.empty()) {
    assembly.AddConstraint(
        CreateFixedValuesResidual<Model>(initial_state.fixed_qd),
        ConstraintGroup::kBoundary,
        0,
        {trajectory->qd(0)});
  }
  if (spec.periodic) {
    assembly.AddConstraint(CreatePeriodicResidual<Model>(),
                           ConstraintGroup::kBoundary,
                           last,
                           {trajectory->q(0),
                            trajectory->qd(0),
                            trajectory->q(last),
                            trajectory->qd(last)});
  }
  if (spec.full_stride) {
    assembly.AddConstraint(
        CreateStridePeriodicResidual<Model>(spec.speed, spec.knots),
        ConstraintGroup::kBoundary,
        last,
        {trajectory->q(0),
         trajectory->qd(0),
         trajectory->q(last),
         trajectory->qd(last),
         trajectory->h()});
  }
  if (!spec.half_stride) return true;
  if constexpr (HasMirror<Model>::value && HasLegs<Model>::value) {
    assembly.AddConstraint(
        CreateMirroredPeriodicResidual<Model>(
            spec.speed, spec.knots, Model::AlphaIndex(0), Model::AlphaIndex(1)),
        ConstraintGroup::kBoundary,
        last,
        {trajectory->q(0),
         trajectory->qd(0),
         trajectory->q(last),
         trajectory->qd(last),
         trajectory->h()});
    return true;
  } else {
    *error = "half_stride: model " + assembly.description().name +
             " has no left/right mirror";
    return false;
  }
}

// Bounds h_min <= h <= h_max on a free time step.
void AddTimeStepBounds(const GaitProblemAssembly& assembly) {
  const ProblemSpec& spec = assembly.spec();
  if (!spec.free_time_step) return;
  assembly.AddConstraint(
      CreateTimeStepBoundsConstraint(spec.h_min, spec.h_max, spec.h),
      ConstraintGroup::kLimits,
      0,
      {assembly.trajectory()->h()},
      ConstraintKind::kInequality);
}

// The cost, plain least-squares terms under the cost group's loss: positive
// work (or its cost-of-transport share) per interval and input.
template <typename Model>
void AddCost(const GaitProblemAssembly& assembly) {
  const ProblemSpec& spec = assembly.spec();
  if (spec.cost == "none") return;
  ceres::Problem* ceres_problem = assembly.problem->mutable_problem();
  Trajectory* trajectory = assembly.trajectory();
  const double* smoothing = assembly.problem->smoothing_pointer();
  const WorkQuadrature quadrature = ResolvedWorkQuadrature(spec);
  const bool displacement = quadrature == WorkQuadrature::kDisplacement;
  for (int k = 0; k + 1 < spec.knots; ++k) {
    for (int i = 0; i < Model::kNumInputs; ++i) {
      ceres::LossFunction* loss = assembly.losses->For(ResidualGroup::kCost);
      if (spec.cost == "cost_of_transport") {
        ceres_problem->AddResidualBlock(
            CreateCostOfTransportResidual<Model>(
                quadrature, i, spec.speed, spec.knots, smoothing),
            loss,
            trajectory->qd(k),
            trajectory->qd(k + 1),
            trajectory->tau(k + 1));
      } else if (displacement) {
        ceres_problem->AddResidualBlock(
            CreatePositiveWorkResidual<Model>(quadrature, i, 1.0, smoothing),
            loss,
            trajectory->q(k),
            trajectory->q(k + 1),
            trajectory->tau(k + 1));
      } else {
        ceres_problem->AddResidualBlock(
            CreatePositiveWorkResidual<Model>(quadrature, i, 1.0, smoothing),
            loss,
            trajectory->qd(k),
            trajectory->qd(k + 1),
            trajectory->tau(k + 1),
            trajectory->h());
      }
    }
  }
}

// One measurement residual per tracking entry, under the tracking loss.
template <typename Model>
void AddTracking(const GaitProblemAssembly& assembly) {
  for (const CoordinateMeasurementSpec& measurement :
       assembly.spec().tracking) {
    assembly.problem->mutable_problem()->AddResidualBlock(
        CreateCoordinateMeasurementResidual<Model>(
            IndexOf(assembly.description().coordinates, measurement.coordinate),
            measurement.value,
            measurement.sigma),
        assembly.losses->For(ResidualGroup::kTracking),
        assembly.trajectory()->q(measurement.knot));
  }
}

// The problem of `spec` for the model type Model: parameter blocks, motion
// model, limits, boundary conditions, cost and tracking, added to the
// ceres::Problem in this order, over the initial guess.
template <typename Model>
bool BuildForModel(const ProblemSpec& spec,
                   const ModelDescription& description,
                   const Trajectory* initial_guess,
                   std::unique_ptr<GaitProblem>* out,
                   std::string* error) {
  typename Model::Parameters parameters;
  if (!ModelParametersOf(spec.model_parameters, &parameters, error)) {
    return false;
  }
  const Model model(parameters);
  const std::array<bool, Model::kNumCoordinates> continuous =
      DetectContinuousCoordinates(model);
  auto problem = std::make_unique<GaitProblem>(
      spec,
      description,
      std::vector<bool>(continuous.begin(), continuous.end()),
      BindModelFunctions(model),
      spec.knots);
  InitialStateIndices initial_state;
  if (!CheckTracking(spec, description, error) ||
      !ResolveInitialState(spec, description, &initial_state, error) ||
      !SetInitialGuess(
          model, initial_state, initial_guess, problem.get(), error)) {
    return false;
  }

  ConstraintSet* constraints = problem->mutable_constraints();
  constraints->set_boundary_scale(spec.knots - 1);
  constraints->SetPenalty(spec.homotopy.initial_penalty);
  problem->SetRelaxation(spec.homotopy.initial_relaxation);
  GroupLossFunctions losses(spec.losses);
  const GaitProblemAssembly assembly{problem.get(), &losses};
  AddParameterBlocks<Model>(initial_state.locked, problem.get());
  AddMotionModel(model, continuous, assembly);
  AddCoordinateLimits<Model>(assembly);
  if (!AddBoundaryConditions<Model>(initial_state, assembly, error)) {
    return false;
  }
  AddTimeStepBounds(assembly);
  AddCost<Model>(assembly);
  AddTracking<Model>(assembly);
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
