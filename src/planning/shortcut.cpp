#include "shortcut.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace pathdeform::planning {

namespace {

using Clock = std::chrono::steady_clock;

/// A replacement must save at least this much cost [m]: rounding never counts as a gain.
constexpr double kMinGain = 1e-6;
/// Candidate curves tested for collisions per part, cheapest first: a part whose cheapest
/// curves collide is rarely saved by a dearer one, and every test costs up to a check per
/// centimetre of body motion.
constexpr int kTriesPerPart = 3;
/// The deadline is read every this many pose tests.
constexpr int kClockInterval = 64;

/// A point of a route: inside piece `piece` at fraction `fraction` in [0, 1].
struct Cut {
  std::size_t piece = 0;
  double fraction = 0.0;
};

Piece scaled(const Piece& piece, double f) {
  return {f * piece.length, piece.kappa, f * piece.turn};
}

/// The part of `pieces` between two cuts (a before b).
Curve between(const Curve& pieces, const Cut& a, const Cut& b) {
  Curve part;
  if (a.piece == b.piece) {
    if (b.fraction > a.fraction) part.push_back(scaled(pieces[a.piece], b.fraction - a.fraction));
    return part;
  }
  if (a.fraction < 1.0) part.push_back(scaled(pieces[a.piece], 1.0 - a.fraction));
  for (std::size_t i = a.piece + 1; i < b.piece; ++i) part.push_back(pieces[i]);
  if (b.piece < pieces.size() && b.fraction > 0.0)
    part.push_back(scaled(pieces[b.piece], b.fraction));
  return part;
}

/// pieces before a, then `middle`, then pieces after b.
Curve spliced(const Curve& pieces, const Cut& a, const Curve& middle, const Cut& b) {
  Curve out(pieces.begin(), pieces.begin() + static_cast<std::ptrdiff_t>(a.piece));
  if (a.piece < pieces.size() && a.fraction > 0.0)
    out.push_back(scaled(pieces[a.piece], a.fraction));
  out.insert(out.end(), middle.begin(), middle.end());
  if (b.piece < pieces.size()) {
    if (b.fraction < 1.0) out.push_back(scaled(pieces[b.piece], 1.0 - b.fraction));
    out.insert(out.end(), pieces.begin() + static_cast<std::ptrdiff_t>(b.piece) + 1, pieces.end());
  }
  return normalized(out);
}

SE2Pose poseAt(const Route& route, const Cut& cut) {
  SE2Pose p = route.start;
  for (std::size_t i = 0; i < cut.piece && i < route.pieces.size(); ++i)
    p = advance(p, route.pieces[i]);
  if (cut.piece < route.pieces.size()) p = advance(p, route.pieces[cut.piece], cut.fraction);
  return p;
}

/// The cut at `position` along the route, measured in sweep(., measure_reach).
Cut cutAt(const Curve& pieces, double measure_reach, double position) {
  double left = position;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const double w = sweep(pieces[i], measure_reach);
    if (left < w) return {i, w > 0.0 ? left / w : 0.0};
    left -= w;
  }
  return {pieces.size(), 0.0};
}

}  // namespace

std::vector<Curve> candidateCurves(const SE2Pose& from, const SE2Pose& to,
                                   const ShortcutOptions& options) {
  std::vector<Curve> curves;
  if (options.radius > 0.0) {
    if (options.reverse) curves = reedsSheppCurves(from, to, options.radius);
    curves.push_back(dubinsForward(from, to, options.radius));
    if (options.reverse) curves.push_back(dubinsBackward(from, to, options.radius));
  } else {
    curves.push_back(turnDriveTurn(from, to, false));
    if (options.reverse) curves.push_back(turnDriveTurn(from, to, true));
  }
  const double penalty = options.reverse_penalty;
  std::vector<std::pair<std::pair<double, double>, std::size_t>> order;
  order.reserve(curves.size());
  for (std::size_t i = 0; i < curves.size(); ++i)
    order.push_back({{cost(curves[i], penalty), turning(curves[i])}, i});
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Curve> sorted;
  sorted.reserve(curves.size());
  for (const auto& [key, i] : order) sorted.push_back(std::move(curves[i]));
  return sorted;
}

bool reversingAllowed(const SE2Pose& start, const Curve& curve, double reach, double resolution,
                      const PoseTest& may_reverse, Clock::time_point deadline) {
  SE2Pose p = start;
  std::uint64_t done = 0;
  for (const Piece& piece : curve) {
    if (piece.length < 0.0 || piece.turn != 0.0) {
      const double count = std::ceil(sweep(piece, reach) / resolution);
      if (!std::isfinite(count) || count > 1e9) return false;
      const auto n = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(count));
      for (std::uint64_t i = 0; i <= n; ++i) {
        if (++done % kClockInterval == 0 && Clock::now() > deadline) return false;
        if (!may_reverse(advance(p, piece, static_cast<double>(i) / static_cast<double>(n))))
          return false;
      }
    }
    p = advance(p, piece);
  }
  return true;
}

