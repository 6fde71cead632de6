#pragma once
/// Exact planar tests of the independent checker: segment intersection, point and polygon
/// containment, distances. Written separately from the core's geometry (geometry.hpp) on
/// purpose, so that a bug there cannot hide itself here. Polygons may be convex or not
/// (simple, either orientation); touching counts as intersecting.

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

/// Twice the signed area of the triangle (a, b, c): > 0 counter-clockwise.
double orientation(const Vec2& a, const Vec2& b, const Vec2& c);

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

/// True when the polygon is simple: at least 3 vertices, non-zero area, no two
/// non-adjacent edges sharing a point.
bool isSimplePolygon(const Polygon2& polygon);

}  // namespace pathdeform::check
