// The event-driven hybrid simulation and its parts:
//   - against the exact event solution of the passive hopper
//     (ceres_gait/analysis/passive_hopper_analytic.h): every event time to 1e-8
//     and the state between events;
//   - energy conservation of the undamped, unactuated biped in flight;
//   - held contacts: no events, a fall through the ground and a stance foot
//     that pulls;
//   - the contact-constrained dynamics satisfy M q'' = f + J_C^T lambda and
//     J_C q'' + J_C' q' = 0, with the biped's J' q' checked against a
//     central difference of its contact Jacobian;
//   - the impact map: J_C q'+ = 0, M (q'+ - q'-) in the range of J_C^T,
//     kinetic energy lost, the continuous coordinates unchanged, and the
//     hopper's closed form (y' continuous, l'+ = y'-);
//   - gradients through the Runge-Kutta integrator of the constrained
//     dynamics (ceres::GradientChecker on an autodiffed flow map).
#include "ceres_gait/shooting/hybrid_simulation.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>

#include "ceres/autodiff_cost_function.h"
#include "ceres_gait/analysis/passive_hopper_analytic.h"
#include "ceres_gait/models/contact_dynamics.h"
#include "ceres_gait/models/continuous_coordinates.h"
#include "ceres_gait/models/hopper1d.h"
#include "ceres_gait/models/planar_biped.h"
#include "ceres_gait/numerics/runge_kutta.h"
#include "gtest/gtest.h"
#include "tests/gradient_check.h"

