#include "ceres_gait/analysis/passive_hopper_analytic.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "ceres_gait/models/hopper1d.h"

namespace ceres_gait {
namespace {

using Kind = PassiveHopperEvent::Kind;

Hopper1DParameters PassiveParameters() {
  Hopper1DParameters p;
  p.zeta_l = 0.0;
  return p;
}

// ---------------------------------------------------------------------------
// An independent event-driven integrator of the passive hopper: classical RK4
// with a fixed step on M q'' = f + J^T lambda (Hopper1D's mass matrix, forces
// and contact Jacobian, restricted to (y, l) with the motor locked), events
// located by bisection on the length of an RK4 step from the start of the
// step, and the plastic impact solved as the KKT system of the impulse.

struct State {
  double y, l, yd, ld;
};

struct Sample {
  double t;
  State x;
  double lambda;
  bool in_contact;
};

struct Simulation {
  std::vector<PassiveHopperEvent> events;
  // Foot velocity y' - l' just before each touchdown.
  std::vector<double> impact_foot_velocities;
  std::vector<Sample> samples;
};

class NumericalHopper {
 public:
  explicit NumericalHopper(const Hopper1DParameters& p) : model_(p) {}

  // Accelerations (y'', l'') and the contact force of the flight (contact =
  // false) or stance (foot held, J q'' = 0) dynamics.
  void Accelerations(const State& x,
                     bool contact,
                     double* ydd,
                     double* ldd,
                     double* lambda) const {
    const Vec<double, 3> q(x.y, x.l, 0.0);
    const Vec<double, 3> qd(x.yd, x.ld, 0.0);
    const Vec<double, 1> tau(0.0);
    const Eigen::Matrix3d mass = model_.MassMatrix(q);
    const Eigen::Vector3d force = model_.GeneralizedForces(q, qd, tau);
    const Eigen::Matrix<double, 1, 3> jacobian = model_.ContactJacobian(q);
    const Eigen::Matrix2d m = mass.topLeftCorner<2, 2>();
    const Eigen::Vector2d f = force.head<2>();
    if (!contact) {
      const Eigen::Vector2d qdd = m.ldlt().solve(f);
      *ydd = qdd[0];
      *ldd = qdd[1];
      *lambda = 0.0;
      return;
    }
    // [M -J^T; J 0] (q'', lambda) = (f, 0).
    Eigen::Matrix3d kkt = Eigen::Matrix3d::Zero();
    kkt.topLeftCorner<2, 2>() = m;
    kkt(0, 2) = -jacobian(0, 0);
    kkt(1, 2) = -jacobian(0, 1);
    kkt(2, 0) = jacobian(0, 0);
    kkt(2, 1) = jacobian(0, 1);
    const Eigen::Vector3d rhs(f[0], f[1], 0.0);
    const Eigen::Vector3d solution = kkt.fullPivLu().solve(rhs);
    *ydd = solution[0];
    *ldd = solution[1];
    *lambda = solution[2];
  }

  double Lambda(const State& x) const {
    double ydd, ldd, lambda;
    Accelerations(x, true, &ydd, &ldd, &lambda);
    return lambda;
  }

  double Gap(const State& x) const {
    return model_.ContactGaps(Vec<double, 3>(x.y, x.l, 0.0))[0];
  }

  // The event function of the current mode: the gap in flight, the contact
  // force in stance.
  double EventFunction(const State& x, bool contact) const {
    return contact ? Lambda(x) : Gap(x);
  }

