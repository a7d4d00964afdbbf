// Random states of the planar biped for the residual tests, and the
// finite-difference settings that its gradient checks need.
#ifndef CERES_GAIT_TESTS_BIPED_SAMPLING_H_
#define CERES_GAIT_TESTS_BIPED_SAMPLING_H_

#include <array>
#include <random>
#include <vector>

#include "ceres_gait/models/planar_biped.h"
#include "gtest/gtest.h"

namespace ceres_gait {

// Ridders' first step, relative: small enough for the 1 / h of the dynamics
// at h = 0.03 and for the Fischer-Burmeister kink at epsilon = 1e-5.
constexpr double kBipedStep = 1e-5;
// With residuals up to ~1e3 and that step, finite differences carry noise of
// ~1e-9 on structural zeros (e.g. d phi'' / d l_L), far below every genuine
// derivative (>= 1e-2).
constexpr double kBipedRoundOff = 1e-8;

// A test fixture with a default PlanarBiped and a seeded generator.
class BipedSampling : public ::testing::Test {
 protected:
  static constexpr int kN = PlanarBiped::kNumCoordinates;

  explicit BipedSampling(unsigned seed) : rng_(seed) {}

  // A configuration from PlanarBiped::SampleConfiguration, every entry moved
  // by scale * U(-1, 1).
  std::vector<double> RandomState(double scale) {
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::array<double, kN> u;
    for (double& value : u) value = unit(rng_);
    const Vec<double, kN> q = model_.SampleConfiguration(u);
    std::vector<double> state(q.data(), q.data() + kN);
    for (double& value : state) value += scale * unit(rng_);
    return state;
  }
  // `size` entries drawn from scale * U(-1, 1).
  std::vector<double> RandomVector(int size, double scale) {
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::vector<double> values(size);
    for (double& value : values) value = scale * unit(rng_);
    return values;
  }

  PlanarBiped model_;
  std::mt19937 rng_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_TESTS_BIPED_SAMPLING_H_
