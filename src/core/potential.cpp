#include "pathdeform/potential.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <cstdint>
#include <stdexcept>

namespace pathdeform {

// ---------------------------------------------------------------------------------------
// ObstaclePoints: points sorted into horizontal bands of height kBandHeight, by x within a
// band (structure of arrays). A query (a disc, or a placed rectangle for the potential) reads,
// in each band it crosses, the contiguous run of points whose x lies within the shape's
// extent there (found by binary search): the cost is the points near the query plus a few
// operations per band, and the reads are sequential. A layer may sit on a shared base layer
// (a static map under the scan points).

namespace {
constexpr double kBandHeight = 0.25;  // [m]: about a fifth of a typical query radius
constexpr int kMaxBands = 1 << 20;    // wider extents get taller bands
constexpr double kFarAway = 1e12;      // [m]: coordinates beyond are not indexed (no map is that large)
}  // namespace

namespace {
std::atomic<std::uint64_t> g_next_version{1};
}  // namespace

struct ObstaclePoints::Index {
  std::uint64_t version = 0;          // ObstaclePoints::version(), fresh at every rebuild
  std::shared_ptr<const Index> base;  // points 0 .. offset - 1, or null
  std::uint32_t offset = 0;           // index of this layer's first point
  double y0 = 0.0, ytop = 0.0, band = kBandHeight, inv_band = 1.0 / kBandHeight;
  int bands = 0;
  std::vector<std::uint32_t> start;  // bands + 1: first sorted point of each band
  std::vector<double> xs, ys;        // sorted by (band, x)
  std::vector<std::uint32_t> id;     // index in ObstaclePoints::points()
  // Bounding box of this layer and every layer below it (for nearest()).
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;

  Index(const std::vector<Vec2>& pts, std::size_t first, std::shared_ptr<const Index> below)
      : base(std::move(below)) {
    rebuild(pts, first);
  }

