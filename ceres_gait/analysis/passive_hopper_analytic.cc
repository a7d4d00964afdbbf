#include "ceres_gait/analysis/passive_hopper_analytic.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

namespace ceres_gait {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Scan points per period of the faster of the two oscillations.
constexpr double kScanPointsPerPeriod = 1000.0;

// (x - sin x) / w, accurate for small x = w tau (where it is ~ x^3 / 6 and
// the direct difference would lose digits).
double TauMinusSinOverW(double w, double tau) {
  const double x = w * tau;
  if (std::abs(x) < 0.1) {
    const double x2 = x * x;
    // x^3/3! - x^5/5! + x^7/7! - x^9/9! + x^11/11!
    const double series =
        x * x2 *
        (1.0 / 6.0 -
         x2 * (1.0 / 120.0 -
               x2 * (1.0 / 5040.0 -
                     x2 * (1.0 / 362880.0 - x2 * (1.0 / 39916800.0)))));
    return series / w;
  }
  return (x - std::sin(x)) / w;
}

// 1 - cos x, accurate for small x.
double OneMinusCos(double x) {
  const double s = std::sin(0.5 * x);
  return 2.0 * s * s;
}

}  // namespace

bool PassiveHopperAnalytic::Create(const Hopper1DParameters& p,
                                   double initial_height,
                                   double duration,
                                   PassiveHopperAnalytic* out,
                                   std::string* error) {
  std::string message;
  if (out == nullptr) {
    message = "PassiveHopperAnalytic::Create: out is null";
  } else if (!p.IsValid(&message)) {
    message = "invalid hopper parameters: " + message;
  } else if (p.zeta_l != 0.0) {
    message = "zeta_l = " + std::to_string(p.zeta_l) +
              ": the passive hopper solution needs an undamped leg "
              "(zeta_l = 0)";
  } else if (!std::isfinite(duration) || !(duration > 0.0)) {
    message = "duration = " + std::to_string(duration) +
              ": must be positive and finite";
  } else if (!std::isfinite(initial_height) ||
             !(initial_height > p.l0 + p.r_foot)) {
    message = "initial height y0 = " + std::to_string(initial_height) +
              ": the foot must start above the ground (y0 > l0 + r_foot = " +
              std::to_string(p.l0 + p.r_foot) + ")";
  }
  if (!message.empty()) {
    if (error != nullptr) *error = message;
    return false;
  }

  PassiveHopperAnalytic result;
  result.parameters_ = p;
  result.initial_height_ = initial_height;
  result.duration_ = duration;
  const double total_mass = p.m_mb + p.m3;
  const double reduced_mass = p.m_mb * p.m3 / total_mass;
  result.flight_frequency_ = std::sqrt(p.k_l / reduced_mass);
  result.stance_frequency_ = std::sqrt(p.k_l / p.m_mb);
  const double fastest =
      std::max(result.flight_frequency_, result.stance_frequency_);
  result.scan_step_ = 2.0 * kPi / fastest / kScanPointsPerPeriod;
  if (!result.Build(&message)) {
    if (error != nullptr) *error = message;
    return false;
  }
  *out = std::move(result);
  return true;
}

