#include "pathdeform/planning/planner.hpp"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <Eigen/QR>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <sstream>

#include "dubins.hpp"
#include "field_search.hpp"
#include "search.hpp"
#include "shortcut.hpp"
#include "steering.hpp"

namespace pathdeform::planning {

std::string to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::Planned:
      return "planned";
    case PlanStatus::StartInvalid:
      return "start_invalid";
    case PlanStatus::GoalInvalid:
      return "goal_invalid";
    case PlanStatus::NoPath:
      return "no_path";
    case PlanStatus::InvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

constexpr double kPi = std::numbers::pi;
// kMotionResolution (planner.hpp): the largest displacement of any body point between two
// states OMPL checks on a motion [m]. The OMPL checker asks for this much clearance on top
// of settings.clearance, so that the motion between checks, and the ~1e-4 m by which the
// integrated path differs from OMPL's curves, stay clear: the final check of the result
// then rarely rejects a plan.
/// Smallest motion bound of the final check [m] (with planner.clearance 0).
constexpr double kMinFinalResolution = 1e-3;
/// The motion checks and the final check look at the clock every this many configurations.
constexpr int kClockInterval = 64;
/// Attempts whose solutions are compared (each attempt's first solution, shortened; the
/// cheapest that passes every check is returned); when none of them passes, the attempts go
/// on until one does, as for the trailer, whose footprint the search does not see.
constexpr int kAttempts = 3;
// What an attempt's shortcut pass and checks count against settings.iterations besides its
// search: a trailer's solutions are often all rejected by the checks, and the attempts that
// follow would otherwise run until the time limit.
constexpr std::uint64_t kAttemptWork = 500;
/// A goal of two numbers [x, y] may be reached at this many headings, evenly spaced.
constexpr int kFreeHeadings = 8;
/// Turn-drive-turn distance: metres per radian of turn on the spot, at least this [m].
constexpr double kMinTurnWeight = 0.1;
/// The car steers to at most max_steering (1 - this): the integrated phi then never
/// exceeds the bound by rounding (Newton's end correction absorbs the curvature change).
constexpr double kSteeringMargin = 1e-9;
/// Steering rate of the car's standstill steering segments [rad per unit s].
constexpr double kSteeringRate = 1.0;
/// Tolerances on the end reached by integrateInputs against the goal.
constexpr double kEndPositionTolerance = 1e-3;  // [m]
constexpr double kEndHeadingTolerance = 1e-6;   // [rad]
/// The full-configuration search tests motions at configurations at most this far apart in
/// any body point [m] (the final check then tests every 1 cm).
constexpr double kSearchResolution = 0.04;
/// Its grid [I]: x and y in cells of this many turning radii (coarse first, then fine; 0.1
/// to 1 m), theta in kSearchHeadings bins, every hitch angle in bins of kSearchHitchBin
/// (measured on the shared maps with the trailer robot, 10 pairs each: 72 bins of theta, 10
/// degree hitch bins and 0.2 m cells planned 18 of 40 pairs in 5 s; 36, 20 degrees and 0.4 m
/// 32 of 40).
/// A towing vehicle's search integrates, and its route is returned, on cells this much
/// shorter than planner.step: room for Newton's length corrections (~1e-4 relative at most)
/// before the path would need one more cell, which would shift every cell off its segment.
constexpr double kTowingCellHeadroom = 1e-4;
constexpr double kSearchCoarseCell = 0.5;
/// How far beyond what it needs the search measures a configuration's clearance: the tests of
/// the configurations that follow along a primitive, while their body motion stays within it,
/// reduce to the bounds and the map's free space (search.hpp) [m].
constexpr double kSearchSlack = 0.2;
constexpr double kSearchFineCell = 0.25;
constexpr int kSearchHeadings = 36;
constexpr double kSearchHitchBin = 0.35;  // [rad]
/// Exact shots and the goal tree (search.hpp) where the goal's hitch angles are imposed.
constexpr bool kExactShots = true;
/// A model known by its fields alone: the frames' displacement between two configurations
/// times this bounds the motion of their points along the interpolation between them [I].
constexpr double kFieldMotionFactor = 1.25;
/// Its end must match the goal in every coordinate within this (steering by shooting
/// reaches ~1e-10; the returned route is integrated again from the start).
constexpr double kFieldEndTolerance = 1e-6;

enum class Kind { Unicycle, Car, Trailer };

double wrapAngle(double a) { return std::remainder(a, 2.0 * kPi); }

/// splitmix64: independent 32-bit seeds for every random stream of every attempt.
std::uint_fast32_t mixSeed(unsigned seed, std::uint64_t stream) {
  std::uint64_t z = (std::uint64_t{seed} << 32) + stream + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return static_cast<std::uint_fast32_t>((z ^ (z >> 31)) & 0xFFFFFFFFull);
}

/// OMPL logs through a process-wide handler, and plan() reports what went wrong itself:
/// OMPL is silent while any plan() runs. The level is saved by the first of concurrent
/// plan() calls and restored by the last (a save and restore per call, as before, raced:
/// one call restored the level while another was still planning, which then logged).
class QuietOmpl {
 public:
  QuietOmpl() {
    const std::lock_guard<std::mutex> lock(mutex());
    if (count()++ == 0) {
      saved() = ompl::msg::getLogLevel();
      ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    }
  }
  ~QuietOmpl() {
    const std::lock_guard<std::mutex> lock(mutex());
    if (--count() == 0) ompl::msg::setLogLevel(saved());
  }
  QuietOmpl(const QuietOmpl&) = delete;
  QuietOmpl& operator=(const QuietOmpl&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static int& count() {
    static int n = 0;
    return n;
  }
  static ompl::msg::LogLevel& saved() {
    static ompl::msg::LogLevel level = ompl::msg::LOG_INFO;
    return level;
  }
};

// ---------------------------------------------------------------------------------------
// Exact polygon distances, for the known polygons.

/// Axis-aligned box (min x, min y, max x, max y) of a polygon.
Eigen::Vector4d boxOf(const Polygon& polygon) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector4d box(inf, inf, -inf, -inf);
  for (const Vec2& v : polygon) {
    box[0] = std::min(box[0], v.x());
    box[1] = std::min(box[1], v.y());
    box[2] = std::max(box[2], v.x());
    box[3] = std::max(box[3], v.y());
  }
  return box;
}

/// Distance between a convex polygon and a simple one [m], 0 when they overlap (either inside
/// the other included); any value >= cap when their boxes are at least cap apart.
double polygonDistance(const Polygon& a, const Eigen::Vector4d& box_a, const Polygon& b,
                       const Eigen::Vector4d& box_b, double cap) {
  const double gap_x = std::max({box_a[0] - box_b[2], box_b[0] - box_a[2], 0.0});
  const double gap_y = std::max({box_a[1] - box_b[3], box_b[1] - box_a[3], 0.0});
  const double gap = std::hypot(gap_x, gap_y);
  if (gap > 0.0 && gap >= cap) return gap;
  // The core's exact distance (a body is convex); overlap and containment read as 0.
  return std::max(0.0, signedPolygonDistance(a, b));
}

// ---------------------------------------------------------------------------------------
// Validity of a configuration.

/// Clearance of every body, free space at every body's frame origin and centre, the model's
/// coordinate bounds and the world bounds for the reference point. `robot_only` restricts
/// the test to the bodies of frame 0 and skips the coordinate bounds: what OMPL can check
/// from (x, y, theta) alone.
class Validity {
 public:
  Validity(const KinematicModel& model, const std::vector<Body>& bodies, const PlanningWorld& world,
           double clearance)
      : model_(model), world_(world), clearance_(clearance), bounds_(model.bounds()) {
    for (const Body& body : bodies)
      checks_.push_back(
          {body, ObstaclePotential(model, {body}, PotentialShape{}, InsideMode::Penetration)});
    for (const Polygon& polygon : world_.polygons) polygon_boxes_.push_back(boxOf(polygon));
  }

  /// The clearance this configuration must have at least (settings.clearance unless raised).
  double required() const { return clearance_; }
  void setRequired(double clearance) { clearance_ = clearance; }

  bool valid(ConstVecRef q, bool robot_only, double margin) const {
    return slack(q, robot_only, margin, 0.0) >= 0.0;
  }

  /// -1 when q is not valid (valid(q, robot_only, margin) is false); otherwise how far, up to
  /// `extra`, every body's distance to the obstacle points and known polygons exceeds what q
  /// needs [m]: a motion from q that moves no body point by more than the slack stays clear of
  /// them (the map's free space and the bounds still need a test, partOfValid).
  double slack(ConstVecRef q, bool robot_only, double margin, double extra) const {
    if (!partOfValid(q, robot_only)) return -1.0;
    double slack = extra;
    if (hasObstacles()) {
      const double need_points = std::max(clearance_, world_.point_extent) + margin;
      for (const auto& c : checks_) {
        if (robot_only && c.body.frame != 0) continue;
        const double d = c.potential.clearance(*world_.obstacles, q, need_points + slack);
        if (d < need_points) return -1.0;
        slack = std::min(slack, d - need_points);
      }
    }
    if (!world_.polygons.empty()) {
      const double need = clearance_ + margin;
      for (const auto& c : checks_) {
        if (robot_only && c.body.frame != 0) continue;
        const double d = polygonClearance(c.body, q, need + slack).first;
        if (!(d > 0.0) || d < need) return -1.0;
        slack = std::min(slack, d - need);
      }
    }
    return slack;
  }

