// The independent checker. Poses come from the coordinate layout written out below (not from
// KinematicModel::framePose), distances and containment from check/geometry.cpp (not from
// the core's geometry or potential).

#include "pathdeform/check/checker.hpp"

#include "pathdeform/models.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pathdeform::check {

std::string to_string(ModelKind kind) {
  switch (kind) {
    case ModelKind::Unicycle:
      return "unicycle";
    case ModelKind::Trailer:
      return "trailer";
    case ModelKind::Car:
      return "car";
  }
  return "unknown";
}

Robot describe(const KinematicModel& model, const std::vector<Body>& bodies) {
  Robot robot;
  // The registry names the model and its parameters; the checker's own equations do the rest.
  const ModelDescription* d = describeModel(model);
  const std::string name = d ? d->name : "";
  if (name == "unicycle") {
    robot.kind = ModelKind::Unicycle;
  } else if (name == "trailer") {
    robot.kind = ModelKind::Trailer;
    robot.l_r = modelParameter(model, "l_r");
    robot.l_t = modelParameter(model, "l_t");
    robot.max_hitch_angle = modelParameter(model, "max_hitch_angle");
  } else if (name == "car") {
    robot.kind = ModelKind::Car;
    robot.wheelbase = modelParameter(model, "wheelbase");
    robot.max_steering = modelParameter(model, "max_steering");
  } else {
    throw std::invalid_argument("checker: model " + model.name() +
                                " is not a built-in model (unicycle, trailer, car)");
  }
  for (const Articulated::Link& link : trailersOf(model))
    robot.trailers.push_back({link.hitch, link.length, link.max_angle});
  const int frames = robot.kind == ModelKind::Trailer ? 1 : static_cast<int>(robot.trailers.size());
  for (const Body& b : bodies) {
    if (b.frame < 0 || b.frame > frames)
      throw std::invalid_argument("checker: body frame " + std::to_string(b.frame) +
                                  " does not exist for model " + model.name());
    robot.footprints.push_back({b.frame, b.polygon});
  }
  return robot;
}

namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

struct Pose {
  double x = 0.0, y = 0.0, heading = 0.0;
  Vec2 apply(const Vec2& p) const {
    const double c = std::cos(heading), s = std::sin(heading);
    return {x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()};
  }
};

// Frame 0: (x, y, theta). Trailer frame 1: origin at the hitch, l_r behind the robot centre,
// heading theta + phi.
// Towed trailer i: walk the chain from the tractor's frame origin, axle to hitch to axle.
Pose framePose(const Robot& robot, int frame, ConstVecRef q) {
  if (frame == 0) return {q[0], q[1], q[2]};
  if (robot.kind == ModelKind::Trailer)
    return {q[0] - robot.l_r * std::cos(q[2]), q[1] - robot.l_r * std::sin(q[2]), q[2] + q[3]};
  double axle_x = q[0], axle_y = q[1], heading = q[2];
  Pose hitch;
  for (int i = 0; i < frame; ++i) {
    const TowedTrailer& t = robot.trailers[static_cast<std::size_t>(i)];
    hitch.x = axle_x - t.hitch * std::cos(heading);
    hitch.y = axle_y - t.hitch * std::sin(heading);
    heading += q[robot.firstTrailer() + i];
    hitch.heading = heading;
    axle_x = hitch.x - t.length * std::cos(heading);
    axle_y = hitch.y - t.length * std::sin(heading);
  }
  return hitch;
}

// Towed trailer i's axle midpoint.
Vec2 trailerAxle(const Robot& robot, int frame, ConstVecRef q) {
  const Pose hitch = framePose(robot, frame, q);
  const double length = robot.trailers[static_cast<std::size_t>(frame - 1)].length;
  return {hitch.x - length * std::cos(hitch.heading), hitch.y - length * std::sin(hitch.heading)};
}

// Coordinates that are angles, interpolated the short way round.
bool isAngle(const Robot& robot, int i) {
  return i == 2 || (i == 3 && robot.kind == ModelKind::Trailer) ||
         (!robot.trailers.empty() && i >= robot.firstTrailer());
}

Vec difference(const Robot& robot, ConstVecRef a, ConstVecRef b) {
  Vec d = b - a;
  for (int i = 0; i < d.size(); ++i)
    if (isAngle(robot, i)) d[i] = std::remainder(d[i], kTwoPi);
  return d;
}

