// ExtrapolateGrid (shooting/grid_extrapolation.h) on objectives that follow
// an exact power law W(M) = W* + C / M^p: Aitken's formula recovers p and W*
// to round-off for any p and refinement ratio; it uses the last three grids
// only, and refuses every case in which it would be a guess.
#include "shooting/grid_extrapolation.h"

#include <cmath>
#include <string>
#include <vector>

#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

GridLevel Level(int intervals, double objective, int substeps = 4) {
  GridLevel level;
  level.intervals_per_phase = intervals;
  level.substeps = substeps;
  level.objective = objective;
  level.usable = true;
  return level;
}

std::vector<GridLevel> PowerLaw(
    int m, int r, double p, double limit, double c) {
  std::vector<GridLevel> grids;
  for (int i = 0; i < 3; ++i) {
    grids.push_back(Level(m, limit + c * std::pow(double(m), -p)));
    m *= r;
  }
  return grids;
}

TEST(GridExtrapolationTest, RecoversOrderAndLimitOfAPowerLaw) {
  for (int r : {2, 3}) {
    for (double p : {1.0, 2.0, 4.0}) {
      for (double c : {0.05, -0.02}) {
        const GridExtrapolation e =
            ExtrapolateGrid(PowerLaw(8, r, p, 0.1088, c));
        ASSERT_TRUE(e.valid) << r << " " << p << " " << c;
        EXPECT_NEAR(e.order, p, 1e-8);
        EXPECT_NEAR(e.limit, 0.1088, 1e-12);
        const double finest = 0.1088 + c * std::pow(8.0 * r * r, -p);
        EXPECT_NEAR(e.finest_error, (finest - 0.1088) / 0.1088, 1e-10);
        EXPECT_EQ(e.intervals[0], 8);
        EXPECT_EQ(e.intervals[2], 8 * r * r);
      }
    }
  }
  // The last three grids: a first row of another kind does not matter.
  std::vector<GridLevel> grids = PowerLaw(8, 2, 1.0, 0.1088, 0.05);
  grids.insert(grids.begin(), Level(8, 1.0, 8));
  EXPECT_TRUE(ExtrapolateGrid(grids).valid);
  const std::string line =
      DescribeGridExtrapolation(ExtrapolateGrid(grids), "COT");
  EXPECT_NE(line.find("observed order 1.00 from 8, 16, 32 intervals"),
            std::string::npos)
      << line;
  EXPECT_NE(line.find("COT 0.108800"), std::string::npos) << line;
}

TEST(GridExtrapolationTest, RefusesWhatWouldBeAGuess) {
  const std::vector<GridLevel> good = PowerLaw(8, 2, 1.0, 0.1088, 0.05);
  ASSERT_TRUE(ExtrapolateGrid(good).valid);
  std::vector<GridLevel> g(good.begin(), good.begin() + 2);
  EXPECT_FALSE(ExtrapolateGrid(g).valid) << "two grids";
  g = good;
  g[1].substeps = 8;
  EXPECT_FALSE(ExtrapolateGrid(g).valid) << "other RK4 steps";
  g = good;
  g[2].usable = false;
  EXPECT_FALSE(ExtrapolateGrid(g).valid) << "not usable";
  g = good;
  g[2].objective = std::nan("");
  EXPECT_FALSE(ExtrapolateGrid(g).valid) << "NaN";
  g = good;
  g[2].intervals_per_phase = 48;
  EXPECT_FALSE(ExtrapolateGrid(g).valid) << "ratios 2 and 3";
  g = good;
  g[1].intervals_per_phase = 8;
  g[2].intervals_per_phase = 8;
  EXPECT_FALSE(ExtrapolateGrid(g).valid) << "the same grid";
  g = good;
  g[2].objective = g[1].objective + 1e-3;  // the change flips sign
  EXPECT_FALSE(ExtrapolateGrid(g).valid) << "opposite signs";
  g = good;
  g[2].objective = g[1].objective - 2.0 * (g[0].objective - g[1].objective);
  EXPECT_FALSE(ExtrapolateGrid(g).valid) << "growing changes";
  g = good;
  g[2].objective = g[1].objective;
  EXPECT_FALSE(ExtrapolateGrid(g).valid) << "no change";
  EXPECT_EQ(DescribeGridExtrapolation(ExtrapolateGrid(g), "W"), "");
}

}  // namespace
}  // namespace ceres_gait
