#pragma once
/// Closed-loop path following: a time-varying LQR on the model's own linearisation.

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <vector>

#include "pathdeform/model.hpp"
#include "pathdeform/path.hpp"

namespace pathdeform::reactive {

struct FollowerSettings {
  double turn_rate = 1.0;  ///< nominal rate of u_2 where the path turns on the spot [rad/s]
  double horizon = 6.0;    ///< LQR horizon [s]: a few time constants of the reversing trailer
  double lqr_step = 0.1;   ///< discretisation step of the horizon [s]
  double position_weight = 20.0;  ///< Q on x, y [1/m^2]
  double angle_weight = 5.0;      ///< Q on every angle coordinate [1/rad^2]
  double input_weight = 1.0;      ///< R on the inputs
  double max_speed_factor = 2.0;  ///< |u_1| <= factor * speed
  double max_rate = 2.0;          ///< |u_2| <= max_rate [rad/s]
};

/// Follows a path whose reference advances at the nominal speed. The reference stands still
/// when the caller asks for a stop (speed_scale = 0), and the controller then holds the robot
/// on the reference configuration. Holds its own workspace: `control` allocates nothing after
/// the first call (one follower per thread).
class PathFollower {
 public:
  /// speed: the nominal speed of the reference point [m/s] (ControllerSettings::speed).
  PathFollower(const KinematicModel& model, FollowerSettings settings, double speed);

  /// ds/dt at s for full speed: the faster of the nominal speed and turn rate limits.
  double progressRate(const Path& path, const Mat& inputs, double s) const;

  /// Where the reference is after `duration` seconds at full speed from s: it crosses each
  /// cell at that cell's own progressRate, so a cell where the path hardly moves is crossed
  /// quickly without carrying that rate into the next cells.
  double advance(const Path& path, const Mat& inputs, double s, double duration) const;

  /// Inputs u (k) at configuration q_est toward the reference at s, with the reference moving
  /// at rate sdot (units of s per second). inputs: recoverInputs of the path.
  /// The result is written into u (resized to k on the first call only).
  void control(const Path& path, const Mat& inputs, double s, double sdot, ConstVecRef q_est,
               Vec& u);
  Vec control(const Path& path, const Mat& inputs, double s, double sdot, ConstVecRef q_est) {
    Vec u;
    control(path, inputs, s, sdot, q_est, u);
    return u;
  }

  const FollowerSettings& settings() const { return settings_; }
  double speed() const { return speed_; }

 private:
  const KinematicModel& model_;
  FollowerSettings settings_;
  double speed_;
  // LQR workspace (n x n unless noted), sized in the constructor.
  Mat Q_, R_, P_, Bfull_, A_, K_, Ad_, Bd_, M_kk_, M_kn_, M_nn_, M_nk_;
  Vec qi_, ui_, e_;
  Eigen::PartialPivLU<Mat> lu_;
  std::vector<int> angles_;
};

/// Linear interpolation of path at s into out (n), without allocating once out is sized.
void interpolate(const Path& path, double s, Vec& out);

/// The cell inputs at s (the cell containing s; k or n rows).
inline auto inputsAt(const Path& path, const Mat& inputs, double s) {
  const double x = std::floor(s / path.step());
  const int j = static_cast<int>(std::clamp(x, 0.0, double(path.cells() - 1)));
  return inputs.col(j);
}

/// q - q_ref with angle coordinates wrapped to (-pi, pi].
Vec configurationError(const KinematicModel& model, ConstVecRef q, ConstVecRef q_ref);

}  // namespace pathdeform::reactive
