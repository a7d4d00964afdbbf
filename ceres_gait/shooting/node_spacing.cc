// Node spacing of a shooting phase (ceres_gait/shooting/node_spacing.h).
#include "ceres_gait/shooting/node_spacing.h"

#include <cmath>

namespace ceres_gait {

const char* ToString(NodeSpacing spacing) {
  return spacing == NodeSpacing::kCosine ? "cosine" : "uniform";
}

bool ParseNodeSpacing(const std::string& text, NodeSpacing* spacing) {
  if (text == "uniform") {
    *spacing = NodeSpacing::kUniform;
  } else if (text == "cosine") {
    *spacing = NodeSpacing::kCosine;
  } else {
    return false;
  }
  return true;
}

double NodeFraction(NodeSpacing spacing, int intervals, int node) {
  // The ends exactly: the phase's nodes must meet its boundaries.
  if (node <= 0) return 0.0;
  if (node >= intervals) return 1.0;
  if (spacing == NodeSpacing::kUniform) {
    return static_cast<double>(node) / intervals;
  }
  // (1 - cos(pi j / M)) / 2 = sin^2(pi j / (2 M)): no cancellation near 0.
  const double s = std::sin(M_PI * node / (2.0 * intervals));
  return s * s;
}

double IntervalFraction(NodeSpacing spacing, int intervals, int interval) {
  // Uniform: 1 / M itself, not a difference of two rounded fractions.
  if (spacing == NodeSpacing::kUniform) return 1.0 / intervals;
  return NodeFraction(spacing, intervals, interval + 1) -
         NodeFraction(spacing, intervals, interval);
}

}  // namespace ceres_gait
