#pragma once
/// The reactive loop of the paper (spec §13): find the first configuration of the remaining
/// path in collision, deform an interval around it that keeps clear of the robot, splice it
/// back, and ask for a stop before the interval while it is still in collision.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "pathdeform/deformer.hpp"
#include "pathdeform/potential.hpp"

namespace pathdeform::reactive {

struct ReactiveSettings {
  double half_width = 2.5;        ///< W: half the interval length [units of s]
  double stop_distance = 1.0;     ///< delta_stop: the interval starts at least this far ahead [s]
  double min_length = 1.5;        ///< an interval shorter than this is widened backward [s]
  int iterations_per_cycle = 40;  ///< deformation budget per perception cycle
  /// [I] Wall-clock budget of a control cycle [s]: the deformation stops before an iteration
  /// that would end past it (CycleReport::deadline). Infinity (null in a scenario): none, so
  /// that a simulation gives the same result on any machine; a robot sets it below its period.
  double cycle_budget = std::numeric_limits<double>::infinity();
  /// Scan points, and the free space the beams observed, older than this are forgotten [s]
  /// (30: a robot that waited before a blocked passage still knows the space it came through,
  /// which it may back into).
  double memory = 30.0;
  double point_spacing = 0.05;    ///< a scan point in the cell (of this size) of a kept or known
                                  ///< point is merged into it [m]
  double headroom = 0.05;         ///< [I] the deformation aims at clearance + headroom, so that
                                  ///< tracking errors keep the robot above the clearance [m]
  int stall_cycles = 10;          ///< cycles without fewer colliding samples before the interval
                                  ///< is widened, then (when it cannot grow) called blocked
  int max_replans = 3;            ///< replans from where the robot stands before it is blocked
  /// [I] Never blind: the robot moves only where every footprint it sweeps lies in cells a
  /// sensor observed free within `memory` (or its own body filled); false: the paper's
  /// robot, which trusts what it does not see.
  bool require_seen = true;
  double seen_cell = 0.05;     ///< cell of the observed-space grid [m]
  double seen_range = 5.0;     ///< beams mark space observed up to this far from the sensor [m]
  /// [I] Cells within this of a footprint must be observed too, unless an obstacle point the
  /// robot knows or remembers lies within twice this of them (the cells behind a surface a
  /// sensor saw): a beam passing beside an obstacle marks cells the obstacle partly fills, and
  /// the obstacle's unobserved interior lies within a cell's diagonal of its faces [m].
  /// 0: the footprint's own cells alone.
  double seen_margin = 0.075;
  double start_margin = 0.3;   ///< at the start, the space within this of the robot's bodies
                               ///< counts as observed (whoever put the robot there saw it) [m]
  double unseen_wait = 1.0;    ///< waiting before unobserved space this long starts a replan
                               ///< [s]
  /// [I] A robot that can turn on the spot (every body turning about frame 0's origin: the
  /// unicycle), having waited unseen_wait before unobserved space, first turns on the spot to
  /// look (by 2 pi minus its widest sensor's field of view, at most pi, and back) where the
  /// turn sweeps only observed space clear of what it knows, once per place; then it replans.
  bool look_around = true;
};

/// What one perception cycle did.
struct CycleReport {
  bool ran = false;                     ///< a perception cycle ran (a scan was given)
  bool deformed = false;                ///< an interval was deformed this cycle
  double sigma_a = 0.0, sigma_b = 0.0;  ///< the interval [units of s along the global path]
  int iterations = 0;
  Status status = Status::CollisionFree;  ///< of the interval after this cycle
  double compute_time = 0.0;              ///< [s]
  bool new_interval = false;              ///< a new first collision changed the interval
  bool blocked = false;  ///< the interval stays in collision and no longer improves
  /// The cycle's budget (ReactiveSettings::cycle_budget) stopped the deformation before its
  /// iterations_per_cycle: the next iteration would have ended past it.
  bool deadline = false;
};

/// Open-addressing set of cell keys. clear() is O(1) (a generation stamp); inserting keys up to
/// the capacity reached before allocates nothing.
class CellSet {
 public:
  void clear() {
    size_ = 0;
    if (++stamp_ == 0) {  // wrapped: every slot back to unused
      std::fill(stamps_.begin(), stamps_.end(), 0u);
      stamp_ = 1;
    }
  }
  /// True when the key was not in the set.
  bool insert(long long key);
  bool contains(long long key) const;
  std::size_t size() const { return size_; }

