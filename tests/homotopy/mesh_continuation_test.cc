// Mesh continuation (HomotopyOptions::mesh_continuation_knots) and the
// resampling it rests on (Trajectory::Resampled).
//
// Oracles: a trajectory linear in time is resampled exactly; the passive
// hopper is a forward simulation, so its solution is unique and the solve
// through a coarse grid must reach the same trajectory as the direct solve.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "ceres_gait/homotopy/homotopy_solver.h"
#include "ceres_gait/transcription/builtin_problems.h"
#include "ceres_gait/transcription/gait_problem.h"
#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

TEST(TrajectoryResampled, LinearInTimeIsExactAndTheDurationIsKept) {
  const int knots = 11;
  Trajectory trajectory(knots, 2, 1, 2);
  *trajectory.h() = 0.1;  // duration 1
  const auto value = [](double t, double slope) { return 1.0 + slope * t; };
  for (int k = 0; k < knots; ++k) {
    const double t = k * 0.1;
    trajectory.q(k)[0] = value(t, 2.0);
    trajectory.q(k)[1] = value(t, -1.0);
    trajectory.qd(k)[0] = value(t, 3.0);
    trajectory.qd(k)[1] = value(t, 0.5);
    trajectory.tau(k)[0] = value(t, -4.0);
    trajectory.lambda(k)[0] = value(t, 7.0);
    trajectory.lambda(k)[1] = value(t, 0.0);
  }
  for (int target : {2, 4, 11, 37}) {
    const Trajectory resampled = trajectory.Resampled(target);
    ASSERT_EQ(resampled.num_knots(), target);
    const double h = 1.0 / (target - 1);
    EXPECT_NEAR(resampled.h_value(), h, 1e-15);
    for (int k = 0; k < target; ++k) {
      const double t = k * h;
      EXPECT_NEAR(resampled.q(k)[0], value(t, 2.0), 1e-12);
      EXPECT_NEAR(resampled.q(k)[1], value(t, -1.0), 1e-12);
      EXPECT_NEAR(resampled.qd(k)[0], value(t, 3.0), 1e-12);
      EXPECT_NEAR(resampled.qd(k)[1], value(t, 0.5), 1e-12);
      EXPECT_NEAR(resampled.tau(k)[0], value(t, -4.0), 1e-12);
      EXPECT_NEAR(resampled.lambda(k)[0], value(t, 7.0), 1e-12);
      EXPECT_NEAR(resampled.lambda(k)[1], 1.0, 1e-12);
    }
  }
}

std::unique_ptr<GaitProblem> PassiveHopper(int knots) {
  ProblemSpec spec;
  std::string error;
  EXPECT_TRUE(LoadProblem("hopper_passive", &spec, &error)) << error;
  EXPECT_TRUE(SetTimeStep(spec.duration / (knots - 1), &spec, &error)) << error;
  std::unique_ptr<GaitProblem> problem;
  EXPECT_TRUE(BuildGaitProblem(spec, nullptr, &problem, &error)) << error;
  return problem;
}

TEST(MeshContinuation, PassiveHopperReachesTheDirectSolution) {
  const int knots = 301;  // h = 0.02 over T = 6
  std::unique_ptr<GaitProblem> direct = PassiveHopper(knots);
  HomotopySummary direct_summary;
  SolveHomotopy(direct->spec().homotopy, direct.get(), &direct_summary);
  ASSERT_TRUE(direct_summary.IsSolutionUsable()) << direct_summary.message;
  EXPECT_TRUE(direct_summary.coarse_knots.empty());

  std::unique_ptr<GaitProblem> continued = PassiveHopper(knots);
  HomotopyOptions options = continued->spec().homotopy;
  options.mesh_continuation_knots = 61;
  HomotopySummary summary;
  SolveHomotopy(options, continued.get(), &summary);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.FullReport();
  // 301 -> 76 would be less than twice 61: straight to the coarsest grid.
  ASSERT_EQ(summary.coarse_knots.size(), 1u);
  EXPECT_EQ(summary.coarse_knots[0], 61);
  EXPECT_GT(summary.num_coarse_stages, 0);
  EXPECT_NE(summary.BriefReport().find("mesh continuation on 61 knots"),
            std::string::npos);
  // The fine grid's schedule began at mesh_initial_relaxation (1e-9; the
  // passive hopper's final relaxation is lower, 1e-11).
  ASSERT_FALSE(summary.stages.empty());
  EXPECT_EQ(
      summary.stages.front().relaxation,
      std::max(options.mesh_initial_relaxation, options.final_relaxation));

  double worst = 0.0;
  for (int k = 0; k < knots; ++k) {
    for (int i = 0; i < continued->trajectory().num_coordinates(); ++i) {
      worst = std::max(worst,
                       std::abs(continued->trajectory().q(k)[i] -
                                direct->trajectory().q(k)[i]));
    }
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(MeshContinuation, BadOptionsNameTheField) {
  HomotopyOptions options;
  std::string error;
  options.mesh_continuation_knots = -1;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("mesh_continuation_knots"), std::string::npos);
  options = HomotopyOptions();
  options.mesh_coarsening = 1.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("mesh_coarsening"), std::string::npos);
  options = HomotopyOptions();
  options.linear_solver = "dense_qr";
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("linear_solver"), std::string::npos);
  options = HomotopyOptions();
  options.stage_function_tolerance = 0.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("stage_function_tolerance"), std::string::npos);
}

}  // namespace
}  // namespace ceres_gait
