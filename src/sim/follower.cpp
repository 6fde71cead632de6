#include "pathdeform/sim/follower.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace pathdeform::sim {

Vec inputsAt(const Path& path, const Mat& inputs, double s) {
  const int j = std::clamp(static_cast<int>(std::floor(s / path.step())), 0, path.cells() - 1);
  return inputs.col(j);
}

Vec configurationError(const KinematicModel& model, ConstVecRef q, ConstVecRef q_ref) {
  Vec e = q - q_ref;
  for (int i : model.angleCoordinates()) e[i] = std::remainder(e[i], 2.0 * M_PI);
  return e;
}

PathFollower::PathFollower(const KinematicModel& model, FollowerSettings settings)
    : model_(model), settings_(settings) {}

double PathFollower::progressRate(const Path& path, const Mat& inputs, double s) const {
  const Vec u = inputsAt(path, inputs, s);
  const double need =
      std::max({std::abs(u[0]) / settings_.speed, std::abs(u[1]) / settings_.turn_rate, 1e-9});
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
// linearisation (21)-(22): e' = A e + B_k du, discretised with the horizon step.
Vec PathFollower::control(const Path& path, const Mat& inputs, double s, double sdot,
                          ConstVecRef q_est) const {
  const int n = model_.n(), k = model_.k();
  const double dt = settings_.lqr_step;
  const int H = std::max(1, static_cast<int>(std::ceil(settings_.horizon / dt)));
  Mat Q = Mat::Zero(n, n);
  Q(0, 0) = Q(1, 1) = settings_.position_weight;
  for (int i = 2; i < n; ++i) Q(i, i) = settings_.angle_weight;
  const Mat R = settings_.input_weight * Mat::Identity(k, k);

  Mat P = Q, Bfull(n, n), A(n, n), K(k, n);
  const Mat I = Mat::Identity(n, n);
  for (int i = H - 1; i >= 0; --i) {
    const double si = std::min(s + sdot * i * dt, path.length());
    const Vec qi = path.at(si);
    const Vec ui = inputsAt(path, inputs, si) * sdot;
    model_.contractedJacobian(qi, ui, A);
    model_.fields(qi, Bfull);
    const Mat Ad = I + dt * A;
    const Mat Bd = dt * Bfull.leftCols(k);
    K = (R + Bd.transpose() * P * Bd).lu().solve(Bd.transpose() * P * Ad);
    P = Q + Ad.transpose() * P * (Ad - Bd * K);
    P = 0.5 * (P + P.transpose());
  }
  const Vec e = configurationError(model_, q_est, path.at(s));
  Vec u = inputsAt(path, inputs, s).head(k) * sdot - K * e;
  u[0] = std::clamp(u[0], -settings_.max_speed_factor * settings_.speed,
                    settings_.max_speed_factor * settings_.speed);
  for (int i = 1; i < k; ++i) u[i] = std::clamp(u[i], -settings_.max_rate, settings_.max_rate);
  return u;
}

}  // namespace pathdeform::sim
