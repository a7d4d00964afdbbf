// GaitProblem: the transcription of a ProblemSpec into a ceres::Problem.
//
// Parameter blocks per knot k = 0 .. N-1: q_k [n], q'_k [n], tau_k [nu],
// lambda_k [nc], and one time step h [1]. tau_k and lambda_k act on the
// interval (t_{k-1}, t_k], so tau_0 acts on nothing and is not part of the
// problem; in a periodic problem lambda_0 is not either (knot 0 is knot N-1),
// nor in a half-stride problem (knot 0 is the mirror of knot N-1).
// Force blocks of different knots never share a residual, so the lambda (and
// tau) blocks form an independent set that SPARSE_SCHUR can eliminate.
//
// Residual blocks, all as augmented-Lagrangian constraints (ConstraintSet),
// added in this order:
//   dynamics  per interval k -> k+1: BackwardEulerDynamics or
//             PartialTrapezoidalDynamics (the scheme of the spec), blocks
//             (q_k, q'_k, q_{k+1}, q'_{k+1}, tau_{k+1}, lambda_{k+1}, h);
//   contact   per knot: ContactComplementarity at the current relaxation,
//             gap scale h0 = the spec's h, blocks (q_k, lambda_k), followed
//             for feet with a tangential force by the friction inequalities
//             FrictionCone (lambda_k) and NoSlip (q_k, q'_k, lambda_k);
//             these three groups through AddTrajectoryBlocks
//             (ceres_gait/transcription/trajectory_blocks.h), the embedding
//             entry, with the problem's ConstraintSet;
//   limits    CoordinateLimits on every q_k (inequalities);
//   boundary  FixedValues on q_0 and q'_0 for the fixed initial state;
//             PeriodicState (q_0, q'_0, q_N-1, q'_N-1) for a periodic problem;
//             MirroredPeriodicity (q_0, q'_0, q_N-1, q'_N-1, h) for a half
//             stride (mirror, average speed, equal hip angles at the end);
//   limits    TimeStepBounds on a free h (inequalities).
// Cost residual blocks (cost "positive_work", plain least-squares terms): one
// PositiveWorkCost per interval and input, blocks (q_k, q_{k+1}, tau_{k+1}),
// smoothed by the current smoothing value; cost "cost_of_transport": one
// PositivePowerCost per interval and input, blocks (q'_k, q'_{k+1},
// tau_{k+1}), weight 1 / (v (N - 1)); then one CoordinateMeasurement per
// tracking entry. Every residual comes from a factory of
// ceres_gait/transcription/residual_factories.h.
// Locked coordinates are held exactly by a ceres::SubsetManifold on every q
// and q' block.
//
// The GaitProblem owns the parameter memory (Trajectory), the relaxation
// value the contact residuals read, and the penalties and multipliers.
#ifndef CERES_GAIT_TRANSCRIPTION_GAIT_PROBLEM_H_
#define CERES_GAIT_TRANSCRIPTION_GAIT_PROBLEM_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ceres/problem.h"
#include "ceres_gait/models/model_catalog.h"
#include "ceres_gait/solvers/constraint_set.h"
#include "ceres_gait/transcription/problem_spec.h"
#include "ceres_gait/transcription/trajectory.h"

namespace ceres_gait {

class GaitProblem {
 public:
  // The model-specific functions the problem layer needs after building,
  // bound to the concrete model by the builder.
  struct ModelFunctions {
    // Normal gaps of every contact at q.
    std::function<void(const double* q, double* gaps)> contact_gaps;
    // Total mechanical energy (kinetic + potential) at (q, q').
    std::function<double(const double* q, const double* qd)> energy;
    // lambda index of the normal force of each contact.
    std::vector<int> normal_force_indices;
    // Mirrors of tau and lambda (half-stride problems; empty otherwise).
    std::function<void(const double* in, double* out)> mirror_inputs;
    std::function<void(const double* in, double* out)> mirror_contact_forces;
  };

  GaitProblem(const ProblemSpec& spec,
              const ModelDescription& model,
              std::vector<bool> continuous_coordinates,
              ModelFunctions functions,
              int num_knots);
  GaitProblem(const GaitProblem&) = delete;
  GaitProblem& operator=(const GaitProblem&) = delete;

