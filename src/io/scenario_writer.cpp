// Scenario files written back: every field of a Scenario as YAML that parseScenario reads to
// the same values. Numbers use the shortest text that round-trips (std::to_chars), so a saved
// scenario reproduces a run bit for bit.

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "pathdeform/io/files.hpp"
#include "pathdeform/io/scenario.hpp"
#include "pathdeform/models.hpp"
#include "pathdeform/planning/planner.hpp"
#include "pathdeform/io/settings_schema.hpp"
#include "scenario_sections.hpp"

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

// A setting's value as the reader reads it back (settings_schema.hpp).
std::string value(const Setting& setting, double v) {
  return setting.range.null_none && !std::isfinite(v) ? "null" : number(v);
}
std::string value(const Setting&, int v) { return std::to_string(v); }
std::string value(const Setting&, unsigned v) { return std::to_string(v); }
std::string value(const Setting&, bool v) { return v ? "true" : "false"; }
template <class E>  // an enum
std::string value(const Setting&, E v) {
  static_assert(std::is_enum_v<E>);
  return to_string(v);
}

/// "key: value" of every setting of S that has a member, in its table's order.
template <class S>
std::vector<std::string> entries(const S& settings) {
  std::vector<std::string> out;
  forEachMember<S>([&](const Field<S>& field, auto member) {
    out.push_back(std::string(field.key) + ": " + value(field, settings.*member));
  });
  return out;
}

/// {key: value, ...}
template <class S>
std::string flowSettings(const S& settings, std::string first = "") {
  for (const std::string& entry : entries(settings)) first += (first.empty() ? "" : ", ") + entry;
  return "{" + first + "}";
}

void writeRobot(std::ostream& out, const Scenario& scenario) {
  const KinematicModel& model = *scenario.model;
  out << "robot:\n";
  const ModelDescription* d = describeModel(model);
  if (d == nullptr)
    throw ScenarioError("robot.model: a " + model.name() +
                        " model has no name in the scenario format (" + modelNames() + ")");
  out << "  model: " << d->name << "\n";
  const std::vector<double> values = d->values(model);
  for (std::size_t i = 0; i < d->parameters.size(); ++i)
    out << "  " << d->parameters[i].key << ": " << number(values[i]) << "\n";
  const std::vector<Articulated::Link> trailers = trailersOf(model);
  if (!trailers.empty()) {
    out << "  trailers:\n";
    for (const Articulated::Link& link : trailers)
      out << "    - {hitch: " << number(link.hitch) << ", length: " << number(link.length)
          << ", max_angle: " << number(link.max_angle) << "}\n";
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
    out << "  goal: " << flowVector(*scenario.goal) << "\n"
        << "  step: " << number(scenario.planner.step) << "\n"
        << "  planner: " << flowSettings(scenario.planner) << "\n";
    return;
  }
  // A given path: the replans' settings, when they are not the ones the reader derives.
  planning::PlannerSettings derived;
  derived.clearance = scenario.settings.clearance;
  derived.step = kDefaultPathStep;
  derived.turning_radius = planning::defaultTurningRadius(*scenario.model);
  if (flowSettings(scenario.planner) != flowSettings(derived))
    out << "  planner: " << flowSettings(scenario.planner) << "\n";
}

void writeObstacles(std::ostream& out, const Scenario& scenario) {
  out << "obstacles:\n  spacing: " << number(scenario.polygon_spacing) << "\n";
  out << "  points:" << (scenario.points.empty() ? " []\n" : "\n");
  for (const Vec2& p : scenario.points) out << "    - " << flow(p) << "\n";
  out << "  polygons:" << (scenario.polygons.empty() ? " []\n" : "\n");
  for (const Polygon& polygon : scenario.polygons) out << "    - " << flowPolygon(polygon) << "\n";
}

void writeDeformation(std::ostream& out, const DeformationSettings& s) {
  out << "deformation:\n";
  for (const std::string& entry : entries(s)) out << "  " << entry << "\n";
}

void writeSimulationParts(std::ostream& out, const Scenario& scenario) {
  out << "world:\n";
  if (!scenario.world_map_file.empty())
    out << "  map: "
        << quoted(std::filesystem::absolute(scenario.world_map_file).lexically_normal().string())
        << "\n";
  out << "  obstacles:" << (scenario.world_obstacles.empty() ? " []\n" : "\n");
  for (const Polygon& polygon : scenario.world_obstacles)
    out << "    - " << flowPolygon(polygon) << "\n";

  const auto flowSensor = [&](const sim::LaserSettings& laser) {
    return flowSettings(laser, "body: " + scenario.model->frameName(laser.frame) + ", pose: [" +
                                   number(laser.mount.origin.x()) + ", " +
                                   number(laser.mount.origin.y()) + ", " +
                                   number(laser.mount.heading) + "]");
  };
  if (scenario.sensors.size() == 1) {
    out << "sensor: " << flowSensor(scenario.sensors.front()) << "\n";
  } else {
    out << "sensors:\n";
    for (const sim::LaserSettings& laser : scenario.sensors) out << "  - " << flowSensor(laser) << "\n";
  }
  out << "localization_error: " << flowVector(scenario.localization.offset) << "\n"
      << "localization_drift: " << flowVector(scenario.localization.drift) << "\n";
  out << "simulation: " << flowSettings(scenario.simulation) << "\n"
      << "reactive: " << flowSettings(scenario.reactive) << "\n"
      << "follower: " << flowSettings(scenario.follower) << "\n";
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
