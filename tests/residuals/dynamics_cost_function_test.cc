// DynamicsCostFunction (exact Jacobians assembled from the model's) against
// the automatic differentiation of the templated functors that state the
// same formulas, for both schemes and both models: residuals and every
// Jacobian block agree to round-off. Finite-difference checks of the same
// cost functions are in residual_gradient_test and
// biped_residual_gradient_test.
#include <memory>
#include <random>
#include <vector>

#include "ceres_gait/models/continuous_coordinates.h"
#include "ceres_gait/models/hopper1d.h"
#include "ceres_gait/models/planar_biped.h"
#include "ceres_gait/residuals/backward_euler_dynamics.h"
#include "ceres_gait/residuals/partial_trapezoidal_dynamics.h"
#include "gtest/gtest.h"
#include "tests/biped_sampling.h"

namespace ceres_gait {
namespace {

using Blocks = std::vector<std::vector<double>>;

// Largest |a - b| / (1 + |b|) over residuals and Jacobian entries.
double LargestDifference(const ceres::CostFunction& fast,
                         const ceres::CostFunction& reference,
                         const Blocks& blocks) {
  const std::vector<int32_t>& sizes = reference.parameter_block_sizes();
  const int num_residuals = reference.num_residuals();
  std::vector<const double*> parameters;
  for (const std::vector<double>& block : blocks) {
    parameters.push_back(block.data());
  }
  std::vector<double> residual_a(num_residuals), residual_b(num_residuals);
  std::vector<std::vector<double>> jacobian_a, jacobian_b;
  std::vector<double*> pointers_a, pointers_b;
  for (int32_t size : sizes) {
    jacobian_a.emplace_back(num_residuals * size, -1.0);
    jacobian_b.emplace_back(num_residuals * size, -2.0);
  }
  for (size_t i = 0; i < sizes.size(); ++i) {
    pointers_a.push_back(jacobian_a[i].data());
    pointers_b.push_back(jacobian_b[i].data());
  }
  EXPECT_TRUE(
      fast.Evaluate(parameters.data(), residual_a.data(), pointers_a.data()));
  EXPECT_TRUE(reference.Evaluate(
      parameters.data(), residual_b.data(), pointers_b.data()));
  double largest = 0.0;
  const auto compare = [&largest](double a, double b) {
    largest = std::max(largest, std::abs(a - b) / (1.0 + std::abs(b)));
  };
  for (int r = 0; r < num_residuals; ++r) compare(residual_a[r], residual_b[r]);
  for (size_t i = 0; i < sizes.size(); ++i) {
    for (size_t j = 0; j < jacobian_a[i].size(); ++j) {
      compare(jacobian_a[i][j], jacobian_b[i][j]);
    }
  }
  // Residuals alone (no Jacobians requested) are the same values.
  std::vector<double> residual_only(num_residuals);
  EXPECT_TRUE(fast.Evaluate(parameters.data(), residual_only.data(), nullptr));
  for (int r = 0; r < num_residuals; ++r) {
    compare(residual_only[r], residual_b[r]);
  }
  return largest;
}

class BipedDynamicsJacobian : public BipedSampling {
 protected:
  BipedDynamicsJacobian() : BipedSampling(77) {}
};

TEST_F(BipedDynamicsJacobian, MatchesAutomaticDifferentiation) {
  const std::array<bool, kN> continuous = DetectContinuousCoordinates(model_);
  const std::unique_ptr<ceres::CostFunction> be(
      BackwardEulerDynamics<PlanarBiped>::Create(model_));
  const std::unique_ptr<ceres::CostFunction> be_reference(
      BackwardEulerDynamics<PlanarBiped>::CreateAutoDiff(model_));
  const std::unique_ptr<ceres::CostFunction> pt(
      PartialTrapezoidalDynamics<PlanarBiped>::Create(model_, continuous));
  const std::unique_ptr<ceres::CostFunction> pt_reference(
      PartialTrapezoidalDynamics<PlanarBiped>::CreateAutoDiff(model_,
                                                              continuous));
  for (int point = 0; point < 6; ++point) {
    const Blocks blocks = {RandomState(0.05),
                           RandomVector(kN, 0.8),
                           RandomState(0.05),
                           RandomVector(kN, 0.8),
                           RandomVector(PlanarBiped::kNumInputs, 1.0),
                           RandomVector(PlanarBiped::kNumContactForces, 1.0),
                           {0.02 + 0.02 * point}};
    EXPECT_LT(LargestDifference(*be, *be_reference, blocks), 1e-11)
        << "backward Euler, point " << point;
    EXPECT_LT(LargestDifference(*pt, *pt_reference, blocks), 1e-11)
        << "partial trapezoid, point " << point;
  }
}

TEST(HopperDynamicsJacobian, MatchesAutomaticDifferentiation) {
  const Hopper1D model;
  const std::array<bool, 3> continuous = DetectContinuousCoordinates(model);
  const std::unique_ptr<ceres::CostFunction> be(
      BackwardEulerDynamics<Hopper1D>::Create(model));
  const std::unique_ptr<ceres::CostFunction> be_reference(
      BackwardEulerDynamics<Hopper1D>::CreateAutoDiff(model));
  const std::unique_ptr<ceres::CostFunction> pt(
      PartialTrapezoidalDynamics<Hopper1D>::Create(model, continuous));
  const std::unique_ptr<ceres::CostFunction> pt_reference(
      PartialTrapezoidalDynamics<Hopper1D>::CreateAutoDiff(model, continuous));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int point = 0; point < 6; ++point) {
    const Blocks blocks = {
        {1.2 + 0.1 * unit(rng), 1.0 + 0.1 * unit(rng), 0.1 * unit(rng)},
        {unit(rng), unit(rng), unit(rng)},
        {1.2 + 0.1 * unit(rng), 1.0 + 0.1 * unit(rng), 0.1 * unit(rng)},
        {unit(rng), unit(rng), unit(rng)},
        {unit(rng)},
        {2.0 * unit(rng)},
        {0.05 + 0.02 * point}};
    EXPECT_LT(LargestDifference(*be, *be_reference, blocks), 1e-12)
        << "backward Euler, point " << point;
    EXPECT_LT(LargestDifference(*pt, *pt_reference, blocks), 1e-12)
        << "partial trapezoid, point " << point;
  }
}

}  // namespace
}  // namespace ceres_gait
