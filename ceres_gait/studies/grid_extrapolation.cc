// Extrapolation of a refinement's objective to the grid limit
// (ceres_gait/studies/grid_extrapolation.h).
#include "ceres_gait/studies/grid_extrapolation.h"

#include <cmath>
#include <cstdio>

namespace ceres_gait {

namespace {

// Aitken's extrapolation of grids[end - 3 .. end - 1].
GridExtrapolation ExtrapolateTriple(const std::vector<GridLevel>& grids,
                                    size_t end) {
  GridExtrapolation result;
  if (end < 3 || end > grids.size()) return result;
  const GridLevel* level[3] = {
      &grids[end - 3], &grids[end - 2], &grids[end - 1]};
  for (const GridLevel* l : level) {
    if (!l->usable || !std::isfinite(l->objective) ||
        l->substeps != level[0]->substeps || l->intervals_per_phase < 1) {
      return result;
    }
  }
  const int m0 = level[0]->intervals_per_phase;
  const int m1 = level[1]->intervals_per_phase;
  const int m2 = level[2]->intervals_per_phase;
  if (m1 % m0 != 0 || m2 % m1 != 0) return result;
  const int r = m1 / m0;
  if (r < 2 || m2 / m1 != r) return result;
  const double d1 = level[1]->objective - level[0]->objective;
  const double d2 = level[2]->objective - level[1]->objective;
  if (d1 == 0.0 || d2 == 0.0 || (d1 > 0.0) != (d2 > 0.0) ||
      std::abs(d2) >= std::abs(d1)) {
    return result;
  }
  result.valid = true;
  result.intervals[0] = m0;
  result.intervals[1] = m1;
  result.intervals[2] = m2;
  result.order = std::log(d1 / d2) / std::log(double(r));
  result.limit = level[2]->objective + d2 * d2 / (d1 - d2);
  result.finest_error =
      (level[2]->objective - result.limit) / std::abs(result.limit);
  return result;
}

}  // namespace

GridExtrapolation ExtrapolateGrid(const std::vector<GridLevel>& grids) {
  GridExtrapolation result = ExtrapolateTriple(grids, grids.size());
  if (!result.valid || grids.size() < 4) return result;
  const GridExtrapolation previous = ExtrapolateTriple(grids, grids.size() - 1);
  // Its RK4 steps equal the last triple's: the two share two grids.
  if (!previous.valid) return result;
  result.has_previous_order = true;
  result.previous_order = previous.order;
  result.steady = std::abs(result.order - previous.order) <=
                  kSteadyOrderTolerance * std::abs(result.order);
  return result;
}

std::string DescribeGridExtrapolation(const GridExtrapolation& extrapolation,
                                      const char* what) {
  if (!extrapolation.valid) return std::string();
  char previous[128] = "";
  if (extrapolation.has_previous_order) {
    std::snprintf(
        previous,
        sizeof(previous),
        " (%.2f from the three before: %s)",
        extrapolation.previous_order,
        extrapolation.steady ? "steady" : "not steady, the limit is a guess");
  }
  char line[384];
  std::snprintf(line,
                sizeof(line),
                "observed order %.2f from %d, %d, %d intervals%s: "
                "extrapolated %s %.6f; %d intervals are %+.3f %% from it",
                extrapolation.order,
                extrapolation.intervals[0],
                extrapolation.intervals[1],
                extrapolation.intervals[2],
                previous,
                what,
                extrapolation.limit,
                extrapolation.intervals[2],
                100.0 * extrapolation.finest_error);
  return line;
}

}  // namespace ceres_gait
