// Planning for a model known only by its vector fields (field_search.hpp).

#include "field_search.hpp"

#include "search.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <queue>
#include <unordered_map>

namespace pathdeform::planning {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2.0 * std::numbers::pi;
/// A primitive integrates at most this many times its body motion in s (a primitive that
/// moves no body, e.g. a steering input alone, still changes the configuration).
constexpr double kMaxPrimitiveS = 2.0;
/// Shots are tried from nodes whose frame 0 lies within this many grid cells of the goal's
/// (Gauss-Newton converges from near the goal), every kShotInterval expansions.
constexpr double kShotReach = 6.0;
constexpr int kShotInterval = 2;
/// A shot's segments, at least (more for a large n: the unknowns must outnumber the
/// coordinates), and the shot lengths tried, in multiples of the distance to the goal.
constexpr int kShotPieces = 6;
constexpr double kShotLengths[] = {1.3, 2.2};
/// A shot whose inputs exceed this (the primitives have +-1) is a wild curve: refused.
constexpr double kMaxShotInput = 8.0;
/// After the first route, the search goes on for as many expansions again plus this many.
constexpr long long kExtraExpansions = 20;
/// A change of direction costs as much as driving this many primitives [I].
constexpr double kCuspCost = 1.0;

double wrap(double a) { return std::remainder(a, kTwoPi); }

/// q - goal, the angles modulo 2 pi; only the first two coordinates for a goal of two.
Vec residual(const Vec& q, const Vec& goal, const std::vector<int>& angles) {
  if (goal.size() == 2) return q.head<2>() - goal;
  Vec r = q - goal;
  for (int i : angles) r[i] = wrap(r[i]);
  return r;
}

/// The segments of constant inputs c (k x pieces), `cells` cells of `step` each.
std::vector<InputSegment> segmentsOf(const Mat& c, int cells, double step) {
  std::vector<InputSegment> segs;
  for (int j = 0; j < c.cols(); ++j) segs.push_back(InputSegment{c.col(j), cells * step});
  return segs;
}

/// The end of those segments from `from` and its Jacobian with respect to every piece's
/// inputs (n x pieces k), by the linearisation of the implicit midpoint map (spec §8) along
/// the integrated samples: (I - h/2 A_j) dq_{j+1} = (I + h/2 A_j) dq_j + h B_k(m_j) du_j,
/// accumulated backwards from the end (one integration instead of one per input).
Vec endAndJacobian(const KinematicModel& model, const Vec& from, const Mat& c, int cells,
                   double step, Mat& J) {
  const int n = model.n(), k = model.k();
  const Path path = integrateInputs(model, from, segmentsOf(c, cells, step), step);
  const int N = path.cells();
  const double h = path.step();
  J.setZero(n, c.cols() * k);
  Mat lambda = Mat::Identity(n, n), B(n, n), A(n, n), X(n, n);
  const Mat I = Mat::Identity(n, n);
  Vec u = Vec::Zero(n);
  for (int j = N - 1; j >= 0; --j) {
    const int piece = std::min(static_cast<int>(c.cols()) - 1, j / cells);
    u.head(k) = c.col(piece);
    const Vec m = 0.5 * (path.sample(j) + path.sample(j + 1));
    model.fields(m, B);
    model.contractedJacobian(m, u, A);
    X = lambda * (I - 0.5 * h * A).partialPivLu().inverse();
    J.middleCols(piece * k, k) += h * X * B.leftCols(k);
    lambda = X * (I + 0.5 * h * A);
  }
  return path.back();
}

/// Frame 0 drives backward (or turns on the spot) from a to b: the cells that need
/// may_reverse and pay the reverse penalty, as the planner's reversingCheck and pathMotion
/// classify them.
bool reversing(ConstVecRef a, ConstVecRef b) {
  const Vec2 d = b.head<2>() - a.head<2>();
  const double heading = 0.5 * (a[2] + b[2]);
  const double along = d.dot(Vec2(std::cos(heading), std::sin(heading)));
  const bool spin = d.norm() <= 1e-9 && std::abs(b[2] - a[2]) > 1e-12;
  return along < -1e-9 || spin;
}

}  // namespace

