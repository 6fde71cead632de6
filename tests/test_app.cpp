// The jobs of the CLI as functions: planning on a real map, deform and simulate planning
// first, and the mapping of scenario keys onto the simulation's input.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "pathdeform/app/run.hpp"

namespace pathdeform::app {
namespace {

namespace fs = std::filesystem;

const fs::path kData = fs::path(PATHDEFORM_SOURCE_DIR) / "tests" / "data";

io::Scenario depotScenario() { return io::loadScenario((kData / "plan_depot.yaml").string()); }

/// Smallest clearance of the path's samples, and of midpoints between them, against the
/// scenario's known obstacles (an independent check: the Deformer's clearance, not the
/// planner's).
double sampledClearance(const io::Scenario& scenario, const Path& path) {
  const Deformer deformer(*scenario.model, scenario.bodies, scenario.settings);
  const ObstaclePoints obstacles(scenario.obstaclePoints());
  const Path fine = path.resampled(path.cells() * 2);
  double least = std::numeric_limits<double>::infinity();
  for (int j = 0; j < fine.sampleCount(); ++j)
    least = std::min(least, deformer.clearance(fine.sample(j), obstacles, 1.0));
  return least;
}

TEST(App, PlansAnAdmissibleCollisionFreePathOnTheDepotMap) {
  const io::Scenario scenario = depotScenario();
  ASSERT_TRUE(scenario.needsPlanning());
  const planning::PlanResult plan = planScenario(scenario);
  ASSERT_EQ(plan.status, planning::PlanStatus::Planned) << plan.message;
  const Path& path = plan.path;
  ASSERT_GE(path.sampleCount(), 2);
  EXPECT_LE(path.step(), scenario.planner.step + 1e-12);
  EXPECT_LT((path.front() - *scenario.start).norm(), 1e-9);
  EXPECT_LT((path.back().head<2>() - scenario.goal->head<2>()).norm(), 1e-3);
  // Admissible: the inputs along the extra field (sideways motion) vanish.
  Mat u;
  recoverInputs(*scenario.model, path, u);
  EXPECT_LT(u.row(2).cwiseAbs().maxCoeff(), 1e-9);
  // Collision-free at the planner's clearance, checked twice as finely; every sample in a
  // free cell of the map.
  EXPECT_GE(sampledClearance(scenario, path), scenario.planner.clearance - 1e-6);
  for (int j = 0; j < path.sampleCount(); ++j)
    EXPECT_EQ(scenario.map->atWorld(path.sample(j).head<2>()), maps::Cell::Free) << "sample " << j;
}

TEST(App, StartInAnOccupiedCellIsAPlanStatus) {
  io::Scenario scenario = io::loadScenario((kData / "plan_start_occupied.yaml").string());
  ASSERT_EQ(scenario.map->atWorld(scenario.start->head<2>()), maps::Cell::Occupied);
  const planning::PlanResult plan = planScenario(scenario);
  EXPECT_EQ(plan.status, planning::PlanStatus::StartInvalid) << plan.message;
  EXPECT_FALSE(plan.message.empty());
  // deform stops after the failed plan and deforms nothing.
  const DeformOutcome outcome = deformScenario(scenario);
  ASSERT_TRUE(outcome.plan);
  EXPECT_FALSE(outcome.planned_ok());
  EXPECT_EQ(outcome.record.history.size(), 0u);
  EXPECT_EQ(scenario.initial_path.sampleCount(), 0);
}

TEST(App, PlanWithoutGoalIsInvalidInput) {
  const io::Scenario scenario = io::parseScenario(R"(
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 1}]}
)");
  EXPECT_EQ(planScenario(scenario).status, planning::PlanStatus::InvalidInput);
}

