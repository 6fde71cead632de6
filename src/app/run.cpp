// The jobs of the command line as functions: plan, deform and simulate a scenario.

#include "pathdeform/app/run.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

namespace pathdeform::app {

namespace {

constexpr double kBoundsMargin = 2.0;      // around the obstacles and endpoints [m]
constexpr double kReplanReach = 8.0;       // on a map, replans search this far around the ends [m]
constexpr double kPointSquareHalf = 0.02;  // obstacles.points become 4 cm squares in the world
// The simulated laser tests every true-world polygon for every beam, so each point costs a
// square per beam per scan: past this many a run would take hours, not seconds.
constexpr std::size_t kMaxSimulatedPoints = 20'000;

/// Refuses what the simulation cannot do in reasonable time, as bad input (exit 2).
void checkSimulable(const io::Scenario& scenario) {
  if (scenario.points.size() > kMaxSimulatedPoints)
    throw io::ScenarioError(
        "obstacles.points: too many for simulate (got " + std::to_string(scenario.points.size()) +
        ", at most " + std::to_string(kMaxSimulatedPoints) +
        "; each point is a 4 cm square of the simulated world: use a map or polygons)");
}

Vec startOf(const io::Scenario& scenario) {
  if (scenario.start) return *scenario.start;
  if (scenario.initial_path.sampleCount() > 0) return scenario.initial_path.front();
  return {};
}

// A wall cell of the map is seen by its centre: half its diagonal covers it.
double mapPointExtent(const io::Scenario& scenario) {
  return scenario.map ? scenario.map->resolution() * std::sqrt(0.5) : 0.0;
}

}  // namespace

sim::World trueWorld(const io::Scenario& scenario) {
  std::vector<Polygon> truth = scenario.polygons;
  const double a = kPointSquareHalf;
  for (const Vec2& p : scenario.points)
    truth.push_back({p + Vec2(-a, -a), p + Vec2(a, -a), p + Vec2(a, a), p + Vec2(-a, a)});
  truth.insert(truth.end(), scenario.world_obstacles.begin(), scenario.world_obstacles.end());
  std::shared_ptr<const sim::Grid> grid;
  // world.map is the true world's map; without it the known map is true.
  if (std::shared_ptr<const maps::OccupancyMap> map =
          scenario.world_map ? scenario.world_map : scenario.map) {
    auto g = std::make_shared<sim::Grid>();
    // A laser sees walls, not unexplored space: only occupied cells block it.
    g->blocked = [map](const Vec2& p) { return map->atWorld(p) == maps::Cell::Occupied; };
    g->resolution = map->resolution();
    g->boundary = map->boundaryPoints(false);
    grid = std::move(g);
  }
  return sim::World(std::move(truth), std::move(grid));
}

ObstaclePoints knownObstacles(const io::Scenario& scenario) {
  ObstaclePoints known(scenario.obstaclePoints());
  if (!scenario.polygons.empty()) known.setSolids(scenario.polygons);
  known.setPointExtent(mapPointExtent(scenario));
  return known;
}

planning::PlanningWorld planningWorld(const io::Scenario& scenario,
                                      const ObstaclePoints& obstacles) {
  planning::PlanningWorld world;
  world.obstacles = &obstacles;
  world.polygons = scenario.polygons;
  if (scenario.map) {
    std::shared_ptr<const maps::OccupancyMap> map = scenario.map;
    const bool unknown_blocks = scenario.unknown_is_occupied;
    world.is_free = [map, unknown_blocks](const Vec2& p) {
      const maps::Cell c = map->atWorld(p);
      return c == maps::Cell::Free || (!unknown_blocks && c == maps::Cell::Unknown);
    };
    world.bounds = map->bounds();
    world.point_extent = mapPointExtent(scenario);
    return world;
  }
  constexpr double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector4d box(inf, inf, -inf, -inf);
  auto grow = [&box](const Vec2& p) {
    box[0] = std::min(box[0], p.x());
    box[1] = std::min(box[1], p.y());
    box[2] = std::max(box[2], p.x());
    box[3] = std::max(box[3], p.y());
  };
  for (const Vec2& p : scenario.obstaclePoints()) grow(p);
  const Vec start = startOf(scenario);
  if (start.size() >= 2) grow(start.head<2>());
  if (scenario.goal && scenario.goal->size() >= 2) grow(scenario.goal->head<2>());
  if (!box.allFinite()) box.setZero();
  world.bounds =
      box + Eigen::Vector4d(-kBoundsMargin, -kBoundsMargin, kBoundsMargin, kBoundsMargin);
  return world;
}

planning::PlanResult planScenario(const io::Scenario& scenario,
                                  const std::vector<Vec2>& seen) {
  if (!scenario.goal || !scenario.model) {
    planning::PlanResult result;
    result.status = planning::PlanStatus::InvalidInput;
    result.message = !scenario.model ? "the scenario has no model" : "path.goal: needed to plan";
    return result;
  }
  // The planner tests the known polygons exactly itself (PlanningWorld::polygons).
  std::vector<Vec2> known = scenario.obstaclePoints();
  known.insert(known.end(), seen.begin(), seen.end());
  const ObstaclePoints obstacles(std::move(known));
  return planning::plan(*scenario.model, scenario.bodies, planningWorld(scenario, obstacles),
                        startOf(scenario), *scenario.goal, scenario.planner);
}

std::vector<Vec2> firstScan(const io::Scenario& scenario) {
  if (scenario.map || !scenario.model) return {};
  const Vec start = startOf(scenario);
  if (start.size() != scenario.model->n() || !start.allFinite()) return {};
  const sim::World world = trueWorld(scenario);
  sim::SensorRig rig(*scenario.model, scenario.sensors);
  std::mt19937 rng(scenario.simulation.seed);
  std::vector<Vec2> points;
  std::vector<reactive::LaserScan> scans;
  rig.take(0.0, world, start, scenario.localization.estimate(start, 0.0), rng, points, scans);
  return points;
}

DeformOutcome deformScenario(io::Scenario& scenario, int snapshot_count) {
  DeformOutcome outcome;
  if (scenario.needsPlanning()) {
    outcome.plan = planScenario(scenario);
    if (!outcome.planned_ok()) return outcome;
    scenario.initial_path = outcome.plan->path;
  }
  Deformer deformer(*scenario.model, scenario.bodies, scenario.settings);
  const ObstaclePoints obstacles = knownObstacles(scenario);
  outcome.record = recordDeformation(deformer, scenario.initial_path, obstacles, snapshot_count);
  return outcome;
}

sim::SimulationInput simulationInput(const io::Scenario& scenario) {
  checkSimulable(scenario);
  sim::SimulationInput in;
  in.model = scenario.model;
  in.bodies = scenario.bodies;
  in.planned = scenario.initial_path;
  reactive::KnownObstacles known = controllerKnowledge(scenario);
  in.static_points = std::move(known.points);
  in.static_solids = std::move(known.solids);
  in.static_point_extent = known.point_extent;

  in.world = trueWorld(scenario);

  in.lasers = scenario.sensors;
  in.replanner = replanner(scenario);
  in.localization = scenario.localization;
  in.deformation = scenario.settings;
  in.reactive = scenario.reactive;
  in.follower = scenario.follower;
  in.simulation = scenario.simulation;
  return in;
}

reactive::ControllerConfig controllerConfig(const io::Scenario& scenario) {
  return {scenario.settings, scenario.reactive, scenario.follower, scenario.simulation};
}

reactive::KnownObstacles controllerKnowledge(const io::Scenario& scenario) {
  return {scenario.obstaclePoints(), scenario.polygons, mapPointExtent(scenario)};
}

reactive::Replanner replanner(const io::Scenario& scenario) {
  const auto known = std::make_shared<const io::Scenario>(scenario);
  return [known](const reactive::ReplanRequest& request) {
    reactive::ReplanResult result;
    const ObstaclePoints points(
        std::vector<Vec2>(request.known_points.begin(), request.known_points.end()));
    planning::PlanningWorld world = planningWorld(*known, points);
    if (known->map) {  // a detour near start and goal: sampling a whole building is slow
      const Vec2 lo = request.start.head<2>().cwiseMin(request.goal.head<2>()) -
                      Vec2::Constant(kReplanReach);
      const Vec2 hi = request.start.head<2>().cwiseMax(request.goal.head<2>()) +
                      Vec2::Constant(kReplanReach);
      world.bounds.head<2>() = world.bounds.head<2>().cwiseMax(lo);
      world.bounds.tail<2>() = world.bounds.tail<2>().cwiseMin(hi);
    } else {  // the world is what the robot knows, around its start and goal
      const auto grow = [&world](const Vec2& p) {
        world.bounds.head<2>() = world.bounds.head<2>().cwiseMin(p - Vec2::Constant(kBoundsMargin));
        world.bounds.tail<2>() = world.bounds.tail<2>().cwiseMax(p + Vec2::Constant(kBoundsMargin));
      };
      grow(request.start.head<2>());
      grow(request.goal.head<2>());
      for (const Vec2& p : request.known_points) grow(p);
    }
    // Reversing (and turning on the spot) only where the sensors observed the space.
    world.may_reverse = request.may_reverse;
    planning::PlannerSettings settings = known->planner;
    // Another seed for each replan, the same in every run.
    settings.seed += static_cast<unsigned>(request.attempt);
    planning::PlanResult plan = planning::plan(*known->model, known->bodies, world, request.start,
                                               request.goal, settings);
    if (plan.status == planning::PlanStatus::StartInvalid) {
      settings.clearance *= 0.25;
      plan = planning::plan(*known->model, known->bodies, world, request.start, request.goal,
                            settings);
    }
    result.planned = plan.status == planning::PlanStatus::Planned;
    if (result.planned)
      result.path = std::move(plan.path);
    else
      result.message = planning::to_string(plan.status) + ": " + plan.message;
    return result;
  };
}

SimulateOutcome simulateScenario(io::Scenario& scenario,
                                 const std::function<void(double, double)>& progress) {
  checkSimulable(scenario);  // before planning: bad input is refused before any work
  SimulateOutcome outcome;
  if (scenario.needsPlanning()) {
    // Without a map the robot knows its first scan too.
    outcome.plan = planScenario(scenario, firstScan(scenario));
    if (!outcome.planned_ok()) return outcome;
    scenario.initial_path = outcome.plan->path;
  }
  outcome.trace = sim::simulate(simulationInput(scenario), progress);
  return outcome;
}

}  // namespace pathdeform::app
