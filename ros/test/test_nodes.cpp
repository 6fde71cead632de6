// The two nodes over a real master (started by rostest with ros/test/pathdeform.test): the
// latched map, the topics of a closed loop, the scenario's goal reached, then a goal sent on
// /move_base_simple/goal as rviz sends it, reached too.

#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <mutex>
#include <optional>

#include "conversions.hpp"
#include "pathdeform/io/scenario.hpp"

namespace pathdeform::rosio {
namespace {

// Waits (wall clock) until pred holds; the AsyncSpinner delivers the messages meanwhile.
bool waitFor(const std::function<bool()>& pred, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    ros::WallDuration(0.01).sleep();
  }
  return pred();
}

// The latest message of each topic the tests look at.
struct Seen {
  std::mutex mutex;
  std::optional<nav_msgs::OccupancyGrid> map;
  std::optional<sensor_msgs::LaserScan> scan;
  std::optional<nav_msgs::Odometry> odom;
  std::optional<nav_msgs::Path> path;
  std::optional<CycleStatus> status;
  int commands = 0;
  bool working = false;  // a status said working since the last reset
  int goal_reached = 0;  // then status messages saying goal_reached
};

Seen& seen() {
  static Seen s;
  return s;
}

io::Scenario& scenario() {
  static io::Scenario s = [] {
    std::string file;
    ros::NodeHandle("~").getParam("scenario", file);
    return io::loadScenario(file);
  }();
  return s;
}

template <class M>
void keep(std::optional<M> Seen::*member, const M& msg) {
  std::lock_guard<std::mutex> lock(seen().mutex);
  seen().*member = msg;
}

// The depot map's image as map_server reads it, decoded here on its own: a binary PGM (P5),
// occupancy p = (255 - v) / 255 (negate 0), occupied above 0.65, free below 0.25, unknown
// between (the depot.yaml thresholds), the image's last row the grid's first.
std::vector<std::int8_t> depotGridFromThePgm(int& width, int& height) {
  std::ifstream f(std::string(PATHDEFORM_SOURCE_DIR) + "/../shared/data/maps/nav2_depot/depot.pgm",
                  std::ios::binary);
  std::string magic;
  f >> magic;
  auto next = [&f] {
    f >> std::ws;
    while (f.peek() == '#') {
      std::string comment;
      std::getline(f, comment);
      f >> std::ws;
    }
    int v = 0;
    f >> v;
    return v;
  };
  width = next();
  height = next();
  const int maxval = next();
  f.get();
  EXPECT_EQ(magic, "P5");
  EXPECT_EQ(maxval, 255);
  std::vector<unsigned char> pixels(static_cast<std::size_t>(width) * height);
  f.read(reinterpret_cast<char*>(pixels.data()), static_cast<std::streamsize>(pixels.size()));
  std::vector<std::int8_t> grid(pixels.size());
  for (int row = 0; row < height; ++row)
    for (int col = 0; col < width; ++col) {
      const double p = (255.0 - pixels[static_cast<std::size_t>(height - 1 - row) * width + col]) / 255.0;
      grid[static_cast<std::size_t>(row) * width + col] = p > 0.65 ? 100 : p < 0.25 ? 0 : -1;
    }
  return grid;
}

TEST(Nodes, TheKnownMapIsLatchedAndIsTheFile) {
  ASSERT_TRUE(waitFor([] { std::lock_guard<std::mutex> l(seen().mutex); return seen().map.has_value(); }, 60))
      << "no /map";
  int width = 0, height = 0;
  const std::vector<std::int8_t> expected = depotGridFromThePgm(width, height);
  std::lock_guard<std::mutex> lock(seen().mutex);
  const nav_msgs::OccupancyGrid& grid = *seen().map;
  EXPECT_EQ(grid.header.frame_id, "map");
  ASSERT_EQ(grid.info.width, static_cast<unsigned>(width));
  ASSERT_EQ(grid.info.height, static_cast<unsigned>(height));
  EXPECT_FLOAT_EQ(grid.info.resolution, 0.05f);
  int occupied = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    ASSERT_EQ(grid.data[i], expected[i]) << "cell " << i % width << ", " << i / width;
    occupied += expected[i] == 100;
  }
  EXPECT_GT(occupied, 1000);
}

