// The OMPL initial-path planner: admissible, collision-free (checked independently), ends at
// the goal, deterministic for a seed, and the right status for every kind of failure.

#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>

#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "../src/planning/dubins.hpp"
#include "../src/planning/shortcut.hpp"
#include "../src/planning/steering.hpp"
#include "pathdeform/io/map_file.hpp"
#include "pathdeform/maps/occupancy_map.hpp"
#include "pathdeform/planning/planner.hpp"
#include "pathdeform/potential.hpp"

namespace pathdeform::planning {
namespace {

constexpr double kPi = std::numbers::pi;

Polygon box(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

/// Walls as polygons, their boundaries sampled every 0.05 m, free space = outside every wall.
/// Not movable: the PlanningWorld points at the obstacle points.
struct World {
  std::vector<Polygon> walls;
  ObstaclePoints points;
  PlanningWorld world;

  World(std::vector<Polygon> w, const Eigen::Vector4d& bounds) : walls(std::move(w)) {
    std::vector<Vec2> p;
    for (const Polygon& wall : walls)
      for (const Vec2& v : sampleBoundary(wall, 0.05)) p.push_back(v);
    points = ObstaclePoints(std::move(p));
    world.obstacles = &points;
    world.is_free = [this](const Vec2& q) {
      for (const Polygon& wall : walls)
        if (pointInPolygon(wall, q)) return false;
      return true;
    };
    world.bounds = bounds;
  }
  World(const World&) = delete;
  World& operator=(const World&) = delete;
};

/// A rectangle [0, W] x [0, H] closed by walls 0.2 m thick, plus `inner` walls.
std::unique_ptr<World> walledWorld(double W, double H, std::vector<Polygon> inner) {
  std::vector<Polygon> walls = {box(0, 0, W, 0.2), box(0, H - 0.2, W, H), box(0, 0.2, 0.2, H - 0.2),
                                box(W - 0.2, 0.2, W, H - 0.2)};
  for (auto& p : inner) walls.push_back(std::move(p));
  return std::make_unique<World>(std::move(walls), Eigen::Vector4d(0, 0, W, H));
}

/// An L-shaped corridor 2.4 m wide: the bottom strip and the right strip of a 6 m x 6 m room.
std::unique_ptr<World> lCorridor() { return walledWorld(6, 6, {box(0.2, 2.6, 3.4, 5.8)}); }

/// A wall across the room at x = x_wall with a gap [y0, y1].
std::unique_ptr<World> wallWithGap(double W, double H, double x_wall, double y0, double y1) {
  return walledWorld(
      W, H,
      {box(x_wall - 0.1, 0.2, x_wall + 0.1, y0), box(x_wall - 0.1, y1, x_wall + 0.1, H - 0.2)});
}

enum class Kind { Unicycle, Car, Trailer };

struct Robot {
  Kind kind;
  std::unique_ptr<KinematicModel> model;
  std::vector<Body> bodies;
  double l_r = 0.0;  // trailer only
};

Robot unicycle() {
  return {Kind::Unicycle, std::make_unique<Unicycle>(), {Body(0, box(-0.4, -0.3, 0.4, 0.3))}};
}
Robot trailer() {
  return {Kind::Trailer,
          std::make_unique<Trailer>(0.65, 0.90),
          {Body(0, box(-0.4, -0.3, 0.4, 0.3)), Body(1, box(-1.3, -0.35, -0.2, 0.35))},
          0.65};
}
Robot car() {
  return {Kind::Car,
          std::make_unique<Car>(0.3302, 0.4189),
          {Body(0, box(-0.125, -0.155, 0.455, 0.155))}};
}

Vec config(std::initializer_list<double> v) {
  Vec q(static_cast<Eigen::Index>(v.size()));
  int i = 0;
  for (double x : v) q[i++] = x;
  return q;
}

double distanceToSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * d)).norm();
}

/// Independent clearance of a configuration: the bodies placed with their own trigonometry
/// (not the model's frame poses), every obstacle point tested against every polygon. Returns
/// a negative number when a point is inside a body.
double independentClearance(const Robot& robot, const std::vector<Vec2>& points, const Vec& q) {
  double best = std::numeric_limits<double>::infinity();
  for (const Body& body : robot.bodies) {
    double ox = q[0], oy = q[1], heading = q[2];
    if (body.frame == 1) {  // trailer frame: origin at the hitch, heading theta + phi
      ox = q[0] - robot.l_r * std::cos(q[2]);
      oy = q[1] - robot.l_r * std::sin(q[2]);
      heading = q[2] + q[3];
    }
    const double c = std::cos(heading), s = std::sin(heading);
    Polygon placed;
    for (const Vec2& v : body.polygon)
      placed.emplace_back(ox + c * v.x() - s * v.y(), oy + s * v.x() + c * v.y());
    for (const Vec2& p : points) {
      if (pointInPolygon(placed, p)) return -1.0;
      for (std::size_t i = 0; i < placed.size(); ++i)
        best = std::min(best, distanceToSegment(p, placed[i], placed[(i + 1) % placed.size()]));
    }
  }
  return best;
}

/// Every property a Planned result must have.
void expectValidPlan(const Robot& robot, const std::vector<Vec2>& points, const Vec& start,
                     const Vec& goal, const PlannerSettings& settings, const PlanResult& r) {
  ASSERT_EQ(r.status, PlanStatus::Planned) << r.message;
  const KinematicModel& model = *robot.model;
  const Path& path = r.path;
  ASSERT_EQ(path.n(), model.n());
  EXPECT_LE(path.step(), settings.step * (1 + 1e-12));

  // Admissible: u_perp of the recovered inputs vanishes to round-off.
  Mat u;
  recoverInputs(model, path, u);
  const double u_perp = u.bottomRows(model.n() - model.k()).cwiseAbs().maxCoeff();
  EXPECT_LT(u_perp, 1e-9);

  // The segments integrate to the path.
  const Path again = integrateInputs(model, start, r.segments, settings.step);
  ASSERT_EQ(again.sampleCount(), path.sampleCount());
  EXPECT_LT((again.samples() - path.samples()).cwiseAbs().maxCoeff(), 1e-12);

  // Endpoints: the start exactly; the goal to 1e-3 as the planner promises, and in fact to
  // 1e-6 m / 1e-9 rad since it corrects the segment lengths for the integration error.
  for (int i = 0; i < model.n(); ++i) EXPECT_EQ(path.front()[i], start[i]) << "coordinate " << i;
  const Vec end = path.back();
  EXPECT_LT(std::abs(end[0] - goal[0]), 1e-6);
  EXPECT_LT(std::abs(end[1] - goal[1]), 1e-6);
  EXPECT_LT(std::abs(std::remainder(end[2] - goal[2], 2 * kPi)), 1e-9);
  if (robot.kind == Kind::Car) {
    EXPECT_NEAR(end[3], goal[3], 1e-9);
  }

  // Collision-free with the clearance on the samples and 4x finer, checked independently.
  double min_clearance = std::numeric_limits<double>::infinity();
  for (const Path& p : {path, path.resampled(4 * path.cells())}) {
    for (int j = 0; j < p.sampleCount(); ++j) {
      const double d = independentClearance(robot, points, p.sample(j));
      ASSERT_GE(d, settings.clearance - 1e-9) << "at s = " << p.s(j);
      min_clearance = std::min(min_clearance, d);
    }
  }
  // The planner's own minimum is over configurations at most kMotionResolution apart in any
  // body point: within half of that of the minimum over any other set of the path's points.
  EXPECT_NEAR(r.min_clearance, min_clearance, 0.5 * kMotionResolution);
  EXPECT_GE(r.min_clearance, settings.clearance);
  EXPECT_LE(maxNonholonomicDeviation(model, path), kAdmissibilityTolerance);

  // Coordinate bounds on every sample.
  for (int j = 0; j < path.sampleCount(); ++j) {
    if (robot.kind == Kind::Car) {
      EXPECT_LE(std::abs(path.sample(j)[3]), 0.4189);
    } else if (robot.kind == Kind::Trailer) {
      EXPECT_LE(std::abs(path.sample(j)[3]), 70.0 * kPi / 180.0);
    }
  }
  std::cout << "  " << model.name() << ": " << r.message << "; planning time "
            << 1e3 * r.planning_time << " ms, min clearance " << r.min_clearance << " m, "
            << path.sampleCount() << " samples\n";
}

PlannerSettings fastSettings() {
  PlannerSettings s;
  // A wall-clock budget: the planner stops at its first valid path, so a generous limit
  // costs nothing when it succeeds and keeps the outcome independent of the machine's speed
  // (the sanitized build runs several times slower).
  s.time_limit = 20.0;
  return s;
}

TEST(Planner, StatusNames) {
  EXPECT_EQ(to_string(PlanStatus::Planned), "planned");
  EXPECT_EQ(to_string(PlanStatus::StartInvalid), "start_invalid");
  EXPECT_EQ(to_string(PlanStatus::GoalInvalid), "goal_invalid");
  EXPECT_EQ(to_string(PlanStatus::NoPath), "no_path");
  EXPECT_EQ(to_string(PlanStatus::InvalidInput), "invalid_input");
}

