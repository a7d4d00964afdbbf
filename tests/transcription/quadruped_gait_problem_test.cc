// The quadruped's gait problems (built-in "quadruped", a full stride, and
// "quadruped_symmetric", the mirrored half stride): the half stride's
// boundary block and contact mirror, the generic guesses of every swing
// pairing against that boundary, the generic starts that cycle through the
// pairings, and the gait analysis of a half stride completed by the mirror.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "ceres_gait/analysis/gait_analysis.h"
#include "ceres_gait/homotopy/multi_start.h"
#include "ceres_gait/models/planar_quadruped.h"
#include "ceres_gait/transcription/builtin_problems.h"
#include "ceres_gait/transcription/gait_problem.h"
#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

using Q = PlanarQuadruped;

ProblemSpec Load(const std::string& name) {
  ProblemSpec spec;
  std::string error;
  EXPECT_TRUE(LoadProblem(name, &spec, &error)) << error;
  return spec;
}

std::unique_ptr<GaitProblem> Build(const ProblemSpec& spec) {
  std::unique_ptr<GaitProblem> problem;
  std::string error;
  EXPECT_TRUE(BuildGaitProblem(spec, nullptr, &problem, &error)) << error;
  return problem;
}

double BoundaryViolation(const GaitProblem& problem) {
  return problem.constraints()
      .Violations()[static_cast<int>(ConstraintGroup::kBoundary)]
      .max_violation;
}

// The half stride mirrors HL <-> HR and FL <-> FR; the full stride and the
// biped's half stride keep their own.
TEST(QuadrupedGaitProblem, HalfStrideMirrorsTheLeftAndRightFeet) {
  const ProblemSpec symmetric = Load("quadruped_symmetric");
  ASSERT_TRUE(symmetric.half_stride);
  EXPECT_EQ(symmetric.knots, 30);
  const std::unique_ptr<GaitProblem> half = Build(symmetric);
  ASSERT_NE(half, nullptr);
  EXPECT_EQ(half->MirroredContacts(), (std::vector<int>{1, 0, 3, 2}));
  // Knot 0 is the mirror of the last knot: no tau_0, no lambda_0.
  EXPECT_FALSE(half->mutable_problem()->HasParameterBlock(
      half->mutable_trajectory()->lambda(0)));
  const ProblemSpec full = Load("quadruped");
  ASSERT_TRUE(full.full_stride);
  EXPECT_TRUE(Build(full)->MirroredContacts().empty());
  EXPECT_EQ(Build(Load("biped"))->MirroredContacts(), (std::vector<int>{1, 0}));
}

// The lateral and diagonal legs-crossing guesses meet the whole half-stride
// boundary (mirror, speed, equal hind hip angles) exactly. fore_aft swings
// each left/right pair together, so its end velocities are not the mirror
// of its start: alpha' = -/+ A pi / T at t = 0 and T misses by 2 A pi / T.
// Mid-stride the legs swinging as left (HL and its pair) are behind, the
// others in front.
TEST(QuadrupedGaitProblem, SwingPairingsAgainstTheHalfStrideBoundary) {
  const std::vector<std::pair<std::string, std::vector<int>>> pairings = {
      {"lateral", {0, 2}}, {"diagonal", {0, 3}}, {"fore_aft", {0, 1}}};
  for (const auto& [pairing, left] : pairings) {
    SCOPED_TRACE(pairing);
    ProblemSpec spec = Load("quadruped_symmetric");
    spec.initial_guess = "legs_crossing";
    spec.swing_pairing = pairing;
    const std::unique_ptr<GaitProblem> problem = Build(spec);
    const double duration = spec.h * (spec.knots - 1);
    const double expected = pairing == "fore_aft"
                                ? 2.0 * spec.swing_amplitude * M_PI / duration
                                : 0.0;
    EXPECT_NEAR(BoundaryViolation(*problem), expected, 1e-12);
    const double* middle = problem->trajectory().q(15);
    for (int leg = 0; leg < Q::kNumLegs; ++leg) {
      const bool as_left = leg == left[0] || leg == left[1];
      const double alpha = middle[Q::AlphaIndex(leg)];
      if (as_left) {
        EXPECT_LT(alpha, -0.25) << leg;
      } else {
        EXPECT_GT(alpha, 0.25) << leg;
      }
    }
  }
}

// Generic starts on four legs: each swinging kind with the three pairings,
// then standing, then the stride times; the biped's starts are unchanged.
TEST(QuadrupedGaitProblem, GenericStartsCycleThroughThePairings) {
  const ProblemSpec spec = Load("quadruped_symmetric");
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"legs_crossing", "lateral"},
      {"legs_crossing", "diagonal"},
      {"legs_crossing", "fore_aft"},
      {"linear_swing", "lateral"},
      {"linear_swing", "diagonal"},
      {"linear_swing", "fore_aft"},
      {"standing", "lateral"}};
  for (int i = 0; i < 7; ++i) {
    const ProblemSpec start = GenericStartSpec(spec, i);
    EXPECT_EQ(start.initial_guess, expected[i].first) << i;
    EXPECT_EQ(start.swing_pairing, expected[i].second) << i;
    EXPECT_EQ(start.h, spec.h) << i;
  }
  EXPECT_EQ(DescribeStart(GenericStartSpec(spec, 1))
                .rfind("legs_crossing diagonal, h ", 0),
            0u);
  EXPECT_EQ(GenericStartSpec(spec, 7).initial_guess, "legs_crossing");
  EXPECT_GT(GenericStartSpec(spec, 7).h, spec.h);  // the next stride time
  const ProblemSpec biped = Load("biped");
  EXPECT_EQ(GenericStartSpec(biped, 1).initial_guess, "linear_swing");
  EXPECT_EQ(GenericStartSpec(biped, 2).initial_guess, "standing");
  EXPECT_GT(GenericStartSpec(biped, 3).h, biped.h);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(GenericStartSpec(biped, i).swing_pairing, "lateral");
  }
}

// Normal forces of a trot's half stride written into the problem (HL and FR
// in stance, HR and FL in the air) are a trot once the analysis mirrors
// them into the second half; a pace's half stride (HL and FL) a pace.
TEST(QuadrupedGaitProblem, AnalysisMirrorsTheHalfStride) {
  const std::unique_ptr<GaitProblem> problem =
      Build(Load("quadruped_symmetric"));
  Trajectory* trajectory = problem->mutable_trajectory();
  const auto load = [&](int first, int second) {
    for (int k = 1; k < trajectory->num_knots(); ++k) {
      for (int leg = 0; leg < Q::kNumLegs; ++leg) {
        const bool stance = (leg == first || leg == second) && k > 2 && k < 28;
        trajectory->lambda(k)[Q::NormalForceIndex(leg)] = stance ? 1.0 : 0.0;
      }
    }
  };
  load(0, 3);
  GaitAnalysis gait = AnalyseGait(*problem);
  EXPECT_EQ(gait.label, "trot");
  EXPECT_NEAR(gait.stride_time, 2 * 29 * trajectory->h_value(), 1e-12);
  load(0, 2);
  gait = AnalyseGait(*problem);
  EXPECT_EQ(gait.label, "pace");
  for (int leg = 0; leg < Q::kNumLegs; ++leg) {
    EXPECT_NEAR(gait.duty_factors[leg], 25.0 / 58.0, 1e-12) << leg;
  }
}

}  // namespace
}  // namespace ceres_gait