PassiveHopperState PassiveHopperAnalytic::Evaluate(const Phase& phase,
                                                   double tau) const {
  const Hopper1DParameters& p = parameters_;
  const double total_mass = p.m_mb + p.m3;
  PassiveHopperState s;
  s.t = phase.t_begin + tau;
  s.in_contact = phase.in_contact;
  if (phase.in_contact) {
    const double w = stance_frequency_;
    const double y_eq = p.l0 + p.r_foot - p.m_mb * p.g / p.k_l;
    const double a = phase.y - y_eq;
    const double b = phase.yd;
    const double c = std::cos(w * tau);
    const double sn = std::sin(w * tau);
    // y - y_k = a (cos - 1) + (b / w) sin, written to keep y_k exact.
    s.y = phase.y - a * OneMinusCos(w * tau) + b / w * sn;
    s.yd = -a * w * sn + b * c;
    s.l = s.y - p.r_foot;
    s.ld = s.yd;
    s.foot_gap = 0.0;
    s.foot_velocity = 0.0;
    s.lambda_y = EventFunction(phase, tau);
  } else {
    const double w = flight_frequency_;
    const double a = phase.l - p.l0;
    const double b = phase.ld;
    const double c = std::cos(w * tau);
    const double sn = std::sin(w * tau);
    const double com_velocity = phase.yd - p.m3 / total_mass * phase.ld;
    const double dl = -a * OneMinusCos(w * tau) + b / w * sn;  // l - l_k
    s.l = phase.l + dl;
    s.ld = -a * w * sn + b * c;
    s.y = phase.y + com_velocity * tau - 0.5 * p.g * tau * tau +
          p.m3 / total_mass * dl;
    s.yd = com_velocity - p.g * tau + p.m3 / total_mass * s.ld;
    s.foot_gap = EventFunction(phase, tau);
    s.foot_velocity = EventFunctionRate(phase, tau);
    s.lambda_y = 0.0;
  }
  const Hopper1D model(p);
  const Vec<double, 3> q(s.y, s.l, 0.0);
  const Vec<double, 3> qd(s.yd, s.ld, 0.0);
  s.energy = model.KineticEnergy(q, qd) + model.PotentialEnergy(q);
  return s;
}

double PassiveHopperAnalytic::EventFunction(const Phase& phase,
                                            double tau) const {
  const Hopper1DParameters& p = parameters_;
  if (phase.in_contact) {
    // lambda = lambda_k - k_l (y - y_k).
    const double w = stance_frequency_;
    const double y_eq = p.l0 + p.r_foot - p.m_mb * p.g / p.k_l;
    const double a = phase.y - y_eq;
    const double b = phase.yd;
    const double lambda_k = p.m3 * p.g + p.k_l * (p.l0 - phase.l);
    return lambda_k +
           p.k_l * (a * OneMinusCos(w * tau) - b / w * std::sin(w * tau));
  }
  const double w = flight_frequency_;
  const double a = phase.l - p.l0;
  const double b = phase.ld;
  const double gap_k = phase.gap;
  const double foot_velocity_k = phase.yd - phase.ld;
  const double body_share = p.m_mb / (p.m_mb + p.m3);
  return gap_k + foot_velocity_k * tau - 0.5 * p.g * tau * tau +
         body_share * (b * TauMinusSinOverW(w, tau) + a * OneMinusCos(w * tau));
}

double PassiveHopperAnalytic::EventFunctionRate(const Phase& phase,
                                                double tau) const {
  const Hopper1DParameters& p = parameters_;
  if (phase.in_contact) {
    // -k_l y'.
    const double w = stance_frequency_;
    const double y_eq = p.l0 + p.r_foot - p.m_mb * p.g / p.k_l;
    const double a = phase.y - y_eq;
    const double b = phase.yd;
    return -p.k_l * (-a * w * std::sin(w * tau) + b * std::cos(w * tau));
  }
  const double w = flight_frequency_;
  const double a = phase.l - p.l0;
  const double b = phase.ld;
  const double foot_velocity_k = phase.yd - phase.ld;
  const double body_share = p.m_mb / (p.m_mb + p.m3);
  return foot_velocity_k - p.g * tau +
         body_share * (b * OneMinusCos(w * tau) + a * w * std::sin(w * tau));
}

double PassiveHopperAnalytic::FindEvent(const Phase& phase,
                                        double tau_max) const {
  // Bisection of [lo, hi] with f(lo) > 0 >= f(hi) (or with the rate, for the
  // minimum search) down to adjacent doubles.
  auto bisect = [](auto&& f, double lo, double hi) {
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      if (f(mid) > 0.0) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    return hi;
  };
  auto f = [&](double tau) { return EventFunction(phase, tau); };
  auto minus_rate = [&](double tau) { return -EventFunctionRate(phase, tau); };

  // The scan accepts a crossing only from a point where f > 0, so that a
  // phase starting on the event surface (a flight right after lift-off, gap
  // 0) is not ended at once.
  double tau_a = 0.0;
  double f_a = f(tau_a);
  double rate_a = EventFunctionRate(phase, tau_a);
  while (tau_a < tau_max) {
    const double tau_b = std::min(tau_a + scan_step_, tau_max);
    const double f_b = f(tau_b);
    const double rate_b = EventFunctionRate(phase, tau_b);
    if (f_a > 0.0) {
      if (f_b <= 0.0) return bisect(f, tau_a, tau_b);
      if (rate_a < 0.0 && rate_b > 0.0) {
        // A minimum between the scan points: a grazing event may hide here.
        const double tau_min = bisect(minus_rate, tau_a, tau_b);
        if (f(tau_min) <= 0.0) return bisect(f, tau_a, tau_min);
      }
    }
    tau_a = tau_b;
    f_a = f_b;
    rate_a = rate_b;
  }
  return -1.0;
}

