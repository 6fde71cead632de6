#pragma once
/// What the robot's sensors have looked at: a grid of cells with the time each was last
/// observed, ray-traced from every laser scan (a cell crossed by a beam, or holding its hit,
/// is observed). "Never blind" (issue 12) asks that every footprint the robot sweeps lie in
/// cells observed within the scan memory: the map's free cells do not count, and neither
/// does space behind the robot that no sensor covers.
///
/// The grid is a fixed torus of cells addressed by their integer coordinates modulo its side,
/// each slot keeping the coordinates it holds: it follows the robot anywhere without being
/// moved or reallocated, and a slot overwritten by a far cell simply reads as unobserved.

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "pathdeform/geometry.hpp"
#include "pathdeform/types.hpp"

namespace pathdeform::reactive {

/// One laser scan as the sensor took it (sensor_msgs/LaserScan's fields), in the world frame
/// through the robot's estimate.
struct LaserScan {
  Pose2 pose;                    ///< the sensor's pose in the world [m, rad]
  double angle_min = 0.0;        ///< angle of the first beam in the sensor's frame [rad]
  double angle_increment = 0.0;  ///< between beams [rad]
  double range_max = 0.0;        ///< a range at or beyond this, or not finite: no return [m]
  std::span<const double> ranges;  ///< one per beam [m]
};

class FreeSpace {
 public:
  /// cell: side of a cell [m]; reach: the farthest a query or a traced beam lies from the
  /// robot [m]. The torus is at least 2 reach across, so that no two cells within reach of
  /// the robot share a slot.
  FreeSpace(double cell, double reach);

  double cell() const { return cell_; }
  double reach() const { return reach_; }

  /// Forgets everything.
  void clear();
  /// Every cell a beam crosses up to its hit (or to range_max, or to `range` from the sensor
  /// when shorter) is observed free at t; the cell of a hit (within reach) is not: it is
  /// unobserved again, whatever an earlier beam said.
  void addScan(double t, const LaserScan& scan, double range);
  /// Every cell whose centre lies within `margin` of the convex counter-clockwise polygon is
  /// observed at t (the space the robot's own body fills is free).
  void addPolygon(double t, std::span<const Vec2> convex_ccw, double margin = 0.0);
  /// The time the cell of p was last observed; -infinity when never (or overwritten).
  double observed(const Vec2& p) const;
  /// Whether every cell whose centre lies inside the convex counter-clockwise polygon was
  /// observed at or after `since` (a polygon smaller than a cell asks for its centre's cell).
  bool covers(std::span<const Vec2> convex_ccw, double since) const;
  /// The same, and every cell whose centre lies within `margin` outside the polygon was
  /// observed too, or is `explained` (given its centre): a beam that passes beside an
  /// obstacle marks cells the obstacle partly fills, so the polygon may touch an obstacle
  /// whose cells all read observed; the obstacle's interior, where no beam goes, lies within
  /// a cell's diagonal of any point of it (for an obstacle at least two cells thick).
  bool covers(std::span<const Vec2> convex_ccw, double since, double margin,
              const std::function<bool(const Vec2&)>& explained) const;
  /// The same question as a time: -infinity when the polygon is not covered at `since`,
  /// otherwise a time T >= since such that it stays covered for every later `since` up to T
  /// while version() does not change (the oldest observation it relies on; a lower bound, as
  /// cells observed at `since` are not asked whether they are explained).
  double coverTime(std::span<const Vec2> convex_ccw, double since, double margin,
                   const std::function<bool(const Vec2&)>& explained) const;
  /// Changes whenever a cell's observation is lost (a hit, a slot taken by a far cell, clear):
  /// until it changes, observation times only grow, so a coverTime stays a lower bound.
  std::uint64_t version() const { return version_; }
  /// Every cell whose centre lies within `margin` of the convex counter-clockwise polygon and
  /// that was observed at or after `since` is observed at t again: what a robot stands next
  /// to, and saw, stays observed while it stays there (its sensors may not look there now).
  void refresh(double t, std::span<const Vec2> convex_ccw, double margin, double since);

 private:
  std::size_t slot(std::int64_t ix, std::int64_t iy) const;
  void mark(std::int64_t ix, std::int64_t iy, double t);
  void unmark(const Vec2& p);
  struct Box {
    std::int64_t ix0, iy0, ix1, iy1;
  };
  bool cellBox(std::span<const Vec2> poly, double margin, Box& box) const;
  std::int64_t index(double x) const;
  double cell_, reach_;
  std::int64_t side_ = 0;             // slots across
  std::vector<std::uint64_t> keys_;   // the packed (ix, iy) a slot holds
  std::vector<double> times_;         // -infinity: the slot holds nothing
  std::uint64_t version_ = 0;
};

}  // namespace pathdeform::reactive
