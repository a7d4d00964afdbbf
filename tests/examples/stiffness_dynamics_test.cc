// The estimation example's motion model with k_l as a parameter block
// (examples/contact_estimation/stiffness_dynamics.h) against the library's
// own dynamics residual of a Hopper1D built with that stiffness: equal
// residuals for both schemes at several stiffnesses, and a Jacobian with
// respect to k_l that matches central differences of the library residual.
#include "examples/contact_estimation/stiffness_dynamics.h"

#include <array>
#include <memory>
#include <vector>

#include "ceres_gait/ceres_gait.h"
#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

std::vector<double> LibraryResidual(double stiffness,
                                    Scheme scheme,
                                    std::vector<std::vector<double>> blocks) {
  Hopper1DParameters parameters;
  parameters.k_l = stiffness;
  const Hopper1D model(parameters);
  std::unique_ptr<ceres::CostFunction> cost(
      CreateDynamicsResidual(model, scheme));
  std::vector<double*> pointers;
  for (auto& block : blocks) pointers.push_back(block.data());
  std::vector<double> residual(6);
  EXPECT_TRUE(cost->Evaluate(pointers.data(), residual.data(), nullptr));
  return residual;
}

TEST(StiffnessDynamicsTest, EqualsTheLibraryResidualOfThatStiffness) {
  std::vector<std::vector<double>> blocks = {{1.2, 0.95, 0.03},
                                             {-0.3, 0.4, 0.2},
                                             {1.18, 0.97, 0.04},
                                             {-0.35, 0.5, 0.1},
                                             {0.4},
                                             {1.5},
                                             {0.05}};
  const Hopper1D nominal;
  const std::array<bool, 3> continuous = DetectContinuousCoordinates(nominal);
  for (Scheme scheme : {Scheme::kBackwardEuler, Scheme::kPartialTrapezoid}) {
    std::unique_ptr<ceres::CostFunction> cost(
        contact_estimation::StiffnessDynamics::Create(
            nominal, scheme, continuous));
    for (double stiffness : {6.0, 10.0, 13.5}) {
      std::vector<double*> pointers;
      for (auto& block : blocks) pointers.push_back(block.data());
      pointers.push_back(&stiffness);
      std::vector<double> residual(6);
      std::vector<double> d_stiffness(6);
      std::vector<double*> jacobians(8, nullptr);
      jacobians[7] = d_stiffness.data();
      ASSERT_TRUE(
          cost->Evaluate(pointers.data(), residual.data(), jacobians.data()));
      const std::vector<double> expected =
          LibraryResidual(stiffness, scheme, blocks);
      const double step = 1e-6 * stiffness;
      const std::vector<double> above =
          LibraryResidual(stiffness + step, scheme, blocks);
      const std::vector<double> below =
          LibraryResidual(stiffness - step, scheme, blocks);
      for (int i = 0; i < 6; ++i) {
        EXPECT_NEAR(
            residual[i], expected[i], 1e-12 * (1 + std::abs(expected[i])))
            << ToString(scheme) << " k_l " << stiffness << " row " << i;
        EXPECT_NEAR(d_stiffness[i],
                    (above[i] - below[i]) / (2 * step),
                    1e-6 * (1 + std::abs(d_stiffness[i])))
            << ToString(scheme) << " k_l " << stiffness << " row " << i;
      }
    }
  }
}

}  // namespace
}  // namespace ceres_gait