bool curveValid(const SE2Pose& start, const Curve& curve, double reach, double resolution,
                const PoseTest& test, Clock::time_point deadline, const PoseTest& may_reverse) {
  if (may_reverse && !reversingAllowed(start, curve, reach, resolution, may_reverse, deadline))
    return false;
  if (!test(endOf(start, curve))) return false;
  const double count = std::ceil(sweep(curve, reach) / resolution);
  if (!std::isfinite(count) || count > 1e9) return false;
  const auto n = static_cast<std::uint64_t>(count);
  if (n <= 1) return true;
  // Bisection order: the odd multiples of every power of two below n, largest power first.
  std::uint64_t stride = 1, done = 0;
  while (stride * 2 < n) stride *= 2;
  for (;; stride /= 2) {
    for (std::uint64_t i = stride; i < n; i += 2 * stride) {
      if (++done % kClockInterval == 0 && Clock::now() > deadline) return false;
      const double t = static_cast<double>(i) / static_cast<double>(n);
      if (!test(poseAtSweep(start, curve, reach, t))) return false;
    }
    if (stride == 1) break;
  }
  return true;
}

Curve normalized(const Curve& curve) {
  Curve out;
  for (const Piece& p : curve) {
    if (p.length == 0.0 && p.turn == 0.0) continue;
    if (!out.empty()) {
      Piece& last = out.back();
      const bool both_turns = p.length == 0.0 && last.length == 0.0;
      const bool same_motion = p.turn == 0.0 && last.turn == 0.0 && p.kappa == last.kappa &&
                               (p.length > 0.0) == (last.length > 0.0);
      if (both_turns) {
        last.turn = std::remainder(last.turn + p.turn, 2.0 * std::numbers::pi);
        if (last.turn == 0.0) out.pop_back();
        continue;
      }
      if (same_motion) {
        last.length += p.length;
        continue;
      }
    }
    out.push_back(p);
  }
  return out;
}

ShortcutResult shortcut(const Route& route, const ShortcutOptions& options, const PoseTest& test) {
  ShortcutResult result{{route.start, normalized(route.pieces)}, 0, false};
  Route& r = result.route;
  const double penalty = options.reverse_penalty;
  // Positions along the route are measured in body motion, turns on the spot included.
  const double measure_reach = std::max(options.reach, 0.1);

  auto timeUp = [&] {
    if (Clock::now() > options.deadline) result.timed_out = true;
    return result.timed_out;
  };
  // The cheapest valid candidate from a to b cheaper than `old_cost`, or none.
  auto replacement = [&](const SE2Pose& a, const SE2Pose& b, double old_cost, Curve& out) {
    int tries = 0;
    for (Curve& c : candidateCurves(a, b, options)) {
      if (!(cost(c, penalty) < old_cost - kMinGain) || ++tries > kTriesPerPart) return false;
      if (curveValid(a, c, options.reach, options.resolution, test, options.deadline,
                     options.may_reverse)) {
        out = std::move(c);
        return true;
      }
      if (timeUp()) return false;
    }
    return false;
  };

  // From every vertex to the farthest later vertex a cheaper valid curve reaches.
  for (std::size_t i = 0; i < r.pieces.size() && !timeUp(); ++i) {
    std::vector<SE2Pose> vertices{r.start};
    for (const Piece& p : r.pieces) vertices.push_back(advance(vertices.back(), p));
    for (std::size_t j = r.pieces.size(); j > i && !timeUp(); --j) {
      const Cut a{i, 0.0}, b{j, 0.0};
      const double old_cost = cost(between(r.pieces, a, b), penalty);
      Curve c;
      if (replacement(vertices[i], vertices[j], old_cost, c)) {
        r.pieces = spliced(r.pieces, a, c, b);
        ++result.replaced;
        break;
      }
    }
  }

  // Random pairs of points along the route.
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < options.random_tries && !timeUp(); ++k) {
    const double total = sweep(r.pieces, measure_reach);
    double p1 = unit(rng) * total, p2 = unit(rng) * total;
    if (p1 > p2) std::swap(p1, p2);
    if (!(p2 - p1 > 1e-9 * (1.0 + total))) continue;
    const Cut a = cutAt(r.pieces, measure_reach, p1), b = cutAt(r.pieces, measure_reach, p2);
    const double old_cost = cost(between(r.pieces, a, b), penalty);
    Curve c;
    if (replacement(poseAt(r, a), poseAt(r, b), old_cost, c)) {
      r.pieces = spliced(r.pieces, a, c, b);
      ++result.replaced;
    }
  }
  return result;
}

}  // namespace pathdeform::planning
