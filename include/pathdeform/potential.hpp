#pragma once
/// Obstacle points, the obstacle potential (29)-(30) and the coordinate-bound potential.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "pathdeform/geometry.hpp"
#include "pathdeform/model.hpp"

namespace pathdeform {

/// Obstacle points p_WP in the world frame (laser returns, sampled polygons), with a spatial
/// index so that queries cost what the points near the query cost: the points are sorted
/// into horizontal bands and by x within a band, so a query (a disc, or the rectangle of a
/// body grown by d1) reads one contiguous run of points per band it crosses.
class ObstaclePoints {
 public:
  ObstaclePoints();
  explicit ObstaclePoints(std::vector<Vec2> points);
  /// The points of `base` followed by `extra` (indices base.size() ...). The base's index is
  /// shared, not rebuilt: adding a scan to a large map costs what the scan costs (plus one
  /// copy of the point list for points()).
  ObstaclePoints(const ObstaclePoints& base, std::vector<Vec2> extra);
  /// Becomes that layered set, reusing this set's buffers: rebuilt every cycle with as many
  /// points, it allocates nothing (the reactive loop's remembered scan points).
  void assignLayer(const ObstaclePoints& base, std::span<const Vec2> extra);
  ~ObstaclePoints();
  ObstaclePoints(ObstaclePoints&&) noexcept;
  ObstaclePoints& operator=(ObstaclePoints&&) noexcept;

  const std::vector<Vec2>& points() const;
  std::size_t size() const { return points().size(); }
  bool empty() const { return points().empty(); }

  /// Calls visit(index) for every point with |p - centre| <= radius. Allocates nothing.
  template <class Visitor>
  void forEachWithin(const Vec2& centre, double radius, Visitor&& visit) const;
  /// Index of the point nearest to `centre`, or -1 when empty.
  int nearest(const Vec2& centre) const;
  /// A number that identifies this set of points in the process: no two sets share it, and
  /// an assignment or setSolids changes it (a cache of results can key on it).
  std::uint64_t version() const { return version_; }

  /// Solid obstacles: simple polygons (any orientation, convex or not, any size) whose
  /// interior is an obstacle as well as their boundary, such as the known polygons of a
  /// scenario. The clearance of a configuration (ObstaclePotential::clearance and the
  /// min_distance of evaluate, hence the deformation's stop test) is measured to them exactly,
  /// inside included; the potential's value and gradient still come from the points only, so
  /// give their boundaries as points as well. A layered set (the constructor taking a base)
  /// keeps the base's solids.
  void setSolids(std::vector<Polygon> solids);
  const std::vector<Polygon>& solids() const;
  bool hasSolids() const { return solids_ && !solids_->polygons.empty(); }

  /// What one point stands for, for the success tests [m]: a map cell seen by its centre is
  /// covered by a disc of half its diagonal. The deformation then counts an endpoint within
  /// this of a point as a collision, keeps every sample at least this far, and proves each
  /// cell's motion keeps more than this (Deformer). The potential and the clearance values
  /// are unchanged (distances to the points). 0 (exact points) unless set; a layered set
  /// keeps its base's.
  void setPointExtent(double extent) { point_extent_ = extent; }
  double pointExtent() const { return point_extent_; }

