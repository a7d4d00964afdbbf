// ConstraintSet: the constraint residual blocks of a transcribed problem,
// grouped (dynamics, contact, boundary, limits, friction; the shooting adds
// interior, end_contact and work), each an
// augmented-Lagrangian cost function with its knot and parameter blocks, so
// that the homotopy driver can measure violations, update multipliers and set
// penalties between ceres::Solve calls without knowing the model.
#ifndef CERES_GAIT_SOLVERS_CONSTRAINT_SET_H_
#define CERES_GAIT_SOLVERS_CONSTRAINT_SET_H_

#include <array>
#include <vector>

#include "ceres/loss_function.h"
#include "ceres/problem.h"
#include "ceres_gait/residuals/augmented_lagrangian_cost_function.h"

namespace ceres_gait {

enum class ConstraintGroup {
  kDynamics = 0,    // discretised equations of motion, one block per interval
  kContact = 1,     // relaxed complementarity, one block per knot
  kBoundary = 2,    // initial / final state conditions, periodicity
  kLimits = 3,      // inequality bounds (time step, coordinate ranges)
  kFriction = 4,    // friction cone and no-slip of loaded feet, per knot
  kInterior = 5,    // clearance between the nodes of a shooting interval,
                    // one block per interval
  kEndContact = 6,  // contact conditions at a shooting phase's end state,
                    // up to two blocks per phase (at its last interval's
                    // index: the inequalities, a lift-off's lambda_x = 0)
  kWork = 7,        // the epigraph rows of an exact positive work, slack >=
                    // work term (a shooting solved by the interior point),
                    // one block per interval
};
constexpr int kNumConstraintGroups = 8;
const char* ToString(ConstraintGroup group);

// The worst violation within one group, and where it is.
struct GroupViolation {
  double max_violation = 0.0;
  int knot = -1;  // knot of the worst row (interval k -> k+1 reports k+1)
  int row = -1;   // row within that block
};

class ConstraintSet {
 public:
  struct Block {
    ConstraintGroup group;
    int knot;
    AugmentedLagrangianCostFunction* cost;  // owned by the ceres::Problem
    std::vector<double*> parameters;
  };

  // Penalty rho of each group; the cost functions read it through a pointer.
  const double* penalty(ConstraintGroup group) const {
    return &penalties_[static_cast<int>(group)];
  }
  // Sets rho of every group; the boundary group gets rho * boundary_scale.
  void SetPenalty(double rho) {
    penalties_.fill(rho);
    penalties_[static_cast<int>(ConstraintGroup::kBoundary)] *= boundary_scale_;
  }
  // The boundary blocks are few while there is one dynamics block per
  // interval: with equal penalties the N - 1 dynamics blocks outvote them as N
  // grows, and the solver moves the initial state instead of the trajectory
  // (measured: the passive hopper at N = 601 stalled with the initial height
  // off by 0.88). The transcription sets this to the number of intervals, so
  // that the boundary weighs as much as the whole trajectory's dynamics.
  void set_boundary_scale(double scale) { boundary_scale_ = scale; }

  void Add(const Block& block) { blocks_.push_back(block); }
  // Wraps `constraint` (ownership passes to `problem`) as an
  // augmented-Lagrangian block of `group` read at this set's penalty, adds
  // it to `problem` under `loss` (nullptr: plain least squares; owned as the
  // problem's options say) and records it here.
  void AddConstraint(ceres::CostFunction* constraint,
                     ConstraintGroup group,
                     int knot,
                     std::vector<double*> parameters,
                     ceres::Problem* problem,
                     ConstraintKind kind = ConstraintKind::kEquality,
                     ceres::LossFunction* loss = nullptr);
  const std::vector<Block>& blocks() const { return blocks_; }

  // Worst violation per group at the current parameter values.
  std::array<GroupViolation, kNumConstraintGroups> Violations() const;
  // One first-order multiplier update on every block. False if a constraint
  // could not be evaluated.
  bool UpdateMultipliers();
  bool MultipliersFinite() const;
  // All multipliers, block after block (for snapshots).
  std::vector<double> Multipliers() const;
  void SetMultipliers(const std::vector<double>& values);

 private:
  std::vector<Block> blocks_;
  // 1 for every group until SetPenalty.
  std::array<double, kNumConstraintGroups> penalties_ = [] {
    std::array<double, kNumConstraintGroups> ones;
    ones.fill(1.0);
    return ones;
  }();
  double boundary_scale_ = 1.0;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_SOLVERS_CONSTRAINT_SET_H_
