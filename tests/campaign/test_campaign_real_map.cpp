// Real-map closed-loop cases (issue 12): the generator's invariants on the four shared maps,
// the checker seeing the map's walls, collisions counted and classified, and a small real-map
// campaign that is the same for any thread count and any sharding, whose failure files
// reproduce.

#include <gtest/gtest.h>

#include <algorithm>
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

const fs::path kMaps = fs::path(PATHDEFORM_SHARED_DIR) / "data" / "maps";

std::uint64_t seed() {
  const char* env = std::getenv("PATHDEFORM_TEST_SEED");
  return env ? std::stoull(env) : 20041201u;
}

#define SKIP_WITHOUT_MAPS()                                                            \
  if (!fs::is_directory(kMaps)) GTEST_SKIP() << kMaps.string() << " not found (../shared)"

GeneratorSettings realMaps() {
  GeneratorSettings g;
  g.real_map_every = 1;
  g.maps_dir = kMaps.string();
  g.maps = findMaps(g.maps_dir);
  return g;
}

// Every occupied cell of the case's map, as the checker sees it.
check::World wallsOf(const GeneratedCase& g) {
  check::World w;
  w.polygons = *g.map_walls;
  return w;
}

double distanceToWalls(const check::Polygon2& p, const GeneratedCase& g) {
  double d = std::numeric_limits<double>::infinity();
  const check::Box b = check::boundingBox(p);
  for (const check::Polygon2& wall : *g.map_walls)
    if (check::boundingBox(wall).gap(b) < 1.0) d = std::min(d, check::polygonDistance(p, wall));
  return d;
}

TEST(RealMap, FindsTheFourSharedMaps) {
  SKIP_WITHOUT_MAPS();
  const std::vector<std::string> maps = findMaps(kMaps.string());
  for (const char* name : {"f1tenth_stata_basement/stata_basement.yaml",
                           "intel_lab_benchmr/intel-lab.aligned.yaml", "nav2_depot/depot.yaml",
                           "willow_garage/willow-full-0.05.yaml"})
    EXPECT_NE(std::find(maps.begin(), maps.end(), name), maps.end()) << name;
  EXPECT_TRUE(std::is_sorted(maps.begin(), maps.end()));
  EXPECT_THROW(findMaps((kMaps / "no_such_folder").string()), std::invalid_argument);
  EXPECT_THROW(preloadMap((kMaps / "no_such_map.yaml").string()), std::invalid_argument);
}

TEST(RealMap, CaseKinds) {
  GeneratorSettings g;
  g.closed_loop_every = 20;
  EXPECT_EQ(caseKind(0, g), CaseKind::Deform);  // off by default: the campaigns as before
  g.real_map_every = 10;
  EXPECT_EQ(caseKind(0, g), CaseKind::RealMap);
  EXPECT_EQ(caseKind(10, g), CaseKind::RealMap);
  EXPECT_EQ(caseKind(19, g), CaseKind::ClosedLoop);
  EXPECT_EQ(caseKind(5, g), CaseKind::Deform);
  EXPECT_EQ(to_string(CaseKind::RealMap), "real_map");
  EXPECT_THROW(generateCase("car", 1, 0, g), std::invalid_argument);  // no maps
}

