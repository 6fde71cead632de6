// pathdeform_sim_node: the project's simulator behind ROS topics. The true world and robot of a
// scenario (sim::World, sim::Laser, sim::integrate, sim::Localization): it publishes the laser
// scans, the odometry, tf and the joint states, integrates what arrives on /cmd_vel, and at
// the end writes trace.json as `pathdeform simulate` does (docs/ros.md).
//
// Lockstep (the default): the simulated clock (/clock) advances by simulation.dt only once the
// controller has answered the step's odometry with a command, so a run is as fast as the
// controller and does not depend on the machine's load. ~lockstep false runs in real time,
// the last command held (zero once older than ~command_timeout).

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_msgs/TFMessage.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <thread>
#include <unordered_set>

#include "conversions.hpp"
#include "parameters.hpp"
#include "pathdeform/app/run.hpp"
#include "pathdeform/io/files.hpp"
#include "pathdeform/io/trace.hpp"
#include "pathdeform/render/figures.hpp"
#include "pathdeform/render/scenario_scene.hpp"

namespace pathdeform::rosio {
namespace {

constexpr int kExitSuccess = 0, kExitOtherStatus = 1, kExitBadInput = 2;

reactive::Hold holdOf(const std::string& name) {
  for (reactive::Hold h : {reactive::Hold::None, reactive::Hold::IntervalAhead, reactive::Hold::TrackingError,
                           reactive::Hold::CollisionMonitor, reactive::Hold::CoordinateBound,
                           reactive::Hold::Unseen, reactive::Hold::AtGoal})
    if (name == reactive::to_string(h)) return h;
  return reactive::Hold::None;
}

reactive::ReplanReason reasonOf(const std::string& name) {
  for (reactive::ReplanReason r : {reactive::ReplanReason::Unseen, reactive::ReplanReason::IntervalBlocked,
                                   reactive::ReplanReason::Held})
    if (name == reactive::to_string(r)) return r;
  return reactive::ReplanReason::IntervalBlocked;
}

Status statusOf(const std::string& name) {
  for (Status s : {Status::CollisionFree, Status::MaxIterations, Status::TimeBudget, Status::Stalled,
                   Status::EndpointInCollision, Status::RankDeficient, Status::NumericalFailure,
                   Status::InvalidInput})
    if (name == to_string(s)) return s;
  return Status::InvalidInput;
}

class SimNode {
 public:
  SimNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, io::Scenario scenario)
      : scenario_(std::move(scenario)), in_(app::simulationInput(scenario_)), model_(*in_.model) {
    pnh.param("lockstep", lockstep_, true);
    pnh.param("command_timeout", command_timeout_, 60.0);
    pnh.param("connect_timeout", connect_timeout_, 60.0);
    pnh.param("wait_for_subscribers", wait_for_subscribers_, 1);
    pnh.param("end_at_goal", end_at_goal_, true);
    pnh.param("settle", settle_, 0.5);
    pnh.param("max_step_rate", max_step_rate_, 0.0);
    pnh.param("figures", figures_, false);
    pnh.param<std::string>("out", out_, "");
    pnh.param<std::string>("status_topic", status_topic_, "pathdeform/status");
    pnh.param<std::string>("configurations_topic", config_topic_, "pathdeform/configurations");
    if (!(command_timeout_ > 0.0)) throw std::invalid_argument("~command_timeout: must be positive");
    if (!(max_step_rate_ >= 0.0)) throw std::invalid_argument("~max_step_rate: must be 0 (none) or positive");

    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("clock", 10);
    // tf as TransformBroadcaster sends it, on a publisher whose listeners can be counted.
    tf_pub_ = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("odom", 50);
    joint_pub_ = nh.advertise<sensor_msgs::JointState>("joint_states", 50);
    for (std::size_t i = 0; i < in_.lasers.size(); ++i) {
      scan_pubs_.push_back(nh.advertise<sensor_msgs::LaserScan>(scanTopic(static_cast<int>(i)), 10));
      lasers_.emplace_back(model_, in_.lasers[i]);
    }
    next_scan_.assign(in_.lasers.size(), 0.0);
    ranges_.resize(in_.lasers.size());
    // No Nagle delay on the control loop's messages (roscpp's default leaves it on).
    const auto fast = ros::TransportHints().tcpNoDelay();
    cmd_sub_ = nh.subscribe("cmd_vel", 50, &SimNode::onCommand, this, fast);
    status_sub_ = nh.subscribe(status_topic_, 200, &SimNode::onStatus, this, fast);
    config_sub_ = nh.subscribe(config_topic_, 50, &SimNode::onConfigurations, this, fast);
    joints_ = jointNames(model_);

    // Fixed frames: map -> odom (the identity: the estimate is published in odom), and each
    // laser on the body that carries it.
    std::vector<geometry_msgs::TransformStamped> fixed;
    geometry_msgs::TransformStamped t;
    t.header.frame_id = "map";
    t.child_frame_id = "odom";
    setTransform(Pose2{}, t.transform);
    fixed.push_back(t);
    for (std::size_t i = 0; i < in_.lasers.size(); ++i) {
      t.header.frame_id = frameId(model_, in_.lasers[i].frame);
      t.child_frame_id = laserFrame(static_cast<int>(i));
      setTransform(in_.lasers[i].mount, t.transform);
      fixed.push_back(t);
    }
    static_tf_.sendTransform(fixed);
  }

