// The full-configuration search of towing vehicles (search.hpp).

#include "search.hpp"

#include "field_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <queue>
#include <sstream>
#include <unordered_map>

#include "pathdeform/geometry.hpp"
#include "pathdeform/path.hpp"

namespace pathdeform::planning {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2.0 * std::numbers::pi;
/// The heuristic's grid holds at most this many cells (its cell grows on a huge world).
constexpr double kMaxGridCells = 4e6;
/// A change of direction costs as much as driving this many turning radii [I].
constexpr double kCuspCost = 1.0;
/// A shot every this many expansions at least (each integrates and tests whole curves).
constexpr int kMinShotInterval = 2;
/// Reeds-Shepp words tried per shot, the cheapest first.
constexpr std::size_t kShotCurves = 3;
/// Exact shots (steering by shooting) from nodes whose tractor lies within this many grid
/// cells of the goal's, in as many segments (more for a large n), over these multiples of
/// the distance (at least a primitive's length).
constexpr double kExactShotReach = 6.0;
constexpr int kExactShotPieces = 6;
constexpr double kExactShotLengths[] = {1.6};
/// The goal tree: configurations from which the vehicle reaches the goal along primitives,
/// grown from the goal by integrating them backwards in time (the midpoint scheme is
/// symmetric: the reversed motion lands on its start to round-off), so that a trailer
/// backing into its goal is integrated forward, where it is stable. One goal-tree expansion
/// every this many expansions of the search, up to this many nodes; exact shots aim at the
/// goal tree's nodes near a node, this many of them, the nearest first.
constexpr int kGoalTreeEvery = 4;
constexpr std::size_t kGoalTreeNodes = 4000;
constexpr int kExactShotTargets = 1;

double wrap(double a) { return std::remainder(a, kTwoPi); }

}  // namespace

// ---------------------------------------------------------------------------------------
// The heuristic's grid.

GoalDistance::GoalDistance(const PlanningWorld& world, const Vec2& goal, double cell,
                           double inflation) {
  const auto& b = world.bounds;
  const double area = (b[2] - b[0]) * (b[3] - b[1]);
  cell_ = std::max(cell, std::sqrt(area / kMaxGridCells));
  x0_ = b[0];
  y0_ = b[1];
  nx_ = std::max(1, static_cast<int>(std::ceil((b[2] - b[0]) / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((b[3] - b[1]) / cell_)));
  const std::size_t cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  std::vector<std::uint8_t> blocked(cells, 0);
  auto centre = [&](int i, int j) {
    return Vec2(x0_ + (i + 0.5) * cell_, y0_ + (j + 0.5) * cell_);
  };
  auto index = [&](int i, int j) { return static_cast<std::size_t>(j) * nx_ + i; };
  // Cells whose centre lies within `inflation` of an obstacle point (and the point's own).
  const int reach = static_cast<int>(std::ceil(inflation / cell_));
  if (world.obstacles)
    for (const Vec2& p : world.obstacles->points()) {
      const int ci = static_cast<int>(std::floor((p.x() - x0_) / cell_));
      const int cj = static_cast<int>(std::floor((p.y() - y0_) / cell_));
      for (int j = std::max(0, cj - reach); j <= std::min(ny_ - 1, cj + reach); ++j)
        for (int i = std::max(0, ci - reach); i <= std::min(nx_ - 1, ci + reach); ++i)
          if ((i == ci && j == cj) || (centre(i, j) - p).norm() <= inflation)
            blocked[index(i, j)] = 1;
    }
  for (const Polygon& polygon : world.polygons) {
    Vec2 lo = polygon.front(), hi = polygon.front();
    for (const Vec2& v : polygon) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    const int i0 = std::max(0, static_cast<int>(std::floor((lo.x() - inflation - x0_) / cell_)));
    const int i1 = std::min(nx_ - 1, static_cast<int>(std::floor((hi.x() + inflation - x0_) / cell_)));
    const int j0 = std::max(0, static_cast<int>(std::floor((lo.y() - inflation - y0_) / cell_)));
    const int j1 = std::min(ny_ - 1, static_cast<int>(std::floor((hi.y() + inflation - y0_) / cell_)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const Vec2 c = centre(i, j);
        bool hit = pointInPolygon(polygon, c);
        for (std::size_t e = 0; !hit && e < polygon.size(); ++e)
          hit = pointSegmentDistance(c, polygon[e], polygon[(e + 1) % polygon.size()]) <= inflation;
        if (hit) blocked[index(i, j)] = 1;
      }
  }
  if (world.is_free)
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i)
        if (!blocked[index(i, j)] && !world.is_free(centre(i, j))) blocked[index(i, j)] = 1;

  // Dijkstra from the goal's cell (open even when the inflation covers it).
  distance_.assign(cells, std::numeric_limits<float>::infinity());
  const int gi = std::clamp(static_cast<int>(std::floor((goal.x() - x0_) / cell_)), 0, nx_ - 1);
  const int gj = std::clamp(static_cast<int>(std::floor((goal.y() - y0_) / cell_)), 0, ny_ - 1);
  using Entry = std::pair<float, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  distance_[index(gi, gj)] = 0.0f;
  open.push({0.0f, static_cast<std::uint32_t>(index(gi, gj))});
  const float straight = static_cast<float>(cell_), diagonal = static_cast<float>(cell_ * std::sqrt(2.0));
  while (!open.empty()) {
    const auto [d, at] = open.top();
    open.pop();
    if (d > distance_[at]) continue;
    const int i = static_cast<int>(at % nx_), j = static_cast<int>(at / nx_);
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        if (di == 0 && dj == 0) continue;
        const int ni = i + di, nj = j + dj;
        if (ni < 0 || nj < 0 || ni >= nx_ || nj >= ny_) continue;
        const std::size_t next = index(ni, nj);
        if (blocked[next]) continue;
        const float nd = d + (di != 0 && dj != 0 ? diagonal : straight);
        if (nd < distance_[next]) {
          distance_[next] = nd;
          open.push({nd, static_cast<std::uint32_t>(next)});
        }
      }
  }
}