  State Rk4Step(const State& x, double h, bool contact) const {
    auto derivative = [&](const State& s) {
      double ydd, ldd, lambda;
      Accelerations(s, contact, &ydd, &ldd, &lambda);
      return State{s.yd, s.ld, ydd, ldd};
    };
    auto axpy = [](const State& s, double a, const State& d) {
      return State{
          s.y + a * d.y, s.l + a * d.l, s.yd + a * d.yd, s.ld + a * d.ld};
    };
    const State k1 = derivative(x);
    const State k2 = derivative(axpy(x, 0.5 * h, k1));
    const State k3 = derivative(axpy(x, 0.5 * h, k2));
    const State k4 = derivative(axpy(x, h, k3));
    return State{x.y + h / 6.0 * (k1.y + 2.0 * k2.y + 2.0 * k3.y + k4.y),
                 x.l + h / 6.0 * (k1.l + 2.0 * k2.l + 2.0 * k3.l + k4.l),
                 x.yd + h / 6.0 * (k1.yd + 2.0 * k2.yd + 2.0 * k3.yd + k4.yd),
                 x.ld + h / 6.0 * (k1.ld + 2.0 * k2.ld + 2.0 * k3.ld + k4.ld)};
  }

  // Plastic impact: M (q'+ - q'-) = J^T Lambda, J q'+ = 0.
  State Impact(const State& x) const {
    const Vec<double, 3> q(x.y, x.l, 0.0);
    const Eigen::Matrix2d m = model_.MassMatrix(q).topLeftCorner<2, 2>();
    const Eigen::Matrix<double, 1, 3> jacobian = model_.ContactJacobian(q);
    Eigen::Matrix3d kkt = Eigen::Matrix3d::Zero();
    kkt.topLeftCorner<2, 2>() = m;
    kkt(0, 2) = -jacobian(0, 0);
    kkt(1, 2) = -jacobian(0, 1);
    kkt(2, 0) = jacobian(0, 0);
    kkt(2, 1) = jacobian(0, 1);
    const Eigen::Vector2d momentum = m * Eigen::Vector2d(x.yd, x.ld);
    const Eigen::Vector3d solution =
        kkt.fullPivLu().solve(Eigen::Vector3d(momentum[0], momentum[1], 0.0));
    return State{x.y, x.l, solution[0], solution[1]};
  }

  Simulation Run(double y0,
                 double duration,
                 double step,
                 std::vector<double> sample_times) const {
    std::sort(sample_times.begin(), sample_times.end());
    Simulation sim;
    State x{y0, model_.parameters().l0, 0.0, 0.0};
    bool contact = false;
    double t = 0.0;
    size_t next_sample = 0;
    auto record = [&]() {
      while (next_sample < sample_times.size() &&
             sample_times[next_sample] <= t) {
        sim.samples.push_back({t, x, contact ? Lambda(x) : 0.0, contact});
        ++next_sample;
      }
    };
    record();
    while (t < duration) {
      double target = std::min(t + step, duration);
      if (next_sample < sample_times.size()) {
        target = std::min(target, sample_times[next_sample]);
      }
      const double h = target - t;
      const State x_end = Rk4Step(x, h, contact);
      // Only a crossing from a strictly positive value is an event, so that
      // the step right after a lift-off (gap 0) does not see a touchdown.
      if (EventFunction(x, contact) > 0.0 &&
          EventFunction(x_end, contact) <= 0.0) {
        double lo = 0.0;
        double hi = h;
        for (int i = 0; i < 200; ++i) {
          const double mid = 0.5 * (lo + hi);
          if (mid <= lo || mid >= hi) break;
          if (EventFunction(Rk4Step(x, mid, contact), contact) > 0.0) {
            lo = mid;
          } else {
            hi = mid;
          }
        }
        x = Rk4Step(x, hi, contact);
        t += hi;
        if (!contact) {
          sim.events.push_back({t, Kind::kTouchdown});
          sim.impact_foot_velocities.push_back(x.yd - x.ld);
          x = Impact(x);
          contact = true;
          // A tensile contact force right after the impact: the foot leaves
          // at once.
          if (Lambda(x) <= 0.0) {
            sim.events.push_back({t, Kind::kLiftoff});
            contact = false;
          }
        } else {
          sim.events.push_back({t, Kind::kLiftoff});
          contact = false;
        }
      } else {
        x = x_end;
        t = target;
      }
      record();
    }
    return sim;
  }

