#include "pathdeform/path.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pathdeform {

Path::Path(double length, Mat samples) : length_(length), q_(std::move(samples)) {
  if (!(length > 0.0) || !std::isfinite(length))
    throw std::invalid_argument("path: length must be positive and finite");
  if (q_.cols() < 2) throw std::invalid_argument("path: at least 2 samples are needed");
}

void Path::assign(double length, const Eigen::Ref<const Mat>& samples) {
  if (!(length > 0.0) || !std::isfinite(length))
    throw std::invalid_argument("path: length must be positive and finite");
  if (samples.cols() < 2) throw std::invalid_argument("path: at least 2 samples are needed");
  length_ = length;
  q_ = samples;  // same size as before: the buffer is reused
}

Vec Path::at(double s) const {
  const double x = std::clamp(s / step(), 0.0, double(cells()));
  const int j = std::min(static_cast<int>(std::floor(x)), cells() - 1);
  const double t = x - j;
  return (1.0 - t) * q_.col(j) + t * q_.col(j + 1);
}

Path Path::resampled(int new_cells) const {
  if (new_cells < 1) throw std::invalid_argument("path: resampling needs at least one cell");
  Mat out(n(), new_cells + 1);
  for (int j = 0; j <= new_cells; ++j) out.col(j) = at(length_ * j / new_cells);
  out.col(0) = q_.col(0);
  out.col(new_cells) = q_.col(cells());
  return Path(length_, std::move(out));
}

Path Path::reversed() const { return Path(length_, q_.rowwise().reverse()); }

namespace {

using SmallMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDimension, kMaxDimension>;
using SmallVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDimension, 1>;

/// The implicit midpoint cells of integrateInputs: q.col(0) given, columns 1..N filled.
template <class M, class V>
void midpointCells(const KinematicModel& model, const std::vector<InputSegment>& segments,
                   const std::vector<double>& ends, double h, int N, Mat& q) {
  const int n = model.n(), k = model.k();
  V u = V::Zero(n), x(n), F(n), m(n);
  M B(n, n), A(n, n), Jf(n, n);
  Eigen::PartialPivLU<M> lu(n);
  std::size_t seg = 0;
  for (int j = 0; j < N; ++j) {
    // u_{j+1/2}: the mean of the piecewise-constant inputs over [s_j, s_{j+1}].
    const double a = j * h, b = (j + 1) * h;
    u.setZero();
    while (seg + 1 < segments.size() && ends[seg] <= a) ++seg;
    for (std::size_t i = seg; i < segments.size(); ++i) {
      const double lo = std::max(a, i == 0 ? 0.0 : ends[i - 1]);
      const double hi = std::min(b, ends[i]);
      if (hi > lo) u.head(k) += segments[i].inputs * ((hi - lo) / h);
      if (ends[i] >= b) break;
    }
    // Implicit midpoint: solve x = q_j + h B((q_j + x)/2) u by Newton (spec §8).
    const auto qj = q.col(j);
    model.fields(qj, B);
    x = qj + h * B * u;
    for (int it = 0; it < 50; ++it) {
      m = 0.5 * (qj + x);
      model.fields(m, B);
      F = x - qj - h * B * u;
      if (F.template lpNorm<Eigen::Infinity>() < 1e-15 * (1.0 + x.template lpNorm<Eigen::Infinity>())) break;
      model.contractedJacobian(m, u, A);
      Jf = M::Identity(n, n) - 0.5 * h * A;
      lu.compute(Jf);
      x -= lu.solve(F);
    }
    if (!x.allFinite()) throw std::runtime_error("path: integration diverged");
    q.col(j + 1) = x;
  }
}

}  // namespace

Path integrateInputs(const KinematicModel& model, const Vec& start,
                     const std::vector<InputSegment>& segments, double max_step) {
  const int n = model.n(), k = model.k();
  if (start.size() != n) throw std::invalid_argument("path: start has the wrong size");
  if (segments.empty()) throw std::invalid_argument("path: no segments");
  if (!(max_step > 0.0) || !std::isfinite(max_step))
    throw std::invalid_argument("path: step must be positive and finite");
  double S = 0.0;
  for (const auto& seg : segments) {
    if (seg.inputs.size() != k)
      throw std::invalid_argument("path: segment inputs have the wrong size");
    if (!(seg.length > 0.0) || !std::isfinite(seg.length))
      throw std::invalid_argument("path: segment length must be positive and finite");
    S += seg.length;
  }
  // The cell count becomes an int (and a matrix of that many columns): refuse what cannot be.
  const double cells = std::ceil(S / max_step - 1e-9);
  if (!(cells < static_cast<double>(std::numeric_limits<int>::max())))
    throw std::invalid_argument("path: too many cells (length / step too large)");
  const int N = std::max(1, static_cast<int>(cells));
  const double h = S / N;

  // Segment boundaries in s, for the average input over each cell.
  std::vector<double> ends;
  double acc = 0.0;
  for (const auto& seg : segments) ends.push_back(acc += seg.length);

  Mat q(n, N + 1);
  q.col(0) = start;
  // Bounded sizes on the stack below kMaxDimension (the search of the planner integrates
  // thousands of short primitives): the same arithmetic, without an allocation per step.
  if (n <= kMaxDimension)
    midpointCells<SmallMat, SmallVec>(model, segments, ends, h, N, q);
  else
    midpointCells<Mat, Vec>(model, segments, ends, h, N, q);
  return Path(S, std::move(q));
}