  /// (Re)builds this layer over pts[first ..] in place: the buffers keep their capacity, so a
  /// layer rebuilt every cycle with as many points allocates nothing (the reactive loop).
  void rebuild(const std::vector<Vec2>& pts, std::size_t first) {
    if (pts.size() >= std::numeric_limits<std::uint32_t>::max())
      throw std::length_error("obstacle points: too many points");
    version = g_next_version.fetch_add(1);
    offset = static_cast<std::uint32_t>(first);
    y0 = ytop = 0.0, band = kBandHeight, inv_band = 1.0 / kBandHeight, bands = 0;
    start.clear(), xs.clear(), ys.clear(), id.clear(), order.clear();
    xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
    // Capacities grow geometrically: a layer that gains a point per cycle reallocates rarely.
    const auto reserve = [](auto& v, std::size_t size) {
      if (v.capacity() < size) v.reserve(std::max(size, 2 * v.capacity()));
    };
    reserve(order, pts.size() - first);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t i = first; i < pts.size(); ++i) {
      // Never within a finite radius of a robot; beyond kFarAway the band arithmetic would
      // overflow (hi - lo = inf), so such points are left out of the index too.
      if (!pts[i].allFinite() || pts[i].cwiseAbs().maxCoeff() > kFarAway) continue;
      order.push_back(static_cast<std::uint32_t>(i));
      lo = std::min(lo, pts[i].y()), hi = std::max(hi, pts[i].y());
      xmin = std::min(xmin, pts[i].x()), xmax = std::max(xmax, pts[i].x());
    }
    ymin = lo, ymax = hi;
    if (base) {
      xmin = std::min(xmin, base->xmin), xmax = std::max(xmax, base->xmax);
      ymin = std::min(ymin, base->ymin), ymax = std::max(ymax, base->ymax);
    }
    if (order.empty()) return;
    y0 = lo, ytop = hi;
    band = std::max(kBandHeight, (hi - lo) / (kMaxBands - 1));
    inv_band = 1.0 / band;
    bands = static_cast<int>(std::min<double>(kMaxBands, std::floor((hi - lo) * inv_band) + 1));
    auto bandOf = [&](double y) {
      return static_cast<int>(std::clamp(std::floor((y - y0) * inv_band), 0.0, bands - 1.0));
    };
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      const int ba = bandOf(pts[a].y()), bb = bandOf(pts[b].y());
      return ba != bb ? ba < bb : (pts[a].x() != pts[b].x() ? pts[a].x() < pts[b].x() : a < b);
    });
    reserve(start, static_cast<std::size_t>(bands) + 1);
    start.assign(static_cast<std::size_t>(bands) + 1, 0);
    for (std::uint32_t i : order) ++start[static_cast<std::size_t>(bandOf(pts[i].y())) + 1];
    for (int b = 0; b < bands; ++b) start[b + 1] += start[b];
    reserve(xs, order.size()), reserve(ys, order.size()), reserve(id, order.size());
    for (std::uint32_t i : order) xs.push_back(pts[i].x()), ys.push_back(pts[i].y()), id.push_back(i);
  }
  std::vector<std::uint32_t> order;  // scratch of rebuild

  /// f(x, y, index) for every point of this layer with |p - c| <= r.
  template <class F>
  void visitLayer(double cx, double cy, double r, F& f) const {
    if (bands == 0 || !(r >= 0.0)) return;
    const double r2 = r * r;
    const int b0 = static_cast<int>(std::clamp(std::floor((cy - r - y0) * inv_band), 0.0, bands - 1.0));
    const int b1 = static_cast<int>(std::clamp(std::floor((cy + r - y0) * inv_band), 0.0, bands - 1.0));
    // More bands than points in them (a wide query over a sparse, tall extent: up to
    // kMaxBands mostly empty bands): the points themselves, in the same order (band, then
    // x) and with the same exact test, so that f sees exactly what the band loop would show.
    if (static_cast<std::uint32_t>(b1 - b0 + 1) > start[b1 + 1] - start[b0]) {
      for (std::size_t i = start[b0]; i < start[b1 + 1]; ++i) {
        const double dx = xs[i] - cx, dyi = ys[i] - cy;
        if (dx * dx + dyi * dyi <= r2) f(xs[i], ys[i], id[i]);
      }
      return;
    }
    for (int b = b0; b <= b1; ++b) {
      // The band's y-range; the top one also holds the points clamped into it. The small
      // allowance covers points put in a band by a rounded floor().
      const double ylo = y0 + b * band, yhi = b == bands - 1 ? ytop : ylo + band;
      const double dy = std::max(0.0, std::max(ylo - cy, cy - yhi) - 1e-9);
      const double w2 = r2 - dy * dy;
      if (!(w2 >= 0.0)) continue;
      const double w = std::sqrt(w2);
      const double* first = xs.data() + start[b];
      const double* last = xs.data() + start[b + 1];
      const double* it = std::lower_bound(first, last, cx - w);
      const double xhi = cx + w;
      for (std::size_t i = static_cast<std::size_t>(it - xs.data());
           i < start[b + 1] && xs[i] <= xhi; ++i) {
        const double dx = xs[i] - cx, dyi = ys[i] - cy;
        if (dx * dx + dyi * dyi <= r2) f(xs[i], ys[i], id[i]);
      }
    }
  }

  /// f(x, y, index) for every point of every layer with |p - c| <= r.
  template <class F>
  void visit(const Vec2& c, double r, F&& f) const {
    for (const Index* layer = this; layer; layer = layer->base.get()) layer->visitLayer(c.x(), c.y(), r, f);
  }

  /// An edge of a placed rectangle, for the x-extent of the rectangle over a band.
  struct QuadEdge {
    double ylo, yhi;    // the edge's y-range
    double x_at_ylo;    // x at y = ylo
    double dxdy;        // slope dx/dy
    double x_at_yhi;    // x at y = yhi
    bool flat;          // |dy| <= 1e-9 m: the edge counts as a whole (its two x)
  };

  /// run(x, y, count) for runs of points of this layer (x[0..count), y[0..count), contiguous)
  /// that hold every point inside the convex quadrilateral of `edge` (a placed rectangle) and
  /// some points near it: in each band it crosses, the points whose x lies within the
  /// quadrilateral's x-extent over the band's y-range (each edge clipped to the band). The
  /// caller's own test decides; the superset only costs.
  template <class F>
  void visitQuadLayer(const QuadEdge (&edge)[4], double qylo, double qyhi, F& run) const {
    if (bands == 0 || !(qylo <= qyhi)) return;
    const int b0 = static_cast<int>(std::clamp(std::floor((qylo - y0) * inv_band), 0.0, bands - 1.0));
    const int b1 = static_cast<int>(std::clamp(std::floor((qyhi - y0) * inv_band), 0.0, bands - 1.0));
    for (int b = b0; b <= b1; ++b) {
      if (start[b] == start[b + 1]) continue;
      // The band's y-range with the allowance of visitLayer (the top band reaches ytop).
      const double slo = y0 + b * band - 1e-9;
      const double shi = (b == bands - 1 ? ytop : y0 + (b + 1) * band) + 1e-9;
      double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo;
      for (const QuadEdge& e : edge) {
        const double ya = std::max(slo, e.ylo), yb = std::min(shi, e.yhi);
        if (!(ya <= yb)) continue;
        const double xa = e.flat || ya == e.ylo ? e.x_at_ylo : e.x_at_ylo + (ya - e.ylo) * e.dxdy;
        const double xb = e.flat || yb == e.yhi ? e.x_at_yhi : e.x_at_ylo + (yb - e.ylo) * e.dxdy;
        xlo = std::min(xlo, std::min(xa, xb)), xhi = std::max(xhi, std::max(xa, xb));
      }
      if (!(xlo <= xhi)) continue;
      const double* first = std::lower_bound(xs.data() + start[b], xs.data() + start[b + 1], xlo);
      const double* last = std::upper_bound(first, xs.data() + start[b + 1], xhi);
      if (first != last)
        run(first, ys.data() + (first - xs.data()), static_cast<std::size_t>(last - first));
    }
  }

  /// visitQuadLayer on every layer, for the rectangle [lo, hi] of a frame at origin o with
  /// heading (c, s): runs holding every point inside it, in the order of visit().
  template <class F>
  void visitRectangle(const Vec2& o, double c, double s, Vec2 lo, Vec2 hi, F&& run) const {
    // A relative allowance against the rounding of the corners and slopes: a point the
    // caller's exact test puts inside is never left out.
    const double slack = 1e-9 + 1e-12 * std::max({1.0, std::abs(o.x()), std::abs(o.y())});
    lo.array() -= slack, hi.array() += slack;
    const Vec2 frame_corner[4] = {lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y())};
    Vec2 corner[4];
    double qylo = std::numeric_limits<double>::infinity(), qyhi = -qylo;
    for (int e = 0; e < 4; ++e) {
      const Vec2& v = frame_corner[e];
      corner[e] = Vec2(o.x() + c * v.x() - s * v.y(), o.y() + s * v.x() + c * v.y());
      qylo = std::min(qylo, corner[e].y()), qyhi = std::max(qyhi, corner[e].y());
    }
    QuadEdge edge[4];
    for (int e = 0; e < 4; ++e) {
      Vec2 P = corner[e], Q = corner[(e + 1) & 3];
      if (P.y() > Q.y()) std::swap(P, Q);
      const double dy = Q.y() - P.y();
      const bool flat = !(dy > 1e-9);
      edge[e] = {P.y(), Q.y(), P.x(), flat ? 0.0 : (Q.x() - P.x()) / dy, Q.x(), flat};
    }
    for (const Index* layer = this; layer; layer = layer->base.get())
      layer->visitQuadLayer(edge, qylo, qyhi, run);
  }
};