// Tests configurations against the world: exact contact and the distance up to a cap.
class SampleTester {
 public:
  SampleTester(const Robot& robot, const World& world, double cap)
      : robot_(robot), world_(world), cap_(cap) {
    for (const Polygon2& p : world.polygons) outlines_.emplace_back(p);
  }

  struct Result {
    bool collides = false;
    double distance = 0.0;
    std::string what;  // which body touches which obstacle
  };

  Result test(ConstVecRef q) const {
    Result r;
    r.distance = cap_;
    for (std::size_t f = 0; f < robot_.footprints.size(); ++f) {
      const Footprint& fp = robot_.footprints[f];
      const Pose X = framePose(robot_, fp.frame, q);
      Polygon2 placed;
      placed.reserve(fp.polygon.size());
      for (const Vec2& v : fp.polygon) placed.push_back(X.apply(v));
      const Outline outline(placed);
      const Box& fb = outline.box();
      for (std::size_t k = 0; k < outlines_.size(); ++k) {
        if (fb.gap(outlines_[k].box()) > r.distance) continue;
        // Boost.Geometry: 0 when they share a point, touching included.
        const double d = outline.distance(outlines_[k]);
        if (d == 0.0) {
          r.what = describe(f, "polygon", k);
          r.collides = true;
          r.distance = 0.0;
          return r;
        }
        r.distance = std::min(r.distance, d);
      }
      for (std::size_t k = 0; k < world_.points.size(); ++k) {
        const Vec2& p = world_.points[k];
        if (fb.gap(Box{p.x(), p.y(), p.x(), p.y()}) > r.distance) continue;
        const double d = outline.distance(p);  // 0 inside or on the footprint
        if (d == 0.0) {
          r.what = describe(f, "point", k);
          r.collides = true;
          r.distance = 0.0;
          return r;
        }
        r.distance = std::min(r.distance, d);
      }
    }
    return r;
  }

 private:
  std::string describe(std::size_t body, const char* kind, std::size_t index) const {
    const int frame = robot_.footprints[body].frame;
    return "body " + std::to_string(body) + " (" + (frame == 0                              ? "robot"
                                    : robot_.kind == ModelKind::Trailer ? "trailer"
                                                                        : "trailer" + std::to_string(frame)) +
           ") touches " + kind + " " + std::to_string(index);
  }

  const Robot& robot_;
  const World& world_;
  double cap_;
  std::vector<Outline> outlines_;  // the world's polygons, prepared once
};