std::vector<InputSegment> shoot(const KinematicModel& model, const Vec& from, const Vec& goal,
                                const std::vector<int>& angles, int pieces, int cells,
                                double step, double tolerance) {
  const int n = model.n(), k = model.k();
  const double S = pieces * cells * step;
  // The least-squares inputs of the straight difference, the same on every piece, plus a
  // fixed pattern that varies along the path (a driftless system reaches the directions
  // off its fields only through motions that change along the path).
  Mat B(n, n);
  model.fields(from, B);
  Vec d = -residual(from, goal, angles);
  Vec full_d = Vec::Zero(n);
  if (goal.size() == 2)
    full_d.head<2>() = d;
  else
    full_d = d;
  const Vec u0 = B.leftCols(k).colPivHouseholderQr().solve(full_d / S);
  Mat c(k, pieces);
  for (int j = 0; j < pieces; ++j)
    for (int i = 0; i < k; ++i)
      c(i, j) = u0[i] + 0.3 * std::cos(std::numbers::pi * (j + 0.5) * (i + 1) / pieces);
  Mat Jfull;
  Vec r = residual(endAndJacobian(model, from, c, cells, step, Jfull), goal, angles);
  double norm = r.norm();
  double mu = 1e-6;
  Mat J = Jfull.topRows(r.size());
  for (int it = 0; it < 40 && std::isfinite(norm); ++it) {
    if (r.lpNorm<Eigen::Infinity>() <= tolerance) {
      if (c.lpNorm<Eigen::Infinity>() > kMaxShotInput) return {};
      return segmentsOf(c, cells, step);
    }
    // Levenberg-Marquardt on the minimum-norm step: dc = -J^T (J J^T + mu I)^-1 r.
    // mu is relative to the mean eigenvalue of J J^T (the scale of the problem).
    const Mat JJ = J * J.transpose();
    const double scale = std::max(JJ.trace() / static_cast<double>(r.size()), 1e-300);
    bool improved = false;
    for (int tries = 0; tries < 12 && !improved; ++tries) {
      const Mat G = JJ + mu * scale * Mat::Identity(r.size(), r.size());
      const Vec y = G.ldlt().solve(r);
      const Vec dc = -J.transpose() * y;
      Mat trial = c;
      for (int j = 0; j < pieces; ++j) trial.col(j) += dc.segment(j * k, k);
      Vec rt;
      try {
        rt = residual(endAndJacobian(model, from, trial, cells, step, Jfull), goal, angles);
      } catch (const std::exception&) {
        mu *= 10.0;
        continue;
      }
      if (rt.allFinite() && rt.norm() < norm) {
        c = trial;
        r = rt;
        J = Jfull.topRows(r.size());
        norm = rt.norm();
        mu = std::max(mu * 0.1, 1e-12);
        improved = true;
      } else {
        mu *= 10.0;
      }
    }
    if (!improved) break;
  }
  return {};
}

namespace {

struct Node {
  Vec q;
  double g = 0.0;
  int parent = -1;
  InputSegment segment;  ///< from the parent
  bool backward = false;
};

class FieldSearch {
 public:
  explicit FieldSearch(const FieldSearchProblem& p) : p_(p), n_(p.model->n()) {
    const int k = p.model->k();
    // {-1, 0, 1}^k without 0, or +-e_i for many inputs.
    if (k <= 3) {
      int total = 1;
      for (int i = 0; i < k; ++i) total *= 3;
      for (int code = 0; code < total; ++code) {
        Vec u(k);
        int rest = code;
        for (int i = 0; i < k; ++i, rest /= 3) u[i] = static_cast<double>(rest % 3) - 1.0;
        if (u.lpNorm<Eigen::Infinity>() > 0.0) inputs_.push_back(u);
      }
    } else {
      for (int i = 0; i < k; ++i)
        for (double sign : {1.0, -1.0}) {
          Vec u = Vec::Zero(k);
          u[i] = sign;
          inputs_.push_back(u);
        }
    }
    max_cells_ = std::max(1, static_cast<int>(std::ceil(kMaxPrimitiveS * p.primitive / p.step)));
    reach_ = kShotReach * p.cell;
  }

  FieldSearchResult run() {
    FieldSearchResult result;
    nodes_.push_back(Node{p_.start, 0.0, -1, {}, false});
    best_[key(p_.start)] = 0.0;
    open_.push({p_.weight * heuristic(p_.start), 0});
    while (!open_.empty()) {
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
      if (node.g > best_[key(node.q)] + 1e-12) continue;
      ++result.expansions;
      result.work += static_cast<long long>(inputs_.size());
      const double to_goal = (node.q.head<2>() - p_.goal.head<2>()).norm();
      if (to_goal <= reach_ && result.expansions % kShotInterval == 1) {
        ++result.shots;
        std::vector<InputSegment> shot;
        if (this->shot(node.q, to_goal, shot)) {
          std::vector<InputSegment> segments = chain(at);
          segments.insert(segments.end(), shot.begin(), shot.end());
          if (!p_.accept || p_.accept(segments)) {
            // The first route, then as many expansions again for a cheaper one (the planner
            // keeps the cheapest it accepted).
            if (!result.found) last_ = 2 * result.expansions + kExtraExpansions;
            result.found = true;
            result.segments = std::move(segments);
          } else {
            ++result.refused;
          }
        }
      }
      if (result.found && result.expansions >= last_) return result;
      for (const Vec& u : inputs_) {
        Vec child;
        double cost = 0.0;
        bool backward = false;
        InputSegment segment;
        if (!drive(node.q, u, child, segment, cost, backward)) continue;
        const bool cusp = node.parent >= 0 && node.backward != backward;
        const double g = node.g + cost + (cusp ? kCuspCost * p_.primitive : 0.0);
        const std::uint64_t k = key(child);
        const auto it = best_.find(k);
        if (it != best_.end() && it->second <= g) continue;
        best_[k] = g;
        nodes_.push_back(Node{child, g, at, segment, backward});
        open_.push({g + p_.weight * heuristic(child), static_cast<int>(nodes_.size()) - 1});
      }
    }
    if (result.found) return result;
    if (result.message.empty()) {
      result.message = "the search ran out of configurations to expand";
      result.exhausted = true;
    }
    return result;
  }

