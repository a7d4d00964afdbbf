// QuadrupedGaitLabel (ceres_gait/analysis/quadruped_gait_label.h) on
// synthetic contact schedules: four legs (HL, HR, FL, FR), each loaded by a
// half-sine normal force from its touchdown phase for its duty factor of a
// cyclic stride, through AnalyseGait; the label must be the textbook gait of
// the phases (Hildebrand's footfall diagrams), and the recovered touchdown
// phases and duty factors those of the schedule.
#include "ceres_gait/analysis/quadruped_gait_label.h"

#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "ceres_gait/analysis/gait_analysis.h"
#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

constexpr int kIntervals = 200;
constexpr double kTimeStep = 0.01;

// Normal forces of a cyclic stride: leg c in stance from phase touchdown[c]
// for duty[c] of the stride, a half sine of peak 1.
std::vector<std::vector<double>> Schedule(
    const std::array<double, 4>& touchdown, const std::array<double, 4>& duty) {
  std::vector<std::vector<double>> forces(4,
                                          std::vector<double>(kIntervals, 0.0));
  for (int c = 0; c < 4; ++c) {
    for (int j = 0; j < kIntervals; ++j) {
      const double phase = (j + 0.5) / kIntervals;
      double since = phase - touchdown[c];
      since -= std::floor(since);
      if (since < duty[c]) forces[c][j] = std::sin(M_PI * since / duty[c]);
    }
  }
  return forces;
}

std::string Label(const std::array<double, 4>& touchdown, double duty_factor) {
  const std::array<double, 4> duty = {
      duty_factor, duty_factor, duty_factor, duty_factor};
  const GaitAnalysis analysis = AnalyseGait(Schedule(touchdown, duty),
                                            kTimeStep,
                                            /*mirror=*/{},
                                            /*cyclic=*/true);
  return analysis.label;
}

TEST(QuadrupedGaitLabel, NamesTheTextbookGaits) {
  // touchdown phases of (HL, HR, FL, FR)
  EXPECT_EQ(Label({0.0, 0.5, 0.25, 0.75}, 0.75), "walk");  // lateral sequence
  EXPECT_EQ(Label({0.0, 0.5, 0.75, 0.25}, 0.65), "walk");  // diagonal sequence
  EXPECT_EQ(Label({0.0, 0.5, 0.5, 0.0}, 0.4), "trot");
  EXPECT_EQ(Label({0.0, 0.5, 0.0, 0.5}, 0.4), "pace");
  EXPECT_EQ(Label({0.0, 0.0, 0.5, 0.5}, 0.3), "bound");
  EXPECT_EQ(Label({0.0, 0.0, 0.4, 0.6}, 0.3), "half_bound");
  EXPECT_EQ(Label({0.0, 0.15, 0.5, 0.65}, 0.3), "transverse_gallop");
  EXPECT_EQ(Label({0.0, 0.15, 0.65, 0.5}, 0.3), "rotary_gallop");
  EXPECT_EQ(Label({0.0, 0.0, 0.0, 0.0}, 0.3), "pronk");
  // A symmetric four-beat gait with a short stance: no textbook name.
  EXPECT_EQ(Label({0.0, 0.5, 0.25, 0.75}, 0.3), "other");
}

TEST(QuadrupedGaitLabel, RecoversThePhasesAndDutyFactors) {
  const std::array<double, 4> touchdown = {0.1, 0.6, 0.35, 0.85};
  const std::array<double, 4> duty = {0.7, 0.72, 0.68, 0.7};
  const GaitAnalysis analysis =
      AnalyseGait(Schedule(touchdown, duty), kTimeStep, {}, true);
  const std::array<double, 4> phases = TouchdownPhases(analysis);
  for (int c = 0; c < 4; ++c) {
    SCOPED_TRACE(c);
    EXPECT_NEAR(phases[c], touchdown[c], 1.0 / kIntervals);
    EXPECT_NEAR(analysis.duty_factors[c], duty[c], 1.0 / kIntervals);
  }
  EXPECT_EQ(analysis.label, "walk");
}

