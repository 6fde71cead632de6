// Closed-loop runs of the reactive navigation (issue 3): the robot follows its path while a
// simulated laser finds unmapped obstacles; the executed trajectory is checked against the
// true obstacles with the full footprints.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pathdeform/sim/simulation.hpp"
#include "test_support.hpp"

namespace pathdeform::sim {
namespace {

using test::box;

std::vector<Vec2> sampled(const std::vector<Polygon>& polys) {
  std::vector<Vec2> out;
  for (const Polygon& p : polys)
    for (const Vec2& v : sampleBoundary(p, 0.05)) out.push_back(v);
  return out;
}

std::vector<Body> hilare() {
  return {Body(0, box(-0.4, -0.3, 0.4, 0.3)), Body(1, box(-1.3, -0.35, -0.2, 0.35))};
}

// Hilare 2 + trailer down a 2.4 m corridor (the walls are on the map) with two pieces of
// furniture that are not (the paper's Fig. 7 in spirit).
SimulationInput corridor() {
  SimulationInput in;
  in.model = std::make_shared<Trailer>(0.65, 0.90);
  in.bodies = hilare();
  const std::vector<Polygon> walls = {box(-3, 1.2, 16, 1.4), box(-3, -1.4, 16, -1.2)};
  std::vector<Polygon> truth = walls;
  truth.push_back(box(3.0, 0.1, 3.5, 0.6));
  truth.push_back(box(7.5, -0.6, 8.0, -0.1));
  in.world = World(truth);
  in.static_points = sampled(walls);
  in.planned = integrateInputs(*in.model, Vec::Zero(4), {{Vec2(1.0, 0.0), 12.0}}, 0.04);
  in.lasers[0].mount = Pose2{Vec2(0.4, 0.0), 0.0};
  in.lasers[0].range = 6.0;
  in.simulation.timeout = 90.0;
  return in;
}

void expectSafeArrival(const Trace& tr, const SimulationInput& in) {
  EXPECT_EQ(tr.status, SimStatus::GoalReached) << to_string(tr.status) << ": " << tr.message;
  EXPECT_GT(tr.min_clearance, in.deformation.clearance) << "executed trajectory too close";
  EXPECT_LE(tr.max_abs_bound_ratio, 1.0);
  EXPECT_GT(tr.deformations.size(), 0u);
}

TEST(Simulation, CorridorWithUnmappedFurnitureReachesTheGoal) {
  const SimulationInput in = corridor();
  const Trace tr = simulate(in);
  expectSafeArrival(tr, in);
  // The executed trajectory really went around the furniture.
  EXPECT_GT(tr.q.row(1).cwiseAbs().maxCoeff(), 0.3);
}

TEST(Simulation, AWallClockBudgetEndsTheRunWithTheRobotStill) {
  // A budget far below one step's compute time: the loop stops at its first checks, as
  // timeout, naming the budget; every recorded configuration is the start (the robot held).
  SimulationInput in = corridor();
  in.simulation.max_wall_time = 1e-12;
  const Trace tr = simulate(in);
  EXPECT_EQ(tr.status, SimStatus::Timeout);
  EXPECT_NE(tr.message.find("wall-clock budget simulation.max_wall_time"), std::string::npos)
      << tr.message;
  EXPECT_NE(tr.message.find("the robot holds still"), std::string::npos) << tr.message;
  const auto steps = static_cast<std::size_t>(std::ceil(in.simulation.timeout / in.simulation.dt));
  EXPECT_LT(tr.t.size(), steps / 100);  // stopped long before the simulated timeout
  // The default is finite, and an infinite budget is allowed (no check).
  EXPECT_TRUE(std::isfinite(SimulationSettings{}.max_wall_time));
  in.simulation.max_wall_time = std::numeric_limits<double>::infinity();
  in.simulation.timeout = 0.2;
  const Trace unlimited = simulate(in);
  EXPECT_EQ(unlimited.message.find("wall-clock"), std::string::npos) << unlimited.message;
}

TEST(Simulation, LocalisationErrorStillSucceeds) {
  SimulationInput in = corridor();
  in.localization.offset = Eigen::Vector3d(0.05, -0.03, 0.02);
  const Trace tr = simulate(in);
  expectSafeArrival(tr, in);
}

TEST(Simulation, SameSeedSameTrace) {
  SimulationInput in = corridor();
  in.simulation.timeout = 12.0;
  const Trace a = simulate(in), b = simulate(in);
  ASSERT_EQ(a.t.size(), b.t.size());
  EXPECT_EQ((a.q - b.q).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(a.deformations.size(), b.deformations.size());
}

// The paper's Fig. 6 in spirit: the trailer reverses down a corridor with the laser on the
// trailer looking backward, and an unexpected box is on its way.
TEST(Simulation, ReversingTrailerIsTrackedWithoutJackknifing) {
  SimulationInput in = corridor();
  const std::vector<Polygon> walls = {box(-16, 1.2, 3, 1.4), box(-16, -1.4, 3, -1.2)};
  std::vector<Polygon> truth = walls;
  truth.push_back(box(-6.5, 0.1, -6.0, 0.6));
  in.world = World(truth);
  in.static_points = sampled(walls);
  // A forward path from the goal, played backward: the stable way to write a reversal.
  in.planned = integrateInputs(*in.model, Vec::Zero(4), {{Vec2(1.0, 0.0), 11.0}}, 0.04).reversed();
  for (int j = 0; j < in.planned.sampleCount(); ++j) in.planned.samples()(0, j) -= 11.0;
  in.lasers[0].frame = 1;
  in.lasers[0].mount = Pose2{Vec2(-1.3, 0.0), M_PI};
  const Trace tr = simulate(in);
  expectSafeArrival(tr, in);
  EXPECT_LT(tr.max_abs_bound_ratio, 0.9);  // |phi| well within 70 degrees
}

// The paper's Fig. 9 in spirit: a car-like robot with two obstacles on its path.
TEST(Simulation, CarAroundTwoObstacles) {
  SimulationInput in;
  in.model = std::make_shared<Car>(0.3302, 0.4189);
  in.bodies = {Body(0, box(-0.125, -0.155, 0.455, 0.155))};
  const std::vector<Polygon> walls = {box(-2, 1.0, 14, 1.2), box(-2, -1.2, 14, -1.0)};
  std::vector<Polygon> truth = walls;
  truth.push_back(box(3.0, -0.05, 3.3, 0.35));
  truth.push_back(box(6.5, -0.35, 6.8, 0.05));
  in.world = World(truth);
  in.static_points = sampled(walls);
  in.planned = integrateInputs(*in.model, Vec::Zero(4), {{Vec2(1.0, 0.0), 10.0}}, 0.04);
  in.lasers[0].mount = Pose2{Vec2(0.3, 0.0), 0.0};
  in.lasers[0].range = 5.0;
  in.deformation.d1 = 0.4;
  in.simulation.timeout = 90.0;
  const Trace tr = simulate(in);
  expectSafeArrival(tr, in);
}

TEST(Simulation, BlockedCorridorStopsSafely) {
  SimulationInput in = corridor();
  const std::vector<Polygon> walls = {box(-3, 1.2, 16, 1.4), box(-3, -1.4, 16, -1.2)};
  std::vector<Polygon> truth = walls;
  truth.push_back(box(6.0, -1.2, 6.3, 1.2));  // an unmapped wall right across
  in.world = World(truth);
  in.simulation.timeout = 60.0;
  const Trace tr = simulate(in);
  EXPECT_EQ(tr.status, SimStatus::StoppedBlocked) << to_string(tr.status) << ": " << tr.message;
  EXPECT_GT(tr.min_clearance, 0.0);
  // At rest in front of the wall: the last second of the trajectory does not move.
  const Eigen::Index T = tr.q.cols();
  ASSERT_GT(T, 60);
  EXPECT_LT((tr.q.col(T - 1) - tr.q.col(T - 51)).head<2>().norm(), 1e-3);
  EXPECT_LT(tr.q(0, T - 1), 6.0 - 0.4);
}

// The reference crosses each cell at that cell's own rate (progressRate): over a piece where
// the path hardly moves it is quick, and it does not carry that rate into the next piece.
TEST(Follower, AdvanceCrossesEachCellAtItsOwnRate) {
  const Unicycle model;
  // 1 unit at u1 = 1, 0.2 units at u1 = 0.01 (2 mm of motion), 1 unit at u1 = 1; h = 0.04.
  const Path path = integrateInputs(
      model, Vec::Zero(3), {{Vec2(1.0, 0.0), 1.0}, {Vec2(0.01, 0.0), 0.2}, {Vec2(1.0, 0.0), 1.0}},
      0.04);
  Mat inputs;
  recoverInputs(model, path, inputs);
  const reactive::PathFollower follower(model, reactive::FollowerSettings{}, 0.5);
  // 2 s for the first unit, 0.2 / 50 = 0.004 s for the slow piece, then 0.5 units per second.
  EXPECT_NEAR(follower.advance(path, inputs, 0.0, 2.0), 1.0, 1e-6);
  EXPECT_NEAR(follower.advance(path, inputs, 0.0, 2.104), 1.25, 1e-6);
  EXPECT_NEAR(follower.advance(path, inputs, 1.0, 0.004), 1.2, 1e-6);
  // Many small steps give what one large step gives, and the end is never passed.
  double s = 0.0;
  for (int i = 0; i < 1052; ++i) s = follower.advance(path, inputs, s, 0.002);
  EXPECT_NEAR(s, 1.25, 1e-6);
  EXPECT_DOUBLE_EQ(follower.advance(path, inputs, 0.0, 100.0), path.length());
  EXPECT_DOUBLE_EQ(follower.advance(path, inputs, 0.7, 0.0), 0.7);
}

// A unicycle passing 1 cm from a mapped post, with a deformation that accepts that (clearance
// and headroom 0): the collision monitor holds it before it gets closer than safety_distance.
SimulationInput pastAPost(double safety_distance) {
  SimulationInput in;
  in.model = std::make_shared<Unicycle>();
  in.bodies = {Body(0, box(-0.3, -0.2, 0.3, 0.2))};
  const std::vector<Polygon> post = {box(2.0, 0.21, 2.1, 0.31)};
  in.world = World(post);
  in.static_points = sampled(post);
  in.planned = integrateInputs(*in.model, Vec::Zero(3), {{Vec2(1.0, 0.0), 4.0}}, 0.04);
  in.lasers[0].mount = Pose2{Vec2(0.3, 0.0), 0.0};
  in.lasers[0].noise = 0.0;
  in.deformation.clearance = 0.0;
  in.reactive.headroom = 0.0;
  in.simulation.timeout = 30.0;
  in.simulation.safety_distance = safety_distance;
  return in;
}

TEST(Simulation, CollisionMonitorHoldsTheRobotBeforeAKnownObstacle) {
  const Trace held = simulate(pastAPost(0.02));
  EXPECT_EQ(held.status, SimStatus::StoppedBlocked) << held.message;
  EXPECT_NE(held.message.find("safety_distance"), std::string::npos) << held.message;
  EXPECT_GE(held.min_clearance, 0.02 - 1e-9);
  const Eigen::Index T = held.q.cols();
  ASSERT_GT(T, 51);
  EXPECT_LT((held.q.col(T - 1) - held.q.col(T - 51)).norm(), 1e-12);  // at rest

  const Trace off = simulate(pastAPost(0.0));  // the monitor off: it drives past at 1 cm
  EXPECT_EQ(off.status, SimStatus::GoalReached) << off.message;
  EXPECT_GT(off.min_clearance, 0.0);
  EXPECT_LT(off.min_clearance, 0.02);
}

// A robot that cannot keep up with its reference (half the nominal speed at most) is held
// once it is max_tracking_error behind, instead of cutting corners to catch up.
TEST(Simulation, ARobotThatLeavesItsPathIsHeld) {
  SimulationInput in = corridor();
  in.follower.max_speed_factor = 0.5;
  const Trace tr = simulate(in);
  EXPECT_EQ(tr.status, SimStatus::StoppedBlocked) << tr.message;
  EXPECT_NE(tr.message.find("max_tracking_error"), std::string::npos) << tr.message;
  EXPECT_LT(tr.max_tracking_error, in.simulation.max_tracking_error + 0.05);
  EXPECT_GT(tr.min_clearance, 0.0);

  in.simulation.max_tracking_error = 0.0;  // the check off
  const Trace off = simulate(in);
  EXPECT_EQ(off.message.find("max_tracking_error"), std::string::npos) << off.message;
  EXPECT_GT(off.max_tracking_error, in.simulation.max_tracking_error + 0.5);
}

// A reversing trailer whose follower barely corrects (tiny weights) jackknifes: the step that
// would take the hitch past its stop is refused and the robot is held, instead of the
// simulation clamping the angle and dragging the trailer sideways.
TEST(Simulation, AJackknifingTrailerIsHeldAtItsHitchStop) {
  SimulationInput in = corridor();
  in.model = std::make_shared<Trailer>(0.65, 0.90, 0.15);
  in.world = World(std::vector<Polygon>{});
  in.static_points.clear();
  in.planned = integrateInputs(*in.model, Vec::Zero(4), {{Vec2(1.0, 0.0), 8.0}}, 0.04).reversed();
  in.lasers[0].frame = 1;
  in.lasers[0].mount = Pose2{Vec2(-1.3, 0.0), M_PI};
  in.localization.offset = Eigen::Vector3d(0.0, 0.1, 0.1);
  in.follower.position_weight = 1e-4;
  in.follower.angle_weight = 1e-4;
  in.simulation.timeout = 60.0;
  const Trace tr = simulate(in);
  EXPECT_EQ(tr.status, SimStatus::StoppedBlocked) << tr.message;
  EXPECT_NE(tr.message.find("phi past its bound"), std::string::npos) << tr.message;
  EXPECT_LE(tr.max_abs_bound_ratio, 1.0);
}

}  // namespace
}  // namespace pathdeform::sim
