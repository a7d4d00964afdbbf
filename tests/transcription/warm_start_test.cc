// Initial guesses: a result.json read back as a warm start reproduces the
// trajectory (or resamples it to another grid); malformed files and NaN are
// rejected naming the field; --seed perturbations are reproducible; the
// trapezoidal positive-work cost has correct Jacobians.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "ceres/gradient_checker.h"
#include "ceres/manifold.h"
#include "ceres_gait/homotopy/homotopy_solver.h"
#include "ceres_gait/io/result_reader.h"
#include "ceres_gait/io/result_writer.h"
#include "ceres_gait/models/hopper1d.h"
#include "ceres_gait/residuals/trapezoidal_positive_work_cost.h"
#include "ceres_gait/transcription/builtin_problems.h"
#include "ceres_gait/transcription/gait_problem.h"
#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

namespace fs = std::filesystem;

std::unique_ptr<GaitProblem> Build(const std::string& name,
                                   int seed,
                                   const Trajectory* guess = nullptr) {
  ProblemSpec spec;
  std::string error;
  EXPECT_TRUE(LoadProblem(name, &spec, &error)) << error;
  spec.seed = seed;
  std::unique_ptr<GaitProblem> problem;
  EXPECT_TRUE(BuildGaitProblem(spec, guess, &problem, &error)) << error;
  return problem;
}

class WarmStartTest : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = fs::temp_directory_path() /
                 ("ceres_gait_warm_start_" + std::to_string(getpid()));
    fs::remove_all(directory_);
    problem_ = Build("hopper_hop", 0);
    HomotopySummary summary;
    SolveHomotopy(problem_->spec().homotopy, problem_.get(), &summary);
    ASSERT_TRUE(summary.IsSolutionUsable()) << summary.FullReport();
    std::string error;
    ASSERT_TRUE(WriteResult(*problem_, summary, directory_.string(), &error))
        << error;
  }
  void TearDown() override { fs::remove_all(directory_); }

  fs::path directory_;
  std::unique_ptr<GaitProblem> problem_;
};

TEST_F(WarmStartTest, ReadsBackTheSameTrajectory) {
  Trajectory guess;
  std::string error;
  ASSERT_TRUE(ReadInitialGuess(
      directory_.string(), problem_->model(), 40, &guess, &error))
      << error;
  const Trajectory& solved = problem_->trajectory();
  EXPECT_NEAR(guess.h_value(), solved.h_value(), 1e-15);
  for (int k = 0; k < 40; ++k) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(guess.q(k)[i], solved.q(k)[i], 1e-12);
      EXPECT_NEAR(guess.qd(k)[i], solved.qd(k)[i], 1e-12);
    }
    // Row 0 of a periodic result repeats the last interval's inputs.
    const int input_knot = k == 0 ? 39 : k;
    EXPECT_NEAR(guess.lambda(k)[0], solved.lambda(input_knot)[0], 1e-12);
    EXPECT_NEAR(guess.tau(k)[0], solved.tau(input_knot)[0], 1e-12);
  }
  // A warm start from its own solution is usable again. The homotopy starts
  // over at the initial relaxation, so it may settle in a neighbouring local
  // minimum (measured: 0.1470 from 0.1486); it stays within 2 %.
  std::unique_ptr<GaitProblem> again = Build("hopper_hop", 0, &guess);
  HomotopySummary summary;
  SolveHomotopy(again->spec().homotopy, again.get(), &summary);
  EXPECT_TRUE(summary.IsSolutionUsable());
  EXPECT_NEAR(
      again->Objective(), problem_->Objective(), 0.02 * problem_->Objective());
}

TEST_F(WarmStartTest, ResamplesToAnotherGrid) {
  Trajectory guess;
  std::string error;
  ASSERT_TRUE(ReadInitialGuess(
      directory_.string(), problem_->model(), 79, &guess, &error))
      << error;
  const Trajectory& solved = problem_->trajectory();
  // Same duration on twice the intervals: even knots are the old knots, odd
  // knots their midpoints.
  EXPECT_NEAR(guess.h_value(), solved.h_value() / 2, 1e-15);
  for (int k = 0; k < 40; ++k) {
    EXPECT_NEAR(guess.q(2 * k)[0], solved.q(k)[0], 1e-12);
  }
  for (int k = 0; k + 1 < 40; ++k) {
    EXPECT_NEAR(guess.q(2 * k + 1)[1],
                0.5 * (solved.q(k)[1] + solved.q(k + 1)[1]),
                1e-12);
  }
}