  /// The part of valid() that a motion within the slack still needs: the world's bounds, the
  /// coordinate bounds and the map's free space.
  bool partOfValid(ConstVecRef q, bool robot_only) const {
    if (!inWorld(q)) return false;
    if (!robot_only)
      for (const auto& b : bounds_)
        if (!(std::abs(q[b.index]) <= b.max_abs)) return false;
    if (world_.is_free) {
      FrameJacobian J(3, model_.n());
      for (const auto& c : checks_) {
        if (robot_only && c.body.frame != 0) continue;
        const Pose2 X = model_.framePose(c.body.frame, q, J);
        if (!world_.is_free(X.origin) || !world_.is_free(X.apply(c.body.center))) return false;
      }
    }
    return true;
  }

  /// Smallest distance of `body` at q to the known polygons [m] (0 when it overlaps one, any
  /// value >= cap when all are at least cap away) and the index of the nearest (-1: none).
  std::pair<double, int> polygonClearance(const Body& body, ConstVecRef q, double cap) const {
    std::pair<double, int> best{std::numeric_limits<double>::infinity(), -1};
    if (world_.polygons.empty()) return best;
    FrameJacobian J(3, model_.n());
    const Pose2 X = model_.framePose(body.frame, q, J);
    Polygon placed;
    placed.reserve(body.polygon.size());
    for (const Vec2& v : body.polygon) placed.push_back(X.apply(v));
    const Eigen::Vector4d box = boxOf(placed);
    for (std::size_t i = 0; i < world_.polygons.size(); ++i) {
      const double d = polygonDistance(placed, box, world_.polygons[i], polygon_boxes_[i],
                                       std::min(cap, best.first));
      if (d < best.first) best = {d, static_cast<int>(i)};
      if (!(d > 0.0)) break;
    }
    return best;
  }

  /// Smallest clearance over the (robot-only) bodies [m]; +inf without obstacles or bodies.
  double clearance(ConstVecRef q, bool robot_only) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    double best = inf;
    for (const auto& c : checks_) {
      if (robot_only && c.body.frame != 0) continue;
      if (hasObstacles()) best = std::min(best, c.potential.clearance(*world_.obstacles, q, inf));
      best = std::min(best, polygonClearance(c.body, q, inf).first);
    }
    return best;
  }

  /// Why q is not valid, or "" when it is.
  std::string explain(ConstVecRef q, bool robot_only) const {
    std::ostringstream why;
    if (!inWorld(q)) {
      why << "reference point (" << q[0] << ", " << q[1] << ") outside the world bounds";
      return why.str();
    }
    if (!robot_only)
      for (const auto& b : bounds_)
        if (!(std::abs(q[b.index]) <= b.max_abs)) {
          why << coordinateName(b.index) << " = " << q[b.index] << " rad outside the bound +-"
              << b.max_abs << " rad";
          return why.str();
        }
    FrameJacobian J(3, model_.n());
    for (std::size_t i = 0; i < checks_.size(); ++i) {
      const auto& c = checks_[i];
      if (robot_only && c.body.frame != 0) continue;
      const Pose2 X = model_.framePose(c.body.frame, q, J);
      if (world_.is_free && !world_.is_free(X.origin)) {
        why << "frame '" << model_.frameName(c.body.frame) << "' origin (" << X.origin.x() << ", "
            << X.origin.y() << ") is not in free space";
        return why.str();
      }
      if (world_.is_free && !world_.is_free(X.apply(c.body.center))) {
        why << bodyName(i) << ": its centre is not in free space";
        return why.str();
      }
      if (hasObstacles()) {
        const double need = std::max(clearance_, world_.point_extent);
        const double d = c.potential.clearance(*world_.obstacles, q, need);
        if (d < need) {
          why << bodyName(i) << " collides: clearance " << d << " m < required " << need << " m";
          if (world_.point_extent > 0.0)
            why << " (at least half the diagonal of a map cell, " << world_.point_extent
                << " m, as the wall cells are seen by their centres)";
          return why.str();
        }
      }
      const auto [d, polygon] = polygonClearance(c.body, q, clearance_);
      if (!(d > 0.0)) {
        why << bodyName(i) << " overlaps (or lies inside) obstacles.polygons[" << polygon << "]";
        return why.str();
      }
      if (d < clearance_) {
        why << bodyName(i) << " collides: clearance " << d << " m to obstacles.polygons[" << polygon
            << "] < required " << clearance_ << " m";
        return why.str();
      }
    }
    return {};
  }

 private:
  struct BodyCheck {
    Body body;
    ObstaclePotential potential;
  };

  bool hasObstacles() const { return world_.obstacles && !world_.obstacles->empty(); }
  bool inWorld(ConstVecRef q) const {
    const auto& b = world_.bounds;
    return q[0] >= b[0] && q[0] <= b[2] && q[1] >= b[1] && q[1] <= b[3];
  }
  std::string coordinateName(int i) const {
    const auto names = model_.coordinateNames();
    return i < static_cast<int>(names.size()) ? names[i] : "q[" + std::to_string(i) + "]";
  }
  std::string bodyName(std::size_t i) const {
    return "body " + std::to_string(i) + " (frame '" + model_.frameName(checks_[i].body.frame) +
           "')";
  }

  const KinematicModel& model_;
  const PlanningWorld& world_;
  double clearance_;
  std::vector<CoordinateBound> bounds_;
  std::vector<BodyCheck> checks_;
  std::vector<Eigen::Vector4d> polygon_boxes_;
};

// ---------------------------------------------------------------------------------------
// Seeded OMPL components. OMPL seeds every RNG from one process-wide generator whose seed
// can be set once, before the first RNG exists (ompl::RNG::setSeed), so a second plan() in
// the same process would draw other numbers. Instead every random stream the planner uses
// (the state sampler, RRTConnect's own RNG, the shortcut pass) gets a local seed derived
// from settings.seed: same seed, same path, whatever else the process did with OMPL.

/// Uniform (x, y, theta) sampler for the SE(2) spaces, on its own seeded RNG.
class SeededSE2Sampler : public ob::StateSampler {
 public:
  SeededSE2Sampler(const ob::StateSpace* space, std::uint_fast32_t seed)
      : ob::StateSampler(space), bounds_(space->as<ob::SE2StateSpace>()->getBounds()) {
    rng_.setLocalSeed(seed);
  }

  void sampleUniform(ob::State* state) override {
    set(state, rng_.uniformReal(bounds_.low[0], bounds_.high[0]),
        rng_.uniformReal(bounds_.low[1], bounds_.high[1]), rng_.uniformReal(-kPi, kPi));
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    const auto* c = near->as<ob::SE2StateSpace::StateType>();
    set(state, c->getX() + rng_.uniformReal(-distance, distance),
        c->getY() + rng_.uniformReal(-distance, distance),
        c->getYaw() + rng_.uniformReal(-distance, distance));
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double stdDev) override {
    const auto* c = mean->as<ob::SE2StateSpace::StateType>();
    set(state, rng_.gaussian(c->getX(), stdDev), rng_.gaussian(c->getY(), stdDev),
        rng_.gaussian(c->getYaw(), stdDev));
  }

 private:
  void set(ob::State* state, double x, double y, double yaw) const {
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    s->setXY(x, y);
    s->setYaw(yaw);
    space_->enforceBounds(state);
  }
  const ob::RealVectorBounds& bounds_;
};

/// A planner whose own RNG (RRT's goal bias; unused by RRTConnect today) is seeded.
template <class Planner>
class Seeded : public Planner {
 public:
  Seeded(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : Planner(si) {
    this->rng_.setLocalSeed(seed);
  }
};

// ---------------------------------------------------------------------------------------
// Motion checks with a distance bound, a clock and constant memory.

/// The curve a state space follows between two states, as pieces.
using Steer = std::function<Curve(const ob::State*, const ob::State*)>;

SE2Pose poseOf(const ob::State* state) {
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  return {s->getX(), s->getY(), s->getYaw()};
}

/// Checks the space's curve (Reeds-Shepp, Dubins, turn-drive-turn) between two states at
/// configurations at most `resolution` apart in the displacement of any body point of frame
/// 0: along a piece of length L and curvature kappa a point at distance r from the reference
/// point moves at most L (1 + r |kappa|), and r |turn| in a turn on the spot (sweep()).
/// OMPL's DiscreteMotionValidator takes a resolution as a fraction of the space's extent,
/// which is no distance bound on a large map, and keeps a queue of every pending interval
/// (memory grows with the number of checks); this one computes the count from the geometry,
/// visits the configurations in bisection order (coarse first, so a collision shows early)
/// without a queue, and gives up (invalid) past the deadline.
class BoundedMotionValidator : public ob::MotionValidator {
 public:
  BoundedMotionValidator(const ob::SpaceInformationPtr& si, Steer steer, double reach,
                         Clock::time_point deadline, PoseTest may_reverse)
      : ob::MotionValidator(si),
        steer_(std::move(steer)),
        reach_(reach),
        deadline_(deadline),
        may_reverse_(std::move(may_reverse)) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    if (!si_->isValid(s2)) {
      ++invalid_;
      return false;
    }
    ob::State* state = si_->allocState();
    const bool ok = curveValid(
        poseOf(s1), steer_(s1, s2), reach_, kMotionResolution,
        [&](const SE2Pose& p) {
          set(p, state);
          return si_->isValid(state);
        },
        deadline_, may_reverse_);
    si_->freeState(state);
    ++(ok ? valid_ : invalid_);
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const SE2Pose start = poseOf(s1);
    const Curve curve = steer_(s1, s2);
    const double count = std::ceil(sweep(curve, reach_) / kMotionResolution);
    const auto n = std::isfinite(count) && count <= 1e9
                       ? std::max<std::uint64_t>(1, static_cast<std::uint64_t>(count))
                       : std::uint64_t{0};
    ob::State* state = si_->allocState();
    // Reversing where it may not: invalid from the start.
    bool ok = n > 0 && (!may_reverse_ || reversingAllowed(start, curve, reach_, kMotionResolution,
                                                          may_reverse_, deadline_));
    std::uint64_t i = ok ? 1 : 0;
    for (; ok && i <= n; ++i) {
      if (i % kClockInterval == 0 && Clock::now() > deadline_) {
        ok = false;
        break;
      }
      set(poseAtSweep(start, curve, reach_, static_cast<double>(i) / static_cast<double>(n)),
          state);
      if (!si_->isValid(state)) ok = false;
    }
    si_->freeState(state);
    if (ok) {
      ++valid_;
      return true;
    }
    const double t = n > 0 && i > 0 ? static_cast<double>(i - 1) / static_cast<double>(n) : 0.0;
    if (last_valid.first) set(poseAtSweep(start, curve, reach_, t), last_valid.first);
    last_valid.second = t;
    ++invalid_;
    return false;
  }

