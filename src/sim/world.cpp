#include "pathdeform/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pathdeform::sim {

namespace {

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

Eigen::Vector4d boundingBox(const Polygon& poly) {
  Eigen::Vector4d box(1e300, 1e300, -1e300, -1e300);
  for (const Vec2& v : poly) {
    box[0] = std::min(box[0], v.x());
    box[1] = std::min(box[1], v.y());
    box[2] = std::max(box[2], v.x());
    box[3] = std::max(box[3], v.y());
  }
  return box;
}

double pointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double L2 = ab.squaredNorm();
  const double t = L2 > 0.0 ? std::clamp((p - a).dot(ab) / L2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

bool segmentsIntersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  auto on = [](const Vec2& p, const Vec2& q, const Vec2& r, double o) {
    return o == 0.0 && std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) &&
           std::min(p.y(), q.y()) <= r.y() && r.y() <= std::max(p.y(), q.y());
  };
  return on(a, b, c, d1) || on(a, b, d, d2) || on(c, d, a, d3) || on(c, d, b, d4);
}

double segmentDistance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  if (segmentsIntersect(a, b, c, d)) return 0.0;
  return std::min({pointSegmentDistance(a, c, d), pointSegmentDistance(b, c, d),
                   pointSegmentDistance(c, a, b), pointSegmentDistance(d, a, b)});
}

// Exact distance between two simple polygons: 0 when their boundaries cross or one contains
// the other.
double polygonDistance(const Polygon& P, const Polygon& Q) {
  if (pointInPolygon(Q, P.front()) || pointInPolygon(P, Q.front())) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < P.size(); ++i)
    for (std::size_t j = 0; j < Q.size(); ++j) {
      best =
          std::min(best, segmentDistance(P[i], P[(i + 1) % P.size()], Q[j], Q[(j + 1) % Q.size()]));
      if (best == 0.0) return 0.0;
    }
  return best;
}

}  // namespace

World::World(std::vector<Polygon> obstacles, std::shared_ptr<const Grid> grid)
    : obstacles_(std::move(obstacles)), grid_(std::move(grid)) {
  for (const Polygon& p : obstacles_) boxes_.push_back(boundingBox(p));
  if (grid_) grid_points_ = std::make_unique<ObstaclePoints>(grid_->boundary);
}

double World::castRay(const Vec2& p, double angle, double max_range) const {
  const Vec2 d(std::cos(angle), std::sin(angle));
  double best = max_range;
  for (std::size_t k = 0; k < obstacles_.size(); ++k) {
    const auto& box = boxes_[k];
    // Slab test: skip polygons the ray cannot reach within `best`.
    double t0 = 0.0, t1 = best;
    bool miss = false;
    for (int axis = 0; axis < 2 && !miss; ++axis) {
      const double o = p[axis], dir = d[axis], lo = box[axis], hi = box[axis + 2];
      if (std::abs(dir) < 1e-15) {
        if (o < lo || o > hi) miss = true;
      } else {
        double a = (lo - o) / dir, b = (hi - o) / dir;
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
        if (t0 > t1) miss = true;
      }
    }
    if (miss) continue;
    const Polygon& poly = obstacles_[k];
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vec2& a = poly[i];
      const Vec2 e = poly[(i + 1) % poly.size()] - a;
      const double den = cross(d, e);
      if (std::abs(den) < 1e-15) continue;
      const Vec2 ap = a - p;
      const double t = cross(ap, e) / den, u = cross(ap, d) / den;
      if (t >= 0.0 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
    }
  }
  if (grid_ && grid_->blocked) {
    const double step = 0.5 * grid_->resolution;
    for (double t = 0.0; t < best; t += step)
      if (grid_->blocked(p + t * d)) {
        best = t;
        break;
      }
  }
  return best;
}

double World::clearance(const Polygon& footprint, double cap) const {
  double best = cap;
  const Eigen::Vector4d fb = boundingBox(footprint);
  for (std::size_t k = 0; k < obstacles_.size() && best > 0.0; ++k) {
    const auto& ob = boxes_[k];
    const double gap = std::max({ob[0] - fb[2], fb[0] - ob[2], ob[1] - fb[3], fb[1] - ob[3], 0.0});
    if (gap >= best) continue;
    best = std::min(best, polygonDistance(footprint, obstacles_[k]));
  }
  if (grid_points_ && !grid_points_->empty() && best > 0.0) {
    const Vec2 centre(0.5 * (fb[0] + fb[2]), 0.5 * (fb[1] + fb[3]));
    const double radius = 0.5 * Vec2(fb[2] - fb[0], fb[3] - fb[1]).norm();
    const auto& pts = grid_points_->points();
    grid_points_->forEachWithin(centre, radius + best, [&](std::size_t i) {
      const Vec2& p = pts[i];
      if (pointInPolygon(footprint, p)) {
        best = 0.0;
        return;
      }
      for (std::size_t e = 0; e < footprint.size(); ++e)
        best = std::min(
            best, pointSegmentDistance(p, footprint[e], footprint[(e + 1) % footprint.size()]));
    });
  }
  return best;
}

std::vector<Polygon> footprints(const KinematicModel& model, const std::vector<Body>& bodies,
                                ConstVecRef q) {
  std::vector<Polygon> out;
  FrameJacobian J(3, model.n());
  for (const Body& b : bodies) {
    const Pose2 X = model.framePose(b.frame, q, J);
    Polygon world;
    for (const Vec2& v : b.polygon) world.push_back(X.apply(v));
    out.push_back(std::move(world));
  }
  return out;
}

}  // namespace pathdeform::sim
