#include "pathdeform/reactive/navigator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace pathdeform::reactive {

ReactiveNavigator::ReactiveNavigator(const KinematicModel& model, std::vector<Body> bodies,
                                     DeformationSettings deformation, ReactiveSettings reactive,
                                     Path global, std::vector<Vec2> static_points)
    : model_(model),
      bodies_(std::move(bodies)),
      deformation_(deformation),
      reactive_(reactive),
      path_(std::move(global)),
      static_points_(std::move(static_points)),
      potential_(model_, bodies_, PotentialShape{deformation_.d0, deformation_.d1},
                 deformation_.inside) {
  detection_clearance_ = deformation_.clearance;
  deformation_.clearance =
      std::min(deformation_.clearance + reactive_.headroom, 0.9 * deformation_.d1);
  deformation_.max_iterations = std::max(1, reactive_.iterations_per_cycle);
  deformation_.stall_iterations =
      std::max(deformation_.stall_iterations, deformation_.max_iterations + 1);
  if (const std::string why = deformation_.validate(); !why.empty())
    throw std::invalid_argument("deformation settings: " + why);
  static_index_ = std::make_unique<ObstaclePoints>(static_points_);
  // Known points occupy their cells: a scan point of a mapped wall adds nothing.
  for (const Vec2& p : static_points_) static_cells_.insert(cellKey(p));
  kept_.reserve(1024);
  frame_jacobian_.resize(3, model_.n());
  index_ = std::make_unique<ObstaclePoints>(*static_index_, std::vector<Vec2>{});
}

void ReactiveNavigator::setKnownShapes(std::vector<Polygon> solids, double point_extent) {
  if (!solids.empty()) static_index_->setSolids(std::move(solids));
  static_index_->setPointExtent(point_extent);
  index_ = std::make_unique<ObstaclePoints>(*static_index_, std::vector<Vec2>{});
  ++points_version_;
  checks_.clear();
}

void ReactiveNavigator::setPath(Path path) {
  path_ = std::move(path);
  ++path_version_;
  checks_.clear();
  active_ = false;
  ja_ = jb_ = 0;
  sigma_a_ = 0.0;
  stall_cycles_ = 0;
  best_colliding_ = 0;
}

std::size_t CellSet::slot(long long key) const {
  // splitmix64's finaliser: neighbouring cells spread over the table.
  auto z = static_cast<std::uint64_t>(key) + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return static_cast<std::size_t>(z ^ (z >> 31)) & (keys_.size() - 1);
}

bool CellSet::contains(long long key) const {
  if (keys_.empty()) return false;
  for (std::size_t i = slot(key);; i = (i + 1) & (keys_.size() - 1)) {
    if (stamps_[i] != stamp_) return false;
    if (keys_[i] == key) return true;
  }
}

bool CellSet::insert(long long key) {
  if (2 * (size_ + 1) > keys_.size()) grow();  // at most half full
  for (std::size_t i = slot(key);; i = (i + 1) & (keys_.size() - 1)) {
    if (stamps_[i] != stamp_) {
      keys_[i] = key, stamps_[i] = stamp_, ++size_;
      return true;
    }
    if (keys_[i] == key) return false;
  }
}

void CellSet::grow() {
  std::vector<long long> old_keys;
  std::vector<std::uint32_t> old_stamps;
  old_keys.swap(keys_), old_stamps.swap(stamps_);
  const std::uint32_t live = stamp_;
  keys_.assign(std::max<std::size_t>(64, 2 * old_keys.size()), 0);
  stamps_.assign(keys_.size(), 0);
  stamp_ = 1, size_ = 0;
  for (std::size_t i = 0; i < old_keys.size(); ++i)
    if (old_stamps[i] == live) insert(old_keys[i]);
}

long long ReactiveNavigator::cellKey(const Vec2& p) const {
  const double c = reactive_.point_spacing;
  return (static_cast<long long>(std::floor(p.x() / c)) << 32) ^
         (static_cast<long long>(std::floor(p.y() / c)) & 0xffffffffLL);
}

