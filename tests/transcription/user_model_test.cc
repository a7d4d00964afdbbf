// A user's own model type used with the public residual API, without
// touching the library: a point mass on the ground with a decoupled motor
// rotor, defined here with the model functions of docs/embedding.md, "User
// models".
//
//   q = (y, u): height of the point mass, rotor angle; tau = rotor torque
//   M = diag(m, j),  f = (-m g, tau),  phi_y = y - r,  J = (1, 0)
//
// M^-1 J^T = (1/m, 0): u' is continuous through impacts and y' is not. Its
// drop onto the ground has a closed form on the backward-Euler grid (flight:
// y_k = y0 - g h^2 k (k + 1) / 2; after the plastic impact: y = r, y' = 0,
// lambda = m g), the oracle of the end-to-end test.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "ceres/ceres.h"
#include "ceres_gait/ceres_gait.h"
#include "gtest/gtest.h"
#include "tests/gradient_check.h"

namespace ceres_gait {
namespace {

struct PointMassParameters {
  double m = 1.0;   // mass
  double j = 0.1;   // rotor inertia
  double r = 0.05;  // contact radius
  double g = 1.0;   // gravity
};

class PointMassWithRotor {
 public:
  static constexpr int kNumCoordinates = 2;
  static constexpr int kNumInputs = 1;
  static constexpr int kNumContacts = 1;
  static constexpr int kNumContactForces = 1;
  using Parameters = PointMassParameters;

  static int NormalForceIndex(int /*contact*/) { return 0; }
  static int TangentialForceIndex(int /*contact*/) { return -1; }
  static std::array<int, kNumInputs> MotorCoordinates() { return {1}; }

  explicit PointMassWithRotor(const Parameters& p = Parameters()) : p_(p) {}
  const Parameters& parameters() const { return p_; }

  Vec<double, 2> SampleConfiguration(const std::array<double, 2>& unit) const {
    return Vec<double, 2>(1.0 + 0.5 * unit[0], unit[1]);
  }

  template <typename T>
  Mat<T, 2, 2> MassMatrix(const Vec<T, 2>& /*q*/) const {
    Mat<T, 2, 2> mass;
    mass << T(p_.m), T(0.0), T(0.0), T(p_.j);
    return mass;
  }
  template <typename T>
  Vec<T, 2> GeneralizedForces(const Vec<T, 2>& /*q*/,
                              const Vec<T, 2>& /*qd*/,
                              const Vec<T, 1>& tau) const {
    return Vec<T, 2>(T(-p_.m * p_.g), tau[0]);
  }
  template <typename T>
  Vec<T, 1> ContactGaps(const Vec<T, 2>& q) const {
    return Vec<T, 1>(q[0] - T(p_.r));
  }
  template <typename T>
  Mat<T, 1, 2> ContactJacobian(const Vec<T, 2>& /*q*/) const {
    Mat<T, 1, 2> jacobian;
    jacobian << T(1.0), T(0.0);
    return jacobian;
  }

