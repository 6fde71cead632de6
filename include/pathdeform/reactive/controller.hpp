#pragma once
/// The reactive controller (spec §13) with one call per control cycle: follow the global path,
/// deform an interval ahead of the robot away from the obstacles its sensors find, stop before
/// the interval while it is still in collision, and hold the robot still when a protective
/// check fails. Shaped like Ruckig: construct once, then `update(input, output)` every
/// `period` seconds; the status says what happened.
///
///   reactive::Controller controller(model, bodies, settings, path, known, 0.05);
///   reactive::ControllerInput in;  reactive::ControllerOutput out;
///   every 50 ms:  in.t = now; in.q = pose estimate; in.scan = points, in.has_scan = fresh;
///                 if (controller.update(in, out) == ...)  send out.u to the wheels
///
/// After warm-up, update allocates nothing for a scan of a given size (tests/test_controller).

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "pathdeform/reactive/follower.hpp"
#include "pathdeform/reactive/free_space.hpp"
#include "pathdeform/reactive/navigator.hpp"

namespace pathdeform::reactive {

/// The controller's own settings: the nominal speed and the protective stops. Every other
/// setting is the deformation's, the navigator's or the follower's.
struct ControllerSettings {
  double speed = 0.5;            ///< nominal speed of the reference [m/s]
  double goal_tolerance = 0.15;  ///< position error at the goal [m]
  double blocked_timeout = 6.0;  ///< held or stopped before a blocked interval this long [s]
  double stop_margin = 0.2;      ///< the robot stops this far before the interval [units of s]
  double slow_down = 0.6;        ///< the reference slows over this distance before a stop [s]
  /// [I] Collision monitor: the robot is held still when its next step, from its estimate at
  /// the commanded inputs, would bring its footprint closer than this to a point it knows (map
  /// or remembered scans) and closer than it is now [m]; 0 turns the monitor off.
  double safety_distance = 0.02;
  /// [I] Held still when the estimated position is farther than this from the reference [m];
  /// 0 turns the check off. (A step that would take the hitch angle past its bound is always
  /// refused.)
  double max_tracking_error = 0.5;
};

/// Every setting of a controller.
struct ControllerConfig {
  DeformationSettings deformation;
  ReactiveSettings reactive;
  FollowerSettings follower;
  ControllerSettings controller;
};

/// What the robot knows before it moves (the map its path was planned on).
struct KnownObstacles {
  std::vector<Vec2> points;     ///< obstacle points [m], world frame
  std::vector<Polygon> solids;  ///< polygons whose interior is an obstacle (ObstaclePoints::setSolids)
  double point_extent = 0.0;    ///< what one point stands for, e.g. half a map cell's diagonal [m]
};

enum class ControllerStatus {
  Working,      ///< following the path (perhaps slowing before an interval)
  GoalReached,  ///< at the end of the path within goal_tolerance: inputs zero
  Held,         ///< held still this cycle: see `hold`
  Blocked,      ///< stopped for good: the replans are spent (reactive.max_replans), or none is set
                ///< when held longer than blocked_timeout; inputs zero from then on
  InvalidInput  ///< the input was refused (see `message`): inputs zero
};
/// "working", "goal_reached", "held", "blocked", "invalid_input".
std::string to_string(ControllerStatus status);

/// Why the robot is held still (or waits).
enum class Hold {
  None,
  IntervalAhead,     ///< waiting before an interval that is still in collision
  TrackingError,     ///< the estimate is farther than max_tracking_error from the reference
  CollisionMonitor,  ///< the next step would come within safety_distance of a known point
  CoordinateBound,   ///< the next step would take an unactuated coordinate past its bound
  Unseen,            ///< the path ahead, or the next step, sweeps space no sensor observed
  AtGoal
};
/// A short sentence naming the setting concerned.
const char* describe(Hold hold);
/// "none", "interval_ahead", "tracking_error", "collision_monitor", "coordinate_bound",
/// "unseen", "at_goal".
const char* to_string(Hold hold);

struct ControllerInput {
  double t = 0.0;               ///< time [s], non-decreasing from one call to the next
  Vec q;                        ///< estimated configuration (n)
  bool has_scan = false;        ///< `scan` is a new scan: run a perception cycle
  std::span<const Vec2> scan;   ///< its points in the world frame [m] (finite)
  /// The laser scans the points came from (with has_scan): their beams mark the space they
  /// crossed as observed (FreeSpace). Points without a scan here (another kind of sensor)
  /// are obstacles but observe nothing.
  std::span<const LaserScan> scans;
};

/// Why the controller asked for a new path.
enum class ReplanReason {
  Unseen,           ///< waited reactive.unseen_wait before unobserved space
  IntervalBlocked,  ///< the deformation could not clear the interval within blocked_timeout
  Held              ///< a protective stop lasted blocked_timeout
};
/// "unseen", "interval_blocked", "held".
const char* to_string(ReplanReason reason);

/// What the controller asks of a replanner: a path from where the robot stands to the goal,
/// on what it knows.
struct ReplanRequest {
  double t = 0.0;
  Vec start;                  ///< the robot's estimated configuration (n)
  Vec goal;                   ///< the end of the global path (n)
  ReplanReason reason = ReplanReason::IntervalBlocked;
  int attempt = 1;  ///< 1 for the first replan of the run, 2 for the next...
  std::span<const Vec2> known_points;  ///< the known and the remembered scan points [m]
  /// With reactive.require_seen, where the robot may drive backwards or turn on the spot
  /// (planning::PlanningWorld::may_reverse): within reactive.seen_range of `start`, only where
  /// every body's footprint lies in space observed within reactive.memory (the sensors need
  /// not look backwards); farther, anywhere (a forward sensor will have looked before the
  /// robot gets there, and the controller checks again). Empty without require_seen. Valid
  /// during the call only.
  std::function<bool(ConstVecRef)> may_reverse;
};
struct ReplanResult {
  bool planned = false;
  Path path;            ///< from start to goal, admissible, when planned
  std::string message;  ///< why not, when not planned
};
/// Called from update while the robot holds still (it may take the planner's time budget).
using Replanner = std::function<ReplanResult(const ReplanRequest&)>;

/// A replan made during an update.
struct ReplanReport {
  bool ran = false;
  ReplanReason reason = ReplanReason::IntervalBlocked;
  bool planned = false;
  double planning_time = 0.0;  ///< [s] wall-clock
  std::string message;         ///< the replanner's message when it found nothing
};

struct ControllerOutput {
  ControllerStatus status = ControllerStatus::InvalidInput;
  Vec u;                    ///< commanded inputs (k); zero unless Working
  double speed_scale = 0.0; ///< the reference's rate as a fraction of full speed (0: waiting)
  double progress = 0.0;    ///< where the reference is on the path, sigma [units of s]
  Vec reference;            ///< the reference configuration the inputs steer to (n)
  Hold hold = Hold::None;
  int hold_coordinate = -1;   ///< for CoordinateBound: the coordinate's index
  double held_since = -1.0;   ///< [s] while held, else -1
  CycleReport cycle;          ///< this call's perception cycle (`ran` false without a scan)
  ReplanReport replan;        ///< a replan made this call (`ran` false otherwise)
  /// Turning on the spot to look where no sensor has (reactive.look_around): the signed angle
  /// of this look [rad] while it lasts, else 0. The status is Working.
  double looking = 0.0;
  const char* message = "";   ///< for InvalidInput: the field and the reason
};

class Controller {
 public:
  /// period: how often update is called [s] (the reference advances by it, the collision
  /// monitor looks this far ahead). Throws std::invalid_argument on bad settings or sizes.
  Controller(const KinematicModel& model, std::vector<Body> bodies, const ControllerConfig& config,
             Path global, KnownObstacles known, double period);
  // Not copied or moved: it keeps a function that refers to it (explained_).
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  /// One control cycle. Returns output.status.
  ControllerStatus update(const ControllerInput& input, ControllerOutput& output);

