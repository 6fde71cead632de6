// Random campaign scenarios, feasible by construction (docs/reliability.md lists every range).

#include "pathdeform/campaign/generator.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

namespace pathdeform::campaign {

std::string to_string(CaseKind kind) {
  return kind == CaseKind::Deform ? "deform" : "closed_loop";
}

const std::vector<std::string>& campaignModels() {
  static const std::vector<std::string> models = {"unicycle", "trailer", "car"};
  return models;
}

namespace {

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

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

RobotDraw drawRobot(const std::string& model, Rng& rng) {
  RobotDraw r;
  if (model == "unicycle") {
    const double L = rng.uniform(0.5, 1.0), W = rng.uniform(0.4, 0.7), c = rng.uniform(-0.1, 0.1);
    r.model = std::make_shared<Unicycle>();
    r.bodies = {Body(0, chamferedBox(rng, c - L / 2, -W / 2, c + L / 2, W / 2))};
    r.half_width = W / 2;
    r.front = c + L / 2;
  } else if (model == "trailer") {
    const double l_r = rng.uniform(0.5, 0.8), l_t = rng.uniform(0.7, 1.1);
    const double hitch = rng.uniform(1.05, 1.25);
    const double L = rng.uniform(0.6, 0.9), W = rng.uniform(0.5, 0.7);
    const double front_gap = rng.uniform(0.15, 0.3), overhang = rng.uniform(0.2, 0.45);
    const double TW = rng.uniform(0.5, 0.8);
    r.model = std::make_shared<Trailer>(l_r, l_t, hitch);
    r.bodies = {Body(0, chamferedBox(rng, -L / 2, -W / 2, L / 2, W / 2)),
                Body(1, chamferedBox(rng, -(l_t + overhang), -TW / 2, -front_gap, TW / 2))};
    r.half_width = std::max(W, TW) / 2;
    r.front = L / 2;
    r.rear = -(l_t + overhang);
  } else if (model == "car") {
    const double wheelbase = rng.uniform(0.28, 0.42), steering = rng.uniform(0.35, 0.5);
    const double rear = rng.uniform(0.08, 0.15), ahead = rng.uniform(0.08, 0.15);
    const double W = rng.uniform(0.25, 0.36);
    r.model = std::make_shared<Car>(wheelbase, steering);
    r.bodies = {Body(0, chamferedBox(rng, -rear, -W / 2, wheelbase + ahead, W / 2))};
    r.half_width = W / 2;
    r.front = wheelbase + ahead;
  } else {
    throw std::invalid_argument("campaign: unknown model \"" + model +
                                "\" (expected unicycle, trailer or car)");
  }
  return r;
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
  if (model == "car") {
    const double dir = rng.chance(0.3) ? -1.0 : 1.0;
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
  } else if (r < 0.35) {  // reversal
    const double turn = model == "trailer" ? rng.uniform(-0.2, 0.2) : rng.uniform(-0.8, 0.8);
    add(plan, -1.0, turn, rng.uniform(0.5, 1.5));
  } else if (r < 0.55) {
    add(plan, 1.0, 0.0, rng.uniform(0.5, 2.0));
  } else {
    const double turn = rng.sign() * (model == "trailer" ? rng.uniform(0.2, 0.6)
                                                          : rng.uniform(0.2, 1.0));
    add(plan, 1.0, turn, rng.uniform(0.5, 2.0));
  }
}

Plan drawPlan(const std::string& model, const KinematicModel& m, Rng& rng, double window) {
  Plan plan;
  const int lead_in = rng.integer(0, 2), lead_out = rng.integer(0, 2);
  for (int i = 0; i < lead_in; ++i) randomPiece(model, m, rng, plan);
  // The car reverses on its main segment too; the trailer only through a reversed path.
  const double u1 = (model != "trailer" && rng.chance(0.2)) ? -1.0 : 1.0;
  const double u2 = model == "car" ? 0.0 : rng.uniform(-0.3, 0.3);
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
  } else if (model == "trailer") {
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
  for (int i = 0; i < 3; ++i)  // no cusp inside the bump, no crawling
    if ((base.x() + c[2 * i]) * base.x() < 0.3) return false;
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
  s.d1 = model == "car" ? rng.uniform(0.3, 0.6) : rng.uniform(0.4, 0.8);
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
  const double step = rng.uniform(0.03, 0.05);
  const double margin = settings.clearance + kMarginSlack;

  // The window of the bump and its strength (turning rate, or steering for the car).
  const double W = model == "car"       ? rng.uniform(3.0, 5.0)
                   : model == "trailer" ? rng.uniform(3.5, 6.0)
                                        : rng.uniform(2.5, 4.5);
  // The bump pattern spans W (the trailer's two thirds of W, the rest lets its hitch angle
  // settle); the heading swings by about 4 a / span: at most 0.7 rad.
  const double span = model == "trailer" ? 2.0 * W / 3.0 : W;
  const double amplitude = std::min(model == "car" ? rng.uniform(0.2, 0.5) : rng.uniform(0.3, 0.8),
                                    0.7 * span / 4.0);
  double strength;
  if (model == "car") {
    const auto* car = static_cast<const Car*>(&m);
    strength = std::min(0.8 * car->maxSteering(),
                        std::atan(20.0 * amplitude * car->wheelbase() / (W * W)));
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
  if (bump < (model == "car" ? 0.12 : 0.18)) return "bump too small";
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
      const Polygon2& fp = fps[static_cast<std::size_t>(rng.integer(0, static_cast<int>(fps.size()) - 1))];
      const Obstacle o = randomObstacle(rng, pointInFootprint(rng, fp), 0.4);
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
  const bool trailer = model == "trailer";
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
  if (model == "car") sc.settings.d1 = 0.4;

  out.truth.polygons = sc.polygons;
  out.truth.polygons.insert(out.truth.polygons.end(), sc.world_obstacles.begin(),
                            sc.world_obstacles.end());
  out.reference = planned;
  out.obstacles_on_path = placed;
  return placed > 0 ? nullptr : "no room for an obstacle";
}

}  // namespace

std::uint64_t caseSeed(std::uint64_t seed, const std::string& model, int index) {
  std::uint64_t h = splitmix(seed);
  for (const char c : model) h = splitmix(h ^ static_cast<unsigned char>(c));
  return splitmix(h ^ (0x100000000ULL + static_cast<std::uint64_t>(index)));
}

CaseKind caseKind(int index, const GeneratorSettings& settings) {
  const int every = settings.closed_loop_every;
  return every > 0 && index % every == every - 1 ? CaseKind::ClosedLoop : CaseKind::Deform;
}

GeneratedCase generateCase(const std::string& model, std::uint64_t seed, int index,
                           const GeneratorSettings& settings) {
  if (std::find(campaignModels().begin(), campaignModels().end(), model) ==
      campaignModels().end())
    throw std::invalid_argument("campaign: unknown model \"" + model +
                                "\" (expected unicycle, trailer or car)");
  GeneratedCase out;
  out.model = model;
  out.index = index;
  out.seed = caseSeed(seed, model, index);
  out.kind = caseKind(index, settings);
  const bool closed = out.kind == CaseKind::ClosedLoop;
  Rng rng(out.seed);
  // Draws that break a construction rule (a bound, a closure, no obstacle placed) are
  // redrawn from the same stream, so the case stays a function of its seed.
  std::map<std::string, int> rejected;
  for (int attempt = 0; attempt < 50; ++attempt) {
    GeneratedCase c = out;
    const char* why = closed ? generateClosedLoop(model, rng, c) : generateDeform(model, rng, c);
    if (!why) {
      out = std::move(c);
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

}  // namespace pathdeform::campaign
