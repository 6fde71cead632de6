// Convexity, closest boundary points (against a dense brute force) and point-in-polygon.

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace pathdeform {
namespace {

TEST(Geometry, ConvexityAndOrientation) {
  EXPECT_TRUE(isConvexCounterClockwise(test::box(0, 0, 1, 1)));
  Polygon cw = test::box(0, 0, 1, 1);
  std::reverse(cw.begin(), cw.end());
  EXPECT_FALSE(isConvexCounterClockwise(cw));
  EXPECT_FALSE(isConvexCounterClockwise({{0, 0}, {2, 0}, {1, 0.2}, {2, 2}, {0, 2}}));  // notch
  EXPECT_FALSE(isConvexCounterClockwise({{0, 0}, {1, 0}}));
  EXPECT_FALSE(isConvexCounterClockwise({{0, 0}, {1, 0}, {1, 0}, {1, 1}}));  // repeated vertex
  EXPECT_FALSE(isConvexCounterClockwise({{0, 0}, {1, 0}, {2, 0}}));          // zero area
  // A pentagram: every turn is left, but it winds twice.
  Polygon star;
  for (int i = 0; i < 5; ++i)
    star.emplace_back(std::cos(4 * M_PI * i / 5), std::sin(4 * M_PI * i / 5));
  EXPECT_FALSE(isConvexCounterClockwise(star));
  EXPECT_TRUE(isConvexCounterClockwise({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {0, 1}}));  // collinear
}

TEST(Geometry, ClosestBoundaryPointMatchesDenseSampling) {
  std::mt19937 rng(test::seed());
  const Polygon hexagon = {{1, 0}, {0.5, 0.8}, {-0.5, 0.8}, {-1, 0}, {-0.5, -0.8}, {0.5, -0.8}};
  const std::vector<Vec2> dense = sampleBoundary(hexagon, 1e-4);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec p = test::randomVector(rng, 2, -2.0, 2.0);
    const BoundaryPoint bp = closestBoundaryPoint(hexagon, Vec2(p));
    double best = 1e9;
    for (const Vec2& d : dense) best = std::min(best, (d - Vec2(p)).norm());
    EXPECT_NEAR(bp.distance, best, 1e-4);
    EXPECT_EQ(bp.inside, pointInPolygon(hexagon, Vec2(p)));
    EXPECT_NEAR((bp.point - Vec2(p)).norm(), bp.distance, 1e-12);
  }
}

TEST(Geometry, SampleBoundarySpacing) {
  const auto pts = sampleBoundary(test::box(3.85, 0.15, 4.15, 0.45), 0.3 / 7 + 1e-9);
  EXPECT_EQ(pts.size(), 28u);  // the 28-point box of spec §14
  for (std::size_t i = 0; i < pts.size(); ++i)
    EXPECT_LE((pts[(i + 1) % pts.size()] - pts[i]).norm(), 0.3 / 7 + 1e-6);
}

TEST(Geometry, BodyBoundingCircleContainsThePolygon) {
  const Body b(1, test::box(-1.4, -0.35, -0.3, 0.35));
  for (const Vec2& v : b.polygon) EXPECT_LE((v - b.center).norm(), b.radius + 1e-12);
  EXPECT_NEAR(b.center.x(), -0.85, 1e-12);
}

}  // namespace
}  // namespace pathdeform
