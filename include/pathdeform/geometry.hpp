#pragma once
/// Planar geometry: convex polygons, closest points, robot bodies.

#include <string>
#include <vector>

#include "pathdeform/types.hpp"

namespace pathdeform {

/// A polygon as its vertices in order (counter-clockwise for bodies).
using Polygon = std::vector<Vec2>;

/// True when the polygon has at least 3 vertices, is strictly convex or has collinear
/// vertices only, and is counter-clockwise. Repeated vertices are not allowed.
bool isConvexCounterClockwise(const Polygon& polygon);

/// Signed area (positive for counter-clockwise).
double signedArea(const Polygon& polygon);

/// Closest point on the boundary of a convex counter-clockwise polygon to p.
struct BoundaryPoint {
  Vec2 point = Vec2::Zero();  ///< closest boundary point
  double distance = 0.0;      ///< |p - point| (>= 0)
  bool inside = false;        ///< p strictly inside the polygon
};
BoundaryPoint closestBoundaryPoint(const Polygon& convex_ccw, const Vec2& p);

/// Even-odd point-in-polygon test, for any simple polygon.
bool pointInPolygon(const Polygon& polygon, const Vec2& p);

/// Distance from p to the segment [a, b] [m].
double pointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b);

/// Signed distance between a convex polygon and a simple polygon (any orientation, convex or
/// not), both in the same frame [m]: their distance when disjoint; when they overlap, minus
/// the deepest penetration of a vertex of either into the other (0 when only edges cross).
/// Exact, O(|a| |b|).
double signedPolygonDistance(const Polygon& convex, const Polygon& simple);

/// Why a polygon's vertices cannot outline a body: a repeated vertex ("vertex 2 repeats
/// vertex 1") or no area ("zero area"), or "". (Obstacle outlines, which may be non-convex,
/// are the ground-truth geometry's: check::polygonProblem.)
std::string repeatedVertexProblem(const Polygon& polygon);
std::string zeroAreaProblem(const Polygon& polygon);
/// Why a polygon cannot be a body ("vertex ... repeats", "zero area", "not convex"), or "";
/// a clockwise convex polygon is reversed to counter-clockwise.
std::string convexBodyProblem(Polygon& polygon);

/// Points on the boundary of a polygon, at most `spacing` apart, vertices included [m].
std::vector<Vec2> sampleBoundary(const Polygon& polygon, double spacing);

/// A rigid body of the robot: a convex polygon fixed in a body frame of the model.
struct Body {
  int frame = 0;                ///< frame index in the model (0 = robot)
  Polygon polygon;              ///< vertices p_FV in the frame [m], counter-clockwise
  Vec2 box_min = Vec2::Zero();  ///< bounding box of the polygon, in the frame [m]
  Vec2 box_max = Vec2::Zero();
  Vec2 center = Vec2::Zero();  ///< centre of the bounding box, in the frame [m]
  double radius = 0.0;         ///< bounding circle about `center` [m]

  Body() = default;
  Body(int frame, Polygon polygon);
};

}  // namespace pathdeform