std::string format(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// Largest displacement of a footprint point between configurations a and b of the linear
// interpolation: each frame origin's path (two chords through the midpoint) plus its heading
// change times the footprint's radius about that origin (a bound on the arc each point
// travels, up to the curvature of the origin's path within each half, which is second order).
double footprintMotion(const Robot& robot, ConstVecRef a, ConstVecRef b) {
  double worst = 0.0;
  for (const Footprint& fp : robot.footprints) {
    double radius = 0.0;
    for (const Vec2& v : fp.polygon) radius = std::max(radius, v.norm());
    const Vec mid = 0.5 * (a + b);  // two chords through the midpoint approach a hitch's arc
    const Pose A = framePose(robot, fp.frame, a), M = framePose(robot, fp.frame, mid),
               B = framePose(robot, fp.frame, b);
    worst = std::max(worst, std::hypot(M.x - A.x, M.y - A.y) + std::hypot(B.x - M.x, B.y - M.y) +
                                radius * std::abs(B.heading - A.heading));
  }
  return worst;
}

// Collision test of the piecewise-linear interpolation of the columns of q, at least `refine`
// sub-samples per interval and no more than settings.max_motion of footprint motion apart;
// param(j) is the path parameter (s or t) of column j.
template <class Param>
void checkCollisions(const Robot& robot, const World& world, const Mat& q,
                     const CheckSettings& settings, double cap, const Param& param,
                     const char* unit, CheckReport& report) {
  const SampleTester tester(robot, world, cap);
  report.min_clearance = cap;
  std::string first;
  const Eigen::Index T = q.cols();
  const int refine = std::max(1, settings.refine);
  const double max_motion = settings.max_motion > 0.0 ? settings.max_motion : 0.01;
  Vec x(q.rows());
  auto visit = [&](ConstVecRef config, double at) {
    ++report.samples_checked;
    const SampleTester::Result r = tester.test(config);
    report.min_clearance = std::min(report.min_clearance, r.distance);
    if (r.collides) {
      if (report.collision_free) {
        report.first_collision = at;
        first = r.what;
      }
      report.collision_free = false;
      ++report.colliding_samples;
    }
  };
  // The world's bounding box: a cell whose footprints, grown by the cell's motion, stay
  // farther than `cap` from it has every sub-sample at least `cap` from the world, which is
  // what testing them would report (they count as checked).
  Box world_box{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  auto grow = [&world_box](const Vec2& p) {
    world_box.x0 = std::min(world_box.x0, p.x()), world_box.y0 = std::min(world_box.y0, p.y());
    world_box.x1 = std::max(world_box.x1, p.x()), world_box.y1 = std::max(world_box.y1, p.y());
  };
  for (const Vec2& p : world.points) grow(p);
  for (const Polygon2& polygon : world.polygons)
    for (const Vec2& v : polygon) grow(v);
  const bool cull = world_box.x0 <= world_box.x1 && std::isfinite(cap);
  auto farFromWorld = [&](ConstVecRef config, double reach) {
    for (const Footprint& fp : robot.footprints) {
      const Pose X = framePose(robot, fp.frame, config);
      Polygon2 placed;
      for (const Vec2& v : fp.polygon) placed.push_back(X.apply(v));
      if (!(boundingBox(placed).gap(world_box) > reach)) return false;
    }
    return true;
  };
  std::string unchecked;
  for (Eigen::Index j = 0; j + 1 < T; ++j) {
    const Vec d = difference(robot, q.col(j), q.col(j + 1));
    x = q.col(j) + d;
    // A footprint point moves 1.1 x the bound at most between checks (the slack covers the
    // curvature within a sub-step).
    const double motion = 1.1 * footprintMotion(robot, q.col(j), x);
    const double wanted = std::ceil(motion / max_motion);
    if (!(wanted <= settings.max_checks_per_cell)) {
      if (unchecked.empty())
        unchecked = "collision: the cell at " + std::string(unit) + " = " + format(param(j)) +
                    " moves the footprints by " + format(motion) +
                    " m, too far to check at " + format(max_motion) + " m per check";
      report.collision_free = false;
      continue;
    }
    const int m = std::max(refine, static_cast<int>(wanted));
    if (cull && farFromWorld(q.col(j), motion + cap)) {
      report.samples_checked += m;
      continue;
    }
    for (int i = 0; i < m; ++i) {
      const double t = double(i) / m;
      x = q.col(j) + t * d;
      visit(x, param(j) + t * (param(j + 1) - param(j)));
    }
  }
  if (T > 0) visit(q.col(T - 1), param(T - 1));
  if (!unchecked.empty()) report.violations.push_back(unchecked);
  if (report.colliding_samples > 0)
    report.violations.push_back("collision: " + first + " at " + unit + " = " +
                                format(report.first_collision) + " (" +
                                std::to_string(report.colliding_samples) + " of " +
                                std::to_string(report.samples_checked) + " samples)");
}

// Lateral slip of every wheel axle over one step, divided by `scale`: the robot's own axle
// (frame 0 origin, heading theta); for the trailer its axle l_t behind the hitch (heading
// theta + phi); for the car the front axle, wheelbase ahead (heading theta + phi). The
// lateral direction is taken at the mean heading, the displacement from the two poses.
double stepSlip(const Robot& robot, ConstVecRef a, ConstVecRef b, double scale) {
  const Vec d = difference(robot, a, b);
  const Vec mid = a + 0.5 * d;
  auto lateral = [](double heading, const Vec2& displacement) {
    return std::abs(-std::sin(heading) * displacement.x() + std::cos(heading) * displacement.y());
  };
  double slip = lateral(mid[2], Vec2(b[0] - a[0], b[1] - a[1]));
  if (robot.kind == ModelKind::Trailer) {
    auto axle = [&](ConstVecRef q) {
      const double psi = q[2] + q[3];
      return Vec2(q[0] - robot.l_r * std::cos(q[2]) - robot.l_t * std::cos(psi),
                  q[1] - robot.l_r * std::sin(q[2]) - robot.l_t * std::sin(psi));
    };
    const Vec bq = a + d;  // b with its angles brought next to a's
    slip = std::max(slip, lateral(mid[2] + mid[3], axle(bq) - axle(a)));
  } else if (robot.kind == ModelKind::Car) {
    auto front = [&](ConstVecRef q) {
      return Vec2(q[0] + robot.wheelbase * std::cos(q[2]), q[1] + robot.wheelbase * std::sin(q[2]));
    };
    const Vec bq = a + d;
    slip = std::max(slip, lateral(mid[2] + mid[3], front(bq) - front(a)));
  }
  if (!robot.trailers.empty()) {
    const Vec bq = a + d;
    for (int f = 1; f <= static_cast<int>(robot.trailers.size()); ++f)
      slip = std::max(slip, lateral(framePose(robot, f, mid).heading,
                                    trailerAxle(robot, f, bq) - trailerAxle(robot, f, a)));
  }
  return slip / scale;
}

void checkBounds(const Robot& robot, const Mat& q, const CheckSettings& settings,
                 CheckReport& report) {
  if (q.cols() == 0) return;
  // Towed trailers: the one nearest its bound (or furthest past it).
  double excess = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < robot.trailers.size(); ++i) {
    const double value = q.row(robot.firstTrailer() + static_cast<int>(i)).cwiseAbs().maxCoeff();
    const double bound = robot.trailers[i].max_angle;
    if (!(value - bound <= excess)) {
      excess = value - bound;
      report.hitch.value = value;
      report.hitch.bound = bound;
    }
  }
  if (!robot.trailers.empty()) {
    report.hitch.passed = report.hitch.value <= report.hitch.bound + settings.bound_tolerance;
    if (!report.hitch.passed)
      report.violations.push_back("hitch: max |phi| = " + format(report.hitch.value) +
                                  " rad exceeds the bound " + format(report.hitch.bound) + " rad");
  }
  if (robot.kind == ModelKind::Unicycle) return;
  const double value = q.row(3).cwiseAbs().maxCoeff();
  Invariant& inv = robot.kind == ModelKind::Car ? report.steering : report.hitch;
  inv.bound = robot.kind == ModelKind::Car ? robot.max_steering : robot.max_hitch_angle;
  inv.value = value;
  inv.passed = value <= inv.bound + settings.bound_tolerance;
  if (!inv.passed)
    report.violations.push_back(std::string(robot.kind == ModelKind::Car ? "steering" : "hitch") +
                                ": max |phi| = " + format(value) + " rad exceeds the bound " +
                                format(inv.bound) + " rad");
}

void checkFinite(const Mat& q, bool extra_finite, CheckReport& report) {
  report.finite = q.allFinite() && extra_finite;
  if (!report.finite) report.violations.push_back("finite: the result holds NaN or Inf");
}

void requireDimension(const Robot& robot, const Mat& q) {
  if (q.rows() != robot.n())
    throw std::invalid_argument("checker: configurations have " + std::to_string(q.rows()) +
                                " coordinates, model " + to_string(robot.kind) + " has " +
                                std::to_string(robot.n()));
}

}  // namespace

