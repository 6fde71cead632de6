#pragma once
/// The planner measured on real maps (issue 16): random start/goal pairs drawn per map and
/// robot (generator.hpp, drawPlanningTask), each planned with a time limit, every planned path
/// re-checked by the independent checker against the map's walls; `pathdeform plan-bench`.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pathdeform::campaign {

struct PlanningBenchSettings {
  std::vector<std::string> models{"trailer"};  ///< unicycle, trailer, car
  std::vector<std::string> maps;               ///< map_server YAML files
  int pairs = 100;                             ///< per map and model
  std::uint64_t seed = 1;
  double time_limit = 5.0;  ///< [s] per plan
  int iterations = 0;       ///< planner.iterations (0: the time limit alone)
  double min_distance = 4.0, max_distance = 20.0;  ///< between start and goal [m]
  int threads = 0;                                 ///< 0: every core
  /// Where the scenario of every pair not planned (or rejected by the checker) is written as
  /// <model>_<map>_<index>.yaml (`pathdeform plan` reruns it); empty: nowhere.
  std::string failures_dir;
};

struct PlanningTaskResult {
  std::string model, map;
  int index = 0;
  std::uint64_t seed = 0;
  std::string status;  ///< planner status, or "not_drawn"
  bool checked = false;  ///< planned and passed the checker (collisions, bounds, admissibility)
  double time = 0.0;     ///< [s]
  double distance = 0.0, length = 0.0, reversed = 0.0;  ///< [m]
  int cusps = 0;
  std::string message;
};

struct PlanningBenchReport {
  PlanningBenchSettings settings;
  std::vector<PlanningTaskResult> tasks;
  double wall_time = 0.0;  ///< [s]
};

using PlanningProgress = std::function<void(const PlanningTaskResult&)>;

PlanningBenchReport runPlanningBench(const PlanningBenchSettings& settings,
                                     const PlanningProgress& progress = {});
/// {settings, summary: per model and map (tasks, planned, checked, rate, cusp share, time
/// p50/p90/max), tasks: [...]}.
nlohmann::json planningBenchJson(const PlanningBenchReport& report);
/// The summary as a table.
std::string planningBenchTable(const PlanningBenchReport& report);

}  // namespace pathdeform::campaign
