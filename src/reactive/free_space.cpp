#include "pathdeform/reactive/free_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pathdeform::reactive {

namespace {

constexpr double kNever = -std::numeric_limits<double>::infinity();
// At most this many slots (8 M: 128 MB of keys and times); the reader's bounds keep far below.
constexpr std::int64_t kMaxSlots = std::int64_t(1) << 23;

std::uint64_t pack(std::int64_t ix, std::int64_t iy) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(ix)) << 32) |
         static_cast<std::uint32_t>(iy);
}

// Whether p lies inside (or on) the convex counter-clockwise polygon.
bool insideConvex(std::span<const Vec2> poly, const Vec2& p) {
  const std::size_t m = poly.size();
  for (std::size_t i = 0; i < m; ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % m];
    const Vec2 e = b - a, d = p - a;
    if (e.x() * d.y() - e.y() * d.x() < 0.0) return false;
  }
  return true;
}

// Distance from p to the convex counter-clockwise polygon (0 inside).
double distanceToConvex(std::span<const Vec2> poly, const Vec2& p) {
  if (insideConvex(poly, p)) return 0.0;
  double d = std::numeric_limits<double>::infinity();
  const std::size_t m = poly.size();
  for (std::size_t i = 0; i < m; ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % m];
    const Vec2 e = b - a;
    const double len2 = e.squaredNorm();
    const double u = len2 > 0.0 ? std::clamp((p - a).dot(e) / len2, 0.0, 1.0) : 0.0;
    d = std::min(d, (p - (a + u * e)).norm());
  }
  return d;
}

}  // namespace

FreeSpace::FreeSpace(double cell, double reach) : cell_(cell), reach_(reach) {
  if (!(cell > 0.0) || !std::isfinite(cell) || !(reach > 0.0) || !std::isfinite(reach))
    throw std::invalid_argument("free space: cell and reach must be positive and finite");
  const double across = 2.0 * reach / cell + 2.0;
  if (!(across * across <= double(kMaxSlots)))
    throw std::invalid_argument("free space: too many cells (2 reach / cell = " +
                                std::to_string(across) + " across, at most " +
                                std::to_string(std::int64_t(std::sqrt(double(kMaxSlots)))) + ")");
  side_ = static_cast<std::int64_t>(std::ceil(across));
  keys_.assign(static_cast<std::size_t>(side_ * side_), 0);
  times_.assign(keys_.size(), kNever);
}

void FreeSpace::clear() {
  std::fill(times_.begin(), times_.end(), kNever);
  ++version_;
}

std::int64_t FreeSpace::index(double x) const {
  return static_cast<std::int64_t>(std::floor(x / cell_));
}

std::size_t FreeSpace::slot(std::int64_t ix, std::int64_t iy) const {
  const auto wrap = [this](std::int64_t i) { return ((i % side_) + side_) % side_; };
  return static_cast<std::size_t>(wrap(iy) * side_ + wrap(ix));
}

void FreeSpace::mark(std::int64_t ix, std::int64_t iy, double t) {
  const std::size_t s = slot(ix, iy);
  const std::uint64_t key = pack(ix, iy);
  if (keys_[s] != key || t < times_[s]) ++version_;  // an observation lost
  keys_[s] = key;
  times_[s] = t;
}

double FreeSpace::observed(const Vec2& p) const {
  if (!p.allFinite()) return kNever;
  const std::int64_t ix = index(p.x()), iy = index(p.y());
  const std::size_t s = slot(ix, iy);
  return keys_[s] == pack(ix, iy) ? times_[s] : kNever;
}

void FreeSpace::addScan(double t, const LaserScan& scan, double range) {
  const Vec2 o = scan.pose.origin;
  if (!o.allFinite() || !std::isfinite(scan.pose.heading)) return;
  const double limit = std::min({range, scan.range_max, reach_});
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    const bool hit = std::isfinite(r) && r < scan.range_max;
    const double length = std::clamp(hit ? r : scan.range_max, 0.0, limit);
    const double a = scan.pose.heading + scan.angle_min + double(i) * scan.angle_increment;
    const Vec2 d(std::cos(a), std::sin(a));
    // Amanatides-Woo: the cells the segment [o, o + length d] crosses, in order.
    std::int64_t ix = index(o.x()), iy = index(o.y());
    const std::int64_t sx = d.x() > 0 ? 1 : -1, sy = d.y() > 0 ? 1 : -1;
    const double inf = std::numeric_limits<double>::infinity();
    const double dtx = d.x() != 0.0 ? cell_ / std::abs(d.x()) : inf;
    const double dty = d.y() != 0.0 ? cell_ / std::abs(d.y()) : inf;
    double tx = d.x() != 0.0 ? ((double(ix) + (sx > 0 ? 1.0 : 0.0)) * cell_ - o.x()) / d.x() : inf;
    double ty = d.y() != 0.0 ? ((double(iy) + (sy > 0 ? 1.0 : 0.0)) * cell_ - o.y()) / d.y() : inf;
    mark(ix, iy, t);
    const auto steps = static_cast<std::int64_t>(2.0 * length / cell_) + 2;  // a bound
    for (std::int64_t k = 0; k < steps && std::min(tx, ty) <= length; ++k) {
      if (tx < ty) {
        ix += sx;
        tx += dtx;
      } else {
        iy += sy;
        ty += dty;
      }
      mark(ix, iy, t);
    }
  }
  // The cell of a hit holds an obstacle: not observed free, whatever crossed it before.
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!(std::isfinite(r) && r < scan.range_max && r >= 0.0 && r <= reach_)) continue;
    const double a = scan.pose.heading + scan.angle_min + double(i) * scan.angle_increment;
    unmark(o + r * Vec2(std::cos(a), std::sin(a)));
  }
}

