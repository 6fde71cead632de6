#pragma once
/// Initial paths from a sampling-based planner (OMPL), admissible for the model.

#include <functional>
#include <string>
#include <vector>

#include "pathdeform/geometry.hpp"
#include "pathdeform/model.hpp"
#include "pathdeform/path.hpp"
#include "pathdeform/potential.hpp"

namespace pathdeform::planning {

/// Every parameter of the planner, with its unit and default.
struct PlannerSettings {
  double time_limit = 2.0;      ///< wall-clock budget [s]
  double turning_radius = 0.8;  ///< minimum turning radius of the reference point [m]
  bool reverse = true;          ///< Reeds-Shepp (true) or Dubins, forward only (false)
  double clearance = 0.05;      ///< required distance from every body to every obstacle [m]
  double step = 0.04;           ///< sampling step of the output path in s [m]
  unsigned seed = 1;            ///< OMPL random seed: same seed, same path
};

enum class PlanStatus {
  Planned,       ///< an admissible, collision-free path
  StartInvalid,  ///< the start collides, violates a bound or lies outside free space
  GoalInvalid,   ///< the same for the goal
  NoPath,        ///< no admissible collision-free path found within the time limit
  InvalidInput,  ///< settings or dimensions rejected
};
/// "planned", "start_invalid", "goal_invalid", "no_path", "invalid_input".
std::string to_string(PlanStatus status);

/// The world the planner sees: obstacle points for the footprint clearance test, a
/// free-space predicate for the reference point of every body frame (a map's free cells; it
/// rules out a robot lying wholly inside an unknown or occupied region) and the bounds of the
/// sampled workspace (min x, min y, max x, max y) [m].
struct PlanningWorld {
  const ObstaclePoints* obstacles = nullptr;
  std::function<bool(const Vec2&)> is_free;  ///< empty: everywhere free
  Eigen::Vector4d bounds = Eigen::Vector4d::Zero();
};

struct PlanResult {
  PlanStatus status = PlanStatus::InvalidInput;
  Path path;                           ///< N+1 samples, step <= settings.step, when Planned
  std::vector<InputSegment> segments;  ///< the inputs that integrate to `path` from the start
  double planning_time = 0.0;          ///< [s]
  double min_clearance = 0.0;  ///< of the returned path, checked 4x finer than its samples [m]
  std::string message;
};

/// Plans from `start` to `goal` (n numbers each) for `model` with `bodies`:
/// - unicycle and car: OMPL Reeds-Shepp (or Dubins) state space for (x, y, theta) with the
///   turning radius; for the car the steering angle follows the curvature, with steering
///   changes made at standstill, so the path is exactly admissible;
/// - trailer: the robot's Reeds-Shepp path, the trailer angle integrated along it, its
///   footprint and hitch bound checked on the result (the last coordinate of the goal is not
///   imposed: the trailer angle at arrival is what the motion gives).
/// The output is built with integrateInputs from the segments, so recoverInputs gives
/// u_perp = 0 to round-off.
PlanResult plan(const KinematicModel& model, const std::vector<Body>& bodies,
                const PlanningWorld& world, const Vec& start, const Vec& goal,
                const PlannerSettings& settings);

}  // namespace pathdeform::planning
