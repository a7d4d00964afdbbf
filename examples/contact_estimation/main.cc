// contact_estimation: estimating a hop's state, ground forces, touchdown
// and lift-off times and the leg stiffness from noisy, outlier-ridden
// measurements of the body height and the motor position, with the
// dynamics and complementarity residuals of ceres_gait as the motion model
// (hop_estimator.h) and a robust loss on the measurements.
//
// Data (hop_data.h): the optimal hopper_hop stride, tiled over --strides
// strides; y and u_l sampled at every knot with Gaussian noise (--sigma) and
// a share --outlier_fraction of gross outliers (offsets 0.1-0.3 l0).
// The estimate is made once per loss in --losses (scale --scale, in units of
// sigma) and compared with the truth:
//   RMSE of y and of lambda over all knots;
//   touchdown and lift-off times: the knots where lambda crosses 0.1 m0 g,
//   matched one to one with the true events, worst error in sample periods;
//   k_l: relative error of the estimate (start: --initial_stiffness).
//
// Expected (exit code 0 only then): every robust loss (not trivial) recovers
// k_l within 5 %, every touchdown within one sample period, and a y RMSE at
// least 3 times below that of the trivial loss when the trivial loss is in
// the list. Exit code 1 otherwise, 2 on a bad flag.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "examples/contact_estimation/hop_data.h"
#include "examples/contact_estimation/hop_estimator.h"

