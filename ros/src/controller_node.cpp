// pathdeform_node: the reactive controller (reactive::Controller) on ROS 1 topics. A thin
// driver: it turns messages into the controller's plain input, calls update once per cycle
// and turns the output back into messages (docs/ros.md has the topics and parameters).

#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/transform_listener.h>

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <optional>
#include <unordered_set>

#include "conversions.hpp"
#include "pathdeform/app/run.hpp"
#include "pathdeform/io/map_file.hpp"
#include "pathdeform/io/scenario.hpp"

namespace pathdeform::rosio {
namespace {

constexpr int kExitBadInput = 2;
constexpr double kSeenCell = 0.05;  // remembered scan points are thinned to one per 5 cm cell [m]

double wrap(double a) { return std::remainder(a, 2.0 * M_PI); }

class ControllerNode {
 public:
  ControllerNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, io::Scenario scenario)
      : nh_(nh), scenario_(std::move(scenario)), listener_(tf_) {
    const KinematicModel& model = *scenario_.model;
    pnh.param<std::string>("map_frame", map_frame_, "map");
    pnh.param<std::string>("pose_source", pose_source_, "odom");
    pnh.param("period", period_, scenario_.simulation.dt);
    pnh.param("tf_timeout", tf_timeout_, 0.2);
    pnh.param("path_every", path_every_, 5);
    if (!(period_ > 0.0 && period_ < 10.0)) fail("~period: must be in (0, 10) s");
    if (!(tf_timeout_ >= 0.0 && tf_timeout_ <= 10.0)) fail("~tf_timeout: must be in [0, 10] s");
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
    for (std::size_t i = 0; i < topics.size(); ++i)
      scan_subs_.push_back(nh_.subscribe<sensor_msgs::LaserScan>(
          topics[i], 5, [this, i](const sensor_msgs::LaserScan::ConstPtr& m) { onScan(i, *m); }));
    if (!joints_.empty()) joint_sub_ = nh_.subscribe("joint_states", 20, &ControllerNode::onJoints, this);
    goal_sub_ = nh_.subscribe("move_base_simple/goal", 1, &ControllerNode::onGoal, this);
    if (pose_source_ == "odom") {
      odom_sub_ = nh_.subscribe("odom", 20, &ControllerNode::onOdometry, this);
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
  [[noreturn]] void fail(const std::string& why) {
    ROS_FATAL_STREAM("pathdeform_node: " << why);
    ros::shutdown();
    std::exit(kExitBadInput);
  }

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
    ++scans_seen_;
  }

  void onJoints(const sensor_msgs::JointState& msg) {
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
  }

  void onOdometry(const nav_msgs::Odometry& msg) {
    Pose2 X = poseOf(msg.pose.pose);
    if (!msg.header.frame_id.empty() && msg.header.frame_id != map_frame_) {
      Pose2 X_WO;
      if (!lookup(msg.header.frame_id, ros::Time(0), X_WO)) return publishHold(msg.header.stamp);
      X = compose(X_WO, X);
    }
    cycle(msg.header.stamp, X);
  }

  void onTimer() {
    Pose2 X;
    const ros::Time now = ros::Time::now();
    if (!lookup("base_link", ros::Time(0), X)) return publishHold(now);
    cycle(now, X);
  }

  void publishHold(const ros::Time& stamp, const std::string& why = "") {
    cmd_pub_.publish(geometry_msgs::Twist());
    CycleStatus s;
    s.t = stamp.toSec();
    s.status = "waiting";
    s.message = why;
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
    const planning::PlanResult plan = app::planScenario(sc, seen_);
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
    reactive::KnownObstacles known = app::controllerKnowledge(scenario_);
    known.points.insert(known.points.end(), seen_.begin(), seen_.end());
    controller_ = std::make_unique<reactive::Controller>(*scenario_.model, scenario_.bodies,
                                                         app::controllerConfig(scenario_), global_,
                                                         std::move(known), period_);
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
  }

  void remember(const std::vector<Vec2>& points) {
    for (const Vec2& p : points) {
      const long long key = (static_cast<long long>(std::floor(p.x() / kSeenCell)) << 32) ^
                            (static_cast<long long>(std::floor(p.y() / kSeenCell)) & 0xffffffffLL);
      if (seen_keys_.insert(key).second) seen_.push_back(p);
    }
  }

  void cycle(const ros::Time& stamp, const Pose2& X_WB) {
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
        remember(scan_points_);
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
    if (input_.has_scan) {
      for (Pending& p : pending_) p.fresh = false;
      remember(scan_points_);
    }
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
      setMarkers(model, scenario_.bodies, q_, controller_->path(), interval_, markers);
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
    std::vector<double> ranges;
    std::vector<Vec2> points;
    reactive::LaserScan scan;
  };

  ros::NodeHandle& nh_;
  io::Scenario scenario_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  std::string map_frame_, pose_source_;
  double period_ = 0.02, tf_timeout_ = 0.2;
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
  std::vector<Vec2> seen_;  // every scan point seen, thinned
  std::unordered_set<long long> seen_keys_;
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

// A ROS parameter as YAML (structs, arrays and scalars).
YAML::Node yamlOf(XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeStruct: {
      YAML::Node n(YAML::NodeType::Map);
      for (auto& [key, value] : v) n[key] = yamlOf(value);
      return n;
    }
    case XmlRpc::XmlRpcValue::TypeArray: {
      YAML::Node n(YAML::NodeType::Sequence);
      for (int i = 0; i < v.size(); ++i) n.push_back(yamlOf(v[i]));
      return n;
    }
    case XmlRpc::XmlRpcValue::TypeBoolean: return YAML::Node(static_cast<bool>(v));
    case XmlRpc::XmlRpcValue::TypeInt: return YAML::Node(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble: return YAML::Node(static_cast<double>(v));
    case XmlRpc::XmlRpcValue::TypeString: return YAML::Node(static_cast<std::string>(v));
    default: throw io::ScenarioError("~overrides: only maps, lists, numbers, booleans and strings");
  }
}

// Every key of `extra` into `base`, maps merged key by key, anything else replaced.
void merge(YAML::Node base, const YAML::Node& extra) {
  for (const auto& kv : extra) {
    const std::string key = kv.first.as<std::string>();
    if (kv.second.IsMap() && base[key] && base[key].IsMap())
      merge(base[key], kv.second);
    else
      base[key] = kv.second;
  }
}

// The scenario file, with `~overrides` (the scenario format's own keys, e.g.
// {simulation: {speed: 0.3}}) laid over it, read and checked like any scenario.
io::Scenario loadWithOverrides(ros::NodeHandle& pnh, const std::string& file) {
  XmlRpc::XmlRpcValue overrides;
  if (!pnh.getParam("overrides", overrides)) return io::loadScenario(file);
  YAML::Node extra;
  if (overrides.getType() == XmlRpc::XmlRpcValue::TypeString) {  // _overrides:="{...}"
    try {
      extra = YAML::Load(static_cast<std::string>(overrides));
    } catch (const YAML::Exception& e) {
      throw io::ScenarioError(std::string("~overrides: not YAML: ") + e.what());
    }
  } else if (overrides.getType() == XmlRpc::XmlRpcValue::TypeStruct) {
    extra = yamlOf(overrides);
  }
  if (!extra.IsMap()) throw io::ScenarioError("~overrides: must be a map of scenario keys");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw io::ScenarioError(file + ": " + e.what());
  }
  if (!root.IsMap()) throw io::ScenarioError(file + ": not a scenario (a YAML map)");
  merge(root, extra);
  YAML::Emitter out;
  out << root;
  return io::parseScenario(out.c_str(), file);
}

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
    pathdeform::io::Scenario scenario = pathdeform::rosio::loadWithOverrides(pnh, file);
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
