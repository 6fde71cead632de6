#pragma once
/// The edge between ROS 1 and the library: every conversion between a ROS message and a plain
/// pathdeform type, and the names (frames, topics, joints) both nodes agree on. Nothing below
/// this folder includes a ROS header (style.md §16); the nodes call these and the controller.
///
/// Frames (REP 105): `map` (the scenario's world frame), `odom` (the simulator publishes
/// map -> odom as the identity), `base_link` (the model's frame 0, "robot": the unicycle's
/// centre, the car's rear axle), then each further model frame under its own name
/// (`trailer`, `trailer1`, ...), and `laser`, `laser2`, ... for the sensors. Units REP 103.

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Float64MultiArray.h>
#include <visualization_msgs/MarkerArray.h>

#include <optional>
#include <string>
#include <vector>

#include "pathdeform/geometry.hpp"
#include "pathdeform/maps/occupancy_map.hpp"
#include "pathdeform/model.hpp"
#include "pathdeform/path.hpp"
#include "pathdeform/reactive/controller.hpp"
#include "pathdeform/sim/sensor.hpp"

namespace pathdeform::rosio {

// --- names ---------------------------------------------------------------------------------

/// "base_link" for frame 0, the model's own name for the others ("trailer", "trailer2").
std::string frameId(const KinematicModel& model, int frame);
/// The model frame of a tf frame id (frameId's inverse), or -1.
int frameIndex(const KinematicModel& model, const std::string& frame_id);
/// Sensor i's frame: "laser", "laser2", ...
std::string laserFrame(int sensor);
/// Sensor i's topic: "scan", "scan2", ...
std::string scanTopic(int sensor);
/// The joint that measures each coordinate past (x, y, theta), in order: "steering" for a
/// car's steering angle, "hitch1", "hitch2", ... for the hitch angles (the trailer model's
/// one hitch is "hitch1").
std::vector<std::string> jointNames(const KinematicModel& model);

// --- poses ---------------------------------------------------------------------------------

Pose2 poseOf(const geometry_msgs::Pose& pose);
Pose2 poseOf(const geometry_msgs::Transform& transform);
void setPose(const Pose2& X, geometry_msgs::Pose& pose);
void setTransform(const Pose2& X, geometry_msgs::Transform& transform);
/// X_AB from X_WA and X_WB.
Pose2 relative(const Pose2& X_WA, const Pose2& X_WB);
/// X_WC = X_WB * X_BC.
Pose2 compose(const Pose2& X_WB, const Pose2& X_BC);

// --- commands ------------------------------------------------------------------------------

/// u = (u_1, u_2) as a twist: linear.x = u_1 (the speed [m/s]), angular.z = u_2 (the yaw rate
/// [rad/s]; for a car, the steering rate [rad/s]). Every other component is zero.
void setTwist(ConstVecRef u, geometry_msgs::Twist& twist);
/// The inputs of a twist (k = 2). Throws std::invalid_argument for a non-finite component.
Vec inputsOf(const geometry_msgs::Twist& twist);

// --- scans ---------------------------------------------------------------------------------

/// A simulated laser's ranges as a LaserScan message: beams from -fov/2 to fov/2, a beam that
/// hits nothing reported as +inf (REP 117), range_max the laser's range.
void setScan(const sim::LaserSettings& laser, const std::vector<double>& ranges,
             sensor_msgs::LaserScan& msg);

/// A LaserScan in the world: the end points of its returns mapped through X_WL (the sensor's
/// pose in the map frame), appended to `points`, and the scan as the controller's
/// reactive::LaserScan (its ranges in `ranges`, which must outlive it). Beams with no return
/// (+inf, at or beyond range_max: REP 117) give no point and count as free up to range_max;
/// -inf (too close), NaN and ranges below range_min give no point and no free space. Throws
/// std::invalid_argument (naming the field) for a malformed message.
reactive::LaserScan scanInWorld(const sensor_msgs::LaserScan& msg, const Pose2& X_WL,
                                std::vector<double>& ranges, std::vector<Vec2>& points);

// --- paths ---------------------------------------------------------------------------------

/// The path of frame 0 (x, y, heading) for rviz, one pose per `every` samples and the last.
void setPathMsg(const KinematicModel& model, const Path& path, int every, nav_msgs::Path& msg);
/// The whole path, exactly: a (N+1) x (n+1) array, row j = (s_j, q_j); dim[0] "sample",
/// dim[1] "s_and_q".
void setConfigurations(const Path& path, std_msgs::Float64MultiArray& msg);
/// setConfigurations' inverse. Throws std::invalid_argument for another layout, a size that
/// is not n, or a non-uniform abscissa.
Path configurationsOf(const std_msgs::Float64MultiArray& msg, int n);

// --- maps ----------------------------------------------------------------------------------

/// The map as map_server publishes it: occupancy 0..100, -1 unknown, row-major from the
/// origin's corner.
void setOccupancyGrid(const maps::OccupancyMap& map, nav_msgs::OccupancyGrid& msg);

// --- markers -------------------------------------------------------------------------------

/// rviz markers in `frame` (the map frame): the footprints of every body at q (namespace "footprint"),
/// and the interval being deformed, [sigma_a, sigma_b] of `path` (namespace "interval"; a
/// DELETE of it when there is none).
void setMarkers(const KinematicModel& model, const std::vector<Body>& bodies, ConstVecRef q,
                const Path& path, std::optional<std::pair<double, double>> interval,
                const std::string& frame, visualization_msgs::MarkerArray& msg);

// --- status --------------------------------------------------------------------------------

/// What the controller node says of each cycle, as a diagnostic_msgs/DiagnosticStatus on
/// `~status` (level OK working or at the goal, WARN held, ERROR blocked or input refused).
struct CycleStatus {
  double t = 0.0;                  ///< the cycle's time [s]
  std::string status = "waiting";  ///< to_string(ControllerStatus), or "waiting" (no pose yet)
  std::string hold = "none";       ///< to_string(Hold)
  std::string message;             ///< why, in a sentence
  double speed_scale = 0.0;
  double progress = 0.0;        ///< [units of s]
  double tracking_error = 0.0;  ///< estimate to the reference [m]
  double looking = 0.0;         ///< [rad]
  int stops = 0;
  bool deformed = false, new_interval = false;  ///< this cycle's perception cycle
  double sigma_a = 0.0, sigma_b = 0.0;
  int iterations = 0;
  bool deadline = false;  ///< reactive.cycle_budget stopped the deformation this cycle
  std::string deformation_status;  ///< to_string(Status) of the interval
  double compute_time = 0.0;       ///< the deformation's [s]
  bool replanned = false;          ///< a replan ran this cycle
  std::string replan_reason;
  bool replan_planned = false;
  double planning_time = 0.0;  ///< [s]
  std::string replan_message;
  double cycle_time = 0.0;   ///< the node's whole cycle, conversions included [s] (wall clock)
  double update_time = 0.0;  ///< of which Controller::update [s] (wall clock)
  /// Where the reference is after the cycle, frame 0's position [m] (the tracking error of the
  /// next pose is measured against it, as simulate measures it).
  Vec2 reference = Vec2::Zero();
  /// Paths published on ~configurations so far (the simulator waits for this one in lockstep).
  long path_version = 0;
};
/// The cycle's status from the controller's output.
CycleStatus cycleStatus(double t, const reactive::ControllerOutput& out, int stops,
                        double tracking_error, double cycle_time);
void setStatus(const CycleStatus& status, diagnostic_msgs::DiagnosticStatus& msg);
/// setStatus' inverse. Throws std::invalid_argument naming a missing or malformed key.
CycleStatus cycleStatusOf(const diagnostic_msgs::DiagnosticStatus& msg);

}  // namespace pathdeform::rosio