ObstaclePoints::ObstaclePoints()
    : index_(std::make_shared<Index>(points_, 0, nullptr)), version_(index_->version) {}
ObstaclePoints::ObstaclePoints(std::vector<Vec2> points)
    : points_(std::move(points)),
      index_(std::make_shared<Index>(points_, 0, nullptr)),
      version_(index_->version) {}
ObstaclePoints::ObstaclePoints(const ObstaclePoints& base, std::vector<Vec2> extra) {
  points_.reserve(base.points_.size() + extra.size());
  points_ = base.points_;
  points_.insert(points_.end(), extra.begin(), extra.end());
  index_ = std::make_shared<Index>(points_, base.points_.size(), base.index_);
  solids_ = base.solids_;
  point_extent_ = base.point_extent_;
  version_ = index_->version;
}

void ObstaclePoints::assignLayer(const ObstaclePoints& base, std::span<const Vec2> extra) {
  points_.assign(base.points_.begin(), base.points_.end());
  points_.insert(points_.end(), extra.begin(), extra.end());
  if (index_ && index_.use_count() == 1 && index_->base == base.index_)
    std::const_pointer_cast<Index>(index_)->rebuild(points_, base.points_.size());
  else
    index_ = std::make_shared<Index>(points_, base.points_.size(), base.index_);
  solids_ = base.solids_;
  point_extent_ = base.point_extent_;
  version_ = index_->version;
}

