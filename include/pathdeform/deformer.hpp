#pragma once
/// The deformation loop of Table I (spec §12).

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "pathdeform/basis.hpp"
#include "pathdeform/geometry.hpp"
#include "pathdeform/model.hpp"
#include "pathdeform/path.hpp"
#include "pathdeform/potential.hpp"

namespace pathdeform {

/// How a deformation run ended.
enum class Status {
  CollisionFree,        ///< every sample clear of every obstacle point by `clearance`
  MaxIterations,        ///< iteration budget spent
  TimeBudget,           ///< time budget spent
  Stalled,              ///< no progress over `stall_iterations` iterations
  EndpointInCollision,  ///< the first or last configuration collides or violates a bound
  RankDeficient,        ///< sigma_min(LP) too small: the endpoints cannot be held (spec §5.5)
  NumericalFailure,     ///< a non-finite number appeared
  InvalidInput,         ///< settings or path rejected
};

/// "collision_free", "max_iterations", "time_budget", "stalled", "endpoint_in_collision",
/// "rank_deficient", "numerical_failure", "invalid_input".
std::string to_string(Status status);

/// Which direction formula to use (spec §5).
enum class Direction {
  Optimal,  ///< L2-normalised direction projected in F-coordinates, (19) and §5.4 (paper)
  Simple,   ///< projected steepest descent with L^+ (spec §5.2)
};

/// "optimal", "simple".
std::string to_string(Direction direction);

/// What to do with the component of grad U along the path (spec §15.1).
enum class TangentialGradient {
  Remove,  ///< [I] default: project it out, so re-parameterisation earns nothing
  Keep,    ///< the paper: the full gradient, which lets samples crowd and reverse
};
/// "remove", "keep".
std::string to_string(TangentialGradient mode);

/// Every parameter of the deformation, with its unit and default.
struct DeformationSettings {
  int fourier_order = 3;     ///< q: p = k (2q+1) basis functions
  double d0 = 0.1;           ///< potential: force bound at contact [m]
  double d1 = 0.6;           ///< potential: range of influence [m]
  double eta_max = 0.03;     ///< largest displacement of a configuration per iteration
  double alpha = 1.0;        ///< nonholonomic correction gain, 0 < alpha <= 1 (spec §6)
  double clearance = 0.05;   ///< stop-test margin: success needs this distance [m]
  /// Success also needs the path admissible: max over cells of |u_perp| (spec §2.2) at most
  /// this [per unit of s]. Typical deformed paths reach 1e-4 .. 1e-3.
  double admissibility_tolerance = 0.01;
  int max_iterations = 500;  ///< iteration budget
  /// [I] Wall-clock budget [s], a deadline: an iteration that would end past it (by the
  /// longest recent iteration on this path size) is not started (status TimeBudget).
  double time_budget = std::numeric_limits<double>::infinity();
  int stall_iterations = 100;  ///< stop as Stalled after this many iterations without progress
  Direction direction = Direction::Optimal;
  InsideMode inside = InsideMode::Penetration;  ///< [I] default; Zero is the paper's
  bool decoupled_correction = true;  ///< [I] separate step for the correction (spec §7.3)
  TangentialGradient tangential_gradient = TangentialGradient::Remove;  ///< [I] spec §15.1
  /// [I] No step adds a cusp (a change of frame 0's direction of travel, pathMotion in
  /// path.hpp) to the path deform() was given, nor reverses its first or last moving cell (a
  /// cusp where an interval meets the rest of the path). Left alone, the minimum-norm direction
  /// slows the cells next to the fixed ends until the robot backs up there (issue 12). Three
  /// parts: a barrier potential on each moving cell's displacement along frame 0's heading;
  /// the speed input's perturbations vanish on cells that do not move (turns on the spot); a
  /// step that would still add a cusp is halved (at most 12 times), then refused (status
  /// Stalled). false: the paper's direction and step as they come.
  bool prevent_new_cusps = true;
  double rank_tolerance = 1e-10;  ///< min sigma_min(LP) / sigma_max(LP)
  double bound_d0 = 0.05;         ///< coordinate-bound potential: d_0 [rad]
  double bound_d1 = 0.25;         ///< coordinate-bound potential: range [rad]

  /// Empty when valid, otherwise "field: reason".
  std::string validate() const;
};

/// Diagnostics of one iteration (spec §17), all computed without I/O.
struct IterationReport {
  int iteration = 0;                ///< 1-based
  double potential = 0.0;           ///< V = int U ds before the update
  double potential_monitor = 0.0;   ///< V_c (inside points count v(0)) before the update
  double step = 0.0;                ///< delta tau (the obstacle part's step when decoupled)
  double correction_step = 0.0;     ///< step of the correction part (decoupled only)
  double eta_norm = 0.0;            ///< |eta|_inf before scaling
  int colliding_samples = 0;        ///< samples closer than `clearance` (after the update)
  double min_clearance = 0.0;       ///< smallest signed clearance over the samples [m] (after)
  double boundary_residual = 0.0;   ///< |L lambda + eta_1(S)|
  double sigma_min = 0.0;           ///< smallest singular value of LP
  double max_u_perp = 0.0;          ///< max over cells of |u_perp| before the update
  /// Cells whose motion between their two samples is not proven collision-free (after the
  /// update; tested only when no sample collides, 0 otherwise). See Deformer::sweptClear.
  int unproven_cells = 0;
  /// maxNonholonomicDeviation (path.hpp) after the update, tested only when the path is clear
  /// (every sample and every cell); -1 when not tested.
  double end_u_perp = -1.0;
  double predicted_decrease = 0.0;  ///< mu^T lambda_obstacle (<= 0)
  /// Times the step was halved because it would have added a cusp (prevent_new_cusps).
  int cusp_halvings = 0;
  /// The step was refused because even the smallest one would have added a cusp.
  bool cusp_refused = false;
  bool updated = true;  ///< false when the step was refused (rank deficiency, non-finite, cusp)
};

/// True when an iteration's path passes the whole success test: every sample clear by the
/// margin, the motion of every cell proven clear, and max |u_perp| within the tolerance.
bool passesSuccessTest(const IterationReport& report, const DeformationSettings& settings);

/// Outcome of a run.
struct DeformationResult {
  Status status = Status::InvalidInput;
  int iterations = 0;
  std::string message;  ///< human-readable reason when not CollisionFree
};

/// Called after every iteration with its report and the updated path.
using IterationCallback = std::function<void(const IterationReport&, const Path&)>;

/// Deforms paths of one model and robot geometry. It owns the workspace of Table I,
/// allocated when a path of a new size is first seen (the last 8 sizes are kept): after that
/// an iteration allocates nothing. Not thread-safe: use one Deformer per thread.
class Deformer {
 public:
  Deformer(const KinematicModel& model, std::vector<Body> bodies, DeformationSettings settings);
  ~Deformer();
  Deformer(Deformer&&) noexcept;

