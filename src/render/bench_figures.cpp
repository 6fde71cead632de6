// Figures of `pathdeform bench`: log-log scaling of one iteration, and the reference
// scenarios' time to a collision-free path against OMPL replanning.

#include "pathdeform/render/bench_figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "plot.hpp"

namespace pathdeform::render {

namespace {

namespace fs = std::filesystem;
using plot::Figure;
using plot::Panel;
using plot::Stroke;

const plot::Color kSeriesColors[] = {plot::palette::kBlue, plot::palette::kVermillion,
                                     plot::palette::kGreen, plot::palette::kPurple,
                                     plot::palette::kOrange};
const plot::Marker kSeriesMarkers[] = {plot::Marker::Circle, plot::Marker::Square,
                                       plot::Marker::Diamond, plot::Marker::Triangle,
                                       plot::Marker::Cross};

Figure scalingFigure(const BenchFigureData& data) {
  const int cols = std::max<int>(1, static_cast<int>(data.scaling.size()));
  Figure fig(430 * cols + 140, 470, 1, cols);
  char title[160];
  std::snprintf(title, sizeof title,
                "One deformation iteration: median (solid) and 99th percentile (dashed); "
                "measured peak %.1f GFLOP/s",
                data.peak_gflops);
  fig.title = title;
  fig.side_legend_panel = 0;
  for (int c = 0; c < static_cast<int>(data.scaling.size()); ++c) {
    const BenchScalingPanel& src = data.scaling[static_cast<std::size_t>(c)];
    Panel& panel = fig.panel(c);
    panel.title = src.title;
    panel.x.label = src.x_label;
    panel.x.scale = plot::Scale::Log;
    panel.y.label = "time per iteration [ms]";
    panel.y.scale = plot::Scale::Log;
    for (std::size_t s = 0; s < src.series.size(); ++s) {
      const BenchSeries& series = src.series[s];
      const plot::Color color = kSeriesColors[s % std::size(kSeriesColors)];
      panel.line(series.x, series.median_ms, Stroke{color, 2.0}, series.label + " median");
      panel.points(series.x, series.median_ms, kSeriesMarkers[s % std::size(kSeriesMarkers)],
                   7.0, color);
      panel.line(series.x, series.p99_ms, Stroke{color, 1.2, {5.0, 3.0}},
                 series.label + " p99");
    }
  }
  return fig;
}

Figure scenariosFigure(const BenchFigureData& data) {
  const int cols = std::max<int>(1, static_cast<int>(data.scenarios.size()));
  Figure fig(300 * cols + 200, 480, 1, cols);
  fig.title = "Time to a collision-free path: deformation against OMPL replanning from scratch";
  fig.side_legend_panel = 0;
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (const BenchScenarioBar& b : data.scenarios)
    for (double v : {b.deform_ms, b.replan_ms})
      if (std::isfinite(v) && v > 0.0) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!std::isfinite(lo)) lo = 1.0, hi = 10.0;
  const double base = std::pow(10.0, std::floor(std::log10(lo)) - 0.3);
  const double top = std::pow(10.0, std::ceil(std::log10(hi) + 0.05));
  const plot::Color kDeform = plot::palette::kBlue, kReplan = plot::palette::kOrange;
  for (int c = 0; c < static_cast<int>(data.scenarios.size()); ++c) {
    const BenchScenarioBar& b = data.scenarios[static_cast<std::size_t>(c)];
    Panel& panel = fig.panel(c);
    char title[160];
    std::snprintf(title, sizeof title, "%s (x%.0f)", b.name.c_str(),
                  b.deform_ms > 0.0 ? b.replan_ms / b.deform_ms : 0.0);
    panel.title = title;
    panel.x.label = b.deform_success ? "deform ok" : "deform FAILED";
    char replan[64];
    std::snprintf(replan, sizeof replan, ", replan %.0f%% ok", 100.0 * b.replan_success_rate);
    panel.x.label += replan;
    panel.x.min = 0.3, panel.x.max = 2.7;
    panel.x.integer = true;
    panel.y.label = c == 0 ? "time [ms]" : "";
    panel.y.scale = plot::Scale::Log;
    panel.y.min = base, panel.y.max = top;
    auto bar = [&](double x, double v, plot::Color color, const std::string& label) {
      if (!(std::isfinite(v) && v > 0.0)) return;
      panel.polygon({x - 0.35, x + 0.35, x + 0.35, x - 0.35}, {base, base, v, v}, color,
                    Stroke{plot::palette::kBlack, 1.0}, label);
    };
    bar(1.0, b.deform_ms, kDeform, "deformation (1)");
    bar(2.0, b.replan_ms, kReplan, "OMPL replanning (2)");
    panel.legend = plot::Legend::None;
  }
  if (!data.scenarios.empty()) fig.panel(0).legend = plot::Legend::Auto;
  return fig;
}

}  // namespace

std::vector<std::string> writeBenchFigures(const BenchFigureData& data, const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw std::runtime_error("writeBenchFigures: output directory '" + dir + "' does not exist");
  std::vector<std::string> written;
  auto write = [&](const Figure& fig, const std::string& stem) {
    fig.writePngAndSvg(dir, stem, written);
  };
  write(scalingFigure(data), "bench_scaling");
  write(scenariosFigure(data), "bench_scenarios");
  return written;
}

}  // namespace pathdeform::render
