// Local steering between two poses, for the planner's search and its shortcut pass: every
// Reeds-Shepp word (not only the shortest, so that a cost other than length can choose), Dubins
// curves driven forwards or backwards, and turn-drive-turn for a unicycle that turns on the
// spot. Every curve is a list of pieces (arcs, straights, turns on the spot) evaluated in
// closed form. Private to the planning library.
#pragma once

#include <ompl/base/spaces/SE2StateSpace.h>

#include <vector>

#include "dubins.hpp"

namespace pathdeform::planning {

/// One piece of the reference point's motion: an arc (kappa != 0), a straight, or a turn on
/// the spot (length 0, turn != 0).
struct Piece {
  double length = 0.0;  ///< signed distance travelled [m], negative backwards
  double kappa = 0.0;   ///< heading change per metre of signed length [1/m]
  double turn = 0.0;    ///< heading change on the spot [rad]
  double headingChange() const { return length * kappa + turn; }
};

using Curve = std::vector<Piece>;

/// The pose after the fraction f in [0, 1] of `piece` from `p`.
SE2Pose advance(const SE2Pose& p, const Piece& piece, double f = 1.0);
/// The pose at the end of `curve` from `start`.
SE2Pose endOf(const SE2Pose& start, const Curve& curve);

/// Bound on the displacement of any point within `reach` of the reference point along the
/// piece [m]: |length| (1 + reach |kappa|) + reach |turn|.
double sweep(const Piece& piece, double reach);
double sweep(const Curve& curve, double reach);

/// The planner's cost [m]: forward length + reverse_penalty x reversed length of the
/// reference point (turns on the spot cost nothing).
double cost(const Curve& curve, double reverse_penalty);
/// Total |heading change| [rad]: the tie-break between curves of equal cost.
double turning(const Curve& curve);

/// Every Reeds-Shepp word (Reeds & Shepp 1990, the families CSC, CCC, CCCC, CCSC, CCSCC with
/// their time-flipped, reflected and backward forms) from `from` to `to` for the turning
/// radius `radius` > 0, each checked to end at `to` (1e-9 radius, 1e-9 rad) before it is
/// returned; empty pieces dropped. The shortest of them is the Reeds-Shepp distance.
std::vector<Curve> reedsSheppCurves(const SE2Pose& from, const SE2Pose& to, double radius);

/// The shortest Dubins curve from `from` to `to` driven forwards.
Curve dubinsForward(const SE2Pose& from, const SE2Pose& to, double radius);
/// The shortest curve from `from` to `to` driven backwards only: the forward Dubins curve
/// from `to` to `from`, played backward.
Curve dubinsBackward(const SE2Pose& from, const SE2Pose& to, double radius);

/// Turn on the spot to face `to` (backward: to face away from it), drive straight to it, turn
/// to its heading; a pure turn when the positions coincide (below 1e-12 m).
Curve turnDriveTurn(const SE2Pose& from, const SE2Pose& to, bool backward);
/// Of the two turn-drive-turn curves, the one that turns less (forward on a tie).
Curve leastTurningTurnDriveTurn(const SE2Pose& from, const SE2Pose& to);

/// The pose at the fraction t in [0, 1] of `curve` from `start`, measured in sweep(., reach).
SE2Pose poseAtSweep(const SE2Pose& start, const Curve& curve, double reach, double t);

/// SE(2) with turn-drive-turn curves (turning radius 0): the distance is sweep(curve,
/// turn_weight), interpolation follows the curve. With reverse, the curve that turns less of
/// the forward and backward ones (symmetric); without, forward only (not symmetric).
class TurnDriveTurnSpace : public ompl::base::SE2StateSpace {
 public:
  TurnDriveTurnSpace(bool reverse, double turn_weight);

  /// The curve from `from` to `to`.
  Curve curve(const ompl::base::State* from, const ompl::base::State* to) const;
  double turnWeight() const { return weight_; }

  bool isMetricSpace() const override { return false; }
  bool hasSymmetricDistance() const override { return reverse_; }
  bool hasSymmetricInterpolate() const override { return reverse_; }
  void sanityChecks() const override;

  double distance(const ompl::base::State* state1, const ompl::base::State* state2) const override;
  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                   ompl::base::State* state) const override;

 private:
  bool reverse_;
  double weight_;  ///< metres per radian of turn in the distance
};

}  // namespace pathdeform::planning
