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
#include "yaml_reader.hpp"

namespace pathdeform::io {

using namespace yaml;  // the typed node reading (yaml_reader.hpp)

namespace {

/// Resource guards: a scenario may not ask for more than this.
constexpr double kMaxPathSamples = 1'000'000;      // S / step, or rows of path.samples
constexpr double kMaxBoundarySamples = 1'000'000;  // sum of polygon perimeters / spacing
constexpr std::size_t kMaxPolygonVertices = 10'000;    // simplicity test is quadratic
constexpr std::size_t kMaxObstacleVertices = 100'000;  // all obstacle polygons together
constexpr std::size_t kMaxBodyVertices = 1'000;
constexpr std::size_t kMaxBodies = 100;
constexpr std::size_t kMaxFileBytes = std::size_t{256} << 20;
constexpr double kMaxSimulationSteps = 1'000'000;  // timeout / dt: the trace keeps every step
// A planned path's length is not known before planning: its step has a floor instead (1 km
// of path at this step is 10^6 samples).
constexpr double kMinPlannedStep = 1e-3;  // [m]

// Ranges of the geometry (docs/scenario.md): far beyond any robot or building, well inside
// what the arithmetic survives (a footprint at 1e6 m still has millimetre resolution).
constexpr double kMaxWorldCoordinate = 1e6;  // [m] start, goal, samples, obstacles, world
constexpr double kMaxAngle = 1e3;            // [rad] angle (and steering) coordinates
constexpr double kMaxBodyCoordinate = 100;   // [m] body vertices, the laser's mount
constexpr double kMaxInput = 1e3;            // |u_i| of a segment
constexpr double kMaxLength = 1e9;           // [units of s] path.length (10^6 cells of 1e3)
// A path's cell may move no point of a body farther than this fraction of the narrowest
// body's width: consecutive footprints then overlap by three quarters of that width, and a
// point swept over between two samples lies within an eighth of it of one of them.
constexpr double kCellMotionFraction = 0.25;
// A goal given with a path must be where the path ends, to this [m, rad].
constexpr double kGoalTolerance = 0.01;
constexpr double kMaxStep = 1e3;  // [units of s] path.step (as path.planner.step in its table)

// --- settings sections: read from their tables (settings_schema.hpp) --------------------------

/// A setting's unit in messages: none for lengths along the path (their unit is the inputs').
std::string messageUnit(const Setting& setting) {
  const std::string_view unit = setting.unit;
  return unit.empty() || unit == kUnitsOfS ? std::string() : " " + std::string(unit);
}

/// A number against the range its table declares, with the messages of docs/scenario.md.
void checkSetting(double value, const YAML::Node& node, const std::string& field,
                  const Setting& setting, bool integer) {
  const Range& range = setting.range;
  const std::string got = " (got " + node.Scalar() + ")", unit = messageUnit(setting);
  auto bound = [integer](double b) {
    return integer ? std::to_string(static_cast<long long>(b)) : boundText(b);
  };
  if (!range.validated) {
    if (range.sign == Sign::Positive && !(value > 0.0)) fail(field, "must be positive" + got);
    if (range.sign == Sign::NonNegative && !(value >= 0.0))
      fail(field, "must be non-negative" + got);
    if (range.sign == Sign::AtLeast && !(value >= range.lo))
      fail(field, "must be at least " + bound(range.lo) + unit + got);
  }
  if (range.hi_limit && value > range.hi) fail(field, "at most " + bound(range.hi) + unit + got);
  if (range.validated || (value >= range.lo && value <= range.hi)) return;
  if (integer)
    fail(field, "must be an integer in [" + bound(range.lo) + ", " + bound(range.hi) + "]" + got);
  if (std::isinf(range.lo)) fail(field, "must be at most " + bound(range.hi) + unit + got);
  fail(field, "must be in [" + bound(range.lo) + ", " + bound(range.hi) + "]" + unit + got);
}

/// One of an enum's values by name: "unknown direction "x" (expected optimal or simple)".
template <class E>
E toChoice(const YAML::Node& node, const std::string& field, const Setting& setting) {
  const std::string text = toString(node, field);
  const std::vector<E> values = choices(E{});
  std::string expected;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (text == to_string(values[i])) return values[i];
    expected += (i == 0 ? "" : i + 1 == values.size() ? " or " : ", ") + to_string(values[i]);
  }
  fail(field, "unknown " + std::string(setting.noun ? setting.noun : setting.key) + " " +
                  describe(node) + " (expected " + expected + ")");
}

template <class S>
void readField(const YAML::Node& node, const std::string& field, const Field<S>& setting,
               S& settings) {
  std::visit(
      [&](auto member) {
        if constexpr (!std::is_same_v<decltype(member), std::monostate>) {
          using T = std::remove_reference_t<decltype(settings.*member)>;
          if constexpr (std::is_same_v<T, double>) {
            if (setting.range.null_none && node.IsNull()) {  // none, as in the JSON files
              settings.*member = std::numeric_limits<double>::infinity();
              return;
            }
            const double value = toNumber(node, field);
            checkSetting(value, node, field, setting, false);
            settings.*member = value;
          } else if constexpr (std::is_same_v<T, bool>) {
            settings.*member = toBool(node, field);
          } else if constexpr (std::is_enum_v<T>) {
            settings.*member = toChoice<T>(node, field, setting);
          } else {  // int, unsigned
            const int value = toInt(node, field);
            checkSetting(value, node, field, setting, true);
            settings.*member = static_cast<T>(value);
          }
        }
      },
      setting.member);
}

/// Reads a settings section from its table, in the table's order; the keys the table leaves
/// to its section (by_hand, or without a member) go to by_hand(setting, value, field).
/// Returns the section's entries, for the checks between keys.
template <class S, class ByHand = std::nullptr_t>
Fields readSettings(const YAML::Node& node, S& settings, ByHand by_hand = nullptr,
                    const std::string& path = {}) {
  const Section<S>& section = schema<S>();
  std::vector<std::string> keys;
  for (const Field<S>& field : section.fields) keys.push_back(field.key);
  Fields fields(node, path.empty() ? std::string(section.path) : path, keys);
  for (const Field<S>& field : section.fields) {
    const auto value = fields.get(field.key);
    if (!value) continue;
    if (!field.by_hand && !std::holds_alternative<std::monostate>(field.member))
      readField(*value, fields.field(field.key), field, settings);
    else if constexpr (!std::is_same_v<ByHand, std::nullptr_t>)
      by_hand(field, *value, fields.field(field.key));
  }
  return fields;
}

/// A configuration of n numbers: x, y within kMaxWorldCoordinate [m], the others (angles,
/// steering) within kMaxAngle [rad].
Vec toConfiguration(const YAML::Node& node, const std::string& field, int n,
                    const std::string& note) {
  Vec q = toVec(node, field, n, note);
  for (int i = 0; i < n; ++i) {
    const Bounds range = i < 2 ? Bounds{-kMaxWorldCoordinate, kMaxWorldCoordinate, "m"}
                               : Bounds{-kMaxAngle, kMaxAngle, "rad"};
    if (!(std::abs(q[i]) <= range.hi))
      failRange(index(field, std::size_t(i)), range, formatNumber(q[i]));
  }
  return q;
}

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

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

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