 private:
  void set(const SE2Pose& p, ob::State* state) const {
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    s->setXY(p.x, p.y);
    s->setYaw(p.theta);
    si_->getStateSpace()->as<ob::SE2StateSpace>()->getSubspace(1)->enforceBounds(
        s->as<ob::SO2StateSpace::StateType>(1));
  }

  Steer steer_;
  double reach_;  ///< farthest body point of frame 0 from the reference point [m]
  Clock::time_point deadline_;
  PoseTest may_reverse_;  ///< PlanningWorld::may_reverse on the robot's pose; empty: anywhere
};

// ---------------------------------------------------------------------------------------
// From curves to inputs.

/// The pieces of OMPL's shortest Reeds-Shepp path (the curve its interpolation follows).
Curve reedsSheppPieces(const ob::ReedsSheppStateSpace& space, double rho, const ob::State* from,
                       const ob::State* to) {
  using RS = ob::ReedsSheppStateSpace;
  const RS::ReedsSheppPath path = space.reedsShepp(from, to);
  Curve curve;
  for (int j = 0; j < 5; ++j) {
    const auto type = path.type_[j];
    if (type == RS::RS_NOP || path.length_[j] == 0.0) continue;
    const double kappa = type == RS::RS_LEFT ? 1.0 / rho : type == RS::RS_RIGHT ? -1.0 / rho : 0.0;
    curve.push_back({path.length_[j] * rho, kappa, 0.0});
  }
  return curve;
}

/// The pieces of a geometric path: the space's curve between consecutive states.
Curve piecesOf(const Steer& steer, const std::vector<ob::State*>& states) {
  Curve pieces;
  for (std::size_t i = 0; i + 1 < states.size(); ++i) {
    const Curve c = steer(states[i], states[i + 1]);
    pieces.insert(pieces.end(), c.begin(), c.end());
  }
  return normalized(pieces);
}

void append(std::vector<InputSegment>& segments, double u1, double u2, double length) {
  if (!(length > 1e-12)) return;
  if (!segments.empty() && segments.back().inputs[0] == u1 && segments.back().inputs[1] == u2) {
    segments.back().length += length;
    return;
  }
  InputSegment seg;
  seg.inputs = Eigen::Vector2d(u1, u2);
  seg.length = length;
  segments.push_back(std::move(seg));
}

/// Unicycle and trailer: u_1 = +-1, u_2 = u_1 kappa; a unicycle's turn on the spot u_1 = 0,
/// u_2 = +-1 over |turn|. Car: steering at standstill (u_1 = 0, u_2 = +-kSteeringRate) to
/// phi = atan(wheelbase kappa) before every piece, then u_1 = +-1, u_2 = 0; from the start's
/// phi at the beginning, to the goal's phi at the end.
std::vector<InputSegment> segmentsOf(Kind kind, const Curve& pieces, const Vec& start,
                                     const Vec& goal, double wheelbase, double max_steering) {
  std::vector<InputSegment> segments;
  // At the car's own minimum radius (the default) atan(wheelbase kappa) is max_steering, and
  // phi integrated to it lands on either side of the bound by rounding: keep it inside.
  const double steering_limit = max_steering * (1.0 - kSteeringMargin);
  double phi = kind == Kind::Car ? start[3] : 0.0;
  auto steerTo = [&](double target) {
    const double dphi = target - phi;
    if (dphi != 0.0)
      append(segments, 0.0, std::copysign(kSteeringRate, dphi), std::abs(dphi) / kSteeringRate);
    phi = target;
  };
  for (const Piece& p : pieces) {
    if (p.length == 0.0) {  // a turn on the spot (radius 0: the unicycle only)
      append(segments, 0.0, std::copysign(1.0, p.turn), std::abs(p.turn));
      continue;
    }
    const double u1 = p.length > 0.0 ? 1.0 : -1.0;
    if (kind == Kind::Car) {
      steerTo(std::clamp(std::atan(wheelbase * p.kappa), -steering_limit, steering_limit));
      append(segments, u1, 0.0, std::abs(p.length));
    } else {
      append(segments, u1, u1 * p.kappa, std::abs(p.length));
    }
  }
  if (kind == Kind::Car) steerTo(goal[3]);
  return segments;
}

/// Turn-drive-turn inputs on whole cells of `step`: every segment spans n = ceil(length /
/// step) cells, its inputs scaled by length / (n step) <= 1 (to rounding). A cell then never mixes
/// a turn on the spot with a straight (a mixed cell is a small arc, and a path of two segments has
/// too few lengths to correct the end with), and the midpoint scheme integrates pure turns
/// and straights exactly: the end is the goal to rounding.
void alignToCells(std::vector<InputSegment>& segments, double step) {
  // A hair below the step, so that rounding never makes the total / cells exceed it (which
  // would add a cell and misalign the grid).
  const double cell = step * (1.0 - 1e-12);
  for (InputSegment& seg : segments) {
    const double cells = std::max(1.0, std::ceil(seg.length / cell - 1e-9));
    seg.inputs *= seg.length / (cells * cell);
    seg.length = cells * cell;
  }
}

/// End of a path minus the goal in (x, y, theta), theta modulo 2 pi.
Eigen::Vector3d endError(const Path& path, const Vec& goal) {
  const auto end = path.back();
  return {end[0] - goal[0], end[1] - goal[1], wrapAngle(end[2] - goal[2])};
}

/// integrateInputs, with the lengths of the motion segments (u_1 != 0, and with
/// `adjust_turns` the turns on the spot) corrected so that the end reaches the goal's (x, y,
/// theta). The midpoint integrator shortens arcs by ~ L h^2 kappa^2 / 24 and cells that
/// straddle a switch of inputs mix them (the car's theta drifts by up to ~1e-4 rad at every
/// steering stop; a unicycle's cell between a turn on the spot and a straight becomes an arc),
/// so the uncorrected end misses the goal by up to ~1e-3 m. Newton's method on relative length
/// changes r_i (len_i (1 + r_i), least norm, finite-difference Jacobian of the discrete map on
/// a fixed grid) removes this; the segments stay exact inputs, so the path stays exactly
/// admissible. The car's steering segments are not adjusted: they set phi, not the pose.
Path integrateToGoal(const KinematicModel& model, const Vec& start, const Vec& goal,
                     std::vector<InputSegment>& segments, double max_step, bool adjust_turns,
                     Clock::time_point deadline) {
  std::vector<std::size_t> moving;
  for (std::size_t i = 0; i < segments.size(); ++i)
    if (segments[i].inputs[0] != 0.0 || adjust_turns) moving.push_back(i);
  auto total = [](const std::vector<InputSegment>& segs) {
    double S = 0.0;
    for (const auto& seg : segs) S += seg.length;
    return S;
  };
  auto small = [](const Eigen::Vector3d& F) {
    return F.head<2>().norm() < 1e-10 && std::abs(F[2]) < 1e-12;
  };
  const int m = static_cast<int>(moving.size());
  const std::vector<InputSegment> original = segments;
  int N = std::max(1, static_cast<int>(std::ceil(total(segments) / max_step - 1e-9)));
  for (int grid = 0;; ++grid) {
    // A fixed number of cells N keeps the discrete map smooth in the lengths.
    auto integrate = [&](const std::vector<InputSegment>& segs) {
      return integrateInputs(model, start, segs, total(segs) / N);
    };
    std::vector<InputSegment> best_segments = original;
    Path best = integrate(best_segments);
    Eigen::Vector3d best_F = endError(best, goal);
    Eigen::VectorXd r = Eigen::VectorXd::Zero(m);
    auto withLengths = [&](const Eigen::VectorXd& rel) {
      std::vector<InputSegment> segs = original;
      for (int k = 0; k < m; ++k) segs[moving[k]].length *= 1.0 + rel[k];
      return segs;
    };
    constexpr double kFdStep = 1e-6;  // relative length change of the finite differences
    for (int it = 0; it < 6 && m > 0 && !small(best_F) && Clock::now() < deadline; ++it) {
      Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, m);
      for (int k = 0; k < m; ++k) {
        Eigen::VectorXd rk = r;
        rk[k] += kFdStep;
        J.col(k) = (endError(integrate(withLengths(rk)), goal) - best_F) / kFdStep;
      }
      if (Clock::now() > deadline) break;  // the end check of the caller rejects the result
      const Eigen::VectorXd next = r - J.completeOrthogonalDecomposition().solve(best_F);
      if (!next.allFinite() || next.minCoeff() <= -0.5) break;
      std::vector<InputSegment> segs = withLengths(next);
      Path p = integrate(segs);
      const Eigen::Vector3d F = endError(p, goal);
      if (!(F.norm() < best_F.norm())) break;
      r = next;
      best = std::move(p);
      best_F = F;
      best_segments = std::move(segs);
    }
    if (best.step() <= max_step || grid > 0) {
      segments = std::move(best_segments);
      return best;
    }
    ++N;  // the corrections lengthened the path past the step: one more cell
  }
}