 private:
  Hopper1D model_;
};

// ---------------------------------------------------------------------------

struct Scenario {
  const char* name;
  Hopper1DParameters parameters;
  double y0;
  double duration;
};

std::vector<Scenario> Scenarios() {
  std::vector<Scenario> scenarios;
  scenarios.push_back({"default", PassiveParameters(), 1.3, 6.0});
  Hopper1DParameters heavy_foot = PassiveParameters();
  heavy_foot.m_mb = 0.8;
  heavy_foot.m3 = 0.2;
  heavy_foot.k_l = 20.0;
  scenarios.push_back({"heavy_foot", heavy_foot, 1.5, 8.0});
  Hopper1DParameters soft = PassiveParameters();
  soft.k_l = 5.0;
  soft.r_foot = 0.0;
  scenarios.push_back({"soft_leg", soft, 1.2, 8.0});
  return scenarios;
}

PassiveHopperAnalytic Solve(const Scenario& s) {
  PassiveHopperAnalytic analytic;
  std::string error;
  EXPECT_TRUE(PassiveHopperAnalytic::Create(
      s.parameters, s.y0, s.duration, &analytic, &error))
      << error;
  return analytic;
}

// Times on a grid at least `margin` away from every event.
std::vector<double> SampleTimes(const PassiveHopperAnalytic& analytic,
                                double spacing,
                                double margin) {
  std::vector<double> times;
  for (double t = 0.0; t <= analytic.duration(); t += spacing) {
    bool near_event = false;
    for (const PassiveHopperEvent& event : analytic.events()) {
      near_event = near_event || std::abs(event.t - t) < margin;
    }
    if (!near_event) times.push_back(t);
  }
  return times;
}

const char* KindName(Kind kind) {
  return kind == Kind::kTouchdown ? "touchdown" : "lift-off";
}

TEST(PassiveHopperAnalyticTest, FirstTouchdownIsFreeFall) {
  for (const Scenario& s : Scenarios()) {
    SCOPED_TRACE(s.name);
    const PassiveHopperAnalytic analytic = Solve(s);
    const Hopper1DParameters& p = s.parameters;
    ASSERT_FALSE(analytic.events().empty());
    EXPECT_EQ(analytic.events()[0].kind, Kind::kTouchdown);
    const double expected = std::sqrt(2.0 * (s.y0 - p.l0 - p.r_foot) / p.g);
    EXPECT_NEAR(analytic.events()[0].t, expected, 1e-14);
    // Until then the hopper falls rigidly: l = l0, y' = -g t.
    const PassiveHopperState before = analytic.StateBefore(expected);
    EXPECT_NEAR(before.l, p.l0, 1e-14);
    EXPECT_NEAR(before.yd, -p.g * expected, 1e-14);
    EXPECT_NEAR(before.foot_gap, 0.0, 1e-14);
  }
}

TEST(PassiveHopperAnalyticTest, EventsMatchFineNumericalIntegration) {
  for (const Scenario& s : Scenarios()) {
    SCOPED_TRACE(s.name);
    const PassiveHopperAnalytic analytic = Solve(s);
    const Simulation sim =
        NumericalHopper(s.parameters).Run(s.y0, s.duration, 1e-4, {});
    const std::vector<PassiveHopperEvent>& events = analytic.events();
    // At least touchdown, lift-off, touchdown.
    ASSERT_GE(events.size(), 3u);
    EXPECT_EQ(events[0].kind, Kind::kTouchdown);
    EXPECT_EQ(events[1].kind, Kind::kLiftoff);
    EXPECT_EQ(events[2].kind, Kind::kTouchdown);
    ASSERT_EQ(events.size(), sim.events.size());
    for (size_t i = 0; i < events.size(); ++i) {
      SCOPED_TRACE("event " + std::to_string(i) + " (" +
                   KindName(events[i].kind) + ")");
      EXPECT_EQ(events[i].kind, sim.events[i].kind);
      EXPECT_NEAR(events[i].t, sim.events[i].t, 1e-8);
      EXPECT_LE(events[i].t, s.duration);
      if (i > 0) {
        EXPECT_GE(events[i].t, events[i - 1].t);
      }
    }
  }
}

TEST(PassiveHopperAnalyticTest, StatesMatchFineNumericalIntegration) {
  for (const Scenario& s : Scenarios()) {
    SCOPED_TRACE(s.name);
    const PassiveHopperAnalytic analytic = Solve(s);
    const std::vector<double> times = SampleTimes(analytic, 0.0125, 1e-6);
    const Simulation sim =
        NumericalHopper(s.parameters).Run(s.y0, s.duration, 1e-4, times);
    ASSERT_EQ(sim.samples.size(), times.size());
    for (const Sample& sample : sim.samples) {
      SCOPED_TRACE("t = " + std::to_string(sample.t));
      const PassiveHopperState a = analytic.StateAt(sample.t);
      EXPECT_EQ(a.in_contact, sample.in_contact);
      EXPECT_NEAR(a.y, sample.x.y, 1e-7);
      EXPECT_NEAR(a.l, sample.x.l, 1e-7);
      EXPECT_NEAR(a.yd, sample.x.yd, 1e-7);
      EXPECT_NEAR(a.ld, sample.x.ld, 1e-7);
      EXPECT_NEAR(a.lambda_y, sample.lambda, 1e-7);
      EXPECT_NEAR(
          a.foot_gap, sample.x.y - sample.x.l - s.parameters.r_foot, 1e-7);
      EXPECT_NEAR(a.foot_velocity, sample.x.yd - sample.x.ld, 1e-7);
    }
  }
}

TEST(PassiveHopperAnalyticTest, StateFieldsAreConsistent) {
  for (const Scenario& s : Scenarios()) {
    SCOPED_TRACE(s.name);
    const PassiveHopperAnalytic analytic = Solve(s);
    const Hopper1DParameters& p = s.parameters;
    const Hopper1D model(p);
    for (double t : SampleTimes(analytic, 0.01, 1e-6)) {
      const PassiveHopperState a = analytic.StateAt(t);
      EXPECT_DOUBLE_EQ(a.t, t);
      EXPECT_NEAR(a.foot_gap, a.y - a.l - p.r_foot, 1e-14);
      EXPECT_NEAR(a.foot_velocity, a.yd - a.ld, 1e-14);
      const Vec<double, 3> q(a.y, a.l, 0.0);
      const Vec<double, 3> qd(a.yd, a.ld, 0.0);
      EXPECT_NEAR(a.energy,
                  model.KineticEnergy(q, qd) + model.PotentialEnergy(q),
                  1e-14);
      if (a.in_contact) {
        EXPECT_EQ(a.foot_gap, 0.0);
        EXPECT_EQ(a.foot_velocity, 0.0);
        EXPECT_GE(a.lambda_y, 0.0);
        EXPECT_NEAR(a.lambda_y, p.m3 * p.g + p.k_l * (p.l0 - a.l), 1e-13);
      } else {
        EXPECT_EQ(a.lambda_y, 0.0);
        EXPECT_GE(a.foot_gap, 0.0);
      }
    }
  }
}

TEST(PassiveHopperAnalyticTest, EnergyIsConstantWithinEachPhase) {
  for (const Scenario& s : Scenarios()) {
    SCOPED_TRACE(s.name);
    const PassiveHopperAnalytic analytic = Solve(s);
    const double initial_energy = analytic.StateAt(0.0).energy;
    EXPECT_NEAR(initial_energy,
                (s.parameters.m_mb + s.parameters.m3) * s.parameters.g * s.y0 -
                    s.parameters.m3 * s.parameters.g * s.parameters.l0,
                1e-14);
    std::vector<double> boundaries = {0.0};
    for (const PassiveHopperEvent& event : analytic.events()) {
      boundaries.push_back(event.t);
    }
    boundaries.push_back(analytic.duration());
    for (size_t k = 0; k + 1 < boundaries.size(); ++k) {
      const double t0 = boundaries[k];
      const double t1 = boundaries[k + 1];
      if (!(t1 > t0)) continue;  // zero-length stance
      SCOPED_TRACE("phase " + std::to_string(k));
      const double phase_energy = analytic.StateAt(t0).energy;
      for (int i = 0; i <= 200; ++i) {
        const double t = t0 + (t1 - t0) * i / 200.0;
        const PassiveHopperState state =
            i == 200 ? analytic.StateBefore(t) : analytic.StateAt(t);
        EXPECT_NEAR(state.energy, phase_energy, 1e-12 * initial_energy);
      }
    }
  }
}

TEST(PassiveHopperAnalyticTest, TouchdownLosesTheFootKineticEnergy) {
  for (const Scenario& s : Scenarios()) {
    SCOPED_TRACE(s.name);
    const PassiveHopperAnalytic analytic = Solve(s);
    const Simulation sim =
        NumericalHopper(s.parameters).Run(s.y0, s.duration, 1e-4, {});
    const double m3 = s.parameters.m3;
    const double initial_energy = analytic.StateAt(0.0).energy;
    size_t touchdown = 0;
    for (const PassiveHopperEvent& event : analytic.events()) {
      const PassiveHopperState before = analytic.StateBefore(event.t);
      const PassiveHopperState after = analytic.StateAt(event.t);
      if (event.kind == Kind::kLiftoff) {
        // A lift-off from a stance is smooth. (After a zero-length stance the
        // left limit is the flight before the touchdown, checked below.)
        if (before.in_contact) {
          EXPECT_NEAR(after.energy, before.energy, 1e-13 * initial_energy);
          EXPECT_EQ(after.yd, before.yd);
        }
        continue;
      }
      SCOPED_TRACE("touchdown at t = " + std::to_string(event.t));
      EXPECT_FALSE(before.in_contact);
      EXPECT_LT(before.foot_velocity, 0.0);
      EXPECT_NEAR(before.foot_gap, 0.0, 1e-13);
      // Plastic impact: y' continuous, the foot stops.
      EXPECT_EQ(after.foot_velocity, 0.0);
      EXPECT_EQ(after.yd, before.yd);
      EXPECT_NEAR(after.y, before.y, 1e-14);
      const double foot_kinetic_energy =
          0.5 * m3 * before.foot_velocity * before.foot_velocity;
      EXPECT_GT(foot_kinetic_energy, 0.0);
      EXPECT_NEAR(before.energy - after.energy,
                  foot_kinetic_energy,
                  1e-13 * initial_energy);
      ASSERT_LT(touchdown, sim.impact_foot_velocities.size());
      EXPECT_NEAR(
          before.foot_velocity, sim.impact_foot_velocities[touchdown], 1e-7);
      ++touchdown;
    }
    EXPECT_EQ(touchdown, sim.impact_foot_velocities.size());
    // Energy never increases.
    for (double t : SampleTimes(analytic, 0.01, 0.0)) {
      EXPECT_LE(analytic.StateAt(t).energy, initial_energy * (1.0 + 1e-14));
    }
  }
}

TEST(PassiveHopperAnalyticTest, IsRightContinuousAtEvents) {
  const Scenario s = Scenarios()[0];
  const PassiveHopperAnalytic analytic = Solve(s);
  for (const PassiveHopperEvent& event : analytic.events()) {
    const PassiveHopperState at = analytic.StateAt(event.t);
    const PassiveHopperState after = analytic.StateAt(event.t + 1e-9);
    EXPECT_EQ(at.in_contact, after.in_contact);
    EXPECT_NEAR(at.yd, after.yd, 1e-7);
    EXPECT_NEAR(at.ld, after.ld, 1e-7);
    if (event.kind == Kind::kTouchdown) {
      EXPECT_FALSE(analytic.StateBefore(event.t).in_contact);
      EXPECT_EQ(at.foot_velocity, 0.0);
    }
  }
}

TEST(PassiveHopperAnalyticTest, LiftoffWithTheSpringInTension) {
  const Scenario s = Scenarios()[0];
  const Hopper1DParameters& p = s.parameters;
  const PassiveHopperAnalytic analytic = Solve(s);
  const PassiveHopperEvent& liftoff = analytic.events()[1];
  ASSERT_EQ(liftoff.kind, Kind::kLiftoff);
  const PassiveHopperState before = analytic.StateBefore(liftoff.t);
  EXPECT_TRUE(before.in_contact);
  EXPECT_NEAR(before.lambda_y, 0.0, 1e-13);
  EXPECT_NEAR(before.l, p.l0 + p.m3 * p.g / p.k_l, 1e-14);
  EXPECT_GT(before.yd, 0.0);
  // The next flight starts on the ground with the foot at rest and leaves it:
  // the gap grows like k_l y' tau^3 / (6 m3).
  const PassiveHopperState after = analytic.StateAt(liftoff.t);
  EXPECT_FALSE(after.in_contact);
  EXPECT_EQ(after.foot_gap, 0.0);
  EXPECT_EQ(after.foot_velocity, 0.0);
  const double tau = 1e-3;
  const double gap = analytic.StateAt(liftoff.t + tau).foot_gap;
  EXPECT_NEAR(
      gap / (p.k_l * before.yd * tau * tau * tau / (6.0 * p.m3)), 1.0, 1e-3);
}

TEST(PassiveHopperAnalyticTest, DefaultEventSequence) {
  const PassiveHopperAnalytic analytic = Solve(Scenarios()[0]);
  // The second touchdown hits with the spring stretched beyond
  // l0 + m3 g / k_l: the foot leaves at once and lands again shortly after.
  const std::vector<Kind> expected = {Kind::kTouchdown,
                                      Kind::kLiftoff,
                                      Kind::kTouchdown,
                                      Kind::kLiftoff,
                                      Kind::kTouchdown,
                                      Kind::kLiftoff,
                                      Kind::kTouchdown};
  ASSERT_EQ(analytic.events().size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(analytic.events()[i].kind, expected[i]) << i;
  }
  EXPECT_EQ(analytic.events()[2].t, analytic.events()[3].t);
}

TEST(PassiveHopperAnalyticTest, CreateRejectsInvalidInput) {
  PassiveHopperAnalytic analytic;
  std::string error;

  Hopper1DParameters damped = PassiveParameters();
  damped.zeta_l = 0.2;
  EXPECT_FALSE(
      PassiveHopperAnalytic::Create(damped, 1.3, 6.0, &analytic, &error));
  EXPECT_NE(error.find("zeta_l"), std::string::npos) << error;

  error.clear();
  const Hopper1DParameters p = PassiveParameters();
  EXPECT_FALSE(PassiveHopperAnalytic::Create(
      p, p.l0 + p.r_foot, 6.0, &analytic, &error));
  EXPECT_NE(error.find("above the ground"), std::string::npos) << error;
  error.clear();
  EXPECT_FALSE(PassiveHopperAnalytic::Create(p, 0.9, 6.0, &analytic, &error));
  EXPECT_NE(error.find("above the ground"), std::string::npos) << error;

  error.clear();
  EXPECT_FALSE(PassiveHopperAnalytic::Create(p, 1.3, 0.0, &analytic, &error));
  EXPECT_NE(error.find("duration"), std::string::npos) << error;

  error.clear();
  Hopper1DParameters negative_mass = PassiveParameters();
  negative_mass.m3 = -0.05;
  EXPECT_FALSE(PassiveHopperAnalytic::Create(
      negative_mass, 1.3, 6.0, &analytic, &error));
  EXPECT_NE(error.find("m3"), std::string::npos) << error;

  EXPECT_FALSE(PassiveHopperAnalytic::Create(p, 1.3, 6.0, nullptr, &error));
  EXPECT_TRUE(PassiveHopperAnalytic::Create(p, 1.3, 6.0, &analytic, nullptr));
}

}  // namespace
}  // namespace ceres_gait