  /// The replanner called when the robot is stuck (at most reactive.max_replans times); none:
  /// a stuck robot is Blocked at once.
  void setReplanner(Replanner replanner) { replanner_ = std::move(replanner); }
  /// Replans made so far.
  int replans() const { return replans_; }
  /// The space the sensors observed.
  const FreeSpace& observedSpace() const { return seen_; }

  /// The current path (the global path with its deformed intervals).
  const Path& path() const { return nav_.path(); }
  /// The reference's abscissa after the last update (where the next one starts) [units of s].
  double progress() const { return sigma_; }
  /// Whether the reference is at the end of the path and q_est within goal_tolerance of it.
  bool atGoal(ConstVecRef q_est) const;
  /// Times the robot was brought to a stop (waiting or held).
  int stops() const { return stops_; }
  /// Times the robot turned on the spot to look (reactive.look_around).
  int looks() const { return looks_; }
  const ReactiveNavigator& navigator() const { return nav_; }
  const KinematicModel& model() const { return model_; }
  double period() const { return period_; }

 private:
  bool approaches(ConstVecRef q_est, ConstVecRef ahead) const;
  bool observed(ConstVecRef q, double since);
  bool observed(ConstVecRef q, double since, double margin);
  double coverTime(ConstVecRef q, double since, double margin);
  double observedUntil(double since);
  void markBody(double t, ConstVecRef q, double margin, double since);
  bool replan(double t, const Vec& q_est, ReplanReason reason, ControllerOutput& out);
  double turnRate(ConstVecRef q);
  bool startLook(const Vec& q_est, double since);
  bool look(const Vec& q_est, double since, ControllerOutput& out);
  void resetPath();
  int pastABound(ConstVecRef q_est, ConstVecRef ahead) const;
  void step(ConstVecRef q, const Vec& u, double dt, Vec& out);

