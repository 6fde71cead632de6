#pragma once
/// The jobs of the command line, as functions: plan, deform and simulate a scenario. The CLI
/// and the Python bindings call these; they print and write nothing.

#include <functional>

#include "pathdeform/io/scenario.hpp"
#include "pathdeform/planning/planner.hpp"
#include "pathdeform/record.hpp"
#include "pathdeform/sim/simulation.hpp"

namespace pathdeform::app {

/// What the robot knows of a scenario's obstacles: obstaclePoints() (points, the polygons'
/// sampled boundaries, the map's blocking-cell boundary) with obstacles.polygons as solids, so
/// that a configuration inside a known polygon is a collision whatever the polygon's size,
/// and, with a map, a point extent of half a cell's diagonal (a wall cell is seen by its
/// centre; ObstaclePoints::setPointExtent).
ObstaclePoints knownObstacles(const io::Scenario& scenario);

/// The planner's view of a scenario: its obstacle points, the map's free cells (unknown
/// counts as blocked when unknown_is_occupied), the map's bounds or else the obstacles' and
/// endpoints' bounding box with a margin.
planning::PlanningWorld planningWorld(const io::Scenario& scenario, const ObstaclePoints& obstacles);

/// Plans the scenario's initial path from path.start to path.goal on what the robot knows:
/// obstaclePoints() and the points it has `seen`. Needs a goal.
planning::PlanResult planScenario(const io::Scenario& scenario,
                                  const std::vector<Vec2>& seen = {});

/// The true world of a simulation: world.map (or else the known map) as a grid of occupied
/// cells, obstacles.polygons, obstacles.points (as 4 cm squares) and world.obstacles.
sim::World trueWorld(const io::Scenario& scenario);

/// What a robot without a map knows at its start: the points of every sensor's first scan
/// of the true world from path.start (the simulation's seed, localisation error included).
/// Empty with a known map, or without a start.
std::vector<Vec2> firstScan(const io::Scenario& scenario);

/// The outcome of deform: the plan when one was needed, then the deformation.
struct DeformOutcome {
  std::optional<planning::PlanResult> plan;  ///< set when the scenario was planned first
  DeformationRecord record;                  ///< empty record when planning failed
  bool planned_ok() const { return !plan || plan->status == planning::PlanStatus::Planned; }
};
/// Plans first when scenario.needsPlanning() (and stores the plan in initial_path), then
/// deforms the initial path against obstaclePoints().
DeformOutcome deformScenario(io::Scenario& scenario, int snapshot_count = 6);

/// The simulation's input from a scenario: the known obstacles are obstaclePoints() with the
/// known polygons as solids, the true world is trueWorld(). Throws io::ScenarioError when the scenario has more obstacle points
/// than the simulated laser can ray-cast in reasonable time (20,000).
sim::SimulationInput simulationInput(const io::Scenario& scenario);

/// Every setting of the scenario's controller (deformation, reactive, follower, and the
/// controller's own from the `simulation` block).
reactive::ControllerConfig controllerConfig(const io::Scenario& scenario);
/// What the controller knows before it moves: obstaclePoints(), the known polygons as solids,
/// a map cell's point extent. simulationInput fills its static_* fields the same way.
reactive::KnownObstacles controllerKnowledge(const io::Scenario& scenario);

/// The replanner of a closed-loop run (issue 12): plans with the scenario's planner from where
/// the robot stands to the goal on what it knows (the scenario's map and polygons plus the
/// remembered scan points), within 8 m of start and goal on a map, reversing where the
/// request's may_reverse allows (PlanningWorld::may_reverse), another seed per attempt. A
/// start closer to a point than planner.clearance (the robot stopped near an obstacle) is
/// retried with a quarter of it.
reactive::Replanner replanner(const io::Scenario& scenario);

struct SimulateOutcome {
  std::optional<planning::PlanResult> plan;
  sim::Trace trace;
  bool planned_ok() const { return !plan || plan->status == planning::PlanStatus::Planned; }
};
/// Plans first when needed (without a map, on the known obstacles and the first scan), then
/// runs the closed-loop simulation. Throws io::ScenarioError as
/// simulationInput does.
SimulateOutcome simulateScenario(io::Scenario& scenario,
                                 const std::function<void(double, double)>& progress = {});

}  // namespace pathdeform::app
