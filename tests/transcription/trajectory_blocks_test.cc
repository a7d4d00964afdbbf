// AddTrajectoryBlocks with a ConstraintSet (TrajectoryBlocksOptions::
// constraints), the path the product's transcription takes: every block is
// recorded in the set with its group and knot, friction blocks are added for
// a model with friction, and the set measures the blocks it holds. Without a
// set, no block is recorded and a model gets no friction block unless a
// friction penalty is given.
#include "ceres_gait/transcription/trajectory_blocks.h"

#include <cmath>
#include <vector>

#include "ceres/problem.h"
#include "ceres_gait/models/hopper1d.h"
#include "ceres_gait/models/planar_biped.h"
#include "ceres_gait/solvers/constraint_set.h"
#include "ceres_gait/transcription/trajectory.h"
#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

constexpr int kKnots = 6;

// The model standing at its nominal configuration at every knot, no forces.
template <typename Model>
Trajectory StandingTrajectory(const Model& model) {
  Trajectory trajectory(kKnots,
                        Model::kNumCoordinates,
                        Model::kNumInputs,
                        Model::kNumContactForces);
  *trajectory.h() = 0.05;
  const auto q = model.NominalConfiguration();
  for (int k = 0; k < kKnots; ++k) {
    for (int i = 0; i < Model::kNumCoordinates; ++i) trajectory.q(k)[i] = q[i];
  }
  return trajectory;
}

int CountGroup(const ConstraintSet& set, ConstraintGroup group) {
  int count = 0;
  for (const ConstraintSet::Block& block : set.blocks()) {
    count += block.group == group ? 1 : 0;
  }
  return count;
}

TEST(TrajectoryBlocksTest, EveryBlockIsRecordedWithItsGroupAndKnot) {
  const PlanarBiped biped;
  Trajectory trajectory = StandingTrajectory(biped);
  double relaxation = 1e-3;
  ConstraintSet constraints;
  constraints.SetPenalty(10.0);
  ceres::Problem problem;
  TrajectoryBlocksOptions<PlanarBiped> options;
  options.scheme = Scheme::kBackwardEuler;
  options.relaxation = &relaxation;
  options.constraints = &constraints;
  TrajectoryBlocks blocks;
  AddTrajectoryBlocks(biped, options, &trajectory, &problem, &blocks);

  EXPECT_EQ(blocks.dynamics.size(), size_t{kKnots - 1});
  EXPECT_EQ(blocks.contact.size(), size_t{kKnots});
  EXPECT_FALSE(blocks.friction.empty());  // added with a set, no penalty
  const size_t num_blocks =
      blocks.dynamics.size() + blocks.contact.size() + blocks.friction.size();
  EXPECT_EQ(constraints.blocks().size(), num_blocks);
  EXPECT_EQ(problem.NumResidualBlocks(), static_cast<int>(num_blocks));
  EXPECT_EQ(CountGroup(constraints, ConstraintGroup::kDynamics), kKnots - 1);
  EXPECT_EQ(CountGroup(constraints, ConstraintGroup::kContact), kKnots);
  EXPECT_EQ(CountGroup(constraints, ConstraintGroup::kFriction),
            static_cast<int>(blocks.friction.size()));
  for (const ConstraintSet::Block& block : constraints.blocks()) {
    EXPECT_GE(block.knot, block.group == ConstraintGroup::kDynamics ? 1 : 0);
    EXPECT_LT(block.knot, kKnots);
  }
  // Standing still without ground forces violates the dynamics (gravity is
  // not carried): the set measures its own blocks.
  const auto violations = constraints.Violations();
  const GroupViolation& dynamics =
      violations[static_cast<int>(ConstraintGroup::kDynamics)];
  EXPECT_GT(dynamics.max_violation, 0.1);
  EXPECT_GE(dynamics.knot, 1);
  EXPECT_TRUE(constraints.UpdateMultipliers());
  EXPECT_TRUE(constraints.MultipliersFinite());
}

TEST(TrajectoryBlocksTest, WithoutASetNothingIsRecordedAndFrictionIsAskedFor) {
  const PlanarBiped biped;
  Trajectory trajectory = StandingTrajectory(biped);
  double relaxation = 1e-3;
  ceres::Problem problem;
  TrajectoryBlocksOptions<PlanarBiped> options;
  options.relaxation = &relaxation;
  TrajectoryBlocks blocks;
  AddTrajectoryBlocks(biped, options, &trajectory, &problem, &blocks);
  EXPECT_TRUE(blocks.friction.empty());
  EXPECT_EQ(problem.NumResidualBlocks(), 2 * kKnots - 1);

  const Hopper1D hopper;  // no friction: none even with a set
  Trajectory hop = StandingTrajectory(hopper);
  ConstraintSet constraints;
  ceres::Problem hop_problem;
  TrajectoryBlocksOptions<Hopper1D> hop_options;
  hop_options.relaxation = &relaxation;
  hop_options.constraints = &constraints;
  TrajectoryBlocks hop_blocks;
  AddTrajectoryBlocks(hopper, hop_options, &hop, &hop_problem, &hop_blocks);
  EXPECT_TRUE(hop_blocks.friction.empty());
  EXPECT_EQ(constraints.blocks().size(), size_t{2 * kKnots - 1});
}

}  // namespace
}  // namespace ceres_gait
