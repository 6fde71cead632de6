// The scene helpers that the workspace figure, the simulation figures and the animation
// share (scene.hpp): boxes and views, the map raster, obstacles, footprints and scan points
// as plot items, the thinning of dense points, the times at which scan points were seen.

#include "scene.hpp"

#include "pathdeform/models.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "pathdeform/sim/sensor.hpp"
#include "plot.hpp"

namespace pathdeform::render {

namespace scene {

using plot::Color;
using plot::Marker;
using plot::Panel;
using plot::Stroke;

void Box::add(const Vec2& p) {
  if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return;
  x0 = std::min(x0, p.x());
  y0 = std::min(y0, p.y());
  x1 = std::max(x1, p.x());
  y1 = std::max(y1, p.y());
}

void Box::add(const Polygon& polygon) {
  for (const Vec2& v : polygon) add(v);
}

void Box::add(const Box& box) {
  if (!box.valid()) return;
  add(Vec2(box.x0, box.y0));
  add(Vec2(box.x1, box.y1));
}

namespace {

std::uint32_t rgb(const Color& c) {
  auto byte = [](double v) { return static_cast<std::uint32_t>(std::lround(255.0 * v)); };
  return (byte(c.r) << 16) | (byte(c.g) << 8) | byte(c.b);
}

}  // namespace

namespace {

std::uint64_t cellKey(double x, double y, double cell) {
  auto index = [&](double v) {
    const double i = std::clamp(std::floor(v / cell), -2.0e9, 2.0e9);
    return static_cast<std::uint64_t>(static_cast<std::uint32_t>(static_cast<std::int32_t>(i)));
  };
  return (index(x) << 32) | index(y);
}

}  // namespace

NearRegion::NearRegion(const std::vector<std::vector<Vec2>>& polylines, double radius) {
  if (!(radius > 0.0) || !std::isfinite(radius)) return;
  // Cells of a quarter radius; each segment walked in steps of at most half a cell. A point
  // within `radius` of a segment is within radius + cell / 4 of a step: the cells around
  // every step that such a point can lie in are near (what counts as near reaches at most
  // radius + (1/4 + 2 sqrt 2) cells, 1.8 radii). A very long path gets coarser cells (more
  // counts as near, never less).
  double length = 0.0;
  for (const auto& line : polylines) {
    for (std::size_t i = 1; i < line.size(); ++i) {
      const double d = (line[i] - line[i - 1]).norm();
      if (std::isfinite(d)) length += d;
    }
  }
  constexpr double kMaxSteps = 1e5;
  cell_ = std::max(0.25 * radius, 2.0 * length / kMaxSteps);
  const int reach = static_cast<int>(std::floor((radius + 0.25 * cell_) / cell_)) + 1;
  // Only the cells that a point within radius + cell / 4 of some point of the step's cell
  // can lie in (a disc of cells, not the square).
  std::vector<std::pair<int, int>> offsets;
  const double reach_sq = std::pow((radius + 0.25 * cell_) / cell_, 2);
  for (int dx = -reach; dx <= reach; ++dx) {
    for (int dy = -reach; dy <= reach; ++dy) {
      const double gx = std::max(0, std::abs(dx) - 1), gy = std::max(0, std::abs(dy) - 1);
      if (gx * gx + gy * gy <= reach_sq) offsets.emplace_back(dx, dy);
    }
  }
  auto mark = [&](const Vec2& p) {
    for (const auto& [dx, dy] : offsets) {
      cells_.insert(cellKey(p.x() + dx * cell_, p.y() + dy * cell_, cell_));
    }
  };
  for (const auto& line : polylines) {
    const Vec2* prev = nullptr;
    for (const Vec2& p : line) {
      if (!p.allFinite() || std::abs(p.x()) > 1e15 || std::abs(p.y()) > 1e15) {
        prev = nullptr;
        continue;
      }
      if (prev == nullptr) {
        mark(p);
      } else {
        const double d = (p - *prev).norm();
        const int steps = static_cast<int>(std::min(std::ceil(d / (0.5 * cell_)), kMaxSteps));
        for (int k = 1; k <= steps; ++k)
          mark(*prev + (p - *prev) * (static_cast<double>(k) / steps));
      }
      prev = &p;
    }
  }
}

bool NearRegion::near(const Vec2& p) const {
  return !cells_.empty() && p.allFinite() && cells_.count(cellKey(p.x(), p.y(), cell_)) > 0;
}

NearRegion nearRegion(const Scene& scenario, const std::vector<const Mat*>& paths) {
  const KinematicModel& model = *scenario.model;
  std::vector<const Body*> bodies;
  double radius = 0.0;
  for (const Body& b : scenario.bodies) {
    if (b.frame < 0 || b.frame >= model.frameCount() || b.polygon.size() < 2) continue;
    bodies.push_back(&b);
    if (std::isfinite(b.radius)) radius = std::max(radius, b.radius);
  }
  const double d1 = std::isfinite(scenario.settings.d1) ? scenario.settings.d1 : kNearMarginCap;
  radius += std::clamp(d1, 0.0, kNearMarginCap);
  if (!(radius > 0.0)) radius = kNearMarginCap;
  std::vector<std::vector<Vec2>> lines;
  FrameJacobian J(3, model.n());
  for (const Mat* q : paths) {
    if (q == nullptr || q->rows() != model.n() || q->cols() == 0) continue;
    if (bodies.empty() && model.n() >= 2) {
      std::vector<Vec2> line;
      for (Eigen::Index j = 0; j < q->cols(); ++j) line.emplace_back((*q)(0, j), (*q)(1, j));
      lines.push_back(std::move(line));
    }
    for (const Body* b : bodies) {
      std::vector<Vec2> line;
      line.reserve(static_cast<std::size_t>(q->cols()));
      for (Eigen::Index j = 0; j < q->cols(); ++j) {
        if (!q->col(j).allFinite()) {
          line.emplace_back(std::numeric_limits<double>::quiet_NaN(), 0.0);
          continue;
        }
        line.push_back(model.framePose(b->frame, q->col(j), J).apply(b->center));
      }
      lines.push_back(std::move(line));
    }
  }
  return NearRegion(lines, radius);
}

NearRegion nearRegion(const Scene& scenario, const sim::Trace& trace) {
  std::vector<const Mat*> paths{&trace.planned.samples(), &trace.final_path.samples(), &trace.q};
  for (const auto& snap : trace.snapshots) paths.push_back(&snap.second.samples());
  if (trace.planned.sampleCount() == 0) paths.push_back(&scenario.initial_path.samples());
  return nearRegion(scenario, paths);
}

std::vector<std::size_t> thinPoints(const std::vector<Vec2>& points, const Box& box, double cell,
                                    const NearRegion& near, std::size_t max_far) {
  std::vector<std::size_t> kept, far;
  const bool clip = box.valid();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec2& p = points[i];
    if (!p.allFinite()) continue;
    if (clip && !(p.x() >= box.x0 && p.x() <= box.x1 && p.y() >= box.y0 && p.y() <= box.y1)) {
      continue;
    }
    (near.near(p) ? kept : far).push_back(i);
  }
  if (!(cell > 0.0) || !std::isfinite(cell)) cell = 1e-6;
  std::vector<std::size_t> chosen;
  // Coarser cells until few enough: a real scan lies on walls (a few thousand cells), but a
  // noisy or very long one must not make an SVG of many MB.
  for (int pass = 0; pass < 40; ++pass) {
    std::unordered_set<std::uint64_t> taken;
    chosen.clear();
    for (std::size_t i : far) {
      if (taken.insert(cellKey(points[i].x(), points[i].y(), cell)).second) chosen.push_back(i);
    }
    if (chosen.size() <= max_far) break;
    cell *= std::max(1.2, std::sqrt(static_cast<double>(chosen.size()) / static_cast<double>(max_far)));
  }
  if (chosen.size() > max_far) chosen.resize(max_far);
  kept.insert(kept.end(), chosen.begin(), chosen.end());
  std::sort(kept.begin(), kept.end());
  return kept;
}

std::string countLabel(std::size_t total, std::size_t kept) {
  if (kept >= total) return std::to_string(total);
  return std::to_string(total) + ", thinned away from the paths";
}

Box mapBox(const maps::OccupancyMap& map) {
  const Eigen::Vector4d b = map.bounds();
  Box box;
  box.add(Vec2(b[0], b[1]));
  box.add(Vec2(b[2], b[3]));
  return box;
}

std::shared_ptr<const plot::Raster> mapRaster(const maps::OccupancyMap& map) {
  auto raster = std::make_shared<plot::Raster>();
  if (map.width() <= 0 || map.height() <= 0) return raster;
  raster->width = map.width();
  raster->height = map.height();
  raster->x = map.origin().origin.x();
  raster->y = map.origin().origin.y();
  raster->yaw = map.origin().heading;
  raster->resolution = map.resolution();
  const std::uint32_t free = rgb(kFreeCell), occupied = rgb(kOccupiedCell),
                      unknown = rgb(kUnknownCell);
  raster->rgb.resize(static_cast<std::size_t>(map.width()) *
                     static_cast<std::size_t>(map.height()));
  std::size_t i = 0;
  for (int row = 0; row < map.height(); ++row) {
    for (int col = 0; col < map.width(); ++col) {
      const maps::Cell cell = map.at(col, row);
      raster->rgb[i++] = cell == maps::Cell::Free       ? free
                         : cell == maps::Cell::Occupied ? occupied
                                                        : unknown;
    }
  }
  return raster;
}

Box view(const Scene& scenario, const Box& interest, MapView mode) {
  Box out;
  if (scenario.drawnMap() && scenario.drawnMap()->width() > 0 && scenario.drawnMap()->height() > 0) {
    const Box whole = mapBox(*scenario.drawnMap());
    if (mode == MapView::WholeMap || !interest.valid()) {
      out = whole;
      out.add(interest);
    } else {
      // The margin is kept within the map, unless what matters lies outside it.
      const Box grown = interest.grown(kMapViewMargin);
      Box limit = whole;
      limit.add(interest);
      out = {std::max(grown.x0, limit.x0), std::max(grown.y0, limit.y0),
             std::min(grown.x1, limit.x1), std::min(grown.y1, limit.y1)};
    }
  } else if (interest.valid()) {
    out = interest.grown(kPlainViewMargin);
  }
  if (!out.valid()) out = {-1.0, -1.0, 1.0, 1.0};
  return out;
}

void setView(Panel& panel, const Box& box) {
  panel.x.min = box.x0;
  panel.x.max = box.x1;
  panel.y.min = box.y0;
  panel.y.max = box.y1;
}

void addMap(Panel& panel, const std::shared_ptr<const plot::Raster>& raster,
            const std::string& name) {
  if (!raster || raster->empty()) return;
  panel.raster(raster);
  const Stroke edge{Color{0.55, 0.55, 0.55}, 1.0, {}};
  const std::vector<std::pair<Color, const char*>> shades{
      {kFreeCell, "free"}, {kOccupiedCell, "occupied"}, {kUnknownCell, "unknown"}};
  for (const auto& [color, label] : shades) {
    const std::uint32_t want = rgb(color);
    if (std::find(raster->rgb.begin(), raster->rgb.end(), want) != raster->rgb.end()) {
      panel.legendBox(color, edge, name + ": " + label);
    }
  }
}

std::string mapName(const Scene& scenario) {
  return scenario.map ? "map" : "world.map (not known to the robot)";
}

double frameTraceOffset(const KinematicModel& model, int frame) {
  const ModelDescription* d = describeModel(model);
  return d && d->trace_offset ? d->trace_offset(model, frame) : 0.0;
}

std::string frameTraceName(const KinematicModel& model) {
  const ModelDescription* d = describeModel(model);
  return d && !d->trace_name.empty() ? d->trace_name : "frame 1 origin";
}

namespace {

void polygonItem(Panel& panel, const Polygon& polygon, Color fill, Stroke edge, std::string label) {
  std::vector<double> xs, ys;
  for (const Vec2& v : polygon) {
    xs.push_back(v.x());
    ys.push_back(v.y());
  }
  panel.polygon(std::move(xs), std::move(ys), fill, std::move(edge), std::move(label));
}

}  // namespace

void addKnownObstacles(Panel& panel, const Scene& scenario,
                       const std::vector<Vec2>& points, bool labels) {
  for (const Polygon& polygon : scenario.polygons) {
    polygonItem(panel, polygon, kKnownFill, {kKnownEdge, 1.0, {}},
                labels ? "known obstacles (planned around)" : "");
  }
  if (!points.empty()) {
    std::vector<double> xs, ys;
    for (const Vec2& p : points) {
      xs.push_back(p.x());
      ys.push_back(p.y());
    }
    panel.points(std::move(xs), std::move(ys), Marker::Circle, 4.0, Color{0.2, 0.2, 0.2},
                 labels ? "known obstacle points (" +
                              countLabel(scenario.points.size(), points.size()) + ")"
                        : "");
  }
}

void addUnmappedObstacles(Panel& panel, const Scene& scenario, bool labels) {
  for (const Polygon& polygon : scenario.world_obstacles) {
    polygonItem(panel, polygon, kUnmappedFill, {kUnmappedEdge, 1.2, {}},
                labels ? kUnmappedLabel : "");
  }
}

void addScanPoints(Panel& panel, const std::vector<Vec2>& points, const Box& box, double cell,
                   const NearRegion& near, const std::string& label) {
  std::vector<double> xs, ys;
  for (std::size_t i : thinPoints(points, box, std::max(cell, 1e-6), near, kMaxScanDots)) {
    xs.push_back(points[i].x());
    ys.push_back(points[i].y());
  }
  panel.points(std::move(xs), std::move(ys), Marker::Square, 2.6, kScanColor, label);
}

void addFootprint(Panel& panel, const Scene& scenario, ConstVecRef q, double fill_alpha,
                  double width, const std::optional<std::string>& label_suffix) {
  const KinematicModel& model = *scenario.model;
  if (q.size() != model.n() || !q.allFinite()) return;
  std::vector<Body> bodies;
  for (const Body& b : scenario.bodies) {
    if (b.frame >= 0 && b.frame < model.frameCount() && b.polygon.size() >= 2) bodies.push_back(b);
  }
  const auto polygons = sim::footprints(model, bodies, q);
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    const int frame = bodies[i].frame;
    const Color c = frame == 0 ? plot::palette::kVermillion : plot::palette::kBlue;
    polygonItem(panel, polygons[i], c.withAlpha(fill_alpha), {c, width, {}},
                label_suffix ? model.frameName(frame) + " footprint" + *label_suffix : "");
  }
}