// Shards deal the three kinds apart: every case in one shard, each kind spread evenly.
TEST(RealMap, ShardsDealTheThreeKindsEvenly) {
  CampaignSettings s;
  s.count = 60;
  s.generator.closed_loop_every = 4;
  s.generator.real_map_every = 3;
  s.generator.maps = {"a.yaml"};
  const int total = 3 * s.count;
  for (const int n : {1, 2, 7, 50}) {
    std::vector<int> owner(static_cast<std::size_t>(total), 0);
    int most[3] = {0, 0, 0}, least[3] = {total, total, total};
    for (int k = 1; k <= n; ++k) {
      s.shard = {k, n};
      int kinds[3] = {0, 0, 0};
      for (const int t : shardCases(s)) {
        EXPECT_EQ(owner[static_cast<std::size_t>(t)], 0);
        owner[static_cast<std::size_t>(t)] = k;
        ++kinds[static_cast<int>(caseKind(t % s.count, s.generator))];
      }
      for (int i = 0; i < 3; ++i) {
        most[i] = std::max(most[i], kinds[i]);
        least[i] = std::min(least[i], kinds[i]);
      }
    }
    EXPECT_EQ(std::count(owner.begin(), owner.end(), 0), 0) << n;
    for (int i = 0; i < 3; ++i) EXPECT_LE(most[i] - least[i], 1) << n << " shards, kind " << i;
  }
}

// Start and goal in free space, the planned path clear of the walls, 1-3 boxes on it that
// overlap no wall, stay clear of the start and goal footprints and leave the robot room; a
// forward 270-degree laser; the file round trip exact; the same case for the same seed.
TEST(RealMap, GeneratedCasesKeepTheirRules) {
  SKIP_WITHOUT_MAPS();
  const GeneratorSettings settings = realMaps();
  for (const std::string& model : realMapModels()) {
    for (int index = 0; index < static_cast<int>(settings.maps.size()); ++index) {
      const GeneratedCase g = generateCase(model, seed(), index, settings);
      SCOPED_TRACE(model + " " + std::to_string(index) + " seed " + std::to_string(seed()) +
                   " on " + g.map);
      ASSERT_EQ(g.kind, CaseKind::RealMap);
      EXPECT_EQ(g.map, settings.maps[static_cast<std::size_t>(index) % settings.maps.size()]);
      const io::Scenario& sc = g.scenario;
      ASSERT_TRUE(sc.map);
      ASSERT_TRUE(g.map_walls);
      EXPECT_FALSE(g.map_walls->empty());
      const check::Robot robot = check::describe(*sc.model, sc.bodies);
      const Path& planned = sc.initial_path;
      ASSERT_GE(planned.sampleCount(), 2);
      ASSERT_TRUE(sc.goal.has_value());
      EXPECT_LT((planned.back().head<2>() - sc.goal->head<2>()).lpNorm<Eigen::Infinity>(), 1e-6);
      EXPECT_LT(std::abs(std::remainder(planned.back()[2] - (*sc.goal)[2], 2.0 * M_PI)), 1e-6);

      // Start and goal: every footprint in free cells, clear of the walls.
      for (const Vec& q : {Vec(planned.front()), Vec(planned.back())})
        for (const check::Polygon2& fp : check::placeFootprints(robot, q)) {
          EXPECT_GT(distanceToWalls(fp, g), 0.0);
          for (const Vec2& v : fp) EXPECT_EQ(sc.map->atWorld(v), maps::Cell::Free);
        }
      // The plan keeps clear of every wall the checker knows.
      const check::CheckReport free_path =
          check::checkPath(robot, wallsOf(g), planned, planned);
      EXPECT_TRUE(free_path.collision_free) << free_path.violations.front();

      // The boxes: unknown (world only), on the path, off the walls and the end footprints.
      ASSERT_GE(sc.world_obstacles.size(), 1u);
      ASSERT_LE(sc.world_obstacles.size(), 3u);
      EXPECT_EQ(g.obstacles_on_path, static_cast<int>(sc.world_obstacles.size()));
      EXPECT_TRUE(sc.polygons.empty());
      EXPECT_TRUE(sc.points.empty());
      ASSERT_EQ(g.truth.polygons.size(), sc.world_obstacles.size());
      for (const Polygon& box : sc.world_obstacles) {
        EXPECT_TRUE(check::isSimplePolygon(box));
        EXPECT_GE(distanceToWalls(box, g), 0.05 - 1e-9);
        for (const Vec2& v : box) EXPECT_EQ(sc.map->atWorld(v), maps::Cell::Free);
        check::World alone;
        alone.polygons = {box};
        EXPECT_EQ(check::pathClearance(robot, alone, planned, 1, 0.01), 0.0);  // on the path
        for (const Vec& q : {Vec(planned.front()), Vec(planned.back())})
          for (const check::Polygon2& fp : check::placeFootprints(robot, q))
            EXPECT_GE(check::polygonDistance(box, fp), 0.3 - 1e-9);
      }
      EXPECT_FALSE(check::checkPath(robot, checkedWorld(g, robot, planned.samples(), 2.0),
                                    planned, planned)
                       .collision_free);

      // A laser looking forward over 270 degrees from the robot; the trailer's cases whose
      // seed says so carry the same laser looking back from the middle of the trailer's rear.
      const bool rear = model == "trailer" && hasRearSensor(g.seed);
      ASSERT_EQ(sc.sensors.size(), rear ? 2u : 1u);
      EXPECT_EQ(sc.sensors[0].frame, 0);
      EXPECT_GT(sc.sensors[0].mount.origin.x(), 0.0);
      EXPECT_EQ(sc.sensors[0].mount.heading, 0.0);
      EXPECT_NEAR(sc.sensors[0].fov, 1.5 * M_PI, 1e-12);
      if (rear) {
        EXPECT_EQ(sc.sensors[1].frame, 1);
        EXPECT_EQ(sc.sensors[1].mount.heading, M_PI);
        EXPECT_EQ(sc.sensors[1].mount.origin.y(), 0.0);
        double back = 0.0;
        for (const Body& b : sc.bodies)
          if (b.frame == 1)
            for (const Vec2& v : b.polygon) back = std::min(back, v.x());
        EXPECT_EQ(sc.sensors[1].mount.origin.x(), back);
        EXPECT_LT(back, 0.0);
        EXPECT_EQ(sc.sensors[1].fov, sc.sensors[0].fov);
        EXPECT_EQ(sc.sensors[1].range, sc.sensors[0].range);
      }

      // The file holds exactly what runs; the same seed gives the same case.
      const io::Scenario back = io::parseScenario(io::scenarioYaml(sc), "round_trip");
      EXPECT_EQ((back.initial_path.samples() - planned.samples()).cwiseAbs().maxCoeff(), 0.0);
      EXPECT_EQ(back.world_obstacles, sc.world_obstacles);
      ASSERT_TRUE(back.map);
      EXPECT_EQ(back.map->width(), sc.map->width());
      EXPECT_EQ(io::scenarioYaml(generateCase(model, seed(), index, settings).scenario),
                io::scenarioYaml(sc));
    }
  }
}