TEST(Planner, UnicycleLCorridorReedsShepp) {
  const auto world = lCorridor();
  const Robot robot = unicycle();
  const Vec start = config({1.2, 1.4, 0.0}), goal = config({4.6, 4.8, kPi / 2});
  const auto settings = fastSettings();
  expectValidPlan(robot, world->points.points(), start, goal, settings,
                  plan(*robot.model, robot.bodies, world->world, start, goal, settings));
}

TEST(Planner, UnicycleDubinsIsForwardOnly) {
  const auto world = lCorridor();
  const Robot robot = unicycle();
  const Vec start = config({1.2, 1.4, 0.0}), goal = config({4.6, 4.8, kPi / 2});
  auto settings = fastSettings();
  settings.reverse = false;
  const PlanResult r = plan(*robot.model, robot.bodies, world->world, start, goal, settings);
  expectValidPlan(robot, world->points.points(), start, goal, settings, r);
  if (HasFatalFailure()) return;
  for (const auto& seg : r.segments) EXPECT_EQ(seg.inputs[0], 1.0);
  Mat u;
  recoverInputs(*robot.model, r.path, u);
  EXPECT_GT(u.row(0).minCoeff(), 0.0);
}

TEST(Planner, CarThroughAGap) {
  const auto world = wallWithGap(6, 4, 3.0, 1.4, 2.6);
  const Robot robot = car();
  const Vec start = config({1.0, 1.0, 0.0, 0.0}), goal = config({5.0, 3.0, 0.0, 0.1});
  const auto settings = fastSettings();
  const PlanResult r = plan(*robot.model, robot.bodies, world->world, start, goal, settings);
  expectValidPlan(robot, world->points.points(), start, goal, settings, r);
  // Steering happens at standstill: every segment moves or steers, never both.
  for (const auto& seg : r.segments) EXPECT_TRUE(seg.inputs[0] == 0.0 || seg.inputs[1] == 0.0);
}

TEST(Planner, CarRejectsATurningRadiusBelowTheSteeringLimit) {
  const auto world = wallWithGap(6, 4, 3.0, 1.4, 2.6);
  const Robot robot = car();
  auto settings = fastSettings();
  settings.turning_radius = 0.5;  // below 0.3302 / tan(0.4189) = 0.742 m
  const PlanResult r = plan(*robot.model, robot.bodies, world->world, config({1, 1, 0, 0}),
                            config({5, 3, 0, 0}), settings);
  EXPECT_EQ(r.status, PlanStatus::InvalidInput);
  EXPECT_NE(r.message.find("planner.turning_radius"), std::string::npos) << r.message;
}

TEST(Planner, TrailerThroughAGap) {
  const auto world = wallWithGap(12, 7, 6.0, 2.5, 4.5);
  const Robot robot = trailer();
  const Vec start = config({3.0, 2.0, 0.0, 0.0}), goal = config({10.0, 5.0, 0.0, 0.0});
  const auto settings = fastSettings();
  expectValidPlan(robot, world->points.points(), start, goal, settings,
                  plan(*robot.model, robot.bodies, world->world, start, goal, settings));
}

TEST(Planner, TrailerDubins) {
  const auto world = wallWithGap(12, 7, 6.0, 2.5, 4.5);
  const Robot robot = trailer();
  const Vec start = config({3.0, 2.0, 0.0, 0.2}), goal = config({10.0, 5.0, 0.0, 0.0});
  auto settings = fastSettings();
  settings.reverse = false;
  const PlanResult r = plan(*robot.model, robot.bodies, world->world, start, goal, settings);
  expectValidPlan(robot, world->points.points(), start, goal, settings, r);
  if (HasFatalFailure()) return;
  // Forward only; a towing vehicle's segments span whole cells, their speed scaled to keep
  // their length (a piece shorter than a cell crosses its cell slower).
  for (const auto& seg : r.segments) {
    EXPECT_GT(seg.inputs[0], 0.0);
    EXPECT_LE(seg.inputs[0], 1.0 + 1e-9);
  }
}

TEST(Planner, TrailerLCorridorRetriesUntilTheTrailerFits) {
  // The robot's Reeds-Shepp plans often swing the trailer into a wall or past the hitch
  // bound when reversing; the planner re-plans with another random stream until the
  // integrated trailer passes the full check.
  const auto world = walledWorld(10, 10, {box(0.2, 3.8, 6.2, 9.8)});
  const Robot robot = trailer();
  const Vec start = config({3.0, 2.0, 0.0, 0.0}), goal = config({8.0, 8.0, kPi / 2, 0.0});
  auto settings = fastSettings();
  settings.seed = 4;
  expectValidPlan(robot, world->points.points(), start, goal, settings,
                  plan(*robot.model, robot.bodies, world->world, start, goal, settings));
}

TEST(Planner, SameSeedSamePath) {
  const auto world = lCorridor();
  const Robot robot = unicycle();
  const Vec start = config({1.2, 1.4, 0.0}), goal = config({4.6, 4.8, kPi / 2});
  auto settings = fastSettings();
  settings.seed = 7;
  const PlanResult a = plan(*robot.model, robot.bodies, world->world, start, goal, settings);
  const PlanResult b = plan(*robot.model, robot.bodies, world->world, start, goal, settings);
  ASSERT_EQ(a.status, PlanStatus::Planned) << a.message;
  ASSERT_EQ(b.status, PlanStatus::Planned) << b.message;
  ASSERT_EQ(a.path.sampleCount(), b.path.sampleCount());
  EXPECT_EQ(a.path.length(), b.path.length());
  EXPECT_TRUE(a.path.samples() == b.path.samples());
  ASSERT_EQ(a.segments.size(), b.segments.size());
  for (std::size_t i = 0; i < a.segments.size(); ++i) {
    EXPECT_EQ(a.segments[i].length, b.segments[i].length);
    EXPECT_TRUE(a.segments[i].inputs == b.segments[i].inputs);
  }
  settings.seed = 8;
  const PlanResult c = plan(*robot.model, robot.bodies, world->world, start, goal, settings);
  EXPECT_EQ(c.status, PlanStatus::Planned) << c.message;
  std::cout << "  seed 7: length " << a.path.length() << " m; seed 8: length " << c.path.length()
            << " m\n";
}

TEST(Planner, TrailerSameSeedSamePath) {
  const auto world = wallWithGap(12, 7, 6.0, 2.5, 4.5);
  const Robot robot = trailer();
  const Vec start = config({3.0, 2.0, 0.0, 0.0}), goal = config({10.0, 5.0, 0.0, 0.0});
  const auto settings = fastSettings();
  const PlanResult a = plan(*robot.model, robot.bodies, world->world, start, goal, settings);
  const PlanResult b = plan(*robot.model, robot.bodies, world->world, start, goal, settings);
  ASSERT_EQ(a.status, PlanStatus::Planned) << a.message;
  ASSERT_EQ(b.status, PlanStatus::Planned) << b.message;
  EXPECT_TRUE(a.path.samples() == b.path.samples());
}