Box obstacleBox(const Scene& scenario) {
  Box box;
  for (const Polygon& p : scenario.polygons) box.add(p);
  for (const Polygon& p : scenario.world_obstacles) box.add(p);
  for (const Vec2& p : scenario.points) box.add(p);
  return box;
}

Box footprintBox(const Scene& scenario, const Mat& q, Eigen::Index stride) {
  Box box;
  const KinematicModel& model = *scenario.model;
  if (q.rows() != model.n() || q.cols() == 0) return box;
  std::vector<Body> bodies;
  for (const Body& b : scenario.bodies) {
    if (b.frame >= 0 && b.frame < model.frameCount() && b.polygon.size() >= 2) bodies.push_back(b);
  }
  stride = std::max<Eigen::Index>(stride, 1);
  for (Eigen::Index j = 0; j < q.cols(); j += stride) {
    if (!q.col(j).allFinite()) continue;
    for (const Polygon& p : sim::footprints(model, bodies, q.col(j))) box.add(p);
  }
  if (q.col(q.cols() - 1).allFinite()) {
    for (const Polygon& p : sim::footprints(model, bodies, q.col(q.cols() - 1))) box.add(p);
  }
  return box;
}

Box interestBox(const Scene& scenario, const sim::Trace& trace) {
  const int n = scenario.model->n();
  Box box = obstacleBox(scenario);
  auto addPath = [&](const Path& path) {
    if (path.sampleCount() == 0 || path.n() != n) return;
    box.add(footprintBox(scenario, path.samples(), std::max(1, path.sampleCount() / 40)));
  };
  addPath(trace.planned);
  addPath(trace.final_path);
  for (const auto& snap : trace.snapshots) addPath(snap.second);
  if (hasSteps(trace, n))
    box.add(footprintBox(scenario, trace.q, std::max<Eigen::Index>(1, trace.q.cols() / 60)));
  if (trace.planned.sampleCount() == 0) addPath(scenario.initial_path);  // a run that never started
  return box;
}

