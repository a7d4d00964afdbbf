// Loss functions by name: parsing GROUP:NAME:SCALE, validation, and that
// each name creates the Ceres loss of that formula (checked against the
// formulas written out here, at residual sizes below and beyond the scale).
#include "ceres_gait/transcription/loss_functions.h"

#include <cmath>
#include <memory>
#include <string>

#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

double Rho(const LossSpec& spec, double u) {
  std::unique_ptr<ceres::LossFunction> loss(CreateLossFunction(spec));
  if (loss == nullptr) return u;
  double rho[3];
  loss->Evaluate(u, rho);
  return rho[0];
}

TEST(LossFunctionsTest, EachNameIsItsFormula) {
  const double s = 0.7;
  for (double u : {0.01, 0.3, 2.0, 25.0}) {
    const double r = std::sqrt(u);
    EXPECT_DOUBLE_EQ(Rho({"trivial", s}, u), u);
    EXPECT_NEAR(
        Rho({"huber", s}, u), u <= s * s ? u : 2.0 * s * r - s * s, 1e-12);
    EXPECT_NEAR(Rho({"soft_l1", s}, u),
                2.0 * s * s * (std::sqrt(1.0 + u / (s * s)) - 1.0),
                1e-12);
    EXPECT_NEAR(Rho({"cauchy", s}, u), s * s * std::log1p(u / (s * s)), 1e-12);
    EXPECT_NEAR(Rho({"arctan", s}, u), s * std::atan2(u, s), 1e-12);
    const double tukey =
        u <= s * s ? s * s / 3.0 * (1.0 - std::pow(1.0 - u / (s * s), 3))
                   : s * s / 3.0;
    EXPECT_NEAR(Rho({"tukey", s}, u), tukey, 1e-12);
  }
  EXPECT_EQ(CreateLossFunction({"trivial", 1.0}), nullptr);
}

TEST(LossFunctionsTest, ParsesGroupNameAndScale) {
  ResidualGroup group;
  LossSpec spec;
  std::string error;
  ASSERT_TRUE(ParseGroupLoss("tracking:cauchy:2.5", &group, &spec, &error))
      << error;
  EXPECT_EQ(group, ResidualGroup::kTracking);
  EXPECT_EQ(spec.name, "cauchy");
  EXPECT_EQ(spec.scale, 2.5);
  ASSERT_TRUE(ParseGroupLoss("contact:huber", &group, &spec, &error));
  EXPECT_EQ(group, ResidualGroup::kContact);
  EXPECT_EQ(spec.scale, 1.0);
  for (const char* name : {"dynamics",
                           "contact",
                           "friction",
                           "boundary",
                           "limits",
                           "cost",
                           "tracking"}) {
    ASSERT_TRUE(ResidualGroupFromString(name, &group)) << name;
    EXPECT_EQ(std::string(ToString(group)), name);
  }
}

TEST(LossFunctionsTest, BadTextNamesTheBadPart) {
  ResidualGroup group;
  LossSpec spec;
  std::string error;
  const auto fails_with = [&](const std::string& text,
                              const std::string& part) {
    EXPECT_FALSE(ParseGroupLoss(text, &group, &spec, &error)) << text;
    EXPECT_NE(error.find(part), std::string::npos) << text << ": " << error;
  };
  fails_with("tracking", "GROUP:NAME:SCALE");
  fails_with("gravity:huber:1", "'gravity' is not a residual group");
  fails_with("tracking:l7:1", "'l7' is not a loss");
  fails_with("tracking:huber:-1", "scale");
  fails_with("tracking:huber:0", "scale");
  fails_with("tracking:huber:abc", "'abc' is not a number");
  fails_with("tracking:huber:nan", "scale");
}

}  // namespace
}  // namespace ceres_gait
