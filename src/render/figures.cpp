#include "pathdeform/models.hpp"
#include "pathdeform/render/figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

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

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kWorkspaceSnapshots = 8;  // thin intermediate paths in the workspace figure
constexpr int kProfileSnapshots = 4;    // snapshots in the inputs / configuration figures
constexpr int kWorkspaceWidth = 1600;   // [px]; the height follows the data's aspect
constexpr int kWorkspaceMinHeight = 480;
constexpr int kWorkspaceMaxHeight = 1200;
constexpr int kFootprints = 10;  // footprints along the final path

/// A path to draw with its legend label and stroke.
struct PathView {
  const Path* path = nullptr;
  std::string label;
  Stroke stroke;
  bool is_final = false;
};

bool usable(const Path& path, int n) { return path.sampleCount() >= 1 && path.n() == n; }

/// s_j of every sample; a single sample sits at s = 0.
std::vector<double> sValues(const Path& path) {
  const int count = path.sampleCount();
  std::vector<double> s(static_cast<std::size_t>(count), 0.0);
  if (count < 2) return s;
  const double h = path.length() / (count - 1);
  for (int j = 0; j < count; ++j) s[static_cast<std::size_t>(j)] = j * h;
  return s;
}

std::vector<double> rowValues(const Mat& m, int row) {
  std::vector<double> v(static_cast<std::size_t>(m.cols()));
  for (Eigen::Index j = 0; j < m.cols(); ++j) v[static_cast<std::size_t>(j)] = m(row, j);
  return v;
}

bool samePath(const Path& a, const Path& b) {
  return a.sampleCount() == b.sampleCount() && a.n() == b.n() &&
         (a.samples() - b.samples()).cwiseAbs().maxCoeff() < 1e-12;
}

/// The initial path, up to `max_snapshots` intermediate snapshots spread over the run, and
/// the final path, with their styles (initial dashed grey, snapshots on a viridis ramp by
/// iteration, final bold vermillion).
std::vector<PathView> selectPaths(const Scene& scenario, const DeformationRecord& record,
                                  int max_snapshots) {
  const int n = scenario.model->n();
  std::vector<PathView> views;
  const Path* initial = usable(record.initial, n)          ? &record.initial
                        : usable(scenario.initial_path, n) ? &scenario.initial_path
                                                           : nullptr;
  const Path* final_path = usable(record.final, n) ? &record.final : nullptr;
  if (initial != nullptr) {
    views.push_back({initial, "initial path", {Color{0.25, 0.25, 0.25}, 2.0, {9.0, 5.0}}, false});
  }

  std::vector<const std::pair<int, Path>*> snaps;
  for (const auto& snap : record.snapshots) {
    if (snap.first <= 0 || !usable(snap.second, n)) continue;  // iteration 0 is the initial path
    if (final_path != nullptr && samePath(snap.second, *final_path)) continue;
    snaps.push_back(&snap);
  }
  std::sort(snaps.begin(), snaps.end(), [](auto* a, auto* b) { return a->first < b->first; });
  std::vector<const std::pair<int, Path>*> chosen;
  const int m = static_cast<int>(snaps.size());
  if (m <= max_snapshots) {
    chosen = snaps;
  } else {
    for (int i = 0; i < max_snapshots; ++i) {
      const auto idx = static_cast<std::size_t>(
          std::lround(static_cast<double>(i) * (m - 1) / (max_snapshots - 1)));
      if (chosen.empty() || chosen.back() != snaps[idx]) chosen.push_back(snaps[idx]);
    }
  }
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    const double t = chosen.size() > 1
                         ? 0.9 * static_cast<double>(i) / static_cast<double>(chosen.size() - 1)
                         : 0.45;
    views.push_back({&chosen[i]->second,
                     "iteration " + std::to_string(chosen[i]->first),
                     {plot::viridis(t), 1.4, {}},
                     false});
  }
  if (final_path != nullptr) {
    std::string label = "final path";
    if (record.result.iterations > 0) {
      label += " (iteration " + std::to_string(record.result.iterations) + ")";
    }
    views.push_back({final_path, label, {plot::palette::kVermillion, 3.2, {}}, true});
  }
  return views;
}

