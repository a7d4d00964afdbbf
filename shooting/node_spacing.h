// Where the shooting nodes of a phase lie in its duration.
//
// A phase of duration T_p with M intervals has nodes at t_p + s_j T_p,
// j = 0..M, with s_0 = 0 and s_M = 1:
//   kUniform  s_j = j / M: every interval T_p / M long.
//   kCosine   s_j = (1 - cos(pi j / M)) / 2 (Chebyshev-Lobatto points): the
//             first and last intervals are (1 - cos(pi / M)) / 2 ~
//             pi^2 / (4 M^2) of the phase, the middle ones up to
//             sin(pi / (2 M)) ~ pi / (2 M), i.e. 1.57x the uniform length.
// Both nest: the nodes of M intervals are every r-th node of r M intervals
// (s_j(M) = s_{r j}(r M)), so a solution continues exactly on a finer grid
// of the same spacing.
//
// Why cosine: the biped's walks push the motor of the leg that leaves the
// ground with an impulse at the phase boundary. Torques are linear over an
// interval, so that impulse is a ramp over the phase's first interval, and
// the cost of transport converges at first order in that interval's length
// (DESIGN.md section 7.18). Cosine nodes make that length O(1 / M^2).
#ifndef CERES_GAIT_SHOOTING_NODE_SPACING_H_
#define CERES_GAIT_SHOOTING_NODE_SPACING_H_

#include <string>

namespace ceres_gait {

enum class NodeSpacing { kUniform, kCosine };
const char* ToString(NodeSpacing spacing);  // "uniform", "cosine"
bool ParseNodeSpacing(const std::string& text, NodeSpacing* spacing);

// s_j: the time of node j of M (0 <= j <= M) as a fraction of the phase.
double NodeFraction(NodeSpacing spacing, int intervals, int node);

// s_{j+1} - s_j: the length of interval j of M as a fraction of the phase.
double IntervalFraction(NodeSpacing spacing, int intervals, int interval);

}  // namespace ceres_gait

#endif  // CERES_GAIT_SHOOTING_NODE_SPACING_H_
