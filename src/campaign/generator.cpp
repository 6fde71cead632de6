// Random campaign scenarios, feasible by construction (docs/reliability.md lists every range).

#include "pathdeform/campaign/generator.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <stdexcept>

#include "pathdeform/app/run.hpp"
#include "pathdeform/io/map_file.hpp"
#include "pathdeform/models.hpp"
#include "pathdeform/maps/occupancy_map.hpp"

namespace pathdeform::campaign {

std::string to_string(CaseKind kind) {
  switch (kind) {
    case CaseKind::Deform: return "deform";
    case CaseKind::ClosedLoop: return "closed_loop";
    case CaseKind::RealMap: return "real_map";
  }
  return "unknown";
}

namespace {

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// The corridor runs' replans: a work budget, as the real-map cases' default (about 1 s
// here), and a wall-clock cap that it keeps from binding.
constexpr int kCorridorReplanIterations = 20000;
constexpr double kCorridorReplanTimeLimit = 10.0;  // [s]

// Uniform numbers from the 64-bit Mersenne Twister, whose sequence the standard fixes; the
// conversions are ours (the standard distributions differ between libraries).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int integer(int lo, int hi) {  // inclusive
    const int v = lo + static_cast<int>(uniform() * (hi - lo + 1));
    return std::min(v, hi);
  }
  bool chance(double p) { return uniform() < p; }
  double sign() { return chance(0.5) ? 1.0 : -1.0; }
  std::uint64_t bits() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

using check::Polygon2;

Polygon2 box(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

Vec2 position(const Path& p, int j) { return {p.samples()(0, j), p.samples()(1, j)}; }
Vec2 leftNormal(double heading) { return {-std::sin(heading), std::cos(heading)}; }

// --- robots ----------------------------------------------------------------------------------

struct RobotDraw {
  std::shared_ptr<const KinematicModel> model;
  std::vector<Body> bodies;
  double half_width = 0.0;  // largest |y| of any footprint vertex in its frame [m]
  double front = 0.0;       // largest x of the robot-frame footprints [m]
  double rear = 0.0;        // the trailer's rear end in its frame (negative) [m]
};

// A box, or with some probability a chamfered box (a convex octagon), counter-clockwise.
Polygon chamferedBox(Rng& rng, double x0, double y0, double x1, double y1) {
  if (!rng.chance(0.3)) return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  const double c = rng.uniform(0.1, 0.3) * std::min(x1 - x0, y1 - y0);
  return {{x0 + c, y0}, {x1 - c, y0}, {x1, y0 + c}, {x1, y1 - c},
          {x1 - c, y1}, {x0 + c, y1}, {x0, y1 - c}, {x0, y0 + c}};
}

/// The registry's model `name` made from its parameter values (models.hpp).
std::shared_ptr<const KinematicModel> makeModel(const std::string& name,
                                                const std::vector<double>& values) {
  return findModel(name)->make(values);
}

// How the generator draws a robot of each model it knows: the model's parameters and bodies
// in the ranges of docs/reliability.md. A model of the registry without a drawer here is not
// in campaigns (campaignModels).
RobotDraw drawUnicycle(Rng& rng) {
  RobotDraw r;
  const double L = rng.uniform(0.5, 1.0), W = rng.uniform(0.4, 0.7), c = rng.uniform(-0.1, 0.1);
  r.model = makeModel("unicycle", {});
  r.bodies = {Body(0, chamferedBox(rng, c - L / 2, -W / 2, c + L / 2, W / 2))};
  r.half_width = W / 2;
  r.front = c + L / 2;
  return r;
}

RobotDraw drawTrailer(Rng& rng) {
  RobotDraw r;
  const double l_r = rng.uniform(0.5, 0.8), l_t = rng.uniform(0.7, 1.1);
  const double hitch = rng.uniform(1.05, 1.25);
  const double L = rng.uniform(0.6, 0.9), W = rng.uniform(0.5, 0.7);
  const double front_gap = rng.uniform(0.15, 0.3), overhang = rng.uniform(0.2, 0.45);
  const double TW = rng.uniform(0.5, 0.8);
  r.model = makeModel("trailer", {l_r, l_t, hitch});
  r.bodies = {Body(0, chamferedBox(rng, -L / 2, -W / 2, L / 2, W / 2)),
              Body(1, chamferedBox(rng, -(l_t + overhang), -TW / 2, -front_gap, TW / 2))};
  r.half_width = std::max(W, TW) / 2;
  r.front = L / 2;
  r.rear = -(l_t + overhang);
  return r;
}

RobotDraw drawCar(Rng& rng) {
  RobotDraw r;
  const double wheelbase = rng.uniform(0.28, 0.42), steering = rng.uniform(0.35, 0.5);
  const double rear = rng.uniform(0.08, 0.15), ahead = rng.uniform(0.08, 0.15);
  const double W = rng.uniform(0.25, 0.36);
  r.model = makeModel("car", {wheelbase, steering});
  r.bodies = {Body(0, chamferedBox(rng, -rear, -W / 2, wheelbase + ahead, W / 2))};
  r.half_width = W / 2;
  r.front = wheelbase + ahead;
  return r;
}

// A car towing one trailer (issue 16): the car of drawCar, the trailer hitched 0.1-0.2 m
// behind the body's rear end (a small car and its cart: 0.5-0.8 m to the trailer's axle,
// +-60-70 deg).
RobotDraw drawCarTrailer(Rng& rng) {
  RobotDraw r;
  const double wheelbase = rng.uniform(0.28, 0.42), steering = rng.uniform(0.35, 0.5);
  const double rear = rng.uniform(0.08, 0.15), ahead = rng.uniform(0.08, 0.15);
  const double W = rng.uniform(0.25, 0.36);
  Articulated::Link link;
  link.hitch = rng.uniform(0.1, 0.2) + rear;
  link.length = rng.uniform(0.5, 0.8);
  link.max_angle = rng.uniform(1.05, 1.22);
  const double front_gap = rng.uniform(0.1, 0.2), overhang = rng.uniform(0.1, 0.25);
  const double TW = rng.uniform(0.25, 0.4);
  r.model = findModel("car")->make_towing({wheelbase, steering}, {link});
  r.bodies = {Body(0, chamferedBox(rng, -rear, -W / 2, wheelbase + ahead, W / 2)),
              Body(1, chamferedBox(rng, -(link.length + overhang), -TW / 2, -front_gap, TW / 2))};
  r.half_width = std::max(W, TW) / 2;
  r.front = wheelbase + ahead;
  r.rear = -(link.length + overhang);
  return r;
}

// A unicycle towing two trailers (issue 16): the first hitched as drawTrailer's, the second
// 0.2-0.4 m behind the first one's axle.
RobotDraw drawTwoTrailers(Rng& rng) {
  RobotDraw r;
  Articulated::Link first, second;
  first.hitch = rng.uniform(0.5, 0.8);
  first.length = rng.uniform(0.7, 1.1);
  first.max_angle = rng.uniform(1.05, 1.25);
  second.hitch = rng.uniform(0.2, 0.4);
  second.length = rng.uniform(0.7, 1.0);
  second.max_angle = rng.uniform(1.05, 1.25);
  const double L = rng.uniform(0.6, 0.9), W = rng.uniform(0.5, 0.7);
  const double TW = rng.uniform(0.5, 0.7);
  // Each trailer's box from just behind its hitch to a little behind its axle, clear of the
  // next hitch's drawbar.
  auto trailerBox = [&](const Articulated::Link& link, double next_hitch) {
    const double overhang = std::min(rng.uniform(0.15, 0.35), 0.6 * next_hitch);
    return chamferedBox(rng, -(link.length + overhang), -TW / 2, -rng.uniform(0.15, 0.3), TW / 2);
  };
  r.model = findModel("unicycle")->make_towing({}, {first, second});
  r.bodies = {Body(0, chamferedBox(rng, -L / 2, -W / 2, L / 2, W / 2)),
              Body(1, trailerBox(first, second.hitch)), Body(2, trailerBox(second, 0.5))};
  r.half_width = std::max(W, TW) / 2;
  r.front = L / 2;
  r.rear = -(second.length + 0.35);
  return r;
}

using RobotDrawer = RobotDraw (*)(Rng&);

/// The campaign's models: the registry's by name, and two articulated vehicles (a car with
/// one trailer, a unicycle with two), in this order.
RobotDrawer robotDrawer(const std::string& model) {
  if (model == "unicycle") return drawUnicycle;
  if (model == "trailer") return drawTrailer;
  if (model == "car") return drawCar;
  if (model == "car_trailer") return drawCarTrailer;
  if (model == "two_trailers") return drawTwoTrailers;
  return nullptr;
}

/// What the draws below ask of a model: car-like inputs (u_2 the steering rate), trailers
/// (gentler turns, no reversing main segment, room to straighten).
bool carLike(const std::string& model) { return model == "car" || model == "car_trailer"; }
bool towing(const std::string& model) {
  return model == "trailer" || model == "car_trailer" || model == "two_trailers";
}
bool hasRealRobot(const std::string& model) {
  const auto& models = realMapModels();
  return std::find(models.begin(), models.end(), model) != models.end();
}

/// The car's wheelbase and steering bound, of a car or of a car towing trailers.
std::pair<double, double> carGeometry(const KinematicModel& m) {
  if (const auto* car = dynamic_cast<const Car*>(&m)) return {car->wheelbase(), car->maxSteering()};
  const auto& a = dynamic_cast<const Articulated&>(m);
  return {a.wheelbase(), a.maxSteering()};
}

RobotDraw drawRobot(const std::string& model, Rng& rng) {
  const RobotDrawer draw = robotDrawer(model);
  if (!draw) {
    std::string names;
    for (const std::string& m : campaignModels()) names += (names.empty() ? "" : ", ") + m;
    throw std::invalid_argument("campaign: unknown model \"" + model + "\" (expected one of " +
                                names + ")");
  }
  return draw(rng);
}

double boundOf(const KinematicModel& m) {
  const auto b = m.bounds();
  return b.empty() ? std::numeric_limits<double>::infinity() : b.front().max_abs;
}

bool withinBound(const KinematicModel& m, const Path& p, double fraction) {
  if (!p.samples().allFinite()) return false;
  for (const auto& b : m.bounds())
    if (p.samples().row(b.index).cwiseAbs().maxCoeff() > fraction * b.max_abs) return false;
  return true;
}

// --- reference paths -------------------------------------------------------------------------

struct Plan {
  std::vector<InputSegment> segments;
  double main_start = 0.0;  // s where the main (bump-carrying) segment starts
  double main_length = 0.0;
  Vec2 main_inputs = Vec2::Zero();
};

void add(Plan& plan, double u1, double u2, double length) {
  plan.segments.push_back({Vec2(u1, u2), length});
}

// One random lead-in or lead-out piece: turns (for the car, steer-hold-steer back), reversals,
// turns on the spot (unicycle).
void randomPiece(const std::string& model, const KinematicModel& m, Rng& rng, Plan& plan) {
  if (carLike(model)) {
    // A car with a trailer reverses less, and only briefly (it jackknifes).
    const double dir = rng.chance(towing(model) ? 0.1 : 0.3) ? -1.0 : 1.0;
    if (rng.chance(0.3)) {
      add(plan, dir, 0.0, rng.uniform(0.5, 2.0));
      return;
    }
    const double phi = rng.sign() * rng.uniform(0.15, 0.85) * boundOf(m);
    const double ramp = rng.uniform(0.3, 0.8), hold = rng.uniform(0.05, 1.5);
    add(plan, dir, phi / ramp, ramp);
    add(plan, dir, 0.0, hold);
    add(plan, dir, -phi / ramp, ramp);
    return;
  }
  const double r = rng.uniform();
  if (model == "unicycle" && r < 0.12) {
    add(plan, 0.0, rng.sign(), rng.uniform(0.3, 1.5));  // on the spot [rad]
  } else if (r < 0.35 && model != "two_trailers") {  // reversal (two trailers jackknife)
    const double turn = towing(model) ? rng.uniform(-0.2, 0.2) : rng.uniform(-0.8, 0.8);
    add(plan, -1.0, turn, rng.uniform(0.5, 1.5));
  } else if (r < 0.55) {
    add(plan, 1.0, 0.0, rng.uniform(0.5, 2.0));
  } else {
    const double turn = rng.sign() * (towing(model) ? rng.uniform(0.2, 0.6)
                                                          : rng.uniform(0.2, 1.0));
    add(plan, 1.0, turn, rng.uniform(0.5, 2.0));
  }
}

Plan drawPlan(const std::string& model, const KinematicModel& m, Rng& rng, double window) {
  Plan plan;
  const int lead_in = rng.integer(0, 2), lead_out = rng.integer(0, 2);
  for (int i = 0; i < lead_in; ++i) randomPiece(model, m, rng, plan);
  // The car reverses on its main segment too; the trailer only through a reversed path.
  const double u1 = (!towing(model) && rng.chance(0.2)) ? -1.0 : 1.0;
  const double u2 = carLike(model) ? 0.0 : rng.uniform(-0.3, 0.3);
  for (const auto& s : plan.segments) plan.main_start += s.length;
  plan.main_length = window + rng.uniform(0.6, 2.0);
  plan.main_inputs = Vec2(u1, u2);
  add(plan, u1, u2, plan.main_length);
  for (int i = 0; i < lead_out; ++i) randomPiece(model, m, rng, plan);
  return plan;
}

// --- the bump: P = R with a lateral detour on [s_a, s_b], same endpoints ---------------------

// Inputs on the window: the main segment's, plus the bump pattern on u_2, plus six closure
// parameters (offsets of u_1 and u_2 on each third of the window).
std::vector<InputSegment> windowInputs(const std::string& model, const Vec2& base, double W,
                                       double strength, const Eigen::Matrix<double, 6, 1>& c) {
  std::vector<double> pattern;  // u_2 offsets on equal pieces
  if (model == "car") {
    // The steering goes +p, -p, +p with ramps (u_2 is the steering rate): a smooth bump.
    const double r = strength / (W / 8);
    pattern = {r, 0, -2 * r, 0, 0, 2 * r, 0, -r};
  } else if (model == "car_trailer") {
    // The car's bump on the first two thirds, the last one for the trailer to settle.
    const double r = strength / (W / 12);
    pattern = {r, 0, -2 * r, 0, 0, 2 * r, 0, -r, 0, 0, 0, 0};
  } else if (model == "two_trailers") {
    // The bump on the first half: two trailers take longer to settle.
    pattern = {strength, -strength, -strength, strength, 0, 0, 0, 0};
  } else if (towing(model)) {
    // Turning rate left, right, left on the first two thirds; the last third lets the hitch
    // angle settle, so that the closure needs little correction.
    pattern = {strength, -strength, -strength, strength, 0, 0};
  } else {
    pattern = {strength, -strength, -strength, strength};  // turning rate: left, right, left
  }
  const int m = static_cast<int>(pattern.size());
  std::vector<double> cuts;
  for (int i = 0; i <= m; ++i) cuts.push_back(W * i / m);
  cuts.push_back(W / 3);
  cuts.push_back(2 * W / 3);
  std::sort(cuts.begin(), cuts.end());
  std::vector<InputSegment> segs;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double a = cuts[i], b = cuts[i + 1];
    if (b - a < 1e-9) continue;
    const double mid = 0.5 * (a + b);
    const int piece = std::min(m - 1, static_cast<int>(mid / (W / m)));
    const int third = std::min(2, static_cast<int>(mid / (W / 3)));
    segs.push_back(
        {Vec2(base.x() + c[2 * third], base.y() + pattern[piece] + c[2 * third + 1]), b - a});
  }
  return segs;
}

bool makeBump(const std::string& model, const KinematicModel& m, const Path& R, int ja, int jb,
              const Vec2& base, double strength, Path& P) {
  const double h = R.step();
  const double W = (jb - ja) * h;
  const Vec start = R.sample(ja), target = R.sample(jb);
  Eigen::Matrix<double, 6, 1> c = Eigen::Matrix<double, 6, 1>::Zero();
  auto endOf = [&](const Eigen::Matrix<double, 6, 1>& params, Path* out) -> Vec {
    const Path w = integrateInputs(m, start, windowInputs(model, base, W, strength, params), h);
    if (w.cells() != jb - ja) return Vec::Constant(m.n(), std::nan(""));
    if (out) *out = w;
    return w.back() - target;
  };
  Vec r = endOf(c, nullptr);
  for (int it = 0; it < 12 && r.allFinite() && r.lpNorm<Eigen::Infinity>() > 1e-11; ++it) {
    Mat J(m.n(), 6);
    for (int i = 0; i < 6; ++i) {
      Eigen::Matrix<double, 6, 1> cp = c;
      cp[i] += 1e-6;
      J.col(i) = (endOf(cp, nullptr) - r) / 1e-6;
    }
    if (!J.allFinite()) return false;
    c += J.completeOrthogonalDecomposition().solve(-r);  // minimum-norm Gauss-Newton step
    r = endOf(c, nullptr);
  }
  if (!r.allFinite() || r.lpNorm<Eigen::Infinity>() > 1e-9) return false;
  // No cusp inside the bump, no crawling. Two trailers' closure slows the first third
  // (to about 0.3 of the speed: their hitch angles need the length the other thirds gain).
  const double crawl = model == "two_trailers" ? 0.2 : 0.3;
  for (int i = 0; i < 3; ++i)
    if ((base.x() + c[2 * i]) * base.x() < crawl) return false;
  Path w;
  endOf(c, &w);
  P = R;
  P.samples().middleCols(ja, jb - ja + 1) = w.samples();
  P.samples().col(jb) = target;  // exactly R's (the closure is within 1e-9)
  return true;
}

// --- obstacles -------------------------------------------------------------------------------

struct Obstacle {
  std::vector<Vec2> points;
  std::vector<Polygon2> polygons;
  std::vector<Vec2> cores;  // points that must lie on the outer side of P (homotopy)
};

Polygon2 transformed(const Polygon2& p, const Vec2& at, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Polygon2 out;
  for (const Vec2& v : p) out.emplace_back(at.x() + c * v.x() - s * v.y(), at.y() + s * v.x() + c * v.y());
  return out;
}

Vec2 centroid(const Polygon2& p) {
  Vec2 c = Vec2::Zero();
  for (const Vec2& v : p) c += v;
  return c / static_cast<double>(p.size());
}

// A random polygon of about `size` around the origin: convex (points on an ellipse at sorted
// angles) or not (a star, or an L).
Polygon2 randomPolygon(Rng& rng, double size, bool convex) {
  if (!convex && rng.chance(0.3)) {
    const double a = size * rng.uniform(1.0, 2.0), b = size * rng.uniform(1.0, 2.0);
    const double t = rng.uniform(0.3, 0.6) * std::min(a, b);
    Polygon2 L = {{0, 0}, {a, 0}, {a, t}, {t, t}, {t, b}, {0, b}};
    const Vec2 c = centroid(L);
    for (Vec2& v : L) v -= c;
    return L;
  }
  const int m = convex ? rng.integer(3, 8) : rng.integer(5, 9);
  const double ratio = rng.uniform(0.4, 1.0);
  std::vector<double> angles;
  // Evenly spread with jitter: consecutive angles at least 0.4 of a slot apart.
  const double slot = 2.0 * M_PI / m;
  for (int i = 0; i < m; ++i) angles.push_back(slot * (i + rng.uniform(0.0, 0.6)));
  Polygon2 p;
  for (int i = 0; i < m; ++i) {
    const double radius = convex ? size : size * rng.uniform(0.35, 1.0) * (i % 2 ? 0.6 : 1.0);
    p.emplace_back(radius * std::cos(angles[i]), radius * ratio * std::sin(angles[i]));
  }
  return p;
}

// Obstacle of a random type around `anchor`.
Obstacle randomObstacle(Rng& rng, const Vec2& anchor, double max_size) {
  Obstacle o;
  const double r = rng.uniform();
  if (r < 0.2) {
    o.points.push_back(anchor);
    o.cores.push_back(anchor);
  } else if (r < 0.4) {  // a short line of laser-like points
    const double angle = rng.uniform(0.0, M_PI), length = rng.uniform(0.1, 0.6);
    const double spacing = rng.uniform(0.02, 0.08);
    const Vec2 d(std::cos(angle), std::sin(angle));
    const int m = std::max(2, static_cast<int>(length / spacing) + 1);
    const double offset = rng.uniform(-0.5, 0.5) * length;
    for (int i = 0; i < m; ++i)
      o.points.push_back(anchor + d * (offset + length * (double(i) / (m - 1) - 0.5)));
    o.cores.push_back(anchor + d * offset);
  } else {
    const bool convex = r < 0.7;
    const double size = rng.uniform(0.05, max_size);
    const Polygon2 shape = randomPolygon(rng, size, convex);
    const Vec2 shift = size * 0.5 * Vec2(rng.uniform(-1, 1), rng.uniform(-1, 1));
    Polygon2 placed = transformed(shape, anchor + shift, rng.uniform(0.0, 2 * M_PI));
    if (!check::isSimplePolygon(placed)) {
      o.points.push_back(anchor);
      o.cores.push_back(anchor);
      return o;
    }
    o.cores.push_back(centroid(placed));
    o.polygons.push_back(std::move(placed));
  }
  return o;
}

check::World worldOf(const Obstacle& o) { return {o.points, o.polygons}; }

void append(check::World& world, const Obstacle& o) {
  world.points.insert(world.points.end(), o.points.begin(), o.points.end());
  world.polygons.insert(world.polygons.end(), o.polygons.begin(), o.polygons.end());
}

// A random point of a placed footprint, towards its outer vertices.
Vec2 pointInFootprint(Rng& rng, const Polygon2& fp) {
  const Vec2 c = centroid(fp);
  const auto i = static_cast<std::size_t>(rng.integer(0, static_cast<int>(fp.size()) - 1));
  const Vec2& v = fp[i];
  const Vec2& w = fp[(i + 1) % fp.size()];
  const double t = rng.uniform(0.3, 1.0), along = rng.uniform();
  return c + t * ((v + along * (w - v)) - c);
}

// --- settings --------------------------------------------------------------------------------

DeformationSettings drawSettings(const std::string& model, Rng& rng) {
  DeformationSettings s;
  s.fourier_order = rng.integer(2, 5);
  s.d0 = rng.uniform(0.05, 0.15);
  s.d1 = carLike(model) ? rng.uniform(0.3, 0.6) : rng.uniform(0.4, 0.8);
  s.eta_max = rng.uniform(0.015, 0.04);
  s.alpha = rng.uniform(0.5, 1.0);
  s.clearance = rng.uniform(0.02, 0.08);
  s.max_iterations = 500;
  s.stall_iterations = 100;
  s.direction = rng.chance(0.15) ? Direction::Simple : Direction::Optimal;
  s.decoupled_correction = !rng.chance(0.15);
  return s;
}

// --- the two kinds of case -------------------------------------------------------------------

constexpr double kMarginSlack = 0.05;  // R keeps clearance + this from every obstacle [m]

const char* generateDeform(const std::string& model, Rng& rng, GeneratedCase& out) {
  const RobotDraw rd = drawRobot(model, rng);
  const KinematicModel& m = *rd.model;
  const check::Robot robot = check::describe(m, rd.bodies);
  DeformationSettings settings = drawSettings(model, rng);
  const double spacing = rng.uniform(0.02, std::min(0.06, 1.6 * settings.clearance));
  // A car's trailer swings its narrow box far per step: finer steps keep every body's motion
  // between samples within the scenario format's quarter of the narrowest width.
  const double step = model == "car_trailer" ? rng.uniform(0.02, 0.035) : rng.uniform(0.03, 0.05);
  const double margin = settings.clearance + kMarginSlack;

  // The window of the bump and its strength (turning rate, or steering for the car).
  const double W = model == "car"            ? rng.uniform(3.0, 5.0)
                   : model == "two_trailers" ? rng.uniform(5.0, 7.5)
                   : towing(model)          ? rng.uniform(3.5, 6.0)
                                            : rng.uniform(2.5, 4.5);
  // The bump pattern spans W (the trailer's two thirds of W, the rest lets its hitch angle
  // settle); the heading swings by about 4 a / span: at most 0.7 rad.
  const double span = model == "two_trailers" ? 0.5 * W : towing(model) ? 2.0 * W / 3.0 : W;
  const double amplitude = std::min(carLike(model)             ? rng.uniform(0.2, 0.5)
                                    : model == "two_trailers" ? rng.uniform(0.2, 0.5)
                                                              : rng.uniform(0.3, 0.8),
                                    0.7 * span / 4.0);
  double strength;
  if (carLike(model)) {
    const auto [wheelbase, max_steering] = carGeometry(m);
    strength = std::min(0.8 * max_steering, std::atan(20.0 * amplitude * wheelbase / (span * span)));
  } else {
    strength = 16.0 * amplitude / (span * span);
  }

  Plan plan = drawPlan(model, m, rng, W);
  Vec start = Vec::Zero(m.n());
  start[0] = rng.uniform(-1.0, 1.0);
  start[1] = rng.uniform(-1.0, 1.0);
  start[2] = rng.uniform(-M_PI, M_PI);
  Path R = integrateInputs(m, start, plan.segments, step);
  if (!withinBound(m, R, 0.8)) return "reference path out of bounds";
  const double h = R.step();
  const double s_a = plan.main_start + rng.uniform(0.3, plan.main_length - W - 0.3);
  const int ja = static_cast<int>(std::lround(s_a / h));
  const int jb = ja + static_cast<int>(std::lround(W / h));
  if (ja < 2 || jb > R.cells() - 2) return "window outside the path";
  Path P;
  if (!makeBump(model, m, R, ja, jb, plan.main_inputs, rng.sign() * strength, P))
    return "bump closure failed";
  if (!withinBound(m, P, 0.85)) return "initial path out of bounds";

  // Lateral side and size of the bump.
  int peak = ja;
  double bump = 0.0;
  for (int j = ja; j <= jb; ++j) {
    const double d = (position(P, j) - position(R, j)).norm();
    if (d > bump) bump = d, peak = j;
  }
  if (bump < (carLike(model) ? 0.12 : 0.18)) return "bump too small";
  const double side =
      (position(P, peak) - position(R, peak)).dot(leftNormal(R.samples()(2, peak))) > 0 ? 1.0
                                                                                        : -1.0;
  const Path window(P.step() * (jb - ja), P.samples().middleCols(ja, jb - ja + 1));

  // Whole-path reversal: the robot drives R and P backward (for the trailer, the stable way
  // to write a reversing manoeuvre).
  const bool reverse_all = rng.chance(0.15);

  // Obstacles touching P, clear of R, on P's outer side.
  check::World truth;
  int hits = 0;
  const int want = rng.chance(0.5) ? 1 : (rng.chance(0.7) ? 2 : 3);
  for (int k = 0; k < want; ++k) {
    for (int attempt = 0; attempt < 30; ++attempt) {
      const int j = std::clamp(peak + static_cast<int>(std::lround(rng.uniform(-0.3, 0.3) * (jb - ja))),
                               ja + 1, jb - 1);
      const std::vector<Polygon2> fps = check::placeFootprints(robot, P.sample(j));
      // Two trailers: the tractor or the first trailer (the second one, far behind the bump's
      // peak, mostly still covers R there).
      const int bodies = model == "two_trailers" ? 2 : static_cast<int>(fps.size());
      const Polygon2& fp = fps[static_cast<std::size_t>(rng.integer(0, bodies - 1))];
      const Obstacle o =
          randomObstacle(rng, pointInFootprint(rng, fp), model == "two_trailers" ? 0.3 : 0.4);
      const check::World ow = worldOf(o);
      if (check::pathClearance(robot, ow, window, 4, 0.01) > 0.0) continue; // misses P
      if (check::pathClearance(robot, ow, R, 4, margin) < margin) continue; // too close to R
      bool outer = true;
      for (const Vec2& core : o.cores) {
        int jn = ja;
        double best = std::numeric_limits<double>::infinity();
        for (int i = ja; i <= jb; ++i) {
          const double d = (position(P, i) - core).squaredNorm();
          if (d < best) best = d, jn = i;
        }
        const Vec2 n = side * leftNormal(P.samples()(2, jn));
        if ((core - position(P, jn)).dot(n) < -0.02) outer = false;
      }
      if (!outer) continue;
      append(truth, o);
      ++hits;
      break;
    }
  }
  if (hits == 0) return "no obstacle could be placed";

  // Distractors near R, clear of it, never between R and P.
  const int distractors = rng.integer(0, 3);
  for (int k = 0; k < distractors; ++k) {
    for (int attempt = 0; attempt < 20; ++attempt) {
      const int j = rng.integer(0, R.cells());
      const bool near_bump = j >= ja - 10 && j <= jb + 10;
      const double dir = near_bump ? -side : rng.sign();
      const double off = rd.half_width + margin + rng.uniform(0.05, 0.6);
      const Vec2 anchor = position(R, j) + dir * off * leftNormal(R.samples()(2, j));
      const Obstacle o = randomObstacle(rng, anchor, 0.3);
      const check::World ow = worldOf(o);
      if (check::pathClearance(robot, ow, R, 4, margin) < margin) continue;
      if (check::pathClearance(robot, ow, P, 4, margin) < margin) continue;
      append(truth, o);
      break;
    }
  }

  if (reverse_all) {
    R = R.reversed();
    P = P.reversed();
  }
  io::Scenario& sc = out.scenario;
  sc.model = rd.model;
  sc.bodies = rd.bodies;
  sc.initial_path = P;
  sc.points = truth.points;
  sc.polygons = truth.polygons;
  sc.polygon_spacing = spacing;
  sc.settings = settings;
  out.truth = std::move(truth);
  out.reference = R;
  out.reference_clearance = check::pathClearance(robot, out.truth, R, 4, 2.0);
  out.obstacles_on_path = hits;
  return nullptr;
}

const char* generateClosedLoop(const std::string& model, Rng& rng, GeneratedCase& out) {
  const RobotDraw rd = drawRobot(model, rng);
  const KinematicModel& m = *rd.model;
  const double w = rd.half_width;
  // The trailer needs room after the last box to come back straight at the goal: with less
  // than a few metres no admissible way round exists and stopping is the right answer.
  const bool trailer = towing(model);
  const double goal_room = trailer ? 4.0 : 1.5;  // x_max = L - goal_room [m]
  const double L = trailer ? rng.uniform(8.0, 11.0) : rng.uniform(6.0, 9.0);
  const double hw = w + rng.uniform(0.6, 1.1);  // corridor half-width [m]
  const bool reverse = model == "trailer" && rng.chance(0.3);
  const double sx = reverse ? -1.0 : 1.0;  // the direction of travel along x

  io::Scenario& sc = out.scenario;
  sc.model = rd.model;
  sc.bodies = rd.bodies;
  const double x0 = -L - 3.0, x1 = L + 3.0;
  sc.polygons = {box(x0, hw, x1, hw + 0.2), box(x0, -hw - 0.2, x1, -hw)};  // walls: known
  Path planned = integrateInputs(m, Vec::Zero(m.n()), {{Vec2(1.0, 0.0), L}}, 0.04);
  if (reverse) {
    // Driven backward from (0, 0) to (-L, 0): a forward path from (-L, 0), played backward.
    planned.samples().row(0).array() -= L;
    planned = planned.reversed();
  }
  sc.initial_path = planned;

  // Unknown boxes across the path, each leaving a gap wider than the robot on the other side.
  const int count = L > 7.0 && rng.chance(0.5) ? 2 : 1;
  const double gap_min = 2.0 * w + 0.45;
  // The laser looks from the robot's front, or from the trailer's rear when reversing.
  double x_next = reverse ? 3.0 - rd.rear + 0.65 : 3.0;
  int placed = 0;
  for (int k = 0; k < count; ++k) {
    const double x_max = L - goal_room;
    if (x_next > x_max) break;
    const double x = rng.uniform(x_next, count == 2 && k == 0 ? std::min(x_max, L / 2) : x_max);
    const double length = rng.uniform(0.3, 0.7);
    const double y_lo = rng.uniform(-hw + gap_min, w - 0.1);
    const double sgn = rng.sign();
    const double ya = sgn > 0 ? y_lo : -(hw - 0.02), yb = sgn > 0 ? hw - 0.02 : -y_lo;
    const double xa = sx * x, xb = sx * (x + length);
    sc.world_obstacles.push_back(box(std::min(xa, xb), ya, std::max(xa, xb), yb));
    x_next = x + length + 3.0;
    ++placed;
  }

  if (reverse) {
    sc.sensors[0].frame = 1;
    sc.sensors[0].mount = Pose2{Vec2(rd.rear, 0.0), M_PI};
  } else {
    sc.sensors[0].frame = 0;
    sc.sensors[0].mount = Pose2{Vec2(rd.front, 0.0), 0.0};
  }
  sc.sensors[0].fov = M_PI;
  sc.sensors[0].beams = 91;
  sc.sensors[0].range = 5.0;
  sc.sensors[0].noise = 0.01;
  sc.sensors[0].rate = 10.0;
  sc.simulation.dt = 0.04;
  sc.simulation.speed = 0.5;
  sc.simulation.timeout = 2.5 * L / sc.simulation.speed + 20.0;
  sc.simulation.seed = static_cast<unsigned>(rng.bits() & 0x7fffffffU);
  if (carLike(model)) sc.settings.d1 = 0.4;
  // The replans: the settings a scenario file with this path reads (radius and clearance
  // from the model and the deformation), on a work budget as on the real maps, so that the
  // run is the same on any machine (the 2 s default let a loaded machine's replans fail where
  // an idle one's succeeded: 14 of the 500 car runs of seed 2004 did not reproduce).
  sc.planner = planning::PlannerSettings();
  sc.planner.clearance = sc.settings.clearance;
  sc.planner.turning_radius = planning::defaultTurningRadius(*sc.model);
  sc.planner.iterations = kCorridorReplanIterations;
  sc.planner.time_limit = kCorridorReplanTimeLimit;

  out.truth.polygons = sc.polygons;
  out.truth.polygons.insert(out.truth.polygons.end(), sc.world_obstacles.begin(),
                            sc.world_obstacles.end());
  out.reference = planned;
  out.obstacles_on_path = placed;
  return placed > 0 ? nullptr : "no room for an obstacle";
}

// --- real maps (issue 12) --------------------------------------------------------------------

// A map and what the generator draws on it, loaded once per process.
struct MapData {
  std::shared_ptr<const maps::OccupancyMap> map;
  // Per cell (row-major, row 0 at the bottom): a lower bound on the distance from any point of
  // the cell to a blocking cell (occupied or unknown; outside the grid counts as blocking),
  // 0 in a blocking cell [m].
  std::vector<float> clearance;
  std::shared_ptr<const std::vector<Polygon2>> walls;  // occupied cells, merged into rectangles
  // Connected components of the cells whose clearance is at least a passage half-width
  // (keyed in mm): labels per cell (-1 outside) and the cells of each component.
  struct Components {
    std::vector<int> label;
    std::vector<std::vector<int>> cells;
    std::vector<int> eligible;  // cells of the components large enough to draw from
  };
  std::map<int, std::shared_ptr<const Components>> components;
};

std::mutex& mapMutex() {
  static std::mutex m;
  return m;
}
std::map<std::string, std::shared_ptr<MapData>>& mapCache() {
  static std::map<std::string, std::shared_ptr<MapData>> cache;
  return cache;
}

// Squared Euclidean distance transform of one line (Felzenszwalb and Huttenlocher 2012): d[i]
// = min_j (f[j] + (i - j)^2) by the lower envelope of parabolas.
void distanceLine(const std::vector<double>& f, std::vector<double>& d, std::vector<int>& v,
                  std::vector<double>& z) {
  const int n = static_cast<int>(f.size());
  constexpr double inf = std::numeric_limits<double>::infinity();
  d.assign(static_cast<std::size_t>(n), inf);
  v.assign(static_cast<std::size_t>(n), 0);
  z.assign(static_cast<std::size_t>(n) + 1, 0.0);
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!std::isfinite(f[static_cast<std::size_t>(q)])) continue;
    double s = -inf;
    while (k >= 0) {
      const int p = v[static_cast<std::size_t>(k)];
      s = ((f[static_cast<std::size_t>(q)] + double(q) * q) - (f[static_cast<std::size_t>(p)] + double(p) * p)) /
          (2.0 * (q - p));
      if (s > z[static_cast<std::size_t>(k)]) break;
      --k;
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = k == 0 ? -inf : s;
    z[static_cast<std::size_t>(k) + 1] = inf;
  }
  if (k < 0) return;
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[static_cast<std::size_t>(j) + 1] < q) ++j;
    const int p = v[static_cast<std::size_t>(j)];
    d[static_cast<std::size_t>(q)] = double(q - p) * (q - p) + f[static_cast<std::size_t>(p)];
  }
}

