// Gait transitions along a speed sweep (ceres_gait/analysis/gait_transitions.h)
// on hand-made sequences whose transitions are known.
#include "ceres_gait/analysis/gait_transitions.h"

#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

GaitAtSpeed At(double speed,
               const char* label,
               double flight = 0.0,
               bool usable = true) {
  return {speed, usable, label, flight};
}

TEST(GaitTransitions, FindsWalkElasticRunInOrderFromUnsortedInput) {
  const std::vector<GaitTransition> transitions =
      FindGaitTransitions({At(0.9, "running", 0.4),
                           At(0.3, "walking"),
                           At(0.5, "walking"),
                           At(0.6, "elastic_walking"),
                           At(0.7, "elastic_walking"),
                           At(0.8, "running", 0.35)});
  ASSERT_EQ(transitions.size(), 2u);
  EXPECT_EQ(transitions[0].from, "walking");
  EXPECT_EQ(transitions[0].to, "elastic_walking");
  EXPECT_DOUBLE_EQ(transitions[0].speed_below, 0.5);
  EXPECT_DOUBLE_EQ(transitions[0].speed_above, 0.6);
  EXPECT_DOUBLE_EQ(transitions[0].speed, 0.55);
  EXPECT_FALSE(transitions[0].abrupt_flight);
  EXPECT_EQ(transitions[1].from, "elastic_walking");
  EXPECT_EQ(transitions[1].to, "running");
  EXPECT_DOUBLE_EQ(transitions[1].speed, 0.75);
  // 0.35 of the largest running flight 0.4: more than half, abrupt.
  EXPECT_TRUE(transitions[1].abrupt_flight);
}

TEST(GaitTransitions, FlightGrowingFromZeroIsNotAbrupt) {
  const std::vector<GaitTransition> transitions =
      FindGaitTransitions({At(0.6, "walking"),
                           At(0.7, "running", 0.05),
                           At(0.8, "running", 0.2),
                           At(0.9, "running", 0.4)});
  ASSERT_EQ(transitions.size(), 1u);
  EXPECT_DOUBLE_EQ(transitions[0].flight_fraction_above, 0.05);
  EXPECT_FALSE(transitions[0].abrupt_flight);
}

TEST(GaitTransitions, SkipsPointsThatAreNotUsable) {
  // The unusable "other" at 0.6 does not split the walk into two
  // transitions: the change is bracketed by 0.5 and 0.7.
  const std::vector<GaitTransition> transitions =
      FindGaitTransitions({At(0.5, "walking"),
                           At(0.6, "other", 0.0, /*usable=*/false),
                           At(0.7, "running", 0.3)});
  ASSERT_EQ(transitions.size(), 1u);
  EXPECT_DOUBLE_EQ(transitions[0].speed_below, 0.5);
  EXPECT_DOUBLE_EQ(transitions[0].speed_above, 0.7);
}

TEST(GaitTransitions, NoneForOneGaitOrNoPoints) {
  EXPECT_TRUE(FindGaitTransitions({}).empty());
  EXPECT_TRUE(
      FindGaitTransitions({At(0.2, "walking"), At(0.4, "walking")}).empty());
}

TEST(GaitTransitions, ReportsEveryChangeIncludingReturns) {
  const std::vector<GaitTransition> transitions = FindGaitTransitions(
      {At(0.5, "walking"), At(0.6, "running", 0.3), At(0.7, "walking")});
  ASSERT_EQ(transitions.size(), 2u);
  EXPECT_EQ(transitions[1].from, "running");
  EXPECT_EQ(transitions[1].to, "walking");
  EXPECT_FALSE(transitions[1].abrupt_flight);
}

}  // namespace
}  // namespace ceres_gait
