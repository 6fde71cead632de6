// pathdeform_node: the reactive controller (reactive::Controller) on ROS 1 topics. A thin
// driver: it turns messages into the controller's plain input, calls update once per cycle
// and turns the output back into messages (docs/ros.md has the topics and parameters).

#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/transform_listener.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <optional>
#include <unordered_set>

#include "conversions.hpp"
#include "parameters.hpp"
#include "pathdeform/app/run.hpp"
#include "pathdeform/io/map_file.hpp"
#include "pathdeform/io/scenario.hpp"

namespace pathdeform::rosio {
namespace {

constexpr int kExitBadInput = 2;

double wrap(double a) { return std::remainder(a, 2.0 * M_PI); }

class ControllerNode {
 public:
  ControllerNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, io::Scenario scenario)
      : nh_(nh), scenario_(std::move(scenario)), listener_(tf_) {
    const KinematicModel& model = *scenario_.model;
    pnh.param<std::string>("map_frame", map_frame_, "map");
    pnh.param<std::string>("base_frame", base_frame_, "base_link");
    pnh.param("pose_timeout", pose_timeout_, 0.5);
    pnh.param<std::string>("pose_source", pose_source_, "odom");
    pnh.param("period", period_, scenario_.simulation.dt);
    pnh.param("tf_timeout", tf_timeout_, 0.2);
    pnh.param("path_every", path_every_, 5);
    pnh.param("synchronous", synchronous_, false);
    pnh.param("sync_timeout", sync_timeout_, 10.0);
    if (!(period_ > 0.0 && period_ < 10.0)) fail("~period: must be in (0, 10) s");
    // In real time a cycle must end within its period: unless the scenario sets
    // reactive.cycle_budget, the deformation gets half of it. Lockstep keeps none, so that
    // the run is the same on any machine.
    if (!synchronous_ && !std::isfinite(scenario_.reactive.cycle_budget))
      scenario_.reactive.cycle_budget = 0.5 * period_;
    if (!(tf_timeout_ >= 0.0 && tf_timeout_ <= 10.0)) fail("~tf_timeout: must be in [0, 10] s");
    if (!(pose_timeout_ > 0.0)) fail("~pose_timeout: must be positive");
    if (pose_source_ != "odom" && pose_source_ != "tf") fail("~pose_source: must be odom or tf");
    if (pnh.hasParam("joints") && !pnh.getParam("joints", joints_))
      fail("~joints: must be a list of joint names");
    if (!pnh.hasParam("joints")) joints_ = jointNames(model);
    if (static_cast<int>(joints_.size()) != model.n() - 3)
      fail("~joints: one name per coordinate past theta (" + std::to_string(model.n() - 3) + ")");
    std::vector<std::string> topics;
    if (pnh.hasParam("scan_topics") && !pnh.getParam("scan_topics", topics))
      fail("~scan_topics: must be a list of topic names");
    if (!pnh.hasParam("scan_topics"))
      for (std::size_t i = 0; i < scenario_.sensors.size(); ++i)
        topics.push_back(scanTopic(static_cast<int>(i)));
    pending_.resize(topics.size());
    joint_value_.assign(joints_.size(), 0.0);
    joint_seen_.assign(joints_.size(), false);

    cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 10);
    status_pub_ = pnh.advertise<diagnostic_msgs::DiagnosticStatus>("status", 50);
    path_pub_ = pnh.advertise<nav_msgs::Path>("path", 1, true);
    config_pub_ = pnh.advertise<std_msgs::Float64MultiArray>("configurations", 10, true);
    marker_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("markers", 2);
    if (scenario_.map) {  // the known map, latched for rviz and any late subscriber
      map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
      nav_msgs::OccupancyGrid grid;
      grid.header.frame_id = map_frame_;
      grid.header.stamp = ros::Time::now();
      grid.info.map_load_time = grid.header.stamp;
      setOccupancyGrid(*scenario_.map, grid);
      map_pub_.publish(grid);
    }
    // No Nagle delay on the control loop's messages (roscpp's default leaves it on).
    const auto fast = ros::TransportHints().tcpNoDelay();
    // The sensors on their own queue, drained at the start of every cycle (and, with
    // ~synchronous, until the cycle's own scans and joint states are in).
    ros::NodeHandle sensors(nh_);
    sensors.setCallbackQueue(&sensor_queue_);
    for (std::size_t i = 0; i < topics.size(); ++i)
      scan_subs_.push_back(sensors.subscribe<sensor_msgs::LaserScan>(
          topics[i], 5,
          boost::function<void(const sensor_msgs::LaserScan::ConstPtr&)>(
              [this, i](const sensor_msgs::LaserScan::ConstPtr& m) { onScan(i, *m); }),
          ros::VoidConstPtr(), fast));
    if (!joints_.empty())
      joint_sub_ = sensors.subscribe("joint_states", 20, &ControllerNode::onJoints, this, fast);
    if (synchronous_ && topics.size() != scenario_.sensors.size())
      fail("~synchronous: needs one scan topic per scenario sensor (their rates)");
    next_due_.assign(topics.size(), 0.0);
    goal_sub_ = nh_.subscribe("move_base_simple/goal", 1, &ControllerNode::onGoal, this);
    if (pose_source_ == "odom") {
      odom_sub_ = nh_.subscribe("odom", 20, &ControllerNode::onOdometry, this, fast);
    } else {
      timer_ = nh_.createTimer(ros::Duration(period_), [this](const ros::TimerEvent&) { onTimer(); });
    }