std::string prettyName(const std::string& name) {
  if (name == "theta") return "θ";
  if (name == "phi") return "φ";
  if (name == "psi") return "ψ";
  return name;
}

bool isAngle(const KinematicModel& model, int i) {
  const auto angles = model.angleCoordinates();
  return std::find(angles.begin(), angles.end(), i) != angles.end();
}

std::vector<std::string> coordinateNames(const KinematicModel& model) {
  std::vector<std::string> names = model.coordinateNames();
  names.resize(static_cast<std::size_t>(model.n()));
  for (int i = 0; i < model.n(); ++i) {
    auto& s = names[static_cast<std::size_t>(i)];
    if (s.empty()) s = "q_" + std::to_string(i + 1);
  }
  return names;
}

/// Title and axis label of input panel i (0-based): what the input means for the model.
std::pair<std::string, std::string> inputLabels(const KinematicModel& model, int i) {
  const std::string u = "u_" + std::to_string(i + 1);
  if (const ModelDescription* d = describeModel(model);
      d && i < static_cast<int>(d->inputs.size())) {
    const auto& [meaning, unit] = d->inputs[static_cast<std::size_t>(i)];
    return {u + ": " + meaning, u + " [" + unit + "]"};
  }
  if (i < model.k()) return {u + ": input " + std::to_string(i + 1), u};
  return {u + ": extra input (nonholonomic deviation)", u};
}

std::string coordinateTitle(const KinematicModel& model, int i, const std::string& pretty) {
  if (i == 0 || i == 1) return pretty + ": reference point position";
  if (const ModelDescription* d = describeModel(model);
      d && i - 2 < static_cast<int>(d->coordinates.size()))
    return pretty + ": " + d->coordinates[static_cast<std::size_t>(i - 2)];
  return pretty;
}

/// Grid for n panels: one column up to three, then two columns.
std::pair<int, int> gridFor(int n) {
  const int cols = n > 3 ? 2 : 1;
  return {(std::max(n, 1) + cols - 1) / cols, cols};
}

// ---------------------------------------------------------------------------------------
// workspace (Fig. 9)

struct Trace {
  std::vector<double> x, y;
};

/// Positions (x, y) of the reference point, and of the trailer axle (or of the other frames'
/// origins for models without one).
Trace referenceTrace(const Path& path) {
  Trace t;
  const Mat& q = path.samples();
  if (q.rows() < 2) return t;
  t.x = rowValues(q, 0);
  t.y = rowValues(q, 1);
  return t;
}

Trace frameTrace(const KinematicModel& model, const Path& path, int frame) {
  Trace t;
  FrameJacobian J(3, model.n());
  const double back = scene::frameTraceOffset(model, frame);
  for (int j = 0; j < path.sampleCount(); ++j) {
    const Pose2 X = model.framePose(frame, path.sample(j), J);
    const Vec2 p = X.origin - back * Vec2(std::cos(X.heading), std::sin(X.heading));
    t.x.push_back(p.x());
    t.y.push_back(p.y());
  }
  return t;
}

/// About `count` sample indices spread evenly along the (x, y) arc length of a path.
std::vector<int> footprintSamples(const Path& path, int count) {
  std::vector<int> idx;
  const int samples = path.sampleCount();
  if (samples == 0 || path.n() < 2) return idx;
  std::vector<double> arc(static_cast<std::size_t>(samples), 0.0);
  for (int j = 1; j < samples; ++j) {
    const double d =
        (path.samples().block<2, 1>(0, j) - path.samples().block<2, 1>(0, j - 1)).norm();
    arc[static_cast<std::size_t>(j)] =
        arc[static_cast<std::size_t>(j - 1)] + (std::isfinite(d) ? d : 0.0);
  }
  const double total = arc.back();
  for (int k = 0; k < count; ++k) {
    const double f = count > 1 ? static_cast<double>(k) / (count - 1) : 0.0;
    int j;
    if (total > 1e-9) {
      j = static_cast<int>(std::lower_bound(arc.begin(), arc.end(), f * total - 1e-12) -
                           arc.begin());
    } else {
      j = static_cast<int>(std::lround(f * (samples - 1)));
    }
    j = std::clamp(j, 0, samples - 1);
    if (idx.empty() || idx.back() != j) idx.push_back(j);
  }
  return idx;
}

