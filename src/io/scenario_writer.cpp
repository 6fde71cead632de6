// Scenario files written back: every field of a Scenario as YAML that parseScenario reads to
// the same values. Numbers use the shortest text that round-trips (std::to_chars), so a saved
// scenario reproduces a run bit for bit.

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include <unistd.h>

#include "pathdeform/io/scenario.hpp"

#include "pathdeform/io/files.hpp"

namespace pathdeform::io {

namespace {

std::string number(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return ec == std::errc() ? std::string(buffer, end) : std::string("0");
}

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\x%02x", static_cast<unsigned char>(c));
      out += escape;
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string flow(const Vec2& p) {
  std::string out = "[";
  out += number(p.x());
  out += ", ";
  out += number(p.y());
  out += ']';
  return out;
}

template <class Vector>
std::string flowVector(const Vector& v) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i) out += ", ";
    out += number(v[i]);
  }
  return out + "]";
}

std::string flowPolygon(const Polygon& polygon) {
  std::string out = "[";
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    if (i) out += ", ";
    out += flow(polygon[i]);
  }
  return out + "]";
}

const char* boolean(bool value) { return value ? "true" : "false"; }

void writeRobot(std::ostream& out, const Scenario& scenario) {
  const KinematicModel& model = *scenario.model;
  out << "robot:\n";
  if (const auto* trailer = dynamic_cast<const Trailer*>(&model)) {
    out << "  model: trailer\n"
        << "  l_r: " << number(trailer->l_r()) << "\n"
        << "  l_t: " << number(trailer->l_t()) << "\n"
        << "  max_hitch_angle: " << number(trailer->maxHitchAngle()) << "\n";
  } else if (const auto* car = dynamic_cast<const Car*>(&model)) {
    out << "  model: car\n"
        << "  wheelbase: " << number(car->wheelbase()) << "\n"
        << "  max_steering: " << number(car->maxSteering()) << "\n";
  } else if (dynamic_cast<const Unicycle*>(&model)) {
    out << "  model: unicycle\n";
  } else {
    throw ScenarioError("robot.model: a " + model.name() +
                        " model has no name in the scenario format (unicycle, trailer or car)");
  }
  out << "  bodies:\n";
  for (const Body& body : scenario.bodies)
    out << "    - {frame: " << model.frameName(body.frame)
        << ", polygon: " << flowPolygon(body.polygon) << "}\n";
}

void writePath(std::ostream& out, const Scenario& scenario) {
  out << "path:\n";
  const Path& path = scenario.initial_path;
  if (path.sampleCount() > 0) {
    out << "  length: " << number(path.length()) << "\n  samples:\n";
    for (int i = 0; i < path.sampleCount(); ++i)
      out << "    - " << flowVector(path.samples().col(i)) << "\n";
  } else if (scenario.start) {
    out << "  start: " << flowVector(*scenario.start) << "\n";
  }
  if (scenario.goal) {
    const planning::PlannerSettings& p = scenario.planner;
    out << "  goal: " << flowVector(*scenario.goal) << "\n"
        << "  step: " << number(p.step) << "\n"
        << "  planner: {time_limit: " << number(p.time_limit)
        << ", turning_radius: " << number(p.turning_radius) << ", reverse: " << boolean(p.reverse)
        << ", clearance: " << number(p.clearance) << ", step: " << number(p.step)
        << ", seed: " << p.seed << "}\n";
  }
}

void writeObstacles(std::ostream& out, const Scenario& scenario) {
  out << "obstacles:\n  spacing: " << number(scenario.polygon_spacing) << "\n";
  out << "  points:" << (scenario.points.empty() ? " []\n" : "\n");
  for (const Vec2& p : scenario.points) out << "    - " << flow(p) << "\n";
  out << "  polygons:" << (scenario.polygons.empty() ? " []\n" : "\n");
  for (const Polygon& polygon : scenario.polygons) out << "    - " << flowPolygon(polygon) << "\n";
}