 private:
  friend class ObstaclePotential;  // reads the index in place, without a callback per point
  struct Index;
  std::vector<Vec2> points_;              // every point, in the order given
  std::shared_ptr<const Index> index_;    // over points_ (its layers may be shared)
  struct Solids {
    std::vector<Polygon> polygons;
    std::vector<Eigen::Vector4d> boxes;  // (min x, min y, max x, max y) of each
  };
  std::shared_ptr<const Solids> solids_;  // shared with the layers built on this set
  std::uint64_t version_ = 0;
  double point_extent_ = 0.0;
  void radiusQuery(const Vec2& centre, double radius, void (*cb)(void*, std::size_t),
                   void* ctx) const;
};

template <class Visitor>
void ObstaclePoints::forEachWithin(const Vec2& centre, double radius, Visitor&& visit) const {
  if (empty()) return;
  radiusQuery(
      centre, radius,
      [](void* ctx, std::size_t i) { (*static_cast<std::remove_reference_t<Visitor>*>(ctx))(i); },
      static_cast<void*>(&visit));
}

/// How a point inside a body counts (spec §11, §15.1).
enum class InsideMode {
  Penetration,  ///< [I] default: v(0) + |f(0)| * depth, pushing out through the nearest edge
  Zero,         ///< the paper: no value and no gradient
};

/// "penetration", "zero".
std::string to_string(InsideMode inside);

/// Shape of one point's potential v(d) and force |f(d)| = -dv/dd, (29), spec §11, with the
/// far-field constant subtracted so that v = 0 beyond d_1 (spec §16.4; same gradient).
struct PotentialShape {
  double d0 = 0.1;  ///< force bound at contact [m]
  double d1 = 0.6;  ///< range of influence [m]

  double value(double d) const;  ///< v(d), d >= 0
  double force(double d) const;  ///< |f(d)|
};

/// Per-configuration evaluation of the obstacle potential.
struct PotentialValue {
  double U = 0.0;             ///< potential with the chosen inside mode
  double U_monitor = 0.0;     ///< V_c's integrand: inside points count v(0) (spec §15.2)
  double min_distance = 0.0;  ///< signed distance of the nearest point to any body [m]
                              ///< (negative inside), capped at d_1
};

/// U(q) = sum_i sum_bodies v_i(closest point of the body), (30), with its gradient obtained
/// by holding the closest point fixed in its body frame (spec §11, §15.8).
class ObstaclePotential {
 public:
  ObstaclePotential(const KinematicModel& model, const std::vector<Body>& bodies,
                    PotentialShape shape, InsideMode inside);

  /// Value at q; adds nothing and returns zeros when `points` is empty. grad (n) is written.
  PotentialValue evaluate(const ObstaclePoints& points, ConstVecRef q, VecRef grad) const;
  /// Signed clearance: distance from the nearest obstacle point to the nearest body,
  /// negative when a point is inside a body, min(..., cap) [m].
  double clearance(const ObstaclePoints& points, ConstVecRef q, double cap) const;

  const PotentialShape& shape() const { return shape_; }

  /// A body's polygon as precomputed edges (a, b - a, 1/|b - a|^2), for the closest point.
  struct Edge {
    Vec2 a, ab;
    double inv_length_sq = 0.0;
  };

 private:
  const KinematicModel& model_;
  std::vector<Body> bodies_;
  PotentialShape shape_;
  InsideMode inside_;
  std::vector<std::vector<Edge>> edges_;  // per body
  std::vector<bool> rectangle_;            // per body: an axis-aligned box in its frame
  // Signed distance of body b placed at (origin, c, s) to the solids, capped at cap.
  double solidClearance(const ObstaclePoints& points, std::size_t b, const Vec2& origin,
                        double c, double s, double cap) const;
  mutable Polygon placed_;  // a body's vertices in the world, sized once (no allocation)
};

/// Potential keeping |q_i| <= max_abs for each bound (the car's steering bound, spec §10):
/// U = w(delta_+) + w(delta_-), delta_+- = max_abs -+ q_i, with the shape of (29).
class BoundPotential {
 public:
  BoundPotential(std::vector<CoordinateBound> bounds, PotentialShape shape);
  /// Adds the bound gradient to grad and returns the value.
  double evaluate(ConstVecRef q, VecRef grad) const;
  /// True when every bound holds at q.
  bool satisfied(ConstVecRef q) const;
  const std::vector<CoordinateBound>& bounds() const { return bounds_; }

 private:
  std::vector<CoordinateBound> bounds_;
  PotentialShape shape_;
};

}  // namespace pathdeform