void addFootprints(Panel& panel, const Scene& scenario, const Path& path,
                   const std::vector<int>& samples, bool faint) {
  const KinematicModel& model = *scenario.model;
  FrameJacobian J(3, model.n());
  for (int j : samples) {
    for (const Body& body : scenario.bodies) {
      if (body.frame < 0 || body.frame >= model.frameCount() || body.polygon.size() < 2) continue;
      const Pose2 X = model.framePose(body.frame, path.sample(j), J);
      std::vector<double> xs, ys;
      for (const Vec2& v : body.polygon) {
        const Vec2 p = X.apply(v);
        xs.push_back(p.x());
        ys.push_back(p.y());
      }
      const std::string frame = model.frameName(body.frame);
      if (faint) {
        panel.polygon(std::move(xs), std::move(ys), Color{0, 0, 0, 0},
                      {Color{0.5, 0.5, 0.5, 0.7}, 1.0, {4.0, 3.0}}, "footprints on initial path");
      } else {
        const Color c = body.frame == 0 ? plot::palette::kVermillion : plot::palette::kBlue;
        panel.polygon(std::move(xs), std::move(ys), c.withAlpha(0.10), {c, 1.6, {}},
                      frame + " footprint (final)");
      }
    }
  }
}

Figure workspaceFigure(const Scene& scenario, const DeformationRecord& record,
                       const std::vector<Vec2>& obstacle_points) {
  const KinematicModel& model = *scenario.model;
  Figure fig(kWorkspaceWidth, 900);
  fig.title = scenario.name + ": workspace  |  model " + model.name() + "  |  " +
              to_string(record.result.status) + "  |  " + std::to_string(record.result.iterations) +
              " iterations";
  fig.side_legend_panel = 0;
  Panel& panel = fig.panel(0);
  panel.equal_aspect = true;
  panel.x.label = "x [m]";
  panel.y.label = "y [m]";
  if (scenario.drawnMap())
    scene::addMap(panel, scene::mapRaster(*scenario.drawnMap()), scene::mapName(scenario));

  for (const Polygon& poly : scenario.polygons) {
    std::vector<double> xs, ys;
    for (const Vec2& v : poly) {
      xs.push_back(v.x());
      ys.push_back(v.y());
    }
    panel.polygon(std::move(xs), std::move(ys), Color{0.78, 0.78, 0.78},
                  {Color{0.45, 0.45, 0.45}, 1.0, {}}, "obstacle polygons");
  }
  const auto views = selectPaths(scenario, record, kWorkspaceSnapshots);
  // A building-sized map: show the paths, their footprints and the given obstacles.
  scene::Box map_view;
  if (scenario.drawnMap()) {
    scene::Box interest;
    for (const Polygon& poly : scenario.polygons) interest.add(poly);
    for (const Vec2& p : scenario.points) interest.add(p);
    for (const auto& v : views) {
      const int stride = std::max(1, v.path->sampleCount() / 40);
      interest.add(scene::footprintBox(scenario, v.path->samples(), stride));
    }
    map_view = scene::view(scenario, interest);
  }
  if (!obstacle_points.empty()) {
    // A dense scan: every point near the bodies along a drawn path, the others thinned to
    // about one per 1/1000 of the view (coarser until kMaxFarDots), each pixel once.
    std::vector<const Mat*> drawn;
    for (const auto& v : views) drawn.push_back(&v.path->samples());
    const scene::NearRegion near = scene::nearRegion(scenario, drawn);
    scene::Box extent = map_view;
    if (!extent.valid()) {
      for (const Vec2& p : obstacle_points) extent.add(p);
    }
    const double cell =
        extent.valid() ? std::max(extent.x1 - extent.x0, extent.y1 - extent.y0) / 1000.0 : 1.0;
    std::vector<double> xs, ys;
    for (std::size_t i :
         scene::thinPoints(obstacle_points, map_view, cell, near, scene::kMaxFarDots)) {
      xs.push_back(obstacle_points[i].x());
      ys.push_back(obstacle_points[i].y());
    }
    const std::string count = scene::countLabel(obstacle_points.size(), xs.size());
    panel.points(std::move(xs), std::move(ys), Marker::Circle, 3.5, Color{0.15, 0.15, 0.15},
                 "obstacle points (" + count + ")");
  }

  const PathView* initial = nullptr;
  const PathView* final_view = nullptr;
  for (const auto& v : views) {
    if (v.label == "initial path") initial = &v;
    if (v.is_final) final_view = &v;
  }
  const bool has_trailer = model.frameCount() > 1;
  const PathView* carrier = final_view != nullptr ? final_view : initial;
  if (carrier != nullptr && model.n() >= 2) {
    const auto samples = footprintSamples(*carrier->path, kFootprints);
    if (initial != nullptr && carrier != initial) {
      // Same places along s as the final path's footprints.
      std::vector<int> at;
      const int ni = initial->path->sampleCount(), nf = carrier->path->sampleCount();
      for (int j : samples) {
        at.push_back(
            nf > 1 ? static_cast<int>(std::lround(static_cast<double>(j) * (ni - 1) / (nf - 1)))
                   : 0);
      }
      addFootprints(panel, scenario, *initial->path, at, true);
    }
    addFootprints(panel, scenario, *carrier->path, samples, carrier == initial);
  }

  for (const auto& v : views) {
    if (model.n() < 2) break;
    Trace t = referenceTrace(*v.path);
    panel.line(std::move(t.x), std::move(t.y), v.stroke, v.label);
  }
  if (has_trailer && model.n() >= 2) {
    const std::string what = scene::frameTraceName(model);
    if (initial != nullptr) {
      Trace t = frameTrace(model, *initial->path, 1);
      panel.line(std::move(t.x), std::move(t.y), {Color{0.35, 0.35, 0.35, 0.8}, 1.4, {2.0, 4.0}},
                 what + ", initial");
    }
    if (final_view != nullptr) {
      Trace t = frameTrace(model, *final_view->path, 1);
      panel.line(std::move(t.x), std::move(t.y), {plot::palette::kBlue, 2.2, {10.0, 4.0}},
                 what + ", final");
    }
  }
  if (carrier != nullptr && model.n() >= 2) {
    const Path& p = *carrier->path;
    panel.points({p.front()(0)}, {p.front()(1)}, Marker::Circle, 15.0, plot::palette::kGreen,
                 "start", {plot::palette::kBlack, 1.5});
    panel.points({p.back()(0)}, {p.back()(1)}, Marker::Diamond, 15.0, plot::palette::kYellow,
                 "goal", {plot::palette::kBlack, 1.5});
  }
  if (scenario.drawnMap()) scene::setView(panel, map_view);
  fig.fitHeightToData(kWorkspaceMinHeight, kWorkspaceMaxHeight);
  return fig;
}