TEST(Planner, StartInsideAWall) {
  const auto world = lCorridor();
  const Robot robot = unicycle();
  // Deep inside the block: no obstacle point is near, free space rules it out.
  const PlanResult r = plan(*robot.model, robot.bodies, world->world, config({1.8, 4.2, 0}),
                            config({4.6, 4.8, kPi / 2}), fastSettings());
  EXPECT_EQ(r.status, PlanStatus::StartInvalid);
  EXPECT_NE(r.message.find("start"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("free space"), std::string::npos) << r.message;
}

TEST(Planner, GoalAcrossAWall) {
  const auto world = lCorridor();
  const Robot robot = unicycle();
  // The reference point is free, the body overlaps the block's edge.
  const PlanResult r = plan(*robot.model, robot.bodies, world->world, config({1.2, 1.4, 0}),
                            config({2.0, 2.5, 0}), fastSettings());
  EXPECT_EQ(r.status, PlanStatus::GoalInvalid);
  EXPECT_NE(r.message.find("goal: body 0"), std::string::npos) << r.message;
}

TEST(Planner, GoalInsideAWall) {
  const auto world = lCorridor();
  const Robot robot = unicycle();
  const PlanResult r = plan(*robot.model, robot.bodies, world->world, config({1.2, 1.4, 0}),
                            config({1.8, 4.2, 0}), fastSettings());
  EXPECT_EQ(r.status, PlanStatus::GoalInvalid);
  EXPECT_NE(r.message.find("goal: frame 'robot' origin"), std::string::npos) << r.message;
}

TEST(Planner, WithoutObstaclesOrFreeSpace) {
  PlanningWorld world;  // no obstacle points, no free-space predicate: only the bounds
  world.bounds = Eigen::Vector4d(-5, -5, 5, 5);
  const Robot robot = unicycle();
  const PlanResult r = plan(*robot.model, robot.bodies, world, config({0, 0, 0}),
                            config({2, 1, kPi}), fastSettings());
  ASSERT_EQ(r.status, PlanStatus::Planned) << r.message;
  EXPECT_EQ(r.min_clearance, std::numeric_limits<double>::infinity());
  for (int j = 0; j < r.path.sampleCount(); ++j) {
    EXPECT_LE(std::abs(r.path.sample(j)[0]), 5.0);
    EXPECT_LE(std::abs(r.path.sample(j)[1]), 5.0);
  }
  Mat u;
  recoverInputs(*robot.model, r.path, u);
  EXPECT_LT(u.row(2).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Planner, TrailerStartWithTheTrailerInAWall) {
  const auto world = wallWithGap(12, 7, 6.0, 2.5, 4.5);
  const Robot robot = trailer();
  // The robot is clear; the trailer, 1.95 m behind, crosses the left wall.
  const PlanResult r = plan(*robot.model, robot.bodies, world->world, config({1.2, 2.0, 0, 0}),
                            config({10, 5, 0, 0}), fastSettings());
  EXPECT_EQ(r.status, PlanStatus::StartInvalid);
  EXPECT_NE(r.message.find("trailer"), std::string::npos) << r.message;
}

TEST(Planner, StartBeyondTheHitchBound) {
  const auto world = wallWithGap(12, 7, 6.0, 2.5, 4.5);
  const Robot robot = trailer();
  const PlanResult r = plan(*robot.model, robot.bodies, world->world, config({3, 2, 0, 1.3}),
                            config({10, 5, 0, 0}), fastSettings());
  EXPECT_EQ(r.status, PlanStatus::StartInvalid);
  EXPECT_NE(r.message.find("phi"), std::string::npos) << r.message;
}

TEST(Planner, EnclosedGoalGivesNoPathAtTheTimeLimit) {
  const Robot robot = unicycle();
  const auto world = walledWorld(8, 4,
                                 {box(5.0, 1.0, 7.0, 1.1), box(5.0, 2.9, 7.0, 3.0),
                                  box(5.0, 1.1, 5.1, 2.9), box(6.9, 1.1, 7.0, 2.9)});
  auto settings = fastSettings();
  settings.time_limit = 0.5;
  const auto t0 = std::chrono::steady_clock::now();
  const PlanResult r = plan(*robot.model, robot.bodies, world->world, config({1.5, 2.0, 0}),
                            config({6.0, 2.0, 0}), settings);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, PlanStatus::NoPath);
  EXPECT_NE(r.message.find("time limit"), std::string::npos) << r.message;
  EXPECT_LT(elapsed, 3.0);  // it returns; the budget itself is not timed here
  EXPECT_GE(r.planning_time, 0.0);
}

TEST(Planner, RejectsBadInput) {
  const auto world = lCorridor();
  const Robot robot = unicycle();
  const Vec start = config({1.2, 1.4, 0.0}), goal = config({4.6, 4.8, kPi / 2});
  auto expectRejected = [&](PlannerSettings s, const Vec& a, const Vec& b, const PlanningWorld& w,
                            const std::string& field) {
    const PlanResult r = plan(*robot.model, robot.bodies, w, a, b, s);
    EXPECT_EQ(r.status, PlanStatus::InvalidInput) << field;
    EXPECT_NE(r.message.find(field), std::string::npos) << r.message;
  };
  const PlannerSettings ok = fastSettings();
  const PlanningWorld& w = world->world;
  auto with = [&](auto change) {
    PlannerSettings s = ok;
    change(s);
    return s;
  };
  expectRejected(with([](auto& s) { s.time_limit = 0; }), start, goal, w, "planner.time_limit");
  expectRejected(with([](auto& s) { s.turning_radius = -1; }), start, goal, w,
                 "planner.turning_radius");
  expectRejected(with([](auto& s) { s.reverse_penalty = 0.5; }), start, goal, w,
                 "planner.reverse_penalty");
  expectRejected(with([](auto& s) { s.step = 0; }), start, goal, w, "planner.step");
  expectRejected(with([](auto& s) { s.clearance = -0.1; }), start, goal, w, "planner.clearance");
  expectRejected(with([](auto& s) { s.step = std::numeric_limits<double>::quiet_NaN(); }), start,
                 goal, w, "planner.step");
  expectRejected(ok, config({1.2, 1.4}), goal, w, "start");
  expectRejected(ok, start, config({4.6, 4.8, 0, 0}), w, "goal");
  expectRejected(ok, config({1.2, std::numeric_limits<double>::infinity(), 0}), goal, w, "start");
  PlanningWorld empty = w;
  empty.bounds = Eigen::Vector4d(0, 0, 0, 6);
  expectRejected(ok, start, goal, empty, "world.bounds");
  std::vector<Body> clockwise = {Body(0, {{-0.4, -0.3}, {-0.4, 0.3}, {0.4, 0.3}, {0.4, -0.3}})};
  const PlanResult r = plan(*robot.model, clockwise, w, start, goal, ok);
  EXPECT_EQ(r.status, PlanStatus::InvalidInput);
  EXPECT_NE(r.message.find("bodies[0]"), std::string::npos) << r.message;
}

// Issue 13: a goal [x, y] leaves the heading to the planner. The path ends at the position,
// at one of the 8 evenly spaced headings (the first from start to goal), each model with its
// other coordinates 0; a goal where no heading fits is goal_invalid.
TEST(Planner, AGoalOfTwoNumbersLeavesTheHeadingFree) {
  const auto world = lCorridor();
  for (const Robot& robot : {unicycle(), car(), trailer()}) {
    SCOPED_TRACE(robot.model->name());
    const int n = robot.model->n();
    Vec start = Vec::Zero(n);
    start.head<3>() << (robot.kind == Kind::Trailer ? 2.6 : 1.2), 1.4, 0.0;  // trailer clear
    const Vec2 goal_xy(4.6, 4.8);
    const PlanResult r = plan(*robot.model, robot.bodies, world->world, start, Vec(goal_xy),
                              fastSettings());
    ASSERT_EQ(r.status, PlanStatus::Planned) << r.message;
    const Vec end = r.path.back();
    EXPECT_LT((end.head<2>() - goal_xy).norm(), 1e-6);
    const double first = std::atan2(goal_xy.y() - start[1], goal_xy.x() - start[0]);
    const double eighths = std::remainder(end[2] - first, 2 * kPi) / (kPi / 4);
    EXPECT_NEAR(eighths, std::round(eighths), 1e-6) << "heading " << end[2];
    // The same checks as a plan to that full goal.
    Vec goal = Vec::Zero(n);
    goal.head<3>() << goal_xy.x(), goal_xy.y(), end[2];
    if (robot.kind == Kind::Trailer) goal[3] = end[3];  // not imposed by the planner
    expectValidPlan(robot, world->points.points(), start, goal, fastSettings(), r);
  }
  // Inside the wall: no heading is free.
  const Robot robot = unicycle();
  const PlanResult r = plan(*robot.model, robot.bodies, world->world, config({1.2, 1.4, 0.0}),
                            Vec(Vec2(1.8, 4.0)), fastSettings());
  EXPECT_EQ(r.status, PlanStatus::GoalInvalid);
  EXPECT_NE(r.message.find("no heading is free"), std::string::npos) << r.message;
}

TEST(Planner, GoalEqualToTheStart) {
  const auto world = lCorridor();
  const Robot robot = unicycle();
  const PlanResult r = plan(*robot.model, robot.bodies, world->world, config({1.2, 1.4, 0}),
                            config({1.2, 1.4, 2 * kPi}), fastSettings());
  EXPECT_EQ(r.status, PlanStatus::InvalidInput);
  EXPECT_NE(r.message.find("goal"), std::string::npos) << r.message;
}

TEST(Planner, GoalOutsideTheWorldBounds) {
  const auto world = lCorridor();
  const Robot robot = unicycle();
  const PlanResult r = plan(*robot.model, robot.bodies, world->world, config({1.2, 1.4, 0}),
                            config({7.0, 1.4, 0}), fastSettings());
  EXPECT_EQ(r.status, PlanStatus::GoalInvalid);
  EXPECT_NE(r.message.find("world bounds"), std::string::npos) << r.message;
}

// A real map: the Nav2 depot (30.2 m x 15.35 m, 0.05 m cells), obstacles = the outline of
// its blocking cells, free space = its free cells.
TEST(Planner, UnicycleInTheNav2Depot) {
  const maps::OccupancyMap map =
      io::loadMap(std::string(PATHDEFORM_SHARED_DIR) + "/data/maps/nav2_depot/depot.yaml");
  const ObstaclePoints points(map.boundaryPoints());
  PlanningWorld world;
  world.obstacles = &points;
  world.is_free = [&map](const Vec2& p) { return map.isFree(p); };
  world.bounds = map.bounds();
  const Robot robot = unicycle();
  const Vec start = config({3.0, 3.0, 0.0}), goal = config({26.5, 8.0, kPi / 2});
  const auto settings = fastSettings();
  expectValidPlan(robot, points.points(), start, goal, settings,
                  plan(*robot.model, robot.bodies, world, start, goal, settings));
}

// ---------------------------------------------------------------------------------------
// The planner's own Dubins words (OMPL 1.5.2's DubinsStateSpace asserts on near-degenerate
// inputs, which aborts the process with Debian's libompl).

/// The end of `word` from `from`, integrated independently: every arc turns about the
/// centre of its circle.
SE2Pose integrateWord(const SE2Pose& from, const DubinsWord& word, double r) {
  SE2Pose p = from;
  for (int i = 0; i < 3; ++i) {
    const double l = word.lengths[i];
    if (word.types[i] == DubinsTurn::Straight) {
      p = {p.x + r * l * std::cos(p.theta), p.y + r * l * std::sin(p.theta), p.theta};
      continue;
    }
    const double side = word.types[i] == DubinsTurn::Left ? 1.0 : -1.0;
    const double cx = p.x - side * r * std::sin(p.theta), cy = p.y + side * r * std::cos(p.theta);
    const double th = p.theta + side * l;
    p = {cx + side * r * std::sin(th), cy - side * r * std::cos(th), th};
  }
  return p;
}

/// Centre of the left (side = 1) or right (side = -1) turning circle of a pose.
Vec2 circleCentre(const SE2Pose& p, double side, double r) {
  return {p.x - side * r * std::sin(p.theta), p.y + side * r * std::cos(p.theta)};
}

/// Far (> 1e-3 r) from every boundary between word families: centres of the four circle
/// pairs not at 0, 2 r or 4 r apart (where OMPL 1.5.2 may assert).
bool wellConditioned(const SE2Pose& a, const SE2Pose& b, double r) {
  for (double sa : {1.0, -1.0})
    for (double sb : {1.0, -1.0}) {
      const double D = (circleCentre(a, sa, r) - circleCentre(b, sb, r)).norm() / r;
      for (double boundary : {0.0, 2.0, 4.0})
        if (std::abs(D - boundary) < 1e-3) return false;
    }
  return std::hypot(b.x - a.x, b.y - a.y) > 1e-3 * r;
}

TEST(Dubins, WordsEndAtTheTargetAndAreTheShortest) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> angle(-kPi, kPi), coord(-6.0, 6.0), unit(0.0, 1.0);
  const std::array<double, 8> special_angles = {0.0,     kPi / 2, kPi,         -kPi / 2,
                                                kPi / 4, -kPi,    3 * kPi / 4, 1e-13};
  auto someAngle = [&] {
    return unit(rng) < 0.5 ? special_angles[rng() % special_angles.size()] : angle(rng);
  };
  int checked_ends = 0, compared = 0;
  std::array<int, 6> shortest_count{};  // LSL, RSR, LSR, RSL, RLR, LRL
  for (int i = 0; i < 6000; ++i) {
    const double r = std::array<double, 4>{0.8, 1.0, 0.35, 2.5}[i % 4];
    SE2Pose a{coord(rng), coord(rng), someAngle()}, b;
    bool random_pair = false;
    switch ((i / 4) % 6) {
      case 0:  // identical poses
        b = a;
        break;
      case 1: {  // same heading, collinear, ahead or behind
        const double k = (unit(rng) - 0.5) * 8.0 * r;
        b = {a.x + k * std::cos(a.theta), a.y + k * std::sin(a.theta), a.theta};
        break;
      }
      case 2: {  // exactly 2 r or 4 r apart
        const double D = (rng() % 2 ? 2.0 : 4.0) * r, dir = someAngle();
        b = {a.x + D * std::cos(dir), a.y + D * std::sin(dir), someAngle()};
        break;
      }
      case 3: {  // turning circles coincident, touching (2 r) or 4 r apart
        const double D = std::array<double, 3>{0.0, 2.0, 4.0}[rng() % 3] * r, dir = someAngle();
        const double sa = rng() % 2 ? 1.0 : -1.0, sb = rng() % 2 ? 1.0 : -1.0;
        const Vec2 cb = circleCentre(a, sa, r) + D * Vec2(std::cos(dir), std::sin(dir));
        b.theta = someAngle();
        b.x = cb.x() + sb * r * std::sin(b.theta);
        b.y = cb.y() - sb * r * std::cos(b.theta);
        break;
      }
      case 4: {  // headings differing by pi
        const double d = unit(rng) * 5.0 * r, dir = someAngle();
        b = {a.x + d * std::cos(dir), a.y + d * std::sin(dir), a.theta + kPi};
        break;
      }
      default:  // random
        b = {coord(rng), coord(rng), angle(rng)};
        random_pair = true;
    }
    const DubinsWord w = shortestDubinsWord(a, b, r);
    for (double l : w.lengths) ASSERT_TRUE(std::isfinite(l) && l >= 0.0) << "pair " << i;
    const SE2Pose end = integrateWord(a, w, r);
    ASSERT_LT(std::hypot(end.x - b.x, end.y - b.y), 1e-9 * r) << "pair " << i;
    ASSERT_LT(std::abs(std::remainder(end.theta - b.theta, 2 * kPi)), 1e-9) << "pair " << i;
    ++checked_ends;
    if ((i / 4) % 6 == 0) EXPECT_EQ(w.length(), 0.0) << "identical poses, pair " << i;

    if (!random_pair || !wellConditioned(a, b, r)) continue;
    auto ompl_space = std::make_shared<ompl::base::DubinsStateSpace>(r, false);
    ompl::base::ScopedState<ompl::base::SE2StateSpace> s1(ompl_space), s2(ompl_space);
    s1->setXY(a.x, a.y);
    s1->setYaw(a.theta);
    s2->setXY(b.x, b.y);
    s2->setYaw(b.theta);
    const double ompl_length = ompl_space->distance(s1.get(), s2.get()) / r;
    EXPECT_LE(w.length(), ompl_length + 1e-9) << "pair " << i;
    // The space reports the same distance, and interpolates along the word to its end.
    auto space = std::make_shared<DubinsSpace>(r);
    ompl::base::ScopedState<ompl::base::SE2StateSpace> t1(space), t2(space), mid(space);
    t1 = s1.reals();
    t2 = s2.reals();
    EXPECT_NEAR(space->distance(t1.get(), t2.get()), r * w.length(), 1e-12 * r);
    space->interpolate(t1.get(), t2.get(), 0.999999999999, mid.get());
    EXPECT_LT(std::hypot(mid->getX() - b.x, mid->getY() - b.y), 1e-9 * (1 + r * w.length()));
    ++compared;
    using T = DubinsTurn;
    const std::array<std::array<T, 3>, 6> words = {{{T::Left, T::Straight, T::Left},
                                                    {T::Right, T::Straight, T::Right},
                                                    {T::Left, T::Straight, T::Right},
                                                    {T::Right, T::Straight, T::Left},
                                                    {T::Right, T::Left, T::Right},
                                                    {T::Left, T::Right, T::Left}}};
    for (std::size_t k = 0; k < words.size(); ++k)
      if (w.types == words[k]) ++shortest_count[k];
  }
  EXPECT_EQ(checked_ends, 6000);
  EXPECT_GT(compared, 500);
  // Random pairs in a box of a few radii make every word the shortest sometimes.
  for (std::size_t k = 0; k < shortest_count.size(); ++k)
    EXPECT_GT(shortest_count[k], 0) << "word " << k;
}

