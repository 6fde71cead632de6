#pragma once
/// Closed-loop path following: a time-varying LQR on the model's own linearisation.

#include <vector>

#include "pathdeform/model.hpp"
#include "pathdeform/path.hpp"

namespace pathdeform::sim {

struct FollowerSettings {
  double speed = 0.5;      ///< nominal speed of the reference point [m/s]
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
/// on the reference configuration.
class PathFollower {
 public:
  PathFollower(const KinematicModel& model, FollowerSettings settings);

  /// ds/dt at s for full speed: the faster of the nominal speed and turn rate limits.
  double progressRate(const Path& path, const Mat& inputs, double s) const;

  /// Where the reference is after `duration` seconds at full speed from s: it crosses each
  /// cell at that cell's own progressRate, so a cell where the path hardly moves is crossed
  /// quickly without carrying that rate into the next cells.
  double advance(const Path& path, const Mat& inputs, double s, double duration) const;

  /// Inputs u (k) at configuration q_est toward the reference at s, with the reference moving
  /// at rate sdot (units of s per second). inputs: recoverInputs of the path.
  Vec control(const Path& path, const Mat& inputs, double s, double sdot, ConstVecRef q_est) const;

  const FollowerSettings& settings() const { return settings_; }

 private:
  const KinematicModel& model_;
  FollowerSettings settings_;
};

/// Linear interpolation of the cell inputs at s (k or n rows).
Vec inputsAt(const Path& path, const Mat& inputs, double s);

/// q - q_ref with angle coordinates wrapped to (-pi, pi].
Vec configurationError(const KinematicModel& model, ConstVecRef q, ConstVecRef q_ref);

}  // namespace pathdeform::sim