// ---------------------------------------------------------------------------------------
// inputs (Fig. 10) and configuration (Fig. 2)

Figure inputsFigure(const Scene& scenario, const DeformationRecord& record) {
  const KinematicModel& model = *scenario.model;
  const int n = model.n();
  const auto [rows, cols] = gridFor(n);
  Figure fig(1400, 1000, rows, cols);
  fig.title =
      scenario.name + ": inputs of the extended system along the path (model " + model.name() + ")";
  fig.side_legend_panel = 0;
  for (int i = 0; i < rows * cols; ++i) {
    Panel& panel = fig.panel(i);
    if (i >= n) {
      panel.visible = false;
      continue;
    }
    const auto [title, ylabel] = inputLabels(model, i);
    panel.title = title;
    panel.x.label = "s (path parameter)";
    panel.y.label = ylabel;
    panel.empty_message = "no path with two or more samples";
  }
  Mat u;
  for (const auto& v : selectPaths(scenario, record, kProfileSnapshots)) {
    const Path& path = *v.path;
    if (path.sampleCount() < 2) continue;
    try {
      recoverInputs(model, path, u);
    } catch (const std::exception&) {
      continue;  // a path the model cannot invert is simply not drawn
    }
    if (u.rows() != n) continue;
    const double h = path.length() / path.cells();
    std::vector<double> s(static_cast<std::size_t>(u.cols()));
    for (Eigen::Index j = 0; j < u.cols(); ++j) {
      s[static_cast<std::size_t>(j)] = (static_cast<double>(j) + 0.5) * h;
    }
    for (int i = 0; i < n; ++i) fig.panel(i).line(s, rowValues(u, i), v.stroke, v.label);
  }
  return fig;
}