 private:
  std::uint64_t key(ConstVecRef q) const {
    CellHash h;
    h.addPose(q, p_.cell, p_.headings);
    for (int i = 3; i < n_; ++i) {
      const bool angle = std::find(p_.angles.begin(), p_.angles.end(), i) != p_.angles.end();
      h.add(static_cast<long long>(std::floor((angle ? wrap(q[i]) : q[i]) / p_.bin)));
    }
    return h.value();
  }

  double heuristic(ConstVecRef q) const {
    const double h = p_.distance ? (*p_.distance)(Vec2(q[0], q[1])) : kInf;
    if (std::isfinite(h)) return h;
    return 3.0 * (q.head<2>() - p_.goal.head<2>()).norm();
  }

  /// Every configuration along the first `cells` cells of the samples (columns), tested;
  /// the cost and the direction of the motion.
  bool test(const Mat& samples, int cells, double& cost, bool& backward) const {
    cost = 0.0;
    backward = false;
    for (int j = 0; j < cells; ++j) {
      const Vec a = samples.col(j), b = samples.col(j + 1);
      const double step = p_.motion(a, b);
      const bool back = reversing(a, b);
      if (back && !p_.reverse) return false;
      backward = backward || back;
      cost += step * (back ? p_.reverse_penalty : 1.0);
      const int m = std::max(1, static_cast<int>(std::ceil(step / p_.resolution)));
      for (int i = 1; i <= m; ++i) {
        const double t = static_cast<double>(i) / m;
        const Vec x = i == m ? b : Vec((1.0 - t) * a + t * b);
        if (!p_.valid(x)) return false;
        if (back && p_.may_reverse && !p_.may_reverse(x)) return false;
      }
    }
    return true;
  }

  /// One primitive from q: constant inputs u until the bodies have moved `primitive`
  /// (integrated a chunk of cells at a time: a cell depends on its start alone).
  bool drive(ConstVecRef q, const Vec& u, Vec& end, InputSegment& segment, double& cost,
             bool& backward) const {
    const int chunk = std::min(max_cells_, std::max(1, static_cast<int>(std::ceil(p_.primitive / p_.step))));
    Mat samples(n_, max_cells_ + 1);
    samples.col(0) = q;
    int cells = 0, integrated = 0;
    double moved = 0.0;
    while (cells < max_cells_ && moved < p_.primitive) {
      if (cells == integrated) {
        const int more = std::min(chunk, max_cells_ - integrated);
        const Path piece = integrateInputs(*p_.model, samples.col(integrated),
                                           {InputSegment{u, more * p_.step}}, p_.step);
        samples.middleCols(integrated, more + 1) = piece.samples();
        integrated += more;
      }
      moved += p_.motion(samples.col(cells), samples.col(cells + 1));
      ++cells;
    }
    if (!(moved > 1e-9)) return false;  // nothing moves: the node's own cell
    if (!test(samples, cells, cost, backward)) return false;
    end = samples.col(cells);
    segment = InputSegment{u, cells * p_.step};
    return true;
  }

  bool shot(ConstVecRef q, double to_goal, std::vector<InputSegment>& out) const {
    const int k = p_.model->k();
    const int pieces = std::max(kShotPieces, (n_ + k - 1) / k + 3);
    for (double factor : kShotLengths) {
      const double length = factor * std::max(to_goal, p_.primitive);
      const int cells = std::max(2, static_cast<int>(std::lround(length / (pieces * p_.step))));
      std::vector<InputSegment> segs;
      try {
        segs = shoot(*p_.model, q, p_.goal, p_.angles, pieces, cells, p_.step);
      } catch (const std::exception&) {
        continue;  // the integration diverged
      }
      if (segs.empty()) continue;
      const Path path = integrateInputs(*p_.model, q, segs, p_.step);
      double cost = 0.0;
      bool backward = false;
      if (!test(path.samples(), path.cells(), cost, backward)) continue;
      out = std::move(segs);
      return true;
    }
    return false;
  }

  std::vector<InputSegment> chain(int at) const {
    std::vector<InputSegment> segments;
    for (int i = at; nodes_[static_cast<std::size_t>(i)].parent >= 0;
         i = nodes_[static_cast<std::size_t>(i)].parent)
      segments.push_back(nodes_[static_cast<std::size_t>(i)].segment);
    std::reverse(segments.begin(), segments.end());
    return segments;
  }

  const FieldSearchProblem& p_;
  int n_;
  std::vector<Vec> inputs_;
  int max_cells_ = 1;
  double reach_ = 0.0;
  long long last_ = 0;  ///< the expansion after which a search that found a route ends
  std::vector<Node> nodes_;
  std::unordered_map<std::uint64_t, double> best_;
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open_;
};

}  // namespace

FieldSearchResult fieldSearch(const FieldSearchProblem& problem) {
  return FieldSearch(problem).run();
}

}  // namespace pathdeform::planning
