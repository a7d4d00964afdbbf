// ExtrapolateGrid (ceres_gait/studies/grid_extrapolation.h) on objectives that
// follow an exact power law W(M) = W* + C / M^p: Aitken's formula recovers p
// and W* to round-off for any p and refinement ratio; it uses the last three
// grids for the limit, refuses every case in which it would be a guess, and
// with a fourth grid says whether the order has settled.
#include "ceres_gait/studies/grid_extrapolation.h"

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
    int m, int r, double p, double limit, double c, int count = 3) {
  std::vector<GridLevel> grids;
  for (int i = 0; i < count; ++i) {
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
  // The last three grids: a first row of another kind does not matter, and
  // gives no previous order.
  std::vector<GridLevel> grids = PowerLaw(8, 2, 1.0, 0.1088, 0.05);
  grids.insert(grids.begin(), Level(8, 1.0, 8));
  EXPECT_TRUE(ExtrapolateGrid(grids).valid);
  EXPECT_FALSE(ExtrapolateGrid(grids).has_previous_order);
  EXPECT_FALSE(ExtrapolateGrid(grids).steady);
  const std::string line =
      DescribeGridExtrapolation(ExtrapolateGrid(grids), "COT");
  EXPECT_NE(line.find("observed order 1.00 from 8, 16, 32 intervals"),
            std::string::npos)
      << line;
  EXPECT_NE(line.find("COT 0.108800"), std::string::npos) << line;
}

// Four grids of one power law: both triples give its order, so it is
// steady. Four grids whose order grows (the swap walk's COT on 8 to 64
// intervals, docs/experiments/shooting_grids.md: orders 1.10 then 1.83) are
// not.
TEST(GridExtrapolationTest, FourGridsTellWhetherTheOrderHasSettled) {
  const GridExtrapolation power =
      ExtrapolateGrid(PowerLaw(8, 2, 2.0, 0.1088, 0.05, /*count=*/4));
  ASSERT_TRUE(power.valid);
  ASSERT_TRUE(power.has_previous_order);
  EXPECT_NEAR(power.previous_order, 2.0, 1e-8);
  EXPECT_NEAR(power.order, 2.0, 1e-8);
  EXPECT_TRUE(power.steady);
  EXPECT_NE(DescribeGridExtrapolation(power, "W")
                .find("(2.00 from the three before: steady)"),
            std::string::npos)
      << DescribeGridExtrapolation(power, "W");

  const std::vector<GridLevel> walk = {Level(8, 0.114532),
                                       Level(16, 0.111527),
                                       Level(32, 0.110125),
                                       Level(64, 0.109730)};
  const GridExtrapolation e = ExtrapolateGrid(walk);
  ASSERT_TRUE(e.valid);
  ASSERT_TRUE(e.has_previous_order);
  // log(d1 / d2) / log 2 of the two triples, by hand.
  EXPECT_NEAR(e.previous_order,
              std::log2((0.111527 - 0.114532) / (0.110125 - 0.111527)),
              1e-12);
  EXPECT_NEAR(
      e.order, std::log2((0.110125 - 0.111527) / (0.109730 - 0.110125)), 1e-12);
  EXPECT_FALSE(e.steady);
  EXPECT_NE(DescribeGridExtrapolation(e, "COT").find(
                "(1.10 from the three before: not steady"),
            std::string::npos)
      << DescribeGridExtrapolation(e, "COT");

  // The triple before the last must be valid by the same rules.
  std::vector<GridLevel> flipped = walk;
  flipped[0].objective = 0.110;  // the first change flips sign
  EXPECT_TRUE(ExtrapolateGrid(flipped).valid);
  EXPECT_FALSE(ExtrapolateGrid(flipped).has_previous_order);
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