  int run() {
    const sim::SimulationSettings& cfg = in_.simulation;
    q_ = in_.planned.sampleCount() > 0 ? Vec(in_.planned.front()) : *scenario_.start;
    B_.resize(model_.n(), model_.n());
    std::mt19937 rng(cfg.seed);
    const int steps = static_cast<int>(std::ceil(cfg.timeout / cfg.dt));
    trace_.status = sim::SimStatus::Timeout;
    trace_.message = "the goal was not reached within the timeout";
    trace_.min_clearance = clearanceNow();
    record(in_.localization.estimate(q_, 0.0), 0.0, trace_.min_clearance, 0.0);
    if (!waitForController()) return finish(kExitOtherStatus);
    auto tick = std::chrono::steady_clock::now();
    for (int step = 0; step < steps && ros::ok(); ++step) {
      const Vec q_est = in_.localization.estimate(q_, travelled_);
      publishStep(q_est, rng);
      // The command for this step: the controller's answer to the odometry just published.
      if (lockstep_) {
        // At most max_step_rate steps per second of wall time (a recorder keeps up).
        if (max_step_rate_ > 0.0) {
          tick += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
              std::chrono::duration<double>(1.0 / max_step_rate_));
          std::this_thread::sleep_until(tick);
        }
        const auto deadline = std::chrono::steady_clock::now() +
                              std::chrono::duration<double>(command_timeout_);
        // The step's command, its status and every path that status counts.
        while ((commands_ <= step || statuses_.empty() || statuses_.back().t < t_ - 1e-6 ||
                configs_ < statuses_.back().path_version) &&
               ros::ok()) {
          ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.005));
          if (std::chrono::steady_clock::now() > deadline) {
            trace_.message = "no command and status from the controller within ~command_timeout = " +
                             std::to_string(command_timeout_) + " s (wall) at t = " +
                             std::to_string(t_) + " s; the robot holds still";
            return finish(kExitOtherStatus);
          }
        }
      } else {
        tick += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(cfg.dt));
        std::this_thread::sleep_until(tick);
        ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.0));
        if (std::chrono::steady_clock::now() - last_command_wall_ >
            std::chrono::duration<double>(command_timeout_))
          u_.setZero();
      }
      applyStatuses();
      if (ended_) break;  // the controller said goal_reached or blocked
      const Vec2 before = q_.head<2>();
      sim::integrate(model_, q_, u_, cfg.dt, B_);
      for (const auto& b : model_.bounds()) q_[b.index] = std::clamp(q_[b.index], -b.max_abs, b.max_abs);
      travelled_ += (q_.head<2>() - before).norm();
      t_ += cfg.dt;
      const double c = clearanceNow();
      trace_.min_clearance = std::min(trace_.min_clearance, c);
      // As simulate measures it: the estimate after the step against the reference.
      const Vec q_est_after = in_.localization.estimate(q_, travelled_);
      const double error = have_status_ ? (q_est_after.head<2>() - last_.reference).norm() : 0.0;
      trace_.max_tracking_error = std::max(trace_.max_tracking_error, error);
      record(q_est_after, last_.speed_scale, c, error);
      for (const auto& b : model_.bounds())
        trace_.max_abs_bound_ratio = std::max(trace_.max_abs_bound_ratio, std::abs(q_[b.index]) / b.max_abs);
      if (c <= 0.0) {
        trace_.status = sim::SimStatus::Collision;
        trace_.message = "the robot touched a true obstacle at t = " + std::to_string(t_) + " s";
        break;
      }
    }
    if (!ros::ok() && trace_.status == sim::SimStatus::Timeout)
      trace_.message = "interrupted at t = " + std::to_string(t_) + " s (roslaunch or the controller node stopped)";
    return finish(trace_.status == sim::SimStatus::GoalReached ? kExitSuccess : kExitOtherStatus);
  }

 private:
  bool waitForController() {
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(connect_timeout_);
    while (ros::ok()) {
      bool scans = true;
      for (const auto& p : scan_pubs_) scans = scans && p.getNumSubscribers() > 0;
      if (cmd_sub_.getNumPublishers() > 0 && status_sub_.getNumPublishers() > 0 &&
          config_sub_.getNumPublishers() > 0 && tf_pub_.getNumSubscribers() > 0 &&
          (joints_.empty() || joint_pub_.getNumSubscribers() > 0) &&
          static_cast<int>(odom_pub_.getNumSubscribers()) >= wait_for_subscribers_ && scans) {
        // Every other subscriber (a recorder) connects to the controller's topics meanwhile.
        ros::WallDuration(settle_).sleep();
        ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.0));
        return true;
      }
      if (std::chrono::steady_clock::now() > deadline) {
        trace_.message = "no controller connected within ~connect_timeout = " +
                         std::to_string(connect_timeout_) +
                         " s (cmd_vel, status, configurations, tf, joint_states, odom, scans)";
        return false;
      }
      ros::WallDuration(0.05).sleep();
      ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.0));
    }
    return false;
  }

  void publishStep(const Vec& q_est, std::mt19937& rng) {
    const ros::Time stamp(t_);
    rosgraph_msgs::Clock clock;
    clock.clock = stamp;
    clock_pub_.publish(clock);
    // Joints and tf first, the scans, then the odometry that triggers the controller's cycle.
    FrameJacobian J(3, model_.n());
    if (!joints_.empty()) {
      sensor_msgs::JointState js;
      js.header.stamp = stamp;
      js.name = joints_;
      for (int i = 3; i < model_.n(); ++i) js.position.push_back(q_est[i]);
      joint_pub_.publish(js);
    }
    const Pose2 X_WB = model_.framePose(0, q_est, J);
    std::vector<geometry_msgs::TransformStamped> moving;
    geometry_msgs::TransformStamped t;
    t.header.stamp = stamp;
    t.header.frame_id = "odom";
    t.child_frame_id = "base_link";
    setTransform(X_WB, t.transform);
    moving.push_back(t);
    for (int f = 1; f < model_.frameCount(); ++f) {
      t.header.frame_id = "base_link";
      t.child_frame_id = frameId(model_, f);
      setTransform(relative(X_WB, model_.framePose(f, q_est, J)), t.transform);
      moving.push_back(t);
    }
    tf2_msgs::TFMessage tf;
    tf.transforms = std::move(moving);
    tf_pub_.publish(tf);
    bool scanned = false;
    for (std::size_t i = 0; i < lasers_.size(); ++i) {
      if (t_ < next_scan_[i] - 1e-9) continue;
      next_scan_[i] += 1.0 / in_.lasers[i].rate;
      lasers_[i].scan(in_.world, q_, rng, ranges_[i]);
      sensor_msgs::LaserScan msg;
      msg.header.stamp = stamp;
      msg.header.frame_id = laserFrame(static_cast<int>(i));
      setScan(in_.lasers[i], ranges_[i], msg);
      scan_pubs_[i].publish(msg);
      scanned = true;
      points_.clear();
      lasers_[i].points(ranges_[i], q_est, points_);
      for (const Vec2& p : points_) {
        const long long key = (static_cast<long long>(std::floor(p.x() / 0.05)) << 32) ^
                              (static_cast<long long>(std::floor(p.y() / 0.05)) & 0xffffffffLL);
        if (seen_.insert(key).second) trace_.scan_points.push_back(p);
      }
    }
    (void)scanned;
    nav_msgs::Odometry odom;
    odom.header.stamp = stamp;
    odom.header.frame_id = "odom";
    odom.child_frame_id = "base_link";
    setPose(X_WB, odom.pose.pose);
    // nav_msgs convention: the twist of base_link in its own axes (for a car the yaw rate,
    // not the steering rate of cmd_vel).
    model_.fields(q_est, B_);
    const Vec qdot = B_.leftCols(model_.k()) * u_;
    const double c = std::cos(X_WB.heading), sn = std::sin(X_WB.heading);
    const Vec2 v_B(c * qdot[0] + sn * qdot[1], -sn * qdot[0] + c * qdot[1]);
    odom.twist.twist.linear.x = v_B.x();
    odom.twist.twist.linear.y = v_B.y();
    odom.twist.twist.angular.z = qdot[2];
    odom_pub_.publish(odom);
  }

  void onCommand(const geometry_msgs::Twist& msg) {
    try {
      u_ = inputsOf(msg);
    } catch (const std::invalid_argument& e) {
      ROS_WARN_STREAM("pathdeform_sim_node: " << e.what() << ": the robot holds still");
      u_ = Vec::Zero(model_.k());
    }
    ++commands_;
    last_command_wall_ = std::chrono::steady_clock::now();
  }

  void onConfigurations(const std_msgs::Float64MultiArray& msg) {
    ++configs_;
    try {
      Path path = configurationsOf(msg, model_.n());
      if (!have_path_) trace_.planned = path;
      have_path_ = true;
      trace_.final_path = std::move(path);
    } catch (const std::invalid_argument& e) {
      ROS_WARN_STREAM("pathdeform_sim_node: " << e.what());
    }
  }

  void onStatus(const diagnostic_msgs::DiagnosticStatus& msg) {
    try {
      statuses_.push_back(cycleStatusOf(msg));
    } catch (const std::invalid_argument& e) {
      ROS_WARN_STREAM_THROTTLE(2.0, "pathdeform_sim_node: " << e.what());
    }
  }

  // The statuses received since the last step, in order, into the trace.
  void applyStatuses() {
    for (const CycleStatus& s : statuses_) applyStatus(s);
    if (!statuses_.empty()) {
      last_ = statuses_.back();
      have_status_ = true;
    }
    statuses_.clear();
  }

  void applyStatus(const CycleStatus& s) {
    trace_.stops = std::max(trace_.stops, s.stops);
    if (s.status == "held") {
      const reactive::Hold hold = holdOf(s.hold);
      const double dt = in_.simulation.dt;
      if (!trace_.holds.empty() && trace_.holds.back().end >= s.t - 1e-9 && trace_.holds.back().reason == hold)
        trace_.holds.back().end = s.t + dt;
      else
        trace_.holds.push_back({s.t, s.t + dt, hold});
    }
    if (s.looking != 0.0) {
      const double dt = in_.simulation.dt;
      if (!trace_.looks.empty() && trace_.looks.back().end >= s.t - 1e-9 && trace_.looks.back().angle == s.looking)
        trace_.looks.back().end = s.t + dt;
      else
        trace_.looks.push_back({s.t, s.t + dt, s.looking, q_.head<2>()});
    }
    // Snapshots where simulate keeps them: a new interval, an interval made collision-free, a
    // new path (in lockstep the path of this status has arrived: it waited for it).
    if (s.deformed || s.new_interval) {
      trace_.deformations.push_back(
          {s.t, s.sigma_a, s.sigma_b, s.iterations, statusOf(s.deformation_status), s.compute_time});
      trace_.compute_time += s.compute_time;
      if ((s.new_interval || s.deformation_status == "collision_free") && have_path_)
        kept_.emplace_back(s.t, trace_.final_path);
    }
    if (s.replanned) {
      trace_.replans.push_back(
          {s.t, reasonOf(s.replan_reason), s.replan_planned, s.planning_time, s.replan_message, q_.head<2>()});
      trace_.compute_time += s.planning_time;
      if (s.replan_planned && have_path_) kept_.emplace_back(s.t, trace_.final_path);
    }
    if (s.update_time > 0.0) {  // a controller cycle (not a wait for a pose or a plan)
      cycle_costs_.push_back(s.cycle_time);
      update_costs_.push_back(s.update_time);
      node_costs_.push_back(s.cycle_time - s.update_time);
    }
    if (s.status == "goal_reached" && end_at_goal_) {
      trace_.status = sim::SimStatus::GoalReached;
      trace_.message.clear();
      ended_ = true;
    } else if (s.status == "blocked" || s.status == "invalid_input") {
      trace_.status = sim::SimStatus::StoppedBlocked;
      trace_.message = s.message.empty() ? "the controller is blocked" : s.message;
      // As simulate says it: the last replan's failure, or how many there were.
      if (!trace_.replans.empty() && !trace_.replans.back().planned)
        trace_.message += "; replan " + std::to_string(trace_.replans.size()) +
                          " found no path: " + trace_.replans.back().message;
      else if (!trace_.replans.empty())
        trace_.message += "; after " + std::to_string(trace_.replans.size()) + " replans";
      ended_ = true;
    }
  }

  double clearanceNow() const {
    double c = 10.0;
    for (const Polygon& fp : sim::footprints(model_, in_.bodies, q_)) c = std::min(c, in_.world.clearance(fp, c));
    return c;
  }

  void record(const Vec& q_est, double scale, double clearance, double error) {
    trace_.t.push_back(t_);
    qs_.push_back(q_);
    qes_.push_back(q_est);
    trace_.speed_scale.push_back(scale);
    trace_.clearance.push_back(clearance);
    trace_.tracking_error.push_back(error);
  }

  int finish(int code) {
    trace_.time_to_goal = t_;
    trace_.q.resize(model_.n(), static_cast<Eigen::Index>(qs_.size()));
    trace_.q_estimated.resize(model_.n(), static_cast<Eigen::Index>(qs_.size()));
    for (std::size_t i = 0; i < qs_.size(); ++i) {
      trace_.q.col(static_cast<Eigen::Index>(i)) = qs_[i];
      trace_.q_estimated.col(static_cast<Eigen::Index>(i)) = qes_[i];
    }
    // Snapshots as simulate keeps them: the planned path, evenly spread changes, the last.
    if (have_path_) {
      trace_.snapshots.emplace_back(0.0, trace_.planned);
      const std::size_t want = static_cast<std::size_t>(std::max(0, in_.simulation.snapshot_count));
      for (std::size_t i = 0; i < want && i < kept_.size(); ++i)
        trace_.snapshots.push_back(kept_[kept_.size() <= want ? i : i * kept_.size() / want]);
      trace_.snapshots.emplace_back(t_, trace_.final_path);
    }
    std::cout << "pathdeform_sim_node: " << sim::to_string(trace_.status) << " at t = " << t_ << " s"
              << (trace_.message.empty() ? "" : ": " + trace_.message) << "; min clearance "
              << trace_.min_clearance << " m, " << trace_.deformations.size() << " deformation events, "
              << commands_ << " commands" << std::endl;
    // The controller node's cost per cycle: the whole, Controller::update, and the node's own
    // part (conversions, publishing).
    for (auto [what, costs] : {std::pair{"cycle", &cycle_costs_}, std::pair{"update", &update_costs_},
                               std::pair{"own part (without update)", &node_costs_}}) {
      if (costs->empty()) continue;
      std::vector<double> c = *costs;
      std::sort(c.begin(), c.end());
      std::cout << "pathdeform_sim_node: the controller node's " << what << ": median "
                << 1e3 * c[c.size() / 2] << " ms, p99 "
                << 1e3 * c[std::min(c.size() - 1, c.size() * 99 / 100)] << " ms, max "
                << 1e3 * c.back() << " ms over " << c.size() << " cycles" << std::endl;
    }
    if (!out_.empty()) {
      std::filesystem::create_directories(out_);
      const std::string file = (std::filesystem::path(out_) / "trace.json").string();
      io::writeFileAtomically(file, io::traceJson(scenario_, trace_).dump(1) + "\n");
      if (figures_ && have_path_) render::writeSimulationFigures(render::sceneOf(scenario_), trace_, out_);
      std::cout << "pathdeform_sim_node: -> " << file << std::endl;
    }
    return code;
  }

  io::Scenario scenario_;
  sim::SimulationInput in_;
  const KinematicModel& model_;
  bool lockstep_ = true, end_at_goal_ = true, figures_ = false;
  double command_timeout_ = 60.0, connect_timeout_ = 60.0, settle_ = 0.5, max_step_rate_ = 0.0;
  int wait_for_subscribers_ = 1;
  std::string out_, status_topic_, config_topic_;
  ros::Publisher clock_pub_, odom_pub_, joint_pub_, tf_pub_;
  std::vector<ros::Publisher> scan_pubs_;
  ros::Subscriber cmd_sub_, status_sub_, config_sub_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  std::vector<std::string> joints_;
  std::vector<sim::Laser> lasers_;
  std::vector<double> next_scan_;
  std::vector<std::vector<double>> ranges_;
  std::vector<Vec2> points_;
  std::unordered_set<long long> seen_;

  Vec q_, u_ = Vec::Zero(2);
  Mat B_;
  double t_ = 0.0, travelled_ = 0.0;
  long commands_ = 0;
  std::chrono::steady_clock::time_point last_command_wall_ = std::chrono::steady_clock::now();
  bool ended_ = false, have_path_ = false, have_status_ = false;
  long configs_ = 0;                  // configurations messages received
  std::vector<CycleStatus> statuses_;  // received since the last step
  CycleStatus last_;
  sim::Trace trace_;
  std::vector<Vec> qs_, qes_;
  std::vector<std::pair<double, Path>> kept_;
  std::vector<double> cycle_costs_, update_costs_, node_costs_;
};

}  // namespace
}  // namespace pathdeform::rosio

