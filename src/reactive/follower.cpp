#include "pathdeform/reactive/follower.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace pathdeform::reactive {

void interpolate(const Path& path, double s, Vec& out) {
  // As Path::at, into a caller's buffer.
  const double x = std::clamp(s / path.step(), 0.0, double(path.cells()));
  const int j = std::min(static_cast<int>(std::floor(x)), path.cells() - 1);
  const double t = x - j;
  out = (1.0 - t) * path.samples().col(j) + t * path.samples().col(j + 1);
}

Vec configurationError(const KinematicModel& model, ConstVecRef q, ConstVecRef q_ref) {
  Vec e = q - q_ref;
  for (int i : model.angleCoordinates()) e[i] = std::remainder(e[i], 2.0 * M_PI);
  return e;
}

PathFollower::PathFollower(const KinematicModel& model, FollowerSettings settings, double speed)
    : model_(model), settings_(settings), speed_(speed) {
  const int n = model_.n(), k = model_.k();
  Q_ = Mat::Zero(n, n);
  Q_(0, 0) = Q_(1, 1) = settings_.position_weight;
  for (int i = 2; i < n; ++i) Q_(i, i) = settings_.angle_weight;
  R_ = settings_.input_weight * Mat::Identity(k, k);
  P_.resize(n, n), Bfull_.resize(n, n), A_.resize(n, n), K_.resize(k, n), Ad_.resize(n, n);
  Bd_.resize(n, k), M_kk_.resize(k, k), M_kn_.resize(k, n), M_nn_.resize(n, n);
  M_nk_.resize(k, n), qi_.resize(n), ui_.resize(n), e_.resize(n);
  lu_ = Eigen::PartialPivLU<Mat>(k);
  angles_ = model_.angleCoordinates();
}

double PathFollower::progressRate(const Path& path, const Mat& inputs, double s) const {
  const auto u = inputsAt(path, inputs, s);
  const double need =
      std::max({std::abs(u[0]) / speed_, std::abs(u[1]) / settings_.turn_rate, 1e-9});
  return 1.0 / need;
}

double PathFollower::advance(const Path& path, const Mat& inputs, double s,
                             double duration) const {
  const double h = path.step(), S = path.length();
  int j = std::clamp(static_cast<int>(std::floor(s / h)), 0, path.cells() - 1);
  while (duration > 0.0 && s < S) {
    const double rate = progressRate(path, inputs, (j + 0.5) * h);
    const double end = j + 1 >= path.cells() ? S : (j + 1) * h;
    const double need = (end - s) / rate;
    if (need >= duration) return s + rate * duration;
    duration -= need;
    s = end;
    ++j;
  }
  return std::min(s, S);
}

// Time-varying LQR over a short horizon of the reference ahead, on the model's own
// linearisation (21)-(22): e' = A e + B_k du, discretised with the horizon step. Every product
// goes through the workspace: K = (R + Bd' P Bd)^-1 Bd' P Ad, P = Q + Ad' P (Ad - Bd K).
void PathFollower::control(const Path& path, const Mat& inputs, double s, double sdot,
                           ConstVecRef q_est, Vec& u) {
  const int n = model_.n(), k = model_.k();
  const double dt = settings_.lqr_step;
  const int H = std::max(1, static_cast<int>(std::ceil(settings_.horizon / dt)));
  P_ = Q_;
  for (int i = H - 1; i >= 0; --i) {
    const double si = std::min(s + sdot * i * dt, path.length());
    interpolate(path, si, qi_);
    ui_ = inputsAt(path, inputs, si) * sdot;
    model_.contractedJacobian(qi_, ui_, A_);
    model_.fields(qi_, Bfull_);
    Ad_ = Mat::Identity(n, n) + dt * A_;
    Bd_ = dt * Bfull_.leftCols(k);
    M_kn_.noalias() = Bd_.transpose() * P_;       // Bd' P
    M_nk_.noalias() = M_kn_ * Ad_;                // Bd' P Ad
    M_kk_.noalias() = M_kn_ * Bd_;                // Bd' P Bd
    M_kk_ = R_ + M_kk_;
    lu_.compute(M_kk_);
    K_.noalias() = lu_.solve(M_nk_);
    M_nn_.noalias() = Bd_ * K_;                   // Bd K
    M_nn_ = Ad_ - M_nn_;                          // Ad - Bd K
    Bfull_.noalias() = Ad_.transpose() * P_;      // Ad' P (Bfull_ is free until the next i)
    P_.noalias() = Bfull_ * M_nn_;
    P_ = Q_ + P_;
    P_ = 0.5 * (P_ + P_.transpose());
  }
  interpolate(path, s, qi_);
  e_ = q_est - qi_;
  for (int i : angles_) e_[i] = std::remainder(e_[i], 2.0 * M_PI);
  if (u.size() != k) u.resize(k);
  ui_.head(k).noalias() = K_ * e_;
  u = inputsAt(path, inputs, s).head(k) * sdot - ui_.head(k);
  u[0] = std::clamp(u[0], -settings_.max_speed_factor * speed_,
                    settings_.max_speed_factor * speed_);
  for (int i = 1; i < k; ++i) u[i] = std::clamp(u[i], -settings_.max_rate, settings_.max_rate);
}

}  // namespace pathdeform::reactive