// Half of the trailer's real-map cases carry a rear laser, by a hash of the case seed: the
// seeds split evenly, a case has the rear laser exactly when its seed says so, and its file
// keeps both lasers.
TEST(RealMap, HalfTheTrailersLookBackToo) {
  int with = 0;
  constexpr int kSeeds = 4000;
  for (int i = 0; i < kSeeds; ++i) with += hasRearSensor(caseSeed(seed(), "trailer", i));
  EXPECT_GT(with, 0.46 * kSeeds);
  EXPECT_LT(with, 0.54 * kSeeds);

  SKIP_WITHOUT_MAPS();
  GeneratorSettings settings = realMaps();
  settings.maps = {"nav2_depot/depot.yaml"};
  bool seen[2] = {false, false};
  for (int index = 0; index < 12 && !(seen[0] && seen[1]); ++index) {
    const GeneratedCase g = generateCase("trailer", seed(), index, settings);
    const bool rear = hasRearSensor(g.seed);
    if (seen[rear]) continue;
    seen[rear] = true;
    SCOPED_TRACE("trailer " + std::to_string(index) + (rear ? " (rear laser)" : ""));
    ASSERT_EQ(g.scenario.sensors.size(), rear ? 2u : 1u);
    EXPECT_EQ(g.scenario.sensors[0].frame, 0);
    if (rear) {
      EXPECT_EQ(g.scenario.sensors[1].frame, 1);
    }
    // The file says what runs: the list of lasers survives the round trip.
    const io::Scenario back = io::parseScenario(io::scenarioYaml(g.scenario), "round_trip");
    ASSERT_EQ(back.sensors.size(), g.scenario.sensors.size());
    EXPECT_EQ(back.sensors.back().frame, g.scenario.sensors.back().frame);
    EXPECT_EQ(back.sensors.back().mount.origin, g.scenario.sensors.back().mount.origin);
  }
  EXPECT_TRUE(seen[0] && seen[1]) << "12 trailer seeds without both kinds";
}