 private:
  Parameters p_;
};

TEST(UserModelTest, ContinuousCoordinatesAreDetected) {
  const std::array<bool, 2> continuous =
      DetectContinuousCoordinates(PointMassWithRotor());
  EXPECT_FALSE(continuous[0]);
  EXPECT_TRUE(continuous[1]);
}

TEST(UserModelTest, FactoryResidualsHaveCorrectJacobians) {
  const PointMassWithRotor model;
  const Blocks interval = {{0.8, 0.3},
                           {-0.4, 1.2},
                           {0.77, 0.35},
                           {-0.45, 1.1},
                           {0.6},
                           {0.2},
                           {0.05}};
  const ceres::NumericDiffOptions ridders = RiddersOptions(1e-3);
  for (Scheme scheme : {Scheme::kBackwardEuler, Scheme::kPartialTrapezoid}) {
    std::unique_ptr<ceres::CostFunction> dynamics(
        CreateDynamicsResidual(model, scheme));
    EXPECT_TRUE(JacobiansCorrect(*dynamics, interval, ridders))
        << ToString(scheme);
  }
  const double relaxation = 1e-3;
  std::unique_ptr<ceres::CostFunction> contact(
      CreateContactResidual(model, &relaxation, 0.05));
  EXPECT_TRUE(JacobiansCorrect(*contact, {{0.06, 0.3}, {0.4}}, ridders));
  const double smoothing = 1e-2;
  std::unique_ptr<ceres::CostFunction> work(
      CreatePositiveWorkResidual<PointMassWithRotor>(
          WorkQuadrature::kDisplacement, 0, 1.0, &smoothing));
  EXPECT_TRUE(JacobiansCorrect(*work,
                               {{0.8, 0.3}, {0.77, 0.35}, {0.6}},
                               RiddersOptions(1e-3 * smoothing)));
  std::unique_ptr<ceres::CostFunction> measurement(
      CreateCoordinateMeasurementResidual<PointMassWithRotor>(0, 0.7, 0.01));
  EXPECT_TRUE(JacobiansCorrect(*measurement, {{0.8, 0.3}}, ridders));
}

// Dropped from y0 = 0.3 at rest onto the ground: AddTrajectoryBlocks builds
// the motion model, the caller fixes the initial state, the inputs and h, and
// drives the relaxation down between ceres::Solve calls.
TEST(UserModelTest, DropLandsAsTheBackwardEulerClosedFormSays) {
  const PointMassWithRotor model;
  const int num_knots = 41;
  const double h = 0.025, y0 = 0.3;
  Trajectory trajectory(num_knots, 2, 1, 1);
  *trajectory.h() = h;
  for (int k = 0; k < num_knots; ++k) {
    trajectory.q(k)[0] = y0;
    trajectory.q(k)[1] = trajectory.qd(k)[0] = trajectory.qd(k)[1] = 0.0;
    trajectory.tau(k)[0] = trajectory.lambda(k)[0] = 0.0;
  }
  double relaxation = 1e-2;
  ceres::Problem problem;
  TrajectoryBlocksOptions<PointMassWithRotor> options;
  options.scheme = Scheme::kBackwardEuler;
  options.relaxation = &relaxation;
  TrajectoryBlocks blocks;
  AddTrajectoryBlocks(model, options, &trajectory, &problem, &blocks);
  EXPECT_EQ(blocks.dynamics.size(), static_cast<size_t>(num_knots - 1));
  EXPECT_EQ(blocks.contact.size(), static_cast<size_t>(num_knots));
  EXPECT_TRUE(blocks.friction.empty());  // the model has no friction
  problem.SetParameterBlockConstant(trajectory.q(0));
  problem.SetParameterBlockConstant(trajectory.qd(0));
  problem.SetParameterBlockConstant(trajectory.h());
  for (int k = 1; k < num_knots; ++k) {
    problem.SetParameterBlockConstant(trajectory.tau(k));
  }

  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = 200;
  solver.function_tolerance = 1e-14;
  solver.gradient_tolerance = 1e-14;
  solver.parameter_tolerance = 1e-14;
  for (; relaxation >= 1e-10; relaxation *= 0.1) {
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
    ASSERT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();
  }

  // Flight until the first knot whose closed-form height is below r.
  int touchdown = 0;
  while (y0 - h * h * touchdown * (touchdown + 1) / 2.0 > model.parameters().r)
    ++touchdown;
  ASSERT_GT(touchdown, 20);
  ASSERT_LT(touchdown, num_knots - 5);
  for (int k = 0; k < touchdown; ++k) {
    EXPECT_NEAR(trajectory.q(k)[0], y0 - h * h * k * (k + 1) / 2.0, 1e-6) << k;
    EXPECT_NEAR(trajectory.lambda(k)[0], 0.0, 1e-4) << k;
  }
  // Knot `touchdown` lands (y = r, reached with the velocity that closes the
  // gap); the next one stops it (y' = 0, the impulse); then it rests.
  for (int k = touchdown; k < num_knots; ++k) {
    EXPECT_NEAR(trajectory.q(k)[0], model.parameters().r, 1e-6) << k;
  }
  EXPECT_NEAR(trajectory.qd(touchdown)[0],
              (model.parameters().r - trajectory.q(touchdown - 1)[0]) / h,
              1e-4);
  for (int k = touchdown + 1; k < num_knots; ++k) {
    EXPECT_NEAR(trajectory.qd(k)[0], 0.0, 1e-4) << k;
  }
  for (int k = touchdown + 2; k < num_knots; ++k) {
    EXPECT_NEAR(trajectory.lambda(k)[0], 1.0, 1e-4) << k;  // m g
  }
}

}  // namespace
}  // namespace ceres_gait
