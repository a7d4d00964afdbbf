// The public residual API: one factory per residual of the method, for any
// model (Hopper1D, PlanarBiped, or a user's own type with the model functions
// of docs/embedding.md, "User models"), each returning a new
// ceres::CostFunction that the caller adds to a ceres::Problem of its own, with
// the parameter memory it owns and any ceres::LossFunction it chooses:
//
//   problem.AddResidualBlock(CreateDynamicsResidual(model, scheme), loss,
//                            q0, qd0, q1, qd1, tau1, lambda1, &h);
//
// Every factory states its parameter blocks in order with their sizes (n =
// Model::kNumCoordinates, nu = Model::kNumInputs, nc =
// Model::kNumContactForces). The residuals are the constraint values
// themselves (c = 0 is satisfied), so added as plain least-squares terms they
// are soft constraints; scale them with ceres::ScaledLoss, or wrap them in an
// AugmentedLagrangianCostFunction (residuals/augmented_lagrangian_cost_
// function.h) for the exact constraints the gait optimiser uses. The
// inequalities (friction cone, no slip, coordinate limits, time-step bounds)
// are g <= 0 and must be wrapped as ConstraintKind::kInequality. Formulas and
// units are in each residual's header, named below.
//
// Model requirements: MassMatrix, GeneralizedForces, ContactJacobian,
// ContactGaps, NormalForceIndex and the size constants for dynamics and
// contact; MotorCoordinates for work; Mirror (ceres_gait/models/model_traits.h)
// for the mirrored boundary; SampleConfiguration only where continuous
// coordinates are detected (the partial trapezoidal scheme without explicit
// flags).
#ifndef CERES_GAIT_TRANSCRIPTION_RESIDUAL_FACTORIES_H_
#define CERES_GAIT_TRANSCRIPTION_RESIDUAL_FACTORIES_H_

#include <array>
#include <utility>
#include <vector>

#include "ceres/cost_function.h"
#include "ceres_gait/models/continuous_coordinates.h"
#include "ceres_gait/residuals/backward_euler_dynamics.h"
#include "ceres_gait/residuals/contact_complementarity.h"
#include "ceres_gait/residuals/coordinate_limits.h"
#include "ceres_gait/residuals/coordinate_measurement.h"
#include "ceres_gait/residuals/fixed_values.h"
#include "ceres_gait/residuals/friction_cone.h"
#include "ceres_gait/residuals/mirrored_periodicity.h"
#include "ceres_gait/residuals/no_slip.h"
#include "ceres_gait/residuals/partial_trapezoidal_dynamics.h"
#include "ceres_gait/residuals/periodic_state.h"
#include "ceres_gait/residuals/positive_power_cost.h"
#include "ceres_gait/residuals/positive_work_cost.h"
#include "ceres_gait/residuals/stride_periodicity.h"
#include "ceres_gait/residuals/time_step_bounds.h"
#include "ceres_gait/residuals/trapezoidal_positive_work_cost.h"
#include "ceres_gait/transcription/metrics.h"
#include "ceres_gait/transcription/scheme.h"

