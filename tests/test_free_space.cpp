// The observed-space grid (reactive/free_space.hpp): ray tracing against exact geometry, the
// polygon tests, the memory, the torus.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <vector>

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

// Exact ranges of a fan of beams against an axis-aligned box (no return: infinity).
std::vector<double> rangesAgainstBox(const Vec2& o, double a0, double da, int beams,
                                     const Vec2& lo, const Vec2& hi) {
  std::vector<double> r(static_cast<std::size_t>(beams), std::numeric_limits<double>::infinity());
  for (int i = 0; i < beams; ++i) {
    const Vec2 d(std::cos(a0 + i * da), std::sin(a0 + i * da));
    double t0 = 0.0, t1 = 1e9;
    bool hit = true;
    for (int k = 0; k < 2 && hit; ++k) {
      if (std::abs(d[k]) < 1e-15) {
        hit = o[k] >= lo[k] && o[k] <= hi[k];
        continue;
      }
      double ta = (lo[k] - o[k]) / d[k], tb = (hi[k] - o[k]) / d[k];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta), t1 = std::min(t1, tb);
      hit = t0 <= t1;
    }
    if (hit) r[static_cast<std::size_t>(i)] = t0;
  }
  return r;
}

// The hazard the margin closes (issue 12, a campaign collision on Willow Garage): beams that
// pass just above a box's face mark the cells the face runs through as observed, although
// the box fills part of them. A footprint 4 mm above the face then lies on observed cells
// only. The box's interior, where no beam goes, is within the margin of that footprint; no
// point the sensor hit lies near it, so the footprint is refused. 10 cm above the face, and
// 5 cm above a face the beams did hit, the footprint is accepted.
TEST(FreeSpace, AMarginRefusesAFootprintOnCellsABoxPartlyFills) {
  const Vec2 lo(0.0, 0.0), hi(0.5, 0.42);  // the face y = 0.42 runs through the cells' middle
  const Vec2 o(-3.0, 0.3);  // a sensor to the west, a little below the face: the beams that
                            // miss the box rise over its face, none hits it
  const double a0 = -0.1, da = 0.4 / 4000;
  std::vector<double> r = rangesAgainstBox(o, a0, da, 4001, lo, hi);
  LaserScan scan;
  scan.pose = Pose2{o, 0.0};
  scan.angle_min = a0;
  scan.angle_increment = da;
  scan.range_max = 8.0;
  scan.ranges = r;
  FreeSpace seen(0.05, 10.0);
  seen.addScan(1.0, scan, 8.0);
  std::vector<Vec2> hits;
  for (std::size_t i = 0; i < r.size(); ++i)
    if (std::isfinite(r[i])) {
      const double a = a0 + double(i) * da;
      hits.push_back(o + r[i] * Vec2(std::cos(a), std::sin(a)));
    }
  const auto explained = [&hits](const Vec2& c) {
    for (const Vec2& h : hits)
      if ((h - c).norm() <= 0.15) return true;
    return false;
  };
  const auto footprint = [](double x0, double y0) {
    return std::vector<Vec2>{{x0, y0}, {x0 + 0.5, y0}, {x0 + 0.5, y0 + 0.43}, {x0, y0 + 0.43}};
  };
  const std::vector<Vec2> grazing = footprint(0.1, 0.424);
  EXPECT_TRUE(seen.covers(grazing, 0.0)) << "the hazard: every cell under it reads observed";
  EXPECT_FALSE(seen.covers(grazing, 0.0, 0.075, explained));
  EXPECT_FALSE(seen.covers(grazing, 0.0, 0.075, nullptr));
  EXPECT_TRUE(seen.covers(footprint(0.1, 0.52), 0.0, 0.075, explained)) << "10 cm above";

  // Seen from above, the face is hit along its length: the unobserved cells beside a
  // footprint 5 cm above it are explained by the hits.
  const Vec2 top(0.25, 3.0);
  std::vector<double> r2 = rangesAgainstBox(top, -M_PI / 2 - 0.6, 1.2 / 600, 601, lo, hi);
  scan.pose = Pose2{top, 0.0};
  scan.angle_min = -M_PI / 2 - 0.6;
  scan.angle_increment = 1.2 / 600;
  scan.ranges = r2;
  FreeSpace above(0.05, 10.0);
  above.addScan(1.0, scan, 8.0);
  hits.clear();
  for (std::size_t i = 0; i < r2.size(); ++i)
    if (std::isfinite(r2[i])) {
      const double a = scan.angle_min + double(i) * scan.angle_increment;
      hits.push_back(top + r2[i] * Vec2(std::cos(a), std::sin(a)));
    }
  const std::vector<Vec2> beside = footprint(0.0, 0.47);
  EXPECT_FALSE(above.covers(beside, 0.0, 0.075, nullptr)) << "the face's cells are unobserved";
  EXPECT_TRUE(above.covers(beside, 0.0, 0.075, explained));
  EXPECT_TRUE(above.covers(beside, 0.0, 0.0, nullptr));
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

// coverTime answers covers as a time: covered at `since` exactly when it is >= since, and, while
// the grid's version does not change, covered for every later `since` up to it; a hit, or a
// slot taken by a far cell, changes the version. Random scans, polygons, margins and times.
// coverTime asked cell by cell, as written first: every cell of the box grown by the margin,
// its centre tested against every edge.
double coverTimeByCells(const FreeSpace& seen, const std::vector<Vec2>& poly, double since,
                        double margin, const std::function<bool(const Vec2&)>& explained) {
  const double never = -std::numeric_limits<double>::infinity(), cell = seen.cell();
  const auto inside = [&poly](const Vec2& p) {
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vec2 e = poly[(i + 1) % poly.size()] - poly[i], d = p - poly[i];
      if (e.x() * d.y() - e.y() * d.x() < 0.0) return false;
    }
    return true;
  };
  const auto distance = [&](const Vec2& p) {
    if (inside(p)) return 0.0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vec2 a = poly[i], e = poly[(i + 1) % poly.size()] - a;
      const double t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (p - (a + t * e)).norm());
    }
    return best;
  };
  Vec2 lo = poly[0], hi = poly[0];
  for (const Vec2& v : poly) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Vec2 mid = 0.5 * (lo + hi);
  lo.array() -= margin, hi.array() += margin;
  bool any = false;
  double oldest = std::numeric_limits<double>::infinity();
  for (long iy = long(std::floor(lo.y() / cell)); iy <= long(std::floor(hi.y() / cell)); ++iy)
    for (long ix = long(std::floor(lo.x() / cell)); ix <= long(std::floor(hi.x() / cell)); ++ix) {
      const Vec2 c((ix + 0.5) * cell, (iy + 0.5) * cell);
      const double t = seen.observed(c);
      if (inside(c)) {
        any = true;
        if (!(t >= since)) return never;
        oldest = std::min(oldest, t);
      } else if (margin > 0.0) {
        if (t >= since) {
          if (distance(c) <= margin) oldest = std::min(oldest, t);
        } else if (distance(c) <= margin && !explained(c)) {
          return never;
        }
      }
    }
  if (!any) return seen.observed(mid) >= since ? std::min(oldest, seen.observed(mid)) : never;
  return oldest;
}

