// The dynamics cost functions' own Hessian of w^T r
// (DynamicsCostFunction::EvaluateWeightedHessian, through
// ForwardDynamicsWeightedHessian) against central differences of the
// block's gradient J^T w from its exact Jacobians, for both schemes on
// every model (hopper, biped, quadruped), at random states, inputs, forces,
// steps and weights, every argument differenced: every entry agrees to
// 1e-6 times the largest (central differences inside, step 1e-5) and to
// 1e-4 with the default forward differences, and the matrix is symmetric.
// The NLP's marking of fewer arguments is tested in
// tests/transcription/gait_nlp_test.cc.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "Eigen/Dense"
#include "ceres_gait/models/continuous_coordinates.h"
#include "ceres_gait/models/hopper1d.h"
#include "ceres_gait/models/planar_biped.h"
#include "ceres_gait/models/planar_quadruped.h"
#include "ceres_gait/residuals/dynamics_cost_function.h"
#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

using Blocks = std::vector<std::vector<double>>;

// J^T w of the block at `blocks`, over the concatenated parameters.
Eigen::VectorXd WeightedGradient(const ceres::CostFunction& function,
                                 const Blocks& blocks,
                                 const Eigen::VectorXd& weights) {
  const std::vector<int32_t>& sizes = function.parameter_block_sizes();
  const int rows = function.num_residuals();
  std::vector<const double*> parameters;
  std::vector<std::vector<double>> jacobians;
  std::vector<double*> pointers;
  for (size_t p = 0; p < blocks.size(); ++p) {
    parameters.push_back(blocks[p].data());
    jacobians.emplace_back(rows * sizes[p]);
  }
  for (std::vector<double>& jacobian : jacobians) {
    pointers.push_back(jacobian.data());
  }
  std::vector<double> residuals(rows);
  EXPECT_TRUE(
      function.Evaluate(parameters.data(), residuals.data(), pointers.data()));
  int width = 0;
  for (int32_t size : sizes) width += size;
  Eigen::VectorXd gradient(width);
  int column = 0;
  for (size_t p = 0; p < blocks.size(); ++p) {
    for (int j = 0; j < sizes[p]; ++j, ++column) {
      double sum = 0.0;
      for (int r = 0; r < rows; ++r) {
        sum += jacobians[p][r * sizes[p] + j] * weights[r];
      }
      gradient[column] = sum;
    }
  }
  return gradient;
}

// The block's own Hessian with `differences`.
Eigen::MatrixXd OwnHessian(const ceres::CostFunction& function,
                           const Blocks& blocks,
                           const Eigen::VectorXd& weights,
                           const HessianDifferences& differences) {
  const auto* own = dynamic_cast<const WeightedResidualHessian*>(&function);
  EXPECT_NE(own, nullptr);
  int width = 0;
  for (const std::vector<double>& block : blocks) width += block.size();
  std::vector<const double*> parameters;
  for (const std::vector<double>& block : blocks) {
    parameters.push_back(block.data());
  }
  const std::unique_ptr<bool[]> every(new bool[width]);
  std::fill(every.get(), every.get() + width, true);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>
      hessian(width, width);
  EXPECT_TRUE(own->EvaluateWeightedHessian(parameters.data(),
                                           weights.data(),
                                           every.get(),
                                           differences,
                                           hessian.data()));
  return hessian;
}

// Central differences of WeightedGradient, step 1e-6 (1 + |x_j|).
Eigen::MatrixXd ReferenceHessian(const ceres::CostFunction& function,
                                 Blocks blocks,
                                 const Eigen::VectorXd& weights) {
  int width = 0;
  for (const std::vector<double>& block : blocks) width += block.size();
  Eigen::MatrixXd hessian(width, width);
  int column = 0;
  for (std::vector<double>& block : blocks) {
    for (double& entry : block) {
      const double saved = entry;
      const double step = 1e-6 * (1.0 + std::abs(saved));
      entry = saved + step;
      const Eigen::VectorXd plus = WeightedGradient(function, blocks, weights);
      entry = saved - step;
      const Eigen::VectorXd minus = WeightedGradient(function, blocks, weights);
      entry = saved;
      hessian.col(column++) = (plus - minus) / (2.0 * step);
    }
  }
  return hessian;
}

template <typename Model>
void ExpectOwnHessianMatchesDifferences(const Model& model, unsigned seed) {
  constexpr int kN = Model::kNumCoordinates;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto random = [&](int size, double scale) {
    std::vector<double> values(size);
    for (double& value : values) value = scale * unit(rng);
    return values;
  };
  const auto state = [&]() {
    std::array<double, kN> u;
    for (double& value : u) value = unit(rng);
    const Vec<double, kN> q = model.SampleConfiguration(u);
    std::vector<double> values(q.data(), q.data() + kN);
    for (double& value : values) value += 0.05 * unit(rng);
    return values;
  };
  const std::array<bool, kN> continuous = DetectContinuousCoordinates(model);
  for (double start_weight : {0.0, 0.5}) {
    const DynamicsCostFunction<Model> function(model, continuous, start_weight);
    for (int point = 0; point < 3; ++point) {
      const Blocks blocks = {state(),
                             random(kN, 0.8),
                             state(),
                             random(kN, 0.8),
                             random(Model::kNumInputs, 1.0),
                             random(Model::kNumContactForces, 1.0),
                             {0.02 + 0.02 * point}};
      const Eigen::VectorXd weights =
          Eigen::Map<const Eigen::VectorXd>(random(2 * kN, 1.0).data(), 2 * kN);
      const Eigen::MatrixXd reference =
          ReferenceHessian(function, blocks, weights);
      const double scale = std::max(1.0, reference.cwiseAbs().maxCoeff());
      HessianDifferences central;
      central.forward = false;
      central.step = 1e-5;
      const Eigen::MatrixXd own_central =
          OwnHessian(function, blocks, weights, central);
      const Eigen::MatrixXd own_forward =
          OwnHessian(function, blocks, weights, HessianDifferences());
      EXPECT_LT((own_central - reference).cwiseAbs().maxCoeff(), 1e-6 * scale)
          << "w0 " << start_weight << ", point " << point << ", largest "
          << scale;
      EXPECT_LT((own_forward - reference).cwiseAbs().maxCoeff(), 1e-4 * scale)
          << "w0 " << start_weight << ", point " << point;
      EXPECT_EQ((own_forward - own_forward.transpose()).cwiseAbs().maxCoeff(),
                0.0);
      EXPECT_GT(reference.cwiseAbs().maxCoeff(), 1e-3);  // not trivially zero
    }
  }
}

TEST(DynamicsHessian, HopperMatchesDifferencesOfTheGradient) {
  ExpectOwnHessianMatchesDifferences(Hopper1D(), 3);
}

TEST(DynamicsHessian, BipedMatchesDifferencesOfTheGradient) {
  ExpectOwnHessianMatchesDifferences(PlanarBiped(), 5);
}

TEST(DynamicsHessian, QuadrupedMatchesDifferencesOfTheGradient) {
  ExpectOwnHessianMatchesDifferences(PlanarQuadruped(), 7);
}

}  // namespace
}  // namespace ceres_gait