namespace contact_estimation {
namespace {

struct Flags {
  int strides = 3;
  int knots = 40;
  unsigned seed = 1;
  double sigma = 0.005;
  double outlier_fraction = 0.1;
  double scale = 1.0;
  double initial_stiffness = 8.0;
  std::vector<std::string> losses = {"trivial", "huber", "cauchy"};
};

bool ParseFlags(int argc, char** argv, Flags* flags, std::string* error) {
  for (int i = 1; i < argc; ++i) {
    const std::string argument = argv[i];
    const size_t equals = argument.find('=');
    if (argument.rfind("--", 0) != 0 || equals == std::string::npos) {
      *error = "'" + argument + "': expected --name=value";
      return false;
    }
    const std::string name = argument.substr(2, equals - 2);
    const std::string value = argument.substr(equals + 1);
    char* end = nullptr;
    const double number = std::strtod(value.c_str(), &end);
    const bool numeric =
        !value.empty() && *end == '\0' && std::isfinite(number);
    if (name == "losses") {
      flags->losses.clear();
      std::stringstream list(value);
      for (std::string item; std::getline(list, item, ',');) {
        ceres_gait::LossSpec spec{item, 1.0};
        if (!spec.IsValid(error)) {
          *error = "--losses: " + *error;
          return false;
        }
        flags->losses.push_back(item);
      }
      if (flags->losses.empty()) {
        *error = "--losses: empty";
        return false;
      }
      continue;
    }
    if (!numeric) {
      *error = "--" + name + "=" + value + ": not a number";
      return false;
    }
    if (name == "strides" && number >= 1 && number == std::floor(number)) {
      flags->strides = static_cast<int>(number);
    } else if (name == "knots" && number >= 10 &&
               number == std::floor(number)) {
      flags->knots = static_cast<int>(number);
    } else if (name == "seed" && number >= 0 && number == std::floor(number)) {
      flags->seed = static_cast<unsigned>(number);
    } else if (name == "sigma" && number > 0) {
      flags->sigma = number;
    } else if (name == "outlier_fraction" && number >= 0 && number < 1) {
      flags->outlier_fraction = number;
    } else if (name == "scale" && number > 0) {
      flags->scale = number;
    } else if (name == "initial_stiffness" && number > 0) {
      flags->initial_stiffness = number;
    } else if (name == "strides" || name == "knots" || name == "seed" ||
               name == "sigma" || name == "outlier_fraction" ||
               name == "scale" || name == "initial_stiffness") {
      *error = "--" + name + "=" + value + ": out of range";
      return false;
    } else {
      *error = "--" + name + ": unknown flag";
      return false;
    }
  }
  return true;
}

// Knots where lambda rises above (touchdown) or falls below (lift-off) the
// threshold, in order.
std::vector<int> ContactEvents(const ceres_gait::Trajectory& trajectory,
                               bool touchdown) {
  constexpr double kThreshold = 0.1;  // [m0 g]
  std::vector<int> events;
  for (int k = 1; k < trajectory.num_knots(); ++k) {
    const bool before = trajectory.lambda(k - 1)[0] > kThreshold;
    const bool now = trajectory.lambda(k)[0] > kThreshold;
    if (touchdown ? (now && !before) : (before && !now)) events.push_back(k);
  }
  return events;
}

// The worst |estimated - true| event knot; infinite when the counts differ.
double WorstEventError(const std::vector<int>& truth,
                       const std::vector<int>& estimate) {
  if (truth.size() != estimate.size() || truth.empty()) {
    return std::numeric_limits<double>::infinity();
  }
  double worst = 0.0;
  for (size_t i = 0; i < truth.size(); ++i) {
    worst = std::max(worst, std::abs(double(truth[i] - estimate[i])));
  }
  return worst;
}

double Rmse(const ceres_gait::Trajectory& a,
            const ceres_gait::Trajectory& b,
            bool force) {
  double sum = 0.0;
  for (int k = 0; k < a.num_knots(); ++k) {
    const double d =
        force ? a.lambda(k)[0] - b.lambda(k)[0] : a.q(k)[0] - b.q(k)[0];
    sum += d * d;
  }
  return std::sqrt(sum / a.num_knots());
}

int Run(const Flags& flags) {
  TrueHop truth;
  std::string error;
  if (!MakeTrueHop(flags.knots, flags.strides, &truth, &error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  MeasurementOptions measurement;
  measurement.sigma = flags.sigma;
  measurement.outlier_fraction = flags.outlier_fraction;
  measurement.seed = flags.seed;
  const std::vector<Sample> samples = SampleHop(truth.trajectory, measurement);
  int outliers = 0;
  for (const Sample& s : samples) outliers += s.y_outlier + s.u_outlier;
  const std::vector<int> true_touchdowns =
      ContactEvents(truth.trajectory, true);
  const std::vector<int> true_liftoffs = ContactEvents(truth.trajectory, false);
  const double h = truth.trajectory.h_value();
  std::printf(
      "hop: %d strides, %d knots, sample period h = %.4f, k_l = %.3f; "
      "%d samples of y and u_l, sigma = %.4f, %d gross outliers; "
      "%zu touchdowns, %zu lift-offs\n\n",
      flags.strides,
      truth.trajectory.num_knots(),
      h,
      truth.parameters.k_l,
      truth.trajectory.num_knots(),
      flags.sigma,
      outliers,
      true_touchdowns.size(),
      true_liftoffs.size());
  std::printf(
      "| loss | RMSE y | RMSE lambda | touchdown error [samples] | lift-off "
      "error [samples] | k_l | k_l error | iterations | time [s] |\n"
      "|---|---|---|---|---|---|---|---|---|\n");

  bool expected = true;
  std::map<std::string, double> rmse_y;
  for (const std::string& loss : flags.losses) {
    EstimatorOptions options;
    options.scheme = truth.scheme;
    options.sigma = flags.sigma;
    options.measurement_loss = {loss, flags.scale};
    options.initial_stiffness = flags.initial_stiffness;
    ceres_gait::Hopper1DParameters model = truth.parameters;
    Estimate estimate;
    EstimateHop(model, truth.trajectory, samples, options, &estimate);
    const double touchdown_error = WorstEventError(
        true_touchdowns, ContactEvents(estimate.trajectory, true));
    const double liftoff_error = WorstEventError(
        true_liftoffs, ContactEvents(estimate.trajectory, false));
    const double stiffness_error =
        (estimate.stiffness - truth.parameters.k_l) / truth.parameters.k_l;
    rmse_y[loss] = Rmse(estimate.trajectory, truth.trajectory, false);
    std::printf(
        "| %s | %.2e | %.2e | %g | %g | %.4f | %+.2f %% | %d | %.2f |\n",
        loss.c_str(),
        rmse_y[loss],
        Rmse(estimate.trajectory, truth.trajectory, true),
        touchdown_error,
        liftoff_error,
        estimate.stiffness,
        100.0 * stiffness_error,
        estimate.iterations,
        estimate.seconds);
    if (!estimate.usable) {
      std::printf("  %s: the solve was not usable: %s\n",
                  loss.c_str(),
                  estimate.report.c_str());
      expected = false;
    }
    if (loss != "trivial" &&
        (std::abs(stiffness_error) > 0.05 || !(touchdown_error <= 1.0))) {
      expected = false;
    }
  }
  if (rmse_y.count("trivial")) {
    for (const auto& [loss, value] : rmse_y) {
      if (loss == "trivial") continue;
      const double factor = rmse_y["trivial"] / value;
      std::printf("\nRMSE of y, trivial / %s: %.1f", loss.c_str(), factor);
      if (!(factor >= 3.0)) expected = false;
    }
    std::printf("\n");
  }
  std::printf("%s\n", expected ? "as expected" : "NOT as expected");
  return expected ? 0 : 1;
}

}  // namespace
}  // namespace contact_estimation

int main(int argc, char** argv) {
  contact_estimation::Flags flags;
  std::string error;
  if (!contact_estimation::ParseFlags(argc, argv, &flags, &error)) {
    std::fprintf(stderr, "contact_estimation: %s\n", error.c_str());
    return 2;
  }
  return contact_estimation::Run(flags);
}
