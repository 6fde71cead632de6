// The registry of built-in models (models.hpp): the one place that knows them by name.

#include "pathdeform/models.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace pathdeform {

namespace {

Polygon box(double x0, double x1, double y0, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

/// l_r, l_t, wheelbase [m]: from a toy robot to a truck.
ModelParameter length(std::string key, double value, std::string meaning) {
  ModelParameter p;
  p.key = std::move(key);
  p.unit = "m";
  p.default_value = value;
  p.kind = ModelParameter::Kind::Length;
  p.min = 1e-3;
  p.max = 100.0;
  p.meaning = std::move(meaning);
  return p;
}

/// A bound on an angle, in (0, max) and at least 1 mrad.
ModelParameter angleBound(std::string key, double value, double max, std::string max_text,
                          std::string meaning) {
  ModelParameter p;
  p.key = std::move(key);
  p.unit = "rad";
  p.default_value = value;
  p.kind = ModelParameter::Kind::AngleBound;
  p.min = 1e-3;
  p.max = max;
  p.max_text = std::move(max_text);
  p.meaning = std::move(meaning);
  return p;
}

template <class M>
std::function<bool(const KinematicModel&)> isA() {
  return [](const KinematicModel& m) { return dynamic_cast<const M*>(&m) != nullptr; };
}

/// A model of type M, or an Articulated whose tractor is `tractor`.
template <class M>
std::function<bool(const KinematicModel&)> isTractor(Articulated::Tractor tractor) {
  return [tractor](const KinematicModel& m) {
    if (dynamic_cast<const M*>(&m) != nullptr) return true;
    const auto* a = dynamic_cast<const Articulated*>(&m);
    return a != nullptr && a->tractor() == tractor;
  };
}

/// Behind a tractor: where a figure traces trailer f, its axle.
double trailerAxle(const KinematicModel& m, int frame) {
  const auto* a = dynamic_cast<const Articulated*>(&m);
  return a && frame >= 1 && frame <= a->trailerCount() ? a->trailers()[frame - 1].length : 0.0;
}

const std::vector<std::pair<std::string, std::string>> kUnicycleInputs{
    {"linear speed", "m per unit s"},
    {"turning rate", "rad per unit s"},
    {"lateral slip (nonholonomic deviation)", "m per unit s"}};

std::vector<ModelDescription> makeRegistry() {
  std::vector<ModelDescription> models;

  ModelDescription unicycle;
  unicycle.name = "unicycle";
  unicycle.summary = "Hilare 2 alone, q = (x, y, θ), n = 3";
  unicycle.make = [](const std::vector<double>&) { return std::make_shared<Unicycle>(); };
  unicycle.make_towing = [](const std::vector<double>&, std::vector<Articulated::Link> links) {
    return std::make_shared<Articulated>(Articulated::Tractor::Unicycle, std::move(links));
  };
  unicycle.is = isTractor<Unicycle>(Articulated::Tractor::Unicycle);
  unicycle.values = [](const KinematicModel&) { return std::vector<double>{}; };
  unicycle.default_bodies = {Body(0, box(-0.4, 0.4, -0.3, 0.3))};
  unicycle.inputs = kUnicycleInputs;
  unicycle.coordinates = {"robot heading"};
  unicycle.planning = PlanningKind::Unicycle;
  unicycle.trace_offset = trailerAxle;
  unicycle.trace_name = "trailer axle";
  models.push_back(std::move(unicycle));

  const Trailer trailer_defaults;
  ModelDescription trailer;
  trailer.name = "trailer";
  trailer.summary = "Hilare 2 towing a trailer, q = (x, y, θ, φ), spec §9";
  trailer.parameters = {
      length("l_r", trailer_defaults.l_r(), "robot centre to hitch"),
      length("l_t", trailer_defaults.l_t(), "hitch to trailer axle"),
      angleBound("max_hitch_angle", trailer_defaults.maxHitchAngle(), std::numbers::pi, "pi",
                 "bound on |φ| (default 70°, Move3D's Hilare 2)")};
  trailer.make = [](const std::vector<double>& v) {
    return std::make_shared<Trailer>(v.at(0), v.at(1), v.at(2));
  };
  trailer.is = isA<Trailer>();
  trailer.values = [](const KinematicModel& m) {
    const auto& t = dynamic_cast<const Trailer&>(m);
    return std::vector<double>{t.l_r(), t.l_t(), t.maxHitchAngle()};
  };
  trailer.default_bodies = {Body(0, box(-0.4, 0.4, -0.3, 0.3)),
                            Body(1, box(-1.3, -0.2, -0.35, 0.35))};
  trailer.inputs = kUnicycleInputs;
  trailer.inputs.push_back({"trailer axle slip (nonholonomic deviation)", "-"});
  trailer.coordinates = {"robot heading", "trailer angle relative to the robot"};
  trailer.bounded_name = "hitch angle";
  trailer.planning = PlanningKind::Trailer;
  trailer.trace_offset = [](const KinematicModel& m, int frame) {
    return frame == 1 ? dynamic_cast<const Trailer&>(m).l_t() : 0.0;
  };
  trailer.trace_name = "trailer axle";
  models.push_back(std::move(trailer));

  const Car car_defaults;
  ModelDescription car;
  car.name = "car";
  car.summary = "car-like robot, q = (x, y, θ, φ), φ the steering angle, spec §10";
  car.parameters = {
      length("wheelbase", car_defaults.wheelbase(), "rear to front axle (default: F1TENTH)"),
      angleBound("max_steering", car_defaults.maxSteering(), std::numbers::pi / 2, "pi/2",
                 "bound on |φ| (below 1 mrad the turning radius it implies is no longer a "
                 "usable number)")};
  car.make = [](const std::vector<double>& v) { return std::make_shared<Car>(v.at(0), v.at(1)); };
  car.make_towing = [](const std::vector<double>& v, std::vector<Articulated::Link> links) {
    return std::make_shared<Articulated>(Articulated::Tractor::Car, std::move(links), v.at(0),
                                         v.at(1));
  };
  car.is = isTractor<Car>(Articulated::Tractor::Car);
  car.values = [](const KinematicModel& m) {
    if (const auto* a = dynamic_cast<const Articulated*>(&m))
      return std::vector<double>{a->wheelbase(), a->maxSteering()};
    const auto& c = dynamic_cast<const Car&>(m);
    return std::vector<double>{c.wheelbase(), c.maxSteering()};
  };
  car.default_bodies = {Body(0, box(-0.125, 0.455, -0.155, 0.155))};
  car.inputs = {{"linear speed", "m per unit s"},
                {"steering rate", "rad per unit s"},
                {"lateral slip (nonholonomic deviation)", "m per unit s"},
                {"yaw rate not from steering (deviation)", "rad per unit s"}};
  car.coordinates = {"robot heading", "steering angle"};
  car.bounded_name = "steering angle";
  car.planning = PlanningKind::Car;
  car.trace_offset = trailerAxle;
  car.trace_name = "trailer axle";
  car.min_turning_radius = [values = car.values](const KinematicModel& m) {
    const std::vector<double> v = values(m);  // a car, or a car towing trailers
    return v.at(0) / std::tan(v.at(1));
  };
  models.push_back(std::move(car));
  return models;
}

}  // namespace

const std::vector<ModelDescription>& builtInModels() {
  static const std::vector<ModelDescription> models = makeRegistry();
  return models;
}

const ModelDescription* findModel(std::string_view name) {
  for (const ModelDescription& d : builtInModels())
    if (d.name == name) return &d;
  return nullptr;
}

const ModelDescription* describeModel(const KinematicModel& model) {
  for (const ModelDescription& d : builtInModels())
    if (d.is(model)) return &d;
  return nullptr;
}

std::string modelNames(const std::string& last) {
  const auto& models = builtInModels();
  std::string names;
  for (std::size_t i = 0; i < models.size(); ++i)
    names += (i == 0 ? "" : i + 1 == models.size() ? last : ", ") + models[i].name;
  return names;
}

PlanningKind planningKind(const KinematicModel& model) {
  if (const auto* a = dynamic_cast<const Articulated*>(&model); a && a->trailerCount() > 0)
    return a->tractor() == Articulated::Tractor::Car ? PlanningKind::CarTrailer
                                                      : PlanningKind::Trailer;
  const ModelDescription* d = describeModel(model);
  return d ? d->planning : PlanningKind::None;
}

std::vector<Articulated::Link> trailersOf(const KinematicModel& model) {
  const auto* a = dynamic_cast<const Articulated*>(&model);
  return a ? a->trailers() : std::vector<Articulated::Link>{};
}

std::vector<Body> defaultBodies(const KinematicModel& model) {
  const ModelDescription* d = describeModel(model);
  std::vector<Body> bodies = (d ? *d : builtInModels().front()).default_bodies;
  const std::vector<Articulated::Link> links = trailersOf(model);
  for (std::size_t i = 0; i < links.size(); ++i)
    bodies.emplace_back(static_cast<int>(i) + 1, box(-links[i].length - 0.4, -0.2, -0.35, 0.35));
  return bodies;
}

double modelParameter(const KinematicModel& model, std::string_view key) {
  if (const ModelDescription* d = describeModel(model)) {
    const std::vector<double> v = d->values(model);
    for (std::size_t i = 0; i < d->parameters.size(); ++i)
      if (d->parameters[i].key == key) return v[i];
  }
  throw std::invalid_argument("model " + model.name() + " has no parameter " + std::string(key));
}

}  // namespace pathdeform