void ObstaclePoints::setSolids(std::vector<Polygon> solids) {
  auto out = std::make_shared<Solids>();
  for (Polygon& p : solids) {
    if (p.size() < 3) continue;
    Eigen::Vector4d box(std::numeric_limits<double>::infinity(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity());
    bool finite = true;
    for (const Vec2& v : p) {
      finite = finite && v.allFinite();
      box[0] = std::min(box[0], v.x()), box[1] = std::min(box[1], v.y());
      box[2] = std::max(box[2], v.x()), box[3] = std::max(box[3], v.y());
    }
    if (!finite) throw std::invalid_argument("obstacle solids: non-finite vertex");
    out->polygons.push_back(std::move(p));
    out->boxes.push_back(box);
  }
  solids_ = std::move(out);
  version_ = g_next_version.fetch_add(1);
}

const std::vector<Polygon>& ObstaclePoints::solids() const {
  static const std::vector<Polygon> none;
  return solids_ ? solids_->polygons : none;
}
ObstaclePoints::~ObstaclePoints() = default;
ObstaclePoints::ObstaclePoints(ObstaclePoints&&) noexcept = default;
ObstaclePoints& ObstaclePoints::operator=(ObstaclePoints&&) noexcept = default;

const std::vector<Vec2>& ObstaclePoints::points() const { return points_; }

void ObstaclePoints::radiusQuery(const Vec2& centre, double radius, void (*cb)(void*, std::size_t),
                                 void* ctx) const {
  if (!index_) return;  // moved from
  index_->visit(centre, radius, [&](double, double, std::uint32_t i) { cb(ctx, i); });
}

int ObstaclePoints::nearest(const Vec2& centre) const {
  if (points_.empty() || !std::isfinite(index_->xmin)) return -1;
  const Index& index = *index_;
  // Every point within r is visited, so the nearest found within r is the nearest of all;
  // r doubles until one is found, starting at the bounding box (no point is nearer), and
  // beyond the box's reach every point is within. The nearest is the least (distance, index)
  // whatever the order of the visit, so a few points are read in one pass: over a sparse,
  // huge extent the radius would double a thousand times.
  const double to_box = std::hypot(std::max({index.xmin - centre.x(), centre.x() - index.xmax, 0.0}),
                                   std::max({index.ymin - centre.y(), centre.y() - index.ymax, 0.0}));
  const double reach = to_box + std::hypot(index.xmax - index.xmin, index.ymax - index.ymin);
  std::size_t count = 0;
  for (const Index* layer = &index; layer; layer = layer->base.get()) count += layer->xs.size();
  constexpr std::size_t kOnePass = 64;
  int best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (double r = count <= kOnePass ? std::numeric_limits<double>::infinity()
                                    : std::max(kBandHeight, to_box);
       best < 0; r *= 2.0) {
    const double radius = r > reach ? std::numeric_limits<double>::infinity() : r;
    index.visit(centre, radius, [&](double x, double y, std::uint32_t i) {
      const double d2 = (x - centre.x()) * (x - centre.x()) + (y - centre.y()) * (y - centre.y());
      if (d2 < best_d2 || (d2 == best_d2 && static_cast<int>(i) < best))
        best_d2 = d2, best = static_cast<int>(i);
    });
    if (!std::isfinite(radius)) break;
  }
  return best;
}

std::string to_string(InsideMode inside) {
  return inside == InsideMode::Penetration ? "penetration" : "zero";
}

// ---------------------------------------------------------------------------------------
// (29): v and |f|, with v = 0 beyond d_1.

double PotentialShape::value(double d) const {
  if (d >= d1) return 0.0;
  const double a = 1.0 / ((d1 + d0) * (d1 + d0));
  return 1.0 / (d + d0) + d * a - (2.0 * d1 + d0) * a;
}

double PotentialShape::force(double d) const {
  if (d >= d1) return 0.0;
  return 1.0 / ((d + d0) * (d + d0)) - 1.0 / ((d1 + d0) * (d1 + d0));
}

// ---------------------------------------------------------------------------------------

ObstaclePotential::ObstaclePotential(const KinematicModel& model, const std::vector<Body>& bodies,
                                     PotentialShape shape, InsideMode inside)
    : model_(model), bodies_(bodies), shape_(shape), inside_(inside) {
  for (const Body& body : bodies_) {
    std::vector<Edge> edges;
    const std::size_t m = body.polygon.size();
    for (std::size_t i = 0; i < m; ++i) {
      Edge e;
      e.a = body.polygon[i];
      e.ab = body.polygon[(i + 1) % m] - e.a;
      e.inv_length_sq = 1.0 / e.ab.squaredNorm();
      edges.push_back(e);
    }
    edges_.push_back(std::move(edges));
    // A box given as (x0, y0), (x1, y0), (x1, y1), (x0, y1) takes the closed-form path.
    const Vec2 lo = body.box_min, hi = body.box_max;
    const Polygon& P = body.polygon;
    rectangle_.push_back(P.size() == 4 && P[0] == lo && P[1] == Vec2(hi.x(), lo.y()) &&
                         P[2] == hi && P[3] == Vec2(lo.x(), hi.y()));
  }
  std::size_t vertices = 0;
  for (const Body& body : bodies_) vertices = std::max(vertices, body.polygon.size());
  placed_.reserve(vertices);
}

double ObstaclePotential::solidClearance(const ObstaclePoints& points, std::size_t b,
                                         const Vec2& origin, double c, double s,
                                         double cap) const {
  const Body& body = bodies_[b];
  placed_.resize(body.polygon.size());  // within the reserved capacity: no allocation
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (std::size_t i = 0; i < body.polygon.size(); ++i) {
    const Vec2& v = body.polygon[i];
    placed_[i] = origin + Vec2(c * v.x() - s * v.y(), s * v.x() + c * v.y());
    x0 = std::min(x0, placed_[i].x()), y0 = std::min(y0, placed_[i].y());
    x1 = std::max(x1, placed_[i].x()), y1 = std::max(y1, placed_[i].y());
  }
  double best = cap;
  const auto& solids = *points.solids_;
  for (std::size_t k = 0; k < solids.polygons.size(); ++k) {
    const Eigen::Vector4d& box = solids.boxes[k];
    // The boxes' gap is a lower bound of the distance: skip what cannot come nearer.
    const double gap = std::max(std::max(box[0] - x1, x0 - box[2]), std::max(box[1] - y1, y0 - box[3]));
    if (gap >= best) continue;
    best = std::min(best, signedPolygonDistance(placed_, solids.polygons[k]));
  }
  return best;
}

namespace {

// A body frame placed at a configuration: the rotation is computed once, not per point.
struct Placed {
  Vec2 o;
  double c, s;
  Vec2 toFrame(double x, double y) const {
    const double dx = x - o.x(), dy = y - o.y();
    return Vec2(c * dx + s * dy, -s * dx + c * dy);
  }
  Vec2 rotate(const Vec2& v_F) const {
    return Vec2(c * v_F.x() - s * v_F.y(), s * v_F.x() + c * v_F.y());
  }
};

Placed place(const Pose2& X) { return Placed{X.origin, std::cos(X.heading), std::sin(X.heading)}; }

// True when p_F is farther than `margin` from the body's bounding box (a cheap rejection).
inline bool outsideBox(const Body& body, const Vec2& p_F, double margin) {
  return p_F.x() < body.box_min.x() - margin || p_F.x() > body.box_max.x() + margin ||
         p_F.y() < body.box_min.y() - margin || p_F.y() > body.box_max.y() + margin;
}

// closestBoundaryPoint (geometry.cpp) on precomputed edges, inlined: the same closest point,
// distance and inside test, without a division per edge.
inline BoundaryPoint closestOnEdges(const std::vector<ObstaclePotential::Edge>& edges,
                                    const Vec2& p) {
  BoundaryPoint best;
  double best_sq = std::numeric_limits<double>::infinity();
  bool inside = true;
  for (const ObstaclePotential::Edge& e : edges) {
    const Vec2 ap = p - e.a;
    if (e.ab.x() * ap.y() - e.ab.y() * ap.x() <= 0.0) inside = false;
    const double t = std::clamp(ap.dot(e.ab) * e.inv_length_sq, 0.0, 1.0);
    const Vec2 c = e.a + t * e.ab;
    const double d_sq = (p - c).squaredNorm();
    if (d_sq < best_sq) {
      best_sq = d_sq;
      best.point = c;
    }
  }
  best.distance = std::sqrt(best_sq);
  best.inside = inside;
  return best;
}

// The same for a box [x0, x1] x [y0, y1] in closed form: the clamp outside, the nearest
// edge inside (ties in the polygon's edge order: bottom, right, top, left).
inline BoundaryPoint closestOnBox(const Body& body, const Vec2& p) {
  const double x0 = body.box_min.x(), y0 = body.box_min.y();
  const double x1 = body.box_max.x(), y1 = body.box_max.y();
  BoundaryPoint r;
  if (p.x() > x0 && p.x() < x1 && p.y() > y0 && p.y() < y1) {
    double d = p.y() - y0;
    r.point = Vec2(p.x(), y0);
    if (x1 - p.x() < d) d = x1 - p.x(), r.point = Vec2(x1, p.y());
    if (y1 - p.y() < d) d = y1 - p.y(), r.point = Vec2(p.x(), y1);
    if (p.x() - x0 < d) d = p.x() - x0, r.point = Vec2(x0, p.y());
    r.distance = d;
    r.inside = true;
    return r;
  }
  r.point = Vec2(std::clamp(p.x(), x0, x1), std::clamp(p.y(), y0, y1));
  r.distance = (p - r.point).norm();
  r.inside = false;
  return r;
}

}  // namespace

PotentialValue ObstaclePotential::evaluate(const ObstaclePoints& points, ConstVecRef q,
                                           VecRef grad) const {
  PotentialValue out;
  out.min_distance = shape_.d1;
  grad.setZero();
  if (points.hasSolids()) {
    FrameJacobian Js(3, model_.n());
    for (std::size_t b = 0; b < bodies_.size(); ++b) {
      const Pose2 X = model_.framePose(bodies_[b].frame, q, Js);
      out.min_distance = std::min(out.min_distance,
                                  solidClearance(points, b, X.origin, std::cos(X.heading),
                                                 std::sin(X.heading), shape_.d1));
    }
  }
  if (points.empty()) return out;
  const int n = model_.n();
  const double v0 = shape_.value(0.0), f0 = shape_.force(0.0), d1 = shape_.d1, d0 = shape_.d0;
  const double a = 1.0 / ((d1 + d0) * (d1 + d0)), c = (2.0 * d1 + d0) * a;
  const bool zero_inside = inside_ == InsideMode::Zero;
  FrameJacobian J(3, n);
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const Body& body = bodies_[b];
    const std::vector<Edge>& edges = edges_[b];
    const Placed X = place(model_.framePose(body.frame, q, J));
    // The gradient of every point's term is J^T (f_W, tau) for a force f applied at the
    // closest point M (spec §9.3, §11): sum the forces and torques in the body frame (a
    // rotation preserves the cross product) and apply J once per body, not once per point.
    double fx = 0.0, fy = 0.0, tau = 0.0;
    // One point's term, from its closest boundary point M = bp.point (frame coordinates).
    auto term = [&](const Vec2& p_F, const BoundaryPoint& bp) {
      const double d = bp.distance;
      if (!bp.inside && d >= d1) return;
      double coefficient;  // d U / d M along m = (M - P)/d
      if (!bp.inside) {
        out.min_distance = std::min(out.min_distance, d);
        // (29), as PotentialShape::value and force with one division.
        const double inv = 1.0 / (d + d0);
        const double v = inv + d * a - c;
        out.U += v;
        out.U_monitor += v;
        coefficient = -(inv * inv - a);  // grad v(M) = -|f| (M - P)/d, (29)
      } else {
        out.min_distance = std::min(out.min_distance, -d);
        out.U_monitor += v0;
        if (zero_inside) return;  // the paper: no value, no gradient
        // [I] penetration: v(0) + |f(0)| depth, continuous with the outside branch; its
        // gradient pushes the body so that P leaves through the nearest edge.
        out.U += v0 + f0 * d;
        coefficient = f0;
      }
      if (!(d > 1e-12)) return;
      const double s = coefficient / d;
      const double mx = s * (bp.point.x() - p_F.x()), my = s * (bp.point.y() - p_F.y());
      fx += mx;
      fy += my;
      tau += bp.point.x() * my - bp.point.y() * mx;
    };
    const Vec2 reach = Vec2::Constant(d1);
    if (rectangle_[b]) {
      // An axis-aligned box: the same term as above, written without data-dependent branches
      // for the points outside the box (nearly all), two points at a time in SIMD lanes (the
      // runs are contiguous in memory). A point beyond d1 adds exact zeros; a pair with a
      // point on or inside the box takes term() one point at a time.
      const double x0 = body.box_min.x(), y0 = body.box_min.y();
      const double x1 = body.box_max.x(), y1 = body.box_max.y();
      auto one = [&](double x, double y) {
        const Vec2 p_F = X.toFrame(x, y);
        term(p_F, closestOnBox(body, p_F));
      };
      using Lanes = Eigen::Array2d;
      Lanes U2 = Lanes::Zero(), fx2 = Lanes::Zero(), fy2 = Lanes::Zero(), tau2 = Lanes::Zero();
      Lanes min2 = Lanes::Constant(d1);
      points.index_->visitRectangle(X.o, X.c, X.s, body.box_min - reach, body.box_max + reach,
                                    [&](const double* xs, const double* ys, std::size_t count) {
        std::size_t i = 0;
        for (; i + 2 <= count; i += 2) {
          const Lanes wx = Eigen::Map<const Lanes>(xs + i) - X.o.x();
          const Lanes wy = Eigen::Map<const Lanes>(ys + i) - X.o.y();
          const Lanes px = X.c * wx + X.s * wy, py = X.c * wy - X.s * wx;  // frame coordinates
          const Lanes mx0 = px.max(x0).min(x1), my0 = py.max(y0).min(y1);  // closest point
          const Lanes ex = mx0 - px, ey = my0 - py;
          const Lanes d = (ex * ex + ey * ey).sqrt();
          if (!(d > 1e-12).all()) {  // on or inside the box, or at its boundary to round-off
            one(xs[i], ys[i]);
            one(xs[i + 1], ys[i + 1]);
            continue;
          }
          // (29) with one division: t = 1/(d (d + d0)), 1/(d + d0) = t d and
          // |f|/d = (1/(d + d0)^2 - a)/d = t (a (d + d0) - 1/(d + d0)); times 0 beyond d1.
          const Lanes keep = (d < d1).select(Lanes::Ones(), Lanes::Zero());
          const Lanes t = (d * (d + d0)).inverse();
          const Lanes inv = t * d;
          U2 += keep * (inv + d * a - c);
          min2 = min2.min(d);  // beyond d1, d >= d1 >= min
          const Lanes k = keep * (t * (a * (d + d0) - inv));  // grad v(M) = -|f| (M - P)/d
          const Lanes mx = k * ex, my = k * ey;
          fx2 += mx;
          fy2 += my;
          tau2 += mx0 * my - my0 * mx;
        }
        for (; i < count; ++i) one(xs[i], ys[i]);
      });
      out.U += U2.sum();
      out.U_monitor += U2.sum();
      out.min_distance = std::min(out.min_distance, min2.minCoeff());
      fx += fx2.sum(), fy += fy2.sum(), tau += tau2.sum();
    } else {
      points.index_->visitRectangle(X.o, X.c, X.s, body.box_min - reach, body.box_max + reach,
                                    [&](const double* xs, const double* ys, std::size_t count) {
        for (std::size_t i = 0; i < count; ++i) {
          const Vec2 p_F = X.toFrame(xs[i], ys[i]);
          if (!outsideBox(body, p_F, d1)) term(p_F, closestOnEdges(edges, p_F));
        }
      });
    }
    const Vec2 f_W = X.rotate(Vec2(fx, fy));
    for (int i = 0; i < n; ++i) grad[i] += J(0, i) * f_W.x() + J(1, i) * f_W.y() + J(2, i) * tau;
  }
  return out;
}

