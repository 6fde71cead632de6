#pragma once
/// The ground-truth planar geometry: segment intersection, point and polygon containment,
/// distances, polygon validity, on Boost.Geometry. The independent checker, the simulated
/// world (what the robot can hit) and the scenario's obstacle outlines use it; it shares no
/// code with the core's geometry (geometry.hpp), so that a bug there cannot hide itself here.
/// Polygons may be convex or not (simple, either orientation); touching counts as
/// intersecting.

#include <memory>
#include <string>
#include <vector>

#include "pathdeform/types.hpp"

namespace pathdeform::check {

using Polygon2 = std::vector<Vec2>;

/// Axis-aligned box (min x, min y, max x, max y) [m].
struct Box {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  /// Gap between two boxes along the worse axis, 0 when they overlap [m].
  double gap(const Box& other) const;
};
Box boundingBox(const Polygon2& polygon);

/// True when the closed segments [a, b] and [c, d] share a point (crossing, touching, or
/// collinear overlap).
bool segmentsIntersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d);

/// Distance from p to the closed segment [a, b] [m].
double pointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b);
/// Distance between the closed segments [a, b] and [c, d], 0 when they intersect [m].
double segmentSegmentDistance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d);

/// True when p is inside the simple polygon or on its boundary (crossing number, with an
/// explicit boundary test so that the answer on an edge is "inside").
bool pointInOrOnPolygon(const Polygon2& polygon, const Vec2& p);

/// True when two simple polygons share a point: their boundaries intersect, or one contains
/// the other.
bool polygonsIntersect(const Polygon2& a, const Polygon2& b);

/// Distance from p to the closed polygon region, 0 inside or on it [m].
double pointPolygonDistance(const Polygon2& polygon, const Vec2& p);
/// Distance between two closed polygon regions, 0 when they intersect [m].
double polygonDistance(const Polygon2& a, const Polygon2& b);

/// A polygon prepared once for many queries (the obstacles of a world, a placed footprint):
/// Boost.Geometry's counter-clockwise copy and its bounding box. Cheap to copy (shared).
class Outline {
 public:
  Outline() = default;
  explicit Outline(const Polygon2& polygon);
  const Box& box() const { return box_; }
  bool empty() const { return !region_; }

  /// 0 when the regions share a point (touching, crossing, one inside the other), else the
  /// distance between their boundaries [m].
  double distance(const Outline& other) const;
  /// 0 when p is inside or on the outline, else its distance to the boundary [m].
  double distance(const Vec2& p) const;

 private:
  struct Region;
  std::shared_ptr<const Region> region_;
  Box box_;
};

/// Why a polygon cannot be an outline, or "": fewer than 3 vertices, a repeated vertex
/// ("vertex 2 repeats vertex 1"), no area ("zero area"), or edges that meet other than
/// adjacent ones at their shared vertex ("not a simple polygon (edges 0 and 2 cross)",
/// "... overlap)").
std::string polygonProblem(const Polygon2& polygon);
/// True when polygonProblem finds nothing.
bool isSimplePolygon(const Polygon2& polygon);

}  // namespace pathdeform::check