void ReactiveNavigator::rebuildPoints(double t, std::span<const Vec2> scan_points) {
  // Forget scan points older than `memory`; merge points closer than `point_spacing`: a cell
  // keeps its latest sighting. kept_ lists the cells newest sighting first, so its times do
  // not increase and the expired cells are at its end.
  const double forget_before = t - reactive_.memory;
  const bool forgot = !kept_.empty() && kept_.back().t < forget_before;
  if (scan_points.empty() && !forgot) return;  // the same points as last cycle
  cells_.clear();
  fresh_.clear();
  // The new scan, newest first (its last point is the latest), then the cells kept before
  // that it did not sight again: the order of the cells' latest sightings.
  for (std::size_t i = scan_points.size(); i-- > 0;) {
    const Vec2& p = scan_points[i];
    const long long key = cellKey(p);
    if (!static_cells_.contains(key) && cells_.insert(key)) fresh_.push_back({key, t, p});
  }
  const std::size_t sighted = fresh_.size();  // the cells this scan sighted
  for (const KeptCell& c : kept_) {
    if (c.t < forget_before) break;
    if (cells_.insert(c.key)) fresh_.push_back(c);
  }
  kept_.swap(fresh_);
  seen_.clear();
  for (const KeptCell& c : kept_) seen_.push_back(c.p);
  // Only the scan points are indexed; the static index underneath is shared.
  index_->assignLayer(*static_index_, seen_);
  ++points_version_;
  pointsChanged(std::span<const KeptCell>(kept_.data(), sighted));
}

// The interval's own path, one per size among the last few (as the Deformer's workspaces):
// returning to an interval length allocates nothing.
Path& ReactiveNavigator::localPath(int samples) {
  for (std::size_t i = 0; i < locals_.size(); ++i)
    if (locals_[i].sampleCount() == samples) {
      std::rotate(locals_.begin() + std::ptrdiff_t(i), locals_.begin() + std::ptrdiff_t(i) + 1,
                  locals_.end());  // most recently used last
      return locals_.back();
    }
  if (locals_.size() >= 8) locals_.erase(locals_.begin());
  locals_.emplace_back(1.0, Mat::Zero(model_.n(), samples));
  return locals_.back();
}

// Detection uses the clearance margin; deformation aims at margin + headroom, so a deformed
// interval is not picked again at once and tracking errors stay above the margin.
bool ReactiveNavigator::pointWithin(const Vec2& p, double r) const {
  bool found = false;
  index_->forEachWithin(p, r, [&found](std::size_t) { found = true; });
  return found;
}

// The answer per sample is kept (checks_) until the sample or the points near it change: the
// path ahead of a long path is not tested again at every scan.
bool ReactiveNavigator::collides(int j) {
  if (checks_.size() != std::size_t(path_.sampleCount())) {
    checks_.assign(std::size_t(path_.sampleCount()), SampleCheck{});
  }
  SampleCheck& check = checks_[std::size_t(j)];
  if (check.state != SampleCheck::Unknown) return check.state == SampleCheck::Colliding;
  const bool hit = testSample(j);
  const auto q = path_.sample(j);
  // The footprints' box, grown by how near a point must come to change the answer.
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Body& body : bodies_) {
    const Pose2 X = model_.framePose(body.frame, q, frame_jacobian_);
    for (const Vec2& v : body.polygon) {
      const Vec2 w = X.apply(v);
      lo = lo.cwiseMin(w), hi = hi.cwiseMax(w);
    }
  }
  const double grow =
      std::max(deformation_.d1, detection_clearance_) + index_->pointExtent() + 0.01;
  check.lo = lo.array() - grow;
  check.hi = hi.array() + grow;
  check.state = hit ? SampleCheck::Colliding : SampleCheck::Clear;
  return hit;
}

bool ReactiveNavigator::testSample(int j) const {
  const auto q = path_.sample(j);
  if (potential_.clearance(*index_, q, deformation_.d1) < detection_clearance_) return true;
  for (const auto& b : model_.bounds())
    if (!(std::abs(q[b.index]) <= b.max_abs)) return true;
  return false;
}