// The reproduction: forward-only on the Willow Garage map with a 0.8 m turning radius used to
// abort in OMPL's Dubins words. Any status is fine; the process must survive.
TEST(Planner, TrailerDubinsOnTheWillowMapDoesNotAbort) {
  const maps::OccupancyMap map = io::loadMap(std::string(PATHDEFORM_SHARED_DIR) +
                                               "/data/maps/willow_garage/willow-full-0.05.yaml");
  const ObstaclePoints points(map.boundaryPoints(true));
  PlanningWorld world;
  world.obstacles = &points;
  world.is_free = [&map](const Vec2& p) { return map.isFree(p); };
  world.bounds = map.bounds();
  const Robot robot = trailer();
  const Vec start = config({35.0, 32.0, 3.14159, 0.0}), goal = config({30.0, 25.5, -1.5708, 0.0});
  for (unsigned seed = 1; seed <= 5; ++seed) {
    PlannerSettings settings;
    settings.reverse = false;
    settings.turning_radius = 0.8;
    settings.time_limit = 2.0;
    settings.seed = seed;
    const PlanResult r = plan(*robot.model, robot.bodies, world, start, goal, settings);
    EXPECT_TRUE(r.status == PlanStatus::Planned || r.status == PlanStatus::NoPath)
        << "seed " << seed << ": " << r.message;
    for (const auto& seg : r.segments) EXPECT_GT(seg.inputs[0], 0.0);  // forward only
    std::cout << "  seed " << seed << ": " << to_string(r.status) << ", " << r.message << "\n";
  }
}

}  // namespace
}  // namespace pathdeform::planning