TEST(App, DeformPlansFirstWhenNeeded) {
  io::Scenario scenario = depotScenario();
  const DeformOutcome outcome = deformScenario(scenario, 2);
  ASSERT_TRUE(outcome.plan);
  ASSERT_TRUE(outcome.planned_ok()) << outcome.plan->message;
  EXPECT_FALSE(scenario.needsPlanning());  // the plan is the scenario's initial path now
  EXPECT_EQ(scenario.initial_path.samples(), outcome.plan->path.samples());
  EXPECT_EQ(outcome.record.initial.samples(), outcome.plan->path.samples());
  // A planned path is already clear of the map: nothing to repair.
  EXPECT_EQ(outcome.record.result.status, Status::CollisionFree) << outcome.record.result.message;
  EXPECT_LT(outcome.record.metrics.endpoint_error, 1e-9);

  // A scenario with a path does not plan.
  io::Scenario given = io::parseScenario(R"(
robot: {model: unicycle}
path: {start: [0, 0, 0], goal: [2, 0, 0], segments: [{inputs: [1, 0], length: 2}]}
)");
  EXPECT_FALSE(deformScenario(given).plan);
}

TEST(App, PlanningWorldBounds) {
  const io::Scenario mapped = depotScenario();
  const ObstaclePoints none(std::vector<Vec2>{});
  const planning::PlanningWorld w = planningWorld(mapped, none);
  EXPECT_EQ(w.obstacles, &none);
  EXPECT_EQ(w.bounds, mapped.map->bounds());
  ASSERT_TRUE(w.is_free);
  EXPECT_TRUE(w.is_free(Vec2(2.0, 2.0)));
  EXPECT_FALSE(w.is_free(Vec2(5.0, 0.225)));  // the south wall
  EXPECT_FALSE(w.is_free(Vec2(-5.0, -5.0)));  // outside the grid: unknown, blocked

  io::Scenario unknown_free = mapped;
  unknown_free.unknown_is_occupied = false;
  const planning::PlanningWorld u = planningWorld(unknown_free, none);
  EXPECT_TRUE(u.is_free(Vec2(-5.0, -5.0)));
  EXPECT_FALSE(u.is_free(Vec2(5.0, 0.225)));

  // No map: the obstacles' and endpoints' bounding box grown by 2 m; everywhere free.
  const io::Scenario open = io::parseScenario(R"(
robot: {model: unicycle}
path: {start: [0, 0, 0], goal: [6, 1, 0]}
obstacles: {points: [[3, -2]]}
)");
  const planning::PlanningWorld o = planningWorld(open, none);
  EXPECT_FALSE(o.is_free);
  EXPECT_TRUE(o.bounds.isApprox(Eigen::Vector4d(-2, -4, 8, 3)));
}

TEST(App, SimulationInputMapsTheScenarioKeys) {
  const io::Scenario s = io::parseScenario(R"(
robot: {model: trailer}
path: {start: [0, 0, 0, 0], segments: [{inputs: [1, 0], length: 4}]}
obstacles:
  points: [[2, 1]]
  polygons: [[[0, 1.5], [4, 1.5], [4, 1.7], [0, 1.7]]]
world:
  obstacles: [[[2, -0.2], [2.4, -0.2], [2.4, 0.2], [2, 0.2]]]
sensor: {body: trailer, pose: [-1.3, 0, 3.14159], fov: 3, beams: 11, range: 5, noise: 0.02, rate: 8}
localization_error: [0.05, -0.03, 0.02]
localization_drift: [0.01, 0, 0]
simulation: {dt: 0.05, timeout: 30, speed: 0.3, seed: 5}
reactive: {half_width: 2, iterations_per_cycle: 25}
follower: {horizon: 3, position_weight: 7}
deformation: {fourier_order: 5}
)");
  const sim::SimulationInput in = simulationInput(s);
  EXPECT_EQ(in.model, s.model);
  EXPECT_EQ(in.bodies.size(), s.bodies.size());
  EXPECT_EQ(in.planned.samples(), s.initial_path.samples());
  EXPECT_EQ(in.static_points.size(), s.obstaclePoints().size());
  // The true world: the known polygon, the point as a small square, the unmapped box.
  ASSERT_EQ(in.world.obstacles().size(), 3u);
  EXPECT_EQ(in.world.obstacles()[0], s.polygons[0]);
  EXPECT_TRUE(pointInPolygon(in.world.obstacles()[1], Vec2(2, 1)));
  EXPECT_EQ(in.world.obstacles()[2], s.world_obstacles[0]);
  EXPECT_EQ(in.world.grid(), nullptr);
  EXPECT_EQ(in.lasers[0].frame, 1);
  EXPECT_DOUBLE_EQ(in.lasers[0].mount.heading, 3.14159);
  EXPECT_EQ(in.lasers[0].beams, 11);
  EXPECT_DOUBLE_EQ(in.lasers[0].rate, 8);
  EXPECT_EQ(in.localization.offset, s.localization.offset);
  EXPECT_EQ(in.localization.drift, s.localization.drift);
  EXPECT_EQ(in.deformation.fourier_order, 5);
  EXPECT_DOUBLE_EQ(in.reactive.half_width, 2);
  EXPECT_EQ(in.reactive.iterations_per_cycle, 25);
  EXPECT_DOUBLE_EQ(in.follower.horizon, 3);
  EXPECT_DOUBLE_EQ(in.follower.position_weight, 7);
  EXPECT_DOUBLE_EQ(in.simulation.dt, 0.05);
  EXPECT_EQ(in.simulation.seed, 5u);
}

