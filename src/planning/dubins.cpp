#include "dubins.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

namespace pathdeform::planning {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * kPi;
/// Turns within this of a full turn [rad] are no turn: the curve differs by ~1e-12 r.
constexpr double kFullTurnSnap = 1e-12;
/// A straight shorter than this [r] is no straight (LSL, RSR: the circles coincide).
constexpr double kNoStraight = 1e-12;
/// Squared straight lengths down to -kDiscriminant [r^2] are rounding: the straight is 0
/// (LSR, RSL: the circles touch; missing by at most kDiscriminant / 4 r).
constexpr double kDiscriminant = 1e-10;
/// cos of the middle arc's opening up to this beyond [-1, 1] is rounding (RLR, LRL).
constexpr double kCosine = 1e-11;
/// A word is used only if it ends this close to the target [r, rad].
constexpr double kEndTolerance = 1e-10;

using L = DubinsTurn;

/// a modulo 2 pi in [0, 2 pi), with near-full turns snapped to 0.
double mod2pi(double a) {
  double r = std::fmod(a, kTwoPi);
  if (r < 0.0) r += kTwoPi;
  if (!(r < kTwoPi - kFullTurnSnap)) r = 0.0;
  return r;
}

/// The pose after `s` (units of the radius) along one segment from `p`.
SE2Pose advance(const SE2Pose& p, DubinsTurn type, double radius, double s) {
  switch (type) {
    case DubinsTurn::Left:
      return {p.x + radius * (std::sin(p.theta + s) - std::sin(p.theta)),
              p.y + radius * (std::cos(p.theta) - std::cos(p.theta + s)), p.theta + s};
    case DubinsTurn::Right:
      return {p.x + radius * (std::sin(p.theta) - std::sin(p.theta - s)),
              p.y + radius * (std::cos(p.theta - s) - std::cos(p.theta)), p.theta - s};
    case DubinsTurn::Straight:
      break;
  }
  return {p.x + radius * s * std::cos(p.theta), p.y + radius * s * std::sin(p.theta), p.theta};
}

DubinsWord makeWord(DubinsTurn a, DubinsTurn b, DubinsTurn c, double t, double p, double q) {
  DubinsWord w;
  w.types = {a, b, c};
  w.lengths = {t, p, q};
  return w;
}

/// The normalised problem: from (0, 0, alpha) to (d, 0, beta), radius 1. The straight's
/// heading (CSC) or the middle circle's place (CCC) follow from the circles' centres.
struct Normalised {
  double d, alpha, beta, sa, ca, sb, cb;
};

// Left / right circle of a pose (x, y, th): centre (x - sin th, y + cos th) / (x + sin th,
// y - cos th). CSC: the straight is the outer (LSL, RSR) or inner (LSR, RSL) common tangent.

std::optional<DubinsWord> lsl(const Normalised& n) {
  const double vx = n.d + n.sa - n.sb, vy = n.cb - n.ca;  // centre to centre
  const double p = std::hypot(vx, vy);
  const double heading = p < kNoStraight ? n.alpha : std::atan2(vy, vx);
  return makeWord(L::Left, L::Straight, L::Left, mod2pi(heading - n.alpha), p < kNoStraight ? 0 : p,
                  mod2pi(n.beta - heading));
}

std::optional<DubinsWord> rsr(const Normalised& n) {
  const double vx = n.d - n.sa + n.sb, vy = n.ca - n.cb;
  const double p = std::hypot(vx, vy);
  const double heading = p < kNoStraight ? n.alpha : std::atan2(vy, vx);
  return makeWord(L::Right, L::Straight, L::Right, mod2pi(n.alpha - heading),
                  p < kNoStraight ? 0 : p, mod2pi(heading - n.beta));
}

std::optional<DubinsWord> lsr(const Normalised& n) {
  // Centre to centre = the straight (p, 0) and the two radii (0, -2), turned by the heading.
  const double vx = n.d + n.sa + n.sb, vy = -n.ca - n.cb;
  const double p2 = vx * vx + vy * vy - 4.0;
  if (p2 < -kDiscriminant) return std::nullopt;
  const double p = std::sqrt(std::max(p2, 0.0));
  const double heading = std::atan2(vy, vx) - std::atan2(-2.0, p);
  return makeWord(L::Left, L::Straight, L::Right, mod2pi(heading - n.alpha), p,
                  mod2pi(heading - n.beta));
}

std::optional<DubinsWord> rsl(const Normalised& n) {
  const double vx = n.d - n.sa - n.sb, vy = n.ca + n.cb;
  const double p2 = vx * vx + vy * vy - 4.0;
  if (p2 < -kDiscriminant) return std::nullopt;
  const double p = std::sqrt(std::max(p2, 0.0));
  const double heading = std::atan2(vy, vx) - std::atan2(2.0, p);
  return makeWord(L::Right, L::Straight, L::Left, mod2pi(n.alpha - heading), p,
                  mod2pi(n.beta - heading));
}

// CCC: the middle circle touches both outer circles (centres D <= 4 apart); its arc opens
// 2 pi - gamma, with cos gamma = 1 - D^2 / 8 from the triangle of sides 2, 2, D.

std::optional<DubinsWord> rlr(const Normalised& n) {
  const double vx = n.d - n.sa + n.sb, vy = n.ca - n.cb;
  const double c = 1.0 - (vx * vx + vy * vy) / 8.0;
  if (!(c >= -1.0 - kCosine)) return std::nullopt;
  const double p = kTwoPi - std::acos(std::clamp(c, -1.0, 1.0));
  const double t = mod2pi(n.alpha - std::atan2(vy, vx) + p / 2.0);
  return makeWord(L::Right, L::Left, L::Right, t, p, mod2pi(n.alpha - n.beta - t + p));
}

std::optional<DubinsWord> lrl(const Normalised& n) {
  const double vx = n.d + n.sa - n.sb, vy = n.cb - n.ca;
  const double c = 1.0 - (vx * vx + vy * vy) / 8.0;
  if (!(c >= -1.0 - kCosine)) return std::nullopt;
  const double p = kTwoPi - std::acos(std::clamp(c, -1.0, 1.0));
  const double t = mod2pi(std::atan2(vy, vx) - n.alpha + p / 2.0);
  return makeWord(L::Left, L::Right, L::Left, t, p, mod2pi(n.beta - n.alpha - t + p));
}

/// How far the word ends from (d, 0, beta), starting at (0, 0, alpha) [r, rad].
double endError(const Normalised& n, const DubinsWord& w) {
  SE2Pose p{0.0, 0.0, n.alpha};
  for (int i = 0; i < 3; ++i) p = advance(p, w.types[i], 1.0, w.lengths[i]);
  return std::max(std::hypot(p.x - n.d, p.y), std::abs(std::remainder(p.theta - n.beta, kTwoPi)));
}

}  // namespace