    // The path to follow: the scenario's, or one planned from the first pose to its goal.
    if (scenario_.initial_path.sampleCount() > 0)
      global_ = scenario_.initial_path;
    else if (scenario_.goal)
      goal_ = scenario_.goal;
    q_ = Vec::Zero(model.n());
    ROS_INFO_STREAM("pathdeform_node: " << model.name() << ", " << topics.size() << " scan topic(s), pose from "
                                        << pose_source_ << ", period " << period_ << " s");
  }

 private:
  // Bad parameters: main reports them and exits 2.
  [[noreturn]] static void fail(const std::string& why) { throw std::invalid_argument(why); }

  bool lookup(const std::string& frame, const ros::Time& stamp, Pose2& X) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(tf_timeout_);
    std::string error;
    while (!tf_.canTransform(map_frame_, frame, stamp, &error)) {
      if (std::chrono::steady_clock::now() >= until) {
        ROS_WARN_STREAM_THROTTLE(2.0, "pathdeform_node: no transform " << map_frame_ << " <- " << frame
                                                                       << ": " << error);
        return false;
      }
      ros::WallDuration(0.001).sleep();
    }
    X = poseOf(tf_.lookupTransform(map_frame_, frame, stamp).transform);
    return true;
  }

  void onScan(std::size_t sensor, const sensor_msgs::LaserScan& msg) {
    Pose2 X_WL;
    if (!lookup(msg.header.frame_id, msg.header.stamp, X_WL)) return;
    Pending& p = pending_[sensor];
    p.points.clear();
    try {
      p.scan = scanInWorld(msg, X_WL, p.ranges, p.points);
    } catch (const std::invalid_argument& e) {
      ROS_WARN_STREAM_THROTTLE(2.0, "pathdeform_node: scan refused: " << e.what());
      p.fresh = false;
      return;
    }
    p.fresh = true;
    p.stamp = msg.header.stamp;
    ++scans_seen_;
  }

  void onJoints(const sensor_msgs::JointState& msg) {
    joints_stamp_ = msg.header.stamp;
    for (std::size_t i = 0; i < msg.name.size() && i < msg.position.size(); ++i)
      for (std::size_t j = 0; j < joints_.size(); ++j)
        if (msg.name[i] == joints_[j] && std::isfinite(msg.position[i])) {
          joint_value_[j] = msg.position[i];
          joint_seen_[j] = true;
        }
  }

  void onGoal(const geometry_msgs::PoseStamped& msg) {
    Pose2 X_WG = poseOf(msg.pose);
    if (!msg.header.frame_id.empty() && msg.header.frame_id != map_frame_) {
      Pose2 X_WF;
      if (!lookup(msg.header.frame_id, ros::Time(0), X_WF)) return;
      X_WG = compose(X_WF, X_WG);
    }
    Vec goal = Vec::Zero(scenario_.model->n());  // trailers straight, wheels straight
    goal[0] = X_WG.origin.x();
    goal[1] = X_WG.origin.y();
    goal[2] = X_WG.heading;
    if (!goal.allFinite()) {
      ROS_WARN("pathdeform_node: goal refused: not finite");
      return;
    }
    ROS_INFO_STREAM("pathdeform_node: new goal (" << goal[0] << ", " << goal[1] << ", " << goal[2] << ")");
    goal_ = goal;
    controller_.reset();  // a new path is planned at the next cycle
    global_ = Path();
    plan_failure_.clear();
  }

  void onOdometry(const nav_msgs::Odometry& msg) {
    if (!msg.child_frame_id.empty() && msg.child_frame_id != base_frame_) {
      ROS_WARN_STREAM_THROTTLE(2.0, "pathdeform_node: odometry of " << msg.child_frame_id << ", not of ~base_frame "
                                                                    << base_frame_ << ": ignored");
      return publishHold(msg.header.stamp, "odometry of another frame");
    }
    Pose2 X = poseOf(msg.pose.pose);
    if (!msg.header.frame_id.empty() && msg.header.frame_id != map_frame_) {
      Pose2 X_WO;
      if (!lookup(msg.header.frame_id, ros::Time(0), X_WO)) return publishHold(msg.header.stamp);
      X = compose(X_WO, X);
    }
    cycle(msg.header.stamp, X);
  }

  void onTimer() {
    const ros::Time now = ros::Time::now();
    Pose2 X;
    if (!lookup(base_frame_, ros::Time(0), X)) return publishHold(now, "no transform to ~base_frame");
    // A pose that stopped coming (a localisation that died) holds the robot.
    const ros::Time stamp = tf_.lookupTransform(map_frame_, base_frame_, ros::Time(0)).header.stamp;
    if ((now - stamp).toSec() > pose_timeout_)
      return publishHold(now, "the pose is older than ~pose_timeout");
    cycle(now, X);
  }

  void publishHold(const ros::Time& stamp, const std::string& why = "") {
    cmd_pub_.publish(geometry_msgs::Twist());
    CycleStatus s;
    s.t = stamp.toSec();
    s.status = "waiting";
    s.message = why;
    s.path_version = path_version_;
    diagnostic_msgs::DiagnosticStatus msg;
    setStatus(s, msg);
    status_pub_.publish(msg);
  }

  // Plans from q to the goal on what is known (the scenario and the scans seen so far).
  bool planTo(const Vec& goal, const ros::Time& stamp) {
    io::Scenario sc = scenario_;
    sc.start = q_;
    Vec g = goal;
    if (g.size() >= 3) g[2] = q_[2] + wrap(g[2] - q_[2]);  // the branch nearest the heading
    sc.goal = g;
    sc.initial_path = Path();
    std::vector<Vec2> seen;  // the latest scan of every sensor
    for (const Pending& p : pending_) seen.insert(seen.end(), p.points.begin(), p.points.end());
    const planning::PlanResult plan = app::planScenario(sc, seen);
    if (plan.status != planning::PlanStatus::Planned) {
      plan_failure_ = "planning failed: " + planning::to_string(plan.status) + ": " + plan.message;
      ROS_ERROR_STREAM("pathdeform_node: " << plan_failure_);
      (void)stamp;
      return false;
    }
    ROS_INFO_STREAM("pathdeform_node: planned " << plan.path.length() << " (units of s) in "
                                                << plan.planning_time << " s");
    global_ = plan.path;
    return true;
  }

  void startController() {
    // What the map shows; the controller remembers the scans itself (reactive.memory).
    controller_ = std::make_unique<reactive::Controller>(*scenario_.model, scenario_.bodies,
                                                         app::controllerConfig(scenario_), global_,
                                                         app::controllerKnowledge(scenario_), period_);
    controller_->setReplanner(app::replanner(scenario_));
    publishPath(ros::Time::now());
  }

  void publishPath(const ros::Time& stamp) {
    nav_msgs::Path path;
    path.header.frame_id = map_frame_;
    path.header.stamp = stamp;
    setPathMsg(*scenario_.model, controller_->path(), path_every_, path);
    path_pub_.publish(path);
    std_msgs::Float64MultiArray config;
    setConfigurations(controller_->path(), config);
    config_pub_.publish(config);
    ++path_version_;
  }

  // With ~synchronous (the lockstep simulator), the scans due at `stamp` by the scenario's
  // sensor rates (each from t = 0, every 1 / rate, as the simulator takes them) and the joint
  // states of `stamp`: the run does not depend on which message arrives first.
  bool awaitSensors(const ros::Time& stamp) {
    sensor_queue_.callAvailable();
    if (!synchronous_) return true;
    const double t = stamp.toSec();
    std::vector<bool> due(pending_.size(), false);
    for (std::size_t i = 0; i < pending_.size(); ++i)
      if (t >= next_due_[i] - 1e-9) {
        due[i] = true;
        next_due_[i] += 1.0 / scenario_.sensors[i].rate;
      }
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(sync_timeout_);
    auto ready = [&] {
      for (std::size_t i = 0; i < pending_.size(); ++i)
        if (due[i] && !(pending_[i].fresh && std::abs((pending_[i].stamp - stamp).toSec()) < 1e-6)) return false;
      return joints_.empty() || std::abs((joints_stamp_ - stamp).toSec()) < 1e-6;
    };
    while (!ready()) {
      if (std::chrono::steady_clock::now() > until || !ros::ok()) return false;
      sensor_queue_.callAvailable(ros::WallDuration(0.001));
    }
    return true;
  }

  void cycle(const ros::Time& stamp, const Pose2& X_WB) {
    if (!awaitSensors(stamp)) return publishHold(stamp, "~synchronous: the scans or joint states of this cycle did not come");
    auto started = std::chrono::steady_clock::now();
    const KinematicModel& model = *scenario_.model;
    // The configuration: frame 0's pose, the heading continued from the last estimate (ROS
    // wraps yaw, the path does not), then the joints.
    const double reference_heading =
        have_q_ ? q_[2] : (global_.sampleCount() > 0 ? global_.front()[2] : X_WB.heading);
    q_[0] = X_WB.origin.x();
    q_[1] = X_WB.origin.y();
    q_[2] = reference_heading + wrap(X_WB.heading - reference_heading);
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      if (!joint_seen_[j]) return publishHold(stamp, "no joint_states for " + joints_[j] + " yet");
      q_[3 + static_cast<Eigen::Index>(j)] = joint_value_[j];
    }
    if (!joints_.empty() && (stamp - joints_stamp_).toSec() > pose_timeout_)
      return publishHold(stamp, "joint_states older than ~pose_timeout");
    have_q_ = true;

    scan_points_.clear();
    scans_.clear();
    for (Pending& p : pending_)
      if (p.fresh) {
        scan_points_.insert(scan_points_.end(), p.points.begin(), p.points.end());
        scans_.push_back(p.scan);
      }

    if (!controller_) {
      if (!plan_failure_.empty()) return publishStatusOnly(stamp, "blocked", plan_failure_);
      if (global_.sampleCount() == 0) {
        if (!goal_) return publishHold(stamp, "no path and no goal: send one on move_base_simple/goal");
        // The plan knows the map and what the sensors see now: wait for a scan from each.
        for (const Pending& p : pending_)
          if (!p.fresh) return publishHold(stamp, "waiting for a first scan on every sensor");
        if (!planTo(*goal_, stamp)) return publishStatusOnly(stamp, "blocked", plan_failure_);
      }
      startController();
      // The cycle's cost leaves the planning out (planTo logs its time).
      started = std::chrono::steady_clock::now();
    }

    input_.t = stamp.toSec();
    input_.q = q_;
    input_.has_scan = !scans_.empty();
    input_.scan = scan_points_;
    input_.scans = scans_;
    const auto update_start = std::chrono::steady_clock::now();
    const reactive::ControllerStatus status = controller_->update(input_, output_);
    const double update_time =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - update_start).count();
    if (input_.has_scan)
      for (Pending& p : pending_) p.fresh = false;
    geometry_msgs::Twist twist;
    if (status == reactive::ControllerStatus::Working) setTwist(output_.u, twist);
    cmd_pub_.publish(twist);

    const bool changed = output_.cycle.deformed || output_.cycle.new_interval ||
                         (output_.replan.ran && output_.replan.planned);
    if (changed) publishPath(stamp);
    if (output_.cycle.ran && output_.cycle.sigma_b > output_.cycle.sigma_a)
      interval_ = std::make_pair(output_.cycle.sigma_a, output_.cycle.sigma_b);
    if (input_.has_scan && marker_pub_.getNumSubscribers() > 0) {
      visualization_msgs::MarkerArray markers;
      setMarkers(model, scenario_.bodies, q_, controller_->path(), interval_, map_frame_, markers);
      for (auto& m : markers.markers) m.header.stamp = stamp;
      marker_pub_.publish(markers);
    }
    const double error = output_.reference.size() >= 2
                             ? (q_.head<2>() - output_.reference.head<2>()).norm()
                             : 0.0;
    const double cost =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    diagnostic_msgs::DiagnosticStatus msg;
    CycleStatus cs = cycleStatus(input_.t, output_, controller_->stops(), error, cost);
    cs.update_time = update_time;
    cs.reference = controller_->path().at(controller_->progress()).head<2>();
    cs.path_version = path_version_;
    setStatus(cs, msg);
    status_pub_.publish(msg);
    cycle_costs_.push_back(cost);
    node_costs_.push_back(cost - update_time);
    if (cycle_costs_.size() == 500) logCosts();
  }

  void publishStatusOnly(const ros::Time& stamp, const std::string& status, const std::string& why) {
    cmd_pub_.publish(geometry_msgs::Twist());
    CycleStatus s;
    s.t = stamp.toSec();
    s.status = status;
    s.message = why;
    s.path_version = path_version_;
    diagnostic_msgs::DiagnosticStatus msg;
    setStatus(s, msg);
    status_pub_.publish(msg);
  }

  // The node's cost per cycle (conversions, update, publishing), every 500 cycles.
  // The node's cost per cycle (conversions, update, publishing) and its own part (without
  // update), every 500 cycles.
  void logCosts() {
    for (std::vector<double>* v : {&cycle_costs_, &node_costs_}) std::sort(v->begin(), v->end());
    const auto at = [](const std::vector<double>& c, double f) {
      return 1e3 * c[std::min(c.size() - 1, static_cast<std::size_t>(f * static_cast<double>(c.size())))];
    };
    ROS_INFO("pathdeform_node: %zu cycles: median %.3f ms, p99 %.3f ms, max %.3f ms; the node's "
             "part without update: median %.3f ms, p99 %.3f ms, max %.3f ms",
             cycle_costs_.size(), at(cycle_costs_, 0.5), at(cycle_costs_, 0.99), 1e3 * cycle_costs_.back(),
             at(node_costs_, 0.5), at(node_costs_, 0.99), 1e3 * node_costs_.back());
    cycle_costs_.clear();
    node_costs_.clear();
  }

  struct Pending {
    bool fresh = false;
    ros::Time stamp;
    std::vector<double> ranges;
    std::vector<Vec2> points;
    reactive::LaserScan scan;
  };

  ros::NodeHandle& nh_;
  io::Scenario scenario_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  std::string map_frame_, base_frame_, pose_source_;
  double period_ = 0.02, tf_timeout_ = 0.2, pose_timeout_ = 0.5, sync_timeout_ = 10.0;
  bool synchronous_ = false;
  ros::CallbackQueue sensor_queue_;
  std::vector<double> next_due_;  // ~synchronous: when each sensor's next scan is due [s]
  ros::Time joints_stamp_;
  long path_version_ = 0;
  int path_every_ = 5;
  std::vector<std::string> joints_;
  std::vector<double> joint_value_;
  std::vector<bool> joint_seen_;
  ros::Publisher cmd_pub_, status_pub_, path_pub_, config_pub_, marker_pub_, map_pub_;
  std::vector<ros::Subscriber> scan_subs_;
  ros::Subscriber joint_sub_, goal_sub_, odom_sub_;
  ros::Timer timer_;

  std::vector<Pending> pending_;
  long scans_seen_ = 0;
  std::optional<Vec> goal_;
  std::string plan_failure_;
  Path global_;
  std::unique_ptr<reactive::Controller> controller_;
  Vec q_;
  bool have_q_ = false;
  std::optional<std::pair<double, double>> interval_;
  std::vector<Vec2> scan_points_;
  std::vector<reactive::LaserScan> scans_;
  reactive::ControllerInput input_;
  reactive::ControllerOutput output_;
  std::vector<double> cycle_costs_, node_costs_;
};

}  // namespace
}  // namespace pathdeform::rosio