TEST(App, SimulationInputWithAMapHasAGridOfOccupiedCells) {
  const io::Scenario s = depotScenario();
  const sim::SimulationInput in = simulationInput(s);
  const sim::Grid* grid = in.world.grid();
  ASSERT_NE(grid, nullptr);
  EXPECT_DOUBLE_EQ(grid->resolution, s.map->resolution());
  EXPECT_TRUE(grid->blocked(Vec2(5.0, 0.225)));
  EXPECT_FALSE(grid->blocked(Vec2(2.0, 2.0)));
  EXPECT_FALSE(grid->blocked(Vec2(-5.0, -5.0)));  // unknown: a laser does not see it
  EXPECT_EQ(grid->boundary.size(), s.map->boundaryPoints(false).size());
  EXPECT_EQ(in.static_points.size(), s.map->boundaryPoints(true).size());
}

/// A short closed loop runs end to end (its outcome is test_sim.cpp's business).
TEST(App, SimulatesATinyScenario) {
  io::Scenario s = io::loadScenario((kData / "simulate_tiny.yaml").string());
  int calls = 0;
  const SimulateOutcome outcome = simulateScenario(s, [&calls](double, double) { ++calls; });
  EXPECT_FALSE(outcome.plan);
  const sim::Trace& trace = outcome.trace;
  ASSERT_GE(trace.t.size(), 2u);
  EXPECT_EQ(trace.q.cols(), static_cast<Eigen::Index>(trace.t.size()));
  EXPECT_EQ(trace.q.rows(), 3);
  EXPECT_LE(trace.t.back(), s.simulation.timeout + s.simulation.dt);
  EXPECT_TRUE(trace.q.col(0).isApprox(s.initial_path.front()));
  EXPECT_GT(calls, 0);
}

TEST(App, SimulatePlansFirstAndStopsWhenPlanningFails) {
  io::Scenario s = io::loadScenario((kData / "plan_start_occupied.yaml").string());
  const SimulateOutcome outcome = simulateScenario(s);
  ASSERT_TRUE(outcome.plan);
  EXPECT_EQ(outcome.plan->status, planning::PlanStatus::StartInvalid);
  EXPECT_TRUE(outcome.trace.t.empty());
}

// The shipped examples of the reactive navigation, closed loop, through the same files and
// code path as `pathdeform simulate`: the four paper-like scenarios reach the goal with no
// collision and a clearance above the configured margin; the blocked corridor stops safely.
struct ExampleRun {
  io::Scenario scenario;
  SimulateOutcome outcome;
};

