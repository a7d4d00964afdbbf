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
// Why cosine: torques are linear over an interval, so an impulse at a phase
// boundary (the biped's swap walk yanks the length motor of the leg that
// leaves the ground: a ramp over the phase's first interval with the same
// area, 0.26, on 8, 16 and 32 intervals) costs in proportion to that
// interval's length, which cosine nodes make O(1 / M^2). Measured on that
// walk (v = 0.75, RK4 4; docs/experiments/shooting_grids.md) it is not what
// limits the grid convergence: COT 0.116335 on 8 cosine intervals against
// 0.114532 uniform, 0.111533 on 16 against 0.111527. The first-order
// convergence comes from a torque cut inside the stance, at full positive
// power, that a fixed spacing resolves only once its intervals are shorter than
// the cut. Uniform stays the default.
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