double GoalDistance::operator()(const Vec2& p) const {
  const int i = static_cast<int>(std::floor((p.x() - x0_) / cell_));
  const int j = static_cast<int>(std::floor((p.y() - y0_) / cell_));
  if (i < 0 || j < 0 || i >= nx_ || j >= ny_) return kInf;
  return distance_[static_cast<std::size_t>(j) * nx_ + i];
}

// ---------------------------------------------------------------------------------------
// The search.

namespace {

struct Node {
  Vec q;
  double g = 0.0;
  int parent = -1;
  Piece piece;  ///< the arc from the parent
};

class Search {
 public:
  explicit Search(const LatticeProblem& p) : p_(p) {
    const double diagonal = p.cell * std::sqrt(2.0);
    // A primitive leaves its cell and, at the largest curvature, turns by more than a bin.
    const double wanted = std::max(1.5 * diagonal, 1.2 * p.radius * kTwoPi / p.headings);
    length_ = std::ceil(wanted / p.step - 1e-9) * p.step;
    const double k = 1.0 / p.radius;
    for (double kappa : {0.0, k, -k, 0.5 * k, -0.5 * k})
      for (double direction : {1.0, -1.0}) {
        if (direction < 0.0 && !p.reverse) continue;
        primitives_.push_back(Piece{direction * length_, kappa, 0.0});
      }
  }