namespace pathdeform::planning {
namespace {

// --- Issue 20: no crash, no hang, no false `planned` -------------------------------------

// A radius below the documented lower bound is refused, naming the field; OMPL's
// Reeds-Shepp code used to abort at 1e-9 m, and at 1e-7 m (and the Dubins curves at 1e-9 m)
// the motion checks ignored the time limit and grew to a gigabyte.
TEST(Planner, TinyTurningRadiiAreRefused) {
  const auto world = lCorridor();
  const Robot robot = unicycle();
  for (const bool reverse : {true, false})
    for (const double rho : {1e-12, 1e-9, 1e-7, 1e-5, 1e-3, 0.0099}) {
      auto settings = fastSettings();
      settings.reverse = reverse;
      settings.turning_radius = rho;
      const PlanResult r = plan(*robot.model, robot.bodies, world->world, config({1.2, 1.4, 0}),
                                config({4.6, 4.8, kPi / 2}), settings);
      EXPECT_EQ(r.status, PlanStatus::InvalidInput) << rho;
      EXPECT_NE(r.message.find("planner.turning_radius: must be at least 0.01 m"),
                std::string::npos)
          << r.message;
    }
  // A full turn per step at most: a coarse step raises the bound.
  auto settings = fastSettings();
  settings.turning_radius = 0.05;
  settings.step = 0.5;  // bound 0.5 / 2 pi = 0.0796 m
  PlanResult r = plan(*robot.model, robot.bodies, world->world, config({1.2, 1.4, 0}),
                      config({4.6, 4.8, kPi / 2}), settings);
  EXPECT_EQ(r.status, PlanStatus::InvalidInput);
  EXPECT_NE(r.message.find("full turn per planner.step"), std::string::npos) << r.message;
  // The world's diagonal in turning radii: 1e5 m across needs at least 0.14 m.
  PlanningWorld huge = world->world;
  huge.bounds = Eigen::Vector4d(0, 0, 1e5, 1e5);
  settings = fastSettings();
  settings.turning_radius = 0.1;
  r = plan(*robot.model, robot.bodies, huge, config({1.2, 1.4, 0}), config({4.6, 4.8, kPi / 2}),
           settings);
  EXPECT_EQ(r.status, PlanStatus::InvalidInput);
  EXPECT_NE(r.message.find("world's diagonal"), std::string::npos) << r.message;
}

// At the smallest radius allowed, with a goal that cannot be reached, every loop (the
// motion checks, the simplifier, the final check) stops at the time limit: the planner
// returns no_path. Not a timing test: the bound below is 60x the budget.
TEST(Planner, SmallestRadiusHonoursTheTimeLimit) {
  const Robot robot = unicycle();
  const auto world = walledWorld(8, 4,
                                 {box(5.0, 1.0, 7.0, 1.1), box(5.0, 2.9, 7.0, 3.0),
                                  box(5.0, 1.1, 5.1, 2.9), box(6.9, 1.1, 7.0, 2.9)});
  for (const bool reverse : {true, false}) {
    auto settings = fastSettings();
    settings.time_limit = 0.5;
    settings.reverse = reverse;
    settings.turning_radius = kMinTurningRadius;
    const auto t0 = std::chrono::steady_clock::now();
    const PlanResult r = plan(*robot.model, robot.bodies, world->world, config({1.5, 2.0, 0}),
                              config({6.0, 2.0, 0}), settings);
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.status, PlanStatus::NoPath) << r.message;
    EXPECT_LT(elapsed, 30.0);
  }
}

// At the smallest radius a reachable goal is planned, and the plan holds.
TEST(Planner, SmallestRadiusPlans) {
  const auto world = lCorridor();
  const Robot robot = unicycle();
  auto settings = fastSettings();
  settings.turning_radius = kMinTurningRadius;
  const Vec start = config({1.2, 1.4, 0.0}), goal = config({4.6, 4.8, kPi / 2});
  const PlanResult r = plan(*robot.model, robot.bodies, world->world, start, goal, settings);
  expectValidPlan(robot, world->points.points(), start, goal, settings, r);
}

// The car's default turning radius is its own minimum, and a plan with it succeeds.
TEST(Planner, CarDefaultTurningRadiusIsItsMinimumAndPlans) {
  const Robot robot = car();
  EXPECT_NEAR(defaultTurningRadius(*robot.model), 0.3302 / std::tan(0.4189), 1e-15);
  // The F1TENTH defaults (0.3302 m, 0.4189 rad): 0.742 m (not 0.919 m as issue 20 says).
  EXPECT_NEAR(defaultTurningRadius(Car()), 0.7416, 1e-4);
  EXPECT_EQ(defaultTurningRadius(Unicycle()), 0.8);
  EXPECT_EQ(defaultTurningRadius(Trailer()), 0.8);
  const auto world = walledWorld(8, 6, {});
  auto settings = fastSettings();
  settings.turning_radius = defaultTurningRadius(*robot.model);
  const Vec start = config({1.5, 1.5, 0, 0}), goal = config({6.0, 4.0, kPi / 2, 0});
  const PlanResult r = plan(*robot.model, robot.bodies, world->world, start, goal, settings);
  expectValidPlan(robot, world->points.points(), start, goal, settings, r);
}

/// Whether any placed footprint overlaps any wall along `path` resampled `refine` times
/// finer (the test's own trigonometry and polygon tests).
bool crossesAWall(const Robot& robot, const std::vector<Polygon>& walls, const Path& path,
                  int refine) {
  const Path fine = path.resampled(refine * path.cells());
  for (int j = 0; j < fine.sampleCount(); ++j) {
    const Vec q = fine.sample(j);
    for (const Body& body : robot.bodies) {
      if (body.frame != 0) continue;
      const double c = std::cos(q[2]), s = std::sin(q[2]);
      Polygon placed;
      for (const Vec2& v : body.polygon)
        placed.emplace_back(q[0] + c * v.x() - s * v.y(), q[1] + s * v.x() + c * v.y());
      for (const Polygon& wall : walls) {
        for (const Vec2& v : placed)
          if (pointInPolygon(wall, v)) return true;
        for (const Vec2& v : wall)
          if (pointInPolygon(placed, v)) return true;
      }
    }
  }
  return false;
}

// A 5 cm wall across the room with a gap at its top and a step far larger than the robot:
// the curve goes through the gap, but the chords between coarse samples may cut the wall's
// tip (before this check followed the motion between samples, seed 4 with Reeds-Shepp gave
// such a `planned`). The final check follows the motion the deformation and the checker
// see, so a `planned` path never crosses the wall, checked 256x finer than its samples.
TEST(Planner, ThinWallAndCoarseStepNeverGivePlannedThroughIt) {
  const std::vector<Polygon> thin = {box(2.975, 0.2, 3.025, 3.0)};
  const auto world = walledWorld(6, 4, thin);
  const Robot small{
      Kind::Unicycle, std::make_unique<Unicycle>(), {Body(0, box(-0.05, -0.05, 0.05, 0.05))}};
  int planned = 0;
  for (const bool reverse : {true, false})
    for (unsigned seed = 1; seed <= 10; ++seed) {
      auto settings = fastSettings();
      settings.time_limit = 1.0;
      settings.reverse = reverse;
      settings.seed = seed;
      settings.step = 0.6;
      settings.turning_radius = 0.5;
      settings.clearance = 0.01;
      const PlanResult r = plan(*small.model, small.bodies, world->world, config({1.5, 2.0, 0}),
                                config({4.5, 2.0, 0}), settings);
      EXPECT_TRUE(r.status == PlanStatus::Planned || r.status == PlanStatus::NoPath) << r.message;
      if (r.status != PlanStatus::Planned) continue;
      ++planned;
      EXPECT_FALSE(crossesAWall(small, thin, r.path, 256)) << "seed " << seed;
    }
  EXPECT_GT(planned, 0);
}

// A known polygon counts as a whole: a robot in the middle of a 20 m square (its boundary
// points 10 m away) is in collision, at the start or the goal, and a path never enters one.
TEST(Planner, InsideAKnownPolygonIsACollision) {
  const Robot robot = unicycle();
  const Polygon square = box(-10, -10, 10, 10);
  const ObstaclePoints points(sampleBoundary(square, 0.05));
  PlanningWorld world;
  world.obstacles = &points;
  world.polygons = {square};
  world.bounds = Eigen::Vector4d(-15, -15, 15, 15);
  const auto settings = fastSettings();
  PlanResult r =
      plan(*robot.model, robot.bodies, world, config({0, 0, 0}), config({12.5, 0, 0}), settings);
  EXPECT_EQ(r.status, PlanStatus::StartInvalid);
  EXPECT_NE(r.message.find("obstacles.polygons[0]"), std::string::npos) << r.message;
  r = plan(*robot.model, robot.bodies, world, config({12.5, 0, kPi / 2}), config({1, 2, 0}),
           settings);
  EXPECT_EQ(r.status, PlanStatus::GoalInvalid);
  EXPECT_NE(r.message.find("obstacles.polygons[0]"), std::string::npos) << r.message;

  // Polygons alone (no boundary points, no free-space predicate): the path goes around.
  const Polygon block = box(2.0, -3.0, 3.0, 3.0);
  PlanningWorld only;
  only.polygons = {block};
  only.bounds = Eigen::Vector4d(-1, -6, 6, 6);
  const PlanResult p =
      plan(*robot.model, robot.bodies, only, config({0.5, 0, 0}), config({4.5, 0, 0}), settings);
  ASSERT_EQ(p.status, PlanStatus::Planned) << p.message;
  EXPECT_FALSE(crossesAWall(robot, {block}, p.path, 64));
  EXPECT_GE(p.min_clearance, settings.clearance);
}

}  // namespace
}  // namespace pathdeform::planning

// --- Issue 12: planning prefers forward motion ----------------------------------------------

