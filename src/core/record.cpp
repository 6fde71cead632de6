#include "pathdeform/record.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace pathdeform {

PathMetrics measure(const Deformer& deformer, const Path& reference, const Path& path,
                    const ObstaclePoints& obstacles) {
  PathMetrics m;
  m.min_clearance = std::numeric_limits<double>::infinity();
  for (int j = 0; j < path.sampleCount(); ++j)
    m.min_clearance = std::min(m.min_clearance, deformer.clearance(path.sample(j), obstacles));
  m.endpoint_error = std::max((path.front() - reference.front()).lpNorm<Eigen::Infinity>(),
                              (path.back() - reference.back()).lpNorm<Eigen::Infinity>());
  Mat u;
  const KinematicModel& model = deformer.model();
  recoverInputs(model, path, u);
  const int k = model.k();
  for (int j = 0; j < u.cols(); ++j)
    m.max_nonholonomic_deviation =
        std::max(m.max_nonholonomic_deviation, u.col(j).tail(model.n() - k).norm());
  for (const auto& b : model.bounds())
    for (int j = 0; j < path.sampleCount(); ++j)
      if (!(std::abs(path.sample(j)[b.index]) <= b.max_abs)) m.bounds_satisfied = false;
  return m;
}

DeformationRecord recordDeformation(Deformer& deformer, const Path& initial,
                                    const ObstaclePoints& obstacles, int snapshot_count) {
  DeformationRecord rec;
  rec.initial = initial;
  Path path = initial;
  // Keep at most 2 * snapshot_count candidates: when full, drop every other one and double
  // the stride, so the kept iterations stay evenly spread whatever the run length.
  const std::size_t capacity = static_cast<std::size_t>(std::max(1, snapshot_count)) * 2;
  int stride = 1;
  std::vector<std::pair<int, Path>> kept;
  const auto t0 = std::chrono::steady_clock::now();
  rec.result = deformer.deform(path, obstacles, [&](const IterationReport& r, const Path& p) {
    rec.history.push_back(r);
    if (snapshot_count <= 0 || r.iteration % stride != 0) return;
    kept.emplace_back(r.iteration, p);
    if (kept.size() >= capacity) {
      std::vector<std::pair<int, Path>> half;
      for (std::size_t i = 1; i < kept.size(); i += 2) half.push_back(std::move(kept[i]));
      kept = std::move(half);
      stride *= 2;
    }
  });
  rec.compute_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rec.final = path;
  rec.snapshots.emplace_back(0, initial);
  if (!kept.empty() && kept.back().first == rec.result.iterations) kept.pop_back();  // = final
  const std::size_t want = static_cast<std::size_t>(std::max(0, snapshot_count));
  for (std::size_t i = 0; i < want && i < kept.size(); ++i) {
    const std::size_t idx = kept.size() <= want ? i : (i * kept.size()) / want;
    rec.snapshots.push_back(kept[idx]);
  }
  rec.snapshots.emplace_back(rec.result.iterations, path);
  rec.metrics = measure(deformer, initial, path, obstacles);
  return rec;
}

}  // namespace pathdeform
