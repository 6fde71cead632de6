#pragma once
/// Running a deformation and keeping what the caller wants to look at: snapshots of the
/// path, the per-iteration diagnostics and the final metrics. No I/O.

#include <utility>
#include <vector>

#include "pathdeform/deformer.hpp"

namespace pathdeform {

/// Quality figures of a deformed path.
struct PathMetrics {
  double min_clearance = 0.0;               ///< smallest signed clearance over the samples [m]
  double endpoint_error = 0.0;              ///< largest change of the first and last configuration
  double max_nonholonomic_deviation = 0.0;  ///< max over cells of |u_perp|
  bool bounds_satisfied = true;             ///< every coordinate bound holds on every sample
};

/// Measures `path` against `reference` (for the endpoints) and the obstacles.
PathMetrics measure(const Deformer& deformer, const Path& reference, const Path& path,
                    const ObstaclePoints& obstacles);

/// Everything a run produced.
struct DeformationRecord {
  Path initial;
  Path final;
  DeformationResult result;
  std::vector<IterationReport> history;
  std::vector<std::pair<int, Path>> snapshots;  ///< (iteration, path), iteration 0 = initial
  PathMetrics metrics;
  double compute_time = 0.0;  ///< wall-clock time of the deformation [s]
};

/// Deforms `initial` and records up to `snapshot_count` intermediate paths, spread evenly
/// over the iterations (the initial and final paths are always kept as well).
DeformationRecord recordDeformation(Deformer& deformer, const Path& initial,
                                    const ObstaclePoints& obstacles, int snapshot_count = 6);

}  // namespace pathdeform
