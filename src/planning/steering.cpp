#include "steering.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace pathdeform::planning {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kHalfPi = 0.5 * kPi;
/// Rounding allowed in the sign conditions of the Reeds-Shepp formulas [units of the radius].
constexpr double kSignTolerance = 1e-10;
/// A word ends at the target to this, relative to radius + distance [m] and in heading [rad].
constexpr double kEndTolerance = 1e-9;
/// Pieces shorter than this [units of the radius, rad] are dropped.
constexpr double kEmptyPiece = 1e-12;

/// a modulo 2 pi in [-pi, pi].
double mod2pi(double a) { return std::remainder(a, 2.0 * kPi); }

void polar(double x, double y, double& r, double& theta) {
  r = std::hypot(x, y);
  theta = std::atan2(y, x);
}

enum class Turn : char { L, S, R };

/// A Reeds-Shepp word in the normalised problem (radius 1, from (0, 0, 0)): up to 5 segments,
/// each a turn type and a signed length (an arc of length l turns the heading by l rad).
struct Word {
  std::array<Turn, 5> types{};
  std::array<double, 5> lengths{};
  int size = 0;
};

Word word(std::initializer_list<Turn> types, std::initializer_list<double> lengths) {
  Word w;
  for (Turn t : types) w.types[w.size++] = t;
  int i = 0;
  for (double l : lengths) w.lengths[i++] = l;
  return w;
}

// The base words of Reeds & Shepp (1990), section 8, to (x, y, phi) with radius 1. Each
// returns false when its sign conditions fail; the variants below cover the other signs.
// Notation: p / m = driven forwards / backwards, u the middle length.

// (8.1) L+ S+ L+: the straight joins the two left circles, centres (0, 1) and
// (x - sin phi, y + cos phi).
bool lpSpLp(double x, double y, double phi, Word& w) {
  double u, t;
  polar(x - std::sin(phi), y - 1.0 + std::cos(phi), u, t);
  if (t < -kSignTolerance) return false;
  const double v = mod2pi(phi - t);
  if (v < -kSignTolerance) return false;
  w = word({Turn::L, Turn::S, Turn::L}, {t, u, v});
  return true;
}

// (8.2) L+ S+ R+: the inner tangent of the left circle at the start and the right one at the
// end, centres 2 apart along the normal of the straight.
bool lpSpRp(double x, double y, double phi, Word& w) {
  double u1, t1;
  polar(x + std::sin(phi), y - 1.0 - std::cos(phi), u1, t1);
  const double u1sq = u1 * u1;
  if (u1sq < 4.0) return false;
  const double u = std::sqrt(u1sq - 4.0);
  const double t = mod2pi(t1 + std::atan2(2.0, u));
  const double v = mod2pi(t - phi);
  if (t < -kSignTolerance || v < -kSignTolerance) return false;
  w = word({Turn::L, Turn::S, Turn::R}, {t, u, v});
  return true;
}

// (8.3) L+ R- L: three circles of radius 1, the middle one touching both outer ones.
bool lpRmL(double x, double y, double phi, Word& w) {
  double u1, theta;
  polar(x - std::sin(phi), y - 1.0 + std::cos(phi), u1, theta);
  if (u1 > 4.0) return false;
  const double u = -2.0 * std::asin(0.25 * u1);
  const double t = mod2pi(theta + 0.5 * u + kPi);
  const double v = mod2pi(phi - t + u);
  if (t < -kSignTolerance || u > kSignTolerance) return false;
  w = word({Turn::L, Turn::R, Turn::L}, {t, u, v});
  return true;
}

/// The first and last arc lengths of the CCCC words, given the middle ones u, v (section 8).
void tauOmega(double u, double v, double xi, double eta, double phi, double& tau, double& omega) {
  const double delta = mod2pi(u - v);
  const double A = std::sin(u) - std::sin(delta);
  const double B = std::cos(u) - std::cos(delta) - 1.0;
  const double t1 = std::atan2(eta * A - xi * B, xi * A + eta * B);
  const double t2 = 2.0 * (std::cos(delta) - std::cos(v) - std::cos(u)) + 3.0;
  tau = t2 < 0.0 ? mod2pi(t1 + kPi) : mod2pi(t1);
  omega = mod2pi(tau - u + v - phi);
}