int main(int argc, char** argv) {
  // --check FILE [OVERRIDES]: validate a scenario as the nodes read it, without ROS
  // (run-simulation refuses bad input this way before it starts a master): exit 2 with the
  // field and reason.
  if ((argc == 3 || argc == 4) && std::string(argv[1]) == "--check") {
    try {
      pathdeform::io::Scenario scenario = pathdeform::rosio::loadScenario(argv[2], argc == 4 ? argv[3] : "");
      (void)pathdeform::app::simulationInput(scenario);
      if (scenario.initial_path.sampleCount() == 0 && !scenario.goal)
        throw pathdeform::io::ScenarioError("path: a path or a goal is needed to drive");
      if (scenario.model->k() != 2)
        throw pathdeform::io::ScenarioError("robot.model: the node drives models with two inputs");
      return pathdeform::rosio::kExitSuccess;
    } catch (const std::exception& e) {
      std::cerr << "pathdeform: " << e.what() << std::endl;
      return pathdeform::rosio::kExitBadInput;
    }
  }
  ros::init(argc, argv, "pathdeform_sim");
  ros::NodeHandle nh, pnh("~");
  std::string file;
  if (!pnh.getParam("scenario", file) || file.empty()) {
    ROS_FATAL("pathdeform_sim_node: ~scenario: the scenario file is required");
    return pathdeform::rosio::kExitBadInput;
  }
  try {
    pathdeform::io::Scenario scenario =
        pathdeform::rosio::loadScenario(file, pathdeform::rosio::overridesParam(pnh));
    if (scenario.initial_path.sampleCount() == 0 && !scenario.start)
      throw pathdeform::io::ScenarioError("path.start: the simulated robot needs a start");
    pathdeform::rosio::SimNode node(nh, pnh, std::move(scenario));
    const int code = node.run();
    ros::shutdown();
    return code;
  } catch (const pathdeform::io::ScenarioError& e) {
    ROS_FATAL_STREAM("pathdeform_sim_node: " << e.what());
    return pathdeform::rosio::kExitBadInput;
  } catch (const std::invalid_argument& e) {
    ROS_FATAL_STREAM("pathdeform_sim_node: " << e.what());
    return pathdeform::rosio::kExitBadInput;
  }
}
