#include "conversions.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "pathdeform/models.hpp"
#include "pathdeform/sim/world.hpp"

namespace pathdeform::rosio {

std::string frameId(const KinematicModel& model, int frame) {
  return frame == 0 ? "base_link" : model.frameName(frame);
}

int frameIndex(const KinematicModel& model, const std::string& frame_id) {
  for (int f = 0; f < model.frameCount(); ++f)
    if (frameId(model, f) == frame_id) return f;
  return -1;
}

std::string laserFrame(int sensor) {
  return sensor == 0 ? "laser" : "laser" + std::to_string(sensor + 1);
}

std::string scanTopic(int sensor) {
  return sensor == 0 ? "scan" : "scan" + std::to_string(sensor + 1);
}

std::vector<std::string> jointNames(const KinematicModel& model) {
  const ModelDescription* d = describeModel(model);
  std::vector<std::string> names;
  int hitch = 0;
  for (int i = 3; i < model.n(); ++i) {
    const std::size_t c = static_cast<std::size_t>(i - 2);
    const bool steering = d && c < d->coordinates.size() &&
                          d->coordinates[c].find("steering") != std::string::npos;
    names.push_back(steering ? "steering" : "hitch" + std::to_string(++hitch));
  }
  return names;
}

namespace {

double yawOf(double x, double y, double z, double w) {
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

}  // namespace

Pose2 poseOf(const geometry_msgs::Pose& p) {
  return {Vec2(p.position.x, p.position.y),
          yawOf(p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w)};
}

Pose2 poseOf(const geometry_msgs::Transform& t) {
  return {Vec2(t.translation.x, t.translation.y),
          yawOf(t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w)};
}

void setPose(const Pose2& X, geometry_msgs::Pose& p) {
  p.position.x = X.origin.x();
  p.position.y = X.origin.y();
  p.position.z = 0.0;
  p.orientation.x = p.orientation.y = 0.0;
  p.orientation.z = std::sin(0.5 * X.heading);
  p.orientation.w = std::cos(0.5 * X.heading);
}

void setTransform(const Pose2& X, geometry_msgs::Transform& t) {
  t.translation.x = X.origin.x();
  t.translation.y = X.origin.y();
  t.translation.z = 0.0;
  t.rotation.x = t.rotation.y = 0.0;
  t.rotation.z = std::sin(0.5 * X.heading);
  t.rotation.w = std::cos(0.5 * X.heading);
}

Pose2 relative(const Pose2& X_WA, const Pose2& X_WB) {
  return {X_WA.inverseApply(X_WB.origin), X_WB.heading - X_WA.heading};
}

Pose2 compose(const Pose2& X_WB, const Pose2& X_BC) {
  return {X_WB.apply(X_BC.origin), X_WB.heading + X_BC.heading};
}

void setTwist(ConstVecRef u, geometry_msgs::Twist& twist) {
  twist = geometry_msgs::Twist();
  twist.linear.x = u.size() > 0 ? u[0] : 0.0;
  twist.angular.z = u.size() > 1 ? u[1] : 0.0;
}

Vec inputsOf(const geometry_msgs::Twist& twist) {
  require(std::isfinite(twist.linear.x), "cmd_vel.linear.x: must be finite");
  require(std::isfinite(twist.angular.z), "cmd_vel.angular.z: must be finite");
  Vec u(2);
  u << twist.linear.x, twist.angular.z;
  return u;
}

void setScan(const sim::LaserSettings& laser, const std::vector<double>& ranges,
             sensor_msgs::LaserScan& msg) {
  const bool one = laser.beams == 1;
  msg.angle_min = static_cast<float>(one ? 0.0 : -0.5 * laser.fov);
  msg.angle_max = static_cast<float>(one ? 0.0 : 0.5 * laser.fov);
  msg.angle_increment = static_cast<float>(one ? 0.0 : laser.fov / (laser.beams - 1));
  msg.time_increment = 0.0f;  // the simulated laser takes all its beams at once
  msg.scan_time = static_cast<float>(1.0 / laser.rate);
  msg.range_min = 0.0f;
  msg.range_max = static_cast<float>(laser.range);
  msg.ranges.resize(ranges.size());
  for (std::size_t i = 0; i < ranges.size(); ++i)
    msg.ranges[i] = ranges[i] >= laser.range ? std::numeric_limits<float>::infinity()
                                             : static_cast<float>(ranges[i]);
  msg.intensities.clear();
}

reactive::LaserScan scanInWorld(const sensor_msgs::LaserScan& msg, const Pose2& X_WL,
                                std::vector<double>& ranges, std::vector<Vec2>& points) {
  require(std::isfinite(msg.angle_min), "scan.angle_min: must be finite");
  require(std::isfinite(msg.angle_increment), "scan.angle_increment: must be finite");
  require(std::isfinite(msg.range_max) && msg.range_max > 0.0f,
          "scan.range_max: must be a positive number");
  require(msg.ranges.size() <= 100000, "scan.ranges: more than 100000 beams");
  const double range_max = msg.range_max;
  const double range_min = std::isfinite(msg.range_min) ? std::max(0.0f, msg.range_min) : 0.0;
  ranges.resize(msg.ranges.size());
  for (std::size_t i = 0; i < msg.ranges.size(); ++i) {
    const double r = msg.ranges[i];
    // REP 117: +inf (or at or beyond range_max) is no return, free up to range_max. -inf (too
    // close), NaN (invalid) and below range_min say nothing of the beam: range 0, which
    // marks no free space, and no point.
    if (r == std::numeric_limits<double>::infinity() || (std::isfinite(r) && r >= range_max)) {
      ranges[i] = range_max;
      continue;
    }
    if (!std::isfinite(r) || r < range_min) {
      ranges[i] = 0.0;
      continue;
    }
    ranges[i] = r;
    const double a = X_WL.heading + msg.angle_min + static_cast<double>(i) * msg.angle_increment;
    points.push_back(X_WL.origin + r * Vec2(std::cos(a), std::sin(a)));
  }
  reactive::LaserScan scan;
  scan.pose = X_WL;
  scan.angle_min = msg.angle_min;
  scan.angle_increment = msg.angle_increment;
  scan.range_max = range_max;
  scan.ranges = ranges;
  return scan;
}

void setPathMsg(const KinematicModel& model, const Path& path, int every, nav_msgs::Path& msg) {
  msg.poses.clear();
  if (path.sampleCount() == 0) return;
  FrameJacobian J(3, model.n());
  every = std::max(1, every);
  auto add = [&](int j) {
    geometry_msgs::PoseStamped p;
    p.header = msg.header;
    setPose(model.framePose(0, path.sample(j), J), p.pose);
    msg.poses.push_back(p);
  };
  for (int j = 0; j < path.sampleCount() - 1; j += every) add(j);
  add(path.sampleCount() - 1);
}

void setConfigurations(const Path& path, std_msgs::Float64MultiArray& msg) {
  const int rows = path.sampleCount(), cols = path.n() + 1;
  msg.layout.dim.resize(2);
  msg.layout.dim[0].label = "sample";
  msg.layout.dim[0].size = static_cast<std::uint32_t>(rows);
  msg.layout.dim[0].stride = static_cast<std::uint32_t>(rows * cols);
  msg.layout.dim[1].label = "s_and_q";
  msg.layout.dim[1].size = static_cast<std::uint32_t>(cols);
  msg.layout.dim[1].stride = static_cast<std::uint32_t>(cols);
  msg.layout.data_offset = 0;
  msg.data.resize(static_cast<std::size_t>(rows) * cols);
  for (int j = 0; j < rows; ++j) {
    double* row = &msg.data[static_cast<std::size_t>(j) * cols];
    row[0] = rows > 1 ? path.s(j) : 0.0;
    for (int i = 0; i < path.n(); ++i) row[i + 1] = path.samples()(i, j);
  }
}

Path configurationsOf(const std_msgs::Float64MultiArray& msg, int n) {
  const auto& d = msg.layout.dim;
  require(d.size() == 2 && d[0].label == "sample" && d[1].label == "s_and_q",
          "configurations.layout: must be [sample, s_and_q]");
  require(static_cast<int>(d[1].size) == n + 1,
          "configurations.layout.dim[1].size: must be the model's n + 1");
  require(d[0].size >= 2, "configurations.layout.dim[0].size: at least 2 samples");
  const std::size_t rows = d[0].size, cols = d[1].size;
  require(msg.layout.data_offset == 0 && msg.data.size() == rows * cols,
          "configurations.data: its size must be rows x columns");
  Mat q(n, static_cast<Eigen::Index>(rows));
  const double S = msg.data[(rows - 1) * cols];
  require(std::isfinite(S) && S > 0.0, "configurations.data: the last s must be positive");
  for (std::size_t j = 0; j < rows; ++j) {
    const double s = msg.data[j * cols];
    require(std::abs(s - S * static_cast<double>(j) / static_cast<double>(rows - 1)) <= 1e-9 * S,
            "configurations.data: s must be uniform from 0");
    for (int i = 0; i < n; ++i) q(i, static_cast<Eigen::Index>(j)) = msg.data[j * cols + 1 + i];
  }
  require(q.allFinite(), "configurations.data: must be finite");
  return Path(S, std::move(q));
}

void setOccupancyGrid(const maps::OccupancyMap& map, nav_msgs::OccupancyGrid& msg) {
  msg.info.resolution = static_cast<float>(map.resolution());
  msg.info.width = static_cast<std::uint32_t>(map.width());
  msg.info.height = static_cast<std::uint32_t>(map.height());
  setPose(map.origin(), msg.info.origin);
  msg.data.resize(static_cast<std::size_t>(map.width()) * map.height());
  for (int row = 0; row < map.height(); ++row)
    for (int col = 0; col < map.width(); ++col)
      msg.data[static_cast<std::size_t>(row) * map.width() + col] = map.occupancy(col, row);
}

namespace {

// A line marker of the map frame, drawn as it is given (identity pose).
visualization_msgs::Marker lineMarker(const std::string& frame, int type, const char* ns, int id,
                                      double width, float r, float g, float b, float a) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.type = type;
  m.ns = ns;
  m.id = id;
  m.scale.x = width;
  m.color.r = r, m.color.g = g, m.color.b = b, m.color.a = a;
  return m;
}

}  // namespace

void setMarkers(const KinematicModel& model, const std::vector<Body>& bodies, ConstVecRef q,
                const Path& path, std::optional<std::pair<double, double>> interval,
                const std::string& frame, visualization_msgs::MarkerArray& msg) {
  msg.markers.clear();
  visualization_msgs::Marker m = lineMarker(frame, visualization_msgs::Marker::LINE_LIST,
                                            "footprint", 0, 0.02, 0.1f, 0.4f, 0.9f, 1.0f);
  for (const Polygon& fp : sim::footprints(model, bodies, q))
    for (std::size_t i = 0; i < fp.size(); ++i) {
      const Vec2& a = fp[i];
      const Vec2& b = fp[(i + 1) % fp.size()];
      geometry_msgs::Point pa, pb;
      pa.x = a.x(), pa.y = a.y(), pb.x = b.x(), pb.y = b.y();
      m.points.push_back(pa);
      m.points.push_back(pb);
    }
  msg.markers.push_back(m);

  visualization_msgs::Marker line = lineMarker(frame, visualization_msgs::Marker::LINE_STRIP,
                                               "interval", 1, 0.06, 0.95f, 0.45f, 0.0f, 0.9f);
  // No interval: the old line goes (an empty line strip is an error to rviz).
  if (!interval || path.sampleCount() < 2) line.action = visualization_msgs::Marker::DELETE;
  if (interval && path.sampleCount() > 1) {
    const double a = std::clamp(interval->first, 0.0, path.length());
    const double b = std::clamp(interval->second, a, path.length());
    const int count = std::max(2, static_cast<int>(std::ceil((b - a) / path.step())) + 1);
    for (int j = 0; j < count; ++j) {
      const Vec qj = path.at(a + (b - a) * j / (count - 1));
      geometry_msgs::Point p;
      p.x = qj[0], p.y = qj[1];
      line.points.push_back(p);
    }
  }
  msg.markers.push_back(line);
}

// --- status ----------------------------------------------------------------------------------

CycleStatus cycleStatus(double t, const reactive::ControllerOutput& out, int stops,
                        double tracking_error, double cycle_time) {
  CycleStatus s;
  s.t = t;
  s.status = reactive::to_string(out.status);
  s.hold = reactive::to_string(out.hold);
  s.message = out.status == reactive::ControllerStatus::InvalidInput ? out.message
              : out.hold != reactive::Hold::None                     ? reactive::describe(out.hold)
                                                                      : "";
  s.speed_scale = out.speed_scale;
  s.progress = out.progress;
  s.tracking_error = tracking_error;
  s.looking = out.looking;
  s.stops = stops;
  s.deformed = out.cycle.deformed;
  s.new_interval = out.cycle.new_interval;
  s.sigma_a = out.cycle.sigma_a;
  s.sigma_b = out.cycle.sigma_b;
  s.iterations = out.cycle.iterations;
  s.deadline = out.cycle.deadline;
  s.deformation_status = to_string(out.cycle.status);
  s.compute_time = out.cycle.compute_time;
  s.replanned = out.replan.ran;
  s.replan_reason = out.replan.ran ? reactive::to_string(out.replan.reason) : "";
  s.replan_planned = out.replan.planned;
  s.planning_time = out.replan.planning_time;
  s.replan_message = out.replan.message;
  s.cycle_time = cycle_time;
  return s;
}

namespace {

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

void add(diagnostic_msgs::DiagnosticStatus& msg, const char* key, const std::string& value) {
  diagnostic_msgs::KeyValue kv;
  kv.key = key;
  kv.value = value;
  msg.values.push_back(kv);
}

}  // namespace

void setStatus(const CycleStatus& s, diagnostic_msgs::DiagnosticStatus& msg) {
  msg.name = "pathdeform";
  msg.hardware_id = "";
  msg.level = s.status == "blocked" || s.status == "invalid_input" ? diagnostic_msgs::DiagnosticStatus::ERROR
              : s.status == "held"                                  ? diagnostic_msgs::DiagnosticStatus::WARN
                                                                    : diagnostic_msgs::DiagnosticStatus::OK;
  msg.message = s.message.empty() ? s.status : s.status + ": " + s.message;
  msg.values.clear();
  add(msg, "t", number(s.t));
  add(msg, "status", s.status);
  add(msg, "hold", s.hold);
  add(msg, "reason", s.message);
  add(msg, "speed_scale", number(s.speed_scale));
  add(msg, "progress", number(s.progress));
  add(msg, "tracking_error", number(s.tracking_error));
  add(msg, "looking", number(s.looking));
  add(msg, "stops", std::to_string(s.stops));
  add(msg, "deformed", s.deformed ? "1" : "0");
  add(msg, "new_interval", s.new_interval ? "1" : "0");
  add(msg, "sigma_a", number(s.sigma_a));
  add(msg, "sigma_b", number(s.sigma_b));
  add(msg, "iterations", std::to_string(s.iterations));
  add(msg, "deadline", s.deadline ? "1" : "0");
  add(msg, "deformation_status", s.deformation_status);
  add(msg, "compute_time", number(s.compute_time));
  add(msg, "replanned", s.replanned ? "1" : "0");
  add(msg, "replan_reason", s.replan_reason);
  add(msg, "replan_planned", s.replan_planned ? "1" : "0");
  add(msg, "planning_time", number(s.planning_time));
  add(msg, "replan_message", s.replan_message);
  add(msg, "cycle_time", number(s.cycle_time));
  add(msg, "update_time", number(s.update_time));
  add(msg, "reference_x", number(s.reference.x()));
  add(msg, "reference_y", number(s.reference.y()));
  add(msg, "path_version", std::to_string(s.path_version));
}

CycleStatus cycleStatusOf(const diagnostic_msgs::DiagnosticStatus& msg) {
  auto text = [&msg](const char* key) -> const std::string& {
    for (const auto& kv : msg.values)
      if (kv.key == key) return kv.value;
    throw std::invalid_argument(std::string("status.values: no key ") + key);
  };
  auto real = [&](const char* key) {
    const std::string& v = text(key);
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !std::isfinite(x))
      throw std::invalid_argument(std::string("status.values.") + key + ": not a finite number");
    return x;
  };
  auto flag = [&](const char* key) { return real(key) != 0.0; };
  CycleStatus s;
  s.t = real("t");
  s.status = text("status");
  s.hold = text("hold");
  s.message = text("reason");
  s.speed_scale = real("speed_scale");
  s.progress = real("progress");
  s.tracking_error = real("tracking_error");
  s.looking = real("looking");
  s.stops = static_cast<int>(real("stops"));
  s.deformed = flag("deformed");
  s.new_interval = flag("new_interval");
  s.sigma_a = real("sigma_a");
  s.sigma_b = real("sigma_b");
  s.iterations = static_cast<int>(real("iterations"));
  s.deadline = flag("deadline");
  s.deformation_status = text("deformation_status");
  s.compute_time = real("compute_time");
  s.replanned = flag("replanned");
  s.replan_reason = text("replan_reason");
  s.replan_planned = flag("replan_planned");
  s.planning_time = real("planning_time");
  s.replan_message = text("replan_message");
  s.cycle_time = real("cycle_time");
  s.update_time = real("update_time");
  s.reference = Vec2(real("reference_x"), real("reference_y"));
  s.path_version = static_cast<long>(real("path_version"));
  return s;
}

}  // namespace pathdeform::rosio
