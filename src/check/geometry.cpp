// The ground-truth planar geometry (the checker, the simulated world, the scenario's obstacle
// outlines) on Boost.Geometry. Nothing here calls the core's geometry.

#include "pathdeform/check/geometry.hpp"

// Boost 1.74's rescale policy trips GCC 12's -Wmaybe-uninitialized in its own templates.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <boost/geometry/geometries/segment.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>

namespace pathdeform::check {

namespace bg = boost::geometry;

namespace {

using Point = bg::model::d2::point_xy<double>;
using Segment = bg::model::segment<Point>;
// Counter-clockwise, open (the last vertex is not repeated), as the project's polygons.
using Area = bg::model::polygon<Point, false, false>;

Point point(const Vec2& v) { return {v.x(), v.y()}; }
Segment segment(const Vec2& a, const Vec2& b) { return {point(a), point(b)}; }

/// The polygon as Boost.Geometry's region, counter-clockwise whatever its input orientation.
Area area(const Polygon2& polygon) {
  Area r;
  r.outer().reserve(polygon.size());
  for (const Vec2& v : polygon) r.outer().push_back(point(v));
  if (bg::area(r) < 0.0) std::reverse(r.outer().begin(), r.outer().end());
  return r;
}

}  // namespace

double Box::gap(const Box& o) const {
  return std::max({o.x0 - x1, x0 - o.x1, o.y0 - y1, y0 - o.y1, 0.0});
}

Box boundingBox(const Polygon2& polygon) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Box b{inf, inf, -inf, -inf};
  for (const Vec2& v : polygon) {
    b.x0 = std::min(b.x0, v.x());
    b.y0 = std::min(b.y0, v.y());
    b.x1 = std::max(b.x1, v.x());
    b.y1 = std::max(b.y1, v.y());
  }
  return b;
}

bool segmentsIntersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  return bg::intersects(segment(a, b), segment(c, d));
}

double pointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  return bg::distance(point(p), segment(a, b));
}

double segmentSegmentDistance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  return bg::distance(segment(a, b), segment(c, d));
}

bool pointInOrOnPolygon(const Polygon2& polygon, const Vec2& p) {
  if (polygon.size() < 3) return false;
  return bg::covered_by(point(p), area(polygon));
}

bool polygonsIntersect(const Polygon2& a, const Polygon2& b) {
  if (a.size() < 3 || b.size() < 3) return false;
  if (boundingBox(a).gap(boundingBox(b)) > 0.0) return false;
  return bg::intersects(area(a), area(b));
}

double pointPolygonDistance(const Polygon2& polygon, const Vec2& p) {
  if (polygon.empty()) return std::numeric_limits<double>::infinity();
  // Boost.Geometry's point-to-polygon distance is 0 inside (covered_by), the boundary's
  // distance outside.
  return bg::distance(point(p), area(polygon));
}

double polygonDistance(const Polygon2& a, const Polygon2& b) {
  // 0 when they intersect (one inside the other included), else the boundaries' distance.
  return Outline(a).distance(Outline(b));
}

struct Outline::Region {
  Area area;
};

Outline::Outline(const Polygon2& polygon)
    : region_(polygon.size() >= 3 ? std::make_shared<const Region>(Region{area(polygon)})
                                  : nullptr),
      box_(boundingBox(polygon)) {}

double Outline::distance(const Outline& other) const {
  if (!region_ || !other.region_) return std::numeric_limits<double>::infinity();
  const auto& a = region_->area.outer();
  const auto& b = other.region_->area.outer();
  // Only regions whose boxes overlap can share a point (Boost's own areal distance tests
  // that first too, through a costlier partition of both outlines).
  // The regions share a point when two edges do (comparable distance 0: Boost's segment
  // predicates), or else when one lies inside the other (a vertex covered by the other).
  // Edge against edge is cheaper than Boost's areal algorithms for footprints of a few
  // vertices, and the nearest points of disjoint regions lie on those edges anyway.
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < a.size() && best > 0.0; ++i) {
    const Segment e(a[i], a[(i + 1) % a.size()]);
    for (std::size_t j = 0; j < b.size() && best > 0.0; ++j)
      best = std::min(best, bg::comparable_distance(e, Segment(b[j], b[(j + 1) % b.size()])));
  }
  if (best == 0.0) return 0.0;
  if (box_.gap(other.box_) == 0.0 &&
      (bg::covered_by(a.front(), other.region_->area) || bg::covered_by(b.front(), region_->area)))
    return 0.0;
  return std::sqrt(best);
}

double Outline::distance(const Vec2& p) const {
  if (!region_) return std::numeric_limits<double>::infinity();
  return bg::distance(point(p), region_->area);
}

std::string polygonProblem(const Polygon2& polygon) {
  const std::size_t m = polygon.size();
  if (m < 3) return "fewer than 3 vertices";
  // Repeated vertices, by sorting (outlines have up to 10,000 vertices).
  std::vector<std::size_t> order(m);
  for (std::size_t i = 0; i < m; ++i) order[i] = i;
  auto key = [&](std::size_t i) { return std::tuple(polygon[i].x(), polygon[i].y(), i); };
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return key(a) < key(b); });
  for (std::size_t r = 1; r < m; ++r)
    if (polygon[order[r]] == polygon[order[r - 1]])
      return "vertex " + std::to_string(order[r]) + " repeats vertex " +
             std::to_string(order[r - 1]);
  const Area r = area(polygon);
  double scale = 0.0;
  for (const Vec2& v : polygon) scale = std::max(scale, v.squaredNorm());
  if (!(std::abs(bg::area(r)) > 1e-12 * std::max(scale, 1e-300))) return "zero area";
  if (bg::is_valid(r)) return {};
  // Not valid: a self-intersection or a spike (adjacent edges folding back). Name two edges
  // that meet other than at a shared vertex.
  auto fault = [](std::size_t i, std::size_t j, const char* what) {
    return "not a simple polygon (edges " + std::to_string(std::min(i, j)) + " and " +
           std::to_string(std::max(i, j)) + " " + what + ")";
  };
  auto next = [m](std::size_t i) { return (i + 1) % m; };
  auto edge = [&](std::size_t i) { return segment(polygon[i], polygon[next(i)]); };
  for (std::size_t i = 0; i < m; ++i)  // adjacent edges overlap: a far end on the other edge
    if (bg::distance(point(polygon[next(next(i))]), edge(i)) == 0.0 ||
        bg::distance(point(polygon[i]), edge(next(i))) == 0.0)
      return fault(i, next(i), "overlap");
  // Edges in order of their smallest x: only pairs whose x ranges overlap can meet.
  auto xmin = [&](std::size_t i) { return std::min(polygon[i].x(), polygon[next(i)].x()); };
  auto xmax = [&](std::size_t i) { return std::max(polygon[i].x(), polygon[next(i)].x()); };
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return xmin(a) < xmin(b); });
  for (std::size_t a = 0; a < m; ++a)
    for (std::size_t b = a + 1; b < m && xmin(order[b]) <= xmax(order[a]); ++b) {
      const std::size_t i = order[a], j = order[b];
      if (next(i) == j || next(j) == i) continue;  // adjacent: they share a vertex
      if (bg::intersects(edge(i), edge(j))) return fault(i, j, "cross");
    }
  return "not a simple polygon";
}

bool isSimplePolygon(const Polygon2& polygon) { return polygonProblem(polygon).empty(); }

}  // namespace pathdeform::check