std::shared_ptr<MapData> buildMapData(const std::string& file) {
  auto data = std::make_shared<MapData>();
  try {
    data->map = std::make_shared<const maps::OccupancyMap>(io::loadMap(file));
  } catch (const std::exception& e) {
    throw std::invalid_argument("campaign: map " + file + ": " + e.what());
  }
  const maps::OccupancyMap& m = *data->map;
  const int W = m.width(), H = m.height();
  const double res = m.resolution();
  // The distance transform over the grid padded by one blocking cell on every side.
  const int PW = W + 2, PH = H + 2;
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::vector<double> grid(static_cast<std::size_t>(PW) * PH, 0.0);
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c)
      if (m.at(c, r) == maps::Cell::Free) grid[static_cast<std::size_t>(r + 1) * PW + c + 1] = inf;
  std::vector<double> f, d, z;
  std::vector<int> v;
  for (int c = 0; c < PW; ++c) {  // columns
    f.resize(static_cast<std::size_t>(PH));
    for (int r = 0; r < PH; ++r) f[static_cast<std::size_t>(r)] = grid[static_cast<std::size_t>(r) * PW + c];
    distanceLine(f, d, v, z);
    for (int r = 0; r < PH; ++r) grid[static_cast<std::size_t>(r) * PW + c] = d[static_cast<std::size_t>(r)];
  }
  for (int r = 0; r < PH; ++r) {  // rows
    f.assign(grid.begin() + static_cast<std::ptrdiff_t>(r) * PW,
             grid.begin() + static_cast<std::ptrdiff_t>(r + 1) * PW);
    distanceLine(f, d, v, z);
    std::copy(d.begin(), d.end(), grid.begin() + static_cast<std::ptrdiff_t>(r) * PW);
  }
  // Centre to centre, less half a diagonal at each end: a bound for every point of the cell.
  data->clearance.resize(static_cast<std::size_t>(W) * H);
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c) {
      const double centres = std::sqrt(grid[static_cast<std::size_t>(r + 1) * PW + c + 1]) * res;
      data->clearance[static_cast<std::size_t>(r) * W + c] =
          static_cast<float>(std::max(0.0, centres - res * std::sqrt(2.0)));
    }

  // Occupied cells as rectangles: runs along each row, merged with the identical run of the
  // row below while there is one. Only occupied cells: the simulated world's walls.
  auto corner = [&](int c, int r) { return m.origin().apply(Vec2(c * res, r * res)); };
  auto walls = std::make_shared<std::vector<Polygon2>>();
  std::map<std::pair<int, int>, int> open;  // run (first, last column) -> first row
  auto close = [&](int c0, int c1, int r0, int r1) {  // cells [c0, c1] x [r0, r1]
    walls->push_back({corner(c0, r0), corner(c1 + 1, r0), corner(c1 + 1, r1 + 1), corner(c0, r1 + 1)});
  };
  for (int r = 0; r <= H; ++r) {
    std::map<std::pair<int, int>, int> next;
    for (int c = 0; r < H && c < W;) {
      if (m.at(c, r) != maps::Cell::Occupied) {
        ++c;
        continue;
      }
      int e = c;
      while (e + 1 < W && m.at(e + 1, r) == maps::Cell::Occupied) ++e;
      const auto run = std::make_pair(c, e);
      const auto it = open.find(run);
      next[run] = it == open.end() ? r : it->second;
      if (it != open.end()) open.erase(it);
      c = e + 1;
    }
    for (const auto& [run, r0] : open) close(run.first, run.second, r0, r - 1);
    open = std::move(next);
  }
  data->walls = std::move(walls);
  return data;
}

