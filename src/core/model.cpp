#include "pathdeform/model.hpp"

#include <cmath>
#include <stdexcept>

namespace pathdeform {

// ---------------------------------------------------------------------------------------
// KinematicModel defaults

std::string KinematicModel::frameName(int frame) const {
  return frame == 0 ? "robot" : "frame" + std::to_string(frame);
}

// Frame 0 of the built-in models: origin (x, y), heading theta.
Pose2 KinematicModel::framePose(int /*frame*/, ConstVecRef q, Mat3XRef J) const {
  J.setZero();
  J(0, 0) = 1.0;
  J(1, 1) = 1.0;
  J(2, 2) = 1.0;
  return Pose2{Vec2(q[0], q[1]), q[2]};
}

std::vector<std::string> KinematicModel::coordinateNames() const {
  std::vector<std::string> names = {"x", "y", "theta"};
  for (int i = 3; i < n(); ++i) names.push_back("q" + std::to_string(i + 1));
  names.resize(n());
  return names;
}

int findFrame(const KinematicModel& model, const std::string& name) {
  for (int f = 0; f < model.frameCount(); ++f)
    if (model.frameName(f) == name) return f;
  return -1;
}

// ---------------------------------------------------------------------------------------
// Unicycle: X_1 = (c, s, 0), X_2 = (0, 0, 1), X_3 = (-s, c, 0).

void Unicycle::fields(ConstVecRef q, MatRef B) const {
  const double c = std::cos(q[2]), s = std::sin(q[2]);
  B << c, 0, -s,  //
      s, 0, c,    //
      0, 1, 0;
}

void Unicycle::fieldJacobian(int i, ConstVecRef q, MatRef dX) const {
  const double c = std::cos(q[2]), s = std::sin(q[2]);
  dX.setZero();
  if (i == 0) dX.col(2) << -s, c, 0;
  if (i == 2) dX.col(2) << -c, -s, 0;
}

void Unicycle::contractedJacobian(ConstVecRef q, ConstVecRef u, MatRef A) const {
  const double c = std::cos(q[2]), s = std::sin(q[2]);
  A.setZero();
  A(0, 2) = -u[0] * s - u[2] * c;
  A(1, 2) = u[0] * c - u[2] * s;
}

// ---------------------------------------------------------------------------------------
// Hilare 2 + trailer, spec §9.

Trailer::Trailer(double l_r, double l_t, double max_hitch_angle)
    : l_r_(l_r), l_t_(l_t), max_hitch_(max_hitch_angle) {
  if (!(l_r > 0.0) || !(l_t > 0.0) || !std::isfinite(l_r) || !std::isfinite(l_t))
    throw std::invalid_argument("trailer: l_r and l_t must be positive");
}

void Trailer::fields(ConstVecRef q, MatRef B) const {
  const double ct = std::cos(q[2]), st = std::sin(q[2]);
  const double cp = std::cos(q[3]), sp = std::sin(q[3]);
  const double ctp = std::cos(q[2] + q[3]), stp = std::sin(q[2] + q[3]);
  // Columns X_1, X_2 [P], X_3 [P/R], X_4 [R] of spec §9.1.
  B << ct, 0, -st, -stp,             //
      st, 0, ct, ctp,                //
      0, 1, 0, -(l_t_ + l_r_ * cp),  //
      -sp / l_t_, -1.0 - (l_r_ / l_t_) * cp, 0, -l_t_;
}

void Trailer::fieldJacobian(int i, ConstVecRef q, MatRef dX) const {
  const double ct = std::cos(q[2]), st = std::sin(q[2]);
  const double cp = std::cos(q[3]), sp = std::sin(q[3]);
  const double ctp = std::cos(q[2] + q[3]), stp = std::sin(q[2] + q[3]);
  dX.setZero();
  switch (i) {
    case 0:  // (ct, st, 0, -sp/l_t)
      dX(0, 2) = -st;
      dX(1, 2) = ct;
      dX(3, 3) = -cp / l_t_;
      break;
    case 1:  // (0, 0, 1, -1 - (l_r/l_t) cp)
      dX(3, 3) = (l_r_ / l_t_) * sp;
      break;
    case 2:  // (-st, ct, 0, 0)
      dX(0, 2) = -ct;
      dX(1, 2) = -st;
      break;
    case 3:  // (-stp, ctp, -(l_t + l_r cp), -l_t)
      dX(0, 2) = dX(0, 3) = -ctp;
      dX(1, 2) = dX(1, 3) = -stp;
      dX(2, 3) = l_r_ * sp;
      break;
    default:
      throw std::out_of_range("trailer: field index");
  }
}

void Trailer::contractedJacobian(ConstVecRef q, ConstVecRef u, MatRef A) const {
  const double ct = std::cos(q[2]), st = std::sin(q[2]);
  const double cp = std::cos(q[3]), sp = std::sin(q[3]);
  const double ctp = std::cos(q[2] + q[3]), stp = std::sin(q[2] + q[3]);
  A.setZero();  // spec §9.2
  A(0, 2) = -u[0] * st - u[2] * ct - u[3] * ctp;
  A(1, 2) = u[0] * ct - u[2] * st - u[3] * stp;
  A(0, 3) = -u[3] * ctp;
  A(1, 3) = -u[3] * stp;
  A(2, 3) = u[3] * l_r_ * sp;
  A(3, 3) = -u[0] * cp / l_t_ + u[1] * l_r_ * sp / l_t_;
}

std::string Trailer::frameName(int frame) const { return frame == 0 ? "robot" : "trailer"; }

Pose2 Trailer::framePose(int frame, ConstVecRef q, Mat3XRef J) const {
  if (frame == 0) return KinematicModel::framePose(0, q, J);
  // Trailer frame: origin at the hitch H = (x - l_r ct, y - l_r st), heading theta + phi.
  const double ct = std::cos(q[2]), st = std::sin(q[2]);
  J.setZero();
  J(0, 0) = 1.0;
  J(1, 1) = 1.0;
  J(0, 2) = l_r_ * st;
  J(1, 2) = -l_r_ * ct;
  J(2, 2) = 1.0;
  J(2, 3) = 1.0;
  return Pose2{Vec2(q[0] - l_r_ * ct, q[1] - l_r_ * st), q[2] + q[3]};
}

std::vector<CoordinateBound> Trailer::bounds() const { return {{3, max_hitch_}}; }

std::vector<std::string> Trailer::coordinateNames() const { return {"x", "y", "theta", "phi"}; }

// ---------------------------------------------------------------------------------------
// Car-like robot, spec §10.

Car::Car(double wheelbase, double max_steering)
    : wheelbase_(wheelbase), max_steering_(max_steering) {
  if (!(wheelbase > 0.0) || !std::isfinite(wheelbase))
    throw std::invalid_argument("car: wheelbase must be positive");
}

void Car::fields(ConstVecRef q, MatRef B) const {
  const double c = std::cos(q[2]), s = std::sin(q[2]);
  B << c, 0, -s, 0,                          //
      s, 0, c, 0,                            //
      std::tan(q[3]) / wheelbase_, 0, 0, 1,  //
      0, 1, 0, 0;
}

void Car::fieldJacobian(int i, ConstVecRef q, MatRef dX) const {
  const double c = std::cos(q[2]), s = std::sin(q[2]);
  const double cp = std::cos(q[3]);
  dX.setZero();
  if (i == 0) {
    dX(0, 2) = -s;
    dX(1, 2) = c;
    dX(2, 3) = 1.0 / (wheelbase_ * cp * cp);
  } else if (i == 2) {
    dX(0, 2) = -c;
    dX(1, 2) = -s;
  }
}

void Car::contractedJacobian(ConstVecRef q, ConstVecRef u, MatRef A) const {
  const double c = std::cos(q[2]), s = std::sin(q[2]);
  const double cp = std::cos(q[3]);
  A.setZero();
  A(0, 2) = -u[0] * s - u[2] * c;
  A(1, 2) = u[0] * c - u[2] * s;
  A(2, 3) = u[0] / (wheelbase_ * cp * cp);
}

std::vector<CoordinateBound> Car::bounds() const { return {{3, max_steering_}}; }

std::vector<std::string> Car::coordinateNames() const { return {"x", "y", "theta", "phi"}; }

// ---------------------------------------------------------------------------------------
// FieldModel: user fields, central finite differences.

FieldModel::FieldModel(std::string name, int n, int k, FieldsFn fields, std::vector<Frame> frames,
                       std::vector<int> angle_coordinates, std::vector<CoordinateBound> bounds,
                       double fd_step)
    : name_(std::move(name)),
      n_(n),
      k_(k),
      fields_(std::move(fields)),
      frames_(std::move(frames)),
      angles_(std::move(angle_coordinates)),
      bounds_(std::move(bounds)),
      h_(fd_step) {
  if (n < 3 || n > kMaxDimension)
    throw std::invalid_argument("field model: n must be in [3, " + std::to_string(kMaxDimension) +
                                "]");
  if (k < 1 || k >= n) throw std::invalid_argument("field model: k must be in [1, n)");
  if (!fields_) throw std::invalid_argument("field model: fields function is empty");
  if (!(fd_step > 0.0)) throw std::invalid_argument("field model: fd_step must be positive");
  for (int a : angles_)
    if (a < 0 || a >= n) throw std::invalid_argument("field model: angle coordinate out of range");
  for (const auto& b : bounds_)
    if (b.index < 0 || b.index >= n || !(b.max_abs > 0.0))
      throw std::invalid_argument("field model: invalid coordinate bound");
  if (frames_.empty())
    frames_.push_back({"robot", [](const Vec& q) { return Pose2{Vec2(q[0], q[1]), q[2]}; }});
}

void FieldModel::fields(ConstVecRef q, MatRef B) const {
  const Mat value = fields_(Vec(q));
  if (value.rows() != n_ || value.cols() != n_)
    throw std::runtime_error("field model " + name_ + ": fields must return an n x n matrix");
  B = value;
}

void FieldModel::fieldJacobian(int i, ConstVecRef q, MatRef dX) const {
  Vec qp = q, qm = q;
  for (int j = 0; j < n_; ++j) {
    qp[j] = q[j] + h_;
    qm[j] = q[j] - h_;
    dX.col(j) = (fields_(qp).col(i) - fields_(qm).col(i)) / (2.0 * h_);
    qp[j] = qm[j] = q[j];
  }
}

void FieldModel::contractedJacobian(ConstVecRef q, ConstVecRef u, MatRef A) const {
  Vec qp = q, qm = q;
  for (int j = 0; j < n_; ++j) {
    qp[j] = q[j] + h_;
    qm[j] = q[j] - h_;
    A.col(j) = (fields_(qp) * u - fields_(qm) * u) / (2.0 * h_);
    qp[j] = qm[j] = q[j];
  }
}

std::string FieldModel::frameName(int frame) const { return frames_.at(frame).name; }

Pose2 FieldModel::framePose(int frame, ConstVecRef q, Mat3XRef J) const {
  const auto& f = frames_.at(frame).pose;
  const Pose2 pose = f(Vec(q));
  Vec qp = q, qm = q;
  for (int j = 0; j < n_; ++j) {
    qp[j] = q[j] + h_;
    qm[j] = q[j] - h_;
    const Pose2 a = f(qp), b = f(qm);
    J.col(j) << (a.origin - b.origin) / (2.0 * h_), (a.heading - b.heading) / (2.0 * h_);
    qp[j] = qm[j] = q[j];
  }
  return pose;
}

}  // namespace pathdeform
