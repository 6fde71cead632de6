#pragma once
/// Kinematic models: driftless systems q' = sum_i u_i X_i(q) (spec §2).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pathdeform/types.hpp"

namespace pathdeform {

/// |q[index]| <= max_abs must hold along a path (car steering, trailer hitch angle).
struct CoordinateBound {
  int index = 0;
  double max_abs = 0.0;  ///< [rad] for angles
};

/// A driftless control system with an extended field basis (spec §2.2).
///
/// The n columns of B(q) = [X_1 ... X_n] are the k control fields followed by n-k extra
/// fields that make B invertible. The model also says where its bodies ride: frame 0 is the
/// robot's own frame; other frames (a trailer) follow from q.
///
/// Models are immutable and thread-safe. The built-in models never allocate in their
/// evaluation functions.
class KinematicModel {
 public:
  virtual ~KinematicModel() = default;

  virtual std::string name() const = 0;
  virtual int n() const = 0;  ///< configuration dimension
  virtual int k() const = 0;  ///< number of real inputs (k < n)

  /// B(q) = [X_1 ... X_n] (n x n), spec §2.2.
  virtual void fields(ConstVecRef q, MatRef B) const = 0;
  /// dX_i/dq (n x n) for field index i in [0, n).
  virtual void fieldJacobian(int i, ConstVecRef q, MatRef dX) const = 0;
  /// A(q, u) = sum_{i<n} u_i dX_i/dq (q), (22) spec §2.4.
  virtual void contractedJacobian(ConstVecRef q, ConstVecRef u, MatRef A) const = 0;

  /// Number of body frames (at least 1; frame 0 is "robot").
  virtual int frameCount() const { return 1; }
  virtual std::string frameName(int frame) const;
  /// Pose X_WF of frame `frame`, and its Jacobian d(x_F, y_F, heading_F)/dq (3 x n) into J.
  virtual Pose2 framePose(int frame, ConstVecRef q, Mat3XRef J) const;

  /// Coordinates that are angles (unwrapped along a path, never differenced across 2 pi).
  virtual std::vector<int> angleCoordinates() const { return {2}; }
  /// Bounds |q_i| <= max that every admissible path must respect.
  virtual std::vector<CoordinateBound> bounds() const { return {}; }
  /// Names of the coordinates, for figures and files ("x", "y", "theta", ...).
  virtual std::vector<std::string> coordinateNames() const;
};

/// Index of a frame by name, or -1.
int findFrame(const KinematicModel& model, const std::string& name);

/// Unicycle (Hilare 2 alone): q = (x, y, theta); u_1 speed [m/s], u_2 turning rate [rad/s].
/// Extra field X_3 = (-sin theta, cos theta, 0): lateral slip.
class Unicycle final : public KinematicModel {
 public:
  std::string name() const override { return "unicycle"; }
  int n() const override { return 3; }
  int k() const override { return 2; }
  void fields(ConstVecRef q, MatRef B) const override;
  void fieldJacobian(int i, ConstVecRef q, MatRef dX) const override;
  void contractedJacobian(ConstVecRef q, ConstVecRef u, MatRef A) const override;
};

/// Hilare 2 towing a trailer, q = (x, y, theta, phi), spec §9. phi is the trailer angle
/// relative to the robot; the trailer heading is theta + phi. Frame 1, "trailer", has its
/// origin at the hitch and its x axis along theta + phi.
class Trailer final : public KinematicModel {
 public:
  /// l_r: robot centre to hitch [m]; l_t: hitch to trailer axle [m];
  /// max_hitch_angle: bound on |phi| [rad] (Move3D's Hilare 2: 70 deg).
  explicit Trailer(double l_r = 0.65, double l_t = 0.90,
                   double max_hitch_angle = 1.2217304763960306);

  std::string name() const override { return "trailer"; }
  int n() const override { return 4; }
  int k() const override { return 2; }
  void fields(ConstVecRef q, MatRef B) const override;
  void fieldJacobian(int i, ConstVecRef q, MatRef dX) const override;
  void contractedJacobian(ConstVecRef q, ConstVecRef u, MatRef A) const override;
  int frameCount() const override { return 2; }
  std::string frameName(int frame) const override;
  Pose2 framePose(int frame, ConstVecRef q, Mat3XRef J) const override;
  std::vector<int> angleCoordinates() const override { return {2, 3}; }
  std::vector<CoordinateBound> bounds() const override;
  std::vector<std::string> coordinateNames() const override;

  double l_r() const { return l_r_; }
  double l_t() const { return l_t_; }
  double maxHitchAngle() const { return max_hitch_; }

 private:
  double l_r_, l_t_, max_hitch_;
};

/// Car-like robot, q = (x, y, theta, phi) with phi the steering angle, spec §10. The frame
/// origin is the rear-axle midpoint. u_1 speed [m/s], u_2 steering rate [rad/s].
class Car final : public KinematicModel {
 public:
  /// wheelbase [m]; max_steering: bound on |phi| [rad]. Defaults: F1TENTH (shared/data/robots).
  explicit Car(double wheelbase = 0.3302, double max_steering = 0.4189);

  std::string name() const override { return "car"; }
  int n() const override { return 4; }
  int k() const override { return 2; }
  void fields(ConstVecRef q, MatRef B) const override;
  void fieldJacobian(int i, ConstVecRef q, MatRef dX) const override;
  void contractedJacobian(ConstVecRef q, ConstVecRef u, MatRef A) const override;
  std::vector<CoordinateBound> bounds() const override;
  std::vector<std::string> coordinateNames() const override;

