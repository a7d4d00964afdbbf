// Gait analysis on synthetic force profiles whose gait is known by
// construction: hump counting, contact fractions of a mirrored half stride,
// and the label rules of ceres_gait/analysis/gait_analysis.h.
#include "ceres_gait/analysis/gait_analysis.h"

#include <cmath>
#include <vector>

#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

const double kPi = std::acos(-1.0);

// A stance force on `count` samples: one sine hump, or two humps with a
// valley between them.
std::vector<double> StanceForce(int count, int humps, double dip = 0.4) {
  std::vector<double> force(count);
  for (int i = 0; i < count; ++i) {
    const double s = (i + 0.5) / count;
    const double hump = std::sin(kPi * s);
    // Two humps: x (1 - dip x^2), x = sin(pi s), peaks at x^2 = 1 / (3 dip)
    // when dip > 1/3, with a valley at mid-stance.
    force[i] = humps == 1 ? hump : hump * (1.0 - dip * hump * hump);
  }
  return force;
}

TEST(CountHumps, OneTwoAndNoise) {
  EXPECT_EQ(CountHumps(StanceForce(30, 1), 0.1), 1);
  EXPECT_EQ(CountHumps(StanceForce(30, 2, 0.6), 0.1), 2);
  // A dip of less than the prominence threshold is one hump.
  EXPECT_EQ(CountHumps(StanceForce(30, 2, 0.6), 0.9), 1);
  // Round-off wiggles on a single hump do not count.
  std::vector<double> noisy = StanceForce(30, 1);
  for (size_t i = 0; i < noisy.size(); ++i) noisy[i] += 1e-6 * (i % 2);
  EXPECT_EQ(CountHumps(noisy, 0.1), 1);
  EXPECT_EQ(CountHumps({0.0, 0.0}, 0.1), 0);
  // A plateau is one hump.
  EXPECT_EQ(CountHumps({0.5, 1.0, 1.0, 1.0, 0.5}, 0.1), 1);
}

// Half stride of 20 intervals: the left foot carries `left`, the right foot
// `right` (zero where not given).
std::vector<std::vector<double>> HalfStride(const std::vector<double>& left,
                                            int left_start,
                                            const std::vector<double>& right,
                                            int right_start) {
  std::vector<std::vector<double>> forces(2, std::vector<double>(20, 0.0));
  for (size_t i = 0; i < left.size(); ++i) {
    forces[0][(left_start + i) % 20] = left[i];
  }
  for (size_t i = 0; i < right.size(); ++i) {
    forces[1][(right_start + i) % 20] = right[i];
  }
  return forces;
}

TEST(AnalyseGait, WalkingWithDoubleSupportAndTwoHumps) {
  // A half stride holds one step: the left foot ends its stance (the second
  // half of it, intervals 0..11) while the right foot starts its own (the
  // first 12 samples, intervals 8..19). With the mirror, each foot has one
  // 24-interval stance in the 40-interval stride, overlapping the other's by
  // 4 intervals at each end.
  const std::vector<double> stance = StanceForce(24, 2, 0.6);
  const std::vector<double> left_end(stance.begin() + 12, stance.end());
  const std::vector<double> right_start(stance.begin(), stance.begin() + 12);
  const auto forces = HalfStride(left_end, 0, right_start, 8);
  const GaitAnalysis gait = AnalyseGait(forces, 0.05, {1, 0}, true);
  EXPECT_NEAR(gait.stride_time, 2.0, 1e-12);
  EXPECT_EQ(gait.in_contact.size(), 2u);
  EXPECT_NEAR(gait.flight_fraction, 0.0, 1e-12);
  // Both feet loaded on intervals 8..11 of each half: 8 of 40.
  EXPECT_NEAR(gait.double_support_fraction, 8.0 / 40.0, 1e-12);
  ASSERT_EQ(gait.stances.size(), 2u);
  for (const Stance& s : gait.stances) {
    EXPECT_NEAR(s.duration, 24 * 0.05, 1e-12);
    EXPECT_EQ(s.humps, 2);
  }
  EXPECT_EQ(gait.label, "walking");
}

TEST(AnalyseGait, ElasticWalkingIsSingleHumpWithShortDoubleSupport) {
  std::vector<double> stance = StanceForce(21, 1);
  std::vector<double> left_end(stance.begin() + 10, stance.end());  // 11
  std::vector<double> right_start(stance.begin(), stance.begin() + 10);
  // Left loaded 0..10, right 10..19: one interval of double support per half.
  const GaitAnalysis gait =
      AnalyseGait(HalfStride(left_end, 0, right_start, 10), 0.05, {1, 0}, true);
  EXPECT_NEAR(gait.double_support_fraction, 2.0 / 40.0, 1e-12);
  EXPECT_EQ(gait.max_humps, 1);
  EXPECT_EQ(gait.label, "elastic_walking");
}

