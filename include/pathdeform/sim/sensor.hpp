#pragma once
/// A simulated 2D laser scanner and a localisation error model.

#include <random>
#include <vector>

#include "pathdeform/model.hpp"
#include "pathdeform/reactive/free_space.hpp"
#include "pathdeform/sim/world.hpp"

namespace pathdeform::sim {

struct LaserSettings {
  int frame = 0;        ///< body frame it is mounted on (0 robot, 1 trailer)
  Pose2 mount;          ///< pose in that frame [m, m, rad]
  double fov = M_PI;    ///< field of view, centred on the mount's x axis [rad]
  int beams = 181;      ///< number of beams
  double range = 8.0;   ///< maximum range [m]; beams that hit nothing give no point
  double noise = 0.01;  ///< range standard deviation [m]
  double rate = 10.0;   ///< scans per second [Hz]
};

class Laser {
 public:
  Laser(const KinematicModel& model, LaserSettings settings);
  const LaserSettings& settings() const { return settings_; }

  /// Pose of the laser in the world for configuration q.
  Pose2 pose(ConstVecRef q) const;
  /// Ranges of every beam from the true configuration, with Gaussian noise.
  void scan(const World& world, ConstVecRef q_true, std::mt19937& rng,
            std::vector<double>& ranges) const;
  /// End points of the beams that hit something, mapped to the world through q_est (the
  /// robot's estimate of its configuration): appended to `out`.
  void points(const std::vector<double>& ranges, ConstVecRef q_est, std::vector<Vec2>& out) const;

 private:
  const KinematicModel& model_;
  LaserSettings settings_;
};

/// Every laser of the robot, each scanning at its own rate from t = 0.
class SensorRig {
 public:
  SensorRig(const KinematicModel& model, const std::vector<LaserSettings>& lasers);
  /// The scans due at time t (each laser's first at t = 0, then every 1 / rate): ranges from
  /// q_true, points and scans (reactive::LaserScan, the ranges held here until the next
  /// call) through q_est. Returns whether any laser scanned.
  bool take(double t, const World& world, ConstVecRef q_true, ConstVecRef q_est,
            std::mt19937& rng, std::vector<Vec2>& points,
            std::vector<reactive::LaserScan>& scans);
  const std::vector<Laser>& lasers() const { return lasers_; }

 private:
  std::vector<Laser> lasers_;
  std::vector<double> next_;
  std::vector<std::vector<double>> ranges_;
};

/// The robot's estimate of its pose: q_est = q_true + offset + drift * distance travelled,
/// on (x, y, theta); other coordinates (the trailer angle) are measured exactly.
struct Localization {
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< [m, m, rad]
  Eigen::Vector3d drift = Eigen::Vector3d::Zero();   ///< per metre travelled [m/m, m/m, rad/m]

  Vec estimate(ConstVecRef q_true, double distance_travelled) const;
};

}  // namespace pathdeform::sim
