#include "pathdeform/sim/world.hpp"

#include "pathdeform/check/geometry.hpp"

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

}  // namespace

World::World(std::vector<Polygon> obstacles, std::shared_ptr<const Grid> grid)
    : obstacles_(std::move(obstacles)), grid_(std::move(grid)) {
  for (const Polygon& p : obstacles_) {
    boxes_.push_back(boundingBox(p));
    outlines_.emplace_back(p);
  }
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
  const check::Outline outline(footprint);
  for (std::size_t k = 0; k < obstacles_.size() && best > 0.0; ++k) {
    const auto& ob = boxes_[k];
    const double gap = std::max({ob[0] - fb[2], fb[0] - ob[2], ob[1] - fb[3], fb[1] - ob[3], 0.0});
    if (gap >= best) continue;
    best = std::min(best, outline.distance(outlines_[k]));
  }
  if (grid_points_ && !grid_points_->empty() && best > 0.0) {
    const Vec2 centre(0.5 * (fb[0] + fb[2]), 0.5 * (fb[1] + fb[3]));
    const double radius = 0.5 * Vec2(fb[2] - fb[0], fb[3] - fb[1]).norm();
    const auto& pts = grid_points_->points();
    grid_points_->forEachWithin(centre, radius + best, [&](std::size_t i) {
      if (best > 0.0) best = std::min(best, outline.distance(pts[i]));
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