void FreeSpace::unmark(const Vec2& p) {
  if (!p.allFinite()) return;
  const std::int64_t ix = index(p.x()), iy = index(p.y());
  const std::size_t s = slot(ix, iy);
  if (keys_[s] == pack(ix, iy) && times_[s] != kNever) {
    times_[s] = kNever;
    ++version_;
  }
}

// The cells of the polygon's bounding box grown by margin; false for an empty polygon, a
// non-finite one, or one wider than the grid's reach (nothing to mark or refresh).
bool FreeSpace::cellBox(std::span<const Vec2> poly, double margin, Box& box) const {
  if (poly.empty()) return false;
  Vec2 lo = poly[0], hi = poly[0];
  for (const Vec2& v : poly) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  if (!lo.allFinite() || !hi.allFinite() || (hi - lo).maxCoeff() > 2.0 * reach_) return false;
  lo.array() -= margin, hi.array() += margin;
  box = Box{index(lo.x()), index(lo.y()), index(hi.x()), index(hi.y())};
  return true;
}

void FreeSpace::addPolygon(double t, std::span<const Vec2> poly, double margin) {
  Box box;
  if (!cellBox(poly, margin, box)) return;
  for (std::int64_t iy = box.iy0; iy <= box.iy1; ++iy)
    for (std::int64_t ix = box.ix0; ix <= box.ix1; ++ix) {
      const Vec2 c((double(ix) + 0.5) * cell_, (double(iy) + 0.5) * cell_);
      if (margin > 0.0 ? distanceToConvex(poly, c) <= margin : insideConvex(poly, c))
        mark(ix, iy, t);
    }
}

void FreeSpace::refresh(double t, std::span<const Vec2> poly, double margin, double since) {
  Box box;
  if (!cellBox(poly, margin, box)) return;
  for (std::int64_t iy = box.iy0; iy <= box.iy1; ++iy)
    for (std::int64_t ix = box.ix0; ix <= box.ix1; ++ix) {
      const std::size_t s = slot(ix, iy);
      if (keys_[s] != pack(ix, iy) || !(times_[s] >= since)) continue;
      const Vec2 c((double(ix) + 0.5) * cell_, (double(iy) + 0.5) * cell_);
      if (distanceToConvex(poly, c) <= margin) times_[s] = std::max(times_[s], t);
    }
}

bool FreeSpace::covers(std::span<const Vec2> poly, double since) const {
  return covers(poly, since, 0.0, nullptr);
}

bool FreeSpace::covers(std::span<const Vec2> poly, double since, double margin,
                       const std::function<bool(const Vec2&)>& explained) const {
  return coverTime(poly, since, margin, explained) >= since;
}

double FreeSpace::coverTime(std::span<const Vec2> poly, double since, double margin,
                            const std::function<bool(const Vec2&)>& explained) const {
  constexpr double kAlways = std::numeric_limits<double>::infinity();
  if (poly.empty()) return kAlways;
  Vec2 lo = poly[0], hi = poly[0];
  for (const Vec2& v : poly) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  if (!lo.allFinite() || !hi.allFinite() || (hi - lo).maxCoeff() > 2.0 * reach_) return kNever;
  const Vec2 mid = 0.5 * (lo + hi);
  const bool band = margin > 0.0;
  if (band) lo.array() -= margin, hi.array() += margin;
  const std::int64_t ix0 = index(lo.x()), ix1 = index(hi.x());
  const auto wrap = [this](std::int64_t i) { return ((i % side_) + side_) % side_; };
  const auto centre = [this](std::int64_t i) { return (double(i) + 0.5) * cell_; };
  bool any = false;
  double oldest = kAlways;
  for (std::int64_t iy = index(lo.y()); iy <= index(hi.y()); ++iy) {
    const double cy = centre(iy);
    // The cells of this row whose centre lies inside form one run [in0, in1]: each edge's
    // test is monotone in x along a row (in floating point too), so the run found from both
    // ends holds exactly the cells insideConvex accepts. Empty: in0 > in1.
    std::int64_t in0 = ix0, in1 = ix0 - 1;
    while (in0 <= ix1 && !insideConvex(poly, Vec2(centre(in0), cy))) ++in0;
    if (in0 <= ix1) {
      in1 = ix1;
      while (!insideConvex(poly, Vec2(centre(in1), cy))) --in1;
    }
    if (!band && in0 > in1) continue;
    const std::size_t row = static_cast<std::size_t>(wrap(iy) * side_);
    std::int64_t wx = wrap(ix0);
    for (std::int64_t ix = ix0; ix <= ix1; ++ix, wx = wx + 1 == side_ ? 0 : wx + 1) {
      const bool inside = ix >= in0 && ix <= in1;
      if (!inside && !band) continue;
      const std::size_t s = row + static_cast<std::size_t>(wx);
      const double seen = keys_[s] == pack(ix, iy) ? times_[s] : kNever;
      if (inside) {
        any = true;
        if (!(seen >= since)) return kNever;
        oldest = std::min(oldest, seen);
        continue;
      }
      const Vec2 c(centre(ix), cy);
      if (seen >= since) {
        // Observed: it counts until it is forgotten (whether it is explained is not asked).
        if (seen < oldest && distanceToConvex(poly, c) <= margin) oldest = seen;
      } else if (distanceToConvex(poly, c) <= margin && !(explained && explained(c))) {
        return kNever;
      }
    }
  }
  if (!any) {
    const double seen = observed(mid);
    return seen >= since ? std::min(oldest, seen) : kNever;
  }
  return oldest;
}

}  // namespace pathdeform::reactive