// The row runs of coverTime give exactly the answer of the cell-by-cell test: random convex
// polygons (boxes, hexagons, some smaller than a cell, some across the torus' seam) over
// random scans, with and without a margin.
TEST(FreeSpace, CoverTimeAgreesWithACellByCellTest) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0), angle(-M_PI, M_PI), len(0.2, 3.0);
  std::vector<double> ranges(120);
  int covered = 0, refused = 0;
  for (int trial = 0; trial < 400; ++trial) {
    FreeSpace seen(0.05, 3.0);
    // Near the origin, or far off it (the slots wrap).
    const Vec2 at = trial % 4 == 0 ? Vec2(1234.56, -987.65) : Vec2(0.0, 0.0);
    for (int k = 0; k < 5; ++k) {
      for (double& r : ranges) r = len(rng);
      LaserScan scan = oneBeam(at + Vec2(u(rng), u(rng)), angle(rng), 3.0, ranges);
      scan.angle_increment = 2.0 * M_PI / double(ranges.size());
      seen.addScan(1.0 + k, scan, 3.0);
    }
    const Vec2 c = at + 0.7 * Vec2(u(rng), u(rng));
    const double a = angle(rng), r = trial % 5 == 0 ? 0.02 : 0.1 + 0.5 * (u(rng) + 1.0);
    std::vector<Vec2> poly;
    const int sides = trial % 2 == 0 ? 4 : 6;
    for (int i = 0; i < sides; ++i) {
      const double phi = a + 2.0 * M_PI * i / sides;
      poly.push_back(c + Vec2(r * std::cos(phi), (trial % 3 == 0 ? 0.5 : 1.0) * r * std::sin(phi)));
    }
    const double margin = trial % 3 == 1 ? 0.0 : 0.075;
    const double cut = at.x() + u(rng);
    const auto explained = [cut](const Vec2& p) { return p.x() > cut; };
    for (double since : {0.5, 1.5, 3.0, 4.5, 5.0}) {
      const double expected = coverTimeByCells(seen, poly, since, margin, explained);
      ASSERT_EQ(seen.coverTime(poly, since, margin, explained), expected)
          << trial << " " << since;
      (expected >= since ? covered : refused)++;
    }
  }
  EXPECT_GT(covered, 200);
  EXPECT_GT(refused, 200);
}