  const ProblemSpec& spec() const { return spec_; }
  const ModelDescription& model() const { return model_; }
  // Per coordinate: velocity continuous through impacts (the paper's q-bar).
  const std::vector<bool>& continuous_coordinates() const {
    return continuous_coordinates_;
  }

  ceres::Problem* mutable_problem() { return problem_.get(); }
  Trajectory* mutable_trajectory() { return &trajectory_; }
  const Trajectory& trajectory() const { return trajectory_; }
  ConstraintSet* mutable_constraints() { return &constraints_; }
  const ConstraintSet& constraints() const { return constraints_; }

  // epsilon of the contact residuals; read at every evaluation.
  void SetRelaxation(double relaxation) { relaxation_ = relaxation; }
  double relaxation() const { return relaxation_; }
  const double* relaxation_pointer() const { return &relaxation_; }
  // delta of the positive-work smoothing; read at every evaluation.
  void SetSmoothing(double smoothing) { smoothing_ = smoothing; }
  double smoothing() const { return smoothing_; }
  const double* smoothing_pointer() const { return &smoothing_; }
  // Holds the time step constant (true) or frees it, for a free-h problem.
  void HoldTimeStep(bool hold);

  // Worst violation of conditions (2), (3) and (5) over knots and contacts,
  // max(0, -phi_y, -lambda_y, phi_y lambda_y) in normalised units: zero
  // exactly when phi_y >= 0, lambda_y >= 0 and phi_y lambda_y = 0, and
  // epsilon at a converged relaxed solution.
  GroupViolation ComplementarityViolation() const;
  // The objective with exact (unsmoothed) formulas: the positive work W for
  // cost "positive_work", W / Distance() for "cost_of_transport" (infinite
  // when the distance is not > 0), 0 for cost "none".
  double Objective() const;
  // Total energy at every knot.
  std::vector<double> Energies() const;
  // Normal gaps at every knot, contact after contact.
  std::vector<double> ContactGaps(int knot) const;
  int num_contacts() const {
    return static_cast<int>(functions_.normal_force_indices.size());
  }
  // True when knot 0 is the last knot (periodic) or its mirror (half
  // stride): then tau_0 and lambda_0 are not variables.
  bool cyclic() const {
    return spec_.periodic || spec_.half_stride || spec_.full_stride;
  }
  // The tau and lambda acting on the interval that ends at `knot`: those of
  // the knot itself; for knot 0 of a cyclic problem those of the last
  // interval (mirrored for a half stride). False (outputs untouched) for
  // knot 0 of other problems, which ends no interval.
  bool InputsAt(int knot, double* tau, double* lambda) const;
  // The x advanced over the grid, x_N-1 - x_0 (coordinate 0).
  double Distance() const;
  int normal_force_index(int contact) const {
    return functions_.normal_force_indices[contact];
  }
  // For a half stride, contact c's partner under the mirror (the contact
  // whose force Model::MirrorContactForces moves onto c: the biped {1, 0},
  // the quadruped {1, 0, 3, 2}); empty for other problems.
  std::vector<int> MirroredContacts() const;

 private:
  ProblemSpec spec_;
  ModelDescription model_;
  std::vector<bool> continuous_coordinates_;
  ModelFunctions functions_;
  Trajectory trajectory_;
  ConstraintSet constraints_;
  double relaxation_ = 0.0;
  double smoothing_ = 1e-2;
  std::unique_ptr<ceres::Problem> problem_;
};

// Builds the problem of `spec`. The initial guess is `initial_guess` when
// non-null (it must have the problem's shape and be finite) and otherwise the
// generic default: the initial state held at every knot, no forces. Returns
// false with a one-line *error on an inconsistent spec or guess.
bool BuildGaitProblem(const ProblemSpec& spec,
                      const Trajectory* initial_guess,
                      std::unique_ptr<GaitProblem>* problem,
                      std::string* error);

}  // namespace ceres_gait

#endif  // CERES_GAIT_TRANSCRIPTION_GAIT_PROBLEM_H_
