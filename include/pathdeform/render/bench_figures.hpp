#pragma once
/// Figures of `pathdeform bench`, from plain data (the bench library fills it).

#include <string>
#include <vector>

namespace pathdeform::render {

/// One line of a scaling panel: a model's median and 99th percentile per iteration.
struct BenchSeries {
  std::string label;               ///< the model
  std::vector<double> x;           ///< the size that varies
  std::vector<double> median_ms;   ///< [ms]
  std::vector<double> p99_ms;      ///< [ms]
};

/// One log-log panel: time per iteration against one size.
struct BenchScalingPanel {
  std::string title;
  std::string x_label;
  std::vector<BenchSeries> series;
};

/// One reference scenario: time to a collision-free path by each method.
struct BenchScenarioBar {
  std::string name;
  double deform_ms = 0.0;        ///< [ms]
  double replan_ms = 0.0;        ///< [ms]
  bool deform_success = false;
  double replan_success_rate = 0.0;
};

struct BenchFigureData {
  std::vector<BenchScalingPanel> scaling;  ///< drawn side by side in bench_scaling
  std::vector<BenchScenarioBar> scenarios;  ///< bench_scenarios
  double peak_gflops = 0.0;                 ///< for the caption
};

/// Writes bench_scaling.{png,svg} (log-log panels) and bench_scenarios.{png,svg} (bars on a
/// log time axis) into `dir`, which must exist. Returns the paths of the files written.
std::vector<std::string> writeBenchFigures(const BenchFigureData& data, const std::string& dir);

}  // namespace pathdeform::render
