#pragma once
// Private to the planner: a search in the full configuration space of a towing vehicle (the
// trailer model, a unicycle or car towing trailers; issue 16), hybrid-A* style. Its motion
// primitives are the tractor's arcs (a few curvatures, forward and, if allowed, backward)
// integrated from the model's own vector fields, so every node is a reachable configuration
// with the trailers where the motion put them; every body and every hitch bound is tested
// along every primitive; nodes are merged on a grid of (x, y, theta, every hitch angle). The
// goal is reached by an analytic shot: a Reeds-Shepp (or forward Dubins) curve of the tractor
// to the goal, integrated and tested the same way, accepted only when it ends with every
// hitch angle within a tolerance of the goal's; or by an exact shot (steering by shooting)
// to a node of a goal tree grown backwards from the goal (exact_shots).

#include <chrono>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <functional>
#include <string>
#include <vector>

#include "pathdeform/model.hpp"
#include "pathdeform/planning/planner.hpp"
#include "steering.hpp"

namespace pathdeform::planning {

/// Shortest 8-connected grid distance to the goal through cells whose centre is at least
/// `inflation` from every obstacle point and known polygon and in the world's free space
/// (the heuristic; the tractor's inscribed radius keeps it from overestimating much) [m].
class GoalDistance {
 public:
  GoalDistance(const PlanningWorld& world, const Vec2& goal, double cell, double inflation);
  /// +inf outside the grid or where the goal cannot be reached.
  double operator()(const Vec2& p) const;
  double cell() const { return cell_; }

 private:
  double cell_ = 0.1;
  double x0_ = 0.0, y0_ = 0.0;
  int nx_ = 0, ny_ = 0;
  std::vector<float> distance_;
};

/// The hash of a configuration's cell in a search grid, built bin by bin (the searches merge
/// nodes that share it).
class CellHash {
 public:
  void add(long long bin) {
    h_ ^= static_cast<std::uint64_t>(bin) + 0x9e3779b97f4a7c15ull + (h_ << 6) + (h_ >> 2);
    h_ *= 1099511628211ull;
  }
  /// x and y in cells of `cell`, theta in `headings` bins.
  void addPose(ConstVecRef q, double cell, int headings) {
    constexpr double kTwoPi = 2.0 * std::numbers::pi;
    add(static_cast<long long>(std::floor(q[0] / cell)));
    add(static_cast<long long>(std::floor(q[1] / cell)));
    const double bin = kTwoPi / headings;
    add(static_cast<long long>(std::floor((std::remainder(q[2], kTwoPi) + std::numbers::pi) / bin)) %
        headings);
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 1469598103934665603ull;
};

struct LatticeProblem {
  const KinematicModel* model = nullptr;
  Vec start;
  /// The goal configurations (one, or one per free heading).
  std::vector<Vec> goals;
  /// The goals' hitch angles (trailer_coordinates) must be met within hitch_tolerance.
  bool impose_trailers = true;
  std::vector<int> trailer_coordinates;
  double hitch_tolerance = 0.1;  ///< [rad]
  /// The car's steering (coordinate 3) is set at standstill before every arc, as
  /// segmentsOf does: to atan(wheelbase kappa), at most steering_limit, at steering_rate.
  bool car = false;
  double wheelbase = 0.0, steering_limit = 0.0, steering_rate = 1.0;
  double radius = 1.0;  ///< smallest turning radius of the tractor's reference point [m]
  bool reverse = true;
  double reverse_penalty = 2.0;
  double step = 0.04;  ///< integration step [m]
  double cell = 0.2;   ///< grid of x and y [m]
  int headings = 72;   ///< bins of theta
  double hitch_bin = 0.17453292519943295;  ///< bins of every hitch angle [rad]
  /// Validity of a full configuration (every body, every bound) and the bound on any body
  /// point's displacement between two configurations (the planner's CellMotion); motions are
  /// tested at configurations at most `resolution` apart.
  std::function<bool(ConstVecRef)> valid;
  std::function<double(ConstVecRef, ConstVecRef)> motion;
  /// Optional, both or neither: `slack` is -1 where `valid` is false, otherwise a distance
  /// [m] such that every configuration whose body motion from q (`motion`, summed along the
  /// primitive) stays below it is valid if `part_valid` says so (the tests that distance
  /// cannot vouch for: bounds, the map's free space).
  std::function<double(ConstVecRef)> slack;
  std::function<bool(ConstVecRef)> part_valid;
  double resolution = 0.04;
  std::function<bool(ConstVecRef)> may_reverse;  ///< empty: reversing allowed anywhere
  std::vector<const GoalDistance*> distances;     ///< one per goal
  double weight = 1.5;                            ///< f = g + weight h
  /// The final word on a route that reached a goal (the planner integrates and checks it as
  /// it will return it): false, and the search goes on. `segments` is empty for a route of
  /// arcs ending on a Reeds-Shepp shot; otherwise the route's inputs (the arcs' then an exact
  /// shot's, every segment on whole cells of `step`), to be integrated as they are.
  std::function<bool(const Curve&, const std::vector<InputSegment>& segments, std::size_t goal)>
      accept;
  /// Exact shots: where the goal's hitch angles are imposed and no Reeds-Shepp shot ends
  /// within hitch_tolerance, steering by shooting through the model's fields
  /// (field_search.hpp) to the whole configuration of a nearby node of the goal tree: the
  /// configurations that reach the goal along primitives, grown from the goal by
  /// integrating them backwards in time (the goal itself first). The route then ends at the
  /// goal in every coordinate.
  bool exact_shots = false;
  /// Work budget in motions tested (each expansion tests one per primitive, as an OMPL
  /// iteration tests one motion); 0: no limit but the deadline.
  long long max_work = 0;
  std::chrono::steady_clock::time_point deadline;
};

struct LatticeResult {
  bool found = false;
  Curve pieces;            ///< the tractor's curve from the start (its arcs, for a route
                           ///< with `segments`)
  std::vector<InputSegment> segments;  ///< an exact shot's route (accept), else empty
  std::size_t goal = 0;    ///< index of the goal reached
  long long expansions = 0;
  long long work = 0;  ///< motions tested: expansions x primitives
  long long shots = 0;
  long long exact_shots = 0;  ///< of them, steering by shooting (tried)
  long long refused = 0;  ///< routes `accept` refused
  bool exhausted = false;  ///< nothing was left to expand (not stopped by a budget)
  std::string message;  ///< why nothing was found
};

LatticeResult latticeSearch(const LatticeProblem& problem);

}  // namespace pathdeform::planning
