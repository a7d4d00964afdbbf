// AddTrajectoryBlocks: adds the motion model of a whole trajectory -- the
// dynamics of every interval and the relaxed contact conditions of every knot
// -- to a ceres::Problem that the caller owns, over parameter memory that the
// caller owns (a Trajectory), and returns the residual block ids by group.
//
// This is the embedding entry point for estimation and identification: add
// the motion model here, your own measurement, prior or tracking residuals
// beside it (e.g. CreateCoordinateMeasurementResidual of
// ceres_gait/transcription/residual_factories.h), choose a loss per group, and
// solve with ceres::Solve. The blocks are the soft (least-squares) form of the
// constraints: scale them with a ceres::ScaledLoss to weigh the motion model
// against the measurements. The gait optimiser
// (ceres_gait/transcription/gait_problem.h) builds the same residuals as exact
// augmented-Lagrangian constraints.
//
// Parameter blocks added, per knot k = 0 .. N-1: q_k [n], q'_k [n],
// lambda_k [nc]; per knot k >= 1: tau_k [nu]; and h [1]. Residual blocks:
//   dynamics  per interval k -> k+1: (q_k, q'_k, q_{k+1}, q'_{k+1}, tau_{k+1},
//             lambda_{k+1}, h), CreateDynamicsResidual;
//   contact   per knot k >= first_contact_knot: (q_k, lambda_k),
//             CreateContactResidual;
//   friction  when friction_penalty is set and the model has friction
//             (ceres_gait/models/model_traits.h): per knot, the friction cone
//             (lambda_k) and no slip (q_k, q'_k, lambda_k) as
//             augmented-Lagrangian inequalities with that penalty.
// Blocks the caller wants fixed (the inputs in estimation, h on a fixed grid)
// it sets constant itself with ceres::Problem::SetParameterBlockConstant.
#ifndef CERES_GAIT_TRANSCRIPTION_TRAJECTORY_BLOCKS_H_
#define CERES_GAIT_TRANSCRIPTION_TRAJECTORY_BLOCKS_H_

#include <array>
#include <vector>

#include "ceres/loss_function.h"
#include "ceres/problem.h"
#include "ceres_gait/models/model_traits.h"
#include "ceres_gait/residuals/augmented_lagrangian_cost_function.h"
#include "ceres_gait/transcription/residual_factories.h"
#include "ceres_gait/transcription/scheme.h"
#include "ceres_gait/transcription/trajectory.h"
#include "glog/logging.h"

namespace ceres_gait {

template <typename Model>
struct TrajectoryBlocksOptions {
  // The dynamics discretisation.
  Scheme scheme = Scheme::kPartialTrapezoid;
  // Velocity-continuous coordinates for the partial trapezoidal scheme; when
  // false they are detected from the model (DetectContinuousCoordinates).
  bool has_continuous_coordinates = false;
  std::array<bool, Model::kNumCoordinates> continuous{};
  // epsilon of the contact (and no-slip) residuals; required, read at every
  // evaluation, must outlive the problem. Lower it between solves.
  const double* relaxation = nullptr;
  // h0 of the contact residual; 0: the trajectory's h at the time of the call.
  double gap_scale = 0.0;
  // Knots before this one get no contact residual (1 for a cyclic grid whose
  // knot 0 repeats the last one).
  int first_contact_knot = 0;
  // Loss of each group, one object shared by all of its blocks, or nullptr
  // (plain least squares). The ceres::Problem takes ownership as its
  // Options::loss_function_ownership says (by default it does).
  ceres::LossFunction* dynamics_loss = nullptr;
  ceres::LossFunction* contact_loss = nullptr;
  // Penalty rho of the friction inequalities (must outlive the problem);
  // nullptr adds none.
  const double* friction_penalty = nullptr;
  // no-slip band floor b_min (ceres_gait/residuals/no_slip.h).
  double no_slip_floor = 3e-7;
};

// Residual block ids by group, in knot order.
struct TrajectoryBlocks {
  std::vector<ceres::ResidualBlockId> dynamics;  // interval k -> k+1 at [k]
  std::vector<ceres::ResidualBlockId> contact;   // knot first_contact_knot + i
  std::vector<ceres::ResidualBlockId> friction;  // cone and no slip per knot
};

template <typename Model>
void AddTrajectoryBlocks(const Model& model,
                         const TrajectoryBlocksOptions<Model>& options,
                         Trajectory* trajectory,
                         ceres::Problem* problem,
                         TrajectoryBlocks* blocks) {
  constexpr int kN = Model::kNumCoordinates;
  CHECK(options.relaxation != nullptr) << "options.relaxation is required";
  CHECK_EQ(trajectory->num_coordinates(), kN);
  CHECK_EQ(trajectory->num_inputs(), Model::kNumInputs);
  CHECK_EQ(trajectory->num_contact_forces(), Model::kNumContactForces);
  const int num_knots = trajectory->num_knots();
  const double gap_scale =
      options.gap_scale > 0.0 ? options.gap_scale : trajectory->h_value();
  CHECK_GT(gap_scale, 0.0) << "gap scale: set options.gap_scale or h > 0";
  const std::array<bool, kN> continuous =
      options.has_continuous_coordinates ||
              options.scheme == Scheme::kBackwardEuler
          ? options.continuous
          : DetectContinuousCoordinates(model);

  *blocks = TrajectoryBlocks();
  for (int k = 0; k + 1 < num_knots; ++k) {
    blocks->dynamics.push_back(problem->AddResidualBlock(
        CreateDynamicsResidual(model, options.scheme, continuous),
        options.dynamics_loss,
        trajectory->IntervalBlocks(k)));
  }
  for (int k = options.first_contact_knot; k < num_knots; ++k) {
    blocks->contact.push_back(problem->AddResidualBlock(
        CreateContactResidual(model, options.relaxation, gap_scale),
        options.contact_loss,
        {trajectory->q(k), trajectory->lambda(k)}));
    if constexpr (HasFriction<Model>::value) {
      if (options.friction_penalty == nullptr) continue;
      blocks->friction.push_back(problem->AddResidualBlock(
          new AugmentedLagrangianCostFunction(
              CreateFrictionConeConstraint<Model>(model.parameters().mu),
              ConstraintKind::kInequality,
              options.friction_penalty),
          nullptr,
          {trajectory->lambda(k)}));
      blocks->friction.push_back(problem->AddResidualBlock(
          new AugmentedLagrangianCostFunction(
              CreateNoSlipConstraint(
                  model, options.relaxation, options.no_slip_floor),
              ConstraintKind::kInequality,
              options.friction_penalty),
          nullptr,
          {trajectory->q(k), trajectory->qd(k), trajectory->lambda(k)}));
    }
  }
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_TRANSCRIPTION_TRAJECTORY_BLOCKS_H_