TEST_F(WarmStartTest, RejectsNaNAndMalformedFiles) {
  const std::string path = (directory_ / "result.json").string();
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)),
                   std::istreambuf_iterator<char>());
  Trajectory guess;
  std::string error;
  // A null where a number belongs (NaN is written as null in result.json).
  const std::string marker = "\"q\": [";
  std::string broken = text;
  const size_t at = broken.find("\"trajectory\"");
  ASSERT_NE(at, std::string::npos);
  const size_t q = broken.find(marker, at);
  ASSERT_NE(q, std::string::npos);
  const size_t first_number = broken.find_first_of("-0123456789", q);
  const size_t end = broken.find_first_of(",]", first_number);
  broken.replace(first_number, end - first_number, "null");
  const std::string broken_path = (directory_ / "nan.json").string();
  std::ofstream(broken_path) << broken;
  EXPECT_FALSE(
      ReadInitialGuess(broken_path, problem_->model(), 40, &guess, &error));
  EXPECT_NE(error.find("trajectory.q[0][0]"), std::string::npos) << error;
  EXPECT_NE(error.find("finite"), std::string::npos) << error;

  const std::string truncated_path = (directory_ / "truncated.json").string();
  std::ofstream(truncated_path) << text.substr(0, text.size() / 2);
  EXPECT_FALSE(
      ReadInitialGuess(truncated_path, problem_->model(), 40, &guess, &error));
  EXPECT_NE(error.find("truncated.json"), std::string::npos) << error;

  ModelDescription other = problem_->model();
  other.name = "another_model";
  EXPECT_FALSE(
      ReadInitialGuess(directory_.string(), other, 40, &guess, &error));
  EXPECT_NE(error.find("model"), std::string::npos) << error;

  EXPECT_FALSE(ReadInitialGuess((directory_ / "missing").string(),
                                problem_->model(),
                                40,
                                &guess,
                                &error));
  EXPECT_NE(error.find("cannot be read"), std::string::npos) << error;
}

TEST(SeedPerturbation, IsReproducibleAndBounded) {
  const auto a = Build("hopper_hop", 3);
  const auto b = Build("hopper_hop", 3);
  const auto c = Build("hopper_hop", 4);
  const auto plain = Build("hopper_hop", 0);
  double differs = 0.0;
  for (int k = 0; k < 40; ++k) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(a->trajectory().q(k)[i], b->trajectory().q(k)[i]);
      const double offset =
          a->trajectory().q(k)[i] - plain->trajectory().q(k)[i];
      EXPECT_LE(std::abs(offset), a->spec().seed_perturbation + 1e-15);
      differs = std::max(
          differs, std::abs(a->trajectory().q(k)[i] - c->trajectory().q(k)[i]));
    }
  }
  EXPECT_GT(differs, 1e-3);
}

TEST(TrapezoidalPositiveWorkCost, JacobiansAndValue) {
  double delta = 1e-3;
  std::unique_ptr<ceres::CostFunction> cost(
      TrapezoidalPositiveWorkCost<Hopper1D>::Create(0, 2.0, &delta, 1e-10));
  // q'_k, q'_{k+1}, tau, h: motor velocity 0.3 -> -0.2 under tau = 1.5.
  std::vector<double> qd0 = {0.1, -0.2, 0.3}, qd1 = {0.0, 0.4, -0.2},
                      tau = {1.5}, h = {0.05};
  double* blocks[] = {qd0.data(), qd1.data(), tau.data(), h.data()};
  double residual = 0.0;
  ASSERT_TRUE(cost->Evaluate(blocks, &residual, nullptr));
  // 1/2 r^2 = w h/2 (softplus(0.45) + softplus(-0.3)) + eta/2.
  const auto softplus = [delta](double x) {
    return std::max(x, 0.0) +
           delta * std::log1p(std::exp(-std::abs(x) / delta));
  };
  EXPECT_NEAR(0.5 * residual * residual,
              2.0 * 0.025 * (softplus(0.45) + softplus(-0.3)) + 0.5e-10,
              1e-14);
  std::vector<const ceres::Manifold*>* manifolds = nullptr;
  // Ridders' first step is 1e-2 |x| by default, too coarse for a softplus of
  // width delta = 1e-3.
  ceres::NumericDiffOptions numeric_diff_options;
  numeric_diff_options.ridders_relative_initial_step_size = 1e-4;
  ceres::GradientChecker checker(cost.get(), manifolds, numeric_diff_options);
  ceres::GradientChecker::ProbeResults results;
  EXPECT_TRUE(checker.Probe(blocks, 1e-6, &results)) << results.error_log;
  // h <= 0 is no time grid: the evaluation fails instead of returning NaN.
  h[0] = -0.01;
  EXPECT_FALSE(cost->Evaluate(blocks, &residual, nullptr));
}

}  // namespace
}  // namespace ceres_gait
