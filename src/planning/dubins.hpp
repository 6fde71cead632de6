// Forward-only Dubins curves (Dubins 1957; the six words of Shkel & Lumelsky 2001), and an
// OMPL state space over them. Private to the planning library: OMPL 1.5.2's own
// DubinsStateSpace asserts on near-degenerate inputs, which aborts a process built against
// Debian's libompl (assertions on). These never assert: acos arguments are clamped, tiny
// negative discriminants count as zero, and every candidate word is checked to end at the
// target before it is used.
#pragma once

#include <ompl/base/spaces/SE2StateSpace.h>

#include <array>
#include <cstdint>

namespace pathdeform::planning {

/// A pose in the plane: position [m] and heading [rad].
struct SE2Pose {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

enum class DubinsTurn : std::uint8_t { Left, Straight, Right };

/// Three segments driven forwards; lengths in units of the turning radius (an arc of length
/// l turns the heading by l rad).
struct DubinsWord {
  std::array<DubinsTurn, 3> types{DubinsTurn::Left, DubinsTurn::Straight, DubinsTurn::Left};
  std::array<double, 3> lengths{0.0, 0.0, 0.0};
  double length() const { return lengths[0] + lengths[1] + lengths[2]; }
};

/// The shortest of the six words LSL, RSR, LSR, RSL, RLR, LRL from `from` to `to` for a
/// turning radius `radius` > 0. Identical poses give the empty word (all lengths 0).
DubinsWord shortestDubinsWord(const SE2Pose& from, const SE2Pose& to, double radius);

/// The pose reached after driving `s` (in units of the radius, clamped to [0, length]) along
/// `word` from `from`.
SE2Pose dubinsPoseAt(const SE2Pose& from, const DubinsWord& word, double radius, double s);

/// SE(2) with the forward-only Dubins distance (radius times the shortest word's length) and
/// interpolation along that word. Not a metric, not symmetric (as OMPL's Dubins space with
/// isSymmetric = false). Bounds, sampling, extent and valid segment counts are SE2's.
class DubinsSpace : public ompl::base::SE2StateSpace {
 public:
  explicit DubinsSpace(double turning_radius);

  double turningRadius() const { return radius_; }
  /// The shortest word from `from` to `to`, lengths in units of the turning radius.
  DubinsWord word(const ompl::base::State* from, const ompl::base::State* to) const;

  bool isMetricSpace() const override { return false; }
  bool hasSymmetricDistance() const override { return false; }
  bool hasSymmetricInterpolate() const override { return false; }
  void sanityChecks() const override;

  double distance(const ompl::base::State* state1, const ompl::base::State* state2) const override;
  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                   ompl::base::State* state) const override;

 private:
  double radius_;
};

}  // namespace pathdeform::planning