// The checker knows no grid: the campaign gives it the map's occupied cells as polygons. A
// straight run from the start into the nearest wall collides; cropping the walls to the
// trajectory changes neither the verdict nor the clearance.
TEST(RealMap, TheCheckerSeesTheMapWalls) {
  SKIP_WITHOUT_MAPS();
  const GeneratorSettings settings = realMaps();
  for (const std::string& model : realMapModels()) {
    const GeneratedCase g = generateCase(model, seed(), 2, settings);
    SCOPED_TRACE(model + " on " + g.map);
    const io::Scenario& sc = g.scenario;
    const check::Robot robot = check::describe(*sc.model, sc.bodies);
    const Vec start = sc.initial_path.front();
    Vec2 nearest = Vec2::Zero();
    double best = std::numeric_limits<double>::infinity();
    for (const check::Polygon2& wall : *g.map_walls)
      for (const Vec2& v : wall)
        if ((v - start.head<2>()).norm() < best) best = (v - start.head<2>()).norm(), nearest = v;
    const Vec2 d = (nearest - start.head<2>()).normalized();
    const int T = 400;
    Mat q(start.size(), T);
    std::vector<double> t(T);
    for (int k = 0; k < T; ++k) {
      t[static_cast<std::size_t>(k)] = 0.01 * k;
      q.col(k) = start;
      q(2, k) = std::atan2(d.y(), d.x());
      q.block<2, 1>(0, k) = start.head<2>() + d * ((best + 1.0) * k / (T - 1));
    }
    q(2, 0) = start[2];  // the first sample is the start (the checker's endpoint test)
    const check::World cropped = checkedWorld(g, robot, q, 2.0);
    EXPECT_GT(cropped.polygons.size(), g.truth.polygons.size());
    EXPECT_LT(cropped.polygons.size(), g.truth.polygons.size() + g.map_walls->size());
    const check::CheckReport r = check::checkTrajectory(robot, cropped, q, t, start, 0.5);
    EXPECT_FALSE(r.collision_free);
    check::World all = g.truth;
    all.polygons.insert(all.polygons.end(), g.map_walls->begin(), g.map_walls->end());
    const check::CheckReport full = check::checkTrajectory(robot, all, q, t, start, 0.5);
    EXPECT_EQ(full.collision_free, r.collision_free);
    EXPECT_EQ(full.first_collision, r.first_collision);
    // Without the walls, the same motion (cut before the wall) is judged on the boxes alone.
    const check::CheckReport short_run = check::checkTrajectory(
        robot, checkedWorld(g, robot, q.leftCols(2), 2.0), q.leftCols(2), {0.0, 0.01}, start, 0.5);
    EXPECT_EQ(short_run.min_clearance,
              check::checkTrajectory(robot, all, q.leftCols(2), {0.0, 0.01}, start, 0.5).min_clearance);
  }
}