namespace pathdeform::planning {
namespace {

/// The end of `curve` from `p`, integrated independently of the planner's own closed forms:
/// an arc turns about the centre of its circle, a straight adds its vector, a turn on the spot
/// adds its angle.
SE2Pose integrateCurve(SE2Pose p, const Curve& curve) {
  for (const Piece& piece : curve) {
    if (piece.kappa == 0.0) {
      p.x += piece.length * std::cos(p.theta);
      p.y += piece.length * std::sin(p.theta);
    } else {
      const double r = 1.0 / piece.kappa;  // signed: left > 0
      const double cx = p.x - r * std::sin(p.theta), cy = p.y + r * std::cos(p.theta);
      p.theta += piece.length * piece.kappa;
      p.x = cx + r * std::sin(p.theta);
      p.y = cy - r * std::cos(p.theta);
    }
    p.theta += piece.turn;
  }
  return p;
}

double poseError(const SE2Pose& a, const SE2Pose& b) {
  return std::max(std::hypot(a.x - b.x, a.y - b.y),
                  std::abs(std::remainder(a.theta - b.theta, 2 * kPi)));
}

double curveLength(const Curve& c) {
  double l = 0.0;
  for (const Piece& p : c) l += std::abs(p.length);
  return l;
}

// Every Reeds-Shepp word the planner's shortcut may use ends at the target, and the shortest
// of them is OMPL's Reeds-Shepp distance: none of the 48 is missing where it is the shortest.
TEST(Steering, ReedsSheppWordsEndAtTheTargetAndIncludeTheShortest) {
  std::mt19937_64 rng(20241212);
  std::uniform_real_distribution<double> angle(-kPi, kPi), coord(-5.0, 5.0);
  int words = 0;
  for (int i = 0; i < 3000; ++i) {
    const double r = std::array<double, 3>{0.5, 0.8, 2.0}[i % 3];
    const SE2Pose a{coord(rng), coord(rng), angle(rng)}, b{coord(rng), coord(rng), angle(rng)};
    const std::vector<Curve> curves = reedsSheppCurves(a, b, r);
    ASSERT_FALSE(curves.empty()) << "pair " << i;
    double shortest = std::numeric_limits<double>::infinity();
    for (const Curve& c : curves) {
      EXPECT_LT(poseError(integrateCurve(a, c), b), 1e-8) << "pair " << i;
      for (const Piece& p : c)
        EXPECT_TRUE(p.turn == 0.0 &&
                    (p.kappa == 0.0 || std::abs(std::abs(p.kappa) * r - 1.0) < 1e-12));
      shortest = std::min(shortest, curveLength(c));
    }
    words += static_cast<int>(curves.size());
    auto space = std::make_shared<ompl::base::ReedsSheppStateSpace>(r);
    ompl::base::ScopedState<ompl::base::SE2StateSpace> s1(space), s2(space);
    s1->setXY(a.x, a.y);
    s1->setYaw(a.theta);
    s2->setXY(b.x, b.y);
    s2->setYaw(b.theta);
    EXPECT_NEAR(shortest, space->distance(s1.get(), s2.get()), 1e-9 * (1 + shortest))
        << "pair " << i;
  }
  std::cout << "  " << words / 3000.0 << " Reeds-Shepp words per pair on average\n";
}

TEST(Steering, TurnDriveTurnAndBackwardDubinsEndAtTheTarget) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-kPi, kPi), coord(-5.0, 5.0);
  for (int i = 0; i < 2000; ++i) {
    const SE2Pose a{coord(rng), coord(rng), angle(rng)}, b{coord(rng), coord(rng), angle(rng)};
    for (const bool backward : {false, true}) {
      const Curve c = turnDriveTurn(a, b, backward);
      EXPECT_LT(poseError(integrateCurve(a, c), b), 1e-12) << "pair " << i;
      for (const Piece& p : c) {
        EXPECT_TRUE(p.length == 0.0 ? std::abs(p.turn) <= kPi : p.turn == 0.0 && p.kappa == 0.0);
        EXPECT_TRUE(backward ? p.length <= 0.0 : p.length >= 0.0);
      }
    }
    // The least-turning curve is the same motion both ways: a symmetric distance.
    EXPECT_NEAR(sweep(leastTurningTurnDriveTurn(a, b), 0.3),
                sweep(leastTurningTurnDriveTurn(b, a), 0.3), 1e-12);
    const Curve back = dubinsBackward(a, b, 0.8);
    EXPECT_LT(poseError(integrateCurve(a, back), b), 1e-8) << "pair " << i;
    for (const Piece& p : back) EXPECT_LE(p.length, 0.0);
  }
  // The same position: a pure turn on the spot.
  const Curve spin = turnDriveTurn({1, 2, 0.5}, {1, 2, -2.0}, false);
  ASSERT_EQ(spin.size(), 1u);
  EXPECT_EQ(spin[0].length, 0.0);
  EXPECT_NEAR(spin[0].turn, -2.5, 1e-15);
}

/// A square room [0, 10]^2 with three boxes, for a disc robot of radius 0.3 m: the test's own
/// geometry (distance from a point to a box).
bool discRoomFree(double x, double y) {
  constexpr double kRadius = 0.3;
  if (x < kRadius || y < kRadius || x > 10 - kRadius || y > 10 - kRadius) return false;
  const std::array<std::array<double, 4>, 3> boxes = {
      {{3.0, 0.0, 4.0, 6.0}, {6.0, 4.0, 7.0, 10.0}, {1.0, 7.5, 4.5, 8.0}}};
  for (const auto& b : boxes) {
    const double dx = std::max({b[0] - x, 0.0, x - b[2]}), dy = std::max({b[1] - y, 0.0, y - b[3]});
    if (std::hypot(dx, dy) < kRadius) return false;
  }
  return true;
}

/// Poses every `ds` metres (and `dtheta` rad of turn on the spot) along a curve, integrated by
/// the test's own arc formulas in small steps.
std::vector<SE2Pose> denseSamples(SE2Pose p, const Curve& curve, double ds) {
  std::vector<SE2Pose> out{p};
  for (const Piece& piece : curve) {
    const int n = std::max(
        1, static_cast<int>(std::ceil((std::abs(piece.length) + std::abs(piece.turn)) / ds)));
    const Piece step{piece.length / n, piece.kappa, piece.turn / n};
    for (int i = 0; i < n; ++i) out.push_back(p = integrateCurve(p, {step}));
  }
  return out;
}

// The shortcut pass on random routes of random Reeds-Shepp words (often long and reversing):
// the cost never increases, the end stays where it was, every pose of the result stays free
// (checked 5 mm apart with the test's own integration), and the same seed gives the same route.
TEST(Shortcut, NeverIncreasesTheCostAndStaysCollisionFree) {
  const PoseTest free = [](const SE2Pose& p) { return discRoomFree(p.x, p.y); };
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> coord(0.3, 9.7), angle(-kPi, kPi);
  auto freePose = [&] {
    for (;;) {
      const SE2Pose p{coord(rng), coord(rng), angle(rng)};
      if (free(p)) return p;
    }
  };
  double before_total = 0.0, after_total = 0.0;
  int cusps_before = 0, cusps_after = 0;
  auto cusps = [](const Curve& c) {
    int n = 0, dir = 0;
    for (const Piece& p : c) {
      if (p.length == 0.0) continue;
      const int d = p.length > 0 ? 1 : -1;
      if (dir != 0 && d != dir) ++n;
      dir = d;
    }
    return n;
  };
  for (int route_index = 0; route_index < 60; ++route_index) {
    ShortcutOptions options;
    options.radius = route_index % 3 == 2 ? 0.0 : 0.8;
    options.reverse_penalty = route_index % 2 ? 2.0 : 1.0;
    options.reach = 0.3;
    options.resolution = 0.01;
    options.seed = static_cast<std::uint64_t>(route_index);
    // 3 to 7 free poses joined by valid curves picked at random among the candidates.
    Route route{freePose(), {}};
    SE2Pose at = route.start;
    const int legs = 3 + route_index % 5;
    for (int leg = 0; leg < legs; ++leg) {
      for (int tries = 0; tries < 200; ++tries) {
        const SE2Pose next = freePose();
        if (std::hypot(next.x - at.x, next.y - at.y) > 4.0) continue;
        std::vector<Curve> cands = candidateCurves(at, next, options);
        const Curve& c = cands[rng() % cands.size()];
        if (!curveValid(at, c, options.reach, options.resolution, free,
                        std::chrono::steady_clock::time_point::max()))
          continue;
        route.pieces.insert(route.pieces.end(), c.begin(), c.end());
        at = next;
        break;
      }
    }
    const ShortcutResult a = shortcut(route, options, free);
    const double before = cost(route.pieces, options.reverse_penalty);
    const double after = cost(a.route.pieces, options.reverse_penalty);
    EXPECT_LE(after, before + 1e-9) << "route " << route_index;
    EXPECT_FALSE(a.timed_out);
    EXPECT_LT(poseError(integrateCurve(route.start, a.route.pieces),
                        integrateCurve(route.start, route.pieces)),
              1e-6)
        << "route " << route_index;
    for (const SE2Pose& p : denseSamples(a.route.start, a.route.pieces, 0.005))
      ASSERT_TRUE(free(p)) << "route " << route_index << " at (" << p.x << ", " << p.y << ")";
    const ShortcutResult b = shortcut(route, options, free);
    ASSERT_EQ(a.route.pieces.size(), b.route.pieces.size());
    for (std::size_t i = 0; i < a.route.pieces.size(); ++i) {
      EXPECT_EQ(a.route.pieces[i].length, b.route.pieces[i].length);
      EXPECT_EQ(a.route.pieces[i].kappa, b.route.pieces[i].kappa);
      EXPECT_EQ(a.route.pieces[i].turn, b.route.pieces[i].turn);
    }
    before_total += before;
    after_total += after;
    cusps_before += cusps(route.pieces);
    cusps_after += cusps(a.route.pieces);
  }
  std::cout << "  60 routes: cost " << before_total << " -> " << after_total << " m, cusps "
            << cusps_before << " -> " << cusps_after << "\n";
  EXPECT_LT(after_total, 0.8 * before_total);
  EXPECT_LT(cusps_after, cusps_before);
}

