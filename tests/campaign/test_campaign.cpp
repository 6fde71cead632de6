// The campaign (issue 6): generated cases are reproducible and feasible by construction, the
// runner catches a false success, and campaign.json does not depend on the thread count.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "pathdeform/campaign/campaign.hpp"
#include "pathdeform/campaign/generator.hpp"
#include "pathdeform/check/checker.hpp"
#include "pathdeform/io/scenario.hpp"

namespace pathdeform::campaign {
namespace {

namespace fs = std::filesystem;

std::uint64_t seed() {
  const char* env = std::getenv("PATHDEFORM_TEST_SEED");
  return env ? std::stoull(env) : 20041201u;
}

TEST(Generator, SameSeedSameCaseAndDistinctCases) {
  for (const std::string& model : campaignModels()) {
    const GeneratedCase a = generateCase(model, seed(), 7), b = generateCase(model, seed(), 7);
    EXPECT_EQ(io::scenarioYaml(a.scenario), io::scenarioYaml(b.scenario)) << model;
    EXPECT_EQ(a.seed, caseSeed(seed(), model, 7));
    const GeneratedCase c = generateCase(model, seed(), 8);
    EXPECT_NE(io::scenarioYaml(a.scenario), io::scenarioYaml(c.scenario)) << model;
    EXPECT_NE(caseSeed(seed(), model, 7), caseSeed(seed() + 1, model, 7));
  }
  EXPECT_NE(caseSeed(1, "unicycle", 3), caseSeed(1, "car", 3));
  EXPECT_THROW(generateCase("bicycle", 1, 0), std::invalid_argument);
}

// Every deformation case has a free reference path R with P's endpoints, clear of the true
// obstacles by clearance + 0.05 m (exact, 4x finer), while P itself touches one; P is
// admissible and within the bounds; settings are valid; the file round trip is exact.
TEST(Generator, DeformCasesAreFeasibleByConstruction) {
  const std::uint64_t s = seed();
  GeneratorSettings no_closed;
  no_closed.closed_loop_every = 0;
  for (const std::string& model : campaignModels()) {
    for (int index = 0; index < 25; ++index) {
      const GeneratedCase g = generateCase(model, s, index, no_closed);
      const io::Scenario& sc = g.scenario;
      SCOPED_TRACE(model + " " + std::to_string(index) + " seed " + std::to_string(s));
      ASSERT_EQ(g.kind, CaseKind::Deform);
      EXPECT_TRUE(sc.settings.validate().empty());
      EXPECT_LT(sc.polygon_spacing, 2.0 * sc.settings.clearance);
      const check::Robot robot = check::describe(*sc.model, sc.bodies);
      const Path& P = sc.initial_path;
      const Path& R = g.reference;
      ASSERT_EQ(R.sampleCount(), P.sampleCount());
      EXPECT_LT((R.front() - P.front()).lpNorm<Eigen::Infinity>(), 1e-9);
      EXPECT_LT((R.back() - P.back()).lpNorm<Eigen::Infinity>(), 1e-9);
      EXPECT_GE(check::pathClearance(robot, g.truth, R, 4, 1.0),
                sc.settings.clearance + 0.05 - 1e-12);
      EXPECT_DOUBLE_EQ(g.reference_clearance, check::pathClearance(robot, g.truth, R, 4, 2.0));
      const check::CheckReport initial = check::checkPath(robot, g.truth, P, P);
      EXPECT_FALSE(initial.collision_free);
      EXPECT_TRUE(initial.invariantsHold()) << initial.violations.front();
      EXPECT_LT(initial.deviation.value, 1e-3);
      EXPECT_GE(g.obstacles_on_path, 1);
      // The file holds exactly what runs.
      const io::Scenario back = io::parseScenario(io::scenarioYaml(sc), "round_trip");
      EXPECT_EQ((back.initial_path.samples() - P.samples()).cwiseAbs().maxCoeff(), 0.0);
      EXPECT_EQ(back.obstaclePoints(), sc.obstaclePoints());
      EXPECT_EQ(back.initial_path.length(), P.length());
    }
  }
}

TEST(Generator, ClosedLoopCasesLeaveAGap) {
  GeneratorSettings every;
  every.closed_loop_every = 1;
  for (const std::string& model : campaignModels()) {
    for (int index = 0; index < 6; ++index) {
      const GeneratedCase g = generateCase(model, seed(), index, every);
      SCOPED_TRACE(model + " " + std::to_string(index));
      ASSERT_EQ(g.kind, CaseKind::ClosedLoop);
      const io::Scenario& sc = g.scenario;
      ASSERT_GE(sc.world_obstacles.size(), 1u);
      const check::Robot robot = check::describe(*sc.model, sc.bodies);
      // The planned path is clear of the known walls and runs into an unknown box.
      check::World walls;
      walls.polygons = sc.polygons;
      EXPECT_GT(check::pathClearance(robot, walls, sc.initial_path, 4, 1.0), 0.3);
      EXPECT_FALSE(check::checkPath(robot, g.truth, sc.initial_path, sc.initial_path).collision_free);
      EXPECT_EQ(g.truth.polygons.size(), sc.polygons.size() + sc.world_obstacles.size());
    }
  }
}

// The deformer sees obstacles through points sampled on polygon boundaries. A sliver whose
// vertices are far away and whose boundary is sampled coarsely is invisible to it: it calls the
// path free, and the checker, testing the true polygon, reports a false success.
TEST(Runner, CatchesAFalseSuccess) {
  GeneratedCase g;
  g.model = "unicycle";
  g.kind = CaseKind::Deform;
  io::Scenario& sc = g.scenario;
  sc.model = std::make_shared<Unicycle>();
  sc.bodies = {Body(0, {{-0.4, -0.3}, {0.4, -0.3}, {0.4, 0.3}, {-0.4, 0.3}})};
  sc.initial_path = integrateInputs(*sc.model, Vec::Zero(3), {{Vec2(1.0, 0.0), 6.0}}, 0.04);
  // A wall across the path that the deformer does not know (the truth has it, the scenario
  // not): it reports collision_free, the checker against the truth finds the collision.
  const Polygon wall = {{3.0, -5.0}, {3.05, -5.0}, {3.02, 5.0}};
  g.truth.polygons = {wall};
  const CaseResult r = runCase(g);
  EXPECT_EQ(r.status, "collision_free");
  EXPECT_TRUE(r.success);
  EXPECT_TRUE(r.false_success);
  EXPECT_FALSE(r.invariant_violation);
  EXPECT_TRUE(r.failing());

  // Known, even sampled far too coarsely to be seen as points (every 20 m), the polygon is
  // solid to the deformer: an honest failure, not a false success (a wall across the path
  // cannot be passed).
  g.scenario.polygons = {wall};
  g.scenario.polygon_spacing = 20.0;
  g.scenario.settings.max_iterations = 30;
  const CaseResult honest = runCase(g);
  EXPECT_FALSE(honest.success);
  EXPECT_FALSE(honest.false_success);
}

TEST(Statistics, WilsonAndPercentiles) {
  const auto [lo, hi] = wilsonInterval(95, 100);
  EXPECT_NEAR(lo, 0.8882, 1e-4);
  EXPECT_NEAR(hi, 0.9785, 1e-4);
  const auto [lo0, hi0] = wilsonInterval(0, 10);
  EXPECT_EQ(lo0, 0.0);
  EXPECT_NEAR(hi0, 0.2775, 1e-4);
  EXPECT_NEAR(wilsonInterval(10, 10).second, 1.0, 1e-12);
  const std::vector<double> v = {5, 1, 4, 2, 3};
  EXPECT_EQ(percentile(v, 50), 3);
  EXPECT_EQ(percentile(v, 100), 5);
  EXPECT_EQ(percentile(v, 0), 1);
  EXPECT_EQ(percentile(v, 90), 5);
  EXPECT_TRUE(std::isnan(percentile({}, 50)));
}

nlohmann::json withoutTiming(nlohmann::json j) {
  j.erase("timing");
  return j;
}

// Same seed, one thread or two: the same campaign.json except its timing, the same files.
TEST(Campaign, ThreadCountDoesNotChangeTheResult) {
  CampaignSettings s;
  s.count = 8;
  s.seed = seed();
  s.generator.closed_loop_every = 4;
  s.max_failure_files = 2;
  const fs::path base = fs::temp_directory_path() / ("pathdeform_campaign_test_" + std::to_string(::getpid()));
  s.out = (base / "one").string();
  s.threads = 1;
  const CampaignResult one = runCampaign(s);
  s.out = (base / "two").string();
  s.threads = 2;
  const CampaignResult two = runCampaign(s);
  EXPECT_EQ(one.threads, 1);
  EXPECT_EQ(two.threads, 2);
  ASSERT_EQ(one.cases.size(), 24u);
  EXPECT_EQ(withoutTiming(campaignJson(one)).dump(), withoutTiming(campaignJson(two)).dump());
  EXPECT_EQ(one.false_successes, 0);
  EXPECT_EQ(one.invariant_violations, 0);
  EXPECT_TRUE(one.ok());
  int closed = 0;
  for (const CaseResult& r : one.cases) closed += r.kind == CaseKind::ClosedLoop;
  EXPECT_EQ(closed, 6);

  for (const char* dir : {"one", "two"}) {
    std::ifstream in(base / dir / "campaign.json");
    ASSERT_TRUE(in.good()) << dir;
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["false_successes"], 0);
    EXPECT_EQ(j["models"]["car"]["cases"], 8);
    EXPECT_TRUE(j.contains("timing"));
    for (const auto& [model, m] : j["models"].items())
      for (const auto& f : m["failures"]["cases"])
        if (!f["file"].is_null()) {
          EXPECT_TRUE(fs::exists(base / dir / f["file"].get<std::string>()));
          EXPECT_EQ(f["reproduced"], true) << f.dump();
        }
  }
  std::error_code ec;
  fs::remove_all(base, ec);
}

TEST(Campaign, RejectsBadSettings) {
  CampaignSettings s;
  s.count = 0;
  EXPECT_THROW(runCampaign(s), std::invalid_argument);
  s.count = 1;
  s.models = {"boat"};
  EXPECT_THROW(runCampaign(s), std::invalid_argument);
  s.models = {};
  EXPECT_THROW(runCampaign(s), std::invalid_argument);
}

}  // namespace
}  // namespace pathdeform::campaign