void recoverInputs(const KinematicModel& model, const Path& path, Mat& u) {
  const int n = path.n(), N = path.cells();
  const double h = path.step();
  if (u.rows() != n || u.cols() != N) u.resize(n, N);
  // Bounded sizes on the stack: no allocation here (the controller calls this every time its
  // path changes). Models have n <= kMaxDimension (the Deformer checks it).
  if (n > kMaxDimension) {  // beyond the bound: the same arithmetic on the heap
    Mat B(n, n);
    Vec m(n);
    for (int j = 0; j < N; ++j) {
      m = 0.5 * (path.sample(j) + path.sample(j + 1));
      model.fields(m, B);
      u.col(j) = B.partialPivLu().solve((path.sample(j + 1) - path.sample(j)) / h);
    }
    return;
  }
  SmallMat B(n, n);
  SmallVec m(n), d(n);
  Eigen::PartialPivLU<SmallMat> lu(n);
  for (int j = 0; j < N; ++j) {
    m = 0.5 * (path.sample(j) + path.sample(j + 1));
    model.fields(m, B);
    lu.compute(B);
    d = (path.sample(j + 1) - path.sample(j)) / h;
    u.col(j) = lu.solve(d);
  }
}

double maxNonholonomicDeviation(const KinematicModel& model, const Path& path, int* worst_cell) {
  Mat u;
  recoverInputs(model, path, u);
  const int k = model.k(), n = model.n();
  double worst = 0.0, speed = 0.0;
  int at = -1;
  for (int j = 0; j < u.cols(); ++j) {
    const double d = u.col(j).tail(n - k).norm();
    if (!std::isfinite(d) || !u.col(j).allFinite()) {
      if (worst_cell) *worst_cell = j;
      return std::numeric_limits<double>::quiet_NaN();
    }
    speed += u.col(j).norm();
    if (d > worst) {
      worst = d;
      at = j;
    }
  }
  if (worst_cell) *worst_cell = at;
  if (worst == 0.0) return 0.0;
  return worst / std::min(1.0, speed / static_cast<double>(u.cols()));
}

void unwrapAngles(const KinematicModel& model, Mat& samples) {
  for (int i : model.angleCoordinates()) {
    if (i >= samples.rows()) continue;
    for (Eigen::Index j = 1; j < samples.cols(); ++j) {
      const double d = samples(i, j) - samples(i, j - 1);
      // Only a jump is rewritten: a + (b - a) is not always b, and a saved path must read back
      // bit for bit.
      if (std::abs(d) > M_PI) samples(i, j) = samples(i, j - 1) + std::remainder(d, 2.0 * M_PI);
    }
  }
}

PathMotion pathMotion(const KinematicModel& model, const Path& path, double still) {
  PathMotion m;
  const int N = path.cells();
  if (N < 1) return m;
  Mat3X J(3, model.n());
  Pose2 a = model.framePose(0, path.sample(0), J);
  int direction = 0;      // of the last moving cell: +1 forward, -1 backward, 0 none yet
  bool turning = false;   // the previous cell turned on the spot
  for (int j = 0; j < N; ++j) {
    const Pose2 b = model.framePose(0, path.sample(j + 1), J);
    const Vec2 d = b.origin - a.origin;
    const double dist = d.norm(), turn = std::abs(b.heading - a.heading);
    if (dist < still) {
      if (turn > 1e-12 && !turning) ++m.turns_in_place;
      turning = turn > 1e-12;
    } else {
      turning = false;
      const double along = d.dot(Vec2(std::cos(a.heading), std::sin(a.heading)));
      const int dir = along >= 0.0 ? 1 : -1;
      if (direction != 0 && dir != direction) ++m.cusps;
      direction = dir;
      m.length += dist;
      if (dir < 0) m.reversed_length += dist;
      m.max_curvature = std::max(m.max_curvature, turn / dist);
    }
    a = b;
  }
  return m;
}

}  // namespace pathdeform
