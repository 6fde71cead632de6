// A robot loop around reactive::Controller: a Jackal-sized unicycle drives an L-shaped corridor it
// knows past a box that is not on its map. Every 50 ms: read the pose and any new scan, call
// update, send the inputs. RobotIo simulates the robot: replace its three functions with drivers.
// Exit status 0: the goal reached without touching anything.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "pathdeform/reactive/controller.hpp"
#include "pathdeform/sim/sensor.hpp"
#include "pathdeform/sim/world.hpp"

using namespace pathdeform;

static Polygon box(double x0, double y0, double x1, double y1) {
  return {Vec2(x0, y0), Vec2(x1, y0), Vec2(x1, y1), Vec2(x0, y1)};
}

// --- The robot: a simulated one. Replace these with your localisation, laser and base. ---
// Its laser is the BARN Jackal's (../shared/data/barn/README.md), at 10 Hz with 1 cm noise.
struct RobotIo {
  const KinematicModel& model;
  sim::World world;  // the true world: the walls and the box nobody mapped
  sim::Laser laser{model, {.mount = {Vec2(0.055, 0.0)}, .fov = 1.5 * M_PI, .beams = 720}};
  Vec q = Eigen::Vector3d(0.0, 0.0, 0.0);  // true pose (x, y, theta) [m, m, rad]
  std::mt19937 rng{1};
  double next_scan = 0.0;
  std::vector<double> ranges = {};
  std::vector<Vec2> points = {};
  reactive::LaserScan beams = {};
  Vec readPose() const { return q; }  // the localisation's estimate, in the map frame
  // A new scan? Its points in the map frame, and the scan itself (sensor_msgs/LaserScan's
  // angle_min, angle_increment, range_max and ranges, with the sensor's pose in the map frame
  // from tf): its beams tell the controller which space is free.
  bool readScan(double t, std::span<const Vec2>& scan, std::span<const reactive::LaserScan>& scans) {
    if (t < next_scan - 1e-9) return false;
    const sim::LaserSettings& s = laser.settings();
    next_scan += 1.0 / s.rate;
    laser.scan(world, q, rng, ranges);
    points.clear();
    laser.points(ranges, readPose(), points);
    beams.pose = laser.pose(readPose());
    beams.angle_min = -0.5 * s.fov;
    beams.angle_increment = s.fov / (s.beams - 1);
    beams.range_max = s.range;
    beams.ranges = ranges;
    scan = points;
    scans = std::span<const reactive::LaserScan>(&beams, 1);
    return true;
  }
  void sendInputs(const Vec& u, double dt) {  // u = (speed [m/s], turn rate [rad/s])
    q += dt * Eigen::Vector3d(u[0] * std::cos(q[2] + 0.5 * dt * u[1]),
                              u[0] * std::sin(q[2] + 0.5 * dt * u[1]), u[1]);
  }
};

int main() {
  const Unicycle model;
  // Clearpath Jackal outer dimensions 0.508 x 0.430 m, centred on the robot frame.
  const std::vector<Body> bodies = {Body(0, box(-0.254, -0.215, 0.254, 0.215))};
  // The map: an L-shaped corridor 2.4 m wide, walls 0.1 m thick.
  const std::vector<Polygon> walls = {box(-1.1, -1.3, 7.3, -1.2), box(7.2, -1.2, 7.3, 7.5),
                                      box(-1.1, 1.2, 4.8, 1.3), box(4.7, 1.3, 4.8, 7.5),
                                      box(-1.1, -1.2, -1.0, 1.2)};
  // The global path, from straight segments: inputs (speed, turn rate) held over a length of s.
  const std::vector<InputSegment> legs = {
      {Eigen::Vector2d(1.0, 0.0), 6.0},       // 6 m east
      {Eigen::Vector2d(0.0, 1.0), M_PI / 2},  // a quarter turn on the spot
      {Eigen::Vector2d(1.0, 0.0), 6.0}};      // 6 m north
  const Path global = integrateInputs(model, Eigen::Vector3d::Zero(), legs, 0.04);
  reactive::KnownObstacles known;  // what the robot knows: the walls, as points and solids
  known.solids = walls;
  for (const Polygon& w : walls)
    for (const Vec2& p : sampleBoundary(w, 0.05)) known.points.push_back(p);
  reactive::ControllerConfig config;
  config.controller.speed = 0.5;  // [m/s]
  const double period = 0.05;     // [s]: 20 Hz control, the laser at 10 Hz
  reactive::Controller controller(model, bodies, config, global, known, period);
  std::vector<Polygon> truth = walls;
  truth.push_back(box(2.9, -0.15, 3.3, 0.25));  // the box, on the path, not on the map
  RobotIo robot{model, sim::World(truth)};
  reactive::ControllerInput in;
  reactive::ControllerOutput out;
  auto status = reactive::ControllerStatus::Working;
  double clearance = 1.0, min_clearance = 1.0;
  for (int cycle = 0; cycle * period < 120.0; ++cycle) {  // a real loop sleeps until the next tick
    in.t = cycle * period;
    in.q = robot.readPose();
    in.has_scan = robot.readScan(in.t, in.scan, in.scans);
    status = controller.update(in, out);
    if (cycle % 20 == 0)  // once a second
      std::printf("t %5.2f  %-8s  speed scale %.2f  s %5.2f  clearance %.2f m  hold: %s\n", in.t,
                  reactive::to_string(status).c_str(), out.speed_scale, out.progress, clearance,
                  out.hold == reactive::Hold::None ? "-" : reactive::describe(out.hold));
    if (status != reactive::ControllerStatus::Working && status != reactive::ControllerStatus::Held)
      break;  // at the goal, blocked (no replanner set here: see Controller::setReplanner) or
              // input refused
    robot.sendInputs(out.u, period);
    clearance = 1.0;  // of the true footprint to the true obstacles, box included [m]
    for (const Polygon& fp : sim::footprints(model, bodies, robot.q))
      clearance = std::min(clearance, robot.world.clearance(fp, clearance));
    min_clearance = std::min(min_clearance, clearance);
    if (clearance <= 0.0) break;
  }
  std::printf("t %5.2f  %s: %s, min clearance %.3f m\n", in.t, reactive::to_string(status).c_str(),
              *out.message ? out.message : reactive::describe(out.hold), min_clearance);
  return status == reactive::ControllerStatus::GoalReached && min_clearance > 0.0 ? 0 : 1;
}
