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
// intervals, order 1.83 (DESIGN.md section 7.18). Compare the orders of
// two successive triples.
#ifndef CERES_GAIT_SHOOTING_GRID_EXTRAPOLATION_H_
#define CERES_GAIT_SHOOTING_GRID_EXTRAPOLATION_H_

#include <string>
#include <vector>

#include "shooting/refine.h"

namespace ceres_gait {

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
};

GridExtrapolation ExtrapolateGrid(const std::vector<GridLevel>& grids);

// One line for the refinement's report: "observed order 1.07 from 8, 16, 32
// intervals: extrapolated COT 0.108723; 32 intervals are +1.29 % from it",
// or an empty string when the extrapolation is not valid.
std::string DescribeGridExtrapolation(const GridExtrapolation& extrapolation,
                                      const char* what);

}  // namespace ceres_gait

#endif  // CERES_GAIT_SHOOTING_GRID_EXTRAPOLATION_H_