void writeDeformation(std::ostream& out, const DeformationSettings& s) {
  out << "deformation:\n"
      << "  fourier_order: " << s.fourier_order << "\n"
      << "  d0: " << number(s.d0) << "\n"
      << "  d1: " << number(s.d1) << "\n"
      << "  eta_max: " << number(s.eta_max) << "\n"
      << "  alpha: " << number(s.alpha) << "\n"
      << "  clearance: " << number(s.clearance) << "\n"
      << "  admissibility_tolerance: " << number(s.admissibility_tolerance) << "\n"
      << "  max_iterations: " << s.max_iterations << "\n"
      << "  time_budget: " << (std::isfinite(s.time_budget) ? number(s.time_budget) : "null")
      << "\n"
      << "  stall_iterations: " << s.stall_iterations << "\n"
      << "  direction: " << (s.direction == Direction::Optimal ? "optimal" : "simple") << "\n"
      << "  inside: " << (s.inside == InsideMode::Penetration ? "penetration" : "zero") << "\n"
      << "  decoupled_correction: " << boolean(s.decoupled_correction) << "\n"
      << "  tangential_gradient: "
      << (s.tangential_gradient == TangentialGradient::Remove ? "remove" : "keep") << "\n"
      << "  rank_tolerance: " << number(s.rank_tolerance) << "\n"
      << "  bound_d0: " << number(s.bound_d0) << "\n"
      << "  bound_d1: " << number(s.bound_d1) << "\n";
}

void writeSimulationParts(std::ostream& out, const Scenario& scenario) {
  out << "world:\n  obstacles:" << (scenario.world_obstacles.empty() ? " []\n" : "\n");
  for (const Polygon& polygon : scenario.world_obstacles)
    out << "    - " << flowPolygon(polygon) << "\n";

  const sim::LaserSettings& laser = scenario.sensor;
  out << "sensor: {body: " << scenario.model->frameName(laser.frame) << ", pose: ["
      << number(laser.mount.origin.x()) << ", " << number(laser.mount.origin.y()) << ", "
      << number(laser.mount.heading) << "], fov: " << number(laser.fov) << ", beams: " << laser.beams
      << ", range: " << number(laser.range) << ", noise: " << number(laser.noise)
      << ", rate: " << number(laser.rate) << "}\n";
  out << "localization_error: " << flowVector(scenario.localization.offset) << "\n"
      << "localization_drift: " << flowVector(scenario.localization.drift) << "\n";

  const sim::SimulationSettings& s = scenario.simulation;
  out << "simulation: {dt: " << number(s.dt) << ", timeout: " << number(s.timeout)
      << ", speed: " << number(s.speed) << ", seed: " << s.seed
      << ", goal_tolerance: " << number(s.goal_tolerance)
      << ", blocked_timeout: " << number(s.blocked_timeout)
      << ", stop_margin: " << number(s.stop_margin) << ", slow_down: " << number(s.slow_down)
      << ", safety_distance: " << number(s.safety_distance)
      << ", max_tracking_error: " << number(s.max_tracking_error) << ", max_wall_time: "
      << (std::isfinite(s.max_wall_time) ? number(s.max_wall_time) : "null") << "}\n";

  const reactive::ReactiveSettings& r = scenario.reactive;
  out << "reactive: {half_width: " << number(r.half_width)
      << ", stop_distance: " << number(r.stop_distance) << ", min_length: " << number(r.min_length)
      << ", iterations_per_cycle: " << r.iterations_per_cycle << ", memory: " << number(r.memory)
      << ", point_spacing: " << number(r.point_spacing) << "}\n";

  const reactive::FollowerSettings& f = scenario.follower;
  out << "follower: {horizon: " << number(f.horizon) << ", lqr_step: " << number(f.lqr_step)
      << ", position_weight: " << number(f.position_weight)
      << ", angle_weight: " << number(f.angle_weight)
      << ", input_weight: " << number(f.input_weight) << ", turn_rate: " << number(f.turn_rate)
      << ", max_speed_factor: " << number(f.max_speed_factor)
      << ", max_rate: " << number(f.max_rate) << "}\n";
}

}  // namespace

std::string scenarioYaml(const Scenario& scenario) {
  if (!scenario.model) throw ScenarioError("robot.model: the scenario has no model");
  std::ostringstream out;
  out << "# pathdeform scenario (docs/scenario.md)\n";
  out << "name: " << quoted(scenario.name) << "\n";
  if (!scenario.map_file.empty()) {
    // Absolute: the saved file may live anywhere.
    out << "map: " << quoted(std::filesystem::absolute(scenario.map_file).lexically_normal().string())
        << "\n"
        << "map_unknown: " << (scenario.unknown_is_occupied ? "occupied" : "free") << "\n";
  }
  writeRobot(out, scenario);
  writePath(out, scenario);
  writeObstacles(out, scenario);
  writeDeformation(out, scenario.settings);
  writeSimulationParts(out, scenario);
  return out.str();
}

void saveScenario(const Scenario& scenario, const std::string& file) {
  const std::string text = scenarioYaml(scenario);
  try {
    writeFileAtomically(file, text);
  } catch (const std::runtime_error& e) {
    throw ScenarioError(e.what());
  }
}

}  // namespace pathdeform::io