  LatticeResult run() {
    LatticeResult result;
    nodes_.push_back(Node{p_.start, 0.0, -1, {}});
    best_[key(p_.start)] = 0.0;
    open_.push({weightedH(p_.start), 0});
    const bool tree = p_.exact_shots && p_.impose_trailers && p_.goals.size() == 1;
    if (tree) {
      goal_nodes_.push_back(Node{p_.goals.front(), 0.0, -1, {}});
      goal_best_[key(p_.goals.front())] = 0.0;
      goal_open_.push({0.0, 0});
    }
    while (!open_.empty()) {
      if (tree && result.expansions % kGoalTreeEvery == 0) result.work += growGoalTree();
      if (std::chrono::steady_clock::now() > p_.deadline) {
        result.message = "the time limit ended the search";
        break;
      }
      if (p_.max_work > 0 && result.work >= p_.max_work) {
        result.message = "the work budget ended the search";
        break;
      }
      const auto [f, at] = open_.top();
      open_.pop();
      const Node node = nodes_[static_cast<std::size_t>(at)];
      if (node.g > best_[key(node.q)] + 1e-12) continue;  // a cheaper node took its cell
      ++result.expansions;
      result.work += static_cast<long long>(primitives_.size());
      // The shot: often near the goal, rarely far from it.
      const double h = heuristic2d(node.q);
      const int interval = std::clamp(static_cast<int>(h / (4.0 * p_.cell)), kMinShotInterval, 20);
      if (result.expansions % interval == 1) {
        ++result.shots;
        for (std::size_t gi = 0; gi < p_.goals.size(); ++gi) {
          Curve shot;
          if (this->shot(node.q, p_.goals[gi], shot)) {
            Curve pieces = chain(at);
            pieces.insert(pieces.end(), shot.begin(), shot.end());
            if (p_.accept && !p_.accept(pieces, {}, gi)) {
              ++result.refused;
              continue;
            }
            result.found = true;
            result.goal = gi;
            result.pieces = std::move(pieces);
            return result;
          }
        }
        // No Reeds-Shepp curve leaves the trailers at the goal's hitch angles: near the goal,
        // inputs found by shooting through the fields, which end at the whole configuration.
        for (int target : tree ? shotTargets(node.q) : std::vector<int>{}) {
          ++result.exact_shots;
          std::vector<InputSegment> tail;
          if (!exactShot(node.q, goal_nodes_[static_cast<std::size_t>(target)].q, tail)) continue;
          const Curve pieces = chain(at);
          std::vector<InputSegment> segments = chainSegments(pieces);
          segments.insert(segments.end(), tail.begin(), tail.end());
          const std::vector<InputSegment> rest = goalChainSegments(target);
          segments.insert(segments.end(), rest.begin(), rest.end());
          alignToCells(segments);
          if (p_.accept && !p_.accept(pieces, segments, 0)) {
            ++result.refused;
            continue;
          }
          result.found = true;
          result.goal = 0;
          result.pieces = pieces;
          result.segments = std::move(segments);
          return result;
        }
      }
      for (const Piece& piece : primitives_) {
        Vec child;
        if (!drive(node.q, piece, child)) continue;
        const bool cusp = node.parent >= 0 && (node.piece.length > 0.0) != (piece.length > 0.0);
        const double g = node.g + std::abs(piece.length) * (piece.length < 0.0 ? p_.reverse_penalty : 1.0) +
                         (cusp ? kCuspCost * p_.radius : 0.0);
        const std::uint64_t k = key(child);
        const auto it = best_.find(k);
        if (it != best_.end() && it->second <= g) continue;
        best_[k] = g;
        nodes_.push_back(Node{child, g, at, piece});
        open_.push({g + weightedH(child), static_cast<int>(nodes_.size()) - 1});
      }
    }
    if (result.message.empty()) {
      result.message = "the search ran out of configurations to expand";
      result.exhausted = true;
    }
    return result;
  }

 private:
  /// Grid cell of a configuration: x, y, theta, every hitch angle (and the car's steering).
  std::uint64_t key(ConstVecRef q) const {
    CellHash h;
    h.addPose(q, p_.cell, p_.headings);
    for (int i : p_.trailer_coordinates) h.add(static_cast<long long>(std::floor(q[i] / p_.hitch_bin)));
    if (p_.car) h.add(static_cast<long long>(std::llround(q[3] / (0.25 * p_.steering_limit))));
    return h.value();
  }

  double heuristic2d(ConstVecRef q) const {
    double h = kInf;
    for (const GoalDistance* d : p_.distances) h = std::min(h, (*d)(Vec2(q[0], q[1])));
    if (!std::isfinite(h)) {  // off the heuristic's grid of free cells: the straight line, tripled
      for (const Vec& g : p_.goals) h = std::min(h, 3.0 * (g.head<2>() - q.head<2>()).norm());
    }
    return h;
  }

  double weightedH(ConstVecRef q) const { return p_.weight * heuristic2d(q); }