namespace ceres_gait {
namespace {

Hopper1DParameters PassiveParameters() {
  Hopper1DParameters p;
  p.zeta_l = 0.0;
  return p;
}

// The motor held by its torque: tau = the SEA force, so u_l'' = 0.
FeedbackLaw<Hopper1D> HoldMotor(const Hopper1D& hopper) {
  return [hopper](double, const Vec<double, 3>& q, const Vec<double, 3>& qd) {
    const Hopper1DParameters& p = hopper.parameters();
    return Vec<double, 1>(p.k_l * (p.l0 + q[2] - q[1]) +
                          p.LegDamping() * (qd[2] - qd[1]));
  };
}

TEST(HybridSimulationTest, PassiveHopperEventTimesMatchTheExactSolution) {
  for (double y0 : {1.3, 1.6}) {
    const Hopper1D hopper(PassiveParameters());
    PassiveHopperAnalytic exact;
    std::string error;
    ASSERT_TRUE(PassiveHopperAnalytic::Create(
        hopper.parameters(), y0, 6.0, &exact, &error))
        << error;
    HybridSimulationOptions options;
    options.relative_tolerance = 1e-12;
    options.absolute_tolerance = 1e-13;
    HybridSimulationResult<Hopper1D> simulated;
    ASSERT_TRUE(SimulateHybrid(hopper,
                               Vec<double, 3>(y0, 1.0, 0.0),
                               Vec<double, 3>::Zero(),
                               0u,
                               HoldMotor(hopper),
                               6.0,
                               options,
                               &simulated))
        << simulated.message;
    ASSERT_EQ(simulated.events.size(), exact.events().size()) << y0;
    ASSERT_GE(exact.events().size(), 4u);
    double worst = 0.0;
    for (size_t i = 0; i < exact.events().size(); ++i) {
      const bool touchdown =
          exact.events()[i].kind == PassiveHopperEvent::Kind::kTouchdown;
      EXPECT_EQ(simulated.events[i].kind == HybridEvent::Kind::kTouchdown,
                touchdown)
          << i;
      worst = std::max(worst,
                       std::abs(simulated.events[i].t - exact.events()[i].t));
    }
    EXPECT_LE(worst, 1e-8) << "y0 = " << y0;
    std::printf(
        "y0 = %.1f: %zu events, worst event-time error %.2e, %d steps\n",
        y0,
        exact.events().size(),
        worst,
        simulated.num_steps);
    // The state at the samples, away from events.
    for (size_t i = 0; i < simulated.t.size(); i += 7) {
      const double t = simulated.t[i];
      bool near_event = false;
      for (const auto& event : exact.events()) {
        near_event |= std::abs(event.t - t) < 1e-6;
      }
      if (near_event) continue;
      const PassiveHopperState state = exact.StateAt(t);
      EXPECT_NEAR(simulated.q[i][0], state.y, 1e-8) << t;
      EXPECT_NEAR(simulated.q[i][1], state.l, 1e-8) << t;
      EXPECT_NEAR(simulated.qd[i][0], state.yd, 1e-7) << t;
      EXPECT_NEAR(simulated.q[i][2], 0.0, 1e-12) << t;
    }
  }
}

// HybridSimulationOptions::hold_contacts: a fall that goes on through the
// ground (y = y0 - t^2 / 2, the foot's gap negative, no event), and a stance
// whose closed foot stays on the ground while the extending leg pulls on it
// (a negative normal force where events would lift it off).
TEST(HybridSimulationTest, HeldContactsIgnoreTheEvents) {
  const Hopper1D hopper(PassiveParameters());
  const double r_foot = hopper.parameters().r_foot;
  HybridSimulationOptions held;
  held.hold_contacts = true;
  HybridSimulationResult<Hopper1D> fall, stance, with_events;
  const auto simulate = [&](const Vec<double, 3>& q0,
                            const Vec<double, 3>& qd0,
                            unsigned closed,
                            double duration,
                            const HybridSimulationOptions& options,
                            HybridSimulationResult<Hopper1D>* result) {
    return SimulateHybrid(
        hopper, q0, qd0, closed, HoldMotor(hopper), duration, options, result);
  };
  const Vec<double, 3> apex(1.3, 1.0, 0.0);
  ASSERT_TRUE(simulate(apex, Vec<double, 3>::Zero(), 0u, 1.2, held, &fall))
      << fall.message;
  EXPECT_TRUE(fall.events.empty());
  for (size_t i = 0; i < fall.t.size(); ++i) {
    EXPECT_NEAR(fall.q[i][0], 1.3 - 0.5 * fall.t[i] * fall.t[i], 1e-9);
    EXPECT_NEAR(fall.q[i][1], 1.0, 1e-9);
    EXPECT_EQ(fall.closed[i], 0u);
  }
  EXPECT_NEAR(hopper.ContactGaps(fall.q.back())[0], 0.3 - 0.72 - r_foot, 1e-9);
  ASSERT_TRUE(simulate(apex,
                       Vec<double, 3>::Zero(),
                       0u,
                       1.2,
                       HybridSimulationOptions(),
                       &with_events));
  ASSERT_FALSE(with_events.events.empty());
  EXPECT_NEAR(with_events.events[0].t, std::sqrt(2.0 * (0.3 - r_foot)), 1e-8);

  // Foot on the ground, body and leg rising at 1: the leg stretches its
  // spring, which pulls the foot up.
  const Vec<double, 3> down(1.0 + r_foot, 1.0, 0.0);
  const Vec<double, 3> rising(1.0, 1.0, 0.0);
  ASSERT_TRUE(simulate(down, rising, 1u, 0.5, held, &stance)) << stance.message;
  EXPECT_TRUE(stance.events.empty());
  double lowest_force = 0.0;
  for (size_t i = 0; i < stance.t.size(); ++i) {
    EXPECT_NEAR(hopper.ContactGaps(stance.q[i])[0], 0.0, 1e-9);
    EXPECT_EQ(stance.closed[i], 1u);
    const auto lambda =
        ConstrainedDynamics(
            hopper,
            stance.q[i],
            stance.qd[i],
            HoldMotor(hopper)(stance.t[i], stance.q[i], stance.qd[i]),
            1u)
            .lambda;
    lowest_force =
        std::min(lowest_force, lambda[Hopper1D::NormalForceIndex(0)]);
  }
  EXPECT_LT(lowest_force, -0.1);
  ASSERT_TRUE(
      simulate(down, rising, 1u, 0.5, HybridSimulationOptions(), &with_events));
  ASSERT_FALSE(with_events.events.empty());
  EXPECT_EQ(with_events.events[0].kind, HybridEvent::Kind::kLiftoff);
}

TEST(HybridSimulationTest, UndampedBipedConservesEnergyInFlight) {
  PlanarBipedParameters p;
  p.zeta_l = 0.0;
  p.zeta_alpha = 0.0;
  const PlanarBiped biped(p);
  Vec<double, 11> q = biped.NominalConfiguration();
  q[PlanarBiped::kY] = 5.0;
  q[PlanarBiped::AlphaIndex(0)] = 0.3;
  q[PlanarBiped::AlphaIndex(1)] = -0.2;
  q[PlanarBiped::LengthIndex(0)] = 0.9;
  Vec<double, 11> qd = Vec<double, 11>::Zero();
  qd[PlanarBiped::kX] = 0.5;
  qd[PlanarBiped::kPhi] = 0.4;
  qd[PlanarBiped::AlphaIndex(1)] = -1.0;
  const FeedbackLaw<PlanarBiped> no_torque =
      [](double, const Vec<double, 11>&, const Vec<double, 11>&) {
        return Vec<double, 4>::Zero();
      };
  HybridSimulationResult<PlanarBiped> simulated;
  ASSERT_TRUE(SimulateHybrid(
      biped, q, qd, 0u, no_torque, 2.0, HybridSimulationOptions(), &simulated))
      << simulated.message;
  EXPECT_TRUE(simulated.events.empty());
  const double energy0 = biped.KineticEnergy(q, qd) + biped.PotentialEnergy(q);
  double drift = 0.0;
  for (size_t i = 0; i < simulated.t.size(); ++i) {
    const double energy = biped.KineticEnergy(simulated.q[i], simulated.qd[i]) +
                          biped.PotentialEnergy(simulated.q[i]);
    drift = std::max(drift, std::abs(energy - energy0));
  }
  EXPECT_LT(drift, 1e-8 * std::abs(energy0));
  std::printf("biped flight: energy %.6f, worst drift %.2e over %d steps\n",
              energy0,
              drift,
              simulated.num_steps);
  EXPECT_GT(simulated.num_steps, 10);
}

Vec<double, 11> RandomBipedState(std::mt19937* rng, double scale) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Vec<double, 11> v;
  for (int i = 0; i < 11; ++i) v[i] = scale * unit(*rng);
  return v;
}

TEST(ContactDynamicsTest, BipedBiasIsTheDerivativeOfTheJacobian) {
  const PlanarBiped biped;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    const Vec<double, 11> q =
        biped.NominalConfiguration() + RandomBipedState(&rng, 0.3);
    const Vec<double, 11> qd = RandomBipedState(&rng, 1.0);
    const double s = 1e-5;
    const Vec<double, 4> numeric =
        (biped.ContactJacobian(Vec<double, 11>(q + s * qd)) -
         biped.ContactJacobian(Vec<double, 11>(q - s * qd))) *
        qd / (2 * s);
    EXPECT_LT((biped.ContactAccelerationBias(q, qd) - numeric).norm(), 1e-8);
  }
}

