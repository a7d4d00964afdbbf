// NodeSpacing (ceres_gait/shooting/node_spacing.h): both spacings start at 0,
// end at 1 and increase; the cosine nodes are the Chebyshev-Lobatto points (1 -
// cos(pi j / M)) / 2, computed here from that formula; both nest under any
// integer refinement, which the continuation on a finer grid needs.
#include "ceres_gait/shooting/node_spacing.h"

#include <cmath>
#include <string>

#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

TEST(NodeSpacingTest, EndsOrderAndTheChebyshevFormula) {
  for (NodeSpacing spacing : {NodeSpacing::kUniform, NodeSpacing::kCosine}) {
    for (int m = 1; m <= 64; ++m) {
      EXPECT_EQ(NodeFraction(spacing, m, 0), 0.0);
      EXPECT_EQ(NodeFraction(spacing, m, m), 1.0);
      double sum = 0.0;
      for (int j = 0; j < m; ++j) {
        EXPECT_GT(IntervalFraction(spacing, m, j), 0.0) << m << " " << j;
        sum += IntervalFraction(spacing, m, j);
        const double expected = spacing == NodeSpacing::kUniform
                                    ? double(j) / m
                                    : 0.5 * (1.0 - std::cos(M_PI * j / m));
        EXPECT_NEAR(NodeFraction(spacing, m, j), expected, 1e-15);
        // Symmetric about the middle of the phase.
        EXPECT_NEAR(
            NodeFraction(spacing, m, j) + NodeFraction(spacing, m, m - j),
            1.0,
            1e-15);
      }
      // Up to M roundings (uniform: M times the rounded 1 / M).
      EXPECT_NEAR(sum, 1.0, m * 2.3e-16);
    }
  }
  // The cosine grid's end intervals shrink like 1 / M^2 (pi^2 / (4 M^2)),
  // its widest is pi / 2 times the uniform one's in the limit.
  const int m = 32;
  EXPECT_NEAR(IntervalFraction(NodeSpacing::kCosine, m, 0) * m * m,
              M_PI * M_PI / 4.0,
              0.01);
  EXPECT_NEAR(
      IntervalFraction(NodeSpacing::kCosine, m, m / 2) * m, M_PI / 2.0, 0.01);
}

TEST(NodeSpacingTest, NodesNestUnderRefinement) {
  for (NodeSpacing spacing : {NodeSpacing::kUniform, NodeSpacing::kCosine}) {
    for (int m = 1; m <= 16; ++m) {
      for (int r = 2; r <= 5; ++r) {
        for (int j = 0; j <= m; ++j) {
          EXPECT_NEAR(NodeFraction(spacing, m, j),
                      NodeFraction(spacing, r * m, r * j),
                      1e-15)
              << ToString(spacing) << " " << m << " " << r << " " << j;
        }
      }
    }
  }
}

TEST(NodeSpacingTest, NamesParseBack) {
  for (NodeSpacing spacing : {NodeSpacing::kUniform, NodeSpacing::kCosine}) {
    NodeSpacing parsed = spacing == NodeSpacing::kUniform
                             ? NodeSpacing::kCosine
                             : NodeSpacing::kUniform;
    ASSERT_TRUE(ParseNodeSpacing(ToString(spacing), &parsed));
    EXPECT_EQ(parsed, spacing);
  }
  NodeSpacing parsed = NodeSpacing::kUniform;
  EXPECT_FALSE(ParseNodeSpacing("chebyshev", &parsed));
  EXPECT_FALSE(ParseNodeSpacing("", &parsed));
}

}  // namespace
}  // namespace ceres_gait