TEST(AnalyseGait, RunningHasFlightAndAlternatingFeet) {
  // One step per half stride: the left foot loaded on 0..5, then flight;
  // the mirror loads the right foot on 20..25.
  const GaitAnalysis gait =
      AnalyseGait(HalfStride(StanceForce(6, 1), 0, {}, 0), 0.05, {1, 0}, true);
  EXPECT_NEAR(gait.flight_fraction, 28.0 / 40.0, 1e-12);
  EXPECT_NEAR(gait.double_support_fraction, 0.0, 1e-12);
  EXPECT_EQ(gait.label, "running");
  EXPECT_EQ(gait.footfall_order, (std::vector<int>{0, 1}));
  EXPECT_TRUE(gait.alternating);
  for (double duty : gait.duty_factors) EXPECT_NEAR(duty, 6.0 / 40.0, 1e-12);
  ASSERT_EQ(gait.stances.size(), 2u);
  EXPECT_NEAR(gait.stances[1].start_time, 1.0, 1e-12);
}

TEST(AnalyseGait, HoppingStandingAndNothing) {
  // Both feet together with a flight phase: hopping.
  EXPECT_EQ(AnalyseGait(HalfStride(StanceForce(8, 1), 2, StanceForce(8, 1), 2),
                        0.05,
                        {1, 0},
                        true)
                .label,
            "hopping");
  // One contact (the hopper) with flight: hopping.
  std::vector<std::vector<double>> hop(1, std::vector<double>(20, 0.0));
  for (int i = 0; i < 8; ++i) hop[0][i] = StanceForce(8, 1)[i];
  EXPECT_EQ(AnalyseGait(hop, 0.1, {}, true).label, "hopping");
  // Always loaded: standing.
  std::vector<std::vector<double>> stand(1, std::vector<double>(20, 1.0));
  EXPECT_EQ(AnalyseGait(stand, 0.1, {}, true).label, "standing");
  // Flight, and the feet landing apart with overlapping stances, one step
  // and the mirrored one per stride (L 0..7, R 5..12, R 20..27, L 25..32):
  // the right foot lands twice in a row, a skip.
  const GaitAnalysis skip =
      AnalyseGait(HalfStride(StanceForce(8, 1), 0, StanceForce(8, 1), 5),
                  0.05,
                  {1, 0},
                  true);
  EXPECT_EQ(skip.footfall_order, (std::vector<int>{0, 1, 1, 0}));
  EXPECT_FALSE(skip.alternating);
  EXPECT_EQ(skip.label, "skipping");
  // Alternating feet with both double support and flight (L 0..11, R
  // 10..21, flight 22..39 of a full, not mirrored, stride): other.
  std::vector<std::vector<double>> overlap(2, std::vector<double>(40, 0.0));
  for (int i = 0; i < 12; ++i) {
    overlap[0][i] = StanceForce(12, 1)[i];
    overlap[1][10 + i] = StanceForce(12, 1)[i];
  }
  const GaitAnalysis mixed = AnalyseGait(overlap, 0.05, {}, true);
  EXPECT_TRUE(mixed.alternating);
  EXPECT_EQ(mixed.label, "other");
  // Never loaded (forces of a relaxed swing, below the threshold): other.
  std::vector<std::vector<double>> air(2, std::vector<double>(20, 1e-9));
  EXPECT_EQ(AnalyseGait(air, 0.1, {1, 0}, true).label, "other");
}

TEST(AnalyseGait, StanceWrapsAroundACyclicGrid) {
  // One contact loaded on 15..19 and 0..4 of a cyclic grid: one stance.
  std::vector<std::vector<double>> forces(1, std::vector<double>(20, 0.0));
  const std::vector<double> stance = StanceForce(10, 1);
  for (int i = 0; i < 10; ++i) forces[0][(15 + i) % 20] = stance[i];
  const GaitAnalysis gait = AnalyseGait(forces, 0.1, {}, true);
  ASSERT_EQ(gait.stances.size(), 1u);
  EXPECT_NEAR(gait.stances[0].start_time, 1.5, 1e-12);
  EXPECT_NEAR(gait.stances[0].duration, 1.0, 1e-12);
  EXPECT_EQ(gait.stances[0].humps, 1);
  // Not cyclic: two stances.
  EXPECT_EQ(AnalyseGait(forces, 0.1, {}, false).stances.size(), 2u);
}

}  // namespace
}  // namespace ceres_gait
