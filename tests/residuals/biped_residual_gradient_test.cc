// The generic residuals on the planar biped: ceres::GradientChecker on both
// dynamics schemes (with the continuous coordinates detected for the biped),
// the contact complementarity of both feet and both work costs, at random
// states near the nominal stance, so that every residual is checked for
// every model.
#include <memory>
#include <random>
#include <vector>

#include "gtest/gtest.h"
#include "models/continuous_coordinates.h"
#include "models/planar_biped.h"
#include "residuals/backward_euler_dynamics.h"
#include "residuals/contact_complementarity.h"
#include "residuals/partial_trapezoidal_dynamics.h"
#include "residuals/positive_work_cost.h"
#include "residuals/trapezoidal_positive_work_cost.h"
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

}  // namespace
}  // namespace ceres_gait
