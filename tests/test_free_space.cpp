// The observed-space grid (reactive/free_space.hpp): ray tracing against exact geometry, the
// polygon tests, the memory, the torus.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pathdeform/reactive/free_space.hpp"

namespace pathdeform::reactive {
namespace {

LaserScan oneBeam(const Vec2& origin, double angle, double range, const std::vector<double>& r) {
  LaserScan scan;
  scan.pose = Pose2{origin, angle};
  scan.angle_min = 0.0;
  scan.angle_increment = 0.0;
  scan.range_max = range;
  scan.ranges = r;
  return scan;
}

// Distance from the centre of cell (ix, iy) to the segment [a, b].
double cellToSegment(double cell, long ix, long iy, const Vec2& a, const Vec2& b) {
  const Vec2 c((ix + 0.5) * cell, (iy + 0.5) * cell), e = b - a;
  const double u = std::clamp((c - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
  return (c - (a + u * e)).norm();
}

// Whether the segment [a, b] passes through the open square of cell (ix, iy) (Liang-Barsky).
bool crosses(double cell, long ix, long iy, const Vec2& a, const Vec2& b) {
  const double eps = 1e-9;
  double t0 = 0.0, t1 = 1.0;
  const Vec2 d = b - a;
  const double lo[2] = {ix * cell + eps, iy * cell + eps};
  const double hi[2] = {(ix + 1) * cell - eps, (iy + 1) * cell - eps};
  for (int k = 0; k < 2; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - a[k]) / d[k], tb = (hi[k] - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta), t1 = std::min(t1, tb);
  }
  return t0 < t1;
}

TEST(FreeSpace, ABeamMarksExactlyTheCellsItCrosses) {
  const double cell = 0.1;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), angle(-M_PI, M_PI), len(0.05, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    FreeSpace seen(cell, 5.0);
    const Vec2 o(u(rng), u(rng));
    const double a = angle(rng), r = len(rng);
    const std::vector<double> ranges = {r};
    seen.addScan(1.0, oneBeam(o, a, 4.0, ranges), 4.0);
    const Vec2 end = o + r * Vec2(std::cos(a), std::sin(a));
    for (long iy = -45; iy <= 45; ++iy)
      for (long ix = -45; ix <= 45; ++ix) {
        const Vec2 c((ix + 0.5) * cell, (iy + 0.5) * cell);
        const bool marked = seen.observed(c) == 1.0;
        const bool hit = ix == std::lround(std::floor(end.x() / cell)) &&
                         iy == std::lround(std::floor(end.y() / cell));
        if (hit)
          EXPECT_FALSE(marked) << "trial " << trial << ": the hit's cell holds the obstacle";
        else if (crosses(cell, ix, iy, o, end))
          EXPECT_TRUE(marked) << "trial " << trial << ": cell " << ix << ", " << iy << " crossed";
        if (marked)
          EXPECT_LE(cellToSegment(cell, ix, iy, o, end), cell * std::sqrt(0.5) + 1e-9)
              << "trial " << trial << ": cell " << ix << ", " << iy << " off the beam";
      }
  }
}

// An obstacle appears where a beam saw free space: the hit makes its cell unobserved again (a
// later beam through it marks it free again), and only that cell.
TEST(FreeSpace, AHitMakesItsCellUnobservedAgain) {
  FreeSpace seen(0.05, 10.0);
  const std::vector<double> far = {4.0}, near = {2.0};
  seen.addScan(1.0, oneBeam(Vec2(0.01, 0.01), 0.0, 6.0, far), 5.0);
  EXPECT_EQ(seen.observed(Vec2(2.0, 0.01)), 1.0);
  seen.addScan(2.0, oneBeam(Vec2(0.01, 0.01), 0.0, 6.0, near), 5.0);
  const double never = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(seen.observed(Vec2(2.01, 0.01)), never);  // the hit at x = 2.01
  EXPECT_EQ(seen.observed(Vec2(1.97, 0.01)), 2.0);    // the cell before it
  EXPECT_EQ(seen.observed(Vec2(1.9, 0.01)), 2.0);
  EXPECT_EQ(seen.observed(Vec2(3.12, 0.01)), 1.0);    // behind it: as the first scan left it
  // A hit beyond the traced range (here 1 m) still clears its cell.
  const std::vector<double> mid = {3.0};
  seen.addScan(3.0, oneBeam(Vec2(0.01, 0.01), 0.0, 9.0, mid), 1.0);
  EXPECT_EQ(seen.observed(Vec2(3.01, 0.01)), never);
  EXPECT_EQ(seen.observed(Vec2(0.9, 0.01)), 3.0);
  EXPECT_EQ(seen.observed(Vec2(1.9, 0.01)), 2.0);
  seen.addScan(4.0, oneBeam(Vec2(0.01, 0.01), 0.0, 6.0, far), 5.0);
  EXPECT_EQ(seen.observed(Vec2(2.01, 0.01)), 4.0);  // the obstacles left: free again
  EXPECT_EQ(seen.observed(Vec2(3.01, 0.01)), 4.0);
}

TEST(FreeSpace, NoReturnMarksUpToTheRangeAndTheTraceStopsAtItsLimit) {
  FreeSpace seen(0.05, 10.0);
  const std::vector<double> none = {std::numeric_limits<double>::infinity()};
  seen.addScan(2.0, oneBeam(Vec2(0.01, 0.01), 0.0, 6.0, none), 3.0);  // traced 3 m only
  EXPECT_EQ(seen.observed(Vec2(2.9, 0.01)), 2.0);
  EXPECT_EQ(seen.observed(Vec2(3.2, 0.01)), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(seen.observed(Vec2(1.0, 0.2)), -std::numeric_limits<double>::infinity());
}

TEST(FreeSpace, CoversAPolygonOnlyWhenEveryCellUnderItWasObservedRecently) {
  FreeSpace seen(0.05, 10.0);
  // A fan of beams from the origin over +-45 degrees, 4 m, no return.
  std::vector<double> ranges(181, std::numeric_limits<double>::infinity());
  LaserScan fan;
  fan.pose = Pose2{Vec2(0.0, 0.0), 0.0};
  fan.angle_min = -M_PI / 4;
  fan.angle_increment = (M_PI / 2) / 180;
  fan.range_max = 4.0;
  fan.ranges = ranges;
  seen.addScan(5.0, fan, 5.0);
  const auto square = [](double x, double y, double h) {
    return std::vector<Vec2>{{x - h, y - h}, {x + h, y - h}, {x + h, y + h}, {x - h, y + h}};
  };
  EXPECT_TRUE(seen.covers(square(2.0, 0.0, 0.3), 0.0));
  EXPECT_TRUE(seen.covers(square(2.0, 0.0, 0.3), 5.0));
  EXPECT_FALSE(seen.covers(square(2.0, 0.0, 0.3), 5.5)) << "observed before `since`";
  EXPECT_FALSE(seen.covers(square(-1.0, 0.0, 0.3), 0.0)) << "behind the sensor";
  EXPECT_FALSE(seen.covers(square(1.0, 1.0, 0.3), 0.0)) << "partly outside the fan";
  // The robot's own body fills its footprint; with a margin, around it too.
  seen.addPolygon(6.0, square(-1.0, 0.0, 0.3));
  EXPECT_TRUE(seen.covers(square(-1.0, 0.0, 0.3), 6.0));
  EXPECT_FALSE(seen.covers(square(-1.0, 0.0, 0.4), 6.0));
  seen.addPolygon(7.0, square(-1.0, 0.0, 0.3), 0.1);
  EXPECT_TRUE(seen.covers(square(-1.0, 0.0, 0.37), 7.0));  // corners 0.099 away
}

TEST(FreeSpace, AFarCellOverwritesItsSlotAndTheNearCellReadsUnobserved) {
  FreeSpace seen(0.1, 2.0);  // the torus is at least 4 m across
  seen.addPolygon(1.0, std::vector<Vec2>{{0.01, 0.01}, {0.09, 0.01}, {0.09, 0.09}, {0.01, 0.09}});
  EXPECT_EQ(seen.observed(Vec2(0.05, 0.05)), 1.0);
  // Some far cell shares the slot: find it by marking cells far away, one after the other.
  for (int i = 1; i < 200; ++i) {
    const Vec2 far(0.05 + 0.1 * i, 0.05);
    seen.addPolygon(2.0, std::vector<Vec2>{far + Vec2(-0.04, -0.04), far + Vec2(0.04, -0.04),
                                           far + Vec2(0.04, 0.04), far + Vec2(-0.04, 0.04)});
    EXPECT_EQ(seen.observed(far), 2.0);
  }
  EXPECT_EQ(seen.observed(Vec2(0.05, 0.05)), -std::numeric_limits<double>::infinity());
  EXPECT_THROW(FreeSpace(0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(FreeSpace(0.001, 1e4), std::invalid_argument);
}

}  // namespace
}  // namespace pathdeform::reactive
