#pragma once
/// A closed-loop run: the robot follows its path while the laser finds obstacles that the
/// plan did not know about and the path ahead is deformed on the fly (spec §13).

#include <functional>
#include <string>
#include <vector>

#include "pathdeform/reactive/controller.hpp"
#include "pathdeform/sim/sensor.hpp"
#include "pathdeform/sim/world.hpp"

namespace pathdeform::sim {

/// The controller's settings (the nominal speed, the protective stops: they are read from the
/// scenario's `simulation` block) and the simulator's own.
struct SimulationSettings : reactive::ControllerSettings {
  double dt = 0.02;        ///< simulation step, and the controller's period [s]
  double timeout = 120.0;  ///< [s]
  /// Wall-clock budget of the whole run [s]; infinity: none. When it is exceeded the run ends
  /// as `timeout` with a message that names it, the robot stopped where it is: a library user
  /// gets an answer even when a deformation cycle or the follower is far slower than usual.
  double max_wall_time = 3600.0;
  unsigned seed = 1;             ///< sensor noise
  int snapshot_count = 6;        ///< paths kept at several moments for the figures
};

enum class SimStatus { GoalReached, StoppedBlocked, Timeout, Collision };
/// "goal_reached", "stopped_blocked", "timeout", "collision".
std::string to_string(SimStatus status);

struct DeformationEvent {
  double t = 0.0;                       ///< [s]
  double sigma_a = 0.0, sigma_b = 0.0;  ///< interval on the global path [units of s]
  int iterations = 0;
  Status status = Status::CollisionFree;
  double compute_time = 0.0;  ///< [s]
};

/// A replan during the run (reactive::ReplanReport, with its time).
struct ReplanEvent {
  double t = 0.0;  ///< [s]
  reactive::ReplanReason reason = reactive::ReplanReason::IntervalBlocked;
  bool planned = false;
  double planning_time = 0.0;  ///< [s] wall-clock
  std::string message;         ///< why nothing was found
  Vec2 position = Vec2::Zero();  ///< the robot's true position then [m]
};

/// A stretch of time the robot was held or waited, and why.
struct HoldEvent {
  double start = 0.0, end = 0.0;  ///< [s]
  reactive::Hold reason = reactive::Hold::None;
};

/// A turn on the spot to look where no sensor had (reactive.look_around).
struct LookEvent {
  double start = 0.0, end = 0.0;  ///< [s]
  double angle = 0.0;             ///< signed, out and then back [rad]
  Vec2 position = Vec2::Zero();   ///< the robot's true position [m]
};

struct SimulationInput {
  std::shared_ptr<const KinematicModel> model;
  std::vector<Body> bodies;
  Path planned;                     ///< the initial path, planned on what was known
  std::vector<Vec2> static_points;  ///< the known obstacles, as points
  std::vector<Polygon> static_solids;  ///< known polygons, solid (ObstaclePoints::setSolids)
  double static_point_extent = 0.0;    ///< what a known point stands for [m] (setPointExtent)
  World world;                      ///< the true obstacles
  std::vector<LaserSettings> lasers = {LaserSettings{}};  ///< every sensor, each at its rate
  /// Asked for a new path when the robot is stuck (Controller::setReplanner); empty: none.
  reactive::Replanner replanner;
  Localization localization;
  DeformationSettings deformation;
  reactive::ReactiveSettings reactive;
  reactive::FollowerSettings follower;
  SimulationSettings simulation;
};

struct Trace {
  SimStatus status = SimStatus::Timeout;
  std::string message;
  std::vector<double> t;            ///< simulation times [s]
  Mat q;                            ///< true configurations, n x t.size()
  Mat q_estimated;                  ///< the robot's estimates, n x t.size()
  std::vector<double> speed_scale;  ///< 0 while stopped
  std::vector<double> clearance;       ///< per step: true footprints to the true world [m]
  std::vector<double> tracking_error;  ///< per step: estimated position to the reference [m]
  std::vector<HoldEvent> holds;        ///< every hold or wait, with its reason
  std::vector<ReplanEvent> replans;    ///< every replan
  std::vector<LookEvent> looks;        ///< every turn on the spot to look
  Path planned;
  Path final_path;
  std::vector<DeformationEvent> deformations;
  std::vector<std::pair<double, Path>> snapshots;  ///< (time, current path)
  std::vector<Vec2> scan_points;                   ///< every scan point seen, thinned to 5 cm [m]
  double min_clearance = 0.0;        ///< true footprints against the true obstacles [m]
  double time_to_goal = 0.0;         ///< [s], the end time when the goal is not reached
  double max_tracking_error = 0.0;   ///< estimated position against the reference [m]
  double max_abs_bound_ratio = 0.0;  ///< max |q_i| / bound over the bounded coordinates
  int stops = 0;                     ///< times the robot was brought to a stop
  double compute_time = 0.0;         ///< deformation time in total [s]
};

/// One RK4 step of the true robot, q' = sum_{i<k} u_i X_i(q), with the inputs u held over dt
/// (B: an n x n scratch matrix).
void integrate(const KinematicModel& model, Vec& q, const Vec& u, double dt, Mat& B);

/// Runs the simulation: a reactive::Controller is called every dt with the localisation's
/// estimate and, at the laser's rate, a scan of the true world; its inputs drive the true robot
/// (RK4). progress(fraction of the path done, time) is called now and then.
Trace simulate(const SimulationInput& input,
               const std::function<void(double, double)>& progress = {});

}  // namespace pathdeform::sim