TEST(ContactDynamicsTest, ConstrainedDynamicsSatisfyBothEquations) {
  const PlanarBiped biped;
  std::mt19937 rng(11);
  for (unsigned closed : {1u, 2u, 3u}) {
    const Vec<double, 11> q =
        biped.NominalConfiguration() + RandomBipedState(&rng, 0.2);
    const Vec<double, 11> qd = RandomBipedState(&rng, 0.5);
    const Vec<double, 4> tau(0.3, -0.2, 0.1, 0.4);
    const auto result = ConstrainedDynamics(biped, q, qd, tau, closed);
    const Mat<double, 4, 11> jacobian = biped.ContactJacobian(q);
    const Vec<double, 11> balance = biped.MassMatrix(q) * result.acceleration -
                                    biped.GeneralizedForces(q, qd, tau) -
                                    jacobian.transpose() * result.lambda;
    EXPECT_LT(balance.norm(), 1e-10) << closed;
    const Vec<double, 4> contact_acceleration =
        jacobian * result.acceleration + biped.ContactAccelerationBias(q, qd);
    for (int foot = 0; foot < 2; ++foot) {
      for (int row : {PlanarBiped::NormalForceIndex(foot),
                      PlanarBiped::TangentialForceIndex(foot)}) {
        if (closed >> foot & 1u) {
          EXPECT_NEAR(contact_acceleration[row], 0.0, 1e-10) << closed;
        } else {
          EXPECT_EQ(result.lambda[row], 0.0) << closed;
        }
      }
    }
  }
}

TEST(ContactDynamicsTest, ImpactMapIsPlastic) {
  // Hopper: closed form l'+ = y'-, y' and u_l' continuous.
  const Hopper1D hopper;
  const auto [hopper_after, hopper_impulse] =
      ImpactMap(hopper,
                Vec<double, 3>(1.1, 1.05, 0.0),
                Vec<double, 3>(-0.8, 0.3, 0.2),
                1u);
  EXPECT_NEAR(hopper_after[0], -0.8, 1e-14);
  EXPECT_NEAR(hopper_after[1], -0.8, 1e-14);
  EXPECT_NEAR(hopper_after[2], 0.2, 1e-14);
  // Lambda = m3 (l'- - l'+) with M^-1 J^T = (0, -1/m3, 0).
  EXPECT_NEAR(hopper_impulse[0], 0.05 * (0.3 + 0.8), 1e-14);
  // Biped, one and both feet.
  const PlanarBiped biped;
  const std::array<bool, 11> continuous = DetectContinuousCoordinates(biped);
  std::mt19937 rng(3);
  for (unsigned closed : {1u, 2u, 3u}) {
    const Vec<double, 11> q =
        biped.NominalConfiguration() + RandomBipedState(&rng, 0.2);
    const Vec<double, 11> before = RandomBipedState(&rng, 1.0);
    const auto [after, impulse] = ImpactMap(biped, q, before, closed);
    const Mat<double, 4, 11> jacobian = biped.ContactJacobian(q);
    const Vec<double, 4> contact_velocity = jacobian * after;
    const Vec<double, 11> momentum_jump =
        biped.MassMatrix(q) * (after - before) - jacobian.transpose() * impulse;
    EXPECT_LT(momentum_jump.norm(), 1e-10);
    for (int foot = 0; foot < 2; ++foot) {
      if (!(closed >> foot & 1u)) continue;
      EXPECT_NEAR(
          contact_velocity[PlanarBiped::NormalForceIndex(foot)], 0.0, 1e-12);
      EXPECT_NEAR(contact_velocity[PlanarBiped::TangentialForceIndex(foot)],
                  0.0,
                  1e-12);
    }
    EXPECT_LE(biped.KineticEnergy(q, after), biped.KineticEnergy(q, before));
    for (int i = 0; i < 11; ++i) {
      if (continuous[i]) {
        EXPECT_NEAR(after[i], before[i], 1e-12) << i;
      }
    }
  }
}

