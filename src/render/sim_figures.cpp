// Figures of a closed-loop run (simulation, snapshots, timeline), drawn with the scene
// helpers they share with the workspace figure and the animation (scene.hpp, scene.cpp).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "pathdeform/models.hpp"
#include "pathdeform/render/figures.hpp"
#include "plot.hpp"
#include "scene.hpp"

namespace pathdeform::render {

namespace {

namespace fs = std::filesystem;
using plot::Color;
using plot::Figure;
using plot::Marker;
using plot::Panel;
using plot::Stroke;
using scene::Box;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kSimulationWidth = 1600;  // [px]; the height follows the view's aspect
constexpr int kSnapshotsWidth = 1800;
constexpr int kMinHeight = 480, kMaxHeight = 1300;
constexpr int kMinSnapshotsHeight = 320, kMaxSnapshotsHeight = 1700;
constexpr double kMinSnapshotGap = 0.02;  // of the run's duration, between two snapshot panels
constexpr int kFootprintTimes = 16;       // footprints along the executed trajectory
constexpr int kMaxSnapshotPanels = 6;
constexpr double kScanDotsPerView = 900.0;  // scan points at most one per view/900 square

const Stroke kPlannedStroke{Color{0.25, 0.25, 0.25}, 2.0, {9.0, 5.0}};
const Stroke kExecutedStroke{plot::palette::kBlack, 3.4, {}};
const Color kPathColor = plot::palette::kGreen;

std::vector<double> rowOf(const Mat& m, int row, Eigen::Index cols = -1) {
  if (cols < 0 || cols > m.cols()) cols = m.cols();
  std::vector<double> v(static_cast<std::size_t>(cols));
  for (Eigen::Index j = 0; j < cols; ++j) v[static_cast<std::size_t>(j)] = m(row, j);
  return v;
}

bool usablePath(const Path& path, int n) { return path.sampleCount() >= 1 && path.n() == n; }

void addPathLine(Panel& panel, const Path& path, int n, Stroke stroke, std::string label) {
  if (!usablePath(path, n) || n < 2) return;
  panel.line(rowOf(path.samples(), 0), rowOf(path.samples(), 1), std::move(stroke),
             std::move(label));
}

/// The trailer axle (or frame 1's origin) along the first `cols` columns of q.
void addTrailerTrace(Panel& panel, const KinematicModel& model, const Mat& q, Eigen::Index cols,
                     Stroke stroke, std::string label) {
  if (model.frameCount() < 2 || q.rows() != model.n()) return;
  const double back = scene::frameTraceOffset(model, 1);
  FrameJacobian J(3, model.n());
  std::vector<double> xs, ys;
  for (Eigen::Index j = 0; j < std::min(cols, q.cols()); ++j) {
    const Pose2 X = model.framePose(1, q.col(j), J);
    const Vec2 p = X.origin - back * Vec2(std::cos(X.heading), std::sin(X.heading));
    xs.push_back(p.x());
    ys.push_back(p.y());
  }
  panel.line(std::move(xs), std::move(ys), std::move(stroke), std::move(label));
}

std::string formatNumber(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string trailerWord(const KinematicModel& model) { return scene::frameTraceName(model); }

/// Start (first executed configuration, else the planned path's first sample) and goal.
void addStartGoal(Panel& panel, const Scene& scenario, const sim::Trace& trace) {
  const int n = scenario.model->n();
  if (n < 2) return;
  Vec2 start(kNaN, kNaN), goal(kNaN, kNaN);
  if (usablePath(trace.planned, n)) {
    start = trace.planned.front().head<2>();
    goal = trace.planned.back().head<2>();
  } else if (scenario.goal && scenario.goal->size() >= 2) {
    goal = scenario.goal->head<2>();
  }
  if (scene::hasSteps(trace, n)) start = trace.q.col(0).head<2>();
  panel.points({start.x()}, {start.y()}, Marker::Circle, 15.0, plot::palette::kGreen, "start",
               {plot::palette::kBlack, 1.5});
  panel.points({goal.x()}, {goal.y()}, Marker::Diamond, 15.0, plot::palette::kYellow, "goal",
               {plot::palette::kBlack, 1.5});
  // Where the robot replanned: a triangle for a new path, a cross for a replan that found none.
  std::vector<double> ok_x, ok_y, failed_x, failed_y;
  for (const sim::ReplanEvent& r : trace.replans) {
    (r.planned ? ok_x : failed_x).push_back(r.position.x());
    (r.planned ? ok_y : failed_y).push_back(r.position.y());
  }
  if (!ok_x.empty())
    panel.points(std::move(ok_x), std::move(ok_y), Marker::Triangle, 13.0,
                 plot::palette::kPurple, "replanned here", {plot::palette::kBlack, 1.0});
  if (!failed_x.empty())
    panel.points(std::move(failed_x), std::move(failed_y), Marker::Cross, 13.0,
                 plot::palette::kVermillion, "replan found no path", {plot::palette::kBlack, 1.0});
}

/// The scan points' dot cell for a view: fine enough to look continuous, coarse enough that a
/// long run stays a few thousand dots.
double scanCell(const Box& v) { return std::max({v.x1 - v.x0, v.y1 - v.y0}) / kScanDotsPerView; }

/// What the map figures draw of the points: the region where nothing is thinned and the
/// known obstacle points kept (scene::thinPoints).
struct Dots {
  scene::NearRegion near;
  std::vector<Vec2> known;
};

Dots sceneDots(const Scene& scenario, const sim::Trace& trace, const Box& v) {
  Dots d;
  d.near = scene::nearRegion(scenario, trace);
  for (std::size_t i : scene::thinPoints(scenario.points, v, scanCell(v), d.near, scene::kMaxFarDots))
    d.known.push_back(scenario.points[i]);
  return d;
}

/// The common base of the map figures: view, map, obstacles.
void sceneBase(Panel& panel, const Scene& scenario,
               const std::shared_ptr<const plot::Raster>& raster, const Box& v, const Dots& dots,
               bool labels) {
  panel.equal_aspect = true;
  panel.x.label = "x [m]";
  panel.y.label = "y [m]";
  scene::setView(panel, v);
  scene::addMap(panel, raster, scene::mapName(scenario));
  scene::addKnownObstacles(panel, scenario, dots.known, labels);
  scene::addUnmappedObstacles(panel, scenario, labels);
}

// ---------------------------------------------------------------------------------------
// simulation

Figure simulationFigure(const Scene& scenario, const sim::Trace& trace,
                        const std::shared_ptr<const plot::Raster>& raster, const Box& v,
                        const Dots& dots) {
  const KinematicModel& model = *scenario.model;
  const int n = model.n();
  const bool steps = scene::hasSteps(trace, n);
  Figure fig(kSimulationWidth, 900);
  const double t_end = steps ? trace.t.back() : 0.0;
  fig.title = scenario.name + ": simulation  |  model " + model.name() + "  |  " +
              sim::to_string(trace.status) + "  |  t = " + formatNumber("%.1f", t_end) +
              " s  |  min clearance " + formatNumber("%.2f", trace.min_clearance) + " m  |  " +
              std::to_string(trace.deformations.size()) + " deformation cycles";
  fig.side_legend_panel = 0;
  Panel& panel = fig.panel(0);
  panel.empty_message = "nothing to draw";
  sceneBase(panel, scenario, raster, v, dots, true);
  scene::addScanPoints(panel, trace.scan_points, v, scanCell(v), dots.near,
                       "scan points (" + std::to_string(trace.scan_points.size()) + ")");

  addPathLine(panel, trace.planned, n, kPlannedStroke, "planned path");
  if (steps && n >= 2) {
    const auto at = scene::evenTimes(trace.t, kFootprintTimes);
    const double every = at.size() > 1 ? t_end / static_cast<double>(at.size() - 1) : 0.0;
    for (std::size_t i = 0; i < at.size(); ++i) {
      scene::addFootprint(
          panel, scenario, trace.q.col(at[i]), 0.10, 1.4,
          i == 0 ? std::optional<std::string>(" (every " + formatNumber("%.1f", every) + " s)")
                 : std::nullopt);
    }
    addTrailerTrace(panel, model, trace.q, trace.q.cols(), {plot::palette::kBlue, 1.8, {6.0, 3.0}},
                    trailerWord(model) + " (executed)");
    panel.line(rowOf(trace.q, 0), rowOf(trace.q, 1), kExecutedStroke, "executed trajectory");
    scene::addFootprint(panel, scenario, trace.q.col(trace.q.cols() - 1), 0.30, 2.4);
  }
  // Over the trajectory, thinner: where the robot followed it, a green core in a black line.
  addPathLine(panel, trace.final_path, n, {kPathColor, 1.8, {}}, "final path (deformed)");
  addStartGoal(panel, scenario, trace);
  fig.fitHeightToData(kMinHeight, kMaxHeight);
  return fig;
}

// ---------------------------------------------------------------------------------------
// snapshots (Fig. 6)

/// The snapshots to show: the first (the planned path) and the last always; between them, up
/// to kMaxSnapshotPanels - 2 more, each time the one farthest in time from those already
/// chosen (the planned path's time does not count: the first deformation, an instant later,
/// is worth its own panel), none closer than kMinSnapshotGap of the run. Sorted by time.
std::vector<std::size_t> chooseSnapshots(const sim::Trace& trace, int n) {
  std::vector<std::size_t> usable;
  for (std::size_t i = 0; i < trace.snapshots.size(); ++i) {
    if (usablePath(trace.snapshots[i].second, n) && std::isfinite(trace.snapshots[i].first)) {
      usable.push_back(i);
    }
  }
  if (usable.size() <= 2) return usable;
  auto time = [&](std::size_t i) { return trace.snapshots[i].first; };
  const double span = std::max(time(usable.back()) - time(usable.front()), 1e-9);
  std::vector<std::size_t> chosen{usable.front(), usable.back()};
  std::vector<double> reference{time(usable.back())};
  std::vector<std::size_t> left(usable.begin() + 1, usable.end() - 1);
  while (chosen.size() < static_cast<std::size_t>(kMaxSnapshotPanels) && !left.empty()) {
    std::size_t best = 0;
    double best_gap = -1.0;
    for (std::size_t k = 0; k < left.size(); ++k) {
      double gap = std::numeric_limits<double>::infinity();
      for (double r : reference) gap = std::min(gap, std::abs(time(left[k]) - r));
      if (gap > best_gap) {
        best_gap = gap;
        best = k;
      }
    }
    if (best_gap < kMinSnapshotGap * span) break;
    chosen.push_back(left[best]);
    reference.push_back(time(left[best]));
    left.erase(left.begin() + static_cast<std::ptrdiff_t>(best));
  }
  std::sort(chosen.begin(), chosen.end(), [&](std::size_t a, std::size_t b) {
    return time(a) < time(b) || (time(a) == time(b) && a < b);
  });
  return chosen;
}

/// Columns for `count` panels of a view with aspect w / h: the most plot area per panel
/// within a sane figure height (a wide corridor gets two columns, a square room three).
int snapshotColumns(int count, const Box& v) {
  const double aspect = std::max(v.x1 - v.x0, 1e-6) / std::max(v.y1 - v.y0, 1e-6);
  const double usable_width = kSnapshotsWidth - 380.0;  // the legend strip
  int best = std::min(count, 3);
  double best_area = -1.0;
  for (int cols = 1; cols <= std::min(count, 3); ++cols) {
    const int rows = (count + cols - 1) / cols;
    const double w = usable_width / cols - 110.0, h = w / aspect;
    if (rows * (h + 110.0) + 60.0 > kMaxSnapshotsHeight) continue;
    if (w * h > best_area) {
      best_area = w * h;
      best = cols;
    }
  }
  return best;
}

Figure snapshotsFigure(const Scene& scenario, const sim::Trace& trace,
                       const std::shared_ptr<const plot::Raster>& raster, const Box& v,
                       const Dots& dots) {
  const KinematicModel& model = *scenario.model;
  const int n = model.n();
  const bool steps = scene::hasSteps(trace, n);
  const auto chosen = chooseSnapshots(trace, n);
  const int count = std::max<int>(1, static_cast<int>(chosen.size()));
  const int cols = snapshotColumns(count, v), rows = (count + cols - 1) / cols;
  Figure fig(kSnapshotsWidth, 500 * rows, rows, cols);
  fig.title = scenario.name + ": the path at several moments  |  model " + model.name() + "  |  " +
              sim::to_string(trace.status);
  fig.side_legend_panel = count - 1;
  const auto reveal = scene::scanRevealTimes(scenario, trace);
  const double cell = scanCell(v);

  for (int k = 0; k < rows * cols; ++k) {
    Panel& panel = fig.panel(k);
    if (k >= count) {
      panel.visible = false;
      continue;
    }
    const bool has = !chosen.empty();
    const double time = has ? trace.snapshots[chosen[static_cast<std::size_t>(k)]].first
                            : (steps ? trace.t.back() : 0.0);
    const bool labels = k == count - 1;
    sceneBase(panel, scenario, raster, v, dots, labels);
    panel.title = "t = " + formatNumber("%.1f", time) + " s";
    if (!has) panel.title = "no snapshots recorded (t = " + formatNumber("%.1f", time) + " s)";
    if (has && k == 0 && chosen.size() > 1 && time <= 0.0) panel.title += " (planned)";
    if (has && k == count - 1 && chosen.size() > 1) panel.title += " (final)";
    if (has && k > 0 && k < count - 1 &&
        formatNumber("%.1f", trace.snapshots[chosen[static_cast<std::size_t>(k - 1)]].first) ==
            formatNumber("%.1f", time)) {
      panel.title += " (deformed)";
    }

    std::vector<Vec2> seen;
    for (std::size_t i = 0; i < trace.scan_points.size(); ++i) {
      if (reveal[i] <= time + 1e-9) seen.push_back(trace.scan_points[i]);
    }
    scene::addScanPoints(panel, seen, v, cell, dots.near, labels ? "scan points seen so far" : "");
    addPathLine(panel, trace.planned, n, {Color{0.35, 0.35, 0.35, 0.8}, 1.5, {6.0, 4.0}},
                labels ? "planned path" : "");
    if (has) {
      addPathLine(panel, trace.snapshots[chosen[static_cast<std::size_t>(k)]].second, n,
                  {kPathColor, 2.6, {}}, labels ? "path at that moment" : "");
    }
    if (steps && n >= 2) {
      const Eigen::Index j = scene::nearestStep(trace.t, time);
      panel.line(rowOf(trace.q, 0, j + 1), rowOf(trace.q, 1, j + 1),
                 {plot::palette::kBlack, 2.6, {}}, labels ? "executed so far" : "");
      scene::addFootprint(panel, scenario, trace.q.col(j), 0.25, 2.0,
                          labels ? std::optional<std::string>("") : std::nullopt);
    }
  }
  fig.fitHeightToData(kMinSnapshotsHeight, kMaxSnapshotsHeight);
  return fig;
}

// ---------------------------------------------------------------------------------------
// timeline

/// Stems (vertical segments from 0) at xs with heights ys, and a marker on each, one marker
/// series per status so that the legend says which is which.
void stems(Panel& panel, const std::vector<sim::DeformationEvent>& events, double scale,
           bool iterations) {
  std::vector<double> lx, ly;
  for (const auto& e : events) {
    const double y = iterations ? e.iterations : e.compute_time * scale;
    lx.insert(lx.end(), {e.t, e.t, kNaN});
    ly.insert(ly.end(), {0.0, y, kNaN});
  }
  panel.line(std::move(lx), std::move(ly), {Color{0.4, 0.4, 0.4}, 1.2, {}});
  std::vector<Status> statuses;
  for (const auto& e : events) {
    if (std::find(statuses.begin(), statuses.end(), e.status) == statuses.end()) {
      statuses.push_back(e.status);
    }
  }
  for (std::size_t s = 0; s < statuses.size(); ++s) {
    std::vector<double> xs, ys;
    for (const auto& e : events) {
      if (e.status != statuses[s]) continue;
      xs.push_back(e.t);
      ys.push_back(iterations ? e.iterations : e.compute_time * scale);
    }
    const Color c = statuses[s] == Status::CollisionFree
                        ? plot::palette::kGreen
                        : (s % 2 == 0 ? plot::palette::kVermillion : plot::palette::kOrange);
    panel.points(std::move(xs), std::move(ys), Marker::Circle, 7.0, c,
                 "after the cycle: " + to_string(statuses[s]), {plot::palette::kBlack, 0.8});
  }
}

Figure timelineFigure(const Scene& scenario, const sim::Trace& trace) {
  const KinematicModel& model = *scenario.model;
  const int n = model.n();
  const bool steps = scene::hasSteps(trace, n);
  const bool angle_panel = n == 4;
  const int rows = angle_panel ? 5 : 4;
  Figure fig(1400, 60 + 250 * rows, rows, 1);
  fig.align_columns = true;
  fig.title = scenario.name + ": over time  |  " + sim::to_string(trace.status) + "  |  " +
              std::to_string(trace.stops) + " stops  |  max tracking error " +
              formatNumber("%.3f", trace.max_tracking_error) + " m  |  deformation " +
              formatNumber("%.2f", trace.compute_time) + " s in total";

  double t0 = 0.0, t1 = steps ? trace.t.back() : 0.0;
  for (const auto& e : trace.deformations) t1 = std::max(t1, e.t);
  if (steps) t0 = std::min(t0, trace.t.front());
  if (!(t1 > t0)) t1 = t0 + 1.0;
  const double pad = 0.01 * (t1 - t0);  // stems at the ends stay inside the frame
  t0 -= pad;
  t1 += pad;
  for (int r = 0; r < rows; ++r) {
    Panel& p = fig.panel(r);
    p.x.label = "t [s]";
    p.x.min = t0;
    p.x.max = t1;
    p.empty_message = steps ? "none" : "no simulation steps";
  }

  Panel& speed = fig.panel(0);
  speed.title = "Speed scale of the reference (0 = stopped)";
  speed.y.label = "scale [-]";
  speed.y.min = -0.05;
  speed.y.max = 1.1;
  speed.legend = plot::Legend::None;
  if (steps && trace.speed_scale.size() == trace.t.size()) {
    speed.line(trace.t, trace.speed_scale, {plot::palette::kBlue, 2.0, {}}, "speed scale");
  }

  Panel& loc = fig.panel(1);
  loc.title = "Localisation error |p − p_est| (the tracking error itself is not stored per step)";
  loc.y.label = "distance [m]";
  loc.y.min = 0.0;
  loc.legend = plot::Legend::None;
  if (steps && trace.q_estimated.rows() == trace.q.rows() &&
      trace.q_estimated.cols() == trace.q.cols() && n >= 2) {
    std::vector<double> d(trace.t.size());
    for (Eigen::Index j = 0; j < trace.q.cols(); ++j) {
      d[static_cast<std::size_t>(j)] =
          (trace.q.col(j).head<2>() - trace.q_estimated.col(j).head<2>()).norm();
    }
    loc.line(trace.t, std::move(d), {plot::palette::kPurple, 2.0, {}}, "localisation error");
  }

  Panel& ms = fig.panel(2);
  ms.title = "Deformation cycles: compute time";
  ms.y.label = "compute time [ms]";
  ms.empty_message = "no deformation cycles";
  if (!trace.deformations.empty()) ms.y.min = 0.0;
  stems(ms, trace.deformations, 1e3, false);

  Panel& it = fig.panel(3);
  it.title = "Deformation cycles: iterations";
  it.y.label = "iterations";
  it.y.integer = true;
  it.empty_message = "no deformation cycles";
  it.legend = plot::Legend::None;
  if (!trace.deformations.empty()) {
    it.y.min = 0.0;
    stems(it, trace.deformations, 1.0, true);
    it.hline(scenario.reactive.iterations_per_cycle, {plot::palette::kVermillion, 1.4, {8.0, 4.0}});
    it.title += " (dashed: budget per cycle, " +
                std::to_string(scenario.reactive.iterations_per_cycle) + ")";
  }

  if (angle_panel) {
    Panel& a = fig.panel(4);
    auto names = model.coordinateNames();
    std::string name = names.size() > 3 ? names[3] : "q_4";
    if (name == "phi") name = "φ";
    const ModelDescription* d = describeModel(model);
    a.title = name + (d && !d->bounded_name.empty() ? ": " + d->bounded_name : "");
    a.y.label = name + " [rad]";
    a.legend = plot::Legend::None;
    if (steps) a.line(trace.t, rowOf(trace.q, 3), {plot::palette::kBlue, 2.0, {}}, name);
    for (const CoordinateBound& b : model.bounds()) {
      if (b.index != 3 || !std::isfinite(b.max_abs)) continue;
      const Stroke bound{plot::palette::kVermillion, 1.4, {8.0, 4.0}};
      a.hline(b.max_abs, bound);
      a.hline(-b.max_abs, bound);
      a.title += " (dashed: bound ±" + formatNumber("%.3g", b.max_abs) + " rad)";
    }
  }
  return fig;
}

}  // namespace

std::vector<std::string> writeSimulationFigures(const Scene& scenario,
                                                const sim::Trace& trace, const std::string& dir) {
  if (!scenario.model) {
    throw std::runtime_error("writeSimulationFigures: the scenario has no model");
  }
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw std::runtime_error("writeSimulationFigures: output directory '" + dir +
                             "' does not exist");
  }
  const Box v = scene::view(scenario, scene::interestBox(scenario, trace));
  std::shared_ptr<const plot::Raster> raster;
  if (scenario.drawnMap()) raster = scene::mapRaster(*scenario.drawnMap());

  std::vector<std::string> written;
  auto write = [&](const Figure& fig, const std::string& stem) {
    fig.writePngAndSvg(dir, stem, written);
  };
  const Dots dots = sceneDots(scenario, trace, v);
  write(simulationFigure(scenario, trace, raster, v, dots), "simulation");
  write(snapshotsFigure(scenario, trace, raster, v, dots), "snapshots");
  write(timelineFigure(scenario, trace), "timeline");
  return written;
}

}  // namespace pathdeform::render