// work_budget: plans and replans (the demo replans once, before space it has not observed)
// on a work budget, not the default 2 s: the sanitized build, many times slower and beside
// other tests, reached the 2 s three times and stopped the demo blocked: the same plans in
// every build. (A replan that finds nothing would then search its whole budget: BARN and the
// blocked corridor keep their time limits.)
ExampleRun runExample(const std::string& file_or_demo, bool work_budget = true) {
  ExampleRun r{file_or_demo == "demo"
                   ? io::parseScenario(io::demoScenarioText(), "demo")
                   : io::loadScenario(
                         (fs::path(PATHDEFORM_SOURCE_DIR) / "examples" / file_or_demo).string()),
               {}};
  if (work_budget && r.scenario.planner.iterations == 0) {
    r.scenario.planner.iterations = 20000;
    r.scenario.planner.time_limit = std::max(r.scenario.planner.time_limit, 60.0);
  }
  r.outcome = simulateScenario(r.scenario);
  return r;
}

TEST(Examples, ReactiveScenariosReachTheGoalSafely) {
  for (const char* name :
       {"demo", "trailer_reverse.yaml", "car_two_obstacles.yaml", "trailer_bay.yaml"}) {
    const ExampleRun r = runExample(name);
    ASSERT_TRUE(r.outcome.planned_ok()) << name;
    const sim::Trace& tr = r.outcome.trace;
    EXPECT_EQ(tr.status, sim::SimStatus::GoalReached) << name << ": " << tr.message;
    EXPECT_GT(tr.min_clearance, r.scenario.settings.clearance) << name;
    EXPECT_LE(tr.max_abs_bound_ratio, 1.0) << name;  // |phi| within its bound: no jackknife
    EXPECT_FALSE(tr.deformations.empty()) << name;
  }
}

// Issue 13: no map; the robot plans on its first scan of the true world (world.map), a goal
// [x, y] whose heading the planner picks, then deforms and replans on what it sees.
TEST(Examples, BarnWorldWithoutAMapReachesTheGoal) {
  const ExampleRun r = runExample("barn_world_150.yaml", false);
  ASSERT_FALSE(r.scenario.map);
  ASSERT_TRUE(r.outcome.planned_ok()) << r.outcome.plan->message;
  const sim::Trace& tr = r.outcome.trace;
  EXPECT_EQ(tr.status, sim::SimStatus::GoalReached) << tr.message;
  EXPECT_GT(tr.min_clearance, 0.0);
  const Vec2 goal(-2.25, 13.0);
  EXPECT_LT((tr.q.col(tr.q.cols() - 1).head<2>() - goal).norm(), 1.0);
  // The first plan knew the first scan: the pen's walls and the field's first cylinders.
  io::Scenario known = r.scenario;
  EXPECT_GT(firstScan(known).size(), 300u);
  // The planner ended at one of its free headings, at the goal's position.
  EXPECT_LT((tr.planned.back().head<2>() - goal).norm(), 1e-3);
}

TEST(Examples, BlockedCorridorEndsStoppedInFrontOfTheWall) {
  const ExampleRun r = runExample("corridor_blocked.yaml", false);
  const sim::Trace& tr = r.outcome.trace;
  EXPECT_EQ(tr.status, sim::SimStatus::StoppedBlocked) << tr.message;
  EXPECT_GT(tr.min_clearance, 0.0);
  const Eigen::Index T = tr.q.cols();
  ASSERT_GT(T, 51);
  EXPECT_LT((tr.q.col(T - 1) - tr.q.col(T - 51)).head<2>().norm(), 1e-3);  // at rest
}

}  // namespace
}  // namespace pathdeform::app