// (8.7) L+ R+ L- R-: two middle arcs of equal length u.
bool lpRupLumRm(double x, double y, double phi, Word& w) {
  const double xi = x + std::sin(phi), eta = y - 1.0 - std::cos(phi);
  const double rho = 0.25 * (2.0 + std::hypot(xi, eta));
  if (rho > 1.0) return false;
  const double u = std::acos(rho);
  double t, v;
  tauOmega(u, -u, xi, eta, phi, t, v);
  if (t < -kSignTolerance || v > kSignTolerance) return false;
  w = word({Turn::L, Turn::R, Turn::L, Turn::R}, {t, u, -u, v});
  return true;
}

// (8.8) L+ R- L- R+.
bool lpRumLumRp(double x, double y, double phi, Word& w) {
  const double xi = x + std::sin(phi), eta = y - 1.0 - std::cos(phi);
  const double rho = (20.0 - xi * xi - eta * eta) / 16.0;
  if (rho < 0.0 || rho > 1.0) return false;
  const double u = -std::acos(rho);
  if (u < -kHalfPi) return false;
  double t, v;
  tauOmega(u, u, xi, eta, phi, t, v);
  if (t < -kSignTolerance || v < -kSignTolerance) return false;
  w = word({Turn::L, Turn::R, Turn::L, Turn::R}, {t, u, u, v});
  return true;
}

// (8.9) L+ R-(pi/2) S- L-: (xi, eta) joins the centres of the two left circles.
bool lpRmSmLm(double x, double y, double phi, Word& w) {
  const double xi = x - std::sin(phi), eta = y - 1.0 + std::cos(phi);
  double rho, theta;
  polar(xi, eta, rho, theta);
  if (rho < 2.0) return false;
  const double r = std::sqrt(rho * rho - 4.0);
  const double u = 2.0 - r;
  const double t = mod2pi(theta + std::atan2(r, -2.0));
  const double v = mod2pi(phi - kHalfPi - t);
  if (t < -kSignTolerance || u > kSignTolerance || v > kSignTolerance) return false;
  w = word({Turn::L, Turn::R, Turn::S, Turn::L}, {t, -kHalfPi, u, v});
  return true;
}

// (8.10) L+ R-(pi/2) S- R-.
bool lpRmSmRm(double x, double y, double phi, Word& w) {
  const double xi = x + std::sin(phi), eta = y - 1.0 - std::cos(phi);
  double rho, theta;
  polar(-eta, xi, rho, theta);
  if (rho < 2.0) return false;
  const double t = theta;
  const double u = 2.0 - rho;
  const double v = mod2pi(t + kHalfPi - phi);
  if (t < -kSignTolerance || u > kSignTolerance || v > kSignTolerance) return false;
  w = word({Turn::L, Turn::R, Turn::S, Turn::R}, {t, -kHalfPi, u, v});
  return true;
}

// (8.11) L+ R-(pi/2) S- L-(pi/2) R+.
bool lpRmSLmRp(double x, double y, double phi, Word& w) {
  const double xi = x + std::sin(phi), eta = y - 1.0 - std::cos(phi);
  const double rho = std::hypot(xi, eta);
  if (rho < 2.0) return false;
  const double u = 4.0 - std::sqrt(rho * rho - 4.0);
  if (u > kSignTolerance) return false;
  const double t = mod2pi(std::atan2((4.0 - u) * xi - 2.0 * eta, -2.0 * xi + (u - 4.0) * eta));
  const double v = mod2pi(t - phi);
  if (t < -kSignTolerance || v < -kSignTolerance) return false;
  w = word({Turn::L, Turn::R, Turn::S, Turn::L, Turn::R}, {t, -kHalfPi, u, -kHalfPi, v});
  return true;
}

using BaseWord = bool (*)(double, double, double, Word&);

/// A base word and its variants: time-flipped ((-x, y, -phi), lengths negated), reflected
/// ((x, -y, -phi), L and R swapped) and both; with `backward` also the word to the target
/// seen from its end ((x cos phi + y sin phi, x sin phi - y cos phi, phi), segments in
/// reverse order) and its three variants.
void addVariants(BaseWord base, bool backward, double x, double y, double phi,
                 std::vector<Word>& out) {
  for (int reverse_order = 0; reverse_order <= (backward ? 1 : 0); ++reverse_order) {
    const double bx = reverse_order ? x * std::cos(phi) + y * std::sin(phi) : x;
    const double by = reverse_order ? x * std::sin(phi) - y * std::cos(phi) : y;
    for (int flip = 0; flip <= 1; ++flip)
      for (int reflect = 0; reflect <= 1; ++reflect) {
        Word w;
        if (!base(flip ? -bx : bx, reflect ? -by : by, (flip != reflect) ? -phi : phi, w)) continue;
        for (int i = 0; i < w.size; ++i) {
          if (flip) w.lengths[i] = -w.lengths[i];
          if (reflect && w.types[i] != Turn::S)
            w.types[i] = w.types[i] == Turn::L ? Turn::R : Turn::L;
        }
        if (reverse_order) {
          std::reverse(w.types.begin(), w.types.begin() + w.size);
          std::reverse(w.lengths.begin(), w.lengths.begin() + w.size);
        }
        out.push_back(w);
      }
  }
}

