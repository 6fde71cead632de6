// The conversions between ROS messages and the library's types (ros/src/conversions.hpp).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "conversions.hpp"
#include "pathdeform/io/map_file.hpp"
#include "pathdeform/models.hpp"
#include "pathdeform/sim/world.hpp"

namespace pathdeform::rosio {
namespace {

TEST(Conversions, PosesAndTransformsKeepTheHeading) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> xy(-50.0, 50.0), h(-M_PI + 1e-9, M_PI);
  for (int i = 0; i < 200; ++i) {
    const Pose2 X{Vec2(xy(rng), xy(rng)), h(rng)};
    geometry_msgs::Pose p;
    setPose(X, p);
    const Pose2 Y = poseOf(p);
    EXPECT_NEAR((Y.origin - X.origin).norm(), 0.0, 1e-12);
    EXPECT_NEAR(std::remainder(Y.heading - X.heading, 2 * M_PI), 0.0, 1e-12);
    geometry_msgs::Transform t;
    setTransform(X, t);
    EXPECT_NEAR(std::remainder(poseOf(t).heading - X.heading, 2 * M_PI), 0.0, 1e-12);
    // compose(A, relative(A, B)) = B
    const Pose2 A{Vec2(xy(rng), xy(rng)), h(rng)};
    const Pose2 B2 = compose(A, relative(A, X));
    EXPECT_NEAR((B2.origin - X.origin).norm(), 0.0, 1e-9);
    EXPECT_NEAR(std::remainder(B2.heading - X.heading, 2 * M_PI), 0.0, 1e-12);
  }
}

TEST(Conversions, TwistCarriesTheTwoInputs) {
  Vec u(2);
  u << 0.4, -0.3;
  geometry_msgs::Twist t;
  setTwist(u, t);
  EXPECT_EQ(t.linear.x, 0.4);
  EXPECT_EQ(t.angular.z, -0.3);
  EXPECT_EQ(t.linear.y, 0.0);
  EXPECT_EQ(inputsOf(t), u);
  t.angular.z = std::numeric_limits<double>::quiet_NaN();
  try {
    (void)inputsOf(t);
    FAIL() << "a NaN command was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cmd_vel.angular.z"), std::string::npos) << e.what();
  }
}

TEST(Conversions, ScanThroughRosGivesTheSimulatorsPoints) {
  // A laser in a room with a box: the points from the ROS message (float ranges, the pose from
  // tf) equal the simulator's own to float precision, and no-return beams give no point.
  const auto model = findModel("trailer")->make({0.65, 1.1, 1.2});  // l_r, l_t, max hitch
  sim::World world({{Vec2(2, -1), Vec2(3, -1), Vec2(3, 1), Vec2(2, 1)}});
  sim::LaserSettings s;
  s.frame = 1;  // on the trailer, looking backward
  s.mount = Pose2{Vec2(-1.4, 0.0), M_PI};
  s.fov = 4.0;
  s.beams = 271;
  s.range = 6.0;
  s.noise = 0.0;
  sim::Laser laser(*model, s);
  Vec q(4);
  q << 8.0, 0.2, 0.1, 0.3;  // the trailer's back towards the box, 3.7 m away
  std::mt19937 rng(1);
  std::vector<double> ranges;
  laser.scan(world, q, rng, ranges);
  std::vector<Vec2> expected;
  laser.points(ranges, q, expected);
  ASSERT_GT(expected.size(), 20u);
  ASSERT_LT(expected.size(), ranges.size());  // some beams see nothing

  sensor_msgs::LaserScan msg;
  setScan(s, ranges, msg);
  EXPECT_EQ(msg.ranges.size(), 271u);
  std::vector<double> buffer;
  std::vector<Vec2> points;
  const reactive::LaserScan scan = scanInWorld(msg, laser.pose(q), buffer, points);
  ASSERT_EQ(points.size(), expected.size());
  for (std::size_t i = 0; i < points.size(); ++i) EXPECT_NEAR((points[i] - expected[i]).norm(), 0.0, 2e-6);
  EXPECT_EQ(scan.ranges.size(), 271u);
  EXPECT_DOUBLE_EQ(scan.range_max, 6.0);
  for (double r : scan.ranges) EXPECT_TRUE(std::isfinite(r) && r <= 6.0);

  // REP 117: +inf is no return (free to range_max); -inf, NaN and ranges below range_min say
  // nothing: no point and no free space (range 0).
  sensor_msgs::LaserScan odd = msg;
  odd.range_min = 0.1f;
  odd.ranges = {std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                std::numeric_limits<float>::quiet_NaN(), 0.05f, 2.0f, 6.5f};
  points.clear();
  const reactive::LaserScan o = scanInWorld(odd, Pose2{}, buffer, points);
  ASSERT_EQ(o.ranges.size(), 6u);
  EXPECT_EQ(o.ranges[0], 6.0);
  EXPECT_EQ(o.ranges[1], 0.0);
  EXPECT_EQ(o.ranges[2], 0.0);
  EXPECT_EQ(o.ranges[3], 0.0);
  EXPECT_EQ(o.ranges[4], 2.0);
  EXPECT_EQ(o.ranges[5], 6.0);
  EXPECT_EQ(points.size(), 1u);  // the 2 m return only

  msg.angle_increment = std::numeric_limits<float>::quiet_NaN();
  try {
    (void)scanInWorld(msg, laser.pose(q), buffer, points);
    FAIL() << "a malformed scan was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scan.angle_increment"), std::string::npos) << e.what();
  }
}

