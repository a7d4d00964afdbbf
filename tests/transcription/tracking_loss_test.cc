// Loss functions reach Ceres through the problem file: a tracking problem
// with one gross outlier (tests/data/flight_tracking.json) is solved under
// the trivial and the Cauchy loss on its tracking group.
//
// Oracle, independent of the solver: in flight with the leg at rest the
// backward-Euler grid gives y_k = y0 + v0 k h - h^2 k (k + 1) / 2 exactly
// (v_k = v0 - k h, y_{k+1} = y_k + h v_{k+1}), so under the trivial loss the
// fitted (y0, v0) is the ordinary least-squares line through the six
// measurements after that known curvature is removed, and without the
// outlier the data (y = 2 - t^2 / 2) fit with y0 = 2 and v0 = h / 2.
#include <string>
#include <vector>

#include "ceres_gait/homotopy/homotopy_solver.h"
#include "ceres_gait/transcription/gait_problem.h"
#include "ceres_gait/transcription/problem_spec.h"
#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

const std::string kProblemFile =
    std::string(CERES_GAIT_SOURCE_DIR) + "/tests/data/flight_tracking.json";

struct Fit {
  double y0 = 0.0;
  double v0 = 0.0;
};

Fit SolveWithTrackingLoss(const ProblemSpec& file_spec,
                          const LossSpec* loss,
                          HomotopySummary* solved = nullptr) {
  ProblemSpec spec = file_spec;
  if (loss != nullptr) spec.losses[ResidualGroup::kTracking] = *loss;
  std::unique_ptr<GaitProblem> problem;
  std::string error;
  EXPECT_TRUE(BuildGaitProblem(spec, nullptr, &problem, &error)) << error;
  if (problem == nullptr) return {};
  HomotopySummary summary;
  SolveHomotopy(spec.homotopy, problem.get(), &summary);
  EXPECT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();
  if (solved != nullptr) *solved = summary;
  return {problem->trajectory().q(0)[0], problem->trajectory().qd(0)[0]};
}

// Ordinary least squares of z_k + h^2 k (k + 1) / 2 = y0 + v0 (k h).
Fit LeastSquaresLine(const ProblemSpec& spec) {
  double n = 0, st = 0, stt = 0, sz = 0, stz = 0;
  for (const CoordinateMeasurementSpec& m : spec.tracking) {
    const double t = m.knot * spec.h;
    const double z = m.value + spec.h * spec.h * m.knot * (m.knot + 1) / 2.0;
    n += 1;
    st += t;
    stt += t * t;
    sz += z;
    stz += t * z;
  }
  const double v0 = (n * stz - st * sz) / (n * stt - st * st);
  return {(sz - v0 * st) / n, v0};
}

class TrackingLossTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(ReadProblemSpecFile(kProblemFile, &spec_, &error)) << error;
    ASSERT_EQ(spec_.tracking.size(), 6u);
    ASSERT_TRUE(spec_.losses.empty());
  }
  ProblemSpec spec_;
};

TEST_F(TrackingLossTest, TrivialLossIsLeastSquaresAndCauchyRejectsTheOutlier) {
  const Fit plain = SolveWithTrackingLoss(spec_, nullptr);
  const Fit line = LeastSquaresLine(spec_);
  EXPECT_NEAR(plain.y0, line.y0, 1e-6);
  EXPECT_NEAR(plain.v0, line.v0, 1e-5);
  // The outlier (+0.5 at knot 8) pulls the least-squares start up by ~0.12.
  EXPECT_GT(plain.y0 - 2.0, 0.05);

  const LossSpec cauchy{"cauchy", 2.0};
  const Fit robust = SolveWithTrackingLoss(spec_, &cauchy);
  EXPECT_NEAR(robust.y0, 2.0, 2e-3);
  EXPECT_NEAR(robust.v0, 0.5 * spec_.h, 2e-3);
  EXPECT_GT(std::abs(robust.y0 - plain.y0), 0.05);

  // An explicit trivial loss is no loss: the same solution to round-off.
  const LossSpec trivial{"trivial", 1.0};
  const Fit restored = SolveWithTrackingLoss(spec_, &trivial);
  EXPECT_NEAR(restored.y0, plain.y0, 1e-12);
  EXPECT_NEAR(restored.v0, plain.v0, 1e-12);
}