namespace pathdeform {
namespace {

// A run that gives up returns the last iterate within the coordinate bounds: this campaign
// case stalls, and its last iterate had the steering angle past the car's bound.
TEST(App, AFailedDeformationKeepsTheSteeringBound) {
  // The paper's direction stalls at the bound (the case this file was saved for) and returns
  // its last iterate within the bounds; with prevent_new_cusps it runs out of iterations
  // instead. Either way the bound holds.
  for (const bool prevent : {false, true}) {
    io::Scenario scenario =
        io::loadScenario((app::kData / "car_stalled_steering_bound.yaml").string());
    scenario.settings.prevent_new_cusps = prevent;
    const auto& car = dynamic_cast<const Car&>(*scenario.model);
    const app::DeformOutcome outcome = app::deformScenario(scenario);
    const DeformationRecord& record = outcome.record;
    ASSERT_NE(record.result.status, Status::CollisionFree);
    if (!prevent)
      EXPECT_NE(record.result.message.find("last within the coordinate bounds"), std::string::npos)
          << record.result.message;
    EXPECT_LE(record.final.samples().row(3).cwiseAbs().maxCoeff(), car.maxSteering());
    EXPECT_TRUE(record.final.front() == record.initial.front());
    EXPECT_TRUE(record.final.back() == record.initial.back());
  }
}

}  // namespace
}  // namespace pathdeform

namespace pathdeform {
namespace {

// The reference crosses each cell of the path at that cell's own rate: with one rate per
// step, a cell where this deformed path hardly moves sent the reference 2.6 units of s ahead
// in one step, and the car, left 2.3 m behind its reference, drove into the wall.
TEST(App, TheReferenceDoesNotRunAwayFromTheRobot) {
  io::Scenario scenario = io::loadScenario((app::kData / "car_reference_skip.yaml").string());
  // Its replan on a work budget, not the default 2 s, which the sanitized build (several
  // times slower) reached with another path: the same replan in every build.
  scenario.planner.iterations = 20000;
  scenario.planner.time_limit = 60.0;
  const sim::Trace tr = app::simulateScenario(scenario).trace;
  EXPECT_EQ(tr.status, sim::SimStatus::GoalReached) << tr.message;
  EXPECT_GT(tr.min_clearance, 0.0);
  EXPECT_LT(tr.max_tracking_error, 0.1);
}

}  // namespace
}  // namespace pathdeform

