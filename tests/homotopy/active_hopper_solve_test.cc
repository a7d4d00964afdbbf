// End-to-end solves of the active hopper (paper section III-B, Fig. 4;
// docs/results.md, "Active hopper (Fig. 4)") through the built-in problem
// files, the transcription and the homotopy, for both schemes (backward Euler
// and partial trapezoidal) at the files' N = 40:
//   - hopper_stand (variation 2: only y(t0) = 1.3 and y'(t0) = 0 fixed,
//     periodic, minimal positive work W) must stand still: usable, W <= 1e-4,
//     the foot on the ground at every knot (gap <= 1e-6), l = 1.25 and
//     u_l = 0.25 + m_mb g / k_l (the spring carries the main body:
//     k_l (l0 + u_l - l) = m_mb g with l = y - r_foot) within 0.01;
//   - hopper_hop (variation 1: y(t0) = 1.3, y'(t0) = 0, l(t0) = 1,
//     l'(t0) = 0, periodic, free time step) must hop: usable, W > 0.01, a
//     flight phase (gap > 0.01) and a stance phase (lambda_y > 0.1), the
//     periodic boundary met to 1e-6 and the time step within [h_min, h_max].
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "ceres_gait/homotopy/homotopy_solver.h"
#include "ceres_gait/homotopy/multi_start.h"
#include "ceres_gait/models/hopper1d.h"
#include "ceres_gait/transcription/builtin_problems.h"
#include "ceres_gait/transcription/gait_problem.h"
#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

constexpr int kY = 0;
constexpr int kL = 1;
constexpr int kU = 2;

// Solved as the CLI solves: from the default start and, for the partial
// trapezoidal scheme, also from the backward-Euler solution
// (ceres_gait/homotopy/multi_start.h).
MultiStartResult Solve(const std::string& name, Scheme scheme) {
  ProblemSpec spec;
  std::string error;
  EXPECT_TRUE(LoadProblem(name, &spec, &error)) << error;
  spec.scheme = scheme;
  MultiStartResult solved;
  EXPECT_TRUE(SolveFromStarts(spec, nullptr, 0, &solved, &error)) << error;
  return solved;
}

std::string SchemeName(const ::testing::TestParamInfo<Scheme>& info) {
  return info.param == Scheme::kBackwardEuler ? "BackwardEuler"
                                              : "PartialTrapezoid";
}

class ActiveHopper : public ::testing::TestWithParam<Scheme> {};

TEST_P(ActiveHopper, StandStillsWithTheSpringCarryingTheBody) {
  MultiStartResult solved = Solve("hopper_stand", GetParam());
  ASSERT_NE(solved.problem, nullptr);
  EXPECT_TRUE(solved.summary.IsSolutionUsable()) << solved.summary.FullReport();
  const GaitProblem& problem = *solved.problem;
  const Trajectory& trajectory = problem.trajectory();
  ASSERT_EQ(trajectory.num_knots(), 40);

  // Standing still at y = 1.3 (the fixed initial height) with the foot on
  // the ground: l = y - r_foot, and the spring force balances the main body,
  // k_l (l0 + u_l - l) = m_mb g, so u_l = l - l0 + m_mb g / k_l.
  const Hopper1DParameters p;
  const double l_stand = 1.3 - p.r_foot;                         // 1.25
  const double u_stand = l_stand - p.l0 + p.m_mb * p.g / p.k_l;  // 0.345
  ASSERT_NEAR(l_stand, 1.25, 1e-12);
  ASSERT_NEAR(u_stand, 0.345, 1e-12);

  const double work = problem.Objective();
  EXPECT_LE(work, 1e-4) << solved.summary.FullReport();
  // Ranges over the knots (one failure per quantity, not per knot).
  double l_min = INFINITY, l_max = -INFINITY;
  double u_min = INFINITY, u_max = -INFINITY;
  double max_gap = -INFINITY;
  int max_gap_knot = -1;
  for (int k = 0; k < trajectory.num_knots(); ++k) {
    l_min = std::min(l_min, trajectory.q(k)[kL]);
    l_max = std::max(l_max, trajectory.q(k)[kL]);
    u_min = std::min(u_min, trajectory.q(k)[kU]);
    u_max = std::max(u_max, trajectory.q(k)[kU]);
    const double gap = problem.ContactGaps(k)[0];
    if (gap > max_gap) {
      max_gap = gap;
      max_gap_knot = k;
    }
  }
  EXPECT_NEAR(l_min, l_stand, 0.01);
  EXPECT_NEAR(l_max, l_stand, 0.01);
  EXPECT_NEAR(u_min, u_stand, 0.01);
  EXPECT_NEAR(u_max, u_stand, 0.01);
  EXPECT_LE(max_gap, 1e-6) << "flight at knot " << max_gap_knot;
  std::printf(
      "[ stand %s ] W %.3e  l [%.6f, %.6f]  u_l [%.6f, %.6f]  "
      "max gap %.2e  h %.4f  %s\n",
      ToString(GetParam()),
      work,
      l_min,
      l_max,
      u_min,
      u_max,
      max_gap,
      trajectory.h_value(),
      solved.summary.BriefReport().c_str());
}

