// The planner's shortcut pass: parts of a planned motion replaced by cheaper collision-free
// curves (cost = forward length + reverse_penalty x reversed length), which removes the
// needless cusps and reversals of a sampling planner's first solution. Private to the planning
// library.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <vector>

#include "steering.hpp"

namespace pathdeform::planning {

/// A motion of the reference point: a start pose and the pieces driven from it.
struct Route {
  SE2Pose start;
  Curve pieces;
};

/// A pose test for the footprint (clearance, free space, world bounds).
using PoseTest = std::function<bool(const SE2Pose&)>;

struct ShortcutOptions {
  double radius = 0.8;           ///< turning radius [m]; 0: turns on the spot (turn-drive-turn)
  bool reverse = true;           ///< Reeds-Shepp (and backward Dubins) curves allowed
  double reverse_penalty = 2.0;  ///< cost of a metre driven backwards [m]
  double reach = 0.0;            ///< farthest body point of frame 0 from the reference point [m]
  double resolution = 0.01;      ///< largest body-point motion between tested poses [m]
  PoseTest may_reverse;          ///< where it may back up or turn on the spot; empty: anywhere
  int random_tries = 60;         ///< pairs of random points tried after the pass over vertices
  std::uint64_t seed = 1;        ///< of the random pairs
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

/// Every curve the shortcut may put from `from` to `to`, cheapest first (ties: less turning):
/// radius > 0: every Reeds-Shepp word and the Dubins curves driven forwards and backwards
/// (forwards only without reverse); radius 0: turn-drive-turn forwards and backwards
/// (forwards only without reverse).
std::vector<Curve> candidateCurves(const SE2Pose& from, const SE2Pose& to,
                                   const ShortcutOptions& options);

/// Whether `test` passes at the end of `curve` from `start` and at poses along it at most
/// `resolution` apart in the motion of any point within `reach` (sweep), visited coarse first
/// (bisection order). False past the deadline.
/// With `may_reverse` (not empty), also reversingAllowed.
bool curveValid(const SE2Pose& start, const Curve& curve, double reach, double resolution,
                const PoseTest& test, std::chrono::steady_clock::time_point deadline,
                const PoseTest& may_reverse = {});

/// Whether `may_reverse` passes at both ends of every piece of `curve` (from `start`) that
/// drives backwards or turns on the spot, and along it at poses at most `resolution` apart in
/// the motion of any point within `reach`. False past the deadline.
bool reversingAllowed(const SE2Pose& start, const Curve& curve, double reach, double resolution,
                      const PoseTest& may_reverse, std::chrono::steady_clock::time_point deadline);

/// Turns on the spot and drives in one direction merged; turns wrapped to [-pi, pi]; empty
/// pieces dropped.
Curve normalized(const Curve& curve);

struct ShortcutResult {
  Route route;
  int replaced = 0;        ///< parts replaced by a cheaper curve
  bool timed_out = false;  ///< the deadline ended the pass early
};

/// The shortcut pass: first from every vertex (piece boundary) to the farthest later vertex
/// that a cheaper valid curve reaches, then `random_tries` pairs of points drawn along the
/// route (seeded). A part is replaced only by a curve of lower cost that passes curveValid, so
/// the cost never increases and the route stays collision-free in the sense of `test`.
/// Deterministic for a seed unless the deadline ends it.
ShortcutResult shortcut(const Route& route, const ShortcutOptions& options, const PoseTest& test);

}  // namespace pathdeform::planning
