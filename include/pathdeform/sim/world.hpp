#pragma once
/// The true world of a simulation: what the sensor sees and what the robot may hit. It is
/// distinct from what the initial path was planned on.

#include <memory>
#include <vector>

#include "pathdeform/check/geometry.hpp"
#include "pathdeform/geometry.hpp"
#include "pathdeform/potential.hpp"

namespace pathdeform::sim {

/// A blocking grid (an occupancy map's occupied cells) for the world, given by its cell test.
struct Grid {
  std::function<bool(const Vec2&)> blocked;  ///< true inside an occupied cell
  double resolution = 0.05;                  ///< [m], ray-marching step is half of it
  std::vector<Vec2> boundary;                ///< centres of blocking cells next to free ones
};

class World {
 public:
  World() = default;
  /// obstacles: simple polygons in the world frame [m]; grid: optional occupancy grid.
  explicit World(std::vector<Polygon> obstacles, std::shared_ptr<const Grid> grid = nullptr);

  const std::vector<Polygon>& obstacles() const { return obstacles_; }
  const Grid* grid() const { return grid_.get(); }

  /// Distance from p along direction `angle` to the first obstacle, or max_range [m].
  double castRay(const Vec2& p, double angle, double max_range) const;
  /// Distance between a footprint (world-frame polygon) and the obstacles, 0 when they
  /// touch or overlap [m], capped at `cap`.
  double clearance(const Polygon& footprint_W, double cap) const;

 private:
  std::vector<Polygon> obstacles_;
  std::vector<Eigen::Vector4d> boxes_;  // bounding boxes of the obstacles
  std::vector<check::Outline> outlines_;  // the obstacles for the ground-truth geometry
  std::shared_ptr<const Grid> grid_;
  std::unique_ptr<ObstaclePoints> grid_points_;
};

/// The body polygons of `bodies` placed at configuration q, in the world frame.
std::vector<Polygon> footprints(const KinematicModel& model, const std::vector<Body>& bodies,
                                ConstVecRef q);

}  // namespace pathdeform::sim