namespace pathdeform {
namespace {

// Issue 12: a path that starts by backing 5 m straight into a box no sensor has seen (the
// laser looks forward). The paper's robot (reactive.require_seen false) drives into it; the
// robot that never moves blind stops, waits, replans forward only, and reaches the goal.
const char* kBlindReverse = R"(
robot:
  model: unicycle
  bodies: [{frame: robot, polygon: [[-0.25, -0.2], [0.25, -0.2], [0.25, 0.2], [-0.25, 0.2]]}]
path:
  start: [0.0, 0.0, 0.0]
  segments: [{inputs: [-1.0, 0.0], length: 5.0}]
world:
  obstacles: [[[-3.2, -0.5], [-2.8, -0.5], [-2.8, 0.5], [-3.2, 0.5]]]
sensor: {body: robot, pose: [0.2, 0.0, 0.0], fov: 4.71239, beams: 271, range: 8.0, noise: 0.01, rate: 10.0}
simulation: {dt: 0.02, timeout: 60.0, speed: 0.5}
)";

TEST(SafeNavigation, NeverBacksBlindIntoABoxItHasNotSeen) {
  io::Scenario blind = io::parseScenario(kBlindReverse);
  blind.reactive.require_seen = false;
  const sim::Trace paper = app::simulateScenario(blind).trace;
  EXPECT_EQ(paper.status, sim::SimStatus::Collision) << "the test must be able to fail";

  // The unicycle first turns on the spot to look (reactive.look_around); without it, it
  // replans forward only.
  for (const bool look : {true, false}) {
    SCOPED_TRACE(look ? "look_around" : "without look_around");
    io::Scenario scenario = io::parseScenario(kBlindReverse);
    scenario.reactive.look_around = look;
    const sim::Trace tr = app::simulateScenario(scenario).trace;
    EXPECT_EQ(tr.status, sim::SimStatus::GoalReached) << tr.message;
    EXPECT_GT(tr.min_clearance, 0.0);
    ASSERT_FALSE(tr.holds.empty());
    EXPECT_EQ(tr.holds.front().reason, reactive::Hold::Unseen);
    double first = 0.0;  // when it looked, or replanned
    if (look) {
      ASSERT_FALSE(tr.looks.empty());
      first = tr.looks.front().start;
      EXPECT_GE(first, tr.holds.front().end - 1e-9) << "it looks after waiting unseen_wait";
    } else {
      EXPECT_TRUE(tr.looks.empty());
      ASSERT_FALSE(tr.replans.empty());
      EXPECT_EQ(tr.replans.front().reason, reactive::ReplanReason::Unseen);
      EXPECT_TRUE(tr.replans.front().planned) << tr.replans.front().message;
      first = tr.replans.front().t;
    }
    // Before it the robot backed up no farther than the space taken as seen at the start (to
    // within a cell).
    for (std::size_t i = 0; i < tr.t.size() && tr.t[i] <= first; ++i)
      EXPECT_GT(tr.q(0, static_cast<Eigen::Index>(i)),
                -(scenario.reactive.start_margin + scenario.reactive.seen_cell))
          << "t = " << tr.t[i];
  }
  io::Scenario scenario = io::parseScenario(kBlindReverse);
  const sim::Trace tr = app::simulateScenario(scenario).trace;
  // Per step: the true clearance and the tracking error.
  ASSERT_EQ(tr.clearance.size(), tr.t.size());
  ASSERT_EQ(tr.tracking_error.size(), tr.t.size());
  EXPECT_DOUBLE_EQ(*std::min_element(tr.clearance.begin(), tr.clearance.end()), tr.min_clearance);
}

// A U-shaped trap across the path, not on the map: the deformation cannot leave it (a local
// minimum), so the robot stops before it, replans on the scan points it remembers, and goes
// around. With no replan allowed it ends stopped_blocked, without touching anything.
const char* kTrap = R"(
robot:
  model: unicycle
  bodies: [{frame: robot, polygon: [[-0.25, -0.2], [0.25, -0.2], [0.25, 0.2], [-0.25, 0.2]]}]
path:
  start: [0.0, 0.0, 0.0]
  segments: [{inputs: [1.0, 0.0], length: 10.0}]
world:
  obstacles:
    - [[5.0, -1.6], [5.2, -1.6], [5.2, 1.6], [5.0, 1.6]]
    - [[3.0, 1.4], [5.0, 1.4], [5.0, 1.6], [3.0, 1.6]]
    - [[3.0, -1.6], [5.0, -1.6], [5.0, -1.4], [3.0, -1.4]]
sensor: {body: robot, pose: [0.2, 0.0, 0.0], fov: 4.71239, beams: 271, range: 8.0, noise: 0.01, rate: 10.0}
simulation: {dt: 0.02, timeout: 90.0, speed: 0.5, blocked_timeout: 3.0}
)";

TEST(SafeNavigation, ReplansOutOfATrapTheDeformationCannotLeave) {
  io::Scenario scenario = io::parseScenario(kTrap);
  const sim::Trace tr = app::simulateScenario(scenario).trace;
  EXPECT_EQ(tr.status, sim::SimStatus::GoalReached) << tr.message;
  EXPECT_GT(tr.min_clearance, 0.0);
  ASSERT_FALSE(tr.replans.empty());
  EXPECT_EQ(tr.replans.front().reason, reactive::ReplanReason::IntervalBlocked);
  EXPECT_TRUE(tr.replans.front().planned) << tr.replans.front().message;
  EXPECT_LE(tr.replans.size(), 3u);

  io::Scenario none = io::parseScenario(kTrap);
  none.reactive.max_replans = 0;
  const sim::Trace stuck = app::simulateScenario(none).trace;
  EXPECT_EQ(stuck.status, sim::SimStatus::StoppedBlocked) << stuck.message;
  EXPECT_TRUE(stuck.replans.empty());
  EXPECT_GT(stuck.min_clearance, 0.0);
}

}  // namespace
}  // namespace pathdeform