int ReactiveNavigator::staleChecks() const {
  int stale = 0;
  for (std::size_t j = 0; j < checks_.size(); ++j)
    if (checks_[j].state != SampleCheck::Unknown &&
        (checks_[j].state == SampleCheck::Colliding) != testSample(int(j)))
      ++stale;
  return stale;
}

void ReactiveNavigator::forgetChecks(int from, int to) {
  for (int j = std::max(from, 0); j <= to && j < int(checks_.size()); ++j)
    checks_[std::size_t(j)].state = SampleCheck::Unknown;
}

// The points in use changed: `sighted` came in (new, or a cell's point moved to its latest
// sighting), perhaps others were forgotten. A sample whose footprints' grown box meets a
// coarse cell holding a sighted point may collide now, and a colliding one may be clear (a
// forgotten point only ever raises a clearance).
void ReactiveNavigator::pointsChanged(std::span<const KeptCell> sighted) {
  constexpr double kCoarse = 0.5;  // [m]
  const auto coarse = [](double v) { return static_cast<long long>(std::floor(v / kCoarse)); };
  const auto key = [](long long ix, long long iy) { return (ix << 32) ^ (iy & 0xffffffffLL); };
  coarse_.clear();
  for (const KeptCell& c : sighted) coarse_.insert(key(coarse(c.p.x()), coarse(c.p.y())));
  for (SampleCheck& c : checks_) {
    if (c.state == SampleCheck::Unknown) continue;
    if (c.state == SampleCheck::Colliding) {
      c.state = SampleCheck::Unknown;
      continue;
    }
    if (coarse_.size() == 0) continue;  // nothing came in: a clear sample stays clear
    const long long x0 = coarse(c.lo.x()), x1 = coarse(c.hi.x());
    const long long y0 = coarse(c.lo.y()), y1 = coarse(c.hi.y());
    if ((x1 - x0 + 1) * (y1 - y0 + 1) > 64) {  // a large box: not worth the lookups
      c.state = SampleCheck::Unknown;
      continue;
    }
    bool near = false;
    for (long long iy = y0; iy <= y1 && !near; ++iy)
      for (long long ix = x0; ix <= x1 && !near; ++ix) near = coarse_.contains(key(ix, iy));
    if (near) c.state = SampleCheck::Unknown;
  }
}

int ReactiveNavigator::firstCollision(int from) {
  for (int j = std::max(from, 0); j < path_.sampleCount(); ++j)
    if (collides(j)) return j;
  return -1;
}

