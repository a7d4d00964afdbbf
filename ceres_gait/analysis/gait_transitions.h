// Gait transitions along a speed sweep: where the optimal gait's label
// changes as the speed grows (paper Figs. 8-9: walking -> elastic walking at
// about 0.55 sqrt(l0 g), -> running at about 0.75 sqrt(l0 g)), and whether
// the flight phase appears abruptly.
//
// Input: one entry per speed of one scheme (any order; sorted here). Points
// that are not usable are skipped, so a transition is reported between the
// nearest usable speeds on either side. A transition's speed is the midpoint
// of the two speeds that bracket it; its resolution is their distance.
//
// Abrupt flight: the paper observes that the air phase does not grow
// incrementally from zero but appears at nearly its full length. A
// transition into a gait with flight is abrupt when the flight fraction of
// its first speed is at least abrupt_flight_ratio (default 0.5) of the
// largest flight fraction that gait shows anywhere in the sweep.
#ifndef CERES_GAIT_ANALYSIS_GAIT_TRANSITIONS_H_
#define CERES_GAIT_ANALYSIS_GAIT_TRANSITIONS_H_

#include <string>
#include <vector>

namespace ceres_gait {

struct GaitAtSpeed {
  double speed = 0.0;
  bool usable = false;
  std::string label;
  double flight_fraction = 0.0;
};

struct GaitTransition {
  std::string from;  // label below the transition
  std::string to;    // label above
  double speed_below = 0.0;
  double speed_above = 0.0;
  double speed = 0.0;  // (speed_below + speed_above) / 2
  double flight_fraction_below = 0.0;
  double flight_fraction_above = 0.0;
  // Only for a transition into a gait with flight (flight_fraction_above > 0
  // and flight_fraction_below == 0); false otherwise.
  bool abrupt_flight = false;
};

struct GaitTransitionOptions {
  double abrupt_flight_ratio = 0.5;
};

std::vector<GaitTransition> FindGaitTransitions(
    std::vector<GaitAtSpeed> points,
    const GaitTransitionOptions& options = GaitTransitionOptions());

}  // namespace ceres_gait

#endif  // CERES_GAIT_ANALYSIS_GAIT_TRANSITIONS_H_