// A closed-loop run that touches a true obstacle is a collision, whatever the simulation
// says: here the checker's truth holds a box the simulated world does not, on the path
// driven forward, then on the path driven backward (a rear laser: the robot sees where it
// goes), and the collision says which way the robot was driving.
TEST(RealMap, CollisionsAreCountedAndClassified) {
  for (const bool backward : {false, true}) {
    SCOPED_TRACE(backward ? "backward" : "forward");
    GeneratedCase g;
    g.model = "unicycle";
    g.kind = CaseKind::ClosedLoop;
    io::Scenario& sc = g.scenario;
    sc.model = std::make_shared<Unicycle>();
    sc.bodies = {Body(0, {{-0.25, -0.2}, {0.25, -0.2}, {0.25, 0.2}, {-0.25, 0.2}})};
    sc.initial_path = integrateInputs(*sc.model, Vec::Zero(3),
                                      {{Vec2(backward ? -1.0 : 1.0, 0.0), 3.0}}, 0.04);
    sc.sensors[0].mount = Pose2{Vec2(backward ? -0.25 : 0.25, 0.0), backward ? M_PI : 0.0};
    sc.simulation.dt = 0.04;
    sc.simulation.timeout = 30.0;
    const double x = backward ? -1.6 : 1.5;
    const Polygon box = {{x, -0.1}, {x + 0.1, -0.1}, {x + 0.1, 0.1}, {x, 0.1}};
    g.truth.polygons = {box};
    sc.world_obstacles = {};  // the simulation does not know it: it drives on
    const CaseResult free_run = runCase(g);
    ASSERT_EQ(free_run.status, "goal_reached") << free_run.message;
    EXPECT_TRUE(free_run.collision);
    EXPECT_TRUE(free_run.false_success);
    EXPECT_EQ(free_run.collision_with, "box");
    EXPECT_EQ(free_run.collision_reversing, backward);
    EXPECT_EQ(free_run.cusps_initial, 0);
    EXPECT_EQ(free_run.cuspsCreated(), 0);
    EXPECT_GT(free_run.driven, 2.5);
    if (backward)
      EXPECT_GT(free_run.driven_backward, free_run.driven - 0.01);
    else
      EXPECT_LT(free_run.driven_backward, 0.01);

    CampaignResult result;
    result.cases = {free_run};
    result.collisions = 1;
    EXPECT_FALSE(result.ok());  // `campaign` exits 1
    result.collisions = 0;
    EXPECT_TRUE(result.ok());
  }
}

nlohmann::json withoutTiming(nlohmann::json j) {
  j.erase("timing");
  return j;
}