std::shared_ptr<MapData> mapData(const std::string& file) {
  const std::lock_guard<std::mutex> lock(mapMutex());
  auto& slot = mapCache()[file];
  if (!slot) slot = buildMapData(file);
  return slot;
}

// The passage components of a map for a half-width (cells whose clearance is at least it,
// 4-connected); only components of at least 2 m^2 are drawn from.
std::shared_ptr<const MapData::Components> components(MapData& data, double half_width) {
  const int key = static_cast<int>(std::lround(half_width * 1000.0));
  const std::lock_guard<std::mutex> lock(mapMutex());
  auto& slot = data.components[key];
  if (slot) return slot;
  const maps::OccupancyMap& m = *data.map;
  const int W = m.width(), H = m.height();
  auto comp = std::make_shared<MapData::Components>();
  comp->label.assign(static_cast<std::size_t>(W) * H, -1);
  const std::size_t min_cells =
      static_cast<std::size_t>(std::ceil(2.0 / (m.resolution() * m.resolution())));
  std::vector<int> stack;
  for (int start = 0; start < W * H; ++start) {
    if (comp->label[static_cast<std::size_t>(start)] >= 0 ||
        data.clearance[static_cast<std::size_t>(start)] < half_width)
      continue;
    const int id = static_cast<int>(comp->cells.size());
    comp->cells.emplace_back();
    std::vector<int>& cells = comp->cells.back();
    stack.assign(1, start);
    comp->label[static_cast<std::size_t>(start)] = id;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      cells.push_back(i);
      const int c = i % W, r = i / W;
      for (const auto& [dc, dr] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int cc = c + dc, rr = r + dr;
        if (cc < 0 || cc >= W || rr < 0 || rr >= H) continue;
        const int j = rr * W + cc;
        if (comp->label[static_cast<std::size_t>(j)] >= 0 ||
            data.clearance[static_cast<std::size_t>(j)] < half_width)
          continue;
        comp->label[static_cast<std::size_t>(j)] = id;
        stack.push_back(j);
      }
    }
    std::sort(cells.begin(), cells.end());  // the order must not depend on the search
    if (cells.size() >= min_cells) comp->eligible.insert(comp->eligible.end(), cells.begin(), cells.end());
  }
  std::sort(comp->eligible.begin(), comp->eligible.end());
  slot = comp;
  return slot;
}