// The flow map of the biped's stance dynamics (left foot closed) over 10
// RK4 steps, as a cost function of (q0, q'0, tau, T).
struct StanceFlow {
  template <typename T>
  bool operator()(const T* q0,
                  const T* qd0,
                  const T* tau,
                  const T* duration,
                  T* out) const {
    using State = Vec<T, 22>;
    const PlanarBiped biped;
    const Vec<T, 4> torque = ConstVecMap<T, 4>(tau);
    const auto f = [&](const T&, const State& x) {
      State rate;
      rate.template head<11>() = x.template tail<11>();
      rate.template tail<11>() =
          ConstrainedDynamics(biped,
                              Vec<T, 11>(x.template head<11>()),
                              Vec<T, 11>(x.template tail<11>()),
                              torque,
                              1u)
              .acceleration;
      return rate;
    };
    State x;
    x << ConstVecMap<T, 11>(q0), ConstVecMap<T, 11>(qd0);
    const T h = duration[0] / T(10.0);
    for (int i = 0; i < 10; ++i) x = RungeKutta4Step<T, 22>(f, T(i) * h, x, h);
    VecMap<T, 22> result(out);
    result = x;
    return true;
  }
};

TEST(RungeKuttaTest, GradientsThroughTheIntegrator) {
  const PlanarBiped biped;
  std::mt19937 rng(5);
  const Vec<double, 11> q =
      biped.NominalConfiguration() + RandomBipedState(&rng, 0.1);
  const Vec<double, 11> qd = RandomBipedState(&rng, 0.3);
  std::unique_ptr<ceres::CostFunction> flow(
      new ceres::AutoDiffCostFunction<StanceFlow, 22, 11, 11, 4, 1>(
          new StanceFlow));
  EXPECT_TRUE(JacobiansCorrect(*flow,
                               {std::vector<double>(q.data(), q.data() + 11),
                                std::vector<double>(qd.data(), qd.data() + 11),
                                {0.2, -0.1, 0.3, 0.05},
                                {0.12}},
                               RiddersOptions(1e-3)));
}

TEST(RungeKuttaTest, OrdersOfAccuracy) {
  // x' = -x + sin t, x(0) = 1: x(t) = 1.5 e^-t + (sin t - cos t) / 2.
  const auto f = [](const double& t, const Vec<double, 1>& x) {
    return Vec<double, 1>(-x[0] + std::sin(t));
  };
  const double exact =
      1.5 * std::exp(-1.0) + 0.5 * (std::sin(1.0) - std::cos(1.0));
  const auto integrate = [&](int steps, bool dormand_prince) {
    Vec<double, 1> x(1.0);
    const double h = 1.0 / steps;
    for (int i = 0; i < steps; ++i) {
      x = dormand_prince ? DormandPrinceStep<double, 1>(f, i * h, x, h).x
                         : RungeKutta4Step<double, 1>(f, i * h, x, h);
    }
    return std::abs(x[0] - exact);
  };
  // Halving the step divides the error by ~2^4 (RK4) and ~2^5 (DP5).
  EXPECT_NEAR(std::log2(integrate(10, false) / integrate(20, false)), 4.0, 0.3);
  EXPECT_NEAR(std::log2(integrate(10, true) / integrate(20, true)), 5.0, 0.4);
  // The embedded error estimate is of the size of the local error.
  const auto step =
      DormandPrinceStep<double, 1>(f, 0.0, Vec<double, 1>(1.0), 0.1);
  EXPECT_GT(std::abs(step.error[0]), 0.0);
  EXPECT_LT(std::abs(step.error[0]), 1e-6);
}

}  // namespace
}  // namespace ceres_gait