bool hasSteps(const sim::Trace& trace, int n) {
  return !trace.t.empty() && trace.q.rows() == n &&
         trace.q.cols() == static_cast<Eigen::Index>(trace.t.size());
}

Eigen::Index nearestStep(const std::vector<double>& t, double time) {
  if (t.empty()) return 0;
  const auto it = std::lower_bound(t.begin(), t.end(), time);
  if (it == t.begin()) return 0;
  if (it == t.end()) return static_cast<Eigen::Index>(t.size() - 1);
  const auto j = static_cast<Eigen::Index>(it - t.begin());
  return (*it - time) < (time - *(it - 1)) ? j : j - 1;
}

std::vector<Eigen::Index> evenTimes(const std::vector<double>& t, int count) {
  std::vector<Eigen::Index> idx;
  if (t.empty() || count <= 0) return idx;
  const double t0 = t.front(), t1 = t.back();
  for (int k = 0; k < count; ++k) {
    const double f = count > 1 ? static_cast<double>(k) / (count - 1) : 0.0;
    const Eigen::Index j = nearestStep(t, t0 + f * (t1 - t0));
    if (idx.empty() || idx.back() != j) idx.push_back(j);
  }
  return idx;
}

std::vector<double> scanRevealTimes(const Scene& scenario, const sim::Trace& trace) {
  std::vector<double> times(trace.scan_points.size(), 0.0);
  const KinematicModel& model = *scenario.model;
  if (!hasSteps(trace, model.n()) || times.empty()) return times;
  const Mat& q = trace.q_estimated.rows() == trace.q.rows() &&
                         trace.q_estimated.cols() == trace.q.cols() && trace.q_estimated.allFinite()
                     ? trace.q_estimated
                     : trace.q;
  // A point is revealed at the first step at which some sensor has it in its field of view.
  struct View {
    std::vector<Pose2> poses;
    double range = 0.0, half_fov = 0.0;
  };
  std::vector<View> views;
  const Eigen::Index steps = q.cols();
  for (sim::LaserSettings settings : scenario.sensors) {
    if (settings.frame < 0 || settings.frame >= model.frameCount()) settings.frame = 0;
    const sim::Laser laser(model, settings);
    View v;
    v.poses.resize(static_cast<std::size_t>(steps));
    for (Eigen::Index j = 0; j < steps; ++j)
      v.poses[static_cast<std::size_t>(j)] = laser.pose(q.col(j));
    v.range = settings.range + 4.0 * std::abs(settings.noise) + 0.05;
    v.half_fov = 0.5 * settings.fov + 0.02;
    views.push_back(std::move(v));
  }
  auto visible = [&](Eigen::Index j, const Vec2& p) {
    for (const View& v : views) {
      const Pose2& X = v.poses[static_cast<std::size_t>(j)];
      const Vec2 d = p - X.origin;
      if (d.squaredNorm() > v.range * v.range) continue;
      if (v.half_fov >= M_PI) return true;
      const double a = std::remainder(std::atan2(d.y(), d.x()) - X.heading, 2.0 * M_PI);
      if (std::abs(a) <= v.half_fov) return true;
    }
    return false;
  };
  Eigen::Index from = 0;
  for (std::size_t i = 0; i < times.size(); ++i) {
    for (Eigen::Index j = from; j < steps; ++j) {
      if (visible(j, trace.scan_points[i])) {
        from = j;
        break;
      }
    }
    times[i] = trace.t[static_cast<std::size_t>(from)];
  }
  return times;
}

}  // namespace scene

}  // namespace pathdeform::render
