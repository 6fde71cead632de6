// The scenario's `path` section: a path given by samples or by input segments, or a start
// and goal for the planner, with its step and the checks that make it a path the deformation
// and the checker can use (docs/scenario.md, "path").

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "pathdeform/io/scenario.hpp"
#include "pathdeform/io/settings_schema.hpp"
#include "pathdeform/models.hpp"
#include "scenario_sections.hpp"
#include "settings_reader.hpp"
#include "yaml_reader.hpp"

namespace pathdeform::io {

using namespace yaml;

namespace {

constexpr double kMaxPathSamples = 1'000'000;      // S / step, or rows of path.samples
// A planned path's length is not known before planning: its step has a floor instead (1 km
// of path at this step is 10^6 samples).
constexpr double kMinPlannedStep = 1e-3;  // [m]
constexpr double kMaxInput = 1e3;            // |u_i| of a segment
constexpr double kMaxLength = 1e9;           // [units of s] path.length (10^6 cells of 1e3)
// A path's cell may move no point of a body farther than this fraction of the narrowest
// body's width: consecutive footprints then overlap by three quarters of that width, and a
// point swept over between two samples lies within an eighth of it of one of them.
constexpr double kCellMotionFraction = 0.25;
// A goal given with a path must be where the path ends, to this [m, rad].
constexpr double kGoalTolerance = 0.01;
constexpr double kMaxStep = 1e3;  // [units of s] path.step (as path.planner.step in its table)

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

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
    const PlanningKind planning = planningKind(model);
    if (radius == 0.0 && planning != PlanningKind::Unicycle) {
      std::string why = "0 (turning on the spot) is for the unicycle only; the " + model.name() +
                        " needs a positive radius";
      if (planning == PlanningKind::Car || planning == PlanningKind::CarTrailer)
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

}  // namespace

std::string samplesMotionProblem(const KinematicModel& model, const std::vector<Body>& bodies,
                                 const Mat& samples) {
  Eigen::Index worst = 0;
  const CellMotionBound motion = cellMotionBound(bodies);
  const double moved = maxCellMotion(model, bodies, samples, worst);
  if (moved <= motion.bound) return "";
  std::string why = "sample ";
  why += std::to_string(worst);
  why += ": a body moves up to " + formatNumber(moved);
  why += " m from the previous one (" + motion.why() + ")";
  return why;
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

  double step = kDefaultPathStep;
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
  // With a goal: the settings of the plan and of every replan; with a given path: of the
  // replans of a simulation.
  const bool has_planner = fields.has("planner");
  if (const auto planner = fields.get("planner")) readPlanner(*planner, scenario);
  // The lower bounds of planning::turningRadiusLowerBound that need no world: 1 cm, and at
  // most a full turn per planner.step (the world's own bound is checked by the planner); 0 is
  // the unicycle turning on the spot (readPlanner).
  if ((has_goal || has_planner) && scenario.planner.turning_radius != 0.0 &&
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
      if (per_s * std::min(h, kDefaultPathStep) <= motion.bound)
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


}  // namespace pathdeform::io