  const KinematicModel& model_;
  ControllerSettings settings_;
  ReactiveSettings reactive_;
  double period_;
  ReactiveNavigator nav_;
  PathFollower follower_;
  Mat inputs_;  // recoverInputs of the current path
  std::vector<bool> actuated_;
  std::vector<CoordinateBound> bounds_;
  double sigma_ = 0.0;
  double last_t_ = -std::numeric_limits<double>::infinity();
  bool blocked_ = false, stopped_ = false;
  double stopped_since_ = -1.0, held_since_ = -1.0;
  Hold last_hold_ = Hold::None;
  int last_hold_coordinate_ = -1;
  int stops_ = 0;
  // Never blind: the observed space, and how long the robot has waited before unseen space.
  FreeSpace seen_;
  std::function<bool(const Vec2&)> explained_;  // see the constructor
  bool started_ = false, terminal_ = false;  // terminal: Blocked for good
  double blocked_since_ = -1.0;
  double unseen_since_ = -1.0;
  // observedUntil's answers per path sample (FreeSpace::coverTime), for this key.
  struct CoverKey {
    long path = -1, points = -1;
    std::uint64_t grid = 0;
    bool operator==(const CoverKey&) const = default;
  };
  CoverKey cover_key_;
  double tail_seconds_ = 0.0;  // reactive.cycle_budget: the cycle's time after the deformation
  std::vector<double> cover_time_;
  Replanner replanner_;
  int replans_ = 0;
  // Looking around (reactive.look_around): the input that turns every body on the spot about
  // frame 0 (-1: none), the widest field of view of the scans so far, and the look under way.
  int turn_input_ = -1;
  double reach_ = 0.0;  // farthest body vertex from frame 0's origin [m]
  double fov_ = 0.0;
  struct Look {
    bool active = false;
    double start = 0.0;            // frame 0's heading when it began [rad]
    double angle = 0.0;            // its first target, signed [rad]
    double targets[3] = {};        // headings to turn to, relative to start [rad]
    int count = 0, next = 0;
  } look_;
  Vec look_q_;  // where the last look was made, if looked_
  bool looked_ = false;
  int looks_ = 0;
  Vec goal_;
  // Workspace, sized once.
  Vec ahead_, k1_, k2_, k3_, k4_, x_;
  Mat B_;
  Mat3X J_;
  std::vector<Vec2> corners_;
};

}  // namespace pathdeform::reactive