/// A shared real map as the app plans on it: boundary points of the blocking cells, free
/// cells, the map's bounds and the points' extent (half a cell's diagonal).
struct MapWorld {
  maps::OccupancyMap map;
  ObstaclePoints points;
  PlanningWorld world;
  std::vector<int> reachable;  ///< cells of the largest connected region 0.3 m from any wall

  explicit MapWorld(const std::string& file)
      : map(io::loadMap(std::string(PATHDEFORM_SHARED_DIR) + "/data/maps/" + file)),
        points(map.boundaryPoints(true)) {
    world.obstacles = &points;
    world.is_free = [this](const Vec2& p) { return map.isFree(p); };
    world.bounds = map.bounds();
    world.point_extent = map.resolution() * std::sqrt(0.5);
    // Cells farther than 0.3 m (a square of cells) from every non-free cell, and the largest
    // 4-connected region of them: start and goal drawn there can usually be joined.
    const int W = map.width(), H = map.height();
    const int r = static_cast<int>(std::ceil(0.3 / map.resolution()));
    std::vector<char> open(static_cast<std::size_t>(W) * H, 0);
    std::vector<int> blocked_before(static_cast<std::size_t>(W + 1) * (H + 1),
                                    0);  // 2-D prefix sums
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        blocked_before[(y + 1) * (W + 1) + x + 1] =
            (map.at(x, y) != maps::Cell::Free) + blocked_before[y * (W + 1) + x + 1] +
            blocked_before[(y + 1) * (W + 1) + x] - blocked_before[y * (W + 1) + x];
    for (int y = r; y < H - r; ++y)
      for (int x = r; x < W - r; ++x) {
        const int x0 = x - r, y0 = y - r, x1 = x + r + 1, y1 = y + r + 1;
        open[y * W + x] = blocked_before[y1 * (W + 1) + x1] - blocked_before[y0 * (W + 1) + x1] -
                              blocked_before[y1 * (W + 1) + x0] +
                              blocked_before[y0 * (W + 1) + x0] ==
                          0;
      }
    std::vector<int> label(open.size(), -1);
    for (std::size_t seed = 0; seed < open.size(); ++seed) {
      if (!open[seed] || label[seed] >= 0) continue;
      std::vector<int> region{static_cast<int>(seed)};
      label[seed] = static_cast<int>(seed);
      for (std::size_t k = 0; k < region.size(); ++k) {
        const int c = region[k], cx = c % W, cy = c / W;
        for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
          const int nx = cx + dx, ny = cy + dy;
          if (nx < 0 || ny < 0 || nx >= W || ny >= H) continue;
          const int nb = ny * W + nx;
          if (open[nb] && label[nb] < 0) {
            label[nb] = static_cast<int>(seed);
            region.push_back(nb);
          }
        }
      }
      if (region.size() > reachable.size()) reachable = std::move(region);
    }
  }
  MapWorld(const MapWorld&) = delete;
  MapWorld& operator=(const MapWorld&) = delete;

  /// A pose of the reachable region with a random heading, at most `max_distance` from
  /// `near` when given, whose footprint keeps the clearance.
  Vec randomPose(std::mt19937_64& rng, const Robot& robot, const Vec* near,
                 double max_distance) const {
    const ObstaclePotential potential(*robot.model, robot.bodies, PotentialShape{},
                                      InsideMode::Penetration);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    for (;;) {
      const int c = reachable[rng() % reachable.size()];
      const Vec2 p = map.cellCentre(c % map.width(), c / map.width());
      Vec q = Vec::Zero(robot.model->n());
      q[0] = p.x();
      q[1] = p.y();
      q[2] = angle(rng);
      if (near && (q.head<2>() - near->head<2>()).norm() > max_distance) continue;
      const double need = std::max(0.05, world.point_extent) + 0.02;
      if (potential.clearance(points, q, need) >= need) return q;
    }
  }
};

Robot jackal() {
  return {
      Kind::Unicycle, std::make_unique<Unicycle>(), {Body(0, box(-0.254, -0.215, 0.254, 0.215))}};
}

/// The motion stats reported with a plan are pathMotion of its path, field by field.
void expectMotionOfThePath(const Robot& robot, const PlanResult& r) {
  const PathMotion m = pathMotion(*robot.model, r.path);
  EXPECT_EQ(r.motion.length, m.length);
  EXPECT_EQ(r.motion.reversed_length, m.reversed_length);
  EXPECT_EQ(r.motion.cusps, m.cusps);
  EXPECT_EQ(r.motion.turns_in_place, m.turns_in_place);
  EXPECT_EQ(r.motion.max_curvature, m.max_curvature);
}