TEST(Conversions, ConfigurationsRoundTripExactly) {
  Mat q(4, 51);
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  for (int j = 0; j < q.cols(); ++j)
    for (int i = 0; i < 4; ++i) q(i, j) = g(rng);
  const Path path(7.3, q);
  std_msgs::Float64MultiArray msg;
  setConfigurations(path, msg);
  const Path back = configurationsOf(msg, 4);
  EXPECT_EQ(back.length(), 7.3);
  EXPECT_EQ(back.samples(), path.samples());
  EXPECT_THROW((void)configurationsOf(msg, 3), std::invalid_argument);
  msg.data[10 * 5] += 0.01;  // s of sample 10 moved: not uniform
  EXPECT_THROW((void)configurationsOf(msg, 4), std::invalid_argument);
}

TEST(Conversions, OccupancyGridIsTheMapAsMapServerPublishesIt) {
  const maps::OccupancyMap map =
      io::loadMap(std::string(PATHDEFORM_SOURCE_DIR) + "/../shared/data/maps/nav2_depot/depot.yaml");
  nav_msgs::OccupancyGrid grid;
  setOccupancyGrid(map, grid);
  ASSERT_EQ(grid.info.width, static_cast<unsigned>(map.width()));
  ASSERT_EQ(grid.info.height, static_cast<unsigned>(map.height()));
  EXPECT_FLOAT_EQ(grid.info.resolution, static_cast<float>(map.resolution()));
  EXPECT_NEAR(poseOf(grid.info.origin).origin.x(), map.origin().origin.x(), 1e-12);
  int occupied = 0, unknown = 0;
  for (int row = 0; row < map.height(); ++row)
    for (int col = 0; col < map.width(); ++col) {
      const auto v = grid.data[static_cast<std::size_t>(row) * map.width() + col];
      ASSERT_EQ(v, map.occupancy(col, row));
      occupied += v == 100;
      unknown += v == -1;
    }
  EXPECT_GT(occupied, 1000);
  (void)unknown;
}