bool endsAt(const SE2Pose& from, const Curve& curve, const SE2Pose& to, double scale) {
  const SE2Pose end = endOf(from, curve);
  return std::hypot(end.x - to.x, end.y - to.y) <= kEndTolerance * scale &&
         std::abs(mod2pi(end.theta - to.theta)) <= kEndTolerance;
}

}  // namespace

SE2Pose advance(const SE2Pose& p, const Piece& piece, double f) {
  const double s = f * piece.length;
  SE2Pose q = p;
  if (piece.kappa == 0.0 || s == 0.0) {
    q.x += s * std::cos(p.theta);
    q.y += s * std::sin(p.theta);
  } else {
    const double dtheta = s * piece.kappa;
    q.x += (std::sin(p.theta + dtheta) - std::sin(p.theta)) / piece.kappa;
    q.y += (std::cos(p.theta) - std::cos(p.theta + dtheta)) / piece.kappa;
    q.theta += dtheta;
  }
  q.theta += f * piece.turn;
  return q;
}

SE2Pose endOf(const SE2Pose& start, const Curve& curve) {
  SE2Pose p = start;
  for (const Piece& piece : curve) p = advance(p, piece);
  return p;
}

double sweep(const Piece& piece, double reach) {
  return std::abs(piece.length) * (1.0 + reach * std::abs(piece.kappa)) +
         reach * std::abs(piece.turn);
}

double sweep(const Curve& curve, double reach) {
  double total = 0.0;
  for (const Piece& piece : curve) total += sweep(piece, reach);
  return total;
}

double cost(const Curve& curve, double reverse_penalty) {
  double total = 0.0;
  for (const Piece& piece : curve)
    total += piece.length >= 0.0 ? piece.length : -reverse_penalty * piece.length;
  return total;
}

double turning(const Curve& curve) {
  double total = 0.0;
  for (const Piece& piece : curve) total += std::abs(piece.headingChange());
  return total;
}

std::vector<Curve> reedsSheppCurves(const SE2Pose& from, const SE2Pose& to, double radius) {
  const double dx = to.x - from.x, dy = to.y - from.y;
  const double c = std::cos(from.theta), s = std::sin(from.theta);
  const double x = (c * dx + s * dy) / radius, y = (-s * dx + c * dy) / radius;
  const double phi = mod2pi(to.theta - from.theta);
  std::vector<Word> words;
  words.reserve(48);
  addVariants(lpSpLp, false, x, y, phi, words);  // CSC
  addVariants(lpSpRp, false, x, y, phi, words);
  addVariants(lpRmL, true, x, y, phi, words);        // CCC
  addVariants(lpRupLumRm, false, x, y, phi, words);  // CCCC
  addVariants(lpRumLumRp, false, x, y, phi, words);
  addVariants(lpRmSmLm, true, x, y, phi, words);  // CCSC
  addVariants(lpRmSmRm, true, x, y, phi, words);
  addVariants(lpRmSLmRp, false, x, y, phi, words);  // CCSCC

  std::vector<Curve> curves;
  curves.reserve(words.size());
  const double scale = radius + std::hypot(dx, dy);
  for (const Word& w : words) {
    Curve curve;
    bool finite = true;
    for (int i = 0; i < w.size; ++i) {
      finite = finite && std::isfinite(w.lengths[i]);
      if (!(std::abs(w.lengths[i]) > kEmptyPiece)) continue;
      const double kappa = w.types[i] == Turn::L   ? 1.0 / radius
                           : w.types[i] == Turn::R ? -1.0 / radius
                                                   : 0.0;
      curve.push_back({w.lengths[i] * radius, kappa, 0.0});
    }
    if (finite && endsAt(from, curve, to, scale)) curves.push_back(std::move(curve));
  }
  return curves;
}

