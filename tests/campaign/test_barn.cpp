// The BARN benchmark (issue 13): its tasks read from the shared worlds, the challenge's score,
// and a few worlds run closed loop without a map, re-checked by the independent checker.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "pathdeform/campaign/barn.hpp"

namespace pathdeform::campaign {
namespace {

namespace fs = std::filesystem;

const fs::path kBarn = fs::path(PATHDEFORM_SHARED_DIR) / "data" / "barn";

TEST(Barn, ReadsTheSharedTasks) {
  const std::vector<BarnTask> tasks = loadBarnTasks(kBarn.string());
  ASSERT_EQ(tasks.size(), 30u);
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    EXPECT_EQ(tasks[i].world, static_cast<int>(10 * i));  // every 10th world, sorted
    EXPECT_TRUE(fs::exists(tasks[i].map_file)) << tasks[i].map_file;
  }
  const BarnTask& t = tasks[1];
  EXPECT_EQ(t.start, Eigen::Vector3d(-2.25, 3.0, 1.57));
  EXPECT_EQ(t.goal, Vec2(-2.25, 13.0));
  EXPECT_EQ(t.goal_radius, 1.0);
  EXPECT_EQ(t.time_limit, 100.0);
  EXPECT_DOUBLE_EQ(t.optimal_time, 5.557763);
}

TEST(Barn, ScoreIsTheChallengesFormula) {
  const double ot = 5.0;
  EXPECT_EQ(barnScore(false, 12.0, ot), 0.0);
  EXPECT_DOUBLE_EQ(barnScore(true, 5.0, ot), 0.5);    // faster than 2 OT: the ceiling
  EXPECT_DOUBLE_EQ(barnScore(true, 20.0, ot), 0.25);  // OT / T
  EXPECT_DOUBLE_EQ(barnScore(true, 90.0, ot), 0.125);  // slower than 8 OT: the floor
}

TEST(Barn, ABadTaskNamesTheFileAndTheField) {
  const fs::path dir = fs::temp_directory_path() / ("pathdeform_barn_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "world_007.json")
      << R"({"world_index": 7, "map": {"yaml": "world_007.yaml"}, "start": {"y": 3, "yaw": 1.57},
             "goal": {"x": 0, "y": 13, "radius": 1}, "time_limit_s": 100,
             "score": {"optimal_time_s": 5}})";
  try {
    loadBarnTasks(dir.string());
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("world_007.json: start.x: missing"), std::string::npos) << message;
  }
  fs::remove_all(dir);
  EXPECT_THROW(loadBarnTasks(dir.string()), std::invalid_argument);  // no such folder
}

TEST(Barn, TheScenarioOfAWorldIsTheRobotInThatWorld) {
  const io::Scenario robot = io::parseScenario(barnRobotText(), "barn robot");
  const BarnTask task = loadBarnTasks(kBarn.string()).at(3);
  const io::Scenario sc = barnScenario(robot, task);
  EXPECT_EQ(sc.name, "world_030");
  EXPECT_FALSE(sc.map);  // nothing known: the world is the simulation's
  ASSERT_TRUE(sc.world_map);
  EXPECT_EQ(sc.world_map_file, task.map_file);
  EXPECT_TRUE(sc.needsPlanning());
  EXPECT_EQ(sc.goal->size(), 2);
  EXPECT_EQ(sc.simulation.goal_tolerance, 1.0);
  EXPECT_EQ(sc.simulation.timeout, 100.0);
  EXPECT_EQ(sc.sensors.at(0).beams, 720);
  EXPECT_EQ(sc.bodies.at(0).polygon, robot.bodies.at(0).polygon);
}

// No false success: a goal reached counts only when the checker accepts the trajectory whole.
TEST(Barn, AGoalTheCheckerRejectsIsNoSuccess) {
  check::CheckReport clean;
  EXPECT_TRUE(barnSuccess(sim::SimStatus::GoalReached, clean));
  EXPECT_FALSE(barnSuccess(sim::SimStatus::Timeout, clean));
  // Each failed check alone makes a reached goal no success.
  const std::vector<std::pair<const char*, void (*)(check::CheckReport&)>> failures = {
      {"contact", [](check::CheckReport& c) { c.collision_free = false; }},
      {"axle slip", [](check::CheckReport& c) { c.deviation.passed = false; }},
      {"not finite", [](check::CheckReport& c) { c.finite = false; }},
      {"moved start", [](check::CheckReport& c) { c.endpoints.passed = false; }},
      {"steering bound", [](check::CheckReport& c) { c.steering.passed = false; }},
      {"hitch bound", [](check::CheckReport& c) { c.hitch.passed = false; }},
  };
  for (const auto& [name, fail] : failures) {
    check::CheckReport report = clean;
    fail(report);
    EXPECT_FALSE(barnSuccess(sim::SimStatus::GoalReached, report)) << name;
  }
}

// Three worlds, among them the hardest of the runs recorded in docs/reliability.md (150, 290):
// each reaches the goal with no contact by the checker's exact distances, within the time
// limit, and scores within (0, 0.5].
TEST(Barn, ThreeWorldsReachTheGoalWithoutContact) {
  const io::Scenario robot = io::parseScenario(barnRobotText(), "barn robot");
  std::vector<BarnTask> tasks;
  for (const BarnTask& t : loadBarnTasks(kBarn.string()))
    if (t.world == 0 || t.world == 150 || t.world == 290) tasks.push_back(t);
  ASSERT_EQ(tasks.size(), 3u);
  const BarnResult result = runBarn(robot, tasks, 1, 2);
  ASSERT_EQ(result.runs.size(), 3u);
  for (const BarnRun& r : result.runs) {
    SCOPED_TRACE("world " + std::to_string(r.task.world));
    EXPECT_EQ(r.status, "goal_reached") << r.message;
    EXPECT_TRUE(r.success);
    EXPECT_FALSE(r.collision);
    EXPECT_TRUE(r.check.collision_free);
    EXPECT_FALSE(r.invariant_violation);  // a success is one the checker accepts whole
    EXPECT_TRUE(r.check.passed()) << (r.check.violations.empty() ? "" : r.check.violations.front());
    EXPECT_GT(r.check.samples_checked, 100);
    EXPECT_GT(r.min_clearance, 0.0);
    EXPECT_GT(r.score, 0.0);
    EXPECT_LE(r.score, 0.5);
    EXPECT_LT(r.traversal_time, r.task.time_limit);
  }
  const nlohmann::json j = barnJson(result);
  EXPECT_EQ(j["summary"]["worlds"], 3);
  EXPECT_EQ(j["summary"]["success_rate"], 1.0);
  EXPECT_EQ(j["summary"]["collision_rate"], 0.0);
  EXPECT_EQ(j["summary"]["invariant_violation_rate"], 0.0);
  EXPECT_EQ(j["worlds"].size(), 3u);
}

}  // namespace
}  // namespace pathdeform::campaign