bool PassiveHopperAnalytic::Build(std::string* error) {
  const Hopper1DParameters& p = parameters_;
  phases_.clear();
  events_.clear();

  Phase phase;
  phase.t_begin = 0.0;
  phase.in_contact = false;
  phase.y = initial_height_;
  phase.l = p.l0;
  phase.yd = 0.0;
  phase.ld = 0.0;
  phase.gap = initial_height_ - p.l0 - p.r_foot;

  while (true) {
    const double tau_max = duration_ - phase.t_begin;
    const double tau = tau_max > 0.0 ? FindEvent(phase, tau_max) : -1.0;
    if (tau < 0.0) {
      phase.t_end = duration_;
      phases_.push_back(phase);
      return true;
    }
    if (static_cast<int>(events_.size()) >= kMaxEvents) {
      std::ostringstream message;
      message << "more than " << kMaxEvents
              << " events before t = " << phase.t_begin
              << " (accumulating impacts?)";
      *error = message.str();
      return false;
    }
    // Evaluate at the rounded event time, so that StateBefore(t_event)
    // reproduces the end state exactly.
    const double t_event = phase.t_begin + tau;
    const PassiveHopperState end = Evaluate(phase, t_event - phase.t_begin);
    phase.t_end = end.t;
    phases_.push_back(phase);

    Phase next;
    next.t_begin = end.t;
    next.y = end.y;
    next.l = end.y - p.r_foot;  // exactly on the ground
    next.yd = end.yd;           // y' is continuous
    next.ld = end.yd;           // the foot is at rest
    next.gap = 0.0;
    if (!phase.in_contact) {
      events_.push_back({end.t, PassiveHopperEvent::Kind::kTouchdown});
      // Plastic impact. The foot is held only if the contact force is
      // compressive (or zero and about to become compressive).
      const double lambda = p.m3 * p.g + p.k_l * (p.l0 - next.l);
      const bool held = lambda > 0.0 || (lambda == 0.0 && next.yd < 0.0);
      if (!held) {
        Phase empty = next;
        empty.in_contact = true;
        empty.t_end = next.t_begin;
        phases_.push_back(empty);
        events_.push_back({end.t, PassiveHopperEvent::Kind::kLiftoff});
      }
      next.in_contact = held;
    } else {
      events_.push_back({end.t, PassiveHopperEvent::Kind::kLiftoff});
      next.in_contact = false;
    }
    phase = next;
  }
}

PassiveHopperState PassiveHopperAnalytic::StateAt(double t) const {
  t = std::min(std::max(t, 0.0), duration_);
  // The last phase starting at or before t (this skips zero-length phases).
  auto it = std::upper_bound(
      phases_.begin(), phases_.end(), t, [](double time, const Phase& phase) {
        return time < phase.t_begin;
      });
  const Phase& phase = *(it == phases_.begin() ? it : it - 1);
  return Evaluate(phase, t - phase.t_begin);
}

PassiveHopperState PassiveHopperAnalytic::StateBefore(double t) const {
  t = std::min(std::max(t, 0.0), duration_);
  // The last phase starting strictly before t.
  auto it = std::lower_bound(
      phases_.begin(), phases_.end(), t, [](const Phase& phase, double time) {
        return phase.t_begin < time;
      });
  const Phase& phase = *(it == phases_.begin() ? it : it - 1);
  return Evaluate(phase, t - phase.t_begin);
}

}  // namespace ceres_gait