Figure configurationFigure(const Scene& scenario, const DeformationRecord& record) {
  const KinematicModel& model = *scenario.model;
  const int n = model.n();
  const auto [rows, cols] = gridFor(n);
  Figure fig(1400, 1000, rows, cols);
  fig.title =
      scenario.name + ": configuration coordinates along the path (model " + model.name() + ")";
  fig.side_legend_panel = 0;
  const auto names = coordinateNames(model);
  for (int i = 0; i < rows * cols; ++i) {
    Panel& panel = fig.panel(i);
    if (i >= n) {
      panel.visible = false;
      continue;
    }
    const std::string pretty = prettyName(names[static_cast<std::size_t>(i)]);
    panel.title = coordinateTitle(model, i, pretty);
    panel.x.label = "s (path parameter)";
    panel.y.label = pretty + (isAngle(model, i) ? " [rad]" : " [m]");
  }
  for (const auto& v : selectPaths(scenario, record, kProfileSnapshots)) {
    const auto s = sValues(*v.path);
    for (int i = 0; i < n; ++i) {
      auto values = rowValues(v.path->samples(), i);
      if (values.size() == 1) {
        fig.panel(i).points(s, std::move(values), Marker::Circle, 8.0, v.stroke.color, v.label);
      } else {
        fig.panel(i).line(s, std::move(values), v.stroke, v.label);
      }
    }
  }
  for (const CoordinateBound& b : model.bounds()) {
    if (b.index < 0 || b.index >= n || !std::isfinite(b.max_abs)) continue;
    const Stroke bound{Color{0.35, 0.35, 0.35}, 1.2, {3.0, 3.0}};
    Panel& panel = fig.panel(b.index);
    panel.hline(b.max_abs, bound);
    panel.hline(-b.max_abs, bound);
    char text[64];
    std::snprintf(text, sizeof text, " (dotted: bound ±%.3g%s)", b.max_abs,
                  isAngle(model, b.index) ? " rad" : "");
    panel.title += text;
  }
  return fig;
}

// ---------------------------------------------------------------------------------------
// convergence

