// A grid of runs over many worlds (the BARN benchmark's figure).

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "pathdeform/render/figures.hpp"
#include "plot.hpp"
#include "scene.hpp"

namespace pathdeform::render {

namespace {

constexpr int kPanelWidth = 260;   // [px]
constexpr int kPanelHeight = 470;  // [px]
constexpr int kCircleVertices = 48;

}  // namespace

std::vector<std::string> writeRunGrid(const std::vector<GridRun>& runs, const std::string& title,
                                      const std::string& dir, const std::string& stem,
                                      int columns) {
  if (runs.empty()) throw std::runtime_error("writeRunGrid: no runs to draw");
  const int cols = std::clamp(columns, 1, static_cast<int>(runs.size()));
  const int rows = (static_cast<int>(runs.size()) + cols - 1) / cols;
  plot::Figure fig(cols * kPanelWidth + 200, rows * kPanelHeight + 60, rows, cols);
  fig.title = title;
  fig.side_legend_panel = 0;
  // The cells past the last run stay empty (no axes).
  for (int i = static_cast<int>(runs.size()); i < rows * cols; ++i) fig.panel(i).visible = false;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const GridRun& run = runs[i];
    plot::Panel& panel = fig.panel(static_cast<int>(i));
    panel.title = run.title;
    panel.equal_aspect = true;
    panel.x.label = "x [m]";
    panel.y.label = "y [m]";
    const bool labels = i == 0;
    if (run.map && run.map->width() > 0 && run.map->height() > 0) {
      scene::setView(panel, scene::mapBox(*run.map));
      scene::addMap(panel, scene::mapRaster(*run.map), "world (not known to the robot)");
    }
    std::vector<double> cx, cy;
    for (int k = 0; k < kCircleVertices; ++k) {
      const double a = 2.0 * M_PI * k / kCircleVertices;
      cx.push_back(run.goal.x() + run.goal_radius * std::cos(a));
      cy.push_back(run.goal.y() + run.goal_radius * std::sin(a));
    }
    panel.polygon(std::move(cx), std::move(cy), plot::palette::kYellow.withAlpha(0.35),
                  {plot::palette::kBlack, 1.0}, labels ? "goal region" : "");
    bool any_failed = false, any_passed = false;
    for (const GridRun::Track& track : run.tracks) {
      if (track.xy.cols() == 0) continue;
      const plot::Color colour = track.failed ? plot::palette::kVermillion : plot::palette::kBlue;
      std::vector<double> xs(static_cast<std::size_t>(track.xy.cols())), ys(xs.size());
      for (Eigen::Index k = 0; k < track.xy.cols(); ++k) {
        xs[static_cast<std::size_t>(k)] = track.xy(0, k);
        ys[static_cast<std::size_t>(k)] = track.xy(1, k);
      }
      const bool first = track.failed ? !any_failed : !any_passed;
      (track.failed ? any_failed : any_passed) = true;
      panel.line(xs, ys, {colour, 1.6, {}},
                 labels && first && !track.failed ? "trajectory (goal reached)" : "");
    }
    panel.points({run.start.x()}, {run.start.y()}, plot::Marker::Circle, 8.0,
                 plot::palette::kGreen, labels ? "start" : "", {plot::palette::kBlack, 1.0});
    for (const GridRun::Track& track : run.tracks) {
      if (!track.failed) continue;
      const Vec2 end = track.xy.cols() > 0 ? Vec2(track.xy.col(track.xy.cols() - 1)) : run.start;
      panel.points({end.x()}, {end.y()}, plot::Marker::Cross, 16.0, plot::palette::kVermillion,
                   "", {plot::palette::kBlack, 1.0});
    }
  }
  // The legend's failure entry, whether or not the first panel failed.
  fig.panel(0).legendBox(plot::palette::kVermillion, {plot::palette::kBlack, 1.0},
                         "failed run (x: where it ended)");
  std::vector<std::string> written;
  fig.writePngAndSvg(dir, stem, written);
  return written;
}

}  // namespace pathdeform::render