CycleReport ReactiveNavigator::cycle(double t, double sigma_robot,
                                     std::span<const Vec2> scan_points,
                                     std::chrono::steady_clock::time_point deadline) {
  CycleReport rep;
  rep.ran = true;
  rebuildPoints(t, scan_points);

  const double h = path_.step();
  const int N = path_.cells();
  // Cells covering a length, at most the whole path (a tiny step would overflow an int).
  const auto cellsFor = [h, N](double length) {
    return static_cast<int>(std::clamp(std::ceil(length / h), 0.0, double(N)));
  };
  const int j_robot = cellsFor(sigma_robot);
  const int j_min = std::min(N, j_robot + 1);  // the interval never contains the robot
  const int jc = firstCollision(j_min);
  if (jc < 0) {
    active_ = false;
    return rep;
  }
  // A new first collision (none active, or outside the active interval) sets the interval
  // [sigma_c - W, sigma_c + W] with sigma_a >= sigma_robot + delta_stop (spec §13).
  if (!active_ || jc < ja_ || jc > jb_) {
    const int w = cellsFor(reactive_.half_width);
    const int j_stop = std::min(N, j_robot + cellsFor(reactive_.stop_distance));
    int ja = std::max(jc - w, j_stop);
    if (ja >= jc) ja = std::max(j_min, jc - 1);  // too close to centre: start just ahead
    // [I] The interval also covers the whole run of colliding samples after sigma_c (a long
    // robot, or a trailer, collides over more than its own length), plus W beyond it.
    int j_end = jc;
    while (j_end < N && collides(j_end + 1)) ++j_end;
    int jb = std::min(N, j_end + w);
    const int min_cells = cellsFor(reactive_.min_length);
    if (jb - ja < min_cells) ja = std::max(j_min, jb - min_cells);
    // The interval's ends cannot move: slide them onto free samples.
    while (ja > j_min && collides(ja)) --ja;
    while (jb < N && collides(jb)) ++jb;
    if (jb - ja < 2 || collides(ja) || collides(jb)) {
      rep.blocked = true;  // the collision is at the robot or at the goal itself
      active_ = true;
      ja_ = ja, jb_ = jb;
      sigma_a_ = ja * h;
      rep.status = Status::EndpointInCollision;
      rep.sigma_a = ja * h;
      rep.sigma_b = jb * h;
      return rep;
    }
    ja_ = ja, jb_ = jb;
    sigma_a_ = ja * h;
    active_ = true;
    rep.new_interval = true;
    stall_cycles_ = 0;
    best_colliding_ = std::numeric_limits<int>::max();
  }
  rep.sigma_a = ja_ * h;
  rep.sigma_b = jb_ * h;
  if (jb_ - ja_ < 2) {  // an interval kept from a blocked cycle: nothing to deform
    rep.blocked = true;
    rep.status = Status::EndpointInCollision;
    return rep;
  }

  // Deform the interval within the cycle's budget, then splice it back: its first and last
  // samples are unchanged, so the global path stays continuous.
  Path& local = localPath(jb_ - ja_ + 1);
  local.assign(path_.step() * (jb_ - ja_), path_.samples().middleCols(ja_, jb_ - ja_ + 1));
  if (!deformer_ || deformer_->settings().max_iterations != deformation_.max_iterations) {
    deformer_ = std::make_unique<Deformer>(model_, bodies_, deformation_);
    deformer_->setMessages(false);  // the cycle reads the status only
  }
  const auto t0 = std::chrono::steady_clock::now();
  double budget = deformation_.time_budget;
  if (deadline != std::chrono::steady_clock::time_point::max())
    budget = std::min(budget, std::max(1e-9, std::chrono::duration<double>(deadline - t0).count()));
  if (deformer_->settings().time_budget != budget) deformer_->setTimeBudget(budget);
  const DeformationResult res = deformer_->deform(local, *index_);
  rep.compute_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rep.iterations = res.iterations;
  rep.status = res.status;
  rep.deformed = res.iterations > 0;
  rep.deadline = res.status == Status::TimeBudget;
  if (res.iterations > 0) {
    path_.samples().middleCols(ja_ + 1, jb_ - ja_ - 1) =
        local.samples().middleCols(1, jb_ - ja_ - 1);
    ++path_version_;
    forgetChecks(ja_ + 1, jb_ - 1);
  }

  if (res.status == Status::CollisionFree) {
    active_ = false;
    return rep;
  }
  // A cycle whose deadline left no time for an iteration tells nothing of progress.
  if (rep.deadline && res.iterations == 0) return rep;
  const int colliding = deformer_->collidingSamples(local, *index_);
  if (colliding < best_colliding_) {
    best_colliding_ = colliding;
    stall_cycles_ = 0;
  } else {
    ++stall_cycles_;
  }
  const bool hopeless = res.status == Status::EndpointInCollision ||
                        res.status == Status::RankDeficient ||
                        res.status == Status::NumericalFailure;
  if (stall_cycles_ >= reactive_.stall_cycles && !hopeless) {
    // [I] No progress: give the deformation more room before calling the interval blocked.
    const int w = cellsFor(reactive_.half_width);
    int ja = std::max(j_min, ja_ - w / 2), jb = std::min(N, jb_ + w);
    while (ja > j_min && collides(ja)) --ja;
    while (jb < N && collides(jb)) ++jb;
    if ((ja < ja_ || jb > jb_) && !collides(ja) && !collides(jb)) {
      ja_ = ja, jb_ = jb;
      sigma_a_ = ja * h;
      stall_cycles_ = 0;
      best_colliding_ = std::numeric_limits<int>::max();
      return rep;
    }
  }
  rep.blocked = hopeless || stall_cycles_ >= reactive_.stall_cycles;
  return rep;
}

}  // namespace pathdeform::reactive