// ---------------------------------------------------------------------------------------
// The final check of the sampled path.

/// What bounds the displacement of body points along the linear interpolation between two
/// configurations: a point of a frame-0 body at most reach_0 from (x, y) moves at most
/// |dxy| + reach_0 |dtheta|. A point of trailer t (at most reach_t from its hitch H_t) turns
/// about (x, y) with theta, about H_j with phi_j (j <= t): it moves at most |dxy| +
/// |H_t - (x, y)| |dtheta| + sum_{j<t} |H_t - H_j| |dphi_j| + reach_t (|dtheta| + sum_{j<=t}
/// |dphi_j|), the distances bounded by the chain's lengths (for the trailer model: |dxy| +
/// l_r |dtheta| + reach_1 (|dtheta| + |dphi|)).
struct CellMotion {
  struct Trailer {
    double reach = 0.0;  ///< of its bodies from its hitch [m]
    double to_origin = 0.0;  ///< bound on |H_t - (x, y)| [m]
    std::vector<double> to_hitch;  ///< j < t: bound on |H_t - H_j| [m]
  };
  double reach0 = 0.0;
  int first = 3;  ///< index of phi_1 in q
  std::vector<Trailer> trailers;
  /// A model not built in (a FieldModel): its frames' poses at both ends, each frame's
  /// points moving |d origin| + reach_f |d heading| between them, times kFieldMotionFactor
  /// for the interpolation between (not a proof: exact to first order in the step).
  const KinematicModel* field = nullptr;
  std::vector<double> frame_reach;
  double bound(ConstVecRef a, ConstVecRef b) const {
    if (field) return fieldBound(a, b);
    const double dxy = (b.head<2>() - a.head<2>()).norm();
    const double dth = std::abs(b[2] - a[2]);
    double d = dxy + reach0 * dth;
    double turns = dth;  // |dtheta| + sum_{j <= t} |dphi_j|
    for (std::size_t t = 0; t < trailers.size(); ++t) {
      const Trailer& tr = trailers[t];
      turns += std::abs(b[first + static_cast<int>(t)] - a[first + static_cast<int>(t)]);
      double levers = 0.0;
      for (std::size_t j = 0; j < tr.to_hitch.size(); ++j)
        levers += tr.to_hitch[j] * std::abs(b[first + static_cast<int>(j)] -
                                            a[first + static_cast<int>(j)]);
      d = std::max(d, dxy + tr.to_origin * dth + levers + tr.reach * turns);
    }
    return d;
  }
  double fieldBound(ConstVecRef a, ConstVecRef b) const {
    FrameJacobian J(3, field->n());
    double d = 0.0;
    for (int f = 0; f < static_cast<int>(frame_reach.size()); ++f) {
      const Pose2 pa = field->framePose(f, a, J), pb = field->framePose(f, b, J);
      d = std::max(d, (pb.origin - pa.origin).norm() +
                          frame_reach[static_cast<std::size_t>(f)] *
                              std::abs(wrapAngle(pb.heading - pa.heading)));
    }
    return kFieldMotionFactor * d;
  }
};

CellMotion cellMotionOf(const KinematicModel& model, const std::vector<Body>& bodies) {
  CellMotion m;
  if (planningKind(model) == PlanningKind::None) {
    m.field = &model;
    m.frame_reach.assign(static_cast<std::size_t>(model.frameCount()), 0.0);
    for (const Body& b : bodies)
      m.frame_reach.at(static_cast<std::size_t>(b.frame)) =
          std::max(m.frame_reach.at(static_cast<std::size_t>(b.frame)), b.center.norm() + b.radius);
    return m;
  }
  // The chain: (hitch, length) of every trailer.
  std::vector<std::pair<double, double>> chain;
  if (const auto* trailer = dynamic_cast<const Trailer*>(&model)) {
    chain.push_back({trailer->l_r(), trailer->l_t()});
  } else if (const auto* a = dynamic_cast<const Articulated*>(&model)) {
    m.first = a->firstTrailerCoordinate();
    for (const auto& link : a->trailers()) chain.push_back({link.hitch, link.length});
  }
  m.trailers.resize(chain.size());
  // Hitch t's distance from (x, y), and from hitch j: the lengths between them.
  for (std::size_t t = 0; t < chain.size(); ++t) {
    double from_origin = 0.0;
    for (std::size_t i = 0; i < t; ++i) from_origin += std::abs(chain[i].first) + chain[i].second;
    m.trailers[t].to_origin = from_origin + std::abs(chain[t].first);
    for (std::size_t j = 0; j < t; ++j) {
      double between = chain[j].second;
      for (std::size_t i = j + 1; i < t; ++i) between += std::abs(chain[i].first) + chain[i].second;
      m.trailers[t].to_hitch.push_back(between + std::abs(chain[t].first));
    }
  }
  for (const Body& b : bodies) {
    const double reach = b.center.norm() + b.radius;
    double& slot = b.frame == 0 ? m.reach0 : m.trailers.at(b.frame - 1).reach;
    slot = std::max(slot, reach);
  }
  return m;
}

struct FinalCheck {
  std::string rejection;  ///< empty when the path passes
  double min_clearance = std::numeric_limits<double>::infinity();
};

/// Every sample and, in every cell, enough interpolated configurations that consecutive ones
/// are at most `resolution` apart (CellMotion) in any body point; each must pass
/// validity.explain with a clearance of at least max(clearance, resolution / 2).
FinalCheck finalCheck(const Path& path, const Validity& validity, double clearance,
                      const CellMotion& motion, Clock::time_point deadline) {
  FinalCheck out;
  const double resolution =
      std::min(kMotionResolution, std::max(2.0 * clearance, kMinFinalResolution));
  Validity strict = validity;
  strict.setRequired(std::max(clearance, 0.5 * resolution));
  std::int64_t checked = 0;
  Vec q(path.n());
  auto test = [&](double s, ConstVecRef config) {
    if (++checked % kClockInterval == 0 && Clock::now() > deadline) {
      out.rejection = "the time limit ended the final check";
      return false;
    }
    if (std::string why = strict.explain(config, false); !why.empty()) {
      std::ostringstream at;
      at << "at s = " << s << " m: " << why;
      out.rejection = at.str();
      return false;
    }
    out.min_clearance = std::min(out.min_clearance, strict.clearance(config, false));
    return true;
  };
  if (!test(path.s(0), path.sample(0))) return out;
  for (int j = 0; j < path.cells(); ++j) {
    const Vec a = path.sample(j), b = path.sample(j + 1);
    const double pieces = std::ceil(motion.bound(a, b) / resolution);
    if (!std::isfinite(pieces) || pieces > 1e9) {
      out.rejection = "a cell moves the bodies too far to be checked";
      return out;
    }
    const int m = std::max(1, static_cast<int>(pieces));
    for (int i = 1; i <= m; ++i) {
      const double t = static_cast<double>(i) / m;
      q = i == m ? b : Vec((1.0 - t) * a + t * b);
      if (!test(path.s(j) + t * (path.s(j + 1) - path.s(j)), q)) return out;
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------

std::string checkInputs(const KinematicModel& model, const std::vector<Body>& bodies,
                        const PlanningWorld& world, const Vec& start, const Vec& goal,
                        const PlannerSettings& settings) {
  std::ostringstream why;
  auto finitePositive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!finitePositive(settings.time_limit))
    why << "planner.time_limit: must be a positive number of seconds (got " << settings.time_limit
        << ")";
  else if (!(std::isfinite(settings.turning_radius) && settings.turning_radius >= 0.0))
    why << "planner.turning_radius: must be positive, or 0 for a unicycle turning on the spot "
        << "(got " << settings.turning_radius << ")";
  else if (!(std::isfinite(settings.reverse_penalty) && settings.reverse_penalty >= 1.0))
    why << "planner.reverse_penalty: must be at least 1 (got " << settings.reverse_penalty << ")";
  else if (!finitePositive(settings.step))
    why << "planner.step: must be positive (got " << settings.step << ")";
  else if (!(std::isfinite(settings.clearance) && settings.clearance >= 0.0))
    why << "planner.clearance: must be zero or positive (got " << settings.clearance << ")";
  else if (start.size() != model.n())
    why << "start: needs " << model.n() << " coordinates for the " << model.name() << " (got "
        << start.size() << ")";
  else if (goal.size() != model.n())
    why << "goal: needs " << model.n() << " coordinates for the " << model.name() << " (got "
        << goal.size() << ")";
  else if (!start.allFinite())
    why << "start: coordinates must be finite";
  else if (!goal.allFinite())
    why << "goal: coordinates must be finite";
  else if (!world.bounds.allFinite() || !(world.bounds[0] < world.bounds[2]) ||
           !(world.bounds[1] < world.bounds[3]))
    why << "world.bounds: must be finite with min x < max x and min y < max y (got "
        << world.bounds.transpose() << ")";
  if (!why.str().empty()) return why.str();
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].frame < 0 || bodies[i].frame >= model.frameCount() ||
        !isConvexCounterClockwise(bodies[i].polygon)) {
      why << "bodies[" << i << "]: needs a frame of the model and a convex counter-clockwise "
          << "polygon";
      return why.str();
    }
  // A model known by its fields alone is planned without curves of a turning radius (the
  // radius only sizes the search's grid).
  if (planningKind(model) == PlanningKind::None) return {};
  if (settings.turning_radius == 0.0) {
    // Turn-drive-turn curves: no Reeds-Shepp arithmetic, a turn of step rad per cell at most.
    if (planningKind(model) == PlanningKind::Unicycle) return {};
    why << "planner.turning_radius: 0 (turning on the spot) is for the unicycle only; the "
        << model.name() << " needs a positive radius";
    const bool car = planningKind(model) == PlanningKind::Car ||
                     planningKind(model) == PlanningKind::CarTrailer;
    if (car)
      why << " of at least wheelbase / tan(max_steering) = " << defaultTurningRadius(model)
          << " m";
    return why.str();
  }
  if (planningKind(model) == PlanningKind::Car ||
      planningKind(model) == PlanningKind::CarTrailer) {
    const double r_min = defaultTurningRadius(model);
    if (settings.turning_radius < r_min) {
      why << "planner.turning_radius: must be at least wheelbase / tan(max_steering) = " << r_min
          << " m for this car (got " << settings.turning_radius << ")";
      return why.str();
    }
  }
  if (const double r_min = turningRadiusLowerBound(world.bounds, settings.step);
      settings.turning_radius < r_min) {
    const double diagonal =
        std::hypot(world.bounds[2] - world.bounds[0], world.bounds[3] - world.bounds[1]);
    why << "planner.turning_radius: must be at least " << r_min << " m (got "
        << settings.turning_radius << "): ";
    if (r_min == diagonal / kMaxWorldInTurningRadii)
      why << "the world's diagonal of " << diagonal << " m would span more than "
          << kMaxWorldInTurningRadii << " turning radii, where OMPL's Reeds-Shepp arithmetic fails";
    else if (r_min == settings.step / kMaxTurnPerStep)
      why << "the path would turn by more than a full turn per planner.step of " << settings.step
          << " m, which its samples cannot follow (a smaller step allows a "
          << "smaller radius)";
    else
      why << "the planner checks motions at " << kMotionResolution
          << " m and a smaller radius only multiplies the checks (1 cm is a turn on the spot)";
  }
  return why.str();
}