// Lower bound on the distance from a point to a blocking cell [m] (0 outside the grid).
double pointClearance(const MapData& data, const Vec2& p) {
  int col = 0, row = 0;
  if (!data.map->cellOf(p, col, row)) return 0.0;
  return data.clearance[static_cast<std::size_t>(row) * data.map->width() + col];
}

// Lower bound on the distance from the polygon region to a blocking cell [m]: the smallest
// clearance of the cells it overlaps (0 when it leaves the grid).
double mapClearance(const MapData& data, const Polygon2& polygon) {
  const maps::OccupancyMap& m = *data.map;
  const double res = m.resolution();
  Polygon2 cells_frame;  // the polygon in cell units of the map frame
  for (const Vec2& p : polygon) cells_frame.push_back(m.origin().inverseApply(p) / res);
  const check::Box b = check::boundingBox(cells_frame);
  const int c0 = static_cast<int>(std::floor(b.x0)), c1 = static_cast<int>(std::floor(b.x1));
  const int r0 = static_cast<int>(std::floor(b.y0)), r1 = static_cast<int>(std::floor(b.y1));
  if (c0 < 0 || r0 < 0 || c1 >= m.width() || r1 >= m.height()) return 0.0;
  double worst = std::numeric_limits<double>::infinity();
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) {
      const double value = data.clearance[static_cast<std::size_t>(r) * m.width() + c];
      if (value >= worst) continue;
      if (check::polygonsIntersect(cells_frame, box(c, r, c + 1, r + 1))) worst = value;
    }
  return worst;
}