TEST(Conversions, StatusRoundTrips) {
  CycleStatus s;
  s.t = 12.34;
  s.status = "held";
  s.hold = "collision_monitor";
  s.message = "the next step comes too close";
  s.speed_scale = 0.25;
  s.progress = 3.5;
  s.tracking_error = 0.012;
  s.looking = -0.7;
  s.stops = 3;
  s.deformed = true;
  s.sigma_a = 1.0;
  s.sigma_b = 2.5;
  s.iterations = 7;
  s.deformation_status = "collision_free";
  s.compute_time = 1.5e-3;
  s.replanned = true;
  s.replan_reason = "unseen";
  s.replan_planned = false;
  s.planning_time = 0.3;
  s.replan_message = "no_path: time limit";
  s.cycle_time = 2e-3;
  s.reference = Vec2(1.25, -3.5);
  s.path_version = 12;
  s.update_time = 1.5e-3;
  diagnostic_msgs::DiagnosticStatus msg;
  setStatus(s, msg);
  EXPECT_EQ(msg.level, diagnostic_msgs::DiagnosticStatus::WARN);
  const CycleStatus b = cycleStatusOf(msg);
  EXPECT_EQ(b.t, s.t);
  EXPECT_EQ(b.status, s.status);
  EXPECT_EQ(b.hold, s.hold);
  EXPECT_EQ(b.message, s.message);
  EXPECT_EQ(b.looking, s.looking);
  EXPECT_EQ(b.stops, 3);
  EXPECT_TRUE(b.deformed);
  EXPECT_FALSE(b.new_interval);
  EXPECT_EQ(b.sigma_b, 2.5);
  EXPECT_EQ(b.iterations, 7);
  EXPECT_EQ(b.compute_time, s.compute_time);
  EXPECT_TRUE(b.replanned);
  EXPECT_EQ(b.replan_reason, "unseen");
  EXPECT_EQ(b.replan_message, s.replan_message);
  EXPECT_EQ(b.cycle_time, s.cycle_time);
  EXPECT_EQ(b.reference, s.reference);
  EXPECT_EQ(b.path_version, 12);
  EXPECT_EQ(b.update_time, s.update_time);
  msg.values.pop_back();
  EXPECT_THROW((void)cycleStatusOf(msg), std::invalid_argument);
}

TEST(Conversions, NamesFollowTheModel) {
  const auto unicycle = findModel("unicycle")->make({});
  EXPECT_TRUE(jointNames(*unicycle).empty());
  EXPECT_EQ(frameId(*unicycle, 0), "base_link");
  EXPECT_EQ(frameIndex(*unicycle, "base_link"), 0);
  const auto trailer = findModel("trailer")->make({0.65, 1.1, 1.2});
  EXPECT_EQ(jointNames(*trailer), std::vector<std::string>{"hitch1"});
  EXPECT_EQ(frameIndex(*trailer, frameId(*trailer, 1)), 1);
  const ModelDescription* car = findModel("car");
  const auto car0 = car->make({0.33, 0.42});
  EXPECT_EQ(jointNames(*car0), std::vector<std::string>{"steering"});
  const auto truck = car->make_towing({3.6, 0.6}, {{0.0, 8.1, 1.2}, {0.5, 4.0, 1.0}});
  EXPECT_EQ(jointNames(*truck), (std::vector<std::string>{"steering", "hitch1", "hitch2"}));
  EXPECT_EQ(laserFrame(0), "laser");
  EXPECT_EQ(scanTopic(1), "scan2");
}

TEST(Conversions, MarkersDrawEveryBodyAndTheInterval) {
  const auto trailer = findModel("trailer")->make({0.65, 1.1, 1.2});
  const std::vector<Body> bodies = defaultBodies(*trailer);
  Mat q = Mat::Zero(4, 11);
  for (int j = 0; j < 11; ++j) q(0, j) = 0.5 * j;
  const Path path(5.0, q);
  visualization_msgs::MarkerArray m;
  setMarkers(*trailer, bodies, path.front(), path, std::make_pair(1.0, 2.0), "world", m);
  ASSERT_EQ(m.markers.size(), 2u);
  EXPECT_EQ(m.markers[0].header.frame_id, "world");
  std::size_t edges = 0;
  for (const Body& b : bodies) edges += b.polygon.size();
  EXPECT_EQ(m.markers[0].points.size(), 2 * edges);
  ASSERT_GE(m.markers[1].points.size(), 2u);
  EXPECT_NEAR(m.markers[1].points.front().x, 1.0, 1e-12);
  EXPECT_NEAR(m.markers[1].points.back().x, 2.0, 1e-12);
  EXPECT_EQ(m.markers[1].action, visualization_msgs::Marker::ADD);
  // No interval: the line is deleted (rviz refuses an empty line strip).
  setMarkers(*trailer, bodies, path.front(), path, std::nullopt, "map", m);
  EXPECT_EQ(m.markers[1].action, visualization_msgs::Marker::DELETE);
}

}  // namespace
}  // namespace pathdeform::rosio
