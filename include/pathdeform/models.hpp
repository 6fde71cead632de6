#pragma once
/// The registry of built-in models: each model's scenario name, its parameters (with unit,
/// default, valid range and meaning), how one is made from them and read back, its default
/// bodies, what its inputs and coordinates mean, how a planner plans for it and where a
/// figure traces its frames. The scenario reader and writer, the figures, the planner, the
/// checker, the campaign and the bench ask it instead of testing names or types; adding a
/// model is one entry in src/core/models.cpp plus its tests.

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "pathdeform/model.hpp"
#include "pathdeform/potential.hpp"

namespace pathdeform {

/// One parameter of a model: `robot.<key>` in a scenario file.
struct ModelParameter {
  std::string key;      ///< e.g. "l_r"
  std::string unit;     ///< "m" or "rad"
  double default_value = 0.0;
  /// A length: in [min, max]. An angle bound: in (0, max) and at least min (max_text names
  /// max in messages, e.g. "pi").
  enum class Kind { Length, AngleBound } kind = Kind::Length;
  double min = 0.0, max = 0.0;
  std::string max_text;
  std::string meaning;  ///< one line, for the docs
};

/// How the planner plans for a model (planning::plan).
enum class PlanningKind {
  Unicycle,  ///< the robot's (x, y, theta) on Reeds-Shepp or Dubins curves, or turning on the spot
  Car,       ///< (x, y, theta) with the steering angle following the curvature
  Trailer,   ///< the robot's path, the trailer angles integrated along it and checked (the
             ///< trailer model, a unicycle towing trailers)
  CarTrailer,  ///< the car's path, the trailer angles integrated along it and checked
  None,      ///< not planned
};

struct ModelDescription {
  std::string name;     ///< the scenario name, e.g. "trailer"
  std::string summary;  ///< one line for the docs: what it is, its configuration
  std::vector<ModelParameter> parameters;
  /// A model from one value per parameter (in `parameters` order; validated by the caller).
  std::function<std::shared_ptr<KinematicModel>(const std::vector<double>&)> make;
  /// For a tractor (unicycle, car): the model towing `trailers` (an Articulated), from one
  /// value per parameter; empty for a model that cannot tow (the trailer model).
  std::function<std::shared_ptr<KinematicModel>(const std::vector<double>&,
                                                std::vector<Articulated::Link>)>
      make_towing;
  /// Whether `model` is one of these (its dynamic type; an Articulated of this tractor
  /// included).
  std::function<bool(const KinematicModel&)> is;
  /// The parameter values of a model of this kind, in `parameters` order.
  std::function<std::vector<double>(const KinematicModel&)> values;
  std::vector<Body> default_bodies;
  /// What input i means, with its unit, for i < n (the inputs past k are the nonholonomic
  /// deviations): {"linear speed", "m per unit s"}.
  std::vector<std::pair<std::string, std::string>> inputs;
  /// What coordinate i means, for i >= 2 (x, y are the reference point): "robot heading".
  std::vector<std::string> coordinates;
  /// The bounded coordinate's short name in figures ("hitch angle"), empty when none.
  std::string bounded_name;
  PlanningKind planning = PlanningKind::None;
  /// The smallest turning radius of the reference point that the model allows (the car's
  /// wheelbase / tan(max_steering)); empty: none.
  std::function<double(const KinematicModel&)> min_turning_radius;
  /// Where a figure traces frame f >= 1 (its origin shifted by this much backwards along
  /// its x axis, e.g. the trailer's axle, `l_t` behind its hitch) and what that point is
  /// called.
  std::function<double(const KinematicModel&, int)> trace_offset;
  std::string trace_name;
};

/// Every built-in model, in a fixed order (unicycle, trailer, car).
const std::vector<ModelDescription>& builtInModels();
/// The built-in model of this scenario name, or null.
const ModelDescription* findModel(std::string_view name);
/// The built-in model that `model` is an instance of, or null (a FieldModel).
const ModelDescription* describeModel(const KinematicModel& model);
/// The names of the built-in models, "unicycle, trailer or car" (or ", " with `last` = ", ").
std::string modelNames(const std::string& last = " or ");

/// How the planner plans for `model`: its description's, None for a model not built in.
PlanningKind planningKind(const KinematicModel& model);

/// The trailers a model tows: an Articulated's links, empty for any other model (the trailer
/// model's one trailer is l_r and l_t).
std::vector<Articulated::Link> trailersOf(const KinematicModel& model);

/// The bodies a scenario gets without `robot.bodies`: the model's default bodies, and behind
/// a tractor a box per trailer, from 0.4 m behind its axle to 0.2 m behind its hitch, 0.7 m
/// wide (the trailer model's defaults); a model not built in gets the unicycle's box.
std::vector<Body> defaultBodies(const KinematicModel& model);

/// The value of parameter `key` of a built-in model (throws std::invalid_argument otherwise).
double modelParameter(const KinematicModel& model, std::string_view key);

}  // namespace pathdeform