/// Where the robot drives backwards or turns on the spot, every configuration the final check
/// visits (at most kMotionResolution apart in any body point) must pass `may_reverse`: why
/// not, or "".
std::string reversingCheck(const Path& path, const std::function<bool(ConstVecRef)>& may_reverse,
                           const CellMotion& motion, Clock::time_point deadline) {
  Vec q(path.n());
  std::int64_t checked = 0;
  for (int j = 0; j < path.cells(); ++j) {
    const Vec a = path.sample(j), b = path.sample(j + 1);
    const Vec2 d = b.head<2>() - a.head<2>();
    const double heading = 0.5 * (a[2] + b[2]);
    const double along = d.dot(Vec2(std::cos(heading), std::sin(heading)));
    const bool spin = d.norm() <= 1e-9 && std::abs(b[2] - a[2]) > 1e-12;
    if (!(along < -1e-9) && !spin) continue;
    const int m = std::max(1, static_cast<int>(std::ceil(motion.bound(a, b) / kMotionResolution)));
    for (int i = 0; i <= m; ++i) {
      if (++checked % kClockInterval == 0 && Clock::now() > deadline)
        return "the time limit ended the check of the reversing motions";
      const double t = static_cast<double>(i) / m;
      q = (1.0 - t) * a + t * b;
      if (!may_reverse(q)) {
        std::ostringstream why;
        why << "at s = " << path.s(j) + t * (path.s(j + 1) - path.s(j)) << " m: it "
            << (spin ? "turns on the spot" : "drives backwards")
            << " where the planning world allows no reversing (may_reverse)";
        return why.str();
      }
    }
  }
  return {};
}

/// The tractor's inscribed radius about its reference point: the largest distance from it
/// to the edges of a frame-0 body that contains it [m] (0 when none does).
double inscribedRadius(const std::vector<Body>& bodies) {
  double best = 0.0;
  for (const Body& b : bodies) {
    if (b.frame != 0 || !pointInPolygon(b.polygon, Vec2::Zero())) continue;
    double r = std::numeric_limits<double>::infinity();
    for (std::size_t e = 0; e < b.polygon.size(); ++e)
      r = std::min(r, pointSegmentDistance(Vec2::Zero(), b.polygon[e],
                                           b.polygon[(e + 1) % b.polygon.size()]));
    best = std::max(best, r);
  }
  return best;
}

/// The full-configuration search of a towing vehicle (search.hpp), with the planner's checks.
LatticeResult searchTowing(const KinematicModel& model, const std::vector<Body>& bodies,
                           const PlanningWorld& world, const Validity& validity,
                           const CellMotion& motion, const Vec& start,
                           const std::vector<Vec>& goals, bool impose_trailers,
                           const std::vector<int>& trailer_coordinates, bool car,
                           double wheelbase, double max_steering,
                           const PlannerSettings& settings, double cell,
                           const decltype(LatticeProblem::accept)& accept,
                           Clock::time_point deadline, long long max_work) {
  LatticeProblem p;
  p.model = &model;
  p.start = start;
  p.goals = goals;
  p.impose_trailers = impose_trailers;
  p.trailer_coordinates = trailer_coordinates;
  p.hitch_tolerance = kGoalHitchTolerance;
  p.car = car;
  p.wheelbase = wheelbase;
  p.steering_limit = max_steering * (1.0 - kSteeringMargin);
  p.steering_rate = kSteeringRate;
  p.radius = settings.turning_radius;
  p.reverse = settings.reverse;
  p.reverse_penalty = settings.reverse_penalty;
  p.step = settings.step * (1.0 - kTowingCellHeadroom);
  p.cell = std::clamp(cell * settings.turning_radius, 0.1, 1.0);
  p.headings = kSearchHeadings;
  p.hitch_bin = kSearchHitchBin;
  p.accept = accept;
  p.exact_shots = kExactShots;
  // Motions tested every 4 cm of body motion, or every `clearance` when larger (a truck
  // asks for 0.2 m: its 12 m trailer sweeps a lot at every step). The search asks for half
  // that on top of the clearance, less where the start or a goal is tighter (the final
  // check then tests every 1 cm without it).
  p.resolution = std::max(kSearchResolution, settings.clearance);
  double tightest = validity.clearance(start, false);
  for (const Vec& g : goals) tightest = std::min(tightest, validity.clearance(g, false));
  const double asked = std::max(settings.clearance, world.point_extent);
  const double margin = std::clamp(tightest - asked, 0.0, 0.5 * p.resolution);
  p.valid = [&validity, margin](ConstVecRef q) { return validity.valid(q, false, margin); };
  p.slack = [&validity, margin](ConstVecRef q) {
    return validity.slack(q, false, margin, kSearchSlack);
  };
  p.part_valid = [&validity](ConstVecRef q) { return validity.partOfValid(q, false); };
  p.motion = [&motion](ConstVecRef a, ConstVecRef b) { return motion.bound(a, b); };
  p.may_reverse = world.may_reverse;
  // One distance grid per goal position (the free headings share theirs).
  const double grid_cell = std::clamp(0.5 * p.cell, 0.05, 0.5);
  // A cell is blocked where no reference point within half its diagonal can keep the
  // tractor's inscribed radius plus the clearance from the obstacles: the grid never closes
  // a passage the tractor can take, and closes the gaps it cannot.
  const double inflation = std::max(
      0.0, inscribedRadius(bodies) + settings.clearance - 0.5 * std::sqrt(2.0) * grid_cell);
  std::vector<std::unique_ptr<GoalDistance>> grids;
  for (const Vec& g : goals) {
    if (grids.empty() || (g.head<2>() - goals.front().head<2>()).norm() > 1e-12)
      grids.push_back(std::make_unique<GoalDistance>(world, Vec2(g[0], g[1]), grid_cell, inflation));
    p.distances.push_back(grids.back().get());
  }
  p.max_work = max_work;
  p.deadline = deadline;
  return latticeSearch(p);
}

}  // namespace

