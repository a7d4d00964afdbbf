// The data of the estimation example: the true motion (an optimal periodic
// hop of the active hopper, repeated for several strides) and its noisy,
// outlier-ridden measurements.
//
// Truth: the built-in problem hopper_hop solved by the gait optimiser
// (partial trapezoidal scheme, its own contact sequence), its N-knot stride
// tiled `strides` times (knot N-1 of one stride is knot 0 of the next, which
// the periodicity condition makes exact), so that every interval satisfies
// the discretised dynamics of the grid.
//
// Measurements, one per knot (the sample period is the grid's h): the body
// height y and the motor position u_l, each with Gaussian noise of standard
// deviation sigma; with probability outlier_fraction a sample is replaced by
// a gross outlier, the true value plus a uniform offset of magnitude in
// [outlier_min, outlier_max] and random sign. Everything is drawn from one
// std::mt19937 with the given seed.
#ifndef CERES_GAIT_EXAMPLES_CONTACT_ESTIMATION_HOP_DATA_H_
#define CERES_GAIT_EXAMPLES_CONTACT_ESTIMATION_HOP_DATA_H_

#include <random>
#include <string>
#include <vector>

#include "ceres_gait/ceres_gait.h"
#include "ceres_gait/models/model_parameters.h"

namespace contact_estimation {

struct TrueHop {
  ceres_gait::Trajectory trajectory;  // the tiled strides
  ceres_gait::Hopper1DParameters parameters;
  ceres_gait::Scheme scheme = ceres_gait::Scheme::kPartialTrapezoid;
};

struct MeasurementOptions {
  double sigma = 0.005;           // noise of y and u_l [l0]
  double outlier_fraction = 0.1;  // share of samples that are gross outliers
  double outlier_min = 0.1;       // outlier offset magnitude range [l0]
  double outlier_max = 0.3;
  unsigned seed = 1;
};

struct Sample {
  double y = 0.0;
  double u_l = 0.0;
  bool y_outlier = false;
  bool u_outlier = false;
};

// Solves hopper_hop at `knots` knots (the built-in default is 40) and tiles
// the stride. False with *error when the solve fails or is not usable.
inline bool MakeTrueHop(int knots,
                        int strides,
                        TrueHop* truth,
                        std::string* error) {
  ceres_gait::ProblemSpec spec;
  if (!ceres_gait::LoadProblem("hopper_hop", &spec, error)) return false;
  // Keep the stride's time range: h and its bounds scale with the grid.
  if (knots != spec.knots) ceres_gait::SetKnots(knots, &spec);
  ceres_gait::MultiStartResult solved;
  if (!ceres_gait::SolveFromStarts(spec, nullptr, 0, &solved, error)) {
    return false;
  }
  if (!solved.summary.IsSolutionUsable()) {
    *error = "hopper_hop: " + solved.summary.BriefReport();
    return false;
  }
  const ceres_gait::Trajectory& stride = solved.problem->trajectory();
  const int total = strides * (knots - 1) + 1;
  truth->trajectory = ceres_gait::Trajectory(total, 3, 1, 1);
  *truth->trajectory.h() = stride.h_value();
  for (int k = 0; k < total; ++k) {
    // Knot 0 of the tiling is knot 0 of the stride; every other knot is
    // knot 1 .. N-1 of its stride, whose tau and lambda act before it.
    const int source = k == 0 ? 0 : (k - 1) % (knots - 1) + 1;
    std::copy(stride.q(source), stride.q(source) + 3, truth->trajectory.q(k));
    std::copy(
        stride.qd(source), stride.qd(source) + 3, truth->trajectory.qd(k));
    const int inputs = k == 0 ? knots - 1 : source;  // periodic: last = first
    truth->trajectory.tau(k)[0] = stride.tau(inputs)[0];
    truth->trajectory.lambda(k)[0] = stride.lambda(inputs)[0];
  }
  ceres_gait::ApplyParameterMap(
      spec.model_parameters, &truth->parameters, error);
  truth->scheme = spec.scheme;
  return true;
}

inline std::vector<Sample> SampleHop(const ceres_gait::Trajectory& truth,
                                     const MeasurementOptions& options) {
  std::mt19937 rng(options.seed);
  std::normal_distribution<double> noise(0.0, options.sigma);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto measure = [&](double value, bool* outlier) {
    *outlier = unit(rng) < options.outlier_fraction;
    if (!*outlier) return value + noise(rng);
    const double magnitude =
        options.outlier_min +
        (options.outlier_max - options.outlier_min) * unit(rng);
    return value + (unit(rng) < 0.5 ? -magnitude : magnitude);
  };
  std::vector<Sample> samples(truth.num_knots());
  for (int k = 0; k < truth.num_knots(); ++k) {
    samples[k].y = measure(truth.q(k)[0], &samples[k].y_outlier);
    samples[k].u_l = measure(truth.q(k)[2], &samples[k].u_outlier);
  }
  return samples;
}

}  // namespace contact_estimation

#endif  // CERES_GAIT_EXAMPLES_CONTACT_ESTIMATION_HOP_DATA_H_
