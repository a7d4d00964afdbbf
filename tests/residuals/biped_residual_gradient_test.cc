// The generic residuals on the planar biped: ceres::GradientChecker on both
// dynamics schemes (with the continuous coordinates detected for the biped),
// the contact complementarity of both feet and both work costs, at random
// states near the nominal stance, so that every residual is checked for
// every model.
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "ceres_gait/models/continuous_coordinates.h"
#include "ceres_gait/models/planar_biped.h"
#include "ceres_gait/residuals/backward_euler_dynamics.h"
#include "ceres_gait/residuals/contact_complementarity.h"
#include "ceres_gait/residuals/partial_trapezoidal_dynamics.h"
#include "ceres_gait/residuals/positive_power_cost.h"
#include "ceres_gait/residuals/positive_work_cost.h"
#include "ceres_gait/residuals/trapezoidal_positive_work_cost.h"
#include "gtest/gtest.h"
#include "tests/biped_sampling.h"
#include "tests/gradient_check.h"

namespace ceres_gait {
namespace {

constexpr int kN = PlanarBiped::kNumCoordinates;
constexpr int kNumPoints = 4;
class BipedResiduals : public BipedSampling {
 protected:
  BipedResiduals() : BipedSampling(20141001) {}
};

TEST_F(BipedResiduals, DynamicsOfBothSchemes) {
  const std::array<bool, kN> continuous = DetectContinuousCoordinates(model_);
  std::unique_ptr<ceres::CostFunction> backward_euler(
      BackwardEulerDynamics<PlanarBiped>::Create(model_));
  std::unique_ptr<ceres::CostFunction> partial_trapezoid(
      PartialTrapezoidalDynamics<PlanarBiped>::Create(model_, continuous));
  for (int point = 0; point < kNumPoints; ++point) {
    const Blocks blocks = {RandomState(0.02),
                           RandomVector(kN, 0.5),
                           RandomState(0.02),
                           RandomVector(kN, 0.5),
                           RandomVector(PlanarBiped::kNumInputs, 1.0),
                           RandomVector(PlanarBiped::kNumContactForces, 1.0),
                           {0.03 + 0.01 * point}};
    EXPECT_TRUE(JacobiansCorrect(
        *backward_euler, blocks, RiddersOptions(kBipedStep), kBipedRoundOff))
        << "backward Euler, point " << point;
    EXPECT_TRUE(JacobiansCorrect(
        *partial_trapezoid, blocks, RiddersOptions(kBipedStep), kBipedRoundOff))
        << "partial trapezoid, point " << point;
  }
}

TEST_F(BipedResiduals, ContactOfBothFeet) {
  for (double relaxation : {1e-2, 1e-5}) {
    std::unique_ptr<ceres::CostFunction> contact(
        ContactComplementarity<PlanarBiped>::Create(model_, &relaxation, 0.03));
    for (int point = 0; point < kNumPoints; ++point) {
      const Blocks blocks = {RandomState(0.05),
                             RandomVector(PlanarBiped::kNumContactForces, 1.0)};
      EXPECT_TRUE(
          JacobiansCorrect(*contact, blocks, RiddersOptions(kBipedStep)))
          << "epsilon " << relaxation << ", point " << point;
    }
  }
}

TEST_F(BipedResiduals, WorkCostsOfEveryMotor) {
  double smoothing = 1e-2;
  for (int input = 0; input < PlanarBiped::kNumInputs; ++input) {
    std::unique_ptr<ceres::CostFunction> displacement(
        PositiveWorkCost<PlanarBiped>::Create(input, 1.0, &smoothing));
    std::unique_ptr<ceres::CostFunction> trapezoidal(
        TrapezoidalPositiveWorkCost<PlanarBiped>::Create(
            input, 1.0, &smoothing));
    for (int point = 0; point < kNumPoints; ++point) {
      const std::vector<double> tau =
          RandomVector(PlanarBiped::kNumInputs, 1.0);
      EXPECT_TRUE(JacobiansCorrect(*displacement,
                                   {RandomState(0.05), RandomState(0.05), tau},
                                   RiddersOptions(1e-4)))
          << "displacement, input " << input;
      EXPECT_TRUE(JacobiansCorrect(
          *trapezoidal,
          {RandomVector(kN, 0.5), RandomVector(kN, 0.5), tau, {0.04}},
          RiddersOptions(1e-4)))
          << "trapezoidal power, input " << input;
    }
  }
}

// The cost-of-transport residual: its Jacobians, and its value against the
// trapezoidal work divided by the distance v (N - 1) h, computed here from
// the formula of ceres_gait/residuals/positive_power_cost.h.
TEST_F(BipedResiduals, CostOfTransportOfEveryMotor) {
  double smoothing = 1e-2;
  const double speed = 0.6, h = 0.04, eta = 1e-10;
  const int num_knots = 40;
  const double weight = 1.0 / (speed * (num_knots - 1));
  for (int input = 0; input < PlanarBiped::kNumInputs; ++input) {
    std::unique_ptr<ceres::CostFunction> trapezoid(
        PositivePowerCost<PlanarBiped>::Create(
            input, weight, 0.5, 0.5, &smoothing, eta));
    std::unique_ptr<ceres::CostFunction> end_point(
        PositivePowerCost<PlanarBiped>::Create(
            input, weight, 0.0, 1.0, &smoothing, eta));
    std::unique_ptr<ceres::CostFunction> trapezoidal_work(
        TrapezoidalPositiveWorkCost<PlanarBiped>::Create(
            input, 1.0, &smoothing, eta));
    for (int point = 0; point < kNumPoints; ++point) {
      const std::vector<double> qd0 = RandomVector(kN, 0.5);
      const std::vector<double> qd1 = RandomVector(kN, 0.5);
      const std::vector<double> tau =
          RandomVector(PlanarBiped::kNumInputs, 1.0);
      EXPECT_TRUE(
          JacobiansCorrect(*trapezoid, {qd0, qd1, tau}, RiddersOptions(1e-4)))
          << "input " << input;
      EXPECT_TRUE(
          JacobiansCorrect(*end_point, {qd0, qd1, tau}, RiddersOptions(1e-4)))
          << "input " << input;
      const double* cot_blocks[] = {qd0.data(), qd1.data(), tau.data()};
      const std::vector<double> step = {h};
      const double* work_blocks[] = {
          qd0.data(), qd1.data(), tau.data(), step.data()};
      double cot = 0.0, work = 0.0;
      ASSERT_TRUE(trapezoid->Evaluate(cot_blocks, &cot, nullptr));
      ASSERT_TRUE(trapezoidal_work->Evaluate(work_blocks, &work, nullptr));
      // 1/2 r^2 - eta/2 is the charged cost of each.
      const double charged_cot = 0.5 * cot * cot - 0.5 * eta;
      const double charged_work = 0.5 * work * work - 0.5 * eta;
      EXPECT_NEAR(charged_cot,
                  charged_work / (speed * (num_knots - 1) * h),
                  1e-12 * (1.0 + charged_cot));
      // The end-point rule charges softplus(tau u'_{k+1}) only.
      const int motor = PlanarBiped::MotorCoordinates()[input];
      const double power = tau[input] * qd1[motor];
      const double softplus =
          std::max(power, 0.0) +
          smoothing * std::log1p(std::exp(-std::abs(power) / smoothing));
      double end = 0.0;
      ASSERT_TRUE(end_point->Evaluate(cot_blocks, &end, nullptr));
      EXPECT_NEAR(0.5 * end * end - 0.5 * eta, weight * softplus, 1e-13);
    }
  }
}

}  // namespace
}  // namespace ceres_gait