TEST_P(ActiveHopper, HopHasFlightAndStanceAndIsPeriodic) {
  MultiStartResult solved = Solve("hopper_hop", GetParam());
  ASSERT_NE(solved.problem, nullptr);
  EXPECT_TRUE(solved.summary.IsSolutionUsable()) << solved.summary.FullReport();
  const GaitProblem& problem = *solved.problem;
  const ProblemSpec& spec = problem.spec();
  const Trajectory& trajectory = problem.trajectory();
  ASSERT_EQ(trajectory.num_knots(), 40);
  ASSERT_TRUE(spec.free_time_step);

  const double work = problem.Objective();
  EXPECT_GT(work, 0.01) << solved.summary.FullReport();

  int flight_knots = 0, stance_knots = 0;
  for (int k = 0; k < trajectory.num_knots(); ++k) {
    if (problem.ContactGaps(k)[0] > 0.01) ++flight_knots;
    if (trajectory.lambda(k)[problem.normal_force_index(0)] > 0.1) {
      ++stance_knots;
    }
  }
  EXPECT_GT(flight_knots, 0);
  EXPECT_GT(stance_knots, 0);

  // Periodic: q of the last knot equals q of the first (and q').
  const int last = trajectory.num_knots() - 1;
  double periodic_error = 0.0;
  for (int i = 0; i < trajectory.num_coordinates(); ++i) {
    periodic_error = std::max(
        periodic_error, std::abs(trajectory.q(last)[i] - trajectory.q(0)[i]));
    EXPECT_NEAR(trajectory.q(last)[i], trajectory.q(0)[i], 1e-6) << i;
    EXPECT_NEAR(trajectory.qd(last)[i], trajectory.qd(0)[i], 1e-6) << i;
  }
  // The fixed apex state of variation 1.
  EXPECT_NEAR(trajectory.q(0)[kY], 1.3, 1e-6);
  EXPECT_NEAR(trajectory.q(0)[kL], 1.0, 1e-6);

  // The time step within its bounds (the usable test allows 1e-6 in the
  // bounds' normalised units, (h - h_max) / h_scale with h_scale = spec.h).
  const double h = trajectory.h_value();
  EXPECT_GE(h, spec.h_min - 1e-6 * spec.h);
  EXPECT_LE(h, spec.h_max + 1e-6 * spec.h);
  std::printf(
      "[ hop %s ] W %.4f  h %.5f  flight knots %d  stance knots %d  "
      "periodic error %.1e  %s\n",
      ToString(GetParam()),
      work,
      h,
      flight_knots,
      stance_knots,
      periodic_error,
      solved.summary.BriefReport().c_str());
}

INSTANTIATE_TEST_SUITE_P(BothSchemes,
                         ActiveHopper,
                         ::testing::Values(Scheme::kBackwardEuler,
                                           Scheme::kPartialTrapezoid),
                         SchemeName);

}  // namespace
}  // namespace ceres_gait
