#pragma once
/// Initial paths from a sampling-based planner (OMPL), admissible for the model.

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "pathdeform/geometry.hpp"
#include "pathdeform/model.hpp"
#include "pathdeform/models.hpp"
#include "pathdeform/path.hpp"
#include "pathdeform/potential.hpp"

namespace pathdeform::planning {

/// Every parameter of the planner, with its unit and default.
struct PlannerSettings {
  double time_limit = 2.0;  ///< wall-clock budget [s], honoured by every loop of plan()
  /// [I] Work budget: the searches (RRT, RRTConnect) stop after this many iterations over all
  /// attempts, each attempt counting 500 more for its checks, or at time_limit, whichever
  /// comes first; 0: the time limit alone. The same settings then give the same path on any
  /// machine, loaded or not, whenever the time limit does not bind.
  int iterations = 0;
  /// Minimum turning radius of the reference point [m]. The scenario reader's default is
  /// defaultTurningRadius(model) (the car's own minimum). Lower bounds, refused as
  /// invalid_input: turningRadiusLowerBound(). 0, for the unicycle only: it turns on the spot
  /// (turn-drive-turn curves instead of Reeds-Shepp / Dubins); every segment, a turn (0, +-w)
  /// or a straight (+-v, 0) with v, w <= 1, then spans whole cells of `step`.
  double turning_radius = 0.8;
  bool reverse = true;      ///< Reeds-Shepp (true) or Dubins, forward only (false)
  /// Reversing costs this many times its length (>= 1; Nav2 Smac's default 2): the planner
  /// returns the cheapest path it finds, not its first one. Cost = forward length +
  /// reverse_penalty x reversed length of the reference point; turns on the spot cost nothing.
  double reverse_penalty = 2.0;
  double clearance = 0.05;  ///< required distance from every body to every obstacle [m]
  double step = 0.04;       ///< sampling step of the output path in s [m]
  unsigned seed = 1;        ///< OMPL random seed: same seed, same path
};

/// The default `planner.turning_radius` of a model [m]: for the car its own minimum,
/// wheelbase / tan(max_steering) (0.742 m for the F1TENTH defaults 0.3302 m, 0.4189 rad);
/// 0.8 m otherwise.
inline double defaultTurningRadius(const KinematicModel& model) {
  if (const ModelDescription* d = describeModel(model); d && d->min_turning_radius)
    return d->min_turning_radius(model);
  return PlannerSettings{}.turning_radius;
}

// Lower bounds on `planner.turning_radius` (turningRadiusLowerBound), from what failed below
// them (measured on the Nav2 depot, 4-segment plans, step 0.05 m unless said):
/// The motion checks are at most kMotionResolution apart in any body point, so a curve of
/// length L needs L (1 + reach / radius) / kMotionResolution of them: below 1 cm the cost
/// grows as 1 / radius (a plan took 0.03 s at 0.5 m, 0.65 s at 1 mm, and found nothing in 5 s
/// at 1e-5 m). At 1 cm a unicycle already turns on the spot at the planner's resolution.
inline constexpr double kMinTurningRadius = 0.01;  // [m]
/// The planned path turns its heading by step / turning_radius per sample: at most this
/// [rad], one full turn. Beyond it a cell holds whole turns the midpoint integration cannot
/// follow: the integrated end missed the goal (no_path) from ~40 rad per step (step 0.4 m,
/// radius 0.01 m; step 0.05 m, radius 1e-4 m).
inline constexpr double kMaxTurnPerStep = 2.0 * std::numbers::pi;
/// The world's diagonal is at most this many turning radii. OMPL's Reeds-Shepp code works in
/// units of the radius and asserts its identities to 1e-6: rounding (~1e-16 x distance /
/// radius) breaks them and aborts the process (exit 134) from ~1e9 radii (200,000 random
/// pairs on a 50 m square: none at 1e8, aborts at 1e9); the Dubins words miss their end from
/// ~1e8. 1e6 keeps a 100x margin.
inline constexpr double kMaxWorldInTurningRadii = 1e6;

/// Lower bound on `settings.turning_radius` for a world of the given bounds (min x, min y,
/// max x, max y) [m] and output step: max(kMinTurningRadius, step / kMaxTurnPerStep,
/// diagonal / kMaxWorldInTurningRadii).
inline double turningRadiusLowerBound(const Eigen::Vector4d& bounds, double step) {
  const double diagonal = std::hypot(bounds[2] - bounds[0], bounds[3] - bounds[1]);
  return std::max({kMinTurningRadius, step / kMaxTurnPerStep, diagonal / kMaxWorldInTurningRadii});
}

/// Largest displacement of any body point between two configurations the planner checks [m]
/// (OMPL's motion checks and the final check of the sampled path), the motion between
/// samples being the linear interpolation the deformation and the checker use. The final
/// check uses min(this, max(2 clearance, 1e-3)) and requires at every checked configuration
/// a clearance of at least max(clearance, half that): then no body point comes nearer an
/// obstacle point or a known polygon than that half between checks, and `planned` is a proof.
inline constexpr double kMotionResolution = 0.01;
/// `planned` requires max |u_perp| (pathdeform::maxNonholonomicDeviation) at most this
/// [per unit of s], the default of DeformationSettings::admissibility_tolerance. Planned paths
/// are integrated from their inputs and reach ~1e-12; a path beyond it is rejected and the
/// planner retries (status no_path at the time limit).
inline constexpr double kAdmissibilityTolerance = 0.01;

/// A towing vehicle's goal hitch angles are met within this [rad] (the search ends on an
/// analytic curve of the tractor, along which the trailers go where the motion takes them).
inline constexpr double kGoalHitchTolerance = 0.1;

enum class PlanStatus {
  Planned,       ///< an admissible (max |u_perp| <= kAdmissibilityTolerance) path whose swept
                 ///< motion keeps the clearance (see kMotionResolution)
  StartInvalid,  ///< the start collides, violates a bound or lies outside free space
  GoalInvalid,   ///< the same for the goal
  NoPath,        ///< no admissible collision-free path found within the time limit
  InvalidInput,  ///< settings or dimensions rejected
};
/// "planned", "start_invalid", "goal_invalid", "no_path", "invalid_input".
std::string to_string(PlanStatus status);

/// The world the planner sees: obstacle points for the footprint clearance test, the known
/// polygons (a body overlapping one, or inside it however large, is a collision; the clearance
/// is measured to it exactly), a free-space predicate for the origin and centre of every body
/// (a map's free cells; it rules out a robot lying wholly inside an unknown or occupied
/// region) and the bounds of the sampled workspace (min x, min y, max x, max y) [m].
struct PlanningWorld {
  const ObstaclePoints* obstacles = nullptr;
  std::vector<Polygon> polygons;             ///< simple polygons, world frame [m]
  std::function<bool(const Vec2&)> is_free;  ///< empty: everywhere free
  Eigen::Vector4d bounds = Eigen::Vector4d::Zero();
  /// What one obstacle point stands for: a map cell seen by its centre is a square of this
  /// half-diagonal (resolution / sqrt 2), so the clearance asked of the points is at least
  /// this and no body overlaps a wall cell, whatever planner.clearance says [m]; 0 for exact
  /// points.
  double point_extent = 0.0;
  /// Where the robot may drive backwards or turn on the spot (a turn sweeps the space behind
  /// it too), for a robot whose sensors look forward: a test of a configuration (n numbers),
  /// e.g. "every body's footprint lies in space a sensor observed recently" (the reactive
  /// controller's replans); empty: anywhere. Tested along every reversing piece and turn on
  /// the spot of the search's motions and of the shortcut (robot pose, other coordinates 0)
  /// and in every such cell of the returned path (every configuration of the final check).
  std::function<bool(ConstVecRef)> may_reverse;
};

struct PlanResult {
  PlanStatus status = PlanStatus::InvalidInput;
  Path path;                           ///< N+1 samples, step <= settings.step, when Planned
  std::vector<InputSegment> segments;  ///< the inputs that integrate to `path` from the start
  double planning_time = 0.0;          ///< [s]
  /// Iterations of the searches over all attempts (what settings.iterations bounds).
  long long iterations = 0;
  double min_clearance = 0.0;  ///< of the returned path, over its checked configurations [m]
  /// pathMotion(model, path) when Planned: length, reversed length, cusps, turns on the spot,
  /// largest curvature of the robot's frame.
  PathMotion motion;
  std::string message;
};

/// Plans from `start` to `goal` (n numbers each; or a goal of 2, [x, y], which leaves the
/// heading to the planner: the search ends at any of 8 evenly spaced headings that are free
/// there, the first one pointing from start to goal, and the path ends at the heading its
/// solution reached, the other coordinates 0) for `model` with `bodies`:
/// - unicycle and car: OMPL Reeds-Shepp (or Dubins) state space for (x, y, theta) with the
///   turning radius; for the car the steering angle follows the curvature, with steering
///   changes made at standstill, so the path is exactly admissible; a unicycle with turning
///   radius 0 turns on the spot (turn-drive-turn curves);
/// - a towing vehicle (the trailer model, a unicycle or car with `trailers`): a search in the
///   full configuration space (src/planning/search.hpp), hybrid-A* style: the tractor's arcs
///   (5 curvatures up to 1 / turning_radius, forward and backward) integrated from the model's
///   fields as motion primitives, every body and hitch bound tested along them, nodes merged
///   on a grid of (x, y, theta, every hitch angle), guided by the grid distance to the goal
///   around the obstacles, the goal reached by a Reeds-Shepp (Dubins) curve of the tractor
///   along which the trailers must end within kGoalHitchTolerance of the goal's hitch angles
///   (any hitch angles for a goal of two numbers); coarse cells first, fine ones where the
///   coarse search runs out of configurations. Deterministic (the seed is not used); the work
///   budget (settings.iterations) counts the motions it tests, one per primitive of every
///   expansion (10, or 5 forward only), as an OMPL iteration tests one motion;
/// - a model not built in (a FieldModel), through its fields alone (src/planning/
///   field_search.hpp): the constant inputs of {-1, 0, 1}^k integrated as motion primitives
///   until the bodies have moved about 1.5 grid cells, every body and bound tested, nodes
///   merged on a grid of frame 0's pose and every further coordinate, the goal reached by
///   steering by shooting (a few segments of constant inputs found by damped Gauss-Newton on
///   the integrated end, the Jacobian from the linearised midpoint map): the path ends at the
///   goal in every coordinate (to 1e-6; a goal of two numbers: frame 0's position) and is
///   admissible by construction. Its first three coordinates must be frame 0's (x, y,
///   theta); turning_radius only sizes the grid (0.5 R cells, 0.8 m when 0); no shortcut
///   pass. Reversing is frame 0 moving against its heading (or turning on the spot).
///   Deterministic; the work budget counts the primitives tested.
/// Otherwise each of a fixed number of attempts (RRTConnect, or RRT forward only, on its own random
/// streams; with world.may_reverse, RRT forward only and RRTConnect in turn, the first with
/// half the time left) gives a first solution; a shortcut pass replaces parts of it by cheaper
/// collision-free curves (every Reeds-Shepp word, Dubins curves forwards and backwards, or
/// turn-drive-turn), and the cheapest path that passes every check is returned (cost: see
/// reverse_penalty). Same seed and settings, same path, unless the time limit ends the
/// attempts early. The output is built with integrateInputs from the segments, so
/// recoverInputs gives u_perp = 0 to round-off.
PlanResult plan(const KinematicModel& model, const std::vector<Body>& bodies,
                const PlanningWorld& world, const Vec& start, const Vec& goal,
                const PlannerSettings& settings);

}  // namespace pathdeform::planning