TEST_F(TrackingLossTest, ALossOnAnotherGroupLeavesTheTrackingFitAlone) {
  // The dynamics are satisfied exactly at the solution, so a robust loss on
  // them (scale far above the converged residuals) changes nothing visible.
  // The interior point treats constraints as hard and cannot take a loss on
  // one: that solve falls back to the augmented Lagrangian and says why.
  HomotopySummary plain_summary, loss_summary;
  const Fit plain = SolveWithTrackingLoss(spec_, nullptr, &plain_summary);
  EXPECT_EQ(plain_summary.method, "interior_point");
  ProblemSpec spec = spec_;
  spec.losses[ResidualGroup::kDynamics] = LossSpec{"huber", 10.0};
  const Fit fit = SolveWithTrackingLoss(spec, nullptr, &loss_summary);
  EXPECT_NEAR(fit.y0, plain.y0, 1e-6);
  EXPECT_EQ(loss_summary.method, "augmented_lagrangian");
  EXPECT_NE(loss_summary.method_fallback.find("loss"), std::string::npos)
      << loss_summary.method_fallback;
  EXPECT_NE(loss_summary.FullReport().find("interior point not used"),
            std::string::npos);
}

TEST(TrackingSpecTest, RoundTripsAndNamesBadFields) {
  ProblemSpec spec;
  std::string error;
  ASSERT_TRUE(ReadProblemSpecFile(kProblemFile, &spec, &error)) << error;
  spec.losses[ResidualGroup::kTracking] = LossSpec{"tukey", 3.0};
  ProblemSpec again;
  ASSERT_TRUE(ParseProblemSpec(ProblemSpecToJson(spec), "x", &again, &error))
      << error;
  ASSERT_EQ(again.tracking.size(), spec.tracking.size());
  EXPECT_EQ(again.tracking[2].knot, 8);
  EXPECT_EQ(again.tracking[2].value, 2.42);
  EXPECT_TRUE(LossOf(again.losses, ResidualGroup::kTracking) ==
              (LossSpec{"tukey", 3.0}));
  EXPECT_TRUE(LossOf(again.losses, ResidualGroup::kContact).IsTrivial());

  const std::string base =
      R"({"name": "x", "model": {"name": "hopper1d"},
          "time": {"h": 0.1, "knots": 5}, )";
  const auto fails_naming = [&](const std::string& tail,
                                const std::string& field) {
    ProblemSpec parsed;
    std::string why;
    EXPECT_FALSE(ParseProblemSpec(base + tail + "}", "f.json", &parsed, &why))
        << tail;
    EXPECT_NE(why.find(field), std::string::npos) << why;
  };
  fails_naming(R"("losses": {"gravity": {"name": "huber"}})", "losses.gravity");
  fails_naming(R"("losses": {"tracking": {"name": "l7"}})", "losses.tracking");
  fails_naming(R"("losses": {"tracking": {"name": "huber", "scale": -1}})",
               "losses.tracking");
  fails_naming(R"("losses": {"tracking": {"scale": 1}})",
               "losses.tracking.name");
  fails_naming(R"("tracking": [{"coordinate": "z", "knot": 1, "value": 0}])",
               "tracking[0].coordinate");
  fails_naming(R"("tracking": [{"coordinate": "y", "knot": 5, "value": 0}])",
               "tracking[0].knot");
  fails_naming(
      R"("tracking": [{"coordinate": "y", "knot": 1, "value": 0, "sigma": 0}])",
      "tracking[0].sigma");
  fails_naming(R"("tracking": [{"coordinate": "y", "knot": 1}])",
               "tracking[0].value");
}

TEST(TrackingSpecTest, AGridTooShortForAMeasurementIsAnError) {
  ProblemSpec spec;
  std::string error;
  ASSERT_TRUE(ReadProblemSpecFile(kProblemFile, &spec, &error)) << error;
  ASSERT_TRUE(SetTimeStep(0.1, &spec, &error)) << error;  // 11 knots
  std::unique_ptr<GaitProblem> problem;
  EXPECT_FALSE(BuildGaitProblem(spec, nullptr, &problem, &error));
  EXPECT_NE(error.find("tracking["), std::string::npos) << error;
}

}  // namespace
}  // namespace ceres_gait