struct RealRobot {
  std::shared_ptr<const KinematicModel> model;
  std::vector<Body> bodies;
  double half_width = 0.0;  // largest |y| of a footprint vertex [m]
  Pose2 laser;              // on frame 0, looking forward
  // Start and goal origins lie this far from blocking cells at least [m]: the trailer, 1.7 m
  // long, cannot turn in a corridor, nor the car (0.74 m turning radius) in a narrow one, and
  // most of their draws there could not be planned (each costing the planner's budget).
  double open_space = 0.0;
};

// The three robots of issue 12, with their dimensions from ../shared/data/robots:
// unicycle: a Clearpath Jackal, 0.508 x 0.430 m (Clearpath's data sheet; the shared file has
// no Jackal entry); car: F1TENTH (f1tenth_gym: wheelbase 0.3302 m, steering 0.4189 rad,
// 0.58 x 0.31 m), the laser 0.275 m ahead of the rear axle (the MIT racecar's); trailer:
// Hilare 2 (Move3D: l_r 0.65 m, l_t 0.90 m, +-70 deg) with the scenario format's default
// bodies (the shared file has no body sizes).
RealRobot realRobot(const std::string& model) {
  RealRobot r;
  if (model == "unicycle") {
    r.model = std::make_shared<Unicycle>();
    r.bodies = {Body(0, box(-0.254, -0.215, 0.254, 0.215))};
    r.laser = Pose2{Vec2(0.2, 0.0), 0.0};
  } else if (model == "car") {
    r.model = std::make_shared<Car>(0.3302, 0.4189);
    r.bodies = io::defaultBodies(*r.model);
    r.laser = Pose2{Vec2(0.275, 0.0), 0.0};
  } else {
    r.model = std::make_shared<Trailer>(0.65, 0.90, 70.0 * M_PI / 180.0);
    r.bodies = io::defaultBodies(*r.model);
    r.laser = Pose2{Vec2(0.4, 0.0), 0.0};
  }
  for (const Body& b : r.bodies)
    for (const Vec2& v : b.polygon) r.half_width = std::max(r.half_width, std::abs(v.y()));
  r.open_space = model == "trailer" ? 0.75 : model == "car" ? 0.5 : r.half_width + 0.05;
  return r;
}