  double wheelbase() const { return wheelbase_; }
  double maxSteering() const { return max_steering_; }

 private:
  double wheelbase_, max_steering_;
};

/// A tractor (a unicycle or a car) towing N >= 0 trailers with off-axle hitching, q = (x, y,
/// theta, [steering], phi_1 ... phi_N) (issue 16). phi_i is trailer i's heading relative to
/// the body before it; frame i ("trailer<i>") has its origin at trailer i's hitch and its x
/// axis along trailer i's heading; trailer i's axle is `length` behind its hitch; the first
/// hitch is `hitch` behind the tractor's frame origin (the unicycle's centre, the car's rear
/// axle), each next one `hitch` behind the previous trailer's axle (a negative hitch lies
/// ahead of it, as a semi-trailer's kingpin over a truck's fifth wheel).
///
/// Inputs: u_1 the speed of the tractor's frame origin, u_2 its turning rate (unicycle) or
/// steering rate (car). Each trailer follows from the no-slip condition at its axle: with
/// (v, w) the speed and turning rate of the body before it, v' = v cos phi - h w sin phi and
/// w' = (-v sin phi - h w cos phi) / l. The extra fields (spec §2.2): the tractor's lateral
/// slip, for the car a yaw rate not from the steering (the trailers following it), then for
/// every trailer the transposed no-slip covector of its axle (spec §9.1); with one trailer
/// behind a unicycle B is exactly the `Trailer` model's. Jacobians are exact, by forward-mode
/// automatic differentiation (Eigen's AutoDiffScalar, no heap) of the same code.
class Articulated final : public KinematicModel {
 public:
  enum class Tractor { Unicycle, Car };
  struct Link {
    double hitch = 0.65;   ///< previous axle (tractor: frame origin) to this hitch, behind [m]
    double length = 0.90;  ///< hitch to this trailer's axle [m], > 0
    double max_angle = 1.2217304763960306;  ///< bound on |phi_i| [rad], in (0, pi)
  };
  /// At most kMaxTrailers trailers; wheelbase and max_steering are the car's.
  static constexpr int kMaxTrailers = 10;
  Articulated(Tractor tractor, std::vector<Link> trailers, double wheelbase = 0.3302,
              double max_steering = 0.4189);

  /// "unicycle+2 trailers", "car+1 trailer".
  std::string name() const override;
  int n() const override { return first_trailer_ + trailerCount(); }
  int k() const override { return 2; }
  void fields(ConstVecRef q, MatRef B) const override;
  void fieldJacobian(int i, ConstVecRef q, MatRef dX) const override;
  void contractedJacobian(ConstVecRef q, ConstVecRef u, MatRef A) const override;
  int frameCount() const override { return 1 + trailerCount(); }
  std::string frameName(int frame) const override;
  Pose2 framePose(int frame, ConstVecRef q, Mat3XRef J) const override;
  std::vector<int> angleCoordinates() const override;
  std::vector<CoordinateBound> bounds() const override;
  std::vector<std::string> coordinateNames() const override;

  Tractor tractor() const { return tractor_; }
  const std::vector<Link>& trailers() const { return trailers_; }
  int trailerCount() const { return static_cast<int>(trailers_.size()); }
  /// Index in q of phi_1 (3 behind a unicycle, 4 behind a car).
  int firstTrailerCoordinate() const { return first_trailer_; }
  double wheelbase() const { return wheelbase_; }
  double maxSteering() const { return max_steering_; }

 private:
  Tractor tractor_;
  std::vector<Link> trailers_;
  double wheelbase_, max_steering_;
  int first_trailer_;
};

/// A model from user-supplied vector fields, with central finite-difference Jacobians, so
/// that any driftless system (two trailers, ...) can be used without writing derivatives.
/// Evaluations allocate; use a built-in model where a control loop must not.
class FieldModel final : public KinematicModel {
 public:
  /// Returns B(q) = [X_1 ... X_n] (n x n).
  using FieldsFn = std::function<Mat(const Vec& q)>;
  /// Returns the pose (x, y, heading) of a body frame.
  using FrameFn = std::function<Pose2(const Vec& q)>;

  struct Frame {
    std::string name;
    FrameFn pose;
  };

  /// frames: body frames, the first one being "robot". When empty, frame "robot" is
  /// (q_0, q_1, q_2). fd_step: finite-difference step.
  FieldModel(std::string name, int n, int k, FieldsFn fields, std::vector<Frame> frames = {},
             std::vector<int> angle_coordinates = {2}, std::vector<CoordinateBound> bounds = {},
             double fd_step = 1e-6);

  std::string name() const override { return name_; }
  int n() const override { return n_; }
  int k() const override { return k_; }
  void fields(ConstVecRef q, MatRef B) const override;
  void fieldJacobian(int i, ConstVecRef q, MatRef dX) const override;
  void contractedJacobian(ConstVecRef q, ConstVecRef u, MatRef A) const override;
  int frameCount() const override { return static_cast<int>(frames_.size()); }
  std::string frameName(int frame) const override;
  Pose2 framePose(int frame, ConstVecRef q, Mat3XRef J) const override;
  std::vector<int> angleCoordinates() const override { return angles_; }
  std::vector<CoordinateBound> bounds() const override { return bounds_; }

 private:
  std::string name_;
  int n_, k_;
  FieldsFn fields_;
  std::vector<Frame> frames_;
  std::vector<int> angles_;
  std::vector<CoordinateBound> bounds_;
  double h_;
};

}  // namespace pathdeform
