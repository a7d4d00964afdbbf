// QuadrupedGaitLabel (ceres_gait/analysis/quadruped_gait_label.h): the
// footfall phases of four legs and the gait they name.
#include "ceres_gait/analysis/quadruped_gait_label.h"

#include <algorithm>
#include <cmath>

namespace ceres_gait {
namespace {

// (b - a) mod 1 in [0, 1).
double PhaseAfter(double a, double b) {
  const double lag = b - a;
  return lag - std::floor(lag);
}

// The cyclic distance of two phases, in [0, 1/2].
double PhaseDistance(double a, double b) {
  const double lag = PhaseAfter(a, b);
  return std::min(lag, 1.0 - lag);
}

}  // namespace

std::array<double, 4> TouchdownPhases(const GaitAnalysis& analysis) {
  std::array<double, 4> phases = {-1.0, -1.0, -1.0, -1.0};
  std::array<int, 4> stances = {0, 0, 0, 0};
  if (!(analysis.stride_time > 0.0)) return phases;
  for (const Stance& stance : analysis.stances) {
    if (stance.contact < 0 || stance.contact >= 4) continue;
    ++stances[stance.contact];
    phases[stance.contact] = stance.start_time / analysis.stride_time;
  }
  for (int c = 0; c < 4; ++c) {
    if (stances[c] != 1) phases[c] = -1.0;
  }
  return phases;
}

std::string QuadrupedGaitLabel(const GaitAnalysis& analysis,
                               const QuadrupedGaitOptions& options) {
  if (analysis.in_contact.size() != 4) return "other";
  const std::array<double, 4> p = TouchdownPhases(analysis);
  if (std::any_of(p.begin(), p.end(), [](double x) { return x < 0.0; })) {
    return "other";
  }
  const double tolerance = options.phase_tolerance;
  const auto in_phase = [&](int a, int b) {
    return PhaseDistance(p[a], p[b]) <= tolerance;
  };
  const auto antiphase = [&](int a, int b) {
    return std::abs(PhaseDistance(p[a], p[b]) - 0.5) <= tolerance;
  };
  const bool hind = in_phase(kHindLeft, kHindRight);
  const bool front = in_phase(kFrontLeft, kFrontRight);
  if (hind && front && in_phase(kHindLeft, kFrontLeft)) return "pronk";
  if (hind && front) return "bound";
  if (hind != front) return "half_bound";
  if (antiphase(kHindLeft, kHindRight) && antiphase(kFrontLeft, kFrontRight)) {
    if (in_phase(kHindLeft, kFrontLeft)) return "pace";
    if (antiphase(kHindLeft, kFrontLeft)) return "trot";
    double duty = 0.0;
    for (double d : analysis.duty_factors) duty += d / 4.0;
    return duty >= 0.5 ? "walk" : "other";
  }
  // In each pair the leg landing second within half a cycle leads.
  const bool hind_right_leads = PhaseAfter(p[kHindLeft], p[kHindRight]) < 0.5;
  const bool front_right_leads =
      PhaseAfter(p[kFrontLeft], p[kFrontRight]) < 0.5;
  return hind_right_leads == front_right_leads ? "transverse_gallop"
                                               : "rotary_gallop";
}

}  // namespace ceres_gait
