// Scenario files: YAML (and JSON-style YAML) read with yaml-cpp, validated field by field.
// Every rejection is a ScenarioError whose message names the field by its full path.

#include "pathdeform/io/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <string_view>
#include <tuple>

#include "pathdeform/check/geometry.hpp"
#include "pathdeform/io/map_file.hpp"
#include "pathdeform/io/settings_schema.hpp"
#include "pathdeform/models.hpp"
#include "scenario_sections.hpp"
#include "settings_reader.hpp"
#include "yaml_reader.hpp"

namespace pathdeform::io {

using namespace yaml;  // the typed node reading (yaml_reader.hpp)

namespace {

/// Resource guards: a scenario may not ask for more than this.
constexpr double kMaxBoundarySamples = 1'000'000;  // sum of polygon perimeters / spacing
constexpr std::size_t kMaxPolygonVertices = 10'000;    // simplicity test is quadratic
constexpr std::size_t kMaxObstacleVertices = 100'000;  // all obstacle polygons together
constexpr std::size_t kMaxBodyVertices = 1'000;
constexpr std::size_t kMaxBodies = 100;
constexpr std::size_t kMaxFileBytes = std::size_t{256} << 20;
constexpr double kMaxSimulationSteps = 1'000'000;  // timeout / dt: the trace keeps every step

// Ranges of the geometry (docs/scenario.md; the world's and the angles' in scenario_sections.hpp).
constexpr double kMaxBodyCoordinate = 100;   // [m] body vertices, the laser's mount



/// A polygon's vertices, |x|, |y| <= limit. A closing vertex (the first one repeated at the
/// end, as GIS formats write it) is dropped.
Polygon toPolygon(const YAML::Node& node, const std::string& field, std::size_t max_vertices,
                  double limit) {
  if (node.IsSequence() && node.size() > max_vertices + 1)
    fail(field, "too many vertices (got " + std::to_string(node.size()) + ", at most " +
                    std::to_string(max_vertices) + ")");
  Polygon polygon;
  forEach(node, field, [&](const YAML::Node& vertex, const std::string& vertex_field, std::size_t) {
    polygon.push_back(toPoint(vertex, vertex_field, limit));
  });
  if (polygon.size() > 1 && polygon.back() == polygon.front()) polygon.pop_back();
  if (polygon.size() > max_vertices)
    fail(field, "too many vertices (got " + std::to_string(polygon.size()) + ", at most " +
                    std::to_string(max_vertices) + ")");
  if (polygon.size() < 3)
    fail(field, "needs at least 3 vertices (got " + std::to_string(polygon.size()) + ")");
  return polygon;
}

/// Fails with the ground-truth geometry's reason when an obstacle outline has a repeated
/// vertex, no area, or edges that cross (check::polygonProblem, Boost.Geometry).
void checkPolygon(const Polygon& polygon, const std::string& field) {
  if (std::string why = check::polygonProblem(polygon); !why.empty()) fail(field, why);
}

/// A body polygon: convex, counter-clockwise after reversing a clockwise one.
Polygon toBodyPolygon(const YAML::Node& node, const std::string& field) {
  Polygon polygon = toPolygon(node, field, kMaxBodyVertices, kMaxBodyCoordinate);
  if (std::string why = convexBodyProblem(polygon); !why.empty()) fail(field, why);
  return polygon;
}

// --- robot -----------------------------------------------------------------------------------

std::string frameList(const KinematicModel& model) {
  std::string list;
  for (int f = 0; f < model.frameCount(); ++f) list += (f ? ", " : "") + model.frameName(f);
  return list;
}

void readRobot(const YAML::Node& node, Scenario& scenario) {
  const std::string path = "robot";
  // The keys: model, every built-in model's parameters, bodies (models.hpp).
  std::vector<std::string> keys{"model"};
  for (const ModelDescription& d : builtInModels())
    for (const ModelParameter& p : d.parameters) keys.push_back(p.key);
  keys.push_back("trailers");
  keys.push_back("bodies");
  const Fields fields(node, path, keys);
  const std::string model_field = fields.field("model");
  const YAML::Node model_node = fields.require("model");
  if (!model_node.IsScalar())
    fail(model_field, "expected " + modelNames() + " (got " + describe(model_node) + ")");
  const std::string model = model_node.Scalar();
  const ModelDescription* description = findModel(model);
  if (description == nullptr)
    fail(model_field,
         "unknown model " + describe(model_node) + " (expected " + modelNames() + ")");

  std::vector<double> values;
  for (const ModelDescription& d : builtInModels())
    for (const ModelParameter& p : d.parameters) {
      const auto value = fields.get(p.key);
      if (&d != description) {
        if (value)
          fail(fields.field(p.key),
               "unknown key for model " + model + " (only for " + d.name + ")");
        continue;
      }
      if (!value) {
        values.push_back(p.default_value);
      } else if (p.kind == ModelParameter::Kind::Length) {
        values.push_back(toPositiveIn(*value, fields.field(p.key), Bounds{p.min, p.max, "m"}));
      } else {
        values.push_back(toOpenInterval(*value, fields.field(p.key), p.max, p.max_text));
      }
    }
  scenario.model = description->make(values);
  if (const auto trailers = fields.get("trailers")) {
    const std::string trailers_field = fields.field("trailers");
    if (!description->make_towing)
      fail(trailers_field, "the " + model +
                               " model tows its one trailer itself (l_r, l_t); for trailers, "
                               "use model: unicycle or car");
    if (trailers->IsSequence() && trailers->size() > Articulated::kMaxTrailers)
      fail(trailers_field, "too many trailers (got " + std::to_string(trailers->size()) +
                               ", at most " + std::to_string(Articulated::kMaxTrailers) + ")");
    std::vector<Articulated::Link> links;
    forEach(*trailers, trailers_field,
            [&](const YAML::Node& trailer, const std::string& field, std::size_t) {
              const Fields link_fields(trailer, field, {"hitch", "length", "max_angle"});
              Articulated::Link link;
              const YAML::Node hitch = link_fields.require("hitch");
              link.hitch = checkRange(toNumber(hitch, link_fields.field("hitch")), hitch,
                                      link_fields.field("hitch"), Bounds{-100.0, 100.0, "m"});
              link.length = toPositiveIn(link_fields.require("length"),
                                         link_fields.field("length"), Bounds{1e-3, 100.0, "m"});
              if (const auto max_angle = link_fields.get("max_angle"))
                link.max_angle = toOpenInterval(*max_angle, link_fields.field("max_angle"),
                                                std::numbers::pi, "pi");
              links.push_back(link);
            });
    if (links.empty()) fail(trailers_field, "needs at least one trailer (or leave it out)");
    scenario.model = description->make_towing(values, std::move(links));
  }

  const auto bodies = fields.get("bodies");
  if (!bodies) {
    scenario.bodies = pathdeform::defaultBodies(*scenario.model);
    return;
  }
  const std::string bodies_field = fields.field("bodies");
  if (bodies->IsSequence() && bodies->size() > kMaxBodies)
    fail(bodies_field, "too many bodies (got " + std::to_string(bodies->size()) + ", at most " +
                           std::to_string(kMaxBodies) + ")");
  forEach(*bodies, bodies_field,
          [&](const YAML::Node& body, const std::string& body_field, std::size_t) {
            const Fields body_fields(body, body_field, {"frame", "polygon"});
            int frame = 0;
            if (const auto frame_node = body_fields.get("frame")) {
              const std::string name = toString(*frame_node, body_fields.field("frame"));
              frame = findFrame(*scenario.model, name);
              if (frame < 0)
                fail(body_fields.field("frame"),
                     "unknown frame " + describe(*frame_node) + " for model " + model +
                         " (frames: " + frameList(*scenario.model) + ")");
            }
            scenario.bodies.emplace_back(
                frame, toBodyPolygon(body_fields.require("polygon"), body_fields.field("polygon")));
          });
  if (scenario.bodies.empty()) fail(bodies_field, "needs at least one body");
}

// --- obstacles -------------------------------------------------------------------------------

void readObstacles(const YAML::Node& node, Scenario& scenario) {
  const Fields fields(node, "obstacles", {"points", "polygons", "spacing"});
  if (const auto points = fields.get("points"))
    forEach(*points, fields.field("points"),
            [&](const YAML::Node& point, const std::string& field, std::size_t) {
              scenario.points.push_back(toPoint(point, field, kMaxWorldCoordinate));
            });
  if (const auto spacing = fields.get("spacing"))
    scenario.polygon_spacing = toPositiveIn(*spacing, fields.field("spacing"), {1e-6, 1e3, "m"});
  double boundary_samples = 0.0;
  std::size_t vertices = 0;
  if (const auto polygons = fields.get("polygons"))
    forEach(*polygons, fields.field("polygons"),
            [&](const YAML::Node& polygon_node, const std::string& field, std::size_t) {
              Polygon polygon =
                  toPolygon(polygon_node, field, kMaxPolygonVertices, kMaxWorldCoordinate);
              vertices += polygon.size();
              if (vertices > kMaxObstacleVertices)
                fail(fields.field("polygons"), "too many vertices in all (at most " +
                                                   std::to_string(kMaxObstacleVertices) + ")");
              for (std::size_t i = 0; i < polygon.size(); ++i)
                boundary_samples += 1.0 + (polygon[(i + 1) % polygon.size()] - polygon[i]).norm() /
                                              scenario.polygon_spacing;
              if (boundary_samples > kMaxBoundarySamples)
                fail(fields.field("spacing"), "too many boundary samples (about " +
                                                  formatNumber(boundary_samples) + ", at most " +
                                                  formatNumber(kMaxBoundarySamples) + ")");
              checkPolygon(polygon, field);
              scenario.polygons.push_back(std::move(polygon));
            });
}

// --- deformation -----------------------------------------------------------------------------

void readDeformation(const YAML::Node& node, DeformationSettings& settings) {
  readSettings(node, settings);
  if (const std::string problem = settings.validate(); !problem.empty())
    throw ScenarioError("deformation." + problem);
}

// --- maps ------------------------------------------------------------------------------------

/// A map_server map named by `field` (a file path, relative to base_dir): its resolved path
/// into `file_out`, the map loaded.
std::shared_ptr<const maps::OccupancyMap> readMapFile(const YAML::Node& node,
                                                      const std::string& field,
                                                      const std::string& base_dir,
                                                      std::string& file_out) {
  const std::string text = toString(node, field);
  if (text.empty()) fail(field, "must not be empty");
  namespace fs = std::filesystem;
  fs::path file(text);
  if (file.is_relative() && !base_dir.empty()) file = fs::path(base_dir) / file;
  file_out = file.lexically_normal().string();
  try {
    return std::make_shared<const maps::OccupancyMap>(loadMap(file_out));
  } catch (const maps::MapError& e) {
    fail(field, oneLineMessage(e.what()));
  } catch (const std::exception& e) {  // an unreadable path, out of memory: still this key
    fail(field, file_out + ": " + oneLineMessage(e.what()));
  }
}

void readMap(const YAML::Node& node, const std::string& base_dir, Scenario& scenario) {
  scenario.map = readMapFile(node, "map", base_dir, scenario.map_file);
}

bool readMapUnknown(const YAML::Node& node) {
  const std::string text = toString(node, "map_unknown");
  if (text == "occupied") return true;
  if (text == "free") return false;
  fail("map_unknown", "unknown value " + describe(node) + " (expected occupied or free)");
}

// --- simulation ------------------------------------------------------------------------------

void readWorld(const YAML::Node& node, Scenario& scenario) {
  const Fields fields(node, "world", {"obstacles", "map"});  // the map is loaded last
  std::size_t vertices = 0;
  if (const auto obstacles = fields.get("obstacles"))
    forEach(*obstacles, fields.field("obstacles"),
            [&](const YAML::Node& polygon_node, const std::string& field, std::size_t) {
              Polygon polygon =
                  toPolygon(polygon_node, field, kMaxPolygonVertices, kMaxWorldCoordinate);
              vertices += polygon.size();
              if (vertices > kMaxObstacleVertices)
                fail(fields.field("obstacles"), "too many vertices in all (at most " +
                                                    std::to_string(kMaxObstacleVertices) + ")");
              checkPolygon(polygon, field);
              scenario.world_obstacles.push_back(std::move(polygon));
            });
}

void readSensor(const YAML::Node& node, const Scenario& scenario, sim::LaserSettings& laser,
                const std::string& path = "sensor") {
  // body and pose name the model's frames; fov has a slack the table cannot say.
  readSettings(
      node, laser, [&](const Setting& setting, const YAML::Node& value, const std::string& field) {
        const std::string_view key = setting.key;
        if (key == "body") {
          const std::string name = toString(value, field);
          laser.frame = findFrame(*scenario.model, name);
          if (laser.frame < 0)
            fail(field, "unknown body " + describe(value) + " for model " + scenario.model->name() +
                            " (bodies: " + frameList(*scenario.model) + ")");
        } else if (key == "pose") {
          const auto xyt = toNumbers(value, field, 3, " [x, y, yaw]");
          for (std::size_t i = 0; i < 3; ++i) {
            const Bounds range = i < 2 ? Bounds{-kMaxBodyCoordinate, kMaxBodyCoordinate, "m"}
                                       : Bounds{-kMaxAngle, kMaxAngle, "rad"};
            if (!(std::abs(xyt[i]) <= range.hi))
              failRange(index(field, i), range, formatNumber(xyt[i]));
          }
          laser.mount = Pose2{Vec2(xyt[0], xyt[1]), xyt[2]};
        } else {  // fov: 2 pi written with a few decimals (6.28319) is a full turn
          constexpr double kFullTurn = 2.0 * std::numbers::pi, kSlack = 1e-5;
          laser.fov = toNumber(value, field);
          if (!(laser.fov > 0.0 && laser.fov <= kFullTurn + kSlack))
            fail(field, "must be in (0, 2 pi] (got " + value.Scalar() + ")");
          laser.fov = std::min(laser.fov, kFullTurn);
        }
      },
      path);
}

/// [dx, dy, dtheta] with |dx|, |dy| <= position and |dtheta| <= angle.
Eigen::Vector3d toVector3(const YAML::Node& node, const std::string& field, double position,
                          double angle, const char* position_unit, const char* angle_unit) {
  const auto v = toNumbers(node, field, 3, " [dx, dy, dtheta]");
  for (std::size_t i = 0; i < 3; ++i) {
    const Bounds range =
        i < 2 ? Bounds{-position, position, position_unit} : Bounds{-angle, angle, angle_unit};
    if (!(std::abs(v[i]) <= range.hi)) failRange(index(field, i), range, formatNumber(v[i]));
  }
  return {v[0], v[1], v[2]};
}

void readSimulation(const YAML::Node& node, sim::SimulationSettings& sim) {
  const Fields fields = readSettings(node, sim);
  if (sim.dt > sim.timeout)
    fail(fields.field("dt"), "must not exceed simulation.timeout (got " + formatNumber(sim.dt) +
                                 " > " + formatNumber(sim.timeout) + ")");
  if (sim.timeout / sim.dt > kMaxSimulationSteps)
    fail(fields.field("dt"), "too many steps (timeout/dt = " + formatNumber(sim.timeout / sim.dt) +
                                 ", at most " + formatNumber(kMaxSimulationSteps) + ")");
}

void readFollower(const YAML::Node& node, reactive::FollowerSettings& f) {
  const Fields fields = readSettings(node, f);
  if (f.lqr_step > f.horizon)
    fail(fields.field("lqr_step"), "must not exceed follower.horizon (got " +
                                       formatNumber(f.lqr_step) + " > " + formatNumber(f.horizon) +
                                       ")");
  constexpr double kMaxHorizonSteps = 1e5;  // the Riccati sweep keeps one gain per step
  if (f.horizon / f.lqr_step > kMaxHorizonSteps)
    fail(fields.field("lqr_step"), "too many steps (horizon/lqr_step = " +
                                       formatNumber(f.horizon / f.lqr_step) + ", at most " +
                                       formatNumber(kMaxHorizonSteps) + ")");
}

Scenario parseDocument(const YAML::Node& root, const std::string& source,
                       const std::string& default_name, const std::string& base_dir) {
  if (root.IsNull()) fail(source, "empty document");
  if (!root.IsMap())
    fail(source, "expected a mapping at the top level (got " + describe(root) + ")");
  const Fields fields(
      root, "",
      {"name", "robot", "path", "obstacles", "deformation", "map", "map_unknown", "world", "sensor",
       "sensors",
       "localization_error", "localization_drift", "simulation", "reactive", "follower"});
  Scenario scenario;
  scenario.name = default_name;
  scenario.source = source;
  if (const auto name = fields.get("name")) {
    scenario.name = toString(*name, "name");
    if (scenario.name.empty()) fail("name", "must not be empty");
  }
  readRobot(fields.require("robot"), scenario);
  // Before the path: the planner's clearance defaults to the deformation's.
  if (const auto deformation = fields.get("deformation"))
    readDeformation(*deformation, scenario.settings);
  else if (const std::string problem = scenario.settings.validate(); !problem.empty())
    throw ScenarioError("deformation." + problem);
  readPath(fields.require("path"), scenario);
  if (const auto obstacles = fields.get("obstacles")) readObstacles(*obstacles, scenario);
  if (const auto map_unknown = fields.get("map_unknown")) {
    if (!fields.has("map")) fail("map_unknown", "only allowed with map");
    scenario.unknown_is_occupied = readMapUnknown(*map_unknown);
  }
  const auto world = fields.get("world");
  if (world) readWorld(*world, scenario);
  // One sensor (`sensor`) or several (`sensors`, e.g. a front laser on the robot and a rear
  // one on the trailer).
  const auto sensor = fields.get("sensor");
  const auto sensors = fields.get("sensors");
  if (sensor && sensors) fail("sensors", "give either sensor (one) or sensors (a list), not both");
  if (sensor) readSensor(*sensor, scenario, scenario.sensors.front());
  if (sensors) {
    constexpr std::size_t kMaxSensors = 16;
    if (!sensors->IsSequence() || sensors->size() == 0)
      fail("sensors", "expected a non-empty list of sensors (got " + describe(*sensors) + ")");
    if (sensors->size() > kMaxSensors)
      fail("sensors", "too many (got " + std::to_string(sensors->size()) + ", at most " +
                          std::to_string(kMaxSensors) + ")");
    scenario.sensors.assign(sensors->size(), sim::LaserSettings{});
    for (std::size_t i = 0; i < sensors->size(); ++i)
      readSensor((*sensors)[i], scenario, scenario.sensors[i], "sensors[" + std::to_string(i) + "]");
  }
  if (const auto offset = fields.get("localization_error"))
    scenario.localization.offset =
        toVector3(*offset, "localization_error", 100.0, std::numbers::pi, "m", "rad");
  if (const auto drift = fields.get("localization_drift"))
    scenario.localization.drift =
        toVector3(*drift, "localization_drift", 1.0, 1.0, "m/m", "rad/m");
  if (const auto simulation = fields.get("simulation"))
    readSimulation(*simulation, scenario.simulation);
  if (const auto reactive = fields.get("reactive")) readSettings(*reactive, scenario.reactive);
  if (const auto follower = fields.get("follower")) readFollower(*follower, scenario.follower);
  // Last: loading a building is the slow part, and every other field is checked by then.
  if (const auto map = fields.get("map")) readMap(*map, base_dir, scenario);
  if (world)
    if (const YAML::Node map = (*world)["map"])
      scenario.world_map = readMapFile(map, "world.map", base_dir, scenario.world_map_file);
  return scenario;
}

/// A file name that goes into results (the default `name`) and messages must be UTF-8.
void checkFileName(const std::string& file) {
  std::size_t bad = 0;
  if (!isValidUtf8(file, &bad))
    fail(printable(file), "the file name is not valid UTF-8 (byte " + std::to_string(bad) +
                              "); rename the file");
}

Scenario parse(const std::string& text, const std::string& source,
               const std::string& default_name) {
  checkFileName(source);
  // YAML text is Unicode (YAML 1.2 §5.1): every string of the scenario (its name, file names,
  // frame names) ends up in result files, which are UTF-8.
  const YAML::Node document = loadDocument(text, source, true, "a scenario");
  if (!document) fail(source, "empty document");
  const std::string base_dir = std::filesystem::path(source).parent_path().string();
  try {
    return parseDocument(document, source, default_name, base_dir);
  } catch (const YAML::Exception& e) {  // conversions we did not foresee
    fail(source, oneLineMessage(e.msg));
  }
}

}  // namespace

std::vector<Body> defaultBodies(const KinematicModel& model) {
  return pathdeform::defaultBodies(model);
}

std::vector<Vec2> Scenario::obstaclePoints() const {
  std::vector<Vec2> all = points;
  for (const auto& polygon : polygons) {
    const auto boundary = sampleBoundary(polygon, polygon_spacing);
    all.insert(all.end(), boundary.begin(), boundary.end());
  }
  if (map) {
    const auto boundary = map->boundaryPoints(unknown_is_occupied);
    all.insert(all.end(), boundary.begin(), boundary.end());
  }
  return all;
}

Scenario parseScenario(const std::string& text, const std::string& source) {
  return parse(text, source, std::filesystem::path(source).stem().string());
}

Scenario loadScenario(const std::string& file) {
  checkFileName(file);
  const std::string text = readFile(file, kMaxFileBytes, file, "a scenario");
  return parse(text, file, std::filesystem::path(file).stem().string());
}

}  // namespace pathdeform::io