TEST(FreeSpace, CoverTimeIsCoversAsATimeAndALowerBoundWhileTheVersionHolds) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.5, 1.5), angle(-M_PI, M_PI), len(0.2, 3.0);
  std::vector<double> ranges(90);
  int covered = 0, refused = 0;
  for (int trial = 0; trial < 300; ++trial) {
    FreeSpace seen(0.05, 4.0);
    for (int k = 0; k < 6; ++k) {  // scans from here and there at times 1..6
      for (double& r : ranges) r = len(rng);
      LaserScan scan = oneBeam(Vec2(u(rng), u(rng)), angle(rng), 3.5, ranges);
      scan.angle_increment = 2.0 * M_PI / double(ranges.size());
      seen.addScan(1.0 + k, scan, 3.5);
    }
    // A box of random size, pose and margin; some band cells explained.
    const Vec2 c(0.5 * u(rng), 0.5 * u(rng));
    const double a = angle(rng), w = 0.05 + 0.2 * (u(rng) + 1.5), h = 0.05 + 0.1 * (u(rng) + 1.5);
    const Vec2 ex(std::cos(a), std::sin(a)), ey(-std::sin(a), std::cos(a));
    const std::vector<Vec2> box = {c - w * ex - h * ey, c + w * ex - h * ey, c + w * ex + h * ey,
                                   c - w * ex + h * ey};
    const double margin = trial % 3 == 0 ? 0.0 : 0.075;
    const auto explained = [](const Vec2& p) { return p.x() > 0.3; };
    const std::uint64_t version = seen.version();
    for (double since : {0.5, 1.0, 2.5, 4.0, 5.5, 6.0, 6.5}) {
      const double T = seen.coverTime(box, since, margin, explained);
      ASSERT_EQ(T >= since, seen.covers(box, since, margin, explained)) << trial << " " << since;
      if (!(T >= since)) {
        ++refused;
        continue;
      }
      ++covered;
      for (double later = since; later <= std::min(T, 7.0); later += 0.25)
        EXPECT_TRUE(seen.covers(box, later, margin, explained)) << trial << " " << later;
    }
    EXPECT_EQ(seen.version(), version);  // asking changes nothing
  }
  EXPECT_GT(covered, 50);
  EXPECT_GT(refused, 50);

  // A hit in an observed cell loses an observation: the version changes. A beam over cells
  // observed before, and a polygon marking them again, do not.
  FreeSpace seen(0.1, 5.0);
  seen.addScan(1.0, oneBeam(Vec2(0.01, 0.01), 0.0, 4.0, {4.0}), 4.0);  // no return: all free
  const std::uint64_t v = seen.version();
  seen.addScan(2.0, oneBeam(Vec2(0.01, 0.01), 0.0, 4.0, {4.0}), 4.0);
  const std::vector<Vec2> square = {{0.0, 0.0}, {0.3, 0.0}, {0.3, 0.1}, {0.0, 0.1}};
  seen.addPolygon(3.0, square);
  EXPECT_EQ(seen.version(), v);
  seen.addScan(4.0, oneBeam(Vec2(0.01, 0.01), 0.0, 4.0, {2.05}), 4.0);  // a hit at x = 2.06
  EXPECT_NE(seen.version(), v);
}

}  // namespace
}  // namespace pathdeform::reactive
