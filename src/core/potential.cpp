#include "pathdeform/potential.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>

namespace pathdeform {

// ---------------------------------------------------------------------------------------
// ObstaclePoints: a nanoflann k-d tree over the points it owns.

struct ObstaclePoints::Index {
  std::vector<Vec2> pts;
  // nanoflann dataset adaptor interface.
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return pts[i][dim]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Index>,
                                                   Index, 2, std::size_t>;
  std::unique_ptr<Tree> tree;

  explicit Index(std::vector<Vec2> p) : pts(std::move(p)) {
    if (!pts.empty())
      tree = std::make_unique<Tree>(2, *this, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  }
};

namespace {
// A nanoflann result set that forwards every point within the radius to a callback, so a
// query allocates nothing.
struct CallbackResultSet {
  double radius_sq;
  void (*cb)(void*, std::size_t);
  void* ctx;
  std::size_t count = 0;
  void init() {}
  std::size_t size() const { return count; }
  bool full() const { return true; }
  double worstDist() const { return radius_sq; }
  bool addPoint(double dist_sq, std::size_t index) {
    if (dist_sq <= radius_sq) {
      ++count;
      cb(ctx, index);
    }
    return true;
  }
};
}  // namespace

ObstaclePoints::ObstaclePoints() : index_(std::make_unique<Index>(std::vector<Vec2>{})) {}
ObstaclePoints::ObstaclePoints(std::vector<Vec2> points)
    : index_(std::make_unique<Index>(std::move(points))) {}
ObstaclePoints::~ObstaclePoints() = default;
ObstaclePoints::ObstaclePoints(ObstaclePoints&&) noexcept = default;
ObstaclePoints& ObstaclePoints::operator=(ObstaclePoints&&) noexcept = default;

const std::vector<Vec2>& ObstaclePoints::points() const { return index_->pts; }

void ObstaclePoints::radiusQuery(const Vec2& centre, double radius, void (*cb)(void*, std::size_t),
                                 void* ctx) const {
  if (!index_->tree) return;
  CallbackResultSet set{radius * radius, cb, ctx};
  const double query[2] = {centre.x(), centre.y()};
  index_->tree->findNeighbors(set, query, nanoflann::SearchParams(32, 0.0f, false));
}

int ObstaclePoints::nearest(const Vec2& centre) const {
  if (!index_->tree) return -1;
  std::size_t index = 0;
  double dist_sq = 0.0;
  nanoflann::KNNResultSet<double, std::size_t> set(1);
  set.init(&index, &dist_sq);
  const double query[2] = {centre.x(), centre.y()};
  index_->tree->findNeighbors(set, query, nanoflann::SearchParams());
  return static_cast<int>(index);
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
    : model_(model), bodies_(bodies), shape_(shape), inside_(inside) {}

namespace {

// A body frame placed at a configuration: the rotation is computed once, not per point.
struct Placed {
  Vec2 o;
  double c, s;
  Vec2 toFrame(const Vec2& p_W) const {
    const Vec2 d = p_W - o;
    return Vec2(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  }
  Vec2 rotate(const Vec2& v_F) const {
    return Vec2(c * v_F.x() - s * v_F.y(), s * v_F.x() + c * v_F.y());
  }
};

Placed place(const Pose2& X) { return Placed{X.origin, std::cos(X.heading), std::sin(X.heading)}; }

// True when p_F is farther than `margin` from the body's bounding box (a cheap rejection).
bool outsideBox(const Body& body, const Vec2& p_F, double margin) {
  return p_F.x() < body.box_min.x() - margin || p_F.x() > body.box_max.x() + margin ||
         p_F.y() < body.box_min.y() - margin || p_F.y() > body.box_max.y() + margin;
}

// d p_WM / dq projected on a direction, for a point M fixed in a frame with pose X and pose
// Jacobian J (spec §9.3): translation rows plus J_rot (p_WM - p_WF) times the heading row.
inline Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxDimension>
projectedJacobian(const FrameJacobian& J, const Vec2& r_WM, const Vec2& direction) {
  const Vec2 perp(-r_WM.y(), r_WM.x());  // [[0, -1], [1, 0]] (p_WM - p_WF)
  return direction.x() * J.row(0) + direction.y() * J.row(1) + direction.dot(perp) * J.row(2);
}

}  // namespace

PotentialValue ObstaclePotential::evaluate(const ObstaclePoints& points, ConstVecRef q,
                                           VecRef grad) const {
  PotentialValue out;
  out.min_distance = shape_.d1;
  grad.setZero();
  if (points.empty()) return out;
  const int n = model_.n();
  const double v0 = shape_.value(0.0), f0 = shape_.force(0.0), d1 = shape_.d1;
  const auto& pts = points.points();
  FrameJacobian J(3, n);
  for (const Body& body : bodies_) {
    const Placed X = place(model_.framePose(body.frame, q, J));
    const Vec2 centre = X.o + X.rotate(body.center);
    points.forEachWithin(centre, body.radius + d1, [&](std::size_t i) {
      const Vec2 p_F = X.toFrame(pts[i]);
      if (outsideBox(body, p_F, d1)) return;
      const BoundaryPoint bp = closestBoundaryPoint(body.polygon, p_F);
      const double d = bp.distance;
      if (!bp.inside && d >= d1) return;
      // Closest point M held fixed in the body frame; n = (M - P)/d in the world frame.
      const Vec2 r_WM = X.rotate(bp.point);
      const Vec2 n_W = d > 1e-12 ? Vec2(X.rotate(bp.point - p_F) / d) : Vec2::Zero();
      if (!bp.inside) {
        out.min_distance = std::min(out.min_distance, d);
        const double v = shape_.value(d);
        out.U += v;
        out.U_monitor += v;
        // grad v(M) = -|f| (M - P)/d, (29); chain rule through dM/dq.
        if (d > 1e-12) grad -= shape_.force(d) * projectedJacobian(J, r_WM, n_W).transpose();
        return;
      }
      out.min_distance = std::min(out.min_distance, -d);
      out.U_monitor += v0;
      if (inside_ == InsideMode::Zero) return;  // the paper: no value, no gradient
      // [I] penetration: v(0) + |f(0)| depth, continuous with the outside branch; its
      // gradient pushes the body so that P leaves through the nearest edge.
      out.U += v0 + f0 * d;
      if (d > 1e-12) grad += f0 * projectedJacobian(J, r_WM, n_W).transpose();
    });
  }
  return out;
}

double ObstaclePotential::clearance(const ObstaclePoints& points, ConstVecRef q, double cap) const {
  double best = cap;
  if (points.empty()) return best;
  const auto& pts = points.points();
  FrameJacobian J(3, model_.n());
  for (const Body& body : bodies_) {
    const Placed X = place(model_.framePose(body.frame, q, J));
    const Vec2 centre = X.o + X.rotate(body.center);
    auto signedDistance = [&](const Vec2& p_F) {
      const BoundaryPoint bp = closestBoundaryPoint(body.polygon, p_F);
      return bp.inside ? -bp.distance : bp.distance;
    };
    // Every point closer to the body than `bound` lies within radius + bound of its centre.
    double bound = best;
    if (!std::isfinite(bound)) bound = signedDistance(X.toFrame(pts[points.nearest(centre)]));
    points.forEachWithin(centre, body.radius + std::max(bound, 0.0), [&](std::size_t i) {
      const Vec2 p_F = X.toFrame(pts[i]);
      if (outsideBox(body, p_F, std::max(best, 0.0))) return;
      best = std::min(best, signedDistance(p_F));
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