Figure convergenceFigure(const Scene& scenario, const DeformationRecord& record) {
  Figure fig(1400, 1000, 3, 2);
  fig.title = scenario.name + ": convergence  |  " + to_string(record.result.status) + " after " +
              std::to_string(record.result.iterations) + " iterations";
  const auto& hist = record.history;
  std::vector<double> it;
  for (const auto& r : hist) it.push_back(r.iteration);
  auto field = [&](auto member) {
    std::vector<double> v;
    for (const auto& r : hist) v.push_back(static_cast<double>(r.*member));
    return v;
  };
  const bool dots = hist.size() <= 60;
  auto series = [&](Panel& panel, std::vector<double> ys, const Color& c, const std::string& label,
                    std::vector<double> dash = {}) {
    if (dots) panel.points(it, ys, Marker::Circle, 5.0, c);
    panel.line(it, std::move(ys), {c, 2.0, std::move(dash)}, label);
  };
  for (int i = 0; i < 6; ++i) {
    fig.panel(i).x.label = "iteration";
    fig.panel(i).x.integer = true;
    if (!it.empty()) {
      // The same iteration range on every panel, also where log axes drop zeros.
      const double pad = std::max(0.04 * (it.back() - it.front()), 0.5);
      fig.panel(i).x.min = it.front() - pad;
      fig.panel(i).x.max = it.back() + pad;
    }
    fig.panel(i).empty_message = "no iterations";
  }

  Panel& pot = fig.panel(0);
  pot.title = "Potential (before the update)";
  pot.y.label = "V, V_c [-]";
  series(pot, field(&IterationReport::potential), plot::palette::kBlue, "V (with inside mode)");
  series(pot, field(&IterationReport::potential_monitor), plot::palette::kVermillion,
         "V_c (monitor)", {8.0, 4.0});

  Panel& col = fig.panel(1);
  col.title = "Colliding samples (after the update)";
  col.y.label = "samples";
  col.y.integer = true;
  col.legend = plot::Legend::None;
  series(col, field(&IterationReport::colliding_samples), plot::palette::kVermillion, "colliding");

  Panel& step = fig.panel(2);
  step.title = "Step Δτ";
  step.y.label = "Δτ [-]";
  step.y.scale = plot::Scale::Log;
  series(step, field(&IterationReport::step), plot::palette::kBlue, "obstacle step");
  const auto corr = field(&IterationReport::correction_step);
  if (std::any_of(corr.begin(), corr.end(), [](double v) { return v > 0.0; })) {
    series(step, corr, plot::palette::kOrange, "correction step", {8.0, 4.0});
  } else {
    step.legend = plot::Legend::None;
  }

  Panel& perp = fig.panel(3);
  perp.title = "Nonholonomic deviation max |u_⊥| (before the update)";
  perp.y.label = "max |u_⊥| (log)";
  perp.y.scale = plot::Scale::Log;
  perp.legend = plot::Legend::None;
  series(perp, field(&IterationReport::max_u_perp), plot::palette::kGreen, "max |u_⊥|");

  Panel& clear = fig.panel(4);
  clear.title = "Smallest clearance (after the update)";
  clear.y.label = "min clearance [m]";
  series(clear, field(&IterationReport::min_clearance), plot::palette::kBlue, "min clearance");
  if (std::isfinite(scenario.settings.clearance)) {
    clear.hline(scenario.settings.clearance, {plot::palette::kVermillion, 1.6, {8.0, 5.0}},
                "clearance margin");
  }
  clear.hline(0.0, {Color{0.3, 0.3, 0.3}, 1.0, {2.0, 3.0}}, "contact");

  Panel& res = fig.panel(5);
  res.title = "Boundary residual |L λ + η_1(S)|";
  res.y.label = "residual (log)";
  res.y.scale = plot::Scale::Log;
  res.legend = plot::Legend::None;
  series(res, field(&IterationReport::boundary_residual), plot::palette::kPurple, "residual");
  return fig;
}

}  // namespace

std::vector<std::string> writeFigures(const Scene& scenario, const DeformationRecord& record,
                                      const std::string& dir) {
  if (!scenario.model) throw std::runtime_error("writeFigures: the scenario has no model");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw std::runtime_error("writeFigures: output directory '" + dir + "' does not exist");
  }
  // With a map, its cells are drawn as an image: only the given points and polygons are dots.
  std::vector<Vec2> obstacle_points;
  if (scenario.drawnMap()) {
    obstacle_points = scenario.points;
    for (const Polygon& polygon : scenario.polygons) {
      const auto boundary = sampleBoundary(polygon, scenario.polygon_spacing);
      obstacle_points.insert(obstacle_points.end(), boundary.begin(), boundary.end());
    }
  } else {
    obstacle_points = scenario.obstaclePoints();
  }

  std::vector<std::string> written;
  auto write = [&](const Figure& fig, const std::string& stem) {
    fig.writePngAndSvg(dir, stem, written);
  };
  write(workspaceFigure(scenario, record, obstacle_points), "workspace");
  write(inputsFigure(scenario, record), "inputs");
  write(configurationFigure(scenario, record), "configuration");
  write(convergenceFigure(scenario, record), "convergence");
  return written;
}

}  // namespace pathdeform::render