// A half stride of a symmetric gait, completed by the left/right mirror
// {1, 0, 3, 2}, is the whole stride: the first half of each textbook
// schedule gives the same label, phases and duty factors as the whole.
TEST(QuadrupedGaitLabel, HalfStrideMirroredIsTheWholeStride) {
  const std::vector<int> mirror = {1, 0, 3, 2};
  for (const auto& [touchdown, duty] :
       std::vector<std::pair<std::array<double, 4>, double>>{
           {{0.0, 0.5, 0.25, 0.75}, 0.75},  // walk
           {{0.1, 0.6, 0.6, 0.1}, 0.4},     // trot
           {{0.2, 0.7, 0.2, 0.7}, 0.4}}) {  // pace
    const std::vector<std::vector<double>> whole =
        Schedule(touchdown, {duty, duty, duty, duty});
    std::vector<std::vector<double>> half;
    for (const std::vector<double>& leg : whole) {
      half.emplace_back(leg.begin(), leg.begin() + kIntervals / 2);
    }
    const GaitAnalysis expected = AnalyseGait(whole, kTimeStep, {}, true);
    const GaitAnalysis mirrored = AnalyseGait(half, kTimeStep, mirror, true);
    SCOPED_TRACE(expected.label);
    EXPECT_EQ(mirrored.label, expected.label);
    EXPECT_NE(mirrored.label, "other");
    EXPECT_DOUBLE_EQ(mirrored.stride_time, expected.stride_time);
    for (int c = 0; c < 4; ++c) {
      EXPECT_DOUBLE_EQ(mirrored.duty_factors[c], expected.duty_factors[c]);
      EXPECT_DOUBLE_EQ(TouchdownPhases(mirrored)[c],
                       TouchdownPhases(expected)[c]);
    }
  }
}

// A leg that lands twice in a stride, or never, has no single touchdown
// phase: "other".
TEST(QuadrupedGaitLabel, ALegWithoutExactlyOneStanceIsOther) {
  std::vector<std::vector<double>> forces =
      Schedule({0.0, 0.5, 0.5, 0.0}, {0.3, 0.3, 0.3, 0.3});
  for (int j = 0; j < kIntervals; ++j) {
    const double phase = (j + 0.5) / kIntervals;
    if (phase > 0.6 && phase < 0.7) forces[0][j] = 0.5;  // a second stance
  }
  GaitAnalysis analysis = AnalyseGait(forces, kTimeStep, {}, true);
  EXPECT_EQ(TouchdownPhases(analysis)[kHindLeft], -1.0);
  EXPECT_EQ(analysis.label, "other");
  forces = Schedule({0.0, 0.5, 0.5, 0.0}, {0.3, 0.3, 0.3, 0.3});
  forces[kFrontRight].assign(kIntervals, 0.0);  // never lands
  analysis = AnalyseGait(forces, kTimeStep, {}, true);
  EXPECT_EQ(analysis.label, "other");
}

// The tolerance decides "in phase": a trot whose diagonal legs land 0.08
// apart is a trot at the default 0.1 and a gallop at 0.05.
TEST(QuadrupedGaitLabel, PhaseToleranceDecidesInPhase) {
  const GaitAnalysis analysis =
      AnalyseGait(Schedule({0.0, 0.5, 0.58, 0.08}, {0.4, 0.4, 0.4, 0.4}),
                  kTimeStep,
                  {},
                  true);
  EXPECT_EQ(QuadrupedGaitLabel(analysis), "trot");
  QuadrupedGaitOptions strict;
  strict.phase_tolerance = 0.05;
  EXPECT_NE(QuadrupedGaitLabel(analysis, strict), "trot");
}

}  // namespace
}  // namespace ceres_gait
