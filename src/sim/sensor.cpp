#include "pathdeform/sim/sensor.hpp"

#include <stdexcept>

#include <cmath>

namespace pathdeform::sim {

Laser::Laser(const KinematicModel& model, LaserSettings settings)
    : model_(model), settings_(settings) {}

Pose2 Laser::pose(ConstVecRef q) const {
  FrameJacobian J(3, model_.n());
  const Pose2 X_WF = model_.framePose(settings_.frame, q, J);
  return Pose2{X_WF.apply(settings_.mount.origin), X_WF.heading + settings_.mount.heading};
}

namespace {
double beamAngle(const LaserSettings& s, int i) {
  return s.beams == 1 ? 0.0 : -0.5 * s.fov + s.fov * i / (s.beams - 1);
}
}  // namespace

void Laser::scan(const World& world, ConstVecRef q_true, std::mt19937& rng,
                 std::vector<double>& ranges) const {
  const Pose2 X = pose(q_true);
  std::normal_distribution<double> noise(0.0, settings_.noise);
  ranges.resize(settings_.beams);
  for (int i = 0; i < settings_.beams; ++i) {
    const double r = world.castRay(X.origin, X.heading + beamAngle(settings_, i), settings_.range);
    const double e = settings_.noise > 0.0 ? noise(rng) : 0.0;  // drawn for every beam: same
    ranges[i] = r >= settings_.range ? settings_.range : std::max(0.0, r + e);  // stream per scan
  }
}

void Laser::points(const std::vector<double>& ranges, ConstVecRef q_est,
                   std::vector<Vec2>& out) const {
  const Pose2 X = pose(q_est);
  for (int i = 0; i < static_cast<int>(ranges.size()); ++i) {
    if (ranges[i] >= settings_.range) continue;  // no return
    const double a = X.heading + beamAngle(settings_, i);
    out.push_back(X.origin + ranges[i] * Vec2(std::cos(a), std::sin(a)));
  }
}

SensorRig::SensorRig(const KinematicModel& model, const std::vector<LaserSettings>& lasers) {
  if (lasers.empty()) throw std::invalid_argument("simulation: no sensor");
  for (const LaserSettings& s : lasers) lasers_.emplace_back(model, s);
  next_.assign(lasers.size(), 0.0);
  ranges_.resize(lasers.size());
}

bool SensorRig::take(double t, const World& world, ConstVecRef q_true, ConstVecRef q_est,
                     std::mt19937& rng, std::vector<Vec2>& points,
                     std::vector<reactive::LaserScan>& scans) {
  points.clear();
  scans.clear();
  for (std::size_t i = 0; i < lasers_.size(); ++i) {
    if (t < next_[i] - 1e-9) continue;
    const LaserSettings& s = lasers_[i].settings();
    next_[i] += 1.0 / s.rate;
    lasers_[i].scan(world, q_true, rng, ranges_[i]);
    lasers_[i].points(ranges_[i], q_est, points);
    reactive::LaserScan scan;
    scan.pose = lasers_[i].pose(q_est);
    scan.angle_min = s.beams == 1 ? 0.0 : -0.5 * s.fov;
    scan.angle_increment = s.beams == 1 ? 0.0 : s.fov / (s.beams - 1);
    scan.range_max = s.range;
    scan.ranges = ranges_[i];
    scans.push_back(scan);
  }
  return !scans.empty();
}

Vec Localization::estimate(ConstVecRef q_true, double distance_travelled) const {
  Vec q = q_true;
  q.head<3>() += offset + drift * distance_travelled;
  return q;
}

}  // namespace pathdeform::sim
