// result.json, trace.json and the plan's result.json: every documented key, non-finite
// numbers as null, arrays of the right shape.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pathdeform/io/result.hpp"
#include "pathdeform/io/trace.hpp"

namespace pathdeform::io {
namespace {

using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Scenario smallScenario() {
  return parseScenario(R"(
name: small
robot: {model: trailer}
path: {start: [0, 0, 0, 0], segments: [{inputs: [1, 0], length: 2}], step: 0.1}
obstacles: {points: [[1, 0.1]]}
)");
}

/// A record made by hand, so that these tests do not depend on the deformer.
DeformationRecord handRecord(const Scenario& scenario) {
  DeformationRecord record;
  record.initial = scenario.initial_path;
  record.final = scenario.initial_path;
  record.final.samples()(1, 5) = 0.25;
  record.result.status = Status::Stalled;
  record.result.iterations = 2;
  record.result.message = "no progress";
  IterationReport first;
  first.iteration = 1;
  first.potential = 3.5;
  first.colliding_samples = 4;
  first.sigma_min = kNaN;
  IterationReport second;
  second.iteration = 2;
  second.step = kInf;
  record.history = {first, second};
  record.snapshots = {{0, record.initial}, {2, record.final}};
  record.metrics.min_clearance = kNaN;
  record.metrics.endpoint_error = 1e-16;
  record.metrics.max_nonholonomic_deviation = 3e-3;
  record.metrics.bounds_satisfied = false;
  record.compute_time = 0.0125;
  return record;
}

void expectPathShape(const json& path, const Path& expected) {
  ASSERT_TRUE(path.is_object());
  ASSERT_TRUE(path.contains("s"));
  ASSERT_TRUE(path.contains("q"));
  const json& s = path["s"];
  const json& q = path["q"];
  ASSERT_TRUE(s.is_array());
  ASSERT_TRUE(q.is_array());
  ASSERT_EQ(s.size(), static_cast<std::size_t>(expected.cells() + 1));
  ASSERT_EQ(q.size(), static_cast<std::size_t>(expected.cells() + 1));
  EXPECT_DOUBLE_EQ(s.front().get<double>(), 0.0);
  EXPECT_NEAR(s.back().get<double>(), expected.length(), 1e-12);
  for (std::size_t j = 0; j < q.size(); ++j) {
    ASSERT_TRUE(q[j].is_array());
    ASSERT_EQ(q[j].size(), static_cast<std::size_t>(expected.n())) << "row " << j;
    for (int i = 0; i < expected.n(); ++i)
      EXPECT_DOUBLE_EQ(q[j][i].get<double>(), expected.samples()(i, static_cast<int>(j)));
  }
}

TEST(Result, HasEveryKey) {
  const Scenario scenario = smallScenario();
  const json j = resultJson(scenario, handRecord(scenario));
  for (const char* key : {"status", "message", "iterations", "model", "scenario", "compute_time",
                          "initial_path", "path", "metrics", "history", "settings"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["status"], "stalled");
  EXPECT_EQ(j["message"], "no progress");
  EXPECT_EQ(j["iterations"], 2);
  EXPECT_EQ(j["model"], "trailer");
  EXPECT_EQ(j["scenario"], "small");
  EXPECT_DOUBLE_EQ(j["compute_time"].get<double>(), 0.0125);

  const json& metrics = j["metrics"];
  for (const char* key :
       {"min_clearance", "endpoint_error", "max_nonholonomic_deviation", "bounds_satisfied"})
    EXPECT_TRUE(metrics.contains(key)) << key;
  EXPECT_EQ(metrics["bounds_satisfied"], false);
  EXPECT_DOUBLE_EQ(metrics["max_nonholonomic_deviation"].get<double>(), 3e-3);

  ASSERT_EQ(j["history"].size(), 2u);
  for (const json& entry : j["history"])
    for (const char* key : {"iteration", "potential", "potential_monitor", "step",
                            "correction_step", "eta_norm", "colliding_samples", "min_clearance",
                            "boundary_residual", "sigma_min", "max_u_perp", "predicted_decrease"})
      EXPECT_TRUE(entry.contains(key)) << key;
  EXPECT_EQ(j["history"][0]["iteration"], 1);
  EXPECT_EQ(j["history"][0]["colliding_samples"], 4);
  EXPECT_DOUBLE_EQ(j["history"][0]["potential"].get<double>(), 3.5);

  const json& settings = j["settings"];
  for (const char* key :
       {"fourier_order", "d0", "d1", "eta_max", "alpha", "clearance", "max_iterations",
        "time_budget", "stall_iterations", "direction", "inside", "decoupled_correction",
        "tangential_gradient", "rank_tolerance", "bound_d0", "bound_d1"})
    EXPECT_TRUE(settings.contains(key)) << key;
  EXPECT_EQ(settings["tangential_gradient"], "remove");
  EXPECT_EQ(settings["direction"], "optimal");
  EXPECT_EQ(settings["inside"], "penetration");
  EXPECT_TRUE(settings["time_budget"].is_null());  // unlimited by default
  EXPECT_EQ(settings["fourier_order"], DeformationSettings{}.fourier_order);
}

TEST(Result, NonFiniteNumbersAreNull) {
  const Scenario scenario = smallScenario();
  const json j = resultJson(scenario, handRecord(scenario));
  EXPECT_TRUE(j["metrics"]["min_clearance"].is_null());
  EXPECT_TRUE(j["history"][0]["sigma_min"].is_null());
  EXPECT_TRUE(j["history"][1]["step"].is_null());
  const std::string text = j.dump();
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_EQ(text.find("inf"), std::string::npos);
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  EXPECT_TRUE(json::accept(text));

  Path path(1.0, Mat::Constant(2, 3, kNaN));
  const json p = pathJson(path);
  EXPECT_TRUE(p["q"][1][0].is_null());
}

TEST(Result, PathArraysHaveOneRowPerSample) {
  const Scenario scenario = smallScenario();
  const DeformationRecord record = handRecord(scenario);
  const json j = resultJson(scenario, record);
  expectPathShape(j["initial_path"], record.initial);
  expectPathShape(j["path"], record.final);
  EXPECT_DOUBLE_EQ(j["path"]["q"][5][1].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(j["initial_path"]["q"][5][1].get<double>(), 0.0);
}

TEST(Result, SettingsAreWrittenAsRead) {
  Scenario scenario = parseScenario(R"(
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 1}]}
deformation: {time_budget: 2.5, direction: simple, inside: zero, decoupled_correction: false,
              fourier_order: 5, d1: 0.8}
)");
  const json settings = resultJson(scenario, handRecord(scenario))["settings"];
  EXPECT_DOUBLE_EQ(settings["time_budget"].get<double>(), 2.5);
  EXPECT_EQ(settings["direction"], "simple");
  EXPECT_EQ(settings["inside"], "zero");
  EXPECT_EQ(settings["decoupled_correction"], false);
  EXPECT_EQ(settings["fourier_order"], 5);
  EXPECT_DOUBLE_EQ(settings["d1"].get<double>(), 0.8);
}

TEST(Result, StatusNamesAreTheDocumentedOnes) {
  const Scenario scenario = smallScenario();
  DeformationRecord record = handRecord(scenario);
  const std::vector<std::pair<Status, std::string>> names = {
      {Status::CollisionFree, "collision_free"},
      {Status::MaxIterations, "max_iterations"},
      {Status::TimeBudget, "time_budget"},
      {Status::Stalled, "stalled"},
      {Status::EndpointInCollision, "endpoint_in_collision"},
      {Status::RankDeficient, "rank_deficient"},
      {Status::NumericalFailure, "numerical_failure"},
      {Status::InvalidInput, "invalid_input"}};
  for (const auto& [status, name] : names) {
    record.result.status = status;
    EXPECT_EQ(resultJson(scenario, record)["status"], name);
  }
}

/// A real run (through the deformer) writes a history entry per iteration.
TEST(Result, RecordsARealRun) {
  const Scenario scenario = smallScenario();
  Deformer deformer(*scenario.model, scenario.bodies, scenario.settings);
  const ObstaclePoints obstacles(scenario.obstaclePoints());
  const DeformationRecord record = recordDeformation(deformer, scenario.initial_path, obstacles, 3);
  const json j = resultJson(scenario, record);
  EXPECT_EQ(j["history"].size(), record.history.size());
  EXPECT_EQ(j["iterations"], record.result.iterations);
  expectPathShape(j["path"], record.final);
  EXPECT_EQ(j.dump().find("nan"), std::string::npos);
}

// --- trace.json ------------------------------------------------------------------------------

/// A trace made by hand: 4 steps of a trailer, one deformation, a snapshot.
sim::Trace handTrace(const Scenario& scenario) {
  sim::Trace trace;
  trace.status = sim::SimStatus::StoppedBlocked;
  trace.message = "blocked";
  trace.t = {0.0, 0.02, 0.04, 0.060000000000000005};
  trace.q = Mat::Zero(4, 4);
  trace.q(0, 3) = 0.0123456789;
  trace.q(1, 2) = kNaN;
  trace.q_estimated = trace.q.array() + 0.01;
  trace.speed_scale = {0.0, 1.0, 1.0, 0.5};
  trace.planned = scenario.initial_path;
  trace.final_path = scenario.initial_path;
  trace.deformations.push_back({0.04, 1.0, 2.5, 12, Status::MaxIterations, 0.003});
  trace.snapshots = {{0.0, scenario.initial_path}, {0.04, scenario.initial_path}};
  trace.scan_points = {Vec2(1.0, 0.5), Vec2(1.05, 0.5)};
  trace.min_clearance = kInf;
  trace.time_to_goal = 0.06;
  trace.max_tracking_error = 0.01;
  trace.max_abs_bound_ratio = 0.3;
  trace.stops = 1;
  trace.compute_time = 0.003;
  return trace;
}

TEST(Trace, HasEveryKey) {
  const Scenario scenario = smallScenario();
  const json j = traceJson(scenario, handTrace(scenario));
  for (const char* key : {"status", "message", "model", "coordinates", "scenario", "map",
                          "trajectory", "estimated_trajectory", "planned_path", "final_path",
                          "deformations", "metrics", "snapshots", "scan_points", "settings"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_FALSE(j.contains("planning"));  // no plan was made
  EXPECT_EQ(j["status"], "stopped_blocked");
  EXPECT_EQ(j["message"], "blocked");
  EXPECT_EQ(j["model"], "trailer");
  EXPECT_TRUE(j["map"].is_null());

  const json& trajectory = j["trajectory"];
  ASSERT_EQ(trajectory["t"].size(), 4u);
  ASSERT_EQ(trajectory["q"].size(), 4u);
  ASSERT_EQ(trajectory["speed_scale"].size(), 4u);
  for (const json& row : trajectory["q"]) EXPECT_EQ(row.size(), 4u);
  // Per-step values are rounded to 1e-6.
  EXPECT_DOUBLE_EQ(trajectory["t"][3].get<double>(), 0.06);
  EXPECT_DOUBLE_EQ(trajectory["q"][3][0].get<double>(), 0.012346);
  EXPECT_TRUE(trajectory["q"][2][1].is_null());
  EXPECT_DOUBLE_EQ(j["estimated_trajectory"]["q"][0][0].get<double>(), 0.01);

  ASSERT_EQ(j["deformations"].size(), 1u);
  const json& d = j["deformations"][0];
  for (const char* key : {"t", "sigma_a", "sigma_b", "iterations", "status", "compute_time"})
    EXPECT_TRUE(d.contains(key)) << key;
  EXPECT_EQ(d["status"], "max_iterations");
  EXPECT_EQ(d["iterations"], 12);
  EXPECT_DOUBLE_EQ(d["sigma_b"].get<double>(), 2.5);

  const json& m = j["metrics"];
  for (const char* key : {"min_clearance", "time_to_goal", "end_time", "max_tracking_error",
                          "stops", "max_bound_ratio", "compute_time"})
    EXPECT_TRUE(m.contains(key)) << key;
  EXPECT_TRUE(m["min_clearance"].is_null());  // infinite
  EXPECT_TRUE(m["time_to_goal"].is_null());   // the goal was not reached
  EXPECT_DOUBLE_EQ(m["end_time"].get<double>(), 0.06);
  EXPECT_EQ(m["stops"], 1);

  ASSERT_EQ(j["snapshots"].size(), 2u);
  expectPathShape(j["snapshots"][1]["path"], scenario.initial_path);
  expectPathShape(j["planned_path"], scenario.initial_path);
  ASSERT_EQ(j["scan_points"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["scan_points"][1][0].get<double>(), 1.05);

  const json& settings = j["settings"];
  for (const char* key :
       {"simulation", "sensor", "localization_error", "localization_drift", "reactive", "follower"})
    EXPECT_TRUE(settings.contains(key)) << key;
  EXPECT_EQ(settings["sensor"]["body"], "robot");
  const std::string text = j.dump();
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_EQ(text.find("inf"), std::string::npos);
}

TEST(Trace, TimeToGoalWhenReachedAndThePlanningBlock) {
  Scenario scenario = parseScenario(R"(
robot: {model: unicycle}
path: {start: [0, 0, 0], goal: [2, 0, 0]}
sensor: {body: robot, pose: [0.3, 0, 0]}
)");
  planning::PlanResult plan;
  plan.status = planning::PlanStatus::Planned;
  plan.path = integrateInputs(*scenario.model, Vec::Zero(3), {{Vec2(1.0, 0.0), 2.0}}, 0.1);
  plan.segments = {{Vec2(1.0, 0.0), 2.0}};
  plan.planning_time = 0.25;
  plan.min_clearance = 0.4;
  scenario.initial_path = plan.path;
  sim::Trace trace;
  trace.status = sim::SimStatus::GoalReached;
  trace.t = {0.0, 0.5};
  trace.q = Mat::Zero(3, 2);
  trace.q_estimated = trace.q;
  trace.time_to_goal = 0.5;
  const json j = traceJson(scenario, trace, &plan);
  EXPECT_EQ(j["status"], "goal_reached");
  EXPECT_DOUBLE_EQ(j["metrics"]["time_to_goal"].get<double>(), 0.5);
  ASSERT_TRUE(j.contains("planning"));
  const json& p = j["planning"];
  EXPECT_EQ(p["status"], "planned");
  EXPECT_DOUBLE_EQ(p["planning_time"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(p["min_clearance"].get<double>(), 0.4);
  ASSERT_EQ(p["segments"].size(), 1u);
  EXPECT_DOUBLE_EQ(p["segments"][0]["length"].get<double>(), 2.0);
  EXPECT_EQ(p["goal"].size(), 3u);
  EXPECT_TRUE(p.contains("planner"));
  EXPECT_EQ(j["trajectory"]["speed_scale"].size(), 0u);  // none recorded
}

TEST(PlanResult, HasEveryKeyAndEmptyArraysWhenNotPlanned) {
  const Scenario scenario = parseScenario(R"(
name: p
robot: {model: car}
path: {start: [0, 0, 0, 0], goal: [3, 1, 0, 0], planner: {turning_radius: 1.2, seed: 4}}
)");
  planning::PlanResult plan;
  plan.status = planning::PlanStatus::GoalInvalid;
  plan.message = "goal: outside";
  plan.planning_time = 0.001;
  const json j = planJson(scenario, plan);
  for (const char* key : {"status", "message", "model", "coordinates", "scenario", "planning_time",
                          "min_clearance", "path", "segments", "start", "goal", "planner"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["status"], "goal_invalid");
  EXPECT_EQ(j["message"], "goal: outside");
  EXPECT_EQ(j["model"], "car");
  EXPECT_EQ(j["scenario"], "p");
  EXPECT_TRUE(j["min_clearance"].is_null());
  EXPECT_EQ(j["path"]["s"].size(), 0u);
  EXPECT_EQ(j["path"]["q"].size(), 0u);
  EXPECT_EQ(j["segments"].size(), 0u);
  EXPECT_DOUBLE_EQ(j["planner"]["turning_radius"].get<double>(), 1.2);
  EXPECT_EQ(j["planner"]["seed"], 4);

  planning::PlanResult planned;
  planned.status = planning::PlanStatus::Planned;
  planned.path = integrateInputs(*scenario.model, Vec::Zero(4), {{Vec2(1.0, 0.0), 3.0}}, 0.1);
  planned.segments = {{Vec2(1.0, 0.0), 3.0}};
  planned.min_clearance = kInf;  // nothing in range
  const json k = planJson(scenario, planned);
  EXPECT_EQ(k["status"], "planned");
  expectPathShape(k["path"], planned.path);
  EXPECT_TRUE(k["min_clearance"].is_null());
  const std::vector<std::pair<planning::PlanStatus, std::string>> names = {
      {planning::PlanStatus::Planned, "planned"},
      {planning::PlanStatus::StartInvalid, "start_invalid"},
      {planning::PlanStatus::GoalInvalid, "goal_invalid"},
      {planning::PlanStatus::NoPath, "no_path"},
      {planning::PlanStatus::InvalidInput, "invalid_input"}};
  for (const auto& [status, name] : names) {
    plan.status = status;
    EXPECT_EQ(planJson(scenario, plan)["status"], name);
  }
}

}  // namespace
}  // namespace pathdeform::io