// A random configuration whose origin lies in a cell drawn from `cells`, any heading, the
// trailer straight.
Vec drawPose(Rng& rng, const MapData& data, const std::vector<int>& cells, int n, double open_space) {
  const maps::OccupancyMap& m = *data.map;
  int i = 0;
  for (int attempt = 0; attempt < 200; ++attempt) {
    i = cells[static_cast<std::size_t>(rng.integer(0, static_cast<int>(cells.size()) - 1))];
    if (data.clearance[static_cast<std::size_t>(i)] >= open_space) break;
  }
  const double res = m.resolution();
  const Vec2 p = m.origin().apply(
      Vec2((i % m.width() + rng.uniform()) * res, (i / m.width() + rng.uniform()) * res));
  Vec q = Vec::Zero(n);
  q[0] = p.x();
  q[1] = p.y();
  q[2] = rng.uniform(-M_PI, M_PI);
  return q;
}

// Shortest routes from one cell through its passage component (4-connected breadth-first
// distances, in cells), and the directions in which the route to another cell leaves the
// start and enters its end, each seen over `reach` cells: unit vectors, zero when there is
// no route.
struct Routes {
  const maps::OccupancyMap* map = nullptr;
  std::vector<int> dist;  // -1: not reached
  int start = -1, reach = 1;

  Routes(const MapData& data, const MapData::Components& comp, const Vec2& from) : map(data.map.get()) {
    const int W = map->width(), H = map->height();
    reach = std::max(1, static_cast<int>(std::lround(0.6 / map->resolution())));
    dist.assign(static_cast<std::size_t>(W) * H, -1);
    int c = 0, r = 0;
    if (!map->cellOf(from, c, r)) return;
    start = r * W + c;
    const int label = comp.label[static_cast<std::size_t>(start)];
    if (label < 0) return;
    std::vector<int> queue = {start};
    dist[static_cast<std::size_t>(start)] = 0;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const int i = queue[head];
      for (const int j : neighbours(i)) {
        if (dist[static_cast<std::size_t>(j)] >= 0 || comp.label[static_cast<std::size_t>(j)] != label) continue;
        dist[static_cast<std::size_t>(j)] = dist[static_cast<std::size_t>(i)] + 1;
        queue.push_back(j);
      }
    }
  }

  std::vector<int> neighbours(int i) const {
    const int W = map->width(), H = map->height(), c = i % W, r = i / W;
    std::vector<int> out;
    if (c + 1 < W) out.push_back(i + 1);
    if (c > 0) out.push_back(i - 1);
    if (r + 1 < H) out.push_back(i + W);
    if (r > 0) out.push_back(i - W);
    return out;
  }
  bool near(int a, int b) const {
    const int W = map->width();
    return std::max(std::abs(a % W - b % W), std::abs(a / W - b / W)) <= reach;
  }
  Vec2 towards(int from, int to) const {
    const int W = map->width();
    const Vec2 d = map->cellCentre(to % W, to / W) - map->cellCentre(from % W, from / W);
    return d.norm() > 0.0 ? Vec2(d.normalized()) : Vec2::Zero();
  }
  int cellOf(const Vec2& p) const {
    int c = 0, r = 0;
    return map->cellOf(p, c, r) ? r * map->width() + c : -1;
  }
  // How the route to `to` leaves the start: back along it from `to`, to where it comes
  // within `reach` of the start.
  Vec2 departure(const Vec2& to) const {
    int i = cellOf(to);
    if (i < 0 || dist[static_cast<std::size_t>(i)] < 0) return Vec2::Zero();
    while (!near(i, start)) {
      for (const int j : neighbours(i))
        if (dist[static_cast<std::size_t>(j)] == dist[static_cast<std::size_t>(i)] - 1) {
          i = j;
          break;
        }
    }
    return towards(start, i);
  }
  // How the route enters `to`: from the cell within `reach` of it that is nearest the start.
  Vec2 arrival(const Vec2& to) const {
    const int i = cellOf(to);
    if (i < 0 || dist[static_cast<std::size_t>(i)] < 0) return Vec2::Zero();
    const int W = map->width(), H = map->height(), c = i % W, r = i / W;
    int best = i;
    for (int rr = std::max(0, r - reach); rr <= std::min(H - 1, r + reach); ++rr)
      for (int cc = std::max(0, c - reach); cc <= std::min(W - 1, c + reach); ++cc) {
        const int d = dist[static_cast<std::size_t>(rr) * W + cc];
        if (d >= 0 && d < dist[static_cast<std::size_t>(best)]) best = rr * W + cc;
      }
    return towards(best, i);
  }
};

double footprintMapClearance(const MapData& data, const check::Robot& robot, const Vec& q) {
  double worst = std::numeric_limits<double>::infinity();
  for (const Polygon2& fp : check::placeFootprints(robot, q))
    worst = std::min(worst, mapClearance(data, fp));
  return worst;
}

// A rectangle of sides a (along `heading`) and b, centred at c, counter-clockwise.
Polygon2 orientedBox(const Vec2& c, double heading, double a, double b) {
  return transformed(box(-a / 2, -b / 2, a / 2, b / 2), c, heading);
}

constexpr double kStartMargin = 0.10;      // start and goal footprints from blocking cells [m]
constexpr double kBoxWallMargin = 0.05;    // boxes from blocking cells [m]
constexpr double kBoxEndClearance = 0.30;  // boxes from the start and goal footprints [m]
constexpr double kRoomMargin = 0.25;       // the room beside a box: robot width + this [m]
constexpr double kMaxPlannedLength = 20.0; // longer plans are redrawn (the run's time) [m]

