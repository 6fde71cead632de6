// result.json: every documented key, non-finite numbers as null, path arrays of the right
// shape.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pathdeform/io/result.hpp"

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
        "rank_tolerance", "bound_d0", "bound_d1"})
    EXPECT_TRUE(settings.contains(key)) << key;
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

}  // namespace
}  // namespace pathdeform::io