  /// The inputs of one arc from a car's `steering` (updated), as the planner's segmentsOf
  /// makes them.
  std::vector<InputSegment> segmentsOf(const Piece& piece, double& steering) const {
    std::vector<InputSegment> segs;
    const double u1 = piece.length > 0.0 ? 1.0 : -1.0;
    InputSegment seg;
    if (p_.car) {
      const double target =
          std::clamp(std::atan(p_.wheelbase * piece.kappa), -p_.steering_limit, p_.steering_limit);
      const double dphi = target - steering;
      if (dphi != 0.0) {
        seg.inputs = Eigen::Vector2d(0.0, std::copysign(p_.steering_rate, dphi));
        seg.length = std::abs(dphi) / p_.steering_rate;
        segs.push_back(seg);
      }
      steering = target;
      seg.inputs = Eigen::Vector2d(u1, 0.0);
    } else {
      seg.inputs = Eigen::Vector2d(u1, u1 * piece.kappa);
    }
    seg.length = std::abs(piece.length);
    segs.push_back(seg);
    return segs;
  }

  /// How a motion's cells are classified for may_reverse: a forward arc, a backward arc,
  /// or cell by cell (frame 0 against its heading, as the planner's reversingCheck).
  enum class Direction { Forward, Backward, PerCell };

  /// Every configuration along the cells of `path`, tested. `slack` and `moved` carry the
  /// clearance bookkeeping from one segment to the next (-1 and 0 at a node).
  bool testCells(const Path& path, Direction direction, double& slack, double& moved) const {
    const bool skip = static_cast<bool>(p_.slack);
    Vec x(path.n());
    for (int j = 0; j < path.cells(); ++j) {
      const Vec a = path.sample(j), b = path.sample(j + 1);
      const double step = p_.motion(a, b);
      bool reversing = direction == Direction::Backward;
      if (direction == Direction::PerCell) {
        const Vec2 d = b.head<2>() - a.head<2>();
        const double heading = 0.5 * (a[2] + b[2]);
        reversing = d.dot(Vec2(std::cos(heading), std::sin(heading))) < -1e-9;
        if (reversing && !p_.reverse) return false;
      }
      reversing = reversing && static_cast<bool>(p_.may_reverse);
      const int m = std::max(1, static_cast<int>(std::ceil(step / p_.resolution)));
      for (int i = 1; i <= m; ++i) {
        const double t = static_cast<double>(i) / m;
        x = i == m ? b : Vec((1.0 - t) * a + t * b);
        // Along the segment a -> b the motion bound is linear in t: each sub-step moves
        // at most step / m.
        moved += step / m;
        if (skip && moved < slack) {
          if (!p_.part_valid(x)) return false;
        } else if (skip) {
          slack = p_.slack(x);
          if (slack < 0.0) return false;
          moved = 0.0;
        } else if (!p_.valid(x)) {
          return false;
        }
        if (reversing && !p_.may_reverse(x)) return false;
      }
    }
    return true;
  }

  /// Integrates one arc from q and tests every configuration along it; its end into `end`.
  bool drive(ConstVecRef q, const Piece& piece, Vec& end) const {
    return drive(q, piece, end, piece.length < 0.0 ? Direction::Backward : Direction::Forward);
  }

  /// The same, the cells classified as `direction` (a goal-tree motion is driven the other
  /// way round).
  bool drive(ConstVecRef q, const Piece& piece, Vec& end, Direction direction) const {
    double steering = p_.car ? q[3] : 0.0;
    const std::vector<InputSegment> segs = segmentsOf(piece, steering);
    // The clearance measured at the last fully tested configuration covers every one within
    // `slack` of body motion from it (`moved`); the start of a primitive is a node, tested
    // already, its slack unknown.
    double slack = -1.0, moved = 0.0;
    Vec at = q;
    // Each segment on its own cells, as the planner integrates the route it returns.
    for (const InputSegment& seg : segs) {
      const Path path = integrateInputs(*p_.model, at, {seg}, p_.step);
      if (!testCells(path, direction, slack, moved)) return false;
      at = path.back();
    }
    end = at;
    return true;
  }