const char* generateRealMap(const std::string& model, const std::string& map_name,
                            const std::string& map_file, double plan_time,
                            int plan_iterations, Rng& rng, GeneratedCase& out) {
  const std::shared_ptr<MapData> data = mapData(map_file);
  const maps::OccupancyMap& m = *data->map;
  const RealRobot rr = realRobot(model);
  const KinematicModel& km = *rr.model;
  const check::Robot robot = check::describe(km, rr.bodies);
  const bool trailer = model == "trailer";
  const auto comp = components(*data, rr.half_width + 0.05);
  if (comp->eligible.empty()) return "no free space wide enough for the robot";

  // Start and goal: anywhere in one passage component, any heading, 4-10 m apart.
  Vec start, goal;
  bool found = false;
  for (int attempt = 0; attempt < 100 && !found; ++attempt) {
    start = drawPose(rng, *data, comp->eligible, km.n(), rr.open_space);
    if (footprintMapClearance(*data, robot, start) < kStartMargin) continue;
    if (!(pointClearance(*data, start.head<2>()) >= rr.open_space)) continue;
    int col = 0, row = 0;
    m.cellOf(start.head<2>(), col, row);
    const int label = comp->label[static_cast<std::size_t>(row) * m.width() + col];
    if (label < 0) continue;
    const std::vector<int>& same = comp->cells[static_cast<std::size_t>(label)];
    // The trailer cannot back up far (its hitch jackknifes), nor turn round in a corridor: a
    // draw whose start faces away from its route, or whose goal faces back along it, is
    // (nearly always) one the planner cannot solve, and costs its whole budget to find out.
    std::optional<Routes> routes;
    if (trailer) routes.emplace(*data, *comp, start.head<2>());
    for (int g = 0; g < 50; ++g) {
      goal = drawPose(rng, *data, same, km.n(), rr.open_space);
      const double d = (goal.head<2>() - start.head<2>()).norm();
      if (d < 4.0 || d > 10.0) continue;
      if (!(pointClearance(*data, goal.head<2>()) >= rr.open_space)) continue;
      if (footprintMapClearance(*data, robot, goal) < kStartMargin) continue;
      const Vec2 start_heading(std::cos(start[2]), std::sin(start[2]));
      const Vec2 goal_heading(std::cos(goal[2]), std::sin(goal[2]));
      if (routes && (routes->departure(goal.head<2>()).dot(start_heading) < 0.0 ||
                     routes->arrival(goal.head<2>()).dot(goal_heading) < 0.0))
        continue;
      found = true;
      break;
    }
  }
  if (!found) return "no start and goal drawn";
  io::Scenario& sc = out.scenario;
  sc.model = rr.model;
  sc.bodies = rr.bodies;
  sc.map_file = map_file;
  sc.map = data->map;
  sc.unknown_is_occupied = true;
  // The planner as `pathdeform simulate` runs it for a scenario with a goal: the model's
  // default turning radius, Reeds-Shepp, defaults, but the budgets: `plan_iterations` of
  // search (about 1 s here) capped by `plan_time`. A draw the planner cannot solve costs all
  // of it, and so does each failed replan of the run (the planned paths on these maps take
  // 0.06 s at the median).
  sc.planner = planning::PlannerSettings();
  // The trailer at the default 0.8 m jackknifes on every reversing turn (l_t = 0.9 m): it
  // gets the 1.5 m of the shipped Willow example.
  sc.planner.turning_radius = trailer ? 1.5 : planning::defaultTurningRadius(km);
  sc.planner.time_limit = plan_time;
  sc.planner.iterations = plan_iterations;
  sc.planner.seed = static_cast<unsigned>(rng.bits() & 0x7fffffffU);
  sc.start = start;
  sc.goal = goal;
  const planning::PlanResult plan = app::planScenario(sc);
  out.plan_time = plan.planning_time;
  switch (plan.status) {
    case planning::PlanStatus::Planned: break;
    case planning::PlanStatus::StartInvalid: return "not planned: start_invalid";
    case planning::PlanStatus::GoalInvalid: return "not planned: goal_invalid";
    case planning::PlanStatus::NoPath: return "not planned: no_path";
    case planning::PlanStatus::InvalidInput: return "not planned: invalid_input";
  }
  const Path& planned = plan.path;
  sc.start.reset();  // a scenario with samples has no start; the goal stays, for replanning
  sc.initial_path = planned;

  // Distance travelled by the frame origin up to each sample.
  const int N = planned.cells();
  std::vector<double> travelled(static_cast<std::size_t>(N) + 1, 0.0);
  for (int j = 1; j <= N; ++j)
    travelled[static_cast<std::size_t>(j)] =
        travelled[static_cast<std::size_t>(j) - 1] + (position(planned, j) - position(planned, j - 1)).norm();
  const double L = travelled.back();
  if (L > kMaxPlannedLength) return "planned path too long";

  // Unknown boxes on the planned path, clear of the map's walls and of the start and goal
  // footprints, each with room for the robot beside it on one side at least.
  const std::vector<Polygon2> start_fp = check::placeFootprints(robot, planned.front());
  const std::vector<Polygon2> goal_fp = check::placeFootprints(robot, planned.back());
  // Boxes stand 2 m (the trailer: 3 m) or more along the path from the start, as in the
  // corridors, and 1 m (2.5 m) or more before the goal, so that the robot can come back to the
  // path behind them.
  const double s_lo = trailer ? 3.0 : 2.0, s_hi = L - (trailer ? 2.5 : 1.0);
  const double room = 2.0 * rr.half_width + kRoomMargin;
  if (s_hi <= s_lo) return "planned path too short for a box";
  const int want = rng.chance(0.5) ? 1 : (rng.chance(0.7) ? 2 : 3);
  std::vector<Polygon2> boxes;
  for (int k = 0; k < want; ++k) {
    for (int attempt = 0; attempt < 40; ++attempt) {
      const double s = rng.uniform(s_lo, s_hi);
      const int j = static_cast<int>(
          std::lower_bound(travelled.begin(), travelled.end(), s) - travelled.begin());
      const Vec2 p = position(planned, std::min(j, N));
      const double heading = planned.samples()(2, std::min(j, N));
      const Vec2 t(std::cos(heading), std::sin(heading)), n = leftNormal(heading);
      const double a = rng.uniform(0.25, 0.6), b = rng.uniform(0.25, 0.6);
      const Vec2 centre = p + rng.uniform(-0.2, 0.2) * n;
      const Polygon2 candidate = orientedBox(centre, rng.uniform(0.0, M_PI), a, b);
      if (mapClearance(*data, candidate) < kBoxWallMargin) continue;
      bool clear = true;
      for (const Polygon2& fp : start_fp) clear = clear && check::polygonDistance(candidate, fp) >= kBoxEndClearance;
      for (const Polygon2& fp : goal_fp) clear = clear && check::polygonDistance(candidate, fp) >= kBoxEndClearance;
      for (const Polygon2& other : boxes) clear = clear && check::polygonDistance(candidate, other) >= room;
      if (!clear) continue;
      check::World alone;
      alone.polygons = {candidate};
      if (check::pathClearance(robot, alone, planned, 1, 0.01) > 0.0) continue;  // not on the path
      // Room beside it: a strip as wide as the robot plus a margin, along the box's extent
      // on the path (plus 0.2 m each way), free in the map, on the left or on the right.
      double t_lo = std::numeric_limits<double>::infinity(), t_hi = -t_lo, n_lo = t_lo, n_hi = -t_lo;
      for (const Vec2& v : candidate) {
        t_lo = std::min(t_lo, (v - p).dot(t));
        t_hi = std::max(t_hi, (v - p).dot(t));
        n_lo = std::min(n_lo, (v - p).dot(n));
        n_hi = std::max(n_hi, (v - p).dot(n));
      }
      auto strip = [&](double n0, double n1) {
        const auto at = [&](double u, double w) { return Vec2(p + u * t + w * n); };
        Polygon2 s4 = {at(t_lo - 0.2, n0), at(t_hi + 0.2, n0), at(t_hi + 0.2, n1), at(t_lo - 0.2, n1)};
        if (n1 < n0) std::reverse(s4.begin(), s4.end());
        return s4;
      };
      bool roomy = false;
      for (const Polygon2& side : {strip(n_hi, n_hi + room), strip(n_lo - room, n_lo)}) {
        if (mapClearance(*data, side) <= 0.0) continue;
        bool free_of_boxes = true;
        for (const Polygon2& other : boxes) free_of_boxes = free_of_boxes && !check::polygonsIntersect(side, other);
        roomy = roomy || free_of_boxes;
      }
      if (!roomy) continue;
      boxes.push_back(candidate);
      break;
    }
  }
  if (boxes.empty()) return "no room for a box on the path";

  sc.world_obstacles.assign(boxes.begin(), boxes.end());
  sc.sensors[0].frame = 0;
  sc.sensors[0].mount = rr.laser;
  sc.sensors[0].fov = 1.5 * M_PI;
  sc.sensors[0].beams = 181;
  sc.sensors[0].range = 6.0;
  sc.sensors[0].noise = 0.01;
  sc.sensors[0].rate = 10.0;
  // A rear laser on the trailer in half of its cases (the same laser, at the middle of the
  // trailer's rear end, looking back); the other half look forward only. Drawn from the
  // case's seed, not from rng: the start, goal and boxes are those of the forward-only draw.
  if (trailer && hasRearSensor(out.seed)) {
    double rear = 0.0;
    for (const Body& b : rr.bodies)
      if (b.frame == 1)
        for (const Vec2& v : b.polygon) rear = std::min(rear, v.x());
    sim::LaserSettings back = sc.sensors[0];
    back.frame = 1;
    back.mount = Pose2{Vec2(rear, 0.0), M_PI};
    sc.sensors.push_back(back);
  }
  sc.simulation.dt = 0.04;
  sc.simulation.speed = 0.5;
  sc.simulation.timeout = 2.5 * L / sc.simulation.speed + 20.0;
  sc.simulation.seed = static_cast<unsigned>(rng.bits() & 0x7fffffffU);
  if (model == "car") sc.settings.d1 = 0.4;

  out.truth.polygons = boxes;
  out.map = map_name;
  out.map_walls = data->walls;
  out.reference = planned;
  out.obstacles_on_path = static_cast<int>(boxes.size());
  return nullptr;
}

}  // namespace

