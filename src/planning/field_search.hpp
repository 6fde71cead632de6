#pragma once
// Private to the planner: planning for a model known only by its vector fields (a FieldModel,
// issue 16). Nothing says which input drives or turns, so the motion primitives are the
// constant inputs of {-1, 0, 1}^k (the unit inputs +-e_i beyond k = 3), each integrated
// through the fields until the bodies have moved a set distance; every body and bound is
// tested along them; nodes are merged on a grid of frame 0's pose and of every further
// coordinate. The goal is reached by steering by shooting: a few segments of constant inputs
// from a node, found by damped Gauss-Newton on the integrated end (finite differences), so
// that the path ends exactly at the goal, every coordinate included, and is admissible by
// construction (it is integrated from its inputs).
//
// The first three coordinates are frame 0's (x, y, theta), as for every built-in model and a
// FieldModel without frames.

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "pathdeform/model.hpp"
#include "pathdeform/path.hpp"

namespace pathdeform::planning {

class GoalDistance;  // search.hpp

struct FieldSearchProblem {
  const KinematicModel* model = nullptr;
  Vec start;
  /// n numbers, or 2: frame 0's position, every other coordinate free.
  Vec goal;
  std::vector<int> angles;  ///< coordinates compared modulo 2 pi
  /// Integration cell [units of s]: every segment spans whole cells, as the planner
  /// integrates the route it returns.
  double step = 0.04;
  double cell = 0.4;      ///< grid of x and y [m]
  int headings = 36;      ///< bins of theta
  double bin = 0.35;      ///< bins of every coordinate past the third
  double primitive = 0.85;  ///< body motion of one primitive [m]
  bool reverse = true;      ///< backward motions allowed (frame 0 against its heading)
  double reverse_penalty = 2.0;
  /// Validity of a configuration (every body, every bound) and the motion of any body point
  /// between two configurations [m]; motions are tested every `resolution` of it.
  std::function<bool(ConstVecRef)> valid;
  std::function<double(ConstVecRef, ConstVecRef)> motion;
  double resolution = 0.04;
  std::function<bool(ConstVecRef)> may_reverse;  ///< empty: reversing allowed anywhere
  const GoalDistance* distance = nullptr;        ///< the heuristic (frame 0's position)
  double weight = 1.5;                           ///< f = g + weight h
  /// The final word on a route that reached the goal (the planner checks it as it will
  /// return it): false, and the search goes on.
  std::function<bool(const std::vector<InputSegment>&)> accept;
  long long max_work = 0;  ///< motions tested; 0: the deadline alone
  std::chrono::steady_clock::time_point deadline;
};

struct FieldSearchResult {
  bool found = false;
  std::vector<InputSegment> segments;  ///< from the start, every one on whole cells
  long long expansions = 0;
  long long work = 0;  ///< motions tested
  long long shots = 0;
  long long refused = 0;
  bool exhausted = false;
  std::string message;
};

FieldSearchResult fieldSearch(const FieldSearchProblem& problem);

/// Steering by shooting: `pieces` segments of constant inputs, `cells` cells of `step` each,
/// that take `from` to `goal` (n numbers, angles modulo 2 pi; or 2: the first two
/// coordinates) within `tolerance` in every coordinate, by damped Gauss-Newton from the
/// least-squares inputs of the straight difference; empty when it does not converge.
std::vector<InputSegment> shoot(const KinematicModel& model, const Vec& from, const Vec& goal,
                                const std::vector<int>& angles, int pieces, int cells,
                                double step, double tolerance = 1e-10);

}  // namespace pathdeform::planning