/// Admissible to round-off and at the goal (the cheap parts of expectValidPlan).
void expectAdmissibleToTheGoal(const Robot& robot, const Vec& start, const Vec& goal,
                               const PlannerSettings& settings, const PlanResult& r) {
  Mat u;
  recoverInputs(*robot.model, r.path, u);
  EXPECT_LT(u.bottomRows(robot.model->n() - robot.model->k()).cwiseAbs().maxCoeff(), 1e-9);
  // The segments integrate to the path on its own grid (the end correction may leave it a
  // cell finer than settings.step would give).
  EXPECT_LE(r.path.step(), settings.step * (1 + 1e-12));
  const Path again = integrateInputs(*robot.model, start, r.segments, r.path.step());
  ASSERT_EQ(again.sampleCount(), r.path.sampleCount());
  EXPECT_LT((again.samples() - r.path.samples()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((r.path.back().head<2>() - goal.head<2>()).norm(), 1e-6);
  EXPECT_LT(std::abs(std::remainder(r.path.back()[2] - goal[2], 2 * kPi)), 1e-9);
  EXPECT_GE(r.min_clearance, settings.clearance);
}

// Random start and goal poses with random headings on the MIT Stata basement (unicycle) and
// the Nav2 depot (car): with reverse_penalty 2 the planner drives far less in reverse than with
// 1 (the shortest paths), and what it reports is pathMotion of what it returns.
TEST(Planner, ReversePenaltyReducesReversingOnRealMaps) {
  struct Case {
    const char* map;
    Robot robot;
    double radius;
    int pairs;
  };
  std::vector<Case> cases;
  cases.push_back({"f1tenth_stata_basement/stata_basement.yaml", jackal(), 0.8, 8});
  cases.push_back({"nav2_depot/depot.yaml", car(), defaultTurningRadius(Car(0.3302, 0.4189)), 8});
  for (const Case& c : cases) {
    const MapWorld m(c.map);
    std::mt19937_64 rng(1234);
    double reversed[2] = {0, 0}, length[2] = {0, 0};
    int planned = 0;
    for (int i = 0; i < c.pairs; ++i) {
      const Vec start = m.randomPose(rng, c.robot, nullptr, 0);
      const Vec goal = m.randomPose(rng, c.robot, &start, 15.0);
      PlanResult r[2];
      for (int k = 0; k < 2; ++k) {
        PlannerSettings settings;
        settings.time_limit = 20.0;
        settings.turning_radius = c.radius;
        settings.reverse_penalty = k == 0 ? 1.0 : 2.0;
        settings.seed = static_cast<unsigned>(i + 1);
        r[k] = plan(*c.robot.model, c.robot.bodies, m.world, start, goal, settings);
        if (r[k].status != PlanStatus::Planned) continue;
        expectMotionOfThePath(c.robot, r[k]);
        expectAdmissibleToTheGoal(c.robot, start, goal, settings, r[k]);
        // The returned path is the cheapest in the planner's own cost.
        EXPECT_NE(r[k].message.find("the cheapest of"), std::string::npos) << r[k].message;
      }
      if (r[0].status != PlanStatus::Planned || r[1].status != PlanStatus::Planned) continue;
      ++planned;
      for (int k = 0; k < 2; ++k) {
        reversed[k] += r[k].motion.reversed_length;
        length[k] += r[k].motion.length;
      }
    }
    std::cout << "  " << c.map << ", " << c.robot.model->name() << ": " << planned << " of "
              << c.pairs << " pairs; reversed " << reversed[0] << " of " << length[0]
              << " m with penalty 1, " << reversed[1] << " of " << length[1] << " m with 2\n";
    EXPECT_GE(planned, c.pairs - 2);
    EXPECT_LT(reversed[1], 0.3 * reversed[0]) << c.map;
    EXPECT_LT(length[1], 1.3 * length[0]) << c.map;
  }
}

// PlanningWorld::may_reverse, as the reactive controller's replans set it (no reversing near
// the robot except into observed space): random pairs on the Stata basement (unicycle) and the
// Nav2 depot (car), no reversing allowed within 3 m of the start. Without the restriction the
// cheapest paths back up there in some pairs; with it, no returned path backs up there,
// checked independently on every cell, and nearly every pair still plans.
TEST(Planner, MayReverseKeepsReversingOutOfForbiddenSpace) {
  struct Case {
    const char* map;
    Robot robot;
    double radius;
  };
  std::vector<Case> cases;
  cases.push_back({"f1tenth_stata_basement/stata_basement.yaml", jackal(), 0.8});
  cases.push_back({"nav2_depot/depot.yaml", car(), defaultTurningRadius(Car(0.3302, 0.4189))});
  constexpr int kPairs = 8;
  constexpr double kNear = 3.0;
  for (Case& c : cases) {
    MapWorld m(c.map);
    std::mt19937_64 rng(4321);
    int planned = 0, reversed_near_without = 0;
    for (int i = 0; i < kPairs; ++i) {
      const Vec start = m.randomPose(rng, c.robot, nullptr, 0);
      const Vec goal = m.randomPose(rng, c.robot, &start, 10.0);
      const auto near = [&start](ConstVecRef q) {
        return (q.head<2>() - start.head<2>()).norm() <= kNear;
      };
      // Cells that drive backwards within kNear of the start.
      const auto reversingNear = [&](const Path& path) {
        int count = 0;
        for (int j = 0; j < path.cells(); ++j) {
          const Vec a = path.sample(j), b = path.sample(j + 1);
          const Vec2 d = b.head<2>() - a.head<2>();
          const double h = 0.5 * (a[2] + b[2]);
          const bool back = d.dot(Vec2(std::cos(h), std::sin(h))) < -1e-9;
          if (back && (near(a) || near(b))) ++count;
        }
        return count;
      };
      PlannerSettings settings;
      settings.time_limit = 20.0;
      settings.iterations = 40000;  // a work budget: the same pairs plan on any machine
      settings.turning_radius = c.radius;
      settings.seed = static_cast<unsigned>(i + 1);
      m.world.may_reverse = {};
      const PlanResult free = plan(*c.robot.model, c.robot.bodies, m.world, start, goal, settings);
      if (free.status == PlanStatus::Planned && reversingNear(free.path) > 0)
        ++reversed_near_without;
      m.world.may_reverse = [&near](ConstVecRef q) { return !near(q); };
      const PlanResult r = plan(*c.robot.model, c.robot.bodies, m.world, start, goal, settings);
      m.world.may_reverse = {};
      if (r.status != PlanStatus::Planned) continue;
      ++planned;
      expectAdmissibleToTheGoal(c.robot, start, goal, settings, r);
      EXPECT_EQ(reversingNear(r.path), 0) << c.map << " pair " << i << ": " << r.message;
    }
    std::cout << "  " << c.map << ", " << c.robot.model->name() << ": " << planned << " of "
              << kPairs << " planned with no reversing within " << kNear << " m of the start; "
              << reversed_near_without << " reversed there without the restriction\n";
    EXPECT_GE(planned, kPairs - 2) << c.map;
    EXPECT_GE(reversed_near_without, 1) << c.map << ": the pairs do not test the restriction";
  }
}

// A unicycle with turning radius 0 turns on the spot: turn, drive, turn, never backwards when
// forwards is possible, every segment a pure turn (0, +-w) or a straight (+-v, 0) over whole
// cells (v, w <= 1), exactly admissible and checked independently (expectValidPlan).
TEST(Planner, UnicycleWithRadiusZeroTurnsOnTheSpot) {
  const auto world = walledWorld(8, 6, {box(3.8, 0.2, 4.2, 3.5)});
  const Robot robot = unicycle();
  auto settings = fastSettings();
  settings.turning_radius = 0.0;
  for (const auto& [start, goal] :
       {std::pair{config({1.5, 1.5, 0.0}), config({6.5, 1.5, kPi})},
        std::pair{config({1.5, 1.5, kPi}), config({6.5, 1.5, 0.0})},
        std::pair{config({1.5, 4.5, -kPi / 2}), config({1.5, 1.5, 0.3})}}) {
    const PlanResult r = plan(*robot.model, robot.bodies, world->world, start, goal, settings);
    expectValidPlan(robot, world->points.points(), start, goal, settings, r);
    if (HasFatalFailure()) return;
    expectMotionOfThePath(robot, r);
    EXPECT_GE(r.motion.turns_in_place, 1);
    EXPECT_EQ(r.motion.cusps, 0) << r.message;
    EXPECT_EQ(r.motion.reversed_length, 0.0) << r.message;
    for (const auto& seg : r.segments) {
      EXPECT_TRUE((seg.inputs[0] == 0.0 && seg.inputs[1] != 0.0) ||
                  (seg.inputs[0] != 0.0 && seg.inputs[1] == 0.0))
          << seg.inputs.transpose();
      EXPECT_LE(seg.inputs.cwiseAbs().maxCoeff(), 1.0 + 1e-9);
      const double cells = seg.length / r.path.step();
      EXPECT_NEAR(cells, std::round(cells), 1e-9);
    }
  }
  // Forward only (Dubins' counterpart): never backwards at all.
  settings.reverse = false;
  const Vec start = config({1.5, 1.5, kPi}), goal = config({6.5, 4.5, 0.0});
  const PlanResult r = plan(*robot.model, robot.bodies, world->world, start, goal, settings);
  expectValidPlan(robot, world->points.points(), start, goal, settings, r);
  for (const auto& seg : r.segments) EXPECT_GE(seg.inputs[0], 0.0);
}

// On a real map with random poses and headings: radius-0 paths drive forwards, with no cusp.
TEST(Planner, UnicycleWithRadiusZeroOnARealMap) {
  const MapWorld m("nav2_depot/depot.yaml");
  const Robot robot = jackal();
  std::mt19937_64 rng(4321);
  double length = 0.0, reversed = 0.0;
  int cusps = 0, turns = 0, planned = 0;
  for (int i = 0; i < 8; ++i) {
    const Vec start = m.randomPose(rng, robot, nullptr, 0);
    const Vec goal = m.randomPose(rng, robot, &start, 15.0);
    PlannerSettings settings;
    settings.time_limit = 20.0;
    settings.turning_radius = 0.0;
    settings.seed = static_cast<unsigned>(i + 1);
    const PlanResult r = plan(*robot.model, robot.bodies, m.world, start, goal, settings);
    if (r.status != PlanStatus::Planned) continue;
    ++planned;
    expectMotionOfThePath(robot, r);
    expectAdmissibleToTheGoal(robot, start, goal, settings, r);
    length += r.motion.length;
    reversed += r.motion.reversed_length;
    cusps += r.motion.cusps;
    turns += r.motion.turns_in_place;
  }
  std::cout << "  " << planned << " plans: " << length << " m, " << reversed << " m reversed, "
            << cusps << " cusps, " << turns << " turns on the spot\n";
  EXPECT_EQ(planned, 8);
  EXPECT_LT(reversed, 0.01 * length);
  EXPECT_LE(cusps, 1);
  EXPECT_GE(turns, planned);
}

TEST(Planner, RadiusZeroIsForTheUnicycleOnly) {
  const auto world = wallWithGap(12, 7, 6.0, 2.5, 4.5);
  auto settings = fastSettings();
  settings.turning_radius = 0.0;
  for (int k = 0; k < 2; ++k) {
    const Robot robot = k == 0 ? car() : trailer();
    const PlanResult r = plan(*robot.model, robot.bodies, world->world, config({3, 2, 0, 0}),
                              config({10, 5, 0, 0}), settings);
    EXPECT_EQ(r.status, PlanStatus::InvalidInput);
    EXPECT_NE(
        r.message.find("planner.turning_radius: 0 (turning on the spot) is for the unicycle only"),
        std::string::npos)
        << r.message;
  }
}

// The same seed and settings give the same path on a real map, for every kind of curve (the
// attempts, their shortcut passes and the choice between them are deterministic).
TEST(Planner, SameSeedSamePathOnARealMap) {
  const MapWorld m("nav2_depot/depot.yaml");
  std::mt19937_64 rng(77);
  for (int k = 0; k < 3; ++k) {
    const Robot robot = k == 2 ? car() : jackal();
    const Vec start = m.randomPose(rng, robot, nullptr, 0);
    const Vec goal = m.randomPose(rng, robot, &start, 15.0);
    PlannerSettings settings;
    settings.time_limit = 20.0;
    settings.turning_radius = k == 0 ? 0.0 : k == 1 ? 0.8 : defaultTurningRadius(*robot.model);
    settings.seed = 3;
    const PlanResult a = plan(*robot.model, robot.bodies, m.world, start, goal, settings);
    const PlanResult b = plan(*robot.model, robot.bodies, m.world, start, goal, settings);
    ASSERT_EQ(a.status, PlanStatus::Planned) << a.message;
    ASSERT_EQ(b.status, PlanStatus::Planned) << b.message;
    ASSERT_EQ(a.path.sampleCount(), b.path.sampleCount());
    EXPECT_TRUE(a.path.samples() == b.path.samples()) << "case " << k;
    ASSERT_EQ(a.segments.size(), b.segments.size());
    for (std::size_t i = 0; i < a.segments.size(); ++i) {
      EXPECT_EQ(a.segments[i].length, b.segments[i].length);
      EXPECT_TRUE(a.segments[i].inputs == b.segments[i].inputs);
    }
  }
}

}  // namespace
}  // namespace pathdeform::planning