std::optional<PlanningTask> drawPlanningTask(const std::string& model, const std::string& map_file,
                                             std::uint64_t seed, double min_distance,
                                             double max_distance) {
  const std::shared_ptr<MapData> data = mapData(map_file);
  const RealRobot rr = realRobot(model);
  const KinematicModel& km = *rr.model;
  const check::Robot robot = check::describe(km, rr.bodies);
  const auto comp = components(*data, rr.half_width + 0.05);
  if (comp->eligible.empty()) return std::nullopt;
  const maps::OccupancyMap& m = *data->map;
  Rng rng(seed);
  for (int attempt = 0; attempt < 200; ++attempt) {
    const Vec start = drawPose(rng, *data, comp->eligible, km.n(), rr.open_space);
    if (footprintMapClearance(*data, robot, start) < kStartMargin) continue;
    int col = 0, row = 0;
    m.cellOf(start.head<2>(), col, row);
    const int label = comp->label[static_cast<std::size_t>(row) * m.width() + col];
    if (label < 0) continue;
    const std::vector<int>& same = comp->cells[static_cast<std::size_t>(label)];
    for (int g = 0; g < 50; ++g) {
      const Vec goal = drawPose(rng, *data, same, km.n(), rr.open_space);
      const double d = (goal.head<2>() - start.head<2>()).norm();
      if (d < min_distance || d > max_distance) continue;
      if (footprintMapClearance(*data, robot, goal) < kStartMargin) continue;
      PlanningTask task;
      task.scenario.model = rr.model;
      task.scenario.bodies = rr.bodies;
      task.scenario.map_file = map_file;
      task.scenario.map = data->map;
      task.scenario.unknown_is_occupied = true;
      task.scenario.planner = planning::PlannerSettings();
      task.scenario.planner.turning_radius = planning::defaultTurningRadius(km);
      task.scenario.start = start;
      task.scenario.goal = goal;
      return task;
    }
  }
  return std::nullopt;
}

bool hasRearSensor(std::uint64_t case_seed) {
  return (splitmix(case_seed ^ 0x7265617220736e73ULL) & 1ULL) != 0;
}

std::uint64_t caseSeed(std::uint64_t seed, const std::string& model, int index) {
  std::uint64_t h = splitmix(seed);
  for (const char c : model) h = splitmix(h ^ static_cast<unsigned char>(c));
  return splitmix(h ^ (0x100000000ULL + static_cast<std::uint64_t>(index)));
}

CaseKind caseKind(int index, const GeneratorSettings& settings) {
  if (settings.real_map_every > 0 && index % settings.real_map_every == 0) return CaseKind::RealMap;
  const int every = settings.closed_loop_every;
  return every > 0 && index % every == every - 1 ? CaseKind::ClosedLoop : CaseKind::Deform;
}

GeneratedCase generateCase(const std::string& model, std::uint64_t seed, int index,
                           const GeneratorSettings& settings) {
  if (std::find(campaignModels().begin(), campaignModels().end(), model) ==
      campaignModels().end())
    throw std::invalid_argument("campaign: unknown model \"" + model + "\"");
  GeneratedCase out;
  out.model = model;
  out.index = index;
  out.seed = caseSeed(seed, model, index);
  out.kind = caseKind(index, settings);
  if (out.kind == CaseKind::RealMap && !hasRealRobot(model)) out.kind = CaseKind::Deform;
  std::string map_name, map_file;
  if (out.kind == CaseKind::RealMap) {
    if (settings.maps.empty())
      throw std::invalid_argument("campaign: real-map cases need maps (GeneratorSettings::maps)");
    const std::size_t turn = static_cast<std::size_t>(index / settings.real_map_every);
    map_name = settings.maps[turn % settings.maps.size()];
    map_file = (std::filesystem::path(settings.maps_dir) / map_name).string();
  }
  Rng rng(out.seed);
  // Draws that break a construction rule (a bound, a closure, no obstacle placed) are
  // redrawn from the same stream, so the case stays a function of its seed.
  std::map<std::string, int> rejected;
  // (A case drawn within 50 attempts is the same with more: the limit only turns rare
  // errors of long vehicles into cases.)
  for (int attempt = 0; attempt < 100; ++attempt) {
    GeneratedCase c = out;
    const char* why = out.kind == CaseKind::RealMap
                          ? generateRealMap(model, map_name, map_file, settings.real_map_plan_time,
                                            settings.real_map_plan_iterations, rng, c)
                      : out.kind == CaseKind::ClosedLoop ? generateClosedLoop(model, rng, c)
                                                         : generateDeform(model, rng, c);
    // Its file must read back: the reader refuses samples farther apart than a quarter of
    // the narrowest body (a real-map path is planned on cells that keep it).
    if (!why && out.kind != CaseKind::RealMap && c.scenario.initial_path.sampleCount() > 0 &&
        !io::samplesMotionProblem(*c.scenario.model, c.scenario.bodies,
                                  c.scenario.initial_path.samples())
             .empty())
      why = "samples too far apart for a scenario file";
    if (!why) {
      out = std::move(c);
      out.rejected = rejected;
      break;
    }
    ++rejected[why];
  }
  if (!out.scenario.model) {
    std::string reasons;
    for (const auto& [why, n] : rejected)
      reasons += (reasons.empty() ? "" : ", ") + why + " " + std::to_string(n);
    throw std::runtime_error("campaign: case " + model + " " + std::to_string(index) +
                             " could not be generated (" + reasons + ")");
  }
  out.scenario.name = model + "_" + std::to_string(index);
  out.scenario.source = "campaign";
  return out;
}


std::vector<std::string> findMaps(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw std::invalid_argument("campaign: maps: " + dir + " is not a folder");
  std::vector<std::string> found;
  auto add = [&](const fs::path& folder) {
    for (const auto& entry : fs::directory_iterator(folder, ec))
      if (entry.is_regular_file(ec) && entry.path().extension() == ".yaml")
        found.push_back(fs::relative(entry.path(), dir).generic_string());
  };
  add(dir);
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.is_directory(ec)) add(entry.path());
  std::sort(found.begin(), found.end());
  if (found.empty())
    throw std::invalid_argument("campaign: maps: no map_server YAML file in " + dir +
                                " or its subfolders");
  return found;
}

void preloadMap(const std::string& file) { mapData(file); }

std::shared_ptr<const std::vector<Polygon2>> mapWalls(const std::string& file) {
  return mapData(file)->walls;
}

check::World checkedWorld(const GeneratedCase& generated, const check::Robot& robot,
                          const Mat& q, double cap) {
  check::World world = generated.truth;
  if (!generated.map_walls) return world;
  if (q.cols() == 0 || !q.topRows(2).allFinite()) {  // nothing to crop to: every wall
    world.polygons.insert(world.polygons.end(), generated.map_walls->begin(),
                          generated.map_walls->end());
    return world;
  }
  // The robot's reach from its frame origin: the trailer's frame sits l_r behind it.
  double reach = 0.0;
  for (const check::Footprint& fp : robot.footprints)
    for (const Vec2& v : fp.polygon)
      reach = std::max(reach, v.norm() + (fp.frame == 1 ? robot.l_r : 0.0));
  const double grow = reach + cap + 0.01;
  const check::Box span{q.row(0).minCoeff() - grow, q.row(1).minCoeff() - grow,
                        q.row(0).maxCoeff() + grow, q.row(1).maxCoeff() + grow};
  for (const Polygon2& wall : *generated.map_walls)
    if (check::boundingBox(wall).gap(span) <= 0.0) world.polygons.push_back(wall);
  return world;
}

const std::vector<std::string>& realMapModels() {
  static const std::vector<std::string> models{"unicycle", "trailer", "car"};
  return models;
}

const std::vector<std::string>& campaignModels() {
  // The registry's models, in its order, that the generator draws robots for.
  static const std::vector<std::string> models = [] {
    std::vector<std::string> out;
    for (const ModelDescription& d : builtInModels())
      if (robotDrawer(d.name)) out.push_back(d.name);
    for (const char* articulated : {"car_trailer", "two_trailers"}) out.push_back(articulated);
    return out;
  }();
  return models;
}

}  // namespace pathdeform::campaign
