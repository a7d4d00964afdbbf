// Automatic identification of the velocity-continuous coordinates (the
// paper's q-bar, eq. 10).
//
// At an impact the velocity jumps by q'+ - q'- = M^-1 J^T Lambda for some
// impulse Lambda. A generalised velocity is therefore continuous through every
// impact iff its row of M(q)^-1 J(q)^T is zero. The rows are evaluated at
// several sampled configurations (Model::SampleConfiguration) and compared
// against a tolerance relative to the largest entry, so nothing is
// hard-coded per model.
#ifndef CERES_GAIT_MODELS_CONTINUOUS_COORDINATES_H_
#define CERES_GAIT_MODELS_CONTINUOUS_COORDINATES_H_

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "ceres_gait/numerics/eigen_types.h"

namespace ceres_gait {

struct ContinuousCoordinateOptions {
  // Number of random configurations at which M^-1 J^T is evaluated. Raise it
  // for models whose coupling vanishes at special configurations only.
  int num_samples = 16;
  // A row counts as zero when every entry is below tolerance times the
  // largest |entry| of M^-1 J^T over all samples.
  double relative_tolerance = 1e-10;
  // Seed of the sampling, so that detection is reproducible.
  unsigned seed = 20140914;
};

// Returns, per generalised coordinate, whether its velocity is continuous
// through impacts.
template <typename Model>
std::array<bool, Model::kNumCoordinates> DetectContinuousCoordinates(
    const Model& model,
    const ContinuousCoordinateOptions& options =
        ContinuousCoordinateOptions()) {
  constexpr int kN = Model::kNumCoordinates;
  constexpr int kC = Model::kNumContactForces;
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::array<double, kN> row_max{};
  double overall_max = 0.0;
  for (int s = 0; s < options.num_samples; ++s) {
    std::array<double, kN> u;
    for (double& value : u) value = unit(rng);
    const Vec<double, kN> q = model.SampleConfiguration(u);
    const Mat<double, kN, kC> coupling =
        model.MassMatrix(q).llt().solve(model.ContactJacobian(q).transpose());
    for (int i = 0; i < kN; ++i) {
      const double row = coupling.row(i).cwiseAbs().maxCoeff();
      row_max[i] = std::max(row_max[i], row);
      overall_max = std::max(overall_max, row);
    }
  }
  std::array<bool, kN> continuous;
  for (int i = 0; i < kN; ++i) {
    continuous[i] = row_max[i] <= options.relative_tolerance * overall_max;
  }
  return continuous;
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_MODELS_CONTINUOUS_COORDINATES_H_
