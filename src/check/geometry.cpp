// Exact planar tests of the checker. Nothing here calls the core's geometry.

#include "pathdeform/check/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pathdeform::check {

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

double orientation(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

namespace {

// c lies in the bounding box of [a, b] (used once c is known to be collinear with a, b).
bool withinBox(const Vec2& a, const Vec2& b, const Vec2& c) {
  return std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= c.y() && c.y() <= std::max(a.y(), b.y());
}

int sign(double v) { return (v > 0.0) - (v < 0.0); }

}  // namespace

bool segmentsIntersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const int o1 = sign(orientation(a, b, c)), o2 = sign(orientation(a, b, d));
  const int o3 = sign(orientation(c, d, a)), o4 = sign(orientation(c, d, b));
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;  // proper crossing
  // Touching: an end point on the other segment.
  return (o1 == 0 && withinBox(a, b, c)) || (o2 == 0 && withinBox(a, b, d)) ||
         (o3 == 0 && withinBox(c, d, a)) || (o4 == 0 && withinBox(c, d, b));
}

double pointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 == 0.0) return (p - a).norm();
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

double segmentSegmentDistance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  if (segmentsIntersect(a, b, c, d)) return 0.0;
  // Disjoint segments: the closest pair involves an end point of one of them.
  return std::min({pointSegmentDistance(a, c, d), pointSegmentDistance(b, c, d),
                   pointSegmentDistance(c, a, b), pointSegmentDistance(d, a, b)});
}

bool pointInOrOnPolygon(const Polygon2& polygon, const Vec2& p) {
  const std::size_t m = polygon.size();
  bool inside = false;
  for (std::size_t i = 0, j = m - 1; i < m; j = i++) {
    const Vec2& a = polygon[j];
    const Vec2& b = polygon[i];
    if (orientation(a, b, p) == 0.0 && withinBox(a, b, p)) return true;  // on the boundary
    // Crossing number: the edge straddles the horizontal line through p, to the right of p.
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (x > p.x()) inside = !inside;
    }
  }
  return inside;
}

bool polygonsIntersect(const Polygon2& a, const Polygon2& b) {
  if (a.empty() || b.empty()) return false;
  if (boundingBox(a).gap(boundingBox(b)) > 0.0) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Vec2& a0 = a[i];
    const Vec2& a1 = a[(i + 1) % a.size()];
    for (std::size_t j = 0; j < b.size(); ++j)
      if (segmentsIntersect(a0, a1, b[j], b[(j + 1) % b.size()])) return true;
  }
  // Boundaries disjoint: they intersect only when one lies inside the other.
  return pointInOrOnPolygon(b, a.front()) || pointInOrOnPolygon(a, b.front());
}

double pointPolygonDistance(const Polygon2& polygon, const Vec2& p) {
  if (pointInOrOnPolygon(polygon, p)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < polygon.size(); ++i)
    best = std::min(best, pointSegmentDistance(p, polygon[i], polygon[(i + 1) % polygon.size()]));
  return best;
}

double polygonDistance(const Polygon2& a, const Polygon2& b) {
  if (polygonsIntersect(a, b)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j)
      best = std::min(best, segmentSegmentDistance(a[i], a[(i + 1) % a.size()], b[j],
                                                   b[(j + 1) % b.size()]));
  return best;
}

bool isSimplePolygon(const Polygon2& polygon) {
  const std::size_t m = polygon.size();
  if (m < 3) return false;
  double area2 = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[(i + 1) % m];
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  if (!(std::abs(area2) > 0.0)) return false;
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = i + 1; j < m; ++j) {
      const bool adjacent = j == i + 1 || (i == 0 && j == m - 1);
      const Vec2 &a0 = polygon[i], &a1 = polygon[(i + 1) % m];
      const Vec2 &b0 = polygon[j], &b1 = polygon[(j + 1) % m];
      if (adjacent) {
        // Adjacent edges share one vertex; they must not fold back onto each other.
        const Vec2& shared = j == i + 1 ? a1 : a0;
        const Vec2& other_a = j == i + 1 ? a0 : a1;
        const Vec2& other_b = j == i + 1 ? b1 : b0;
        if (orientation(other_a, shared, other_b) == 0.0 &&
            (other_a - shared).dot(other_b - shared) > 0.0)
          return false;
        if (shared == other_a || shared == other_b) return false;  // repeated vertex
        continue;
      }
      if (segmentsIntersect(a0, a1, b0, b1)) return false;
    }
  return true;
}

}  // namespace pathdeform::check