namespace ceres_gait {

// ---- dynamics -------------------------------------------------------------

// The discretised equations of motion of one interval k -> k+1
// (ceres_gait/residuals/backward_euler_dynamics.h,
// residuals/partial_trapezoidal_ dynamics.h), 2n residuals. Blocks: q_k [n],
// q'_k [n], q_{k+1} [n], q'_{k+1} [n], tau_{k+1} [nu], lambda_{k+1} [nc], h
// [1]. `continuous` marks the velocity-continuous coordinates (the paper's
// q-bar); the partial trapezoidal scheme needs them, backward Euler ignores
// them.
template <typename Model>
ceres::CostFunction* CreateDynamicsResidual(
    const Model& model,
    Scheme scheme,
    const std::array<bool, Model::kNumCoordinates>& continuous) {
  if (scheme == Scheme::kBackwardEuler) {
    return BackwardEulerDynamics<Model>::Create(model);
  }
  return PartialTrapezoidalDynamics<Model>::Create(model, continuous);
}

// The same, detecting the continuous coordinates from the model
// (ceres_gait/models/continuous_coordinates.h; needs Model::SampleConfiguration
// for the partial trapezoidal scheme). Detection samples the model: call it
// once per model and pass the flags when creating many residuals.
template <typename Model>
ceres::CostFunction* CreateDynamicsResidual(const Model& model, Scheme scheme) {
  if (scheme == Scheme::kBackwardEuler) {
    return BackwardEulerDynamics<Model>::Create(model);
  }
  return CreateDynamicsResidual(
      model, scheme, DetectContinuousCoordinates(model));
}

// ---- contact --------------------------------------------------------------

// Relaxed complementarity of one knot, phi_y lambda_y = epsilon as a smoothed
// Fischer-Burmeister residual per contact (residuals/contact_
// complementarity.h), kNumContacts residuals. Blocks: q_k [n], lambda_k
// [nc]. `relaxation` points at epsilon > 0, is read at every evaluation and
// must outlive the cost function; `gap_scale` h0 > 0 divides the gap (the
// grid's time step is a good choice).
template <typename Model>
ceres::CostFunction* CreateContactResidual(const Model& model,
                                           const double* relaxation,
                                           double gap_scale) {
  return ContactComplementarity<Model>::Create(model, relaxation, gap_scale);
}

// Linearised friction cone of one knot, g <= 0
// (ceres_gait/residuals/friction_cone.h), 2 rows per contact with a tangential
// force. Blocks: lambda_k [nc].
template <typename Model>
ceres::CostFunction* CreateFrictionConeConstraint(double mu) {
  return FrictionCone<Model>::Create(mu);
}

// No slip of a loaded foot, |Psi_x lambda_y| <= max(epsilon, floor) as g <= 0
// (ceres_gait/residuals/no_slip.h), 2 rows per contact. Blocks: q_k [n], q'_k
// [n], lambda_k [nc]. `relaxation` as for CreateContactResidual.
template <typename Model>
ceres::CostFunction* CreateNoSlipConstraint(const Model& model,
                                            const double* relaxation,
                                            double floor) {
  return NoSlip<Model>::Create(model, relaxation, floor);
}

// ---- cost -----------------------------------------------------------------

// Positive work of input `input` over one interval, 1/2 r^2 = weight *
// smoothed positive work (ceres_gait/residuals/positive_work_cost.h,
// ceres_gait/residuals/trapezoidal_positive_work_cost.h). `smoothing` points at
// the softplus width delta > 0. Blocks depend on the quadrature:
//   kDisplacement       q_k [n], q_{k+1} [n], tau_{k+1} [nu];
//   kTrapezoidalPower   q'_k [n], q'_{k+1} [n], tau_{k+1} [nu], h [1].
template <typename Model>
ceres::CostFunction* CreatePositiveWorkResidual(WorkQuadrature quadrature,
                                                int input,
                                                double weight,
                                                const double* smoothing) {
  if (quadrature == WorkQuadrature::kDisplacement) {
    return PositiveWorkCost<Model>::Create(input, weight, smoothing);
  }
  return TrapezoidalPositiveWorkCost<Model>::Create(input, weight, smoothing);
}

// The cost-of-transport share of input `input` over one interval of an N-knot
// grid at average speed v, 1/2 r^2 = work+ / (v (N - 1) h)
// (ceres_gait/residuals/positive_power_cost.h). Blocks: q'_k [n], q'_{k+1} [n],
// tau_{k+1} [nu].
template <typename Model>
ceres::CostFunction* CreateCostOfTransportResidual(WorkQuadrature quadrature,
                                                   int input,
                                                   double speed,
                                                   int num_knots,
                                                   const double* smoothing) {
  const bool end_point = quadrature == WorkQuadrature::kDisplacement;
  return PositivePowerCost<Model>::Create(input,
                                          1.0 / (speed * (num_knots - 1)),
                                          end_point ? 0.0 : 0.5,
                                          end_point ? 1.0 : 0.5,
                                          smoothing);
}

// ---- boundary -------------------------------------------------------------

// q and q' of the last knot equal those of the first
// (ceres_gait/residuals/periodic_state.h), 2n residuals. Blocks: q_first [n],
// q'_first [n], q_last [n], q'_last [n].
template <typename Model>
ceres::CostFunction* CreatePeriodicResidual() {
  return PeriodicState<Model>::Create();
}

// Half-stride boundary: the last knot is the mirror of the first, advanced by
// v (N - 1) h, with equal hip angles at the end
// (ceres_gait/residuals/mirrored_periodicity.h; needs Model::Mirror). Blocks:
// q_first [n], q'_first [n], q_last [n], q'_last [n], h [1]. Angle indices -1
// omit the equal-angle row.
template <typename Model>
ceres::CostFunction* CreateMirroredPeriodicResidual(double speed,
                                                    int num_knots,
                                                    int left_angle,
                                                    int right_angle) {
  return MirroredPeriodicity<Model>::Create(
      speed, num_knots, left_angle, right_angle);
}

// Full-stride boundary: the last knot is the first, advanced by v (N - 1) h
// in x (ceres_gait/residuals/stride_periodicity.h), 2n residuals. Blocks:
// q_first [n], q'_first [n], q_last [n], q'_last [n], h [1].
template <typename Model>
ceres::CostFunction* CreateStridePeriodicResidual(double speed, int num_knots) {
  return StridePeriodicity<Model>::Create(speed, num_knots);
}

// Selected entries of one q or q' block held at values: r_j = x[i_j] - v_j
// (ceres_gait/residuals/fixed_values.h). Blocks: x [n].
template <typename Model>
ceres::CostFunction* CreateFixedValuesResidual(
    std::vector<std::pair<int, double>> index_and_value) {
  return FixedValues<Model::kNumCoordinates>::Create(
      std::move(index_and_value));
}

// ---- limits ---------------------------------------------------------------

// Box limits |q[index_j] - center_j| <= limit_j on selected entries of one q
// block, g <= 0 (ceres_gait/residuals/coordinate_limits.h), 2 rows per
// limited entry. Blocks: q_k [n].
template <typename Model>
ceres::CostFunction* CreateCoordinateLimitsConstraint(
    std::vector<typename CoordinateLimits<Model::kNumCoordinates>::Limit>
        limits) {
  return CoordinateLimits<Model::kNumCoordinates>::Create(std::move(limits));
}

// Bounds h_min <= h <= h_max on a free time step, g = ((h_min - h) / h_scale,
// (h - h_max) / h_scale) <= 0 (ceres_gait/residuals/time_step_bounds.h).
// Blocks: h [1].
inline ceres::CostFunction* CreateTimeStepBoundsConstraint(double h_min,
                                                           double h_max,
                                                           double h_scale) {
  return TimeStepBounds::Create(h_min, h_max, h_scale);
}

// ---- tracking -------------------------------------------------------------

// A measurement z +- sigma of coordinate `index` of one q (or q') block:
// r = (x[index] - z) / sigma (ceres_gait/residuals/coordinate_measurement.h).
// Blocks: x [n].
template <typename Model>
ceres::CostFunction* CreateCoordinateMeasurementResidual(int index,
                                                         double value,
                                                         double sigma) {
  return CoordinateMeasurement<Model::kNumCoordinates>::Create(
      index, value, sigma);
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_TRANSCRIPTION_RESIDUAL_FACTORIES_H_
