#pragma once
/// Paths: configurations sampled uniformly in s over [0, S] (spec §8).

#include <vector>

#include "pathdeform/model.hpp"
#include "pathdeform/types.hpp"

namespace pathdeform {

/// N+1 configurations q_j = q(s_j), s_j = j S / N, stored as the columns of an n x (N+1)
/// matrix. Angles are unwrapped reals along the path.
class Path {
 public:
  Path() = default;
  /// length: S > 0 (units of s); samples: n x (N+1) with N >= 1.
  Path(double length, Mat samples);
  /// Becomes Path(length, samples), reusing this path's buffer when the size is the same.
  void assign(double length, const Eigen::Ref<const Mat>& samples);

  int n() const { return static_cast<int>(q_.rows()); }
  int cells() const { return static_cast<int>(q_.cols()) - 1; }    ///< N
  int sampleCount() const { return static_cast<int>(q_.cols()); }  ///< N+1
  double length() const { return length_; }                        ///< S
  double step() const { return length_ / cells(); }                ///< h = S/N
  double s(int j) const { return j * step(); }

  const Mat& samples() const { return q_; }
  Mat& samples() { return q_; }
  auto sample(int j) const { return q_.col(j); }
  auto front() const { return q_.col(0); }
  auto back() const { return q_.col(q_.cols() - 1); }

  /// Linear interpolation at s in [0, S] (clamped).
  Vec at(double s) const;
  /// The same path resampled with `cells` uniform cells (linear interpolation).
  Path resampled(int cells) const;
  /// The same configurations in reverse order: the motion played backward (inputs negated).
  Path reversed() const;

 private:
  double length_ = 0.0;
  Mat q_;
};

/// Inputs held constant over a stretch of s.
struct InputSegment {
  Vec inputs;           ///< k values (u_1 .. u_k)
  double length = 0.0;  ///< extent of s [units of s], > 0
};

/// Integrates q' = sum_{i<k} u_i X_i(q) from `start` over the segments with the implicit
/// midpoint scheme of spec §8, on a uniform grid with step at most `max_step`. The recovered
/// inputs (recoverInputs) of the result are the given ones, with u_perp = 0 to round-off.
Path integrateInputs(const KinematicModel& model, const Vec& start,
                     const std::vector<InputSegment>& segments, double max_step);

/// Cell inputs of the extended system, u_{j+1/2} = B(qbar_j)^{-1} (q_{j+1} - q_j)/h (spec §8
/// step 1), into u (n x N).
void recoverInputs(const KinematicModel& model, const Path& path, Mat& u);

/// The path's nonholonomic deviation, the measure the success tests bound: max over cells of
/// |u_perp| (the Euclidean norm of the recovered inputs u_{k+1} .. u_n, spec §2.2) divided by
/// min(1, mean over cells of |u|). For a path parameterised as usual (|u| about 1 or
/// more) that is |u_perp| per unit of s; otherwise it does not depend on the scale of s, so a
/// path that slides sideways cannot pass by being given a huge length. 0 for an admissible
/// path (and for one that does not move); NaN when a recovered input is not finite. Sets
/// *worst_cell (when given) to the cell reaching it.
double maxNonholonomicDeviation(const KinematicModel& model, const Path& path,
                                int* worst_cell = nullptr);

/// How a path moves the robot's frame (frame 0): forward and reversed length, cusps, curvature.
struct PathMotion {
  double length = 0.0;           ///< distance travelled by frame 0's origin [m]
  double reversed_length = 0.0;  ///< the part of it driven backward (along -x of frame 0) [m]
  int cusps = 0;                 ///< changes of the direction of travel (forward <-> backward)
  int turns_in_place = 0;        ///< runs of cells that turn frame 0 without moving its origin
  double max_curvature = 0.0;    ///< largest |d heading / d distance| over moving cells [1/m]
};

/// The motion of frame 0 along the path, cell by cell. A cell moves forward or backward by
/// the sign of its displacement along frame 0's heading at the cell's start; a cell whose
/// origin moves less than `still` [m] (a turn on the spot, a stop) carries no direction, so a
/// cusp is counted between two moving cells of opposite directions, whatever lies between.
PathMotion pathMotion(const KinematicModel& model, const Path& path, double still = 1e-9);

/// Replaces every angle coordinate by its unwrapped value along the samples.
void unwrapAngles(const KinematicModel& model, Mat& samples);

}  // namespace pathdeform