std::vector<Polygon2> placeFootprints(const Robot& robot, ConstVecRef q) {
  std::vector<Polygon2> out;
  for (const Footprint& fp : robot.footprints) {
    const Pose X = framePose(robot, fp.frame, q);
    Polygon2 placed;
    for (const Vec2& v : fp.polygon) placed.push_back(X.apply(v));
    out.push_back(std::move(placed));
  }
  return out;
}

double maxAxleSlip(const Robot& robot, const Mat& samples, double h) {
  double worst = 0.0;
  for (Eigen::Index j = 0; j + 1 < samples.cols(); ++j)
    worst = std::max(worst, stepSlip(robot, samples.col(j), samples.col(j + 1), h));
  return worst;
}

CheckReport checkPath(const Robot& robot, const World& world, const Path& result,
                      const Path& initial, const CheckSettings& settings) {
  requireDimension(robot, result.samples());
  CheckReport report;
  const Mat& q = result.samples();
  checkFinite(q, std::isfinite(result.length()), report);
  if (!report.finite) {
    // Nothing else can be measured on non-finite numbers: every test fails.
    report.collision_free = false;
    report.endpoints.passed = report.deviation.passed = false;
    report.endpoints.value = report.deviation.value = std::numeric_limits<double>::quiet_NaN();
    report.violations.push_back("collision: not checked (non-finite result)");
    return report;
  }

  report.endpoints.bound = settings.endpoint_tolerance;
  if (initial.sampleCount() == 0 || initial.n() != result.n()) {
    report.endpoints.passed = false;
    report.endpoints.value = std::numeric_limits<double>::infinity();
    report.violations.push_back("endpoints: no initial path of the same dimension");
  } else {
    report.endpoints.value =
        std::max((result.front() - initial.front()).lpNorm<Eigen::Infinity>(),
                 (result.back() - initial.back()).lpNorm<Eigen::Infinity>());
    report.endpoints.passed = report.endpoints.value <= settings.endpoint_tolerance;
    if (!report.endpoints.passed)
      report.violations.push_back("endpoints: moved by " + format(report.endpoints.value) +
                                  " (tolerance " + format(settings.endpoint_tolerance) + ")");
  }

  report.deviation.bound = settings.deviation_bound;
  // Per unit of s, or per metre driven when s runs faster than the robot drives (mean speed
  // below 1): a path that slides sideways cannot pass by being given a huge length.
  double driven = 0.0;
  for (Eigen::Index j = 0; j + 1 < q.cols(); ++j)
    driven += std::hypot(q(0, j + 1) - q(0, j), q(1, j + 1) - q(1, j));
  const double mean_speed = result.length() > 0.0 ? driven / result.length() : 1.0;
  report.deviation.value = maxAxleSlip(robot, q, result.step());
  if (report.deviation.value > 0.0) report.deviation.value /= std::min(1.0, mean_speed);
  report.deviation.passed = report.deviation.value <= settings.deviation_bound;
  if (!report.deviation.passed)
    report.violations.push_back("deviation: axle slip " + format(report.deviation.value) +
                                " per unit of s exceeds the bound " +
                                format(settings.deviation_bound));

  checkBounds(robot, q, settings, report);
  const double h = result.step();
  checkCollisions(
      robot, world, q, settings, settings.clearance_cap,
      [h](Eigen::Index j) { return double(j) * h; }, "s", report);
  return report;
}