PlanResult plan(const KinematicModel& model, const std::vector<Body>& bodies,
                const PlanningWorld& world, const Vec& start, const Vec& goal_given,
                const PlannerSettings& settings) {
  const auto t0 = Clock::now();
  PlanResult result;
  auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.planning_time = std::chrono::duration<double>(Clock::now() - t0).count();
    return result;
  };

  Kind kind;
  double wheelbase = 0.0, max_steering = 0.0;
  const PlanningKind planning_kind = planningKind(model);
  // Trailers (the trailer model, a unicycle or car towing): the search in the full
  // configuration space (search.hpp) instead of OMPL on the tractor's pose.
  const bool towing =
      planning_kind == PlanningKind::Trailer || planning_kind == PlanningKind::CarTrailer;
  if (planning_kind == PlanningKind::Unicycle) {
    kind = Kind::Unicycle;
  } else if (planning_kind == PlanningKind::Car || planning_kind == PlanningKind::CarTrailer) {
    kind = Kind::Car;
    wheelbase = modelParameter(model, "wheelbase");
    max_steering = modelParameter(model, "max_steering");
  } else if (planning_kind == PlanningKind::Trailer) {
    kind = Kind::Trailer;
  } else {
    // A model known by its fields alone (field_search.hpp).
    kind = Kind::Unicycle;
  }
  const bool generic = planning_kind == PlanningKind::None;
  if (generic && model.n() < 3)
    return finish(PlanStatus::InvalidInput,
                  "model: the planner needs the first three coordinates to be frame 0's (x, y, "
                  "theta) (got n = " + std::to_string(model.n()) + ")");
  // [x, y]: the heading is free (the other coordinates 0); the search may end at any of
  // kFreeHeadings headings, and each solution's goal is the one it reached.
  const bool free_heading = goal_given.size() == 2 && model.n() > 2;
  Vec goal = goal_given;
  if (free_heading) {
    goal = Vec::Zero(model.n());
    goal.head<2>() = goal_given;
  }
  if (std::string why = checkInputs(model, bodies, world, start, goal, settings); !why.empty())
    return finish(PlanStatus::InvalidInput, why);

  {
    const bool same_pose = std::abs(goal[0] - start[0]) < 1e-9 &&
                           std::abs(goal[1] - start[1]) < 1e-9 &&
                           (free_heading || std::abs(wrapAngle(goal[2] - start[2])) < 1e-9);
    if (same_pose && (kind != Kind::Car || std::abs(goal[3] - start[3]) < 1e-9))
      return finish(PlanStatus::InvalidInput,
                    "goal: equals the start; a path needs a positive length");
  }

  const Validity validity(model, bodies, world, settings.clearance);
  // The trailer angle at arrival is whatever the motion gives, so only the robot and its
  // bounds are imposed at the goal; the trailer is checked along the path.
  if (std::string why = validity.explain(start, false); !why.empty())
    return finish(PlanStatus::StartInvalid, "start: " + why);
  std::vector<Vec> goals;  // the goal configurations the search may end at
  std::string goal_problem;
  for (int h = 0; h < (free_heading ? kFreeHeadings : 1); ++h) {
    Vec g = goal;
    // The first free heading points from the start to the goal.
    if (free_heading)
      g[2] = wrapAngle(std::atan2(goal[1] - start[1], goal[0] - start[0]) +
                       2.0 * std::numbers::pi * h / kFreeHeadings);
    if (std::string why = validity.explain(g, towing || (generic && free_heading)); !why.empty()) {
      if (goal_problem.empty()) goal_problem = why;
      continue;
    }
    goals.push_back(std::move(g));
  }
  if (goals.empty())
    return finish(PlanStatus::GoalInvalid,
                  std::string("goal: ") + (free_heading ? "no heading is free at [x, y]: " : "") +
                      goal_problem);
  goal = goals.front();
  // A towing vehicle's goal hitch angles are imposed (within kGoalHitchTolerance) unless the
  // goal leaves the heading free: then the whole goal configuration must be valid.
  std::vector<int> trailer_coordinates;
  for (int i : model.angleCoordinates())
    if (i != 2) trailer_coordinates.push_back(i);
  const bool impose_trailers = (towing || generic) && !free_heading;
  if (impose_trailers)
    if (std::string why = validity.explain(goal, false); !why.empty())
      return finish(PlanStatus::GoalInvalid, "goal: " + why);

  const int n = model.n();
  const double rho = settings.turning_radius;
  const bool spins = rho == 0.0;  // a unicycle turning on the spot (checkInputs)
  // OMPL and the shortcut see (x, y, theta); the other coordinates are 0 (car: the footprint
  // does not depend on phi; trailer: only the robot is checked here, the trailer afterwards).
  auto configurationOf = [n](const SE2Pose& p, Vec& q) {
    q.setZero(n);
    q[0] = p.x;
    q[1] = p.y;
    q[2] = p.theta;
  };
  // Extra clearance asked by the OMPL checker and the shortcut, reduced when start or goal is
  // tighter. The obstacle points ask for max(clearance, point_extent) + margin: measured from
  // the larger of the two, so that a start the final check accepts is valid for OMPL too (from
  // clearance alone, a replan with a clearance below the map's point extent found the start
  // invalid: "start tree could not be initialized").
  double margin = kMotionResolution;
  {
    Vec qs = start;
    qs.tail(n - 3).setZero();
    double tightest = validity.clearance(qs, true);
    for (Vec qg : goals) {
      qg.tail(n - 3).setZero();
      tightest = std::min(tightest, validity.clearance(qg, true));
    }
    const double asked = std::max(settings.clearance, world.point_extent);
    margin = std::clamp(tightest - asked, 0.0, kMotionResolution);
  }
  // Farthest body point of frame 0 from the reference point: sets how far the footprint
  // moves along a curve (sweep()).
  double reach = 0.0;
  for (const Body& b : bodies)
    if (b.frame == 0) reach = std::max(reach, b.center.norm() + b.radius);
  const CellMotion motion = cellMotionOf(model, bodies);
  const PoseTest pose_valid = [&validity, &configurationOf, margin,
                               q = Vec(n)](const SE2Pose& p) mutable {
    configurationOf(p, q);
    return validity.valid(q, true, margin);
  };
  PoseTest pose_may_reverse;
  if (world.may_reverse)
    pose_may_reverse = [&world, &configurationOf, q = Vec(n)](const SE2Pose& p) mutable {
      configurationOf(p, q);
      return world.may_reverse(q);
    };

  const QuietOmpl quiet;
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(settings.time_limit));
  auto remaining = [&] { return std::chrono::duration<double>(deadline - Clock::now()).count(); };
  // The shortcut pass's options, for a route of either search; each gets its own seed.
  auto shortcutOptions = [&](std::uint64_t seed) {
    ShortcutOptions options;
    options.radius = rho;
    options.reverse = settings.reverse;
    options.reverse_penalty = settings.reverse_penalty;
    options.reach = reach;
    options.resolution = kMotionResolution;
    options.seed = seed;
    options.deadline = deadline;
    options.may_reverse = pose_may_reverse;
    return options;
  };

  // Where reversing is restricted (world.may_reverse), the shortest Reeds-Shepp curve between
  // two states is often one that may not be driven: the attempts alternate between a forward
  // search (RRT on Dubins or forward turn-drive-turn curves, reversing then only from the
  // shortcut) and the full one, the forward one first with half the time left.
  const bool alternate = settings.reverse && static_cast<bool>(world.may_reverse);
  auto forwardAttempt = [&](std::uint64_t attempt) {
    return !settings.reverse || (alternate && attempt % 2 == 0);
  };
  auto plannerName = [&](bool forward) { return forward ? "RRT" : "RRTConnect"; };
  auto curveName = [&](bool forward) {
    return spins ? (forward ? "forward turn-drive-turn" : "turn-drive-turn")
                 : forward ? "Dubins" : "Reeds-Shepp";
  };
  const SE2Pose start_pose{start[0], start[1], start[2]};

  /// A solution that passed every check, and what it cost.
  struct Solution {
    Path path;
    std::vector<InputSegment> segments;
    double min_clearance = 0.0;
    double cost = 0.0;  ///< length + (reverse_penalty - 1) reversed length of the path [m]
    double end_position = 0.0, end_heading = 0.0;
    std::uint64_t attempt = 0;
    int replaced = 0;  ///< parts the shortcut replaced; -1: its route failed, the raw one passed
  };
  std::optional<Solution> best;
  int solutions = 0, rejected = 0;
  std::string last_rejection;
  bool coincide = false;

  // The checks every solution passes: admissibility, the final check, reversing, the cost.
  auto checkPath = [&](Solution& out) -> std::string {
    // The admissibility of the sampled path (integrated from inputs: ~1e-12).
    int cell = -1;
    const double deviation = maxNonholonomicDeviation(model, out.path, &cell);
    if (!(deviation <= kAdmissibilityTolerance)) {
      std::ostringstream why;
      why << "max |u_perp| " << deviation << " in cell " << cell << " above the tolerance "
          << kAdmissibilityTolerance;
      return why.str();
    }
    // The final check: every body and bound, on configurations at most `resolution` apart
    // in the displacement of any body point along the linear interpolation of the samples
    // (the motion the deformation and the checker see), with at least max(clearance,
    // resolution / 2) at each: between them no body point comes nearer an obstacle than
    // that half. For the trailer this is where its footprint and hitch angle are first
    // tested: a geometric plan for the robot with the trailer integrated along it and
    // checked in full is fast, and the deformation repairs small residual problems later.
    const FinalCheck check = finalCheck(out.path, validity, settings.clearance, motion, deadline);
    if (!check.rejection.empty()) return check.rejection;
    if (world.may_reverse)
      if (std::string why = reversingCheck(out.path, world.may_reverse, motion, deadline);
          !why.empty())
        return why;
    out.min_clearance = check.min_clearance;
    const PathMotion m = pathMotion(model, out.path);
    out.cost = m.length + (settings.reverse_penalty - 1.0) * m.reversed_length;
    return {};
  };

  // The checks of a route: integrated end, admissibility, then the final check of the
  // sampled path (see kMotionResolution).
  auto evaluate = [&](const Route& route, const Vec& target, Solution& out) -> std::string {
    out.segments = segmentsOf(kind, route.pieces, start, target, wheelbase, max_steering);
    if (out.segments.empty()) {
      // Start and goal coincide: a single sample would not be a path.
      coincide = true;
      return "start and goal coincide";
    }
    // Every segment on whole cells: a turn on the spot keeps its exact end, and a towing
    // vehicle's path is integrated cell for cell as the search integrated it (a cell that
    // straddles a cusp would move the trailers, which backing amplifies).
    if (spins) alignToCells(out.segments, settings.step);
    if (towing) alignToCells(out.segments, settings.step * (1.0 - kTowingCellHeadroom));
    out.path = integrateToGoal(model, start, target, out.segments, settings.step,
                               kind == Kind::Unicycle, deadline);
    const Eigen::Vector3d end_error = endError(out.path, target);
    out.end_position = end_error.head<2>().norm();
    out.end_heading = std::abs(end_error[2]);
    if (!(out.end_position < kEndPositionTolerance) || !(out.end_heading < kEndHeadingTolerance)) {
      std::ostringstream why;
      why << "integrated end misses the goal by " << out.end_position << " m, " << out.end_heading
          << " rad";
      return why.str();
    }
    if (impose_trailers)
      for (int i : trailer_coordinates)
        if (!(std::abs(wrapAngle(out.path.back()[i] - target[i])) <= kGoalHitchTolerance)) {
          std::ostringstream why;
          why << "integrated end misses the goal's " << model.coordinateNames()[i] << " by "
              << std::abs(wrapAngle(out.path.back()[i] - target[i])) << " rad (tolerance "
              << kGoalHitchTolerance << " rad)";
          return why.str();
        }
    return checkPath(out);
  };
  // A route of a model known by its fields alone: integrated from the start, it must end at
  // the goal in every coordinate (in frame 0's position for a goal of two numbers).
  auto evaluateSegments = [&](const std::vector<InputSegment>& segments, Solution& out) {
    out.segments = segments;
    out.path = integrateInputs(model, start, out.segments, settings.step);
    const Vec end = out.path.back();
    double miss = 0.0;
    int worst = 0;
    for (int i = 0; i < (free_heading ? 2 : n); ++i) {
      const bool angle = std::find(trailer_coordinates.begin(), trailer_coordinates.end(), i) !=
                             trailer_coordinates.end() || i == 2;
      const double e = std::abs(angle ? wrapAngle(end[i] - goal[i]) : end[i] - goal[i]);
      if (!(e <= miss)) miss = e, worst = i;
    }
    const Eigen::Vector3d end_error = endError(out.path, goal);
    out.end_position = end_error.head<2>().norm();
    out.end_heading = free_heading ? 0.0 : std::abs(end_error[2]);
    if (!(miss <= kFieldEndTolerance)) {
      std::ostringstream why;
      why << "integrated end misses the goal's " << model.coordinateNames()[worst] << " by " << miss;
      return why.str();
    }
    return checkPath(out);
  };
  std::optional<FieldSearchResult> field;
  if (generic) {
    try {
      FieldSearchProblem p;
      p.model = &model;
      p.start = start;
      p.goal = free_heading ? Vec(goal.head<2>()) : goal;
      p.angles = model.angleCoordinates();
      p.step = settings.step * (1.0 - kTowingCellHeadroom);
      const double radius = rho > 0.0 ? rho : PlannerSettings{}.turning_radius;
      p.cell = std::clamp(kSearchCoarseCell * radius, 0.1, 1.0);
      p.headings = kSearchHeadings;
      p.bin = kSearchHitchBin;
      p.primitive = 1.5 * std::sqrt(2.0) * p.cell;
      p.reverse = settings.reverse;
      p.reverse_penalty = settings.reverse_penalty;
      p.resolution = std::max(kSearchResolution, settings.clearance);
      double tightest = validity.clearance(start, false);
      if (!free_heading) tightest = std::min(tightest, validity.clearance(goal, false));
      const double asked = std::max(settings.clearance, world.point_extent);
      const double search_margin = std::clamp(tightest - asked, 0.0, 0.5 * p.resolution);
      p.valid = [&validity, search_margin](ConstVecRef q) {
        return validity.valid(q, false, search_margin);
      };
      p.motion = [&motion](ConstVecRef a, ConstVecRef b) { return motion.bound(a, b); };
      p.may_reverse = world.may_reverse;
      const double grid_cell = std::clamp(0.5 * p.cell, 0.05, 0.5);
      const double inflation = std::max(
          0.0, inscribedRadius(bodies) + settings.clearance - 0.5 * std::sqrt(2.0) * grid_cell);
      const GoalDistance distance(world, Vec2(goal[0], goal[1]), grid_cell, inflation);
      p.distance = &distance;
      p.accept = [&](const std::vector<InputSegment>& segments) {
        Solution candidate;
        if (std::string why = evaluateSegments(segments, candidate); !why.empty()) {
          ++rejected;
          last_rejection = why;
          return false;
        }
        ++solutions;
        if (!best || candidate.cost < best->cost) best = std::move(candidate);
        return true;
      };
      p.max_work = settings.iterations;
      p.deadline = deadline;
      field = fieldSearch(p);
      result.iterations = field->work;
    } catch (const std::exception& e) {
      return finish(PlanStatus::NoPath, std::string("planning failed: ") + e.what());
    }
  }


  std::optional<LatticeResult> lattice;
  if (towing) {
    try {
      // A route that reached a goal is integrated and checked as it will be returned: a
      // refusal lets the search go on.
      auto accept = [&](const Curve& pieces, const std::vector<InputSegment>& segments,
                        std::size_t g) {
        Solution candidate;
        // An exact shot's route: its inputs, integrated as they are, end at the whole goal.
        if (std::string why = segments.empty()
                                  ? evaluate(Route{start_pose, pieces}, goals[g], candidate)
                                  : evaluateSegments(segments, candidate);
            !why.empty()) {
          ++rejected;
          last_rejection = why;
          return false;
        }
        ++solutions;
        best = std::move(candidate);
        return true;
      };
      // Coarse cells first (fast where the vehicle has room), finer ones where that search
      // runs out of configurations (a narrow passage).
      for (const double cell : {kSearchCoarseCell, kSearchFineCell}) {
        lattice = searchTowing(model, bodies, world, validity, motion, start, goals,
                               impose_trailers, trailer_coordinates, kind == Kind::Car,
                               wheelbase, max_steering, settings, cell, accept, deadline,
                               settings.iterations > 0 ? settings.iterations - result.iterations
                                                       : 0);
        result.iterations += lattice->work;
        if (lattice->found && best && lattice->segments.empty()) {
          // The shortcut pass over the tractor's route (the trailers are tested by evaluate):
          // kept when it passes and costs less.
          const ShortcutResult shortened = shortcut(
              Route{start_pose, lattice->pieces}, shortcutOptions(mixSeed(settings.seed, 1)),
              pose_valid);
          Solution candidate;
          if (shortened.replaced > 0 &&
              evaluate(shortened.route, goals[lattice->goal], candidate).empty() &&
              candidate.cost < best->cost) {
            candidate.replaced = shortened.replaced;
            best = std::move(candidate);
          }
        }
        if (lattice->found || !lattice->exhausted ||
            (settings.iterations > 0 && result.iterations >= settings.iterations))
          break;
      }
    } catch (const std::exception& e) {
      return finish(PlanStatus::NoPath, std::string("planning failed: ") + e.what());
    }
  } else if (!generic) try {
    // A fixed number of attempts, each RRTConnect's (RRT's) first solution on its own random
    // streams, shortened by the cost-aware shortcut pass; the cheapest is returned. Only the
    // time limit can end this early, so the result depends on the seed and settings alone
    // whenever it does not bind.
    // The work budget (settings.iterations): iterations of the searches over all attempts.
    const std::uint64_t work = settings.iterations > 0
                                   ? static_cast<std::uint64_t>(settings.iterations)
                                   : std::numeric_limits<std::uint64_t>::max();
    std::uint64_t worked = 0;
    for (std::uint64_t attempt = 0; (attempt < kAttempts || !best) && !coincide &&
                                    remaining() > 0.0 && worked < work;
         ++attempt) {
      // Random streams of this attempt: planner, shortcut, then one per sampler.
      auto stream = [seed = settings.seed, attempt](std::uint64_t id) {
        return mixSeed(seed, (attempt << 20) + id);
      };
      const bool forward = forwardAttempt(attempt);
      ob::StateSpacePtr space;
      Steer steer;
      if (spins) {
        auto tdt = std::make_shared<TurnDriveTurnSpace>(!forward, std::max(reach, kMinTurnWeight));
        steer = [s = tdt.get()](const ob::State* a, const ob::State* b) { return s->curve(a, b); };
        space = tdt;
      } else if (!forward) {
        auto rs = std::make_shared<ob::ReedsSheppStateSpace>(rho);
        steer = [s = rs.get(), rho](const ob::State* a, const ob::State* b) {
          return reedsSheppPieces(*s, rho, a, b);
        };
        space = rs;
      } else {
        space = std::make_shared<DubinsSpace>(rho);
        steer = [rho](const ob::State* a, const ob::State* b) {
          return dubinsForward(poseOf(a), poseOf(b), rho);
        };
      }
      ob::RealVectorBounds bounds(2);
      bounds.setLow(0, world.bounds[0]);
      bounds.setLow(1, world.bounds[1]);
      bounds.setHigh(0, world.bounds[2]);
      bounds.setHigh(1, world.bounds[3]);
      space->as<ob::SE2StateSpace>()->setBounds(bounds);
      auto sampler_count = std::make_shared<std::uint64_t>(0);
      space->setStateSamplerAllocator([stream, sampler_count](const ob::StateSpace* s) {
        return std::make_shared<SeededSE2Sampler>(s, stream(2 + (*sampler_count)++));
      });

      og::SimpleSetup setup(space);
      const ob::SpaceInformationPtr& si = setup.getSpaceInformation();
      setup.setStateValidityChecker(
          [&pose_valid](const ob::State* state) { return pose_valid(poseOf(state)); });
      si->setMotionValidator(
          std::make_shared<BoundedMotionValidator>(si, steer, reach, deadline, pose_may_reverse));

      ob::ScopedState<ob::SE2StateSpace> s0(space);
      s0->setXY(start[0], start[1]);
      s0->setYaw(wrapAngle(start[2]));
      space->enforceBounds(s0.get());  // SO(2) is [-pi, pi): a heading of pi becomes -pi
      setup.setStartState(s0);
      auto goal_states = std::make_shared<ob::GoalStates>(si);
      for (const Vec& g : goals) {
        ob::ScopedState<ob::SE2StateSpace> s1(space);
        s1->setXY(g[0], g[1]);
        s1->setYaw(wrapAngle(g[2]));
        space->enforceBounds(s1.get());
        goal_states->addState(s1);
      }
      setup.setGoal(goal_states);
      // RRTConnect grows its goal tree forwards from the goal, which is only right when
      // motions are reversible; forward-only plans use RRT, whose goal bias connects to the
      // goal in the direction of travel.
      if (!forward)
        setup.setPlanner(std::make_shared<Seeded<og::RRTConnect>>(si, stream(0)));
      else
        setup.setPlanner(std::make_shared<Seeded<og::RRT>>(si, stream(0)));
      setup.setup();

      const bool half = alternate && !best && forward;
      const double budget = half ? 0.5 * remaining() : remaining();
      // Evaluated once per iteration of RRT and RRTConnect (OMPL 1.5), on this thread.
      const std::uint64_t share = half ? std::max<std::uint64_t>((work - worked) / 2, 1)
                                       : work - worked;
      std::uint64_t used = 0;
      const ob::PlannerTerminationCondition counted([&used, share] { return ++used > share; });
      const ob::PlannerStatus solved = setup.solve(ob::plannerOrTerminationCondition(
          ob::timedPlannerTerminationCondition(std::max(budget, 1e-3)), counted));
      worked += std::min(used, share) + kAttemptWork;
      result.iterations = static_cast<long long>(worked);
      if (solved != ob::PlannerStatus::EXACT_SOLUTION) {
        // Out of its share of the time (RRT then reports its nearest approach): the other
        // search, with the time left.
        if (alternate && (solved == ob::PlannerStatus::TIMEOUT ||
                          solved == ob::PlannerStatus::APPROXIMATE_SOLUTION))
          continue;
        break;
      }

      // The inputs come from the curves between the solution's states, which describe the
      // motion exactly (no interpolation).
      const std::vector<ob::State*>& states = setup.getSolutionPath().getStates();
      const Route raw{start_pose, piecesOf(steer, states)};
      // The goal this solution reached (one of `goals`).
      const Vec* reached = &goals.front();
      if (!states.empty()) {
        const SE2Pose end = poseOf(states.back());
        for (const Vec& g : goals)
          if (std::abs(wrapAngle(end.theta - g[2])) <
              std::abs(wrapAngle(end.theta - (*reached)[2])))
            reached = &g;
      }
      const ShortcutResult shortened = shortcut(raw, shortcutOptions(stream(1)), pose_valid);
      // The shortened route; when it fails a check (the trailer is first tested there), the
      // raw one.
      for (const Route* route : {&shortened.route, &raw}) {
        if (route == &raw && shortened.replaced == 0) break;  // the same route
        Solution candidate;
        if (std::string why = evaluate(*route, *reached, candidate); !why.empty()) {
          ++rejected;
          last_rejection = why;
          if (coincide) break;
          continue;
        }
        candidate.attempt = attempt;
        candidate.replaced = route == &raw ? -1 : shortened.replaced;
        ++solutions;
        if (!best || candidate.cost < best->cost) best = std::move(candidate);
        break;
      }
    }
  } catch (const std::exception& e) {
    if (!best) return finish(PlanStatus::NoPath, std::string("planning failed: ") + e.what());
  }

  if (best) {
    result.path = std::move(best->path);
    result.segments = std::move(best->segments);
    result.min_clearance = best->min_clearance;
    result.motion = pathMotion(model, result.path);
    std::ostringstream msg;
    if (field) {
      msg << "planned by a search on the model's fields (" << field->expansions
          << " expansions, " << field->shots << " shots by Gauss-Newton): the cheapest of "
          << solutions << " route" << (solutions == 1 ? "" : "s") << ", cost " << best->cost
          << " m with reverse penalty " << settings.reverse_penalty << ": length "
          << result.motion.length << " m, " << result.motion.reversed_length << " m reversed, "
          << result.motion.cusps << " cusp" << (result.motion.cusps == 1 ? "" : "s") << "; "
          << result.segments.size() << " input segments, end off the goal by "
          << best->end_position << " m, " << best->end_heading << " rad";
      return finish(PlanStatus::Planned, msg.str());
    }
    if (lattice) {
      msg << "planned by a search in the full configuration space (" << lattice->expansions
          << " expansions, " << lattice->shots << " shots, " << lattice->exact_shots
          << " of them exact; "
          << (lattice->segments.empty() ? curveName(!settings.reverse) : "an exact")
          << " shot, turning radius " << rho << " m): cost " << best->cost
          << " m with reverse penalty " << settings.reverse_penalty << ": length "
          << result.motion.length << " m, " << result.motion.reversed_length << " m reversed, "
          << result.motion.cusps << " cusp" << (result.motion.cusps == 1 ? "" : "s") << "; "
          << result.segments.size() << " input segments, end off the goal by "
          << best->end_position << " m, " << best->end_heading << " rad";
      if (impose_trailers) {
        double hitch = 0.0;
        for (int i : trailer_coordinates)
          hitch = std::max(hitch, std::abs(wrapAngle(result.path.back()[i] - goal[i])));
        msg << ", " << hitch << " rad in the hitch angles";
      }
      return finish(PlanStatus::Planned, msg.str());
    }
    const bool forward = forwardAttempt(best->attempt);
    msg << "planned with " << plannerName(forward) << " (" << curveName(forward);
    if (!spins) msg << ", turning radius " << rho << " m";
    msg << "): the cheapest of " << solutions << " solution" << (solutions > 1 ? "s" : "")
        << " (attempt " << best->attempt + 1 << "; shortcut: ";
    if (best->replaced < 0)
      msg << "rejected, first solution kept";
    else
      msg << best->replaced << " part" << (best->replaced == 1 ? "" : "s") << " replaced";
    msg << "), cost " << best->cost << " m with reverse penalty " << settings.reverse_penalty
        << ": length " << result.motion.length << " m, " << result.motion.reversed_length
        << " m reversed, " << result.motion.cusps << " cusp"
        << (result.motion.cusps == 1 ? "" : "s") << ", " << result.motion.turns_in_place << " turn"
        << (result.motion.turns_in_place == 1 ? "" : "s") << " on the spot; "
        << result.segments.size() << " input segments, end off the goal by " << best->end_position
        << " m, " << best->end_heading << " rad";
    return finish(PlanStatus::Planned, msg.str());
  }

  std::ostringstream msg;
  if (field) {
    msg << "no collision-free admissible path: " << field->message << " after "
        << field->expansions << " expansions and " << field->shots << " shots";
    if (rejected > 0) msg << " (its solution was rejected: " << last_rejection << ")";
    return finish(PlanStatus::NoPath, msg.str());
  }
  if (lattice) {
    msg << "no collision-free admissible path: " << lattice->message << " after "
        << lattice->expansions << " expansions and " << lattice->shots << " shots ("
        << lattice->exact_shots << " exact)";
    if (rejected > 0) msg << " (its solution was rejected: " << last_rejection << ")";
    return finish(PlanStatus::NoPath, msg.str());
  }
  msg << "no collision-free admissible path within the time limit of " << settings.time_limit
      << " s";
  if (settings.iterations > 0) msg << " or " << settings.iterations << " iterations";
  if (rejected == 0)
    msg << " (" << (alternate ? "RRT and RRTConnect" : plannerName(!settings.reverse))
        << " found none)";
  if (rejected > 0)
    msg << " (" << rejected << " OMPL solution" << (rejected > 1 ? "s" : "")
        << " rejected; last: " << last_rejection << ")";
  return finish(PlanStatus::NoPath, msg.str());
}

}  // namespace pathdeform::planning