  /// Steering by shooting from q to the whole goal configuration (field_search.hpp), tested
  /// cell by cell; its segments into `out`.
  bool exactShot(ConstVecRef q, const Vec& goal, std::vector<InputSegment>& out) const {
    const int n = static_cast<int>(q.size()), k = p_.model->k();
    const int pieces = std::max(kExactShotPieces, (n + k - 1) / k + 3);
    const double distance = (goal.head<2>() - q.head<2>()).norm();
    for (double factor : kExactShotLengths) {
      const double length = factor * std::max(distance, length_);
      const int cells = std::max(2, static_cast<int>(std::lround(length / (pieces * p_.step))));
      try {
        std::vector<InputSegment> segs =
            shoot(*p_.model, Vec(q), goal, p_.model->angleCoordinates(), pieces, cells, p_.step);
        if (segs.empty()) continue;
        const Path path = integrateInputs(*p_.model, q, segs, p_.step);
        if (!withinRadius(path)) continue;
        double slack = -1.0, moved = 0.0;
        if (!testCells(path, Direction::PerCell, slack, moved)) continue;
        out = std::move(segs);
        return true;
      } catch (const std::exception&) {
        continue;  // the integration diverged
      }
    }
    return false;
  }

  /// Whether the tractor turns no tighter than the turning radius along the path (cell by
  /// cell, |d theta| <= |d (x, y)| / radius): the shot's inputs are otherwise free.
  bool withinRadius(const Path& path) const {
    for (int j = 0; j < path.cells(); ++j) {
      const Vec a = path.sample(j), b = path.sample(j + 1);
      const double turn = std::abs(wrap(b[2] - a[2]));
      if (turn > (b.head<2>() - a.head<2>()).norm() / p_.radius * (1.0 + 1e-3) + 1e-12) return false;
    }
    return true;
  }

  /// The inputs of the arcs from the start, as drive() integrated them.
  std::vector<InputSegment> chainSegments(const Curve& pieces) const {
    std::vector<InputSegment> segments;
    double steering = p_.car ? p_.start[3] : 0.0;
    for (const Piece& piece : pieces) {
      const std::vector<InputSegment> segs = segmentsOf(piece, steering);
      segments.insert(segments.end(), segs.begin(), segs.end());
    }
    return segments;
  }

  /// Every segment on whole cells of `step`, its inputs scaled to keep h u (the planner's
  /// alignToCells): integrated as one route, each spans the cells it had alone.
  void alignToCells(std::vector<InputSegment>& segments) const {
    const double cell = p_.step * (1.0 - 1e-12);
    for (InputSegment& seg : segments) {
      const double cells = std::max(1.0, std::ceil(seg.length / cell - 1e-9));
      seg.inputs *= seg.length / (cells * cell);
      seg.length = cells * cell;
    }
  }

  /// An analytic curve of the tractor from q to the goal, integrated and tested.
  bool shot(ConstVecRef q, const Vec& goal, Curve& out) const {
    const SE2Pose from{q[0], q[1], q[2]}, to{goal[0], goal[1], goal[2]};
    std::vector<Curve> curves;
    if (p_.reverse) {
      curves = reedsSheppCurves(from, to, p_.radius);
      std::sort(curves.begin(), curves.end(), [&](const Curve& a, const Curve& b) {
        return cost(a, p_.reverse_penalty) < cost(b, p_.reverse_penalty);
      });
      if (curves.size() > kShotCurves) curves.resize(kShotCurves);
    } else {
      curves.push_back(dubinsForward(from, to, p_.radius));
    }
    for (const Curve& curve : curves) {
      if (curve.empty()) continue;
      Vec at = q;
      bool ok = true;
      for (const Piece& piece : curve) {
        if (piece.length == 0.0) {
          ok = false;  // a turn on the spot: not for a tractor with trailers
          break;
        }
        Vec next;
        if (!drive(at, piece, next)) {
          ok = false;
          break;
        }
        at = next;
      }
      if (!ok) continue;
      if (p_.impose_trailers) {
        bool near = true;
        for (int i : p_.trailer_coordinates)
          near = near && std::abs(wrap(at[i] - goal[i])) <= p_.hitch_tolerance;
        if (!near) continue;
      }
      out = curve;
      return true;
    }
    return false;
  }

  Curve chain(int at) const {
    Curve pieces;
    for (int i = at; nodes_[static_cast<std::size_t>(i)].parent >= 0;
         i = nodes_[static_cast<std::size_t>(i)].parent)
      pieces.push_back(nodes_[static_cast<std::size_t>(i)].piece);
    std::reverse(pieces.begin(), pieces.end());
    return pieces;
  }