CheckReport checkTrajectory(const Robot& robot, const World& world, const Mat& q,
                            const std::vector<double>& t, ConstVecRef start,
                            double nominal_speed, const CheckSettings& settings) {
  requireDimension(robot, q);
  if (static_cast<Eigen::Index>(t.size()) != q.cols())
    throw std::invalid_argument("checker: trajectory has " + std::to_string(q.cols()) +
                                " configurations and " + std::to_string(t.size()) + " times");
  CheckReport report;
  bool times_finite = std::isfinite(nominal_speed);
  for (double v : t) times_finite = times_finite && std::isfinite(v);
  checkFinite(q, times_finite, report);
  if (!report.finite || q.cols() == 0) {
    report.collision_free = report.finite;
    report.endpoints.passed = report.deviation.passed = report.finite;
    if (!report.finite) report.violations.push_back("collision: not checked (non-finite result)");
    return report;
  }

  report.endpoints.bound = settings.endpoint_tolerance;
  report.endpoints.value = start.size() == q.rows()
                               ? (q.col(0) - start).lpNorm<Eigen::Infinity>()
                               : std::numeric_limits<double>::infinity();
  report.endpoints.passed = report.endpoints.value <= settings.endpoint_tolerance;
  if (!report.endpoints.passed)
    report.violations.push_back("endpoints: the trajectory starts " +
                                format(report.endpoints.value) + " away from the start");

  report.deviation.bound = settings.deviation_bound;
  const double v = std::max(nominal_speed, 1e-9);
  for (Eigen::Index j = 0; j + 1 < q.cols(); ++j) {
    const double dt = t[j + 1] - t[j];
    if (!(dt > 0.0)) continue;
    report.deviation.value =
        std::max(report.deviation.value, stepSlip(robot, q.col(j), q.col(j + 1), dt * v));
  }
  report.deviation.passed = report.deviation.value <= settings.deviation_bound;
  if (!report.deviation.passed)
    report.violations.push_back("deviation: axle slip speed / nominal speed " +
                                format(report.deviation.value) + " exceeds the bound " +
                                format(settings.deviation_bound));

  checkBounds(robot, q, settings, report);
  checkCollisions(
      robot, world, q, settings, settings.clearance_cap,
      [&t](Eigen::Index j) { return t[j]; }, "t", report);
  return report;
}

double pathClearance(const Robot& robot, const World& world, const Path& path, int refine,
                     double cap) {
  requireDimension(robot, path.samples());
  CheckReport report;
  const double h = path.step();
  CheckSettings settings;
  settings.refine = std::max(1, refine);
  checkCollisions(
      robot, world, path.samples(), settings, cap,
      [h](Eigen::Index j) { return double(j) * h; }, "s", report);
  return report.min_clearance;
}

}  // namespace pathdeform::check
