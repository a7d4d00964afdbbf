#include "ceres_gait/analysis/gait_transitions.h"

#include <algorithm>

namespace ceres_gait {

std::vector<GaitTransition> FindGaitTransitions(
    std::vector<GaitAtSpeed> points, const GaitTransitionOptions& options) {
  points.erase(std::remove_if(points.begin(),
                              points.end(),
                              [](const GaitAtSpeed& p) { return !p.usable; }),
               points.end());
  std::sort(points.begin(),
            points.end(),
            [](const GaitAtSpeed& a, const GaitAtSpeed& b) {
              return a.speed < b.speed;
            });
  const auto largest_flight = [&](const std::string& label) {
    double largest = 0.0;
    for (const GaitAtSpeed& point : points) {
      if (point.label == label) {
        largest = std::max(largest, point.flight_fraction);
      }
    }
    return largest;
  };
  std::vector<GaitTransition> transitions;
  for (size_t i = 1; i < points.size(); ++i) {
    const GaitAtSpeed& below = points[i - 1];
    const GaitAtSpeed& above = points[i];
    if (below.label == above.label) continue;
    GaitTransition transition;
    transition.from = below.label;
    transition.to = above.label;
    transition.speed_below = below.speed;
    transition.speed_above = above.speed;
    transition.speed = 0.5 * (below.speed + above.speed);
    transition.flight_fraction_below = below.flight_fraction;
    transition.flight_fraction_above = above.flight_fraction;
    if (below.flight_fraction == 0.0 && above.flight_fraction > 0.0) {
      transition.abrupt_flight =
          above.flight_fraction >=
          options.abrupt_flight_ratio * largest_flight(above.label);
    }
    transitions.push_back(transition);
  }
  return transitions;
}

}  // namespace ceres_gait