DubinsWord shortestDubinsWord(const SE2Pose& from, const SE2Pose& to, double radius) {
  const double dx = (to.x - from.x) / radius, dy = (to.y - from.y) / radius;
  const double d = std::hypot(dx, dy);
  const double phi = d > 0.0 ? std::atan2(dy, dx) : 0.0;
  Normalised n{d, mod2pi(from.theta - phi), mod2pi(to.theta - phi), 0, 0, 0, 0};
  n.sa = std::sin(n.alpha);
  n.ca = std::cos(n.alpha);
  n.sb = std::sin(n.beta);
  n.cb = std::cos(n.beta);
  if (d < kEndTolerance && std::abs(std::remainder(n.alpha - n.beta, kTwoPi)) < kEndTolerance)
    return DubinsWord{};  // the same pose

  DubinsWord best;
  double best_length = std::numeric_limits<double>::infinity();
  // Fallback, never expected: the word that ends closest.
  DubinsWord closest;
  double closest_error = std::numeric_limits<double>::infinity();
  for (auto candidate : {lsl(n), rsr(n), lsr(n), rsl(n), rlr(n), lrl(n)}) {
    if (!candidate) continue;
    const double length = candidate->length();
    const double error = endError(n, *candidate);
    if (!std::isfinite(length) || !std::isfinite(error)) continue;
    if (error < closest_error) {
      closest_error = error;
      closest = *candidate;
    }
    if (error < kEndTolerance && length < best_length) {
      best_length = length;
      best = *candidate;
    }
  }
  return std::isfinite(best_length) ? best : closest;
}

SE2Pose dubinsPoseAt(const SE2Pose& from, const DubinsWord& word, double radius, double s) {
  SE2Pose p = from;
  double left = std::max(s, 0.0);
  for (int i = 0; i < 3 && left > 0.0; ++i) {
    const double step = std::min(left, word.lengths[i]);
    p = advance(p, word.types[i], radius, step);
    left -= step;
  }
  return p;
}

// ---------------------------------------------------------------------------------------

DubinsSpace::DubinsSpace(double turning_radius) : radius_(turning_radius) {}

namespace {
SE2Pose poseOf(const ompl::base::State* state) {
  const auto* s = state->as<ompl::base::SE2StateSpace::StateType>();
  return {s->getX(), s->getY(), s->getYaw()};
}
}  // namespace

DubinsWord DubinsSpace::word(const ompl::base::State* from, const ompl::base::State* to) const {
  return shortestDubinsWord(poseOf(from), poseOf(to), radius_);
}

double DubinsSpace::distance(const ompl::base::State* state1,
                             const ompl::base::State* state2) const {
  return radius_ * word(state1, state2).length();
}

void DubinsSpace::interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                              ompl::base::State* state) const {
  if (t >= 1.0) {
    copyState(state, to);
    return;
  }
  const DubinsWord w = word(from, to);
  const SE2Pose p = dubinsPoseAt(poseOf(from), w, radius_, std::max(t, 0.0) * w.length());
  auto* s = state->as<StateType>();
  s->setXY(p.x, p.y);
  s->setYaw(p.theta);
  getSubspace(1)->enforceBounds(s->as<ompl::base::SO2StateSpace::StateType>(1));
}

void DubinsSpace::sanityChecks() const {
  // Dubins lengths are no metric: not symmetric, no triangle inequality, not bounded by the
  // extent, and interpolation follows a word rather than the SE2 straight line.
  const double zero = std::numeric_limits<double>::epsilon();
  const double eps = std::numeric_limits<float>::epsilon();
  const auto flags =
      ~static_cast<unsigned int>(STATESPACE_INTERPOLATION | STATESPACE_TRIANGLE_INEQUALITY |
                                 STATESPACE_DISTANCE_BOUND | STATESPACE_DISTANCE_SYMMETRIC);
  ompl::base::StateSpace::sanityChecks(zero, eps, flags);
}

}  // namespace pathdeform::planning
