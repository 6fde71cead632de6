// The campaign (issue 6): generated cases are reproducible and feasible by construction, the
// runner catches a false success, and campaign.json does not depend on the thread count or on
// the sharding (issue 18).

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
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
    // Fewer of the two-trailer robot, whose cases cost about 0.5 s each to draw.
    const int cases = model == "two_trailers" ? 8 : 25;
    for (int index = 0; index < cases; ++index) {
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
      // Its replans run on a work budget, and its file holds what runs: the path, the
      // replans' settings.
      EXPECT_GT(sc.planner.iterations, 0);
      const io::Scenario back = io::parseScenario(io::scenarioYaml(sc), "round_trip");
      EXPECT_EQ((back.initial_path.samples() - sc.initial_path.samples()).cwiseAbs().maxCoeff(),
                0.0);
      EXPECT_EQ(io::scenarioYaml(back), io::scenarioYaml(sc));
      EXPECT_EQ(back.planner.iterations, sc.planner.iterations);
      EXPECT_EQ(back.planner.time_limit, sc.planner.time_limit);
      EXPECT_EQ(back.planner.turning_radius, sc.planner.turning_radius);
      EXPECT_EQ(back.planner.clearance, sc.planner.clearance);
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

// --- shards (issue 18) ------------------------------------------------------------------

TEST(Shards, ParseShard) {
  const Shard s = parseShard("2/7");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 7);
  EXPECT_TRUE(s.active());
  EXPECT_EQ(parseShard("1/1").count, 1);
  for (const char* bad : {"0/3", "4/3", "3", "/3", "1/", "1/0", "-1/3", "1/3x", " 1/3", "1/1000000",
                          "a/b", "1//3"})
    EXPECT_THROW(parseShard(bad), std::invalid_argument) << bad;
  EXPECT_FALSE(Shard{}.active());
}

// Every case is in exactly one shard, and each shard has as many cases of each kind as any
// other, give or take one.
TEST(Shards, EveryCaseInOneShardKindsDealtEvenly) {
  CampaignSettings s;
  s.count = 50;
  s.generator.closed_loop_every = 4;
  const int total = 3 * s.count;
  EXPECT_EQ(shardCases(s).size(), static_cast<std::size_t>(total));
  for (const int n : {1, 2, 3, 7, 20, 200}) {
    std::vector<int> owner(static_cast<std::size_t>(total), 0);
    int most[2] = {0, 0}, least[2] = {total, total};
    for (int k = 1; k <= n; ++k) {
      s.shard = {k, n};
      const std::vector<int> mine = shardCases(s);
      EXPECT_TRUE(std::is_sorted(mine.begin(), mine.end()));
      int kinds[2] = {0, 0};
      for (const int t : mine) {
        ASSERT_GE(t, 0);
        ASSERT_LT(t, total);
        EXPECT_EQ(owner[static_cast<std::size_t>(t)], 0) << "case " << t << " in two shards";
        owner[static_cast<std::size_t>(t)] = k;
        ++kinds[caseKind(t % s.count, s.generator) == CaseKind::Deform ? 0 : 1];
      }
      for (int i = 0; i < 2; ++i) {
        most[i] = std::max(most[i], kinds[i]);
        least[i] = std::min(least[i], kinds[i]);
      }
    }
    EXPECT_EQ(std::count(owner.begin(), owner.end(), 0), 0) << n << " shards";
    EXPECT_LE(most[0] - least[0], 1) << n << " shards";
    EXPECT_LE(most[1] - least[1], 1) << n << " shards";
  }
}