TEST(Nodes, TheClosedLoopTopicsFlow) {
  ASSERT_TRUE(waitFor([] {
    std::lock_guard<std::mutex> l(seen().mutex);
    return seen().scan && seen().odom && seen().path && seen().status && seen().commands > 10;
  }, 120)) << "scan, odom, path, status or cmd_vel missing";
  std::lock_guard<std::mutex> lock(seen().mutex);
  EXPECT_EQ(seen().scan->header.frame_id, "laser");
  EXPECT_EQ(seen().scan->ranges.size(), static_cast<std::size_t>(scenario().sensors[0].beams));
  EXPECT_EQ(seen().odom->header.frame_id, "odom");
  EXPECT_EQ(seen().odom->child_frame_id, "base_link");
  EXPECT_EQ(seen().path->header.frame_id, "map");
  ASSERT_GE(seen().path->poses.size(), 2u);
  // The path starts where the robot starts and ends at the goal.
  const Vec& start = *scenario().start;
  const Vec& goal = *scenario().goal;
  EXPECT_NEAR(seen().path->poses.front().pose.position.x, start[0], 0.05);
  EXPECT_NEAR(seen().path->poses.front().pose.position.y, start[1], 0.05);
  EXPECT_NEAR(seen().path->poses.back().pose.position.x, goal[0], 0.05);
  EXPECT_NEAR(seen().path->poses.back().pose.position.y, goal[1], 0.05);
}

// Where the robot is, from its odometry (the simulator publishes map -> odom as identity).
Vec2 position() {
  std::lock_guard<std::mutex> lock(seen().mutex);
  return Vec2(seen().odom->pose.pose.position.x, seen().odom->pose.pose.position.y);
}

TEST(Nodes, TheScenarioGoalThenAGoalFromRvizAreReached) {
  const double tolerance = scenario().simulation.goal_tolerance + 0.05;
  ASSERT_TRUE(waitFor([] { std::lock_guard<std::mutex> l(seen().mutex); return seen().goal_reached > 0; }, 300))
      << "the scenario's goal was not reached";
  EXPECT_LT((position() - scenario().goal->head<2>()).norm(), tolerance);

  // Back towards the start, facing the other way, as rviz's "2D Nav Goal" sends it.
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<geometry_msgs::PoseStamped>("move_base_simple/goal", 1, true);
  ASSERT_TRUE(waitFor([&pub] { return pub.getNumSubscribers() > 0; }, 30));
  {
    std::lock_guard<std::mutex> lock(seen().mutex);
    seen().goal_reached = 0;
    seen().working = false;
  }
  geometry_msgs::PoseStamped goal;
  goal.header.frame_id = "map";
  goal.header.stamp = ros::Time::now();
  const Vec2 target = scenario().start->head<2>() + Vec2(0.5, 0.0);
  setPose(Pose2{target, M_PI}, goal.pose);
  pub.publish(goal);
  ASSERT_TRUE(waitFor([] { std::lock_guard<std::mutex> l(seen().mutex); return seen().working; }, 120))
      << "the node did not drive to the new goal";
  ASSERT_TRUE(waitFor([] { std::lock_guard<std::mutex> l(seen().mutex); return seen().goal_reached > 0; }, 300))
      << "the goal sent on move_base_simple/goal was not reached";
  EXPECT_LT((position() - target).norm(), tolerance);
}

}  // namespace
}  // namespace pathdeform::rosio

// nh.subscribe with a lambda is ambiguous in roscpp: a boost::function picks the overload.
template <class M>
ros::Subscriber listen(ros::NodeHandle& nh, const std::string& topic, int queue,
                       boost::function<void(const typename M::ConstPtr&)> callback) {
  return nh.subscribe<M>(topic, static_cast<std::uint32_t>(queue), callback);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "pathdeform_ros_tests");
  using pathdeform::rosio::seen;
  ros::NodeHandle nh;
  using namespace pathdeform::rosio;
  auto s1 = listen<nav_msgs::OccupancyGrid>(nh, "map", 1, [](const nav_msgs::OccupancyGrid::ConstPtr& m) {
    keep(&Seen::map, *m);
  });
  auto s2 = listen<sensor_msgs::LaserScan>(nh, "scan", 5, [](const sensor_msgs::LaserScan::ConstPtr& m) {
    keep(&Seen::scan, *m);
  });
  auto s3 = listen<nav_msgs::Odometry>(nh, "odom", 50, [](const nav_msgs::Odometry::ConstPtr& m) {
    keep(&Seen::odom, *m);
  });
  auto s4 = listen<nav_msgs::Path>(nh, "pathdeform/path", 5, [](const nav_msgs::Path::ConstPtr& m) {
    keep(&Seen::path, *m);
  });
  auto s5 = listen<geometry_msgs::Twist>(nh, "cmd_vel", 50, [](const geometry_msgs::Twist::ConstPtr&) {
    std::lock_guard<std::mutex> lock(seen().mutex);
    ++seen().commands;
  });
  auto s6 = listen<diagnostic_msgs::DiagnosticStatus>(nh, 
      "pathdeform/status", 100, [](const diagnostic_msgs::DiagnosticStatus::ConstPtr& m) {
        const CycleStatus s = cycleStatusOf(*m);
        std::lock_guard<std::mutex> lock(seen().mutex);
        seen().status = s;
        // A goal counts once the robot has driven towards it.
        if (s.status == "working") seen().working = true;
        if (s.status == "goal_reached" && seen().working) ++seen().goal_reached;
      });
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  ros::shutdown();
  return result;
}