nlohmann::json readJson(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

// A small real-map campaign (2 cases per model on the depot and Stata): the same
// campaign.json (timing aside) with 1 thread, 2 threads and 2 shards merged; every failure
// file written and reproduced when read back and run again; real-map statistics reported
// apart, per model and per map.
TEST(RealMap, SmallCampaignIsDeterministicAndItsFailuresReproduce) {
  SKIP_WITHOUT_MAPS();
  const fs::path base =
      fs::temp_directory_path() / ("pathdeform_real_map_test_" + std::to_string(::getpid()));
  CampaignSettings s;
  s.count = 2;
  s.seed = seed();
  s.generator.real_map_every = 1;
  s.generator.maps_dir = kMaps.string();
  s.generator.maps = {"nav2_depot/depot.yaml", "f1tenth_stata_basement/stata_basement.yaml"};
  s.out = (base / "one").string();
  s.threads = 1;
  const CampaignResult one = runCampaign(s);
  s.out = (base / "two").string();
  s.threads = 2;
  const CampaignResult two = runCampaign(s);
  ASSERT_EQ(one.cases.size(), 6u);
  const nlohmann::json expected = withoutTiming(campaignJson(one));
  EXPECT_EQ(expected.dump(), withoutTiming(campaignJson(two)).dump());

  std::vector<std::string> dirs;
  for (int k = 1; k <= 2; ++k) {
    CampaignSettings part = s;
    part.shard = {k, 2};
    part.threads = 1;
    part.out = (base / ("shard" + std::to_string(k))).string();
    runCampaign(part);
    dirs.push_back(part.out);
  }
  const CampaignResult merged = mergeShards(dirs, (base / "merged").string());
  EXPECT_EQ(withoutTiming(campaignJson(merged)).dump(), expected.dump());
  EXPECT_EQ(merged.ok(), one.ok());
  EXPECT_EQ(merged.collisions, one.collisions);

  int collisions = 0;
  for (const CaseResult& r : one.cases) {
    EXPECT_EQ(r.kind, CaseKind::RealMap);
    EXPECT_FALSE(r.map.empty());
    EXPECT_NE(r.status, "error") << r.message;
    EXPECT_FALSE(r.invariant_violation) << r.model << " " << r.index << ": "
                                        << (r.check.violations.empty() ? r.message
                                                                        : r.check.violations.front());
    EXPECT_GE(r.cusps_initial, 0);
    EXPECT_GE(r.cusps_final, 0);
    collisions += r.collision;
    if (r.failing()) {
      EXPECT_FALSE(r.file.empty());
      EXPECT_EQ(r.reproduced, 1) << r.file;
      // The file names its map by a path that resolves from where it is written.
      const io::Scenario back = io::loadScenario((base / "one" / r.file).string());
      EXPECT_TRUE(back.map);
    }
  }
  EXPECT_EQ(one.collisions, collisions);
  EXPECT_EQ(one.ok(), one.false_successes == 0 && one.invariant_violations == 0 && collisions == 0);

  const nlohmann::json j = readJson(base / "one" / "campaign.json");
  EXPECT_EQ(j["settings"]["real_map_every"], 1);
  EXPECT_EQ(j["collisions"], collisions);
  for (const std::string& model : realMapModels()) {
    const nlohmann::json& m = j["models"][model]["real_map"];
    EXPECT_EQ(m["runs"], 2);
    EXPECT_EQ(m["maps"]["nav2_depot/depot.yaml"]["runs"], 1);
    const int collided = m["status_counts"].value("collision", 0);
    EXPECT_EQ(m["goal_reached"].get<int>() + m["stopped_blocked"].get<int>() +
                  m["timeouts"].get<int>() + collided,
              2);
    EXPECT_GE(m["collisions"].get<int>(), collided);
    // The runs apart by their lasers: forward only, or a rear one on the trailer too.
    int rear = 0, rear_goal = 0;
    for (const CaseResult& r : one.cases)
      if (r.model == model && r.sensors > 1) {
        ++rear;
        rear_goal += r.status == "goal_reached";
      }
    if (model != "trailer") {
      EXPECT_EQ(rear, 0);
    }
    EXPECT_EQ(m["sensors"]["with_rear"]["runs"], rear);
    EXPECT_EQ(m["sensors"]["with_rear"]["goal_reached"], rear_goal);
    EXPECT_EQ(m["sensors"]["forward_only"]["runs"], 2 - rear);
    EXPECT_EQ(m["sensors"]["forward_only"]["goal_reached"].get<int>() + rear_goal,
              m["goal_reached"].get<int>());
    EXPECT_TRUE(m.contains("failures_by_cause"));
    EXPECT_TRUE(m["cusps"].contains("created"));
    EXPECT_EQ(j["models"][model]["closed_loop"]["cases"], 0);
    EXPECT_TRUE(j["timing"]["models"][model].contains("real_map_time"));
  }
  for (const auto& [model, m] : j["models"].items())
    for (const auto& f : m["failures"]["cases"]) {
      ASSERT_FALSE(f["file"].is_null()) << f.dump();
      EXPECT_EQ(f["command"].get<std::string>().rfind("pathdeform simulate ", 0), 0u);
      EXPECT_EQ(f["reproduced"], true) << f.dump();
    }
  std::error_code ec;
  fs::remove_all(base, ec);
}

}  // namespace
}  // namespace pathdeform::campaign
