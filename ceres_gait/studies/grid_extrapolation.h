// How far the finest grid of a refinement is from the grid limit, estimated
// from the last three grids (Richardson / Aitken extrapolation).
//
// With the objective W(h) = W* + C h^p + ... on grids of M, r M and r^2 M
// intervals per phase, the changes d1 = W(rM) - W(M) and d2 = W(r^2 M) -
// W(rM) have the ratio d1 / d2 = r^p, so
//   observed order  p  = log(d1 / d2) / log(r),
//   limit           W* ~ W(r^2 M) + d2 / (r^p - 1) = W(r^2 M) + d2^2 / (d1 -
//   d2).
// This is what a user needs when the grid converges slowly: the biped's
// swap walk converged at first order up to 32 intervals (its torques are cut
// at full positive power inside a phase, faster than one interval, and a
// linear torque resolves the cut within that interval), so a table of
// changes alone overstates how converged the finest grid is. It holds only
// in the asymptotic range: from 8, 16, 32 intervals that walk gave order
// 1.10 and a limit 0.6 % low; from 16, 32, 64, where the cut spans two
// intervals, order 1.83 (docs/experiments/shooting_grids.md, "Grid
// extrapolation"). Compare the orders of two successive triples.
#ifndef CERES_GAIT_STUDIES_GRID_EXTRAPOLATION_H_
#define CERES_GAIT_STUDIES_GRID_EXTRAPOLATION_H_

#include <string>
#include <vector>

#include "ceres_gait/studies/refinement.h"

namespace ceres_gait {

// Largest |p - p_previous| / p of two successive triples for which the
// extrapolation is called steady. The v = 0.75 swap walk's 1.10 then 1.83
// (40 %) is not: its first limit was 0.6 % low. The v = 1.0 run's 2.35 then
// 2.02 (16 %) is: its two limits agree to 1.2e-4 relative, about the finest
// grid's own distance from the limit.
inline constexpr double kSteadyOrderTolerance = 0.25;

struct GridExtrapolation {
  // False when the last three grids do not allow it: fewer than three, other
  // RK4 steps, a ratio of intervals that is not the same integer r >= 2
  // twice, an objective that is not usable or finite, or changes that are
  // zero, of opposite signs, or not shrinking (|d2| >= |d1|).
  bool valid = false;
  int intervals[3] = {0, 0, 0};  // intervals per phase of the three grids
  double order = 0.0;            // p
  double limit = 0.0;            // W*
  // (W(r^2 M) - W*) / |W*|: how far the finest grid is from the limit.
  double finest_error = 0.0;
  // The order of the three grids before the last (grids[n-4 .. n-2]), when
  // those are valid by the same rules.
  bool has_previous_order = false;
  double previous_order = 0.0;
  // has_previous_order and |order - previous_order| <= kSteadyOrderTolerance
  // * order: the grids are in the asymptotic range as far as four can tell.
  bool steady = false;
};

GridExtrapolation ExtrapolateGrid(const std::vector<GridLevel>& grids);

// One line for the refinement's report: "observed order 1.83 from 16, 32, 64
// intervals (1.10 from the three before: not steady, the limit is a guess):
// extrapolated COT 0.109575; 64 intervals are +0.141 % from it", or an empty
// string when the extrapolation is not valid.
std::string DescribeGridExtrapolation(const GridExtrapolation& extrapolation,
                                      const char* what);

}  // namespace ceres_gait

#endif  // CERES_GAIT_STUDIES_GRID_EXTRAPOLATION_H_