double ObstaclePotential::clearance(const ObstaclePoints& points, ConstVecRef q, double cap) const {
  double best = cap;
  if (points.hasSolids()) {
    FrameJacobian Js(3, model_.n());
    for (std::size_t b = 0; b < bodies_.size(); ++b) {
      const Pose2 X = model_.framePose(bodies_[b].frame, q, Js);
      best = std::min(best, solidClearance(points, b, X.origin, std::cos(X.heading),
                                           std::sin(X.heading), best));
    }
  }
  if (points.empty()) return best;
  const auto& pts = points.points();
  FrameJacobian J(3, model_.n());
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const Body& body = bodies_[b];
    const std::vector<Edge>& edges = edges_[b];
    const Placed X = place(model_.framePose(body.frame, q, J));
    const Vec2 centre = X.o + X.rotate(body.center);
    const bool rectangle = rectangle_[b];
    auto signedDistance = [&](const Vec2& p_F) {
      const BoundaryPoint bp = rectangle ? closestOnBox(body, p_F) : closestOnEdges(edges, p_F);
      return bp.inside ? -bp.distance : bp.distance;
    };
    // Every point closer to the body than `bound` lies within radius + bound of its centre.
    double bound = best;
    if (!std::isfinite(bound)) {
      const int i = points.nearest(centre);
      if (i < 0) continue;
      bound = signedDistance(X.toFrame(pts[i].x(), pts[i].y()));
    }
    const Vec2 reach = Vec2::Constant(std::max(bound, 0.0));
    points.index_->visitRectangle(X.o, X.c, X.s, body.box_min - reach, body.box_max + reach,
                                  [&](const double* xs, const double* ys, std::size_t count) {
      for (std::size_t i = 0; i < count; ++i) {
        const Vec2 p_F = X.toFrame(xs[i], ys[i]);
        if (!outsideBox(body, p_F, std::max(best, 0.0))) best = std::min(best, signedDistance(p_F));
      }
    });
  }
  return best;
}

// ---------------------------------------------------------------------------------------

BoundPotential::BoundPotential(std::vector<CoordinateBound> bounds, PotentialShape shape)
    : bounds_(std::move(bounds)), shape_(shape) {}

double BoundPotential::evaluate(ConstVecRef q, VecRef grad) const {
  double U = 0.0;
  for (const auto& b : bounds_) {
    const double dp = std::max(0.0, b.max_abs - q[b.index]);
    const double dm = std::max(0.0, b.max_abs + q[b.index]);
    U += shape_.value(dp) + shape_.value(dm);
    grad[b.index] += shape_.force(dp) - shape_.force(dm);  // spec §10
  }
  return U;
}

bool BoundPotential::satisfied(ConstVecRef q) const {
  for (const auto& b : bounds_)
    if (!(std::abs(q[b.index]) <= b.max_abs)) return false;
  return true;
}

}  // namespace pathdeform