  /// One expansion of the goal tree (Dijkstra from the goal on the cost of the motion as it
  /// will be driven): each primitive P gives the configuration that P drives to the node,
  /// reached by integrating -P from it. Returns the motions tested.
  long long growGoalTree() {
    while (!goal_open_.empty() && goal_nodes_.size() < kGoalTreeNodes) {
      const auto [g0, at] = goal_open_.top();
      goal_open_.pop();
      const Node node = goal_nodes_[static_cast<std::size_t>(at)];
      if (node.g > goal_best_[key(node.q)] + 1e-12) continue;
      for (const Piece& real : primitives_) {
        const Piece back{-real.length, real.kappa, 0.0};
        Vec child;
        if (!drive(node.q, back, child, real.length < 0.0 ? Direction::Backward : Direction::Forward))
          continue;
        // The cusp between this motion and the next one towards the goal (node.piece).
        const bool cusp = node.parent >= 0 && (node.piece.length < 0.0) != (back.length < 0.0);
        const double g = node.g +
                         std::abs(real.length) * (real.length < 0.0 ? p_.reverse_penalty : 1.0) +
                         (cusp ? kCuspCost * p_.radius : 0.0);
        const std::uint64_t k = key(child);
        const auto it = goal_best_.find(k);
        if (it != goal_best_.end() && it->second <= g) continue;
        goal_best_[k] = g;
        goal_nodes_.push_back(Node{child, g, at, back});
        goal_open_.push({g, static_cast<int>(goal_nodes_.size()) - 1});
      }
      return static_cast<long long>(primitives_.size());
    }
    return 0;
  }

  /// The goal-tree nodes an exact shot from q aims at: within reach, the nearest first (in
  /// the tractor's position, heading and every hitch angle, angles weighted by the radius).
  std::vector<int> shotTargets(ConstVecRef q) const {
    std::vector<std::pair<double, int>> near;
    const double reach = kExactShotReach * p_.cell;
    for (std::size_t i = 0; i < goal_nodes_.size(); ++i) {
      const Vec& t = goal_nodes_[i].q;
      const double d = (t.head<2>() - q.head<2>()).norm();
      if (d > reach) continue;
      double angles = std::abs(wrap(t[2] - q[2]));
      for (int c : p_.trailer_coordinates) angles += std::abs(wrap(t[c] - q[c]));
      near.push_back({d + p_.radius * angles, static_cast<int>(i)});
    }
    const std::size_t keep = std::min<std::size_t>(near.size(), kExactShotTargets);
    std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(keep), near.end());
    std::vector<int> out;
    for (std::size_t i = 0; i < keep; ++i) out.push_back(near[i].second);
    return out;
  }

  /// The inputs that drive from goal-tree node `at` to the goal: each edge's integrated
  /// segments in reverse order, negated.
  std::vector<InputSegment> goalChainSegments(int at) const {
    std::vector<InputSegment> out;
    for (int i = at; goal_nodes_[static_cast<std::size_t>(i)].parent >= 0;
         i = goal_nodes_[static_cast<std::size_t>(i)].parent) {
      const Node& node = goal_nodes_[static_cast<std::size_t>(i)];
      const Node& parent = goal_nodes_[static_cast<std::size_t>(node.parent)];
      double steering = p_.car ? parent.q[3] : 0.0;
      std::vector<InputSegment> segs = segmentsOf(node.piece, steering);
      for (auto it = segs.rbegin(); it != segs.rend(); ++it)
        out.push_back(InputSegment{-it->inputs, it->length});
    }
    return out;
  }

  const LatticeProblem& p_;
  double length_ = 0.0;
  std::vector<Piece> primitives_;
  std::vector<Node> nodes_;
  std::unordered_map<std::uint64_t, double> best_;
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open_;
  std::vector<Node> goal_nodes_;  ///< [0] the goal; each node's piece leads from its parent
  std::unordered_map<std::uint64_t, double> goal_best_;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> goal_open_;
};

}  // namespace

LatticeResult latticeSearch(const LatticeProblem& problem) { return Search(problem).run(); }

}  // namespace pathdeform::planning