std::string fileBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::vector<std::string> failureFiles(const fs::path& dir) {
  std::vector<std::string> names;
  if (fs::exists(dir / "failures"))
    for (const auto& e : fs::directory_iterator(dir / "failures"))
      names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

nlohmann::json readJson(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

// A small campaign with failures: one model with two failing cases or more, of which only the
// first gets a file (max_failure_files 1). Real failures have become rare in 39 cases (no seed
// from 4 to 63 had two in one model after issue 12's margin and look-around), so the checker's
// slip bound is made strict enough (1e-3 m per m) that some successful results break it:
// invariant violations, failing cases like any other. The test takes the first seed from 4 on
// that gives a model two.
CampaignSettings shardedCampaign(const fs::path& out, std::uint64_t campaign_seed) {
  CampaignSettings s;
  s.count = 13;
  s.seed = campaign_seed;
  s.generator.closed_loop_every = 6;
  s.check.deviation_bound = 1e-3;
  s.max_failure_files = 1;
  s.out = out.string();
  return s;
}

// The merged shards give the unsharded campaign.json (timing aside), the same failure list in
// the same order and the same failure files, byte for byte, for 1, 2 and 7 shards.
TEST(Shards, MergedShardsEqualTheUnshardedCampaign) {
  const fs::path base =
      fs::temp_directory_path() / ("pathdeform_shard_test_" + std::to_string(::getpid()));
  std::uint64_t campaign_seed = 4;
  CampaignResult whole;
  std::string model;  // one with two failing cases or more
  for (; campaign_seed < 24 && model.empty(); ++campaign_seed) {
    whole = runCampaign(shardedCampaign(base / "whole", campaign_seed));
    for (const std::string& m : whole.settings.models) {
      int failing = 0;
      for (const CaseResult& r : whole.cases) failing += r.model == m && r.failing();
      if (failing >= 2 && model.empty()) model = m;
    }
  }
  --campaign_seed;
  ASSERT_FALSE(model.empty()) << "no seed in [4, 24) gives a model two failing cases";
  const nlohmann::json expected = withoutTiming(campaignJson(whole));
  ASSERT_EQ(withoutTiming(readJson(base / "whole" / "campaign.json")), expected);
  // The selection of failure files across shards is exercised.
  SCOPED_TRACE("seed " + std::to_string(campaign_seed) + ", " + model);
  EXPECT_GE(expected["models"][model]["failures"]["total"].get<int>(), 2);
  EXPECT_EQ(expected["models"][model]["failures"]["files_written"], 1);
  const std::vector<std::string> files = failureFiles(base / "whole");
  ASSERT_FALSE(files.empty());

  for (const int n : {1, 2, 7}) {
    SCOPED_TRACE(std::to_string(n) + " shards");
    std::vector<std::string> dirs;
    std::size_t cases = 0;
    for (int k = n; k >= 1; --k) {  // run and listed in reverse: the order does not matter
      CampaignSettings s =
          shardedCampaign(base / std::to_string(n) / std::to_string(k), campaign_seed);
      s.shard = {k, n};
      s.threads = 1;
      const CampaignResult part = runCampaign(s);
      cases += part.cases.size();
      const nlohmann::json j = readJson(s.out + "/campaign.json");
      EXPECT_EQ(j["shard"]["index"], k);
      EXPECT_EQ(j["shard"]["cases"], part.cases.size());
      dirs.push_back(s.out);
    }
    EXPECT_EQ(cases, whole.cases.size());
    const fs::path merged = base / std::to_string(n) / "merged";
    const CampaignResult m = mergeShards(dirs, merged.string());
    EXPECT_EQ(m.merged_shards, n);
    EXPECT_EQ(withoutTiming(campaignJson(m)), expected);
    const nlohmann::json on_disk = readJson(merged / "campaign.json");
    EXPECT_FALSE(on_disk.contains("shard"));
    EXPECT_EQ(on_disk["timing"]["shards"], n);
    EXPECT_EQ(withoutTiming(on_disk), expected);
    EXPECT_EQ(withoutTiming(on_disk).dump(2), expected.dump(2));
    ASSERT_EQ(failureFiles(merged), files);
    for (const std::string& f : files)
      EXPECT_EQ(fileBytes(merged / "failures" / f), fileBytes(base / "whole" / "failures" / f)) << f;
    EXPECT_EQ(m.ok(), whole.ok());
    EXPECT_EQ(m.failure_files, whole.failure_files);
  }
  std::error_code ec;
  fs::remove_all(base, ec);
}

// A set of directories that is not one campaign's shards is refused, naming the problem.
TEST(Shards, MergeRefusesWhatIsNotOneCampaign) {
  const fs::path base =
      fs::temp_directory_path() / ("pathdeform_shard_bad_" + std::to_string(::getpid()));
  CampaignSettings s;
  s.models = {"unicycle"};
  s.count = 6;
  s.generator.closed_loop_every = 0;
  s.threads = 1;
  for (int k = 1; k <= 3; ++k) {
    s.shard = {k, 3};
    s.out = (base / std::to_string(k)).string();
    runCampaign(s);
  }
  s.seed = 2;
  s.shard = {3, 3};
  s.out = (base / "other_seed").string();
  runCampaign(s);
  s.shard = {};
  s.out = (base / "unsharded").string();
  runCampaign(s);
  const std::string d1 = (base / "1").string(), d2 = (base / "2").string(),
                    d3 = (base / "3").string();
  const auto refused = [&](const std::vector<std::string>& dirs, const std::string& words) {
    try {
      mergeShards(dirs, (base / "out").string());
      ADD_FAILURE() << "merged: " << words;
    } catch (const MergeError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(base / "out" / "campaign.json"));
  };
  refused({d1, d3}, "1 of 3 shards missing: 2/3");
  refused({d1, d2, d3, d2}, "shard 2/3 given twice");
  refused({d1, d2, (base / "other_seed").string()}, "settings differ");
  refused({d1, d2, (base / "unsharded").string()}, "not a shard's campaign.json");
  refused({d1, d2, (base / "nowhere").string()}, "cannot read");
  refused({d1, d2, d3, d1}, "given twice");
  // A shard cut short (a crashed run's leftovers, a copy that stopped half-way).
  {
    std::string lines = fileBytes(base / "3" / "cases.jsonl");
    lines.erase(lines.rfind('\n', lines.size() - 2) + 1);
    std::ofstream(base / "3" / "cases.jsonl", std::ios::binary | std::ios::trunc) << lines;
  }
  refused({d1, d2, d3}, "an unfinished shard?");
  EXPECT_THROW(mergeShards({d1, d2, d3}, d2), MergeError);  // out is a shard
  EXPECT_THROW(mergeShards({}, (base / "out").string()), MergeError);
  std::error_code ec;
  fs::remove_all(base, ec);
}

}  // namespace
}  // namespace pathdeform::campaign