  const DeformationSettings& settings() const { return settings_; }
  /// Sets settings().time_budget for the next runs (a control loop's remaining cycle time):
  /// positive, or infinity for none.
  void setTimeBudget(double seconds);
  const KinematicModel& model() const { return model_; }
  const std::vector<Body>& bodies() const { return bodies_; }

  /// Runs iterations on `path` until it is collision-free or a budget ends (spec §12). The
  /// first and last samples never change. When an endpoint is closer than `clearance` to an
  /// obstacle (but not in collision), the stop test uses that smaller distance as margin.
  /// [I] A run that ends without success leaves `path` at the last iterate whose samples all
  /// keep the model's coordinate bounds (hitch, steering), when the current one does not
  /// (the message says which iteration).
  DeformationResult deform(Path& path, const ObstaclePoints& obstacles,
                           const IterationCallback& callback = {});

  /// Whether deform writes DeformationResult::message (default true). A caller in a control
  /// loop that reads only the status turns it off: deform then allocates nothing once its
  /// workspace is sized.
  void setMessages(bool on) { messages_ = on; }

  /// One iteration of Table I. Call prepare() first (deform does).
  IterationReport iterate(Path& path, const ObstaclePoints& obstacles);
  /// Sizes the workspace for a path, and takes its frame-0 motion (cusps, first and last
  /// directions) as the one no step may add to (prevent_new_cusps).
  void prepare(const Path& path);

  /// Samples within `clearance` of an obstacle point or violating a bound; also sets the
  /// smallest clearance found.
  int collidingSamples(const Path& path, const ObstaclePoints& obstacles,
                       double* min_clearance = nullptr) const;
  /// The swept test of the success criterion: the motion between samples j and j+1 is the
  /// linear interpolation of the configurations; a body point moves along it by at most
  /// delta = 1.1 (|dO| + R |dpsi|) (frame origin displacement, heading change, R the body's
  /// largest vertex distance from its frame origin; 10 % slack for the curvature within a
  /// sub-cell), so the clearance anywhere on the cell is at least min(c_j, c_{j+1}) - delta/2.
  /// A cell is proven clear when that bound is positive, possibly after halving it (down to
  /// sub-cells of 1e-4 m of motion, and at most 4,096 clearance queries per cell): every
  /// body's swept motion is collision-free. Returns
  /// the number of cells not proven clear; `clear` holds the samples' clearances (capped at
  /// d1), `first_cell` (when given) receives the first such cell or -1.
  int unprovenCells(const Path& path, const ObstaclePoints& obstacles, const double* clear,
                    int* first_cell = nullptr) const;

  /// Signed clearance of one configuration (capped at `cap`) [m].
  double clearance(ConstVecRef q, const ObstaclePoints& obstacles,
                   double cap = std::numeric_limits<double>::infinity()) const;

  /// The last iteration's quantities, for tests: lambda (p), L (n x p), eta_1(S) (n),
  /// the Gram matrix G (p x p) and mu (p).
  struct Internals {
    Vec lambda, mu, eta1_end;
    Mat L, G;
  };
  Internals internals() const;

 private:
  struct Workspace;
  // Potential, gradient and clearance at every node of q into the workspace; returns the
  // clearances (capped at d1).
  const double* evaluatePotential(const Mat& q, const ObstaclePoints& obstacles);
  bool allWithinBounds(const Path& path) const;
  // prevent_new_cusps: the reference travel of the path (cell directions, cusps), and the
  // barrier that keeps the moving cells' directions (its gradient into the workspace's grad).
  void prepareTravel(const Path& path);
  void addTravelBarrier(const Mat& q, double h);
  // The success test after the samples' clearances: the swept cells, then admissibility.
  void successTest(const Path& path, const ObstaclePoints& obstacles, const double* clear,
                   IterationReport& rep);
  std::vector<double> body_radius_;  // per body: largest vertex distance to its frame origin
  const KinematicModel& model_;
  std::vector<Body> bodies_;
  DeformationSettings settings_;
  FourierBasis basis_;
  ObstaclePotential potential_;
  BoundPotential bound_potential_;
  std::unique_ptr<Workspace> ws_;
  std::vector<std::unique_ptr<Workspace>> spare_;
  bool messages_ = true;  // other path sizes, least recently used first
};

}  // namespace pathdeform
