#pragma once
/// The independent result checker. It re-checks deformed paths and driven trajectories with
/// its own pose computation for the built-in models and its own exact geometry
/// (check/geometry.hpp): it shares no code with the potential, the deformer or the model's
/// frame functions, so a bug there shows up here as a disagreement.
///
/// Checked on every result: collisions of the full footprints (robot and trailer) with the
/// true obstacles (points and polygons, exact tests) along the motion: the linear
/// interpolation of each cell, checked `refine` times per cell at least and so densely that
/// no footprint point moves more than `max_motion` between two checks; endpoints unchanged; no NaN or Inf; nonholonomic deviation below its bound; car
/// steering and trailer hitch angle within their bounds.

#include <limits>
#include <string>
#include <vector>

#include "pathdeform/check/geometry.hpp"
#include "pathdeform/geometry.hpp"
#include "pathdeform/model.hpp"
#include "pathdeform/path.hpp"

namespace pathdeform::check {

/// The built-in models, whose coordinate layouts the checker knows:
/// unicycle q = (x, y, theta); trailer q = (x, y, theta, phi) with phi the hitch angle
/// (trailer heading theta + phi); car q = (x, y, theta, phi) with phi the steering angle and
/// (x, y) the rear-axle midpoint.
enum class ModelKind { Unicycle, Trailer, Car };
/// "unicycle", "trailer", "car".
std::string to_string(ModelKind kind);

/// A unicycle or a car may tow trailers (issue 16): then q = (x, y, theta, [steering], phi_1
/// ... phi_N), phi_i trailer i's heading relative to the body before it; trailer i's hitch
/// lies `hitch` behind the previous body's axle (the tractor's frame origin for the first),
/// its axle `length` behind its hitch.
struct TowedTrailer {
  double hitch = 0.0, length = 1.0;  ///< [m]
  double max_angle = 1.0;            ///< bound on |phi_i| [rad]
};

/// A footprint polygon fixed in a frame: 0 = robot (origin (x, y), x axis along theta),
/// i >= 1 = trailer i (origin at its hitch, x axis along its heading).
struct Footprint {
  int frame = 0;
  Polygon2 polygon;  ///< vertices in the frame [m], any orientation, convex or not
};

/// The robot as the checker sees it: the model's kind and dimensions, and the footprints.
struct Robot {
  ModelKind kind = ModelKind::Unicycle;
  double l_r = 0.65;                   ///< trailer: robot centre to hitch [m]
  double l_t = 0.90;                   ///< trailer: hitch to trailer axle [m]
  double max_hitch_angle = 1.2217305;  ///< trailer: bound on |phi| [rad]
  double wheelbase = 0.3302;           ///< car: rear to front axle [m]
  double max_steering = 0.4189;        ///< car: bound on |phi| [rad]
  std::vector<TowedTrailer> trailers;  ///< unicycle, car: the trailers it tows
  std::vector<Footprint> footprints;