 private:
  std::size_t slot(long long key) const;
  void grow();
  std::vector<long long> keys_;
  std::vector<std::uint32_t> stamps_;  // a slot is used when its stamp is the current one
  std::uint32_t stamp_ = 1;
  std::size_t size_ = 0;
};

class ReactiveNavigator {
 public:
  /// static_points: obstacles known beforehand (the map the path was planned on).
  ReactiveNavigator(const KinematicModel& model, std::vector<Body> bodies,
                    DeformationSettings deformation, ReactiveSettings reactive, Path global,
                    std::vector<Vec2> static_points);

  /// What the known obstacles are beyond their points: polygons whose interior is an obstacle
  /// too (ObstaclePoints::setSolids: a path through one is in collision however large it is)
  /// and the extent of a point (ObstaclePoints::setPointExtent: half a map cell's diagonal).
  /// Call before the first cycle.
  void setKnownShapes(std::vector<Polygon> solids, double point_extent);

  /// One perception cycle at time t with the robot at sigma_robot and a fresh scan. The
  /// deformation ends before `deadline` (steady_clock) when it can tell that the next
  /// iteration would not (CycleReport::deadline).
  CycleReport cycle(double t, double sigma_robot, std::span<const Vec2> scan_points,
                    std::chrono::steady_clock::time_point deadline =
                        std::chrono::steady_clock::time_point::max());

  const Path& path() const { return path_; }
  const std::vector<Body>& bodies() const { return bodies_; }
  /// Replaces the path (a replan from where the robot stands): the interval is dropped, the
  /// remembered scan points are kept.
  void setPath(Path path);
  /// True while an interval in collision lies ahead: the robot must not pass sigma_a.
  bool intervalActive() const { return active_; }
  double intervalStart() const { return sigma_a_; }
  /// The obstacle points in use (static and remembered scan points).
  const std::vector<Vec2>& points() const { return index_->points(); }
  /// Whether an obstacle point in use lies within r of p.
  bool pointWithin(const Vec2& p, double r) const;
  /// Signed clearance of configuration q to those points, capped at `cap` [m].
  double clearance(ConstVecRef q, double cap) const {
    return potential_.clearance(*index_, q, cap);
  }
  /// The samples whose kept collision answer (the navigator tests a sample again only when it
  /// or the points near it changed) differs from a test now: 0, unless that bookkeeping is
  /// wrong. For tests; it tests every sample.
  int staleChecks() const;
  /// Changes whenever the path changes (a deformed interval spliced in, setPath).
  long pathVersion() const { return path_version_; }
  /// Changes whenever the obstacle points in use change (a scan merged, points forgotten).
  long pointsVersion() const { return points_version_; }

 private:
  bool collides(int j);
  bool testSample(int j) const;
  int firstCollision(int from);
  void forgetChecks(int from, int to);
  struct KeptCell;
  void pointsChanged(std::span<const KeptCell> sighted);
  void rebuildPoints(double t, std::span<const Vec2> scan_points);
  long long cellKey(const Vec2& p) const;

  const KinematicModel& model_;
  std::vector<Body> bodies_;
  DeformationSettings deformation_;
  ReactiveSettings reactive_;
  Path path_;
  std::vector<Vec2> static_points_;
  // The remembered scan points: one per cell of point_spacing, its latest sighting, newest
  // first (the vectors keep their capacity: no allocation once at their steady size).
  struct KeptCell {
    long long key;
    double t;
    Vec2 p;
  };
  std::vector<KeptCell> kept_, fresh_;
  std::vector<Vec2> seen_;  // kept_'s points, indexed
  // The static points' index and cells are built once; each cycle only the remembered scan
  // points are indexed, as a layer over the static index.
  std::unique_ptr<ObstaclePoints> static_index_;
  CellSet static_cells_, cells_, coarse_;
  std::unique_ptr<ObstaclePoints> index_;
  ObstaclePotential potential_;          // clearance tests on the whole path
  std::unique_ptr<Deformer> deformer_;  // the interval deformation
  std::vector<Path> locals_;            // interval paths of the last few sizes
  Path& localPath(int samples);
  double detection_clearance_ = 0.0;
  bool active_ = false;
  int ja_ = 0, jb_ = 0;  // interval sample indices
  double sigma_a_ = 0.0;
  int stall_cycles_ = 0;
  int best_colliding_ = 0;
  long path_version_ = 0, points_version_ = 0;
  // collides(j) per sample of path_, and the box (footprints grown by the reach of a point
  // that could change it) that new points must meet to change it.
  struct SampleCheck {
    enum State : unsigned char { Unknown, Clear, Colliding } state = Unknown;
    Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();
  };
  std::vector<SampleCheck> checks_;
  Mat3X frame_jacobian_;
};

}  // namespace pathdeform::reactive