int main(int argc, char** argv) {
  ros::init(argc, argv, "pathdeform");
  ros::NodeHandle nh, pnh("~");
  std::string file;
  if (!pnh.getParam("scenario", file) || file.empty()) {
    ROS_FATAL("pathdeform_node: ~scenario: the scenario file (robot, settings, map, path) is required");
    return pathdeform::rosio::kExitBadInput;
  }
  try {
    pathdeform::io::Scenario scenario =
        pathdeform::rosio::loadScenario(file, pathdeform::rosio::overridesParam(pnh));
    std::string map_file;
    if (pnh.getParam("map", map_file) && !map_file.empty()) {  // overrides the scenario's map
      scenario.map = std::make_shared<const pathdeform::maps::OccupancyMap>(pathdeform::io::loadMap(map_file));
      scenario.map_file = map_file;
    }
    if (scenario.model->k() != 2)
      throw pathdeform::io::ScenarioError("robot.model: the node drives models with two inputs");
    pathdeform::rosio::ControllerNode node(nh, pnh, std::move(scenario));
    ros::spin();
  } catch (const pathdeform::io::ScenarioError& e) {
    ROS_FATAL_STREAM("pathdeform_node: " << e.what());
    return pathdeform::rosio::kExitBadInput;
  } catch (const std::invalid_argument& e) {
    ROS_FATAL_STREAM("pathdeform_node: " << e.what());
    return pathdeform::rosio::kExitBadInput;
  }
  return 0;
}