  /// Index of phi_1 behind a towing unicycle (3) or car (4).
  int firstTrailer() const { return kind == ModelKind::Car ? 4 : 3; }
  int n() const {
    return (kind == ModelKind::Unicycle ? 3 : 4) + static_cast<int>(trailers.size());
  }
};

/// Reads the kind and dimensions of a built-in model (Unicycle, Trailer, Car) and copies the
/// bodies' polygons. Throws std::invalid_argument for any other model (a FieldModel): the
/// checker only knows the built-in layouts.
Robot describe(const KinematicModel& model, const std::vector<Body>& bodies);

/// The footprints placed at configuration q, in the world frame (own trigonometry).
std::vector<Polygon2> placeFootprints(const Robot& robot, ConstVecRef q);

/// The true obstacles: points and simple polygons in the world frame [m].
struct World {
  std::vector<Vec2> points;
  std::vector<Polygon2> polygons;
};

/// Tolerances and bounds of the checks, with their units.
struct CheckSettings {
  int refine = 4;                    ///< collision samples per path cell at least
  /// Largest motion of any footprint point between two checked configurations [m]: cells
  /// are subdivided further where they move more (the motion between samples is checked,
  /// not only the samples).
  double max_motion = 0.01;
  /// A cell that would need more checks than this cannot be checked: it is a violation.
  int max_checks_per_cell = 200000;
  double endpoint_tolerance = 1e-9;  ///< |q_end - q_end,initial|_inf [m, rad]
  /// Largest lateral slip of a wheel axle per unit of path parameter (robot axle; trailer
  /// axle; car rear and front axles) [m per unit of s], divided by min(1, the reference
  /// point's mean speed in m per unit of s), so that no scale of s hides a sideways slide.
  /// For a trajectory in time the slip speed is divided by the nominal speed instead.
  double deviation_bound = 0.05;
  double bound_tolerance = 1e-9;  ///< slack on |phi| <= bound [rad]
  double clearance_cap = 2.0;     ///< distances are computed up to this value [m]
};

/// One checked quantity: its value, its bound and whether it holds.
struct Invariant {
  double value = 0.0;
  double bound = 0.0;
  bool passed = true;
};

/// Everything the checker found on one result.
struct CheckReport {
  bool collision_free = true;  ///< no footprint touches an obstacle at any checked sample
  int samples_checked = 0;     ///< refined samples tested
  int colliding_samples = 0;   ///< refined samples in collision
  /// Smallest exact distance between footprints and obstacles over the checked samples [m],
  /// 0 in collision, clearance_cap when nothing is nearer.
  double min_clearance = std::numeric_limits<double>::infinity();
  double first_collision = -1.0;  ///< s (or t) of the first colliding sample, -1 when none

  bool finite = true;     ///< every number of the result is finite
  Invariant endpoints;    ///< value: largest endpoint change [m, rad]
  Invariant deviation;    ///< value: largest axle slip (see CheckSettings::deviation_bound)
  Invariant steering;     ///< car: value = max |phi| [rad]; others: 0, passed
  Invariant hitch;        ///< trailers: value = max |phi| [rad] (several: of the trailer
                          ///< nearest its bound, whose bound is `bound`); others: 0, passed
  /// One line per failed check, "collision: ...", "endpoints: ...", "finite: ...",
  /// "deviation: ...", "steering: ...", "hitch: ...".
  std::vector<std::string> violations;

  /// Every invariant other than the collision test holds.
  bool invariantsHold() const {
    return finite && endpoints.passed && deviation.passed && steering.passed && hitch.passed;
  }
  bool passed() const { return collision_free && invariantsHold(); }
};

/// Checks a deformed path against the initial one (endpoints) and the true obstacles.
CheckReport checkPath(const Robot& robot, const World& world, const Path& result,
                      const Path& initial, const CheckSettings& settings = {});

/// Checks a driven trajectory: configurations q (n x T) at times t (T), which must start at
/// `start` (to endpoint_tolerance); the slip speed is divided by nominal_speed [m/s].
CheckReport checkTrajectory(const Robot& robot, const World& world, const Mat& q,
                            const std::vector<double>& t, ConstVecRef start,
                            double nominal_speed, const CheckSettings& settings = {});

/// Smallest exact distance between the footprints and the obstacles over `path` resampled
/// `refine` times finer (and at most 1 cm of motion apart), capped at `cap` (0 when anything
/// touches) [m]. The campaign's
/// generator uses it to keep reference paths clear.
double pathClearance(const Robot& robot, const World& world, const Path& path, int refine,
                     double cap);

/// Largest axle slip of each cell of `samples` (n x (N+1)) with parameter step h, as in
/// CheckSettings::deviation_bound; 0 for fewer than 2 samples.
double maxAxleSlip(const Robot& robot, const Mat& samples, double h);

}  // namespace pathdeform::check
