#include "pathdeform/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

namespace pathdeform {

namespace {

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Squared diagonal of the bounding box: the scale for area tolerances.
double scale2(const Polygon& polygon) {
  Vec2 lo = polygon.front(), hi = polygon.front();
  for (const auto& v : polygon) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return (hi - lo).squaredNorm();
}

}  // namespace

double signedArea(const Polygon& polygon) {
  double area = 0.0;
  const std::size_t m = polygon.size();
  for (std::size_t i = 0; i < m; ++i) area += cross(polygon[i], polygon[(i + 1) % m]);
  return 0.5 * area;
}

bool isConvexCounterClockwise(const Polygon& polygon) {
  const std::size_t m = polygon.size();
  if (m < 3) return false;
  for (const Vec2& v : polygon)
    if (!v.allFinite()) return false;
  const double area = signedArea(polygon);
  if (!(area > 0.0)) return false;
  double scale = 0.0;
  for (const Vec2& v : polygon) scale = std::max(scale, v.cwiseAbs().maxCoeff());
  const double eps = 1e-12 * std::max(1.0, scale * scale);
  double turning = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    const Vec2 e0 = polygon[(i + 1) % m] - polygon[i];
    const Vec2 e1 = polygon[(i + 2) % m] - polygon[(i + 1) % m];
    if (e0.norm() <= std::sqrt(eps)) return false;  // repeated vertex
    if (cross(e0, e1) < -eps) return false;         // a right turn
    turning += std::atan2(cross(e0, e1), e0.dot(e1));
  }
  // A convex polygon turns exactly once around (rules out star-shaped self-intersections).
  return std::abs(turning - 2.0 * M_PI) < 1e-6;
}

BoundaryPoint closestBoundaryPoint(const Polygon& convex_ccw, const Vec2& p) {
  BoundaryPoint best;
  best.distance = std::numeric_limits<double>::infinity();
  bool inside = true;
  const std::size_t m = convex_ccw.size();
  for (std::size_t i = 0; i < m; ++i) {
    const Vec2& a = convex_ccw[i];
    const Vec2& b = convex_ccw[(i + 1) % m];
    const Vec2 ab = b - a;
    const Vec2 ap = p - a;
    if (cross(ab, ap) <= 0.0) inside = false;
    const double t = std::clamp(ap.dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const Vec2 c = a + t * ab;
    const double d = (p - c).norm();
    if (d < best.distance) {
      best.distance = d;
      best.point = c;
    }
  }
  best.inside = inside;
  return best;
}

bool pointInPolygon(const Polygon& polygon, const Vec2& p) {
  bool in = false;
  const std::size_t m = polygon.size();
  for (std::size_t i = 0, j = m - 1; i < m; j = i++) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

double pointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

namespace {

bool segmentsCross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0.0) != (d2 > 0.0)) && ((d3 > 0.0) != (d4 > 0.0)) && d1 != 0.0 && d2 != 0.0 &&
         d3 != 0.0 && d4 != 0.0;
}

double segmentDistance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  if (segmentsCross(a, b, c, d)) return 0.0;
  return std::min(std::min(pointSegmentDistance(a, c, d), pointSegmentDistance(b, c, d)),
                  std::min(pointSegmentDistance(c, a, b), pointSegmentDistance(d, a, b)));
}

double boundaryDistance(const Polygon& polygon, const Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  const std::size_t m = polygon.size();
  for (std::size_t i = 0; i < m; ++i)
    best = std::min(best, pointSegmentDistance(p, polygon[i], polygon[(i + 1) % m]));
  return best;
}

}  // namespace

double signedPolygonDistance(const Polygon& convex, const Polygon& simple) {
  const std::size_t ma = convex.size(), mb = simple.size();
  if (ma == 0 || mb == 0) return std::numeric_limits<double>::infinity();
  double distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < ma; ++i)
    for (std::size_t j = 0; j < mb; ++j)
      distance = std::min(distance, segmentDistance(convex[i], convex[(i + 1) % ma], simple[j],
                                                    simple[(j + 1) % mb]));
  // Penetration: the deepest vertex of either polygon inside the other.
  double depth = -1.0;
  for (const Vec2& v : convex)
    if (pointInPolygon(simple, v)) depth = std::max(depth, boundaryDistance(simple, v));
  for (const Vec2& v : simple)
    if (pointInPolygon(convex, v)) depth = std::max(depth, boundaryDistance(convex, v));
  if (depth >= 0.0) return -depth;
  return distance;
}

std::vector<Vec2> sampleBoundary(const Polygon& polygon, double spacing) {
  std::vector<Vec2> out;
  const std::size_t m = polygon.size();
  for (std::size_t i = 0; i < m; ++i) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[(i + 1) % m];
    const int pieces = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing)));
    for (int j = 0; j < pieces; ++j) out.push_back(a + (b - a) * (double(j) / pieces));
  }
  return out;
}

Body::Body(int frame_index, Polygon vertices) : frame(frame_index), polygon(std::move(vertices)) {
  if (polygon.empty()) return;
  Vec2 lo = polygon.front(), hi = polygon.front();
  for (const Vec2& v : polygon) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  box_min = lo;
  box_max = hi;
  center = 0.5 * (lo + hi);
  radius = 0.0;
  for (const Vec2& v : polygon) radius = std::max(radius, (v - center).norm());
}

// --- polygon validity (the scenario reader's, the simulated world's) ---------------------

std::string repeatedVertexProblem(const Polygon& polygon) {
  std::vector<std::size_t> order(polygon.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto key = [&](std::size_t i) { return std::tuple(polygon[i].x(), polygon[i].y(), i); };
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return key(a) < key(b); });
  for (std::size_t r = 1; r < order.size(); ++r)
    if (polygon[order[r]] == polygon[order[r - 1]])
      return "vertex " + std::to_string(order[r]) + " repeats vertex " +
             std::to_string(order[r - 1]);
  return {};
}

std::string zeroAreaProblem(const Polygon& polygon) {
  return std::abs(signedArea(polygon)) <= 1e-12 * scale2(polygon) ? "zero area" : "";
}

std::string convexBodyProblem(Polygon& polygon) {
  if (std::string why = repeatedVertexProblem(polygon); !why.empty()) return why;
  if (std::string why = zeroAreaProblem(polygon); !why.empty()) return why;
  if (signedArea(polygon) < 0) std::reverse(polygon.begin(), polygon.end());
  // Every turn to the left and one full turn in all: also rejects star polygons.
  const std::size_t m = polygon.size();
  const double tolerance = 1e-12 * scale2(polygon);
  double turning = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    const Vec2 e1 = polygon[(i + 1) % m] - polygon[i];
    const Vec2 e2 = polygon[(i + 2) % m] - polygon[(i + 1) % m];
    if (cross(e1, e2) < -tolerance) return "not convex";
    turning += std::atan2(cross(e1, e2), e1.dot(e2));
  }
  if (std::abs(turning - 2.0 * std::numbers::pi) > 1e-6 || !isConvexCounterClockwise(polygon))
    return "not convex";
  return {};
}


}  // namespace pathdeform
