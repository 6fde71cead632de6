#pragma once
/// Basic types shared by the whole library.
///
/// Frame notation (after Drake): W is the world frame, F a body frame riding on the robot.
/// p_WQ is the position of point Q in W, X_WF the pose of frame F in W.

#include <Eigen/Core>

namespace pathdeform {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;
using Vec2 = Eigen::Vector2d;
using Mat3X = Eigen::Matrix<double, 3, Eigen::Dynamic>;
using Mat2X = Eigen::Matrix<double, 2, Eigen::Dynamic>;

/// Largest configuration dimension the library supports, so that per-sample scratch
/// (frame Jacobians) lives on the stack.
inline constexpr int kMaxDimension = 16;
using FrameJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, kMaxDimension>;

using ConstVecRef = Eigen::Ref<const Eigen::VectorXd>;
using VecRef = Eigen::Ref<Eigen::VectorXd>;
using MatRef = Eigen::Ref<Eigen::MatrixXd>;
using Mat3XRef = Eigen::Ref<Mat3X>;

/// Planar pose X_WF of a frame: origin p_WF [m] and heading [rad].
struct Pose2 {
  Vec2 origin = Vec2::Zero();
  double heading = 0.0;

  /// p_WQ for a point given in this frame (p_FQ).
  Vec2 apply(const Vec2& p_FQ) const;
  /// p_FQ for a point given in the world frame (p_WQ).
  Vec2 inverseApply(const Vec2& p_WQ) const;
};

}  // namespace pathdeform
