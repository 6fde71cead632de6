// A unicycle or a car towing N trailers with off-axle hitching (model.hpp, issue 16).
//
// One template evaluates the fields and the frame poses on doubles (the values) and on
// Eigen's forward-mode AutoDiffScalar (the exact Jacobians): the derivatives cannot drift
// from the fields they differentiate. The derivative vectors have a fixed maximum size
// (kMaxDimension), so nothing is allocated.

#include "pathdeform/model.hpp"  // first: Eigen's core before its unsupported AutoDiff

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <unsupported/Eigen/AutoDiff>

namespace pathdeform {

namespace {

using Derivatives = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDimension, 1>;
using AD = Eigen::AutoDiffScalar<Derivatives>;

/// Configuration seeded for differentiation: d q_j / d q = e_j.
struct Seeded {
  AD q[kMaxDimension];
  Seeded(ConstVecRef values) {
    const int n = static_cast<int>(values.size());
    for (int j = 0; j < n; ++j) q[j] = AD(values[j], n, j);
  }
};

/// A constant of type T (for AD: zero derivatives of the right size, so that sums never mix
/// sizes).
template <class T>
T constant(double value, int n);
template <>
double constant<double>(double value, int) {
  return value;
}
template <>
AD constant<AD>(double value, int n) {
  return AD(value, Derivatives::Zero(n));
}

/// The headings of the tractor and of every trailer: head[0] = theta, head[i] = head[i-1] +
/// phi_i.
template <class T>
void headings(const Articulated& m, const T* q, T* head) {
  head[0] = q[2];
  for (int i = 1; i <= m.trailerCount(); ++i)
    head[i] = head[i - 1] + q[m.firstTrailerCoordinate() + i - 1];
}

/// Calls emit(column, row, value) for every entry of B(q) that is not identically zero.
template <class T, class Emit>
void evalFields(const Articulated& m, const T* q, Emit&& emit) {
  using std::cos;
  using std::sin;
  using std::tan;
  const int n = m.n();
  const int base = m.firstTrailerCoordinate();
  const auto& links = m.trailers();
  const T theta = q[2];
  // The motion with speed v and turning rate w of the tractor's frame origin, every trailer
  // following by the no-slip condition at its axle.
  auto drive = [&](int col, T v, T w) {
    emit(col, 0, T(v * cos(theta)));
    emit(col, 1, T(v * sin(theta)));
    emit(col, 2, w);
    for (int i = 0; i < m.trailerCount(); ++i) {
      const T phi = q[base + i];
      const T c = cos(phi), s = sin(phi);
      const T v_next = v * c - links[i].hitch * w * s;
      const T w_next = (-v * s - links[i].hitch * w * c) / links[i].length;
      emit(col, base + i, T(w_next - w));
      v = v_next;
      w = w_next;
    }
  };
  if (m.tractor() == Articulated::Tractor::Unicycle) {
    drive(0, constant<T>(1.0, n), constant<T>(0.0, n));
    drive(1, constant<T>(0.0, n), constant<T>(1.0, n));
  } else {
    drive(0, constant<T>(1.0, n), T(tan(q[3]) / m.wheelbase()));
    emit(1, 3, constant<T>(1.0, n));               // steering rate
    drive(3, constant<T>(0.0, n), constant<T>(1.0, n));  // yaw not from the steering
  }
  // The tractor's lateral slip.
  emit(2, 0, T(-sin(theta)));
  emit(2, 1, T(cos(theta)));
  // Trailer t's axle covector: n_t . dA_t/dq, n_t its axle's lateral direction and A_t =
  // (x, y) - sum_{m <= t} (h_m e(head[m-1]) + l_m e(head[m])); n_t . e_perp(head[m]) =
  // cos(head[t] - head[m]).
  T head[kMaxDimension];
  headings(m, q, head);
  for (int t = 1; t <= m.trailerCount(); ++t) {
    const int col = base + t - 1;
    emit(col, 0, T(-sin(head[t])));
    emit(col, 1, T(cos(head[t])));
    // phi_j moves the bodies from trailer j on about hitch j: axles m >= j (length l_m)
    // and hitches m > j (offset h_m from axle m - 1).
    T first = constant<T>(0.0, n);
    for (int j = t; j >= 1; --j) {
      T component = constant<T>(0.0, n);
      for (int mm = j; mm <= t; ++mm) component -= links[mm - 1].length * cos(head[t] - head[mm]);
      for (int mm = j + 1; mm <= t; ++mm)
        component -= links[mm - 1].hitch * cos(head[t] - head[mm - 1]);
      emit(col, base + j - 1, component);
      if (j == 1) first = component;
    }
    // theta moves everything about the tractor's origin: phi_1's terms plus hitch 1's.
    emit(col, 2, T(first - links[0].hitch * cos(head[t] - head[0])));
  }
}

/// Pose of frame `frame`: the tractor's (x, y, theta), or trailer t's hitch and heading.
template <class T>
void evalFrame(const Articulated& m, const T* q, int frame, T& x, T& y, T& heading) {
  using std::cos;
  using std::sin;
  T head[kMaxDimension];
  headings(m, q, head);
  // Axle point of the body before: the tractor's frame origin, then each trailer's axle.
  T ax = q[0], ay = q[1];
  x = ax;
  y = ay;
  heading = head[0];
  for (int t = 1; t <= frame; ++t) {
    const auto& link = m.trailers()[t - 1];
    x = ax - link.hitch * cos(head[t - 1]);
    y = ay - link.hitch * sin(head[t - 1]);
    heading = head[t];
    ax = x - link.length * cos(head[t]);
    ay = y - link.length * sin(head[t]);
  }
}

std::string count(int n, const std::string& what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

}  // namespace

Articulated::Articulated(Tractor tractor, std::vector<Link> trailers, double wheelbase,
                         double max_steering)
    : tractor_(tractor),
      trailers_(std::move(trailers)),
      wheelbase_(wheelbase),
      max_steering_(max_steering),
      first_trailer_(tractor == Tractor::Car ? 4 : 3) {
  if (trailerCount() > kMaxTrailers)
    throw std::invalid_argument("articulated: at most " + std::to_string(kMaxTrailers) +
                                " trailers");
  if (tractor_ == Tractor::Car &&
      (!(wheelbase > 0.0) || !std::isfinite(wheelbase) || !(max_steering > 0.0) ||
       !(max_steering < std::numbers::pi / 2)))
    throw std::invalid_argument(
        "articulated: the car needs a positive wheelbase and max_steering in (0, pi/2)");
  for (const Link& l : trailers_)
    if (!std::isfinite(l.hitch) || !(l.length > 0.0) || !std::isfinite(l.length) ||
        !(l.max_angle > 0.0) || !(l.max_angle < std::numbers::pi))
      throw std::invalid_argument(
          "articulated: every trailer needs a finite hitch, a positive length and max_angle in "
          "(0, pi)");
}

std::string Articulated::name() const {
  return std::string(tractor_ == Tractor::Car ? "car" : "unicycle") + "+" +
         count(trailerCount(), "trailer");
}

void Articulated::fields(ConstVecRef q, MatRef B) const {
  B.setZero();
  evalFields<double>(*this, q.data(),
                     [&](int col, int row, double value) { B(row, col) = value; });
}

void Articulated::fieldJacobian(int i, ConstVecRef q, MatRef dX) const {
  if (i < 0 || i >= n()) throw std::out_of_range("articulated: field index");
  const Seeded s(q);
  dX.setZero();
  evalFields<AD>(*this, s.q, [&](int col, int row, const AD& value) {
    if (col == i && value.derivatives().size() == n()) dX.row(row) = value.derivatives();
  });
}

void Articulated::contractedJacobian(ConstVecRef q, ConstVecRef u, MatRef A) const {
  const Seeded s(q);
  A.setZero();
  evalFields<AD>(*this, s.q, [&](int col, int row, const AD& value) {
    if (value.derivatives().size() == n()) A.row(row) += u[col] * value.derivatives().transpose();
  });
}

std::string Articulated::frameName(int frame) const {
  return frame == 0 ? "robot" : "trailer" + std::to_string(frame);
}

Pose2 Articulated::framePose(int frame, ConstVecRef q, Mat3XRef J) const {
  if (frame < 0 || frame > trailerCount()) throw std::out_of_range("articulated: frame index");
  const Seeded s(q);
  AD x, y, heading;
  evalFrame<AD>(*this, s.q, frame, x, y, heading);
  J.setZero();
  if (x.derivatives().size() == n()) J.row(0) = x.derivatives().transpose();
  if (y.derivatives().size() == n()) J.row(1) = y.derivatives().transpose();
  if (heading.derivatives().size() == n()) J.row(2) = heading.derivatives().transpose();
  return Pose2{Vec2(x.value(), y.value()), heading.value()};
}

std::vector<int> Articulated::angleCoordinates() const {
  std::vector<int> angles{2};
  for (int i = 0; i < trailerCount(); ++i) angles.push_back(first_trailer_ + i);
  return angles;
}

std::vector<CoordinateBound> Articulated::bounds() const {
  std::vector<CoordinateBound> b;
  if (tractor_ == Tractor::Car) b.push_back({3, max_steering_});
  for (int i = 0; i < trailerCount(); ++i) b.push_back({first_trailer_ + i, trailers_[i].max_angle});
  return b;
}

std::vector<std::string> Articulated::coordinateNames() const {
  std::vector<std::string> names{"x", "y", "theta"};
  if (tractor_ == Tractor::Car) names.push_back("steering");
  for (int i = 1; i <= trailerCount(); ++i) names.push_back("phi" + std::to_string(i));
  return names;
}

}  // namespace pathdeform