  const auto bodies = fields.get("bodies");
  if (!bodies) {
    scenario.bodies = description->default_bodies;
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

// --- path ------------------------------------------------------------------------------------

/// The width of a convex polygon: the smallest distance between two parallel lines that
/// enclose it (the smallest, over its edges, of the farthest vertex from that edge's line) [m].
double convexWidth(const Polygon& polygon) {
  const std::size_t m = polygon.size();
  double width = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < m; ++i) {
    const Vec2 a = polygon[i], e = polygon[(i + 1) % m] - a;
    const double length = e.norm();
    if (!(length > 0.0)) continue;
    double farthest = 0.0;
    for (const Vec2& v : polygon) farthest = std::max(farthest, std::abs(cross(e, v - a)) / length);
    width = std::min(width, farthest);
  }
  return width;
}

/// The motion per cell a path may have: kCellMotionFraction of the narrowest body's width.
struct CellMotionBound {
  double width = 0.0;  ///< the narrowest body's width [m]
  double bound = 0.0;  ///< [m]
  std::string why() const {
    return "at most " + formatNumber(bound) + " m, a quarter of the narrowest body's width " +
           formatNumber(width) + " m";
  }
};

CellMotionBound cellMotionBound(const std::vector<Body>& bodies) {
  CellMotionBound b;
  b.width = std::numeric_limits<double>::infinity();
  for (const Body& body : bodies) b.width = std::min(b.width, convexWidth(body.polygon));
  b.bound = kCellMotionFraction * b.width;
  return b;
}

/// An upper bound on how far any point of any body moves between samples j-1 and j (the
/// chord): a point p of a body moves by (R_j - R_{j-1}) p + (t_j - t_{j-1}), at most the motion
/// of the body's centre plus 2 |sin(dtheta / 2)| times its bounding radius. Returns the
/// largest over the cells, and that cell's index (its end sample) in worst.
double maxCellMotion(const KinematicModel& model, const std::vector<Body>& bodies, const Mat& q,
                     Eigen::Index& worst) {
  Mat3X J(3, model.n());
  std::vector<Pose2> before(std::size_t(model.frameCount())), after(before.size());
  auto poses = [&](Eigen::Index j, std::vector<Pose2>& out) {
    for (int f = 0; f < model.frameCount(); ++f)
      out[std::size_t(f)] = model.framePose(f, q.col(j), J);
  };
  double largest = 0.0;
  worst = 0;
  poses(0, before);
  for (Eigen::Index j = 1; j < q.cols(); ++j) {
    poses(j, after);
    for (const Body& body : bodies) {
      const Pose2 &x0 = before[std::size_t(body.frame)], &x1 = after[std::size_t(body.frame)];
      const double turn = 2.0 * std::abs(std::sin(0.5 * (x1.heading - x0.heading)));
      const double motion = (x1.apply(body.center) - x0.apply(body.center)).norm() +
                            turn * body.radius;
      if (!(motion <= largest)) {  // NaN too
        largest = motion;
        worst = j;
        if (!std::isfinite(motion)) return motion;
      }
    }
    std::swap(before, after);
  }
  return largest;
}

void readPlanner(const YAML::Node& node, Scenario& scenario) {
  // turning_radius by hand: 0 means turning on the spot, which only the unicycle can.
  const auto by_hand = [&scenario](const Setting& setting, const YAML::Node& value,
                                   const std::string& field) {
    if (std::string_view(setting.key) != "turning_radius") return;
    const double radius = toNumber(value, field);
    if (!(radius >= 0.0))
      fail(field, "must be positive, or 0 for a unicycle turning on the spot (got " +
                      value.Scalar() + ")");
    const KinematicModel& model = *scenario.model;
    const ModelDescription* d = describeModel(model);
    const PlanningKind planning = d ? d->planning : PlanningKind::None;
    if (radius == 0.0 && planning != PlanningKind::Unicycle) {
      std::string why = "0 (turning on the spot) is for the unicycle only; the " + model.name() +
                        " needs a positive radius";
      if (planning == PlanningKind::Car)
        why += " of at least wheelbase / tan(max_steering) = " +
               formatNumber(planning::defaultTurningRadius(model)) + " m";
      fail(field, why);
    }
    scenario.planner.turning_radius = radius;
  };
  const Fields fields = readSettings(node, scenario.planner, by_hand);
  if (scenario.planner.step < kMinPlannedStep)
    fail(fields.has("step") ? fields.field("step") : "path.step",
         "at least " + formatNumber(kMinPlannedStep) + " for a planned path (got " +
             formatNumber(scenario.planner.step) + ")");
}

/// The path's end against a goal given with it: x, y within kGoalTolerance [m] and theta
/// within kGoalTolerance [rad] (modulo 2 pi). The other coordinates (the trailer's hitch
/// angle, the car's steering angle at arrival) are not imposed, as in planning.
void checkGoalReached(const KinematicModel& model, const Path& path, const Vec& goal,
                      const std::string& field, const char* given) {
  const Vec end = path.back();
  const double position = (end.head<2>() - goal.head<2>()).norm();
  // A goal of two numbers leaves the heading free.
  const double heading =
      goal.size() < 3 ? 0.0 : std::abs(std::remainder(end[2] - goal[2], 2.0 * std::numbers::pi));
  if (position > kGoalTolerance || heading > kGoalTolerance) {
    std::string at;
    for (int i = 0; i < model.n(); ++i) at += (i ? ", " : "") + formatNumber(end[i]);
    fail(field, std::string("not where ") + given + " end: they end at [" + at + "], " +
                    formatNumber(position) + " m and " + formatNumber(heading) +
                    " rad from the goal (at most " + formatNumber(kGoalTolerance) +
                    " m and rad; the goal of a given path is only checked, plan plans to it)");
  }
}

void readPath(const YAML::Node& node, Scenario& scenario) {
  const KinematicModel& model = *scenario.model;
  const int n = model.n(), k = model.k();
  const std::string n_note = " for model " + model.name();
  const Fields fields(
      node, "path",
      {"start", "segments", "samples", "length", "step", "goal", "planner", "reversed"});
  const bool has_segments = fields.has("segments"), has_samples = fields.has("samples");
  const bool has_goal = fields.has("goal");
  if (has_segments && has_samples)
    fail(fields.field("samples"), "give either path.segments or path.samples, not both");
  if (!has_segments && !has_samples && !has_goal)
    fail(fields.field("segments"), "missing required key (or give path.samples or path.goal)");

  constexpr double kDefaultStep = 0.04;
  double step = kDefaultStep;
  if (const auto step_node = fields.get("step"))
    step = toPositiveAtMost(*step_node, fields.field("step"), kMaxStep, "");
  const CellMotionBound motion = cellMotionBound(scenario.bodies);

  // The planner's defaults follow the deformation's clearance and the path's step.
  scenario.planner.clearance = scenario.settings.clearance;
  scenario.planner.step = step;
  // The car's default turning radius is its own minimum, wheelbase / tan(max_steering).
  scenario.planner.turning_radius = planning::defaultTurningRadius(model);
  if (has_goal) {
    // [x, y] leaves the heading (and the other coordinates) to the planner.
    const YAML::Node goal = fields.require("goal");
    const bool position_only = goal.IsSequence() && goal.size() == 2 && n > 2;
    scenario.goal = toConfiguration(goal, fields.field("goal"), position_only ? 2 : n,
                                    n_note + " (or [x, y]: the heading left to the planner)");
  }
  if (const auto planner = fields.get("planner")) {
    if (!has_goal) fail(fields.field("planner"), "only allowed with path.goal");
    readPlanner(*planner, scenario);
  }
  // The lower bounds of planning::turningRadiusLowerBound that need no world: 1 cm, and at
  // most a full turn per planner.step (the world's own bound is checked by the planner); 0 is
  // the unicycle turning on the spot (readPlanner).
  if (has_goal && scenario.planner.turning_radius != 0.0 &&
      scenario.planner.turning_radius <
          planning::turningRadiusLowerBound(Eigen::Vector4d::Zero(), scenario.planner.step))
    fail(fields.field("planner") + ".turning_radius",
         "at least max(" + formatNumber(planning::kMinTurningRadius) +
             " m, planner.step / 2 pi) = " +
             formatNumber(planning::turningRadiusLowerBound(Eigen::Vector4d::Zero(),
                                                            scenario.planner.step)) +
             " m (got " + formatNumber(scenario.planner.turning_radius) +
             "): below 1 cm only the motion checks multiply, and a path turning more than a "
             "full turn per step is not followed by its samples (0: a unicycle turning on the "
             "spot)");
  if (has_goal && !has_segments && !has_samples && scenario.planner.step < kMinPlannedStep)
    fail(fields.field("step"), "at least " + formatNumber(kMinPlannedStep) +
                                   " for a planned path (got " +
                                   formatNumber(scenario.planner.step) + ")");
  // A planned path moves its reference point by about one step per cell.
  if (has_goal && scenario.planner.step > motion.bound) {
    const auto planner = fields.get("planner");
    const bool own = planner && planner->IsMap() && static_cast<const YAML::Node&>(*planner)["step"];
    fail(own ? fields.field("planner") + ".step" : fields.field("step"),
         "too coarse for a planned path of this robot (got " +
             formatNumber(scenario.planner.step) + "; " + motion.why() + ")");
  }
  bool reversed = false;
  if (const auto reversed_node = fields.get("reversed")) {
    reversed = toBool(*reversed_node, fields.field("reversed"));
    if (!has_segments) fail(fields.field("reversed"), "only allowed with path.segments");
    if (has_goal) fail(fields.field("reversed"), "not allowed with path.goal");
  }

  if (!has_segments && !has_samples) {  // planned later: start and goal only
    if (fields.has("length")) fail(fields.field("length"), "only allowed with path.samples");
    scenario.start = toConfiguration(fields.require("start"), fields.field("start"), n, n_note);
    return;
  }

  if (has_segments) {
    if (fields.has("length"))
      fail(fields.field("length"),
           "only allowed with path.samples (segments give their own lengths)");
    const Vec start = toConfiguration(fields.require("start"), fields.field("start"), n, n_note);
    scenario.start = start;
    std::vector<InputSegment> segments;
    std::vector<double> ends;  // s at the end of each segment
    double total_length = 0.0;
    const std::string segments_field = fields.field("segments");
    forEach(fields.require("segments"), segments_field,
            [&](const YAML::Node& segment, const std::string& segment_field, std::size_t) {
              const Fields segment_fields(segment, segment_field, {"inputs", "length"});
              InputSegment s;
              const std::string inputs_field = segment_fields.field("inputs");
              s.inputs = toVec(segment_fields.require("inputs"), inputs_field, k, n_note);
              for (int i = 0; i < k; ++i)
                if (!(std::abs(s.inputs[i]) <= kMaxInput))
                  failRange(index(inputs_field, std::size_t(i)), {-kMaxInput, kMaxInput, ""},
                            formatNumber(s.inputs[i]));
              // Its upper bound is the sample count's: S / step <= 10^6, step <= kMaxStep.
              s.length = toPositive(segment_fields.require("length"), segment_fields.field("length"));
              total_length += s.length;
              ends.push_back(total_length);
              segments.push_back(std::move(s));
            });
    if (segments.empty()) fail(segments_field, "needs at least one segment");
    const double cells = std::ceil(total_length / step);  // the uniform grid of integrateInputs
    if (cells > kMaxPathSamples)
      fail(fields.field("step"), "too many samples (S/step = " + formatNumber(cells) +
                                     ", at most " + formatNumber(kMaxPathSamples) + ")");
    try {
      scenario.initial_path = integrateInputs(model, start, segments, step);
    } catch (const std::exception& e) {
      fail(segments_field, std::string("cannot integrate: ") + e.what());
    }
    if (!scenario.initial_path.samples().allFinite())
      fail(segments_field, "integration gives a non-finite configuration");
    // An angle turning by more than pi in one cell cannot be told from the opposite turn: the
    // samples would not describe the motion (and would not read back as path.samples).
    const Mat& q = scenario.initial_path.samples();
    for (int a : model.angleCoordinates())
      for (Eigen::Index j = 1; j < q.cols(); ++j)
        if (std::abs(q(a, j) - q(a, j - 1)) >= std::numbers::pi)
          fail(fields.field("step"),
               "too coarse for these inputs: " + model.coordinateNames()[std::size_t(a)] +
                   " turns by " + formatNumber(std::abs(q(a, j) - q(a, j - 1))) +
                   " rad in one step (less than pi needed; got step " +
                   formatNumber(scenario.initial_path.step()) + ")");
    // The motion per cell: a step far larger than the bodies would let the path jump over
    // what lies between its samples.
    Eigen::Index worst = 0;
    const double h = scenario.initial_path.step();
    const double moved = maxCellMotion(model, scenario.bodies, q, worst);
    if (!(moved <= motion.bound)) {
      // The cell's fastest segment is the one to blame.
      const double s0 = static_cast<double>(worst - 1) * h, s1 = static_cast<double>(worst) * h;
      std::size_t i = 0;
      double fastest = -1.0;
      for (std::size_t j = 0; j < segments.size(); ++j) {
        const double begin = j == 0 ? 0.0 : ends[j - 1];
        if (begin > s1 || ends[j] < s0) continue;
        const double speed = segments[j].inputs.cwiseAbs().maxCoeff();
        if (speed > fastest) fastest = speed, i = j;
      }
      const double per_s = moved / h;  // [m per unit of s]
      const std::string what = "a body moves up to " + formatNumber(moved) +
                               " m in one cell of the path (step " + formatNumber(h) + "; " +
                               motion.why() + ")";
      if (per_s * std::min(h, kDefaultStep) <= motion.bound)
        fail(fields.field("step"), "too coarse: " + what + "; use a step of at most " +
                                       formatNumber(motion.bound / per_s));
      fail(index(segments_field, i) + ".inputs",
           "too fast for the step: " + what + "; lower these inputs or path.step");
    }
    if (scenario.goal) checkGoalReached(model, scenario.initial_path, *scenario.goal,
                                        fields.field("goal"), "path.segments");
    // A reversing manoeuvre: integrated forward from `start` (integrating a trailer backward
    // is unstable), then driven from the far end back to `start`.
    if (reversed) scenario.initial_path = scenario.initial_path.reversed();
    return;
  }

  if (fields.has("start"))
    fail(fields.field("start"), "not allowed with path.samples (the first sample is the start)");
  const std::string samples_field = fields.field("samples");
  const YAML::Node samples_node = fields.require("samples");
  if (!samples_node.IsSequence())
    fail(samples_field, "expected a sequence (got " + describe(samples_node) + ")");
  const std::size_t count = samples_node.size();
  if (count < 2)
    fail(samples_field, "needs at least 2 samples (got " + std::to_string(count) + ")");
  if (static_cast<double>(count) > kMaxPathSamples + 1)
    fail(samples_field, "too many samples (got " + std::to_string(count) + ", at most " +
                            formatNumber(kMaxPathSamples + 1) + ")");
  Mat samples(n, static_cast<Eigen::Index>(count));
  forEach(samples_node, samples_field,
          [&](const YAML::Node& row, const std::string& row_field, std::size_t j) {
            samples.col(static_cast<Eigen::Index>(j)) = toConfiguration(row, row_field, n, n_note);
          });
  unwrapAngles(model, samples);

  double length = 0.0;
  if (const auto length_node = fields.get("length")) {
    length = toPositiveAtMost(*length_node, fields.field("length"), kMaxLength, "");
  } else {
    for (Eigen::Index j = 1; j < samples.cols(); ++j)
      length += (samples.block<2, 1>(0, j) - samples.block<2, 1>(0, j - 1)).norm();
    if (!(length > 0.0) || !std::isfinite(length))
      fail(fields.field("length"),
           "missing, and the x-y polyline of path.samples has no length to default to");
  }
  {
    Eigen::Index worst = 0;
    const double moved = maxCellMotion(model, scenario.bodies, samples, worst);
    if (!(moved <= motion.bound))
      fail(index(samples_field, std::size_t(worst)),
           "too far from the previous sample: a body moves up to " + formatNumber(moved) + " m (" +
               motion.why() + "); add samples in between");
  }
  try {
    scenario.initial_path = Path(length, std::move(samples));
  } catch (const std::exception& e) {
    fail(samples_field, e.what());
  }
  // Samples are used as given: they must be drivable (spec §2.2, u_perp = 0 up to the
  // tolerance that a deformation's success also needs).
  int cell = -1;
  const double deviation = maxNonholonomicDeviation(model, scenario.initial_path, &cell);
  const double tolerance = scenario.settings.admissibility_tolerance;
  if (!(deviation <= tolerance))
    fail(samples_field, "not admissible: |u_perp| = " + formatNumber(deviation) +
                            " between samples " + std::to_string(cell) + " and " +
                            std::to_string(cell + 1) +
                            " (the robot would slide sideways; at most "
                            "deformation.admissibility_tolerance = " +
                            formatNumber(tolerance) + ")");
  if (scenario.goal) checkGoalReached(model, scenario.initial_path, *scenario.goal,
                                      fields.field("goal"), "path.samples");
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
  // A model that is not built in gets the unicycle's (Hilare 2's) box.
  const ModelDescription* d = describeModel(model);
  return (d ? *d : builtInModels().front()).default_bodies;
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
