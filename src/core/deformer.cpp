#include "pathdeform/deformer.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <array>
#include <chrono>
#include <cstdint>
#include <cmath>
#include <sstream>

namespace pathdeform {

std::string to_string(Status status) {
  switch (status) {
    case Status::CollisionFree:
      return "collision_free";
    case Status::MaxIterations:
      return "max_iterations";
    case Status::TimeBudget:
      return "time_budget";
    case Status::Stalled:
      return "stalled";
    case Status::EndpointInCollision:
      return "endpoint_in_collision";
    case Status::RankDeficient:
      return "rank_deficient";
    case Status::NumericalFailure:
      return "numerical_failure";
    case Status::InvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

std::string to_string(Direction direction) {
  return direction == Direction::Optimal ? "optimal" : "simple";
}

std::string to_string(TangentialGradient mode) {
  return mode == TangentialGradient::Remove ? "remove" : "keep";
}

std::string DeformationSettings::validate() const {
  // Every range keeps the arithmetic finite: 1/d0^2 and 1/d1 stay far from overflow, a step
  // of eta_max stays within the linearisation's reach, the budgets are bounded integers.
  const auto within = [](double v, double lo, double hi) {
    return std::isfinite(v) && v >= lo && v <= hi;
  };
  std::ostringstream why;
  if (fourier_order < 1 || fourier_order > 100)
    why << "fourier_order: must be in [1, 100] (got " << fourier_order << ")";
  else if (!within(d0, 1e-4, 100.0))
    why << "d0: must be in [1e-4, 100] m (got " << d0 << ")";
  else if (!within(d1, 0.0, 100.0) || d1 <= d0)
    why << "d1: must be greater than d0 and at most 100 m (got " << d1 << ")";
  else if (!within(eta_max, 1e-9, 1.0) || eta_max <= 0.0)
    why << "eta_max: must be in (0, 1] (got " << eta_max << ")";
  else if (!(std::isfinite(alpha) && alpha >= 0.0 && alpha <= 1.0))
    why << "alpha: must be in [0, 1] (got " << alpha << ")";
  else if (!(std::isfinite(clearance) && clearance >= 0.0 && clearance < d1))
    why << "clearance: must be in [0, d1) (got " << clearance << ")";
  else if (!within(admissibility_tolerance, 1e-12, 1.0))
    why << "admissibility_tolerance: must be in [1e-12, 1] per unit of s (got "
        << admissibility_tolerance << ")";
  else if (max_iterations < 1 || max_iterations > 10000000)
    why << "max_iterations: must be in [1, 10000000] (got " << max_iterations << ")";
  else if (!(time_budget > 0.0))
    why << "time_budget: must be positive (got " << time_budget << ")";
  else if (stall_iterations < 1)
    why << "stall_iterations: must be at least 1 (got " << stall_iterations << ")";
  else if (!(std::isfinite(rank_tolerance) && rank_tolerance >= 0.0 && rank_tolerance < 1.0))
    why << "rank_tolerance: must be in [0, 1) (got " << rank_tolerance << ")";
  else if (!within(bound_d0, 1e-6, 10.0) || bound_d0 <= 0.0)
    why << "bound_d0: must be in (0, 10] rad (got " << bound_d0 << ")";
  else if (!within(bound_d1, 0.0, 10.0) || bound_d1 <= bound_d0)
    why << "bound_d1: must be greater than bound_d0 and at most 10 rad (got " << bound_d1 << ")";
  return why.str();
}

// Every buffer of one iteration of Table I (spec §12), sized once per path size.
struct Deformer::Workspace {
  int n = 0, k = 0, N = 0, p = 0;
  double margin = 0.0;      // stop-test margin in use
  Mat u;                    // n x N cell inputs
  Mat Phi, Gamma;           // n x (n N): propagators of the implicit midpoint scheme (spec §8)
  Mat E;                    // n (N+1) x p: E_i(s_j), node j in rows j n .. j n + n - 1
  Mat W;                    // n (N+1) x p: sqrt(omega_j) E_i(s_j)
  Mat eta1;                 // n x (N+1)
  Mat eta_c, eta_o;         // n x (N+1): correction and obstacle parts of eta
  Mat grad;                 // n x (N+1): grad U(q_j)
  Vec omega;                // N+1 trapezoid weights
  Mat basis;                // k x p basis values at a cell midpoint
  Mat B, A, I, Mlhs, Mrhs;  // n x n scratch
  Vec m, w, gradj;
  Mat L;       // n x p
  Mat LPt;     // p x n: (L P)^T = R^{-T} L^T
  Mat R;       // p x p, upper triangular with positive diagonal, P = R^{-1}
  Mat pinvLP;  // p x n
  Mat pinvL;   // p x n (simple direction)
  Mat US;      // p x n: U S^{-1} of the SVD
  Vec mu, lambda0_perp, lambda_c, lambda_o, lambda, tmp_p, tmp_n, eta1_end;
  // Potential at the nodes (grad before the tangential projection), and the cache key.
  Mat grad_raw, cache_q;
  Mat within_bounds;  // n x (N+1): the last iterate whose samples all keep the bounds
  Mat q_prev;         // n x (N+1): the path before the update, for a step that adds a cusp
  int ref_cusps = 0, ref_first = 0, ref_last = 0;  // the reference motion (prepare)
  Vec U, U_monitor, clear;
  bool cache_valid = false;
  std::uint64_t cache_points = 0;
  // How long an iteration on this path size takes [s]: the longest recent one (it decays by
  // 5 % per iteration), to tell whether the next one fits in the time budget.
  double iteration_seconds = 0.0;
  Mat basis_raw;             // p x N: e_i at the cell midpoints, for basis_length
  Mat basis_values;          // p x N: basis_raw, the speed inputs' masked on still cells
  std::vector<int> basis_component;  // p: the input each e_i drives
  double basis_length = -1.0;        // S the values were computed for
  bool mask_stale = true;            // basis_values to be rebuilt from basis_raw
  // prevent_new_cusps, from the path prepare() saw: per cell, the direction of frame 0's
  // travel (+1, -1; 0 for a cell that does not move: a turn on the spot, a stop); the mean
  // |displacement along the heading| of the moving cells; which inputs move frame 0's origin.
  std::vector<int> cell_dir;
  double along_scale = 0.0;
  std::vector<char> speed_input;
  Eigen::PartialPivLU<Mat> lu;
  Eigen::HouseholderQR<Mat> qr;
  Eigen::JacobiSVD<Mat> svd;

  void resize(int n_, int k_, int N_, int p_) {
    n = n_, k = k_, N = N_, p = p_;
    u.resize(n, N);
    Phi.resize(n, n * N);
    Gamma.resize(n, n * N);
    E.resize(n * (N + 1), p);
    W.resize(n * (N + 1), p);
    eta1.resize(n, N + 1);
    eta_c.resize(n, N + 1);
    eta_o.resize(n, N + 1);
    grad.resize(n, N + 1);
    omega.resize(N + 1);
    basis.resize(k, p);
    basis_raw.resize(p, N), basis_values.resize(p, N);
    cell_dir.assign(static_cast<std::size_t>(N), 0);
    speed_input.assign(static_cast<std::size_t>(k), 0);
    grad_raw.resize(n, N + 1), cache_q.resize(n, N + 1), within_bounds.resize(n, N + 1);
    q_prev.resize(n, N + 1);
    U.resize(N + 1), U_monitor.resize(N + 1), clear.resize(N + 1);
    cache_valid = false;
    basis_length = -1.0;
    mask_stale = true;
    B.resize(n, n), A.resize(n, n), Mlhs.resize(n, n), Mrhs.resize(n, n);
    I = Mat::Identity(n, n);
    m.resize(n), w.resize(n), gradj.resize(n);
    L.resize(n, p), LPt.resize(p, n), R.resize(p, p), pinvLP.resize(p, n), pinvL.resize(p, n);
    US.resize(p, n);
    mu.resize(p), lambda0_perp.resize(p), lambda_c.resize(p), lambda_o.resize(p);
    lambda.resize(p), tmp_p.resize(p), tmp_n.resize(n), eta1_end.resize(n);
    lu = Eigen::PartialPivLU<Mat>(n);
    qr = Eigen::HouseholderQR<Mat>(n * (N + 1), p);
    svd = Eigen::JacobiSVD<Mat>(p, n, Eigen::ComputeThinU | Eigen::ComputeThinV);
  }
};

namespace {

// Frame 0's displacement over a cell, from configuration a to b: along its heading at a (the
// sign pathMotion reads, path.hpp) and in all (the origin's displacement) [m].
struct CellMotion {
  double along = 0.0, moved = 0.0;
};

constexpr double kStill = 1e-9;  // [m] pathMotion's default `still`

template <class A, class B>
CellMotion cellMotion(const KinematicModel& model, const A& a, const B& b, FrameJacobian& J) {
  const Pose2 Xa = model.framePose(0, a, J);
  const Pose2 Xb = model.framePose(0, b, J);
  const Vec2 d = Xb.origin - Xa.origin;
  return {d.dot(Vec2(std::cos(Xa.heading), std::sin(Xa.heading))), d.norm()};
}

// How frame 0 travels along the samples, by pathMotion's rule: a cell moves forward or
// backward by the sign of its displacement along frame 0's heading at its start; a cell whose
// origin moves less than 1e-9 m carries no direction. Allocates nothing.
struct Travel {
  int cusps = 0;
  int first = 0, last = 0;  // directions of the first and last moving cells (0: none moves)
};

Travel travel(const KinematicModel& model, const Mat& q) {
  Travel t;
  FrameJacobian J(3, model.n());
  Pose2 a = model.framePose(0, q.col(0), J);
  for (int j = 0; j + 1 < q.cols(); ++j) {
    const Pose2 b = model.framePose(0, q.col(j + 1), J);
    const Vec2 d = b.origin - a.origin;
    const double along = d.dot(Vec2(std::cos(a.heading), std::sin(a.heading)));
    a = b;
    if (d.norm() < kStill) continue;
    const int dir = along >= 0.0 ? 1 : -1;
    if (t.last != 0 && dir != t.last) ++t.cusps;
    if (t.first == 0) t.first = dir;
    t.last = dir;
  }
  return t;
}

}  // namespace

Deformer::Deformer(const KinematicModel& model, std::vector<Body> bodies,
                   DeformationSettings settings)
    : model_(model),
      bodies_(std::move(bodies)),
      settings_(settings),
      basis_(model.k(), std::max(settings.fourier_order, 0)),
      potential_(model, bodies_, PotentialShape{settings.d0, settings.d1}, settings.inside),
      bound_potential_(model.bounds(), PotentialShape{settings.bound_d0, settings.bound_d1}),
      ws_(std::make_unique<Workspace>()) {
  const std::string why = settings_.validate();
  if (!why.empty()) throw std::invalid_argument("deformation settings: " + why);
  if (model.n() > kMaxDimension)
    throw std::invalid_argument("model: n above " + std::to_string(kMaxDimension));
  for (const Body& b : bodies_)
    if (b.frame < 0 || b.frame >= model.frameCount() || !isConvexCounterClockwise(b.polygon))
      throw std::invalid_argument(
          "body: needs a valid frame and a convex counter-clockwise polygon");
  for (const Body& b : bodies_) {
    double r = 0.0;
    for (const Vec2& v : b.polygon) r = std::max(r, v.norm());
    body_radius_.push_back(r);
  }
  ws_->margin = settings_.clearance;
}

Deformer::~Deformer() = default;
Deformer::Deformer(Deformer&&) noexcept = default;

void Deformer::prepare(const Path& path) {
  const auto fits = [&](const Workspace& w) {
    return w.n == path.n() && w.N == path.cells() && w.p == basis_.size();
  };
  if (!fits(*ws_)) {
    // [I] Workspaces of the last few path sizes are kept: the reactive loop deforms intervals
    // of a few lengths over and over, and returning to one allocates nothing.
    constexpr std::size_t kKept = 8;
    auto found = std::find_if(spare_.begin(), spare_.end(),
                              [&](const std::unique_ptr<Workspace>& w) { return fits(*w); });
    std::unique_ptr<Workspace> next;
    if (found != spare_.end()) {
      next = std::move(*found);
      spare_.erase(found);
    } else if (spare_.size() >= kKept) {
      next = std::move(spare_.front());  // the least recently used
      spare_.erase(spare_.begin());
    } else {
      next = std::make_unique<Workspace>();
    }
    spare_.push_back(std::move(ws_));
    ws_ = std::move(next);
    if (!fits(*ws_)) ws_->resize(model_.n(), model_.k(), path.cells(), basis_.size());
    ws_->margin = settings_.clearance;
  }
  Workspace& ws = *ws_;
  const double h = path.step();
  ws.cache_valid = false;
  ws.omega.setConstant(h);
  ws.omega[0] = ws.omega[ws.N] = 0.5 * h;  // trapezoid, spec §8.4
  if (settings_.prevent_new_cusps) prepareTravel(path);
}

void Deformer::prepareTravel(const Path& path) {
  Workspace& ws = *ws_;
  const Mat& q = path.samples();
  const Travel ref = travel(model_, q);
  ws.ref_cusps = ref.cusps, ws.ref_first = ref.first, ws.ref_last = ref.last;
  FrameJacobian J(3, ws.n);
  double sum = 0.0;
  int moving = 0;
  for (int j = 0; j < ws.N; ++j) {
    const CellMotion c = cellMotion(model_, q.col(j), q.col(j + 1), J);
    ws.cell_dir[j] = c.moved < kStill ? 0 : (c.along >= 0.0 ? 1 : -1);
    if (ws.cell_dir[j] != 0) sum += std::abs(c.along), ++moving;
  }
  ws.along_scale = moving > 0 ? sum / moving : 0.0;
  // A cell that barely moves along the heading (below 1e-3 of the mean) counts as still: the
  // barrier could not hold its direction, the mask of iterate() keeps it from moving.
  for (int j = 0; j < ws.N; ++j)
    if (ws.cell_dir[j] != 0 &&
        std::abs(cellMotion(model_, q.col(j), q.col(j + 1), J).along) < 1e-3 * ws.along_scale)
      ws.cell_dir[j] = 0;
  // The inputs whose fields move frame 0's origin (u_1 of the built-in models).
  Mat& B = ws.B;
  model_.fields(q.col(0), B);
  model_.framePose(0, q.col(0), J);
  for (int i = 0; i < ws.k; ++i)
    ws.speed_input[i] = moving > 0 && (J.topRows(2) * B.col(i)).norm() > 1e-9;
  ws.mask_stale = true;
}

double Deformer::clearance(ConstVecRef q, const ObstaclePoints& obstacles, double cap) const {
  return potential_.clearance(obstacles, q, cap);
}

int Deformer::collidingSamples(const Path& path, const ObstaclePoints& obstacles,
                               double* min_clearance) const {
  int count = 0;
  double lowest = settings_.d1;
  const double margin = ws_->margin;
  for (int j = 0; j < path.sampleCount(); ++j) {
    const double c = potential_.clearance(obstacles, path.sample(j), settings_.d1);
    lowest = std::min(lowest, c);
    if (c < margin || !bound_potential_.satisfied(path.sample(j))) ++count;
  }
  if (min_clearance) *min_clearance = lowest;
  return count;
}

namespace {

// Steps 1-3 of Table I (spec §8, §12) for configuration dimension Nd (or Eigen::Dynamic):
// per cell u = B^{-1} dq/h, A, Phi = (I - h/2 A)^{-1} (I + h/2 A), Gamma = h (I - h/2 A)^{-1} B;
// then eta_1 (v_perp = -alpha u_perp, (24)-(25)) and E_i ((26)-(27)). WS is the deformer's
// workspace (deduced, so that its private name need not be spelled). Returns max |u_perp|.
// Rows j n .. j n + n - 1 of a column: node j's block, fixed-size when Nd is.
template <int Nd, class V>
auto node(V&& v, int j, int n) {
  if constexpr (Nd == Eigen::Dynamic)
    return v.segment(static_cast<Eigen::Index>(j) * n, n);
  else
    return v.template segment<Nd>(static_cast<Eigen::Index>(j) * n);
}

// MaxN: for a dynamic n, the largest it may be, so that the cell matrices, the LU and its
// solves live on the stack (no allocation in an iteration, tests/perf).
template <int Nd, int MaxN = Nd, class WS>
double propagate(const KinematicModel& model, WS& ws, const Mat& q, double h, double alpha) {
  using MatN = Eigen::Matrix<double, Nd, Nd, 0, MaxN, MaxN>;
  using VecN = Eigen::Matrix<double, Nd, 1, 0, MaxN, 1>;
  const int n = ws.n, k = ws.k, N = ws.N, p = ws.p;
  double max_u_perp = 0.0;
  MatN B(n, n), A(n, n), Mlhs(n, n), Mrhs(n, n);
  VecN w(n);
  Eigen::PartialPivLU<MatN> lu(n);
  for (int j = 0; j < N; ++j) {
    ws.m = 0.5 * (q.col(j) + q.col(j + 1));
    model.fields(ws.m, ws.B);
    B = ws.B;
    lu.compute(B);
    w = (q.col(j + 1) - q.col(j)) / h;
    ws.u.col(j) = lu.solve(w);
    max_u_perp = std::max(max_u_perp, ws.u.col(j).tail(n - k).norm());
    model.contractedJacobian(ws.m, ws.u.col(j), ws.A);  // all n inputs, spec §2.4
    A = ws.A;
    Mlhs = MatN::Identity(n, n) - (0.5 * h) * A;
    Mrhs = MatN::Identity(n, n) + (0.5 * h) * A;
    if constexpr (Nd == Eigen::Dynamic) {
      lu.compute(Mlhs);
      ws.Phi.middleCols(j * n, n) = lu.solve(Mrhs);
      ws.Gamma.middleCols(j * n, n) = h * lu.solve(B);
    } else {
      // I - h/2 A is the identity to O(h): its closed-form inverse (cofactors for n <= 4) is
      // as accurate as a factorisation here, and far cheaper than two triangular solves.
      const MatN Minv = Mlhs.inverse();
      ws.Phi.middleCols(j * n, n).noalias() = Minv * Mrhs;
      ws.Gamma.middleCols(j * n, n).noalias() = h * (Minv * B);
    }
  }

  ws.eta1.col(0).setZero();
  ws.E.topRows(n).setZero();
  MatN Phi(n, n), Gamma(n, n);
  for (int j = 0; j < N; ++j) {
    Phi = ws.Phi.middleCols(j * n, n);
    Gamma = ws.Gamma.middleCols(j * n, n);
    w.head(k).setZero();
    w.tail(n - k) = -alpha * ws.u.col(j).tail(n - k);
    ws.eta1.col(j + 1).noalias() = Phi * ws.eta1.col(j);
    ws.eta1.col(j + 1).noalias() += Gamma * w;
    // E(j+1) = Phi E(j) + Gamma_k e(s_{j+1/2}); each e_i drives one input component.
    for (int i = 0; i < p; ++i) {
      auto next = node<Nd>(ws.E.col(i), j + 1, n);
      next.noalias() = Phi * node<Nd>(ws.E.col(i), j, n);
      next += Gamma.col(ws.basis_component[i]) * ws.basis_values(i, j);
    }
  }
  return max_u_perp;
}

}  // namespace

IterationReport Deformer::iterate(Path& path, const ObstaclePoints& obstacles) {
  Workspace& ws = *ws_;
  const int n = ws.n, N = ws.N, p = ws.p;
  const double h = path.step(), S = path.length();
  Mat& q = path.samples();
  IterationReport rep;

  // The basis values at the cell midpoints depend on N and S only: computed once per length.
  if (ws.basis_length != S) {
    ws.basis_component.resize(static_cast<std::size_t>(p));
    for (int i = 0; i < p; ++i) ws.basis_component[i] = basis_.component(i);
    for (int j = 0; j < N; ++j)
      for (int i = 0; i < p; ++i) ws.basis_raw(i, j) = basis_.value(i, (j + 0.5) * h, S);
    ws.basis_length = S;
    ws.mask_stale = true;
  }
  if (ws.mask_stale) {
    ws.basis_values = ws.basis_raw;
    // [I] prevent_new_cusps: the speed inputs' perturbations vanish on the cells where frame 0
    // does not move (turns on the spot, stops). There A = 0 and frame 0's origin moves only by
    // the speed inputs, so those cells stay still to first order: a turn on the spot never
    // creeps backward, which no smaller step could prevent (the creep is linear in the step).
    if (settings_.prevent_new_cusps)
      for (int j = 0; j < N; ++j)
        if (ws.cell_dir[j] == 0)
          for (int i = 0; i < p; ++i)
            if (ws.speed_input[ws.basis_component[i]]) ws.basis_values(i, j) = 0.0;
    ws.mask_stale = false;
  }

  // 1-3. Cell inputs and propagators, eta_1 and the E_i, with fixed-size matrices for the
  // dimensions 3 and 4: the same operations, without dynamic-size overhead; up to
  // kMaxDimension, dynamic sizes on the stack.
  double max_u_perp = 0.0;
  if (n == 4)
    max_u_perp = propagate<4>(model_, ws, q, h, settings_.alpha);
  else if (n == 3)
    max_u_perp = propagate<3>(model_, ws, q, h, settings_.alpha);
  else if (n <= kMaxDimension)  // the articulated models, up to a car with 10 trailers
    max_u_perp = propagate<Eigen::Dynamic, kMaxDimension>(model_, ws, q, h, settings_.alpha);
  else
    max_u_perp = propagate<Eigen::Dynamic>(model_, ws, q, h, settings_.alpha);
  rep.max_u_perp = max_u_perp;

  // 4. Potential and its gradient at the nodes (obstacles (29)-(30) + coordinate bounds).
  // 5. mu_i = int grad U^T E_i ds.
  // The stop test of the previous iteration evaluated the potential on this very path: reuse
  // it when neither the path nor the obstacle set changed since.
  const bool cached = ws.cache_valid && ws.cache_points == obstacles.version() &&
                      ws.cache_q.cols() == q.cols() && ws.cache_q == q;
  if (!cached) evaluatePotential(q, obstacles);
  ws.cache_valid = false;
  for (int j = 0; j <= N; ++j) {
    ws.gradj = ws.grad_raw.col(j);
    if (settings_.tangential_gradient == TangentialGradient::Remove && j > 0 && j < N) {
      // [I] Remove the gradient's component along the path: moving samples along the path
      // (re-parameterisation) then earns nothing, so the descent bends the geometry instead
      // of crowding samples away from obstacles (spec §15.1).
      ws.w = q.col(j + 1) - q.col(j - 1);
      const double t2 = ws.w.squaredNorm();
      if (t2 > 0.0) ws.gradj -= (ws.gradj.dot(ws.w) / t2) * ws.w;
    }
    ws.grad.col(j) = ws.omega[j] * ws.gradj;  // weighted for mu
    rep.potential += ws.omega[j] * ws.U[j];
    rep.potential_monitor += ws.omega[j] * ws.U_monitor[j];
  }
  if (settings_.prevent_new_cusps) addTravelBarrier(q, h);
  // mu = sum_j omega_j E(s_j)^T grad U(q_j) = E^T (omega grad), the nodes stacked: one product.
  const Eigen::Map<const Vec> weighted_grad(ws.grad.data(), ws.grad.size());
  ws.mu.noalias() = ws.E.transpose() * weighted_grad;
  // W = sqrt(omega) E: the trapezoid weights are h inside and h/2 at the two ends.
  ws.W = std::sqrt(ws.omega[1 % (N + 1)]) * ws.E;
  ws.W.topRows(n) = std::sqrt(ws.omega[0]) * ws.E.topRows(n);
  ws.W.bottomRows(n) = std::sqrt(ws.omega[N]) * ws.E.bottomRows(n);

  // A non-finite response or gradient (a singular field matrix, an overflowing potential)
  // is a numerical failure, not a rank question.
  if (!ws.W.allFinite() || !ws.mu.allFinite()) {
    rep.updated = false;
    rep.eta_norm = std::numeric_limits<double>::quiet_NaN();
    return rep;
  }

  // 6. P from Householder QR of the weighted responses: R^T R = G, P = R^{-1} (spec §12).
  // Fewer stacked node rows than basis functions (a path of a few cells, a high order): G
  // has rank n (N+1) < p, there is no P.
  if (ws.W.rows() < p) {
    rep.updated = false;
    return rep;
  }
  ws.qr.compute(ws.W);
  ws.R = ws.qr.matrixQR().topRows(p).triangularView<Eigen::Upper>();
  for (int i = 0; i < p; ++i)
    if (ws.R(i, i) < 0.0) ws.R.row(i) *= -1.0;
  const auto Rup = ws.R.triangularView<Eigen::Upper>();                // R
  const auto RtLow = ws.R.transpose().triangularView<Eigen::Lower>();  // R^T

  // 7. L = [E_1(S) .. E_p(S)], (LP)^T = R^{-T} L^T, its SVD and pseudo-inverse.
  ws.L = ws.E.bottomRows(n);
  ws.eta1_end = ws.eta1.col(N);
  ws.LPt = ws.L.transpose();
  RtLow.solveInPlace(ws.LPt);
  ws.svd.compute(ws.LPt);
  const auto& sv = ws.svd.singularValues();
  rep.sigma_min = sv.minCoeff();
  const double sigma_max = sv.maxCoeff();
  const double r_diag_min = ws.R.diagonal().minCoeff(), r_diag_max = ws.R.diagonal().maxCoeff();
  if (!(rep.sigma_min > settings_.rank_tolerance * sigma_max) ||
      !(r_diag_min > 1e-14 * r_diag_max)) {
    rep.updated = false;  // the endpoints cannot be held (spec §5.5)
    return rep;
  }
  // (LP)^+ = U S^{-1} V^T where LP^T = U S V^T (thin).
  ws.US.noalias() = ws.svd.matrixU() * sv.cwiseInverse().asDiagonal();  // no temporary
  ws.pinvLP.noalias() = ws.US * ws.svd.matrixV().transpose();

  // 8. lambda = lambda_c + lambda_o (spec §5.4, §7.3).
  if (settings_.direction == Direction::Optimal) {
    ws.lambda0_perp = -ws.mu;  // lambda^0 = -mu; lambda^perp_0 = P^T lambda^0 = R^{-T} lambda^0
    RtLow.solveInPlace(ws.lambda0_perp);
    ws.lambda_c.noalias() = -ws.pinvLP * ws.eta1_end;           // -(LP)^+ eta_1(S)
    ws.tmp_n.noalias() = ws.LPt.transpose() * ws.lambda0_perp;  // (LP) lambda^perp_0
    ws.lambda_o = ws.lambda0_perp;
    ws.lambda_o.noalias() -= ws.pinvLP * ws.tmp_n;  // (I - (LP)^+ LP) lambda^perp_0
    Rup.solveInPlace(ws.lambda_c);                  // back to E-coordinates: P = R^{-1}
    Rup.solveInPlace(ws.lambda_o);
  } else {
    // Simple projected direction with the raw L^+ (spec §5.2).
    ws.LPt = ws.L.transpose();
    ws.svd.compute(ws.LPt);
    const auto& s2 = ws.svd.singularValues();
    rep.sigma_min = s2.minCoeff();
    if (!(rep.sigma_min > settings_.rank_tolerance * s2.maxCoeff())) {
      rep.updated = false;
      return rep;
    }
    ws.US.noalias() = ws.svd.matrixU() * s2.cwiseInverse().asDiagonal();
    ws.pinvL.noalias() = ws.US * ws.svd.matrixV().transpose();
    ws.lambda_c.noalias() = -ws.pinvL * ws.eta1_end;
    ws.tmp_n.noalias() = ws.L * ws.mu;
    ws.lambda_o = -ws.mu;
    ws.lambda_o.noalias() += ws.pinvL * ws.tmp_n;  // (I - L^+ L) lambda^0
  }
  ws.lambda = ws.lambda_c + ws.lambda_o;
  ws.tmp_n = ws.eta1_end;
  ws.tmp_n.noalias() += ws.L * ws.lambda;
  rep.boundary_residual = ws.tmp_n.norm();
  rep.predicted_decrease = ws.mu.dot(ws.lambda_o);

  // 9. eta = eta_1 + sum lambda_i E_i, split into correction and obstacle parts.
  double norm_c = 0.0, norm_o = 0.0, norm = 0.0;
  {
    // The nodes stacked (n x (N+1) column-major is the stacked vector): two products.
    Eigen::Map<Vec> eta_c(ws.eta_c.data(), ws.eta_c.size()), eta_o(ws.eta_o.data(), ws.eta_o.size());
    eta_c = Eigen::Map<const Vec>(ws.eta1.data(), ws.eta1.size());
    eta_c.noalias() += ws.E * ws.lambda_c;
    eta_o.noalias() = ws.E * ws.lambda_o;
  }
  for (int j = 0; j <= N; ++j) {
    norm_c = std::max(norm_c, ws.eta_c.col(j).norm());
    norm_o = std::max(norm_o, ws.eta_o.col(j).norm());
    norm = std::max(norm, (ws.eta_c.col(j) + ws.eta_o.col(j)).norm());
  }
  rep.eta_norm = norm;
  // std::max above drops a NaN norm: test the directions themselves.
  if (!std::isfinite(norm) || !ws.lambda.allFinite() || !ws.eta_c.allFinite() ||
      !ws.eta_o.allFinite()) {
    rep.updated = false;
    rep.eta_norm = std::numeric_limits<double>::quiet_NaN();
    return rep;
  }

  // 10-11. Step control (6) and update (5); decoupled steps of spec §7.3 when asked.
  const double eta_max = settings_.eta_max;
  double step_c, step_o;
  if (settings_.decoupled_correction) {
    step_c = norm_c > eta_max ? eta_max / norm_c : 1.0;
    step_o = norm_o > eta_max ? eta_max / norm_o : 1.0;
  } else {
    step_c = step_o = norm > eta_max ? eta_max / norm : 1.0;
  }
  // eta(0) = 0 exactly and eta(S) = 0 to round-off: the endpoints are left untouched.
  if (settings_.prevent_new_cusps) ws.q_prev = q;
  for (int j = 1; j < N; ++j) q.col(j) += step_c * ws.eta_c.col(j) + step_o * ws.eta_o.col(j);
  if (settings_.prevent_new_cusps) {
    // [I] A step that adds a cusp, or reverses the first or last moving cell (a cusp where the
    // interval joins the rest of the path), is halved; past 12 halvings it is refused.
    constexpr int kMaxHalvings = 12;
    const auto addsCusp = [&]() {
      const Travel t = travel(model_, q);
      return t.cusps > ws.ref_cusps || (ws.ref_first != 0 && t.first != ws.ref_first) ||
             (ws.ref_last != 0 && t.last != ws.ref_last);
    };
    while (addsCusp()) {
      if (rep.cusp_halvings == kMaxHalvings) {
        q = ws.q_prev;
        rep.cusp_refused = true;
        rep.updated = false;
        return rep;
      }
      ++rep.cusp_halvings;
      step_c *= 0.5;
      step_o *= 0.5;
      for (int j = 1; j < N; ++j)
        q.col(j) = ws.q_prev.col(j) + step_c * ws.eta_c.col(j) + step_o * ws.eta_o.col(j);
    }
  }
  rep.step = step_o;
  rep.correction_step = step_c;

  // Stop test: the potential's smallest signed distance is clearance(q, d1) (the same closest
  // points), so one pass gives the test and the next iteration's potential.
  const double* clear = evaluatePotential(q, obstacles);
  int colliding = 0;
  double lowest = settings_.d1;
  for (int j = 0; j <= N; ++j) {
    lowest = std::min(lowest, clear[j]);
    if (clear[j] < ws.margin || !bound_potential_.satisfied(q.col(j))) ++colliding;
  }
  rep.colliding_samples = colliding;
  rep.min_clearance = lowest;
  if (colliding == 0) successTest(path, obstacles, clear, rep);
  ws.cache_q = q;
  ws.cache_points = obstacles.version();
  ws.cache_valid = true;
  return rep;
}

void Deformer::addTravelBarrier(const Mat& q, double h) {
  // [I] prevent_new_cusps: a barrier on frame 0's travel, F = sum_j h w(delta_j) over the cells
  // that moved in the path prepare() saw, delta_j = dir_j a_j / a_mean (a_j: the cell's
  // displacement along frame 0's heading at its start, a_mean: the mean |a_j| of that path).
  // w has the shape of spec §11 (force (29)) with constants (kD0, kD1): nothing while a cell
  // keeps a quarter of the mean motion, a force growing to 1/kD0^2 - 1/(kD0 + kD1)^2 as it
  // stops. As the paper keeps the steering within its bounds with a potential (spec §10), this
  // keeps the speed from falling to zero and changing sign. Without it the minimum-norm
  // direction slows the cells next to the fixed ends (a tighter turn per metre there) until
  // they reverse (issue 12). Its gradient joins the weighted gradient of mu (it is not part of
  // V or V_c).
  Workspace& ws = *ws_;
  if (!(ws.along_scale > 0.0)) return;
  constexpr double kGain = 10.0, kD0 = 0.05, kD1 = 0.25;
  const double g_far = 1.0 / ((kD1 + kD0) * (kD1 + kD0));
  FrameJacobian Ja(3, ws.n), Jb(3, ws.n);
  for (int j = 0; j < ws.N; ++j) {
    const int dir = ws.cell_dir[j];
    if (dir == 0) continue;
    const Pose2 Xa = model_.framePose(0, q.col(j), Ja);
    const Pose2 Xb = model_.framePose(0, q.col(j + 1), Jb);
    const Vec2 heading(std::cos(Xa.heading), std::sin(Xa.heading));
    const Vec2 d = Xb.origin - Xa.origin;
    const double delta = dir * d.dot(heading) / ws.along_scale;
    if (delta >= kD1) continue;
    const double dc = std::max(delta, 0.0);  // past zero: the largest force, as in spec §10
    const double g = 1.0 / ((dc + kD0) * (dc + kD0)) - g_far;
    const double dF_da = -kGain * h * g * dir / ws.along_scale;
    // da/dq_{j+1} = heading^T dO/dq(b), da/dq_j = -heading^T dO/dq(a) + (d . normal) dpsi/dq(a)
    const Vec2 normal(-heading.y(), heading.x());
    ws.grad.col(j + 1).noalias() += dF_da * (Jb.topRows(2).transpose() * heading);
    ws.grad.col(j).noalias() -= dF_da * (Ja.topRows(2).transpose() * heading);
    ws.grad.col(j) += (dF_da * d.dot(normal)) * Ja.row(2).transpose();
  }
}

bool passesSuccessTest(const IterationReport& report, const DeformationSettings& settings) {
  return report.colliding_samples == 0 && report.unproven_cells == 0 &&
         report.end_u_perp >= 0.0 && report.end_u_perp <= settings.admissibility_tolerance;
}

int Deformer::unprovenCells(const Path& path, const ObstaclePoints& obstacles,
                            const double* clear, int* first_cell) const {
  using Small = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxDimension, 1>;
  const Mat& q = path.samples();
  const int n = path.n();
  FrameJacobian J(3, n);
  Small qa(n), qb(n), x(n);
  // Largest motion of a body point between configurations a and b of the interpolation: the
  // frame origins' path measured through the midpoint (two chords, which approach the arc a
  // hitch describes), plus the heading change times the body's radius, with 10 % slack.
  Small mid(n);
  auto motion = [&](const Small& a, const Small& b) {
    mid = 0.5 * (a + b);
    double delta = 0.0;
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      const Pose2 Xa = model_.framePose(bodies_[i].frame, a, J);
      const Pose2 Xm = model_.framePose(bodies_[i].frame, mid, J);
      const Pose2 Xb = model_.framePose(bodies_[i].frame, b, J);
      delta = std::max(delta, (Xm.origin - Xa.origin).norm() + (Xb.origin - Xm.origin).norm() +
                                  body_radius_[i] * std::abs(Xb.heading - Xa.heading));
    }
    return 1.1 * delta;
  };
  constexpr double kFinest = 1e-4;  // [m] of motion: a sub-cell not proven clear below this fails
  constexpr int kStack = 64;
  struct Piece {
    double ta, tb, ca, cb;
  };
  // A point stands for a disc of this radius (a map cell seen by its centre).
  const double extent = obstacles.pointExtent();
  int count = 0;
  if (first_cell) *first_cell = -1;
  // Clearance queries for halving, over all cells: a path near obstacles uses a few per cell.
  long budget = 4096 + 64L * path.cells();
  for (int j = 0; j + 1 < path.sampleCount(); ++j) {
    qa = q.col(j);
    qb = q.col(j + 1);
    const double c0 = std::min(clear[j], clear[j + 1]);
    const double cell_motion = motion(qa, qb);
    if (c0 > extent && c0 - 0.5 * cell_motion > extent) continue;  // nearly every cell
    // The samples' clearances are capped at d1: a long cell far from everything needs them
    // measured up to its motion before it is halved.
    const double cap = std::max(settings_.d1, cell_motion + extent);
    double ca = clear[j], cb = clear[j + 1];
    if (ca >= settings_.d1) ca = potential_.clearance(obstacles, qa, cap);
    if (cb >= settings_.d1) cb = potential_.clearance(obstacles, qb, cap);
    // Halve until every piece is proven clear, or one touches or is too fine to tell.
    std::array<Piece, kStack> stack;
    int top = 0;
    stack[top++] = {0.0, 1.0, ca, cb};
    bool proven = true;
    // A cell that grazes an obstacle by a hair needs about motion / (clearance - extent)
    // pieces: past this many clearance queries it is not proven (found by fuzz_deformer, a
    // cell 1e-12 m clear that took minutes). The deformation then pushes it farther.
    constexpr int kMaxQueries = 4096;
    int queries = 0;
    // The whole test has a budget too (fuzz_deformer again: 256 grazing cells of 4,096
    // queries each took 11 s under ASan): once spent, every cell that needs another query
    // is unproven (the check below).
    while (top > 0 && proven) {
      const Piece piece = stack[--top];
      const double c = std::min(piece.ca, piece.cb);
      if (!(c > extent)) {
        proven = false;
        break;
      }
      qa = q.col(j) + piece.ta * (q.col(j + 1) - q.col(j));
      qb = q.col(j) + piece.tb * (q.col(j + 1) - q.col(j));
      const double delta = motion(qa, qb);
      if (c - 0.5 * delta > extent) continue;
      if (delta < kFinest || top + 2 > kStack || ++queries > kMaxQueries || --budget < 0) {
        proven = false;
        break;
      }
      const double tm = 0.5 * (piece.ta + piece.tb);
      x = q.col(j) + tm * (q.col(j + 1) - q.col(j));
      const double cm = potential_.clearance(obstacles, x, cap);
      stack[top++] = {piece.ta, tm, piece.ca, cm};
      stack[top++] = {tm, piece.tb, cm, piece.cb};
    }
    if (!proven) {
      if (count == 0 && first_cell) *first_cell = j;
      ++count;
    }
  }
  return count;
}

void Deformer::successTest(const Path& path, const ObstaclePoints& obstacles,
                           const double* clear, IterationReport& rep) {
  rep.unproven_cells = unprovenCells(path, obstacles, clear);
  rep.end_u_perp = -1.0;
  if (rep.unproven_cells > 0) return;
  Workspace& ws = *ws_;
  const Mat& q = path.samples();
  const double h = path.step();
  const int n = ws.n, k = ws.k;
  // maxNonholonomicDeviation (path.hpp) on the workspace: max |u_perp| over the cells, divided
  // by min(1, mean |u|) so that the scale of s cannot hide a sideways slide.
  double worst = 0.0, speed = 0.0;
  for (int j = 0; j + 1 < path.sampleCount(); ++j) {
    ws.m = 0.5 * (q.col(j) + q.col(j + 1));
    model_.fields(ws.m, ws.B);
    ws.lu.compute(ws.B);
    ws.w = (q.col(j + 1) - q.col(j)) / h;
    ws.tmp_n = ws.lu.solve(ws.w);
    const double d = ws.tmp_n.tail(n - k).norm();
    if (!std::isfinite(d) || !ws.tmp_n.allFinite()) {
      worst = std::numeric_limits<double>::infinity();
      break;
    }
    worst = std::max(worst, d);
    speed += ws.tmp_n.norm();
  }
  if (worst > 0.0 && std::isfinite(worst))
    worst /= std::min(1.0, speed / std::max(1, path.cells()));
  rep.end_u_perp = worst;
}

const double* Deformer::evaluatePotential(const Mat& q, const ObstaclePoints& obstacles) {
  Workspace& ws = *ws_;
  for (int j = 0; j < q.cols(); ++j) {
    const PotentialValue pv = potential_.evaluate(obstacles, q.col(j), ws.gradj);
    const double Ub = bound_potential_.evaluate(q.col(j), ws.gradj);
    ws.grad_raw.col(j) = ws.gradj;
    ws.U[j] = pv.U + Ub;
    ws.U_monitor[j] = pv.U_monitor + Ub;
    ws.clear[j] = pv.min_distance;
  }
  return ws.clear.data();
}

namespace {

// Which part of the success test a path still fails, for the result's message.
std::string unmet(const IterationReport& rep) {
  std::ostringstream why;
  if (rep.colliding_samples > 0)
    why << rep.colliding_samples << " samples still colliding";
  else if (rep.unproven_cells > 0)
    why << "the motion of " << rep.unproven_cells
        << " cells between their samples is not proven collision-free (a path step too coarse "
           "for the bodies, or a cell passing an obstacle)";
  else
    why << "the path is not admissible: max |u_perp| = " << rep.end_u_perp
        << " above deformation.admissibility_tolerance";
  return why.str();
}

}  // namespace

DeformationResult Deformer::deform(Path& path, const ObstaclePoints& obstacles,
                                   const IterationCallback& callback) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  DeformationResult result;
  if (path.n() != model_.n()) {
    result.status = Status::InvalidInput;
    result.message = "path: configurations have " + std::to_string(path.n()) +
                     " coordinates, the model needs " + std::to_string(model_.n());
    return result;
  }
  if (!path.samples().allFinite()) {
    result.status = Status::InvalidInput;
    result.message = "path: non-finite configuration";
    return result;
  }
  prepare(path);

  // Endpoints: they cannot move, so they must be free; a margin they cannot meet is reduced.
  ws_->margin = settings_.clearance;
  const double extent = obstacles.pointExtent();
  for (int j : {0, path.cells()}) {
    const double c = potential_.clearance(obstacles, path.sample(j), settings_.d1);
    const bool bounds_ok = bound_potential_.satisfied(path.sample(j));
    if (c <= extent || !bounds_ok) {
      result.status = Status::EndpointInCollision;
      if (messages_)
        result.message = std::string(j == 0 ? "the first" : "the last") + " configuration " +
                         (bounds_ok ? "is in collision" : "violates a coordinate bound");
      return result;
    }
    ws_->margin = std::min(ws_->margin, c);
  }
  // Never below what a point stands for: a sample nearer than that may touch a map cell (the
  // endpoints are farther, tested above).
  if (extent > 0.0) ws_->margin = std::max(ws_->margin, extent);

  // The success test on the path as given: it may already be a proof.
  IterationReport initial;
  {
    double* clear = ws_->clear.data();
    int colliding = 0;
    for (int j = 0; j < path.sampleCount(); ++j) {
      clear[j] = potential_.clearance(obstacles, path.sample(j), settings_.d1);
      if (clear[j] < ws_->margin || !bound_potential_.satisfied(path.sample(j))) ++colliding;
    }
    initial.colliding_samples = colliding;
    if (colliding == 0) successTest(path, obstacles, clear, initial);
  }
  if (passesSuccessTest(initial, settings_)) {
    result.status = Status::CollisionFree;
    return result;
  }
  if (static_cast<long>(path.n()) * path.sampleCount() < basis_.size()) {
    result.status = Status::RankDeficient;
    result.message = "the path's " + std::to_string(path.sampleCount()) + " samples of " +
                     std::to_string(path.n()) + " coordinates are fewer than the " +
                     std::to_string(basis_.size()) +
                     " basis functions: lower fourier_order or sample the path more finely";
    return result;
  }
  // [I] A run that gives up returns the last iterate that keeps the coordinate bounds (the
  // hitch, the steering): the bound potential is soft, and a stalled path may have pushed a
  // sample past its bound. The initial path is the first such iterate when it keeps them.
  int within_bounds_iteration = allWithinBounds(path) ? 0 : -1;
  if (within_bounds_iteration == 0) ws_->within_bounds = path.samples();
  const auto giveUp = [&](DeformationResult& r) -> DeformationResult& {
    if (within_bounds_iteration >= 0 && within_bounds_iteration < r.iterations &&
        !allWithinBounds(path)) {
      path.samples() = ws_->within_bounds;
      if (messages_)
        r.message += "; the path returned is that of iteration " +
                   std::to_string(within_bounds_iteration) +
                   ", the last within the coordinate bounds";
    }
    return r;
  };
  int best_colliding = initial.colliding_samples;
  int best_unproven = std::numeric_limits<int>::max();
  double best_u_perp = std::numeric_limits<double>::infinity();
  double best_monitor = std::numeric_limits<double>::infinity();
  double best_clearance = -std::numeric_limits<double>::infinity();
  int last_progress = 0;
  IterationReport last = initial;
  for (int it = 1; it <= settings_.max_iterations; ++it) {
    // [I] An iteration that would end past the time budget is not started: the budget is a
    // deadline (a control cycle's), not a time after which the run stops.
    const auto started = Clock::now();
    if (std::isfinite(settings_.time_budget) &&
        std::chrono::duration<double>(started - t0).count() + ws_->iteration_seconds >
            settings_.time_budget) {
      result.status = Status::TimeBudget;
      if (messages_)
        result.message = "the next iteration would end past the time budget (" +
                         std::to_string(it - 1) + " done): " + unmet(last);
      return giveUp(result);
    }
    IterationReport rep = iterate(path, obstacles);
    ws_->iteration_seconds =
        std::max(std::chrono::duration<double>(Clock::now() - started).count(),
                 0.95 * ws_->iteration_seconds);
    rep.iteration = it;
    const IterationReport previous = last;  // the path as it stands when a step is refused
    last = rep;
    result.iterations = it;
    if (!rep.updated) {
      result.iterations = it - 1;
      if (rep.cusp_refused) {
        result.status = Status::Stalled;
        if (messages_)
          result.message =
              "every step would add a cusp to the path (deformation.prevent_new_cusps): " +
              unmet(previous);
      } else if (!std::isfinite(rep.sigma_min) || !std::isfinite(rep.eta_norm)) {
        result.status = Status::NumericalFailure;
        result.message = "non-finite deformation direction";
      } else {
        result.status = Status::RankDeficient;
        if (messages_) {
          std::ostringstream msg;
          msg << "sigma_min(LP) = " << rep.sigma_min
              << ": the basis cannot keep the endpoints fixed (raise fourier_order, or the path "
                 "does not move on this interval)";
          result.message = msg.str();
        }
      }
      if (callback) callback(rep, path);
      return giveUp(result);
    }
    if (callback) callback(rep, path);
    if (passesSuccessTest(rep, settings_)) {
      result.status = Status::CollisionFree;
      return result;
    }
    if (allWithinBounds(path)) {
      ws_->within_bounds = path.samples();
      within_bounds_iteration = it;
    }
    // Progress: fewer colliding samples, a lower monitor V_c, or more clearance.
    const double tol = 1e-6;
    if (rep.colliding_samples < best_colliding ||
        rep.potential_monitor < best_monitor - tol * std::abs(best_monitor) ||
        rep.min_clearance > best_clearance + 1e-5 ||
        (rep.colliding_samples == 0 && rep.unproven_cells < best_unproven) ||
        (rep.end_u_perp >= 0.0 && rep.end_u_perp < 0.9 * best_u_perp)) {
      last_progress = it;
    }
    if (rep.colliding_samples == 0) best_unproven = std::min(best_unproven, rep.unproven_cells);
    if (rep.end_u_perp >= 0.0) best_u_perp = std::min(best_u_perp, rep.end_u_perp);
    best_colliding = std::min(best_colliding, rep.colliding_samples);
    best_monitor = std::min(best_monitor, rep.potential_monitor);
    best_clearance = std::max(best_clearance, rep.min_clearance);
    if (it - last_progress >= settings_.stall_iterations) {
      result.status = Status::Stalled;
      if (messages_)
        result.message = "no progress over " + std::to_string(settings_.stall_iterations) +
                       " iterations (" + unmet(rep) + ")";
      return giveUp(result);
    }
  }
  result.status = Status::MaxIterations;
  if (messages_) result.message = unmet(last);
  return giveUp(result);
}

void Deformer::setTimeBudget(double seconds) {
  if (!(seconds > 0.0)) throw std::invalid_argument("time_budget: must be positive");
  settings_.time_budget = seconds;
}

bool Deformer::allWithinBounds(const Path& path) const {
  for (int j = 0; j < path.sampleCount(); ++j)
    if (!bound_potential_.satisfied(path.sample(j))) return false;
  return true;
}

Deformer::Internals Deformer::internals() const {
  Internals out;
  out.lambda = ws_->lambda;
  out.mu = ws_->mu;
  out.eta1_end = ws_->eta1_end;
  out.L = ws_->L;
  out.G = ws_->W.transpose() * ws_->W;
  return out;
}

}  // namespace pathdeform