Curve dubinsForward(const SE2Pose& from, const SE2Pose& to, double radius) {
  const DubinsWord w = shortestDubinsWord(from, to, radius);
  Curve curve;
  for (int i = 0; i < 3; ++i) {
    if (!(w.lengths[i] > kEmptyPiece)) continue;
    const double kappa = w.types[i] == DubinsTurn::Left    ? 1.0 / radius
                         : w.types[i] == DubinsTurn::Right ? -1.0 / radius
                                                           : 0.0;
    curve.push_back({w.lengths[i] * radius, kappa, 0.0});
  }
  return curve;
}

Curve dubinsBackward(const SE2Pose& from, const SE2Pose& to, double radius) {
  // Played backward, a piece keeps its curvature and negates its length.
  Curve curve = dubinsForward(to, from, radius);
  std::reverse(curve.begin(), curve.end());
  for (Piece& piece : curve) piece.length = -piece.length;
  return curve;
}

Curve turnDriveTurn(const SE2Pose& from, const SE2Pose& to, bool backward) {
  const double dx = to.x - from.x, dy = to.y - from.y;
  const double d = std::hypot(dx, dy);
  Curve curve;
  if (!(d > 1e-12)) {
    const double turn = mod2pi(to.theta - from.theta);
    if (turn != 0.0) curve.push_back({0.0, 0.0, turn});
    return curve;
  }
  const double heading = std::atan2(dy, dx) + (backward ? kPi : 0.0);
  const double first = mod2pi(heading - from.theta);
  const double last = mod2pi(to.theta - (from.theta + first));
  if (first != 0.0) curve.push_back({0.0, 0.0, first});
  curve.push_back({backward ? -d : d, 0.0, 0.0});
  if (last != 0.0) curve.push_back({0.0, 0.0, last});
  return curve;
}

Curve leastTurningTurnDriveTurn(const SE2Pose& from, const SE2Pose& to) {
  Curve forward = turnDriveTurn(from, to, false);
  Curve backward = turnDriveTurn(from, to, true);
  return turning(backward) < turning(forward) ? backward : forward;
}

SE2Pose poseAtSweep(const SE2Pose& start, const Curve& curve, double reach, double t) {
  if (t >= 1.0) return endOf(start, curve);
  double left = std::max(t, 0.0) * sweep(curve, reach);
  SE2Pose p = start;
  for (const Piece& piece : curve) {
    const double w = sweep(piece, reach);
    if (left < w) return advance(p, piece, left / w);
    p = advance(p, piece);
    left -= w;
  }
  return p;
}

// ---------------------------------------------------------------------------------------

namespace {
SE2Pose poseOf(const ompl::base::State* state) {
  const auto* s = state->as<ompl::base::SE2StateSpace::StateType>();
  return {s->getX(), s->getY(), s->getYaw()};
}
}  // namespace

TurnDriveTurnSpace::TurnDriveTurnSpace(bool reverse, double turn_weight)
    : reverse_(reverse), weight_(turn_weight) {}

Curve TurnDriveTurnSpace::curve(const ompl::base::State* from, const ompl::base::State* to) const {
  return reverse_ ? leastTurningTurnDriveTurn(poseOf(from), poseOf(to))
                  : turnDriveTurn(poseOf(from), poseOf(to), false);
}

double TurnDriveTurnSpace::distance(const ompl::base::State* state1,
                                    const ompl::base::State* state2) const {
  return sweep(curve(state1, state2), weight_);
}

void TurnDriveTurnSpace::interpolate(const ompl::base::State* from, const ompl::base::State* to,
                                     double t, ompl::base::State* state) const {
  if (t >= 1.0) {
    copyState(state, to);
    return;
  }
  const SE2Pose p = poseAtSweep(poseOf(from), curve(from, to), weight_, t);
  auto* s = state->as<StateType>();
  s->setXY(p.x, p.y);
  s->setYaw(p.theta);
  getSubspace(1)->enforceBounds(s->as<ompl::base::SO2StateSpace::StateType>(1));
}

void TurnDriveTurnSpace::sanityChecks() const {
  // Like the Dubins space: no metric, interpolation along a curve, not the SE(2) line.
  const double zero = std::numeric_limits<double>::epsilon();
  const double eps = std::numeric_limits<float>::epsilon();
  unsigned int skip =
      STATESPACE_INTERPOLATION | STATESPACE_TRIANGLE_INEQUALITY | STATESPACE_DISTANCE_BOUND;
  if (!reverse_) skip |= STATESPACE_DISTANCE_SYMMETRIC;
  ompl::base::StateSpace::sanityChecks(zero, eps, ~skip);
}

}  // namespace pathdeform::planning
