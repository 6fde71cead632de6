// The planner on real maps (planning_bench.hpp).

#include "pathdeform/campaign/planning_bench.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "pathdeform/app/run.hpp"
#include "pathdeform/campaign/generator.hpp"
#include "pathdeform/check/checker.hpp"

namespace pathdeform::campaign {

namespace {

PlanningTaskResult runTask(const PlanningBenchSettings& settings, const std::string& model,
                           const std::string& map, int index) {
  PlanningTaskResult r;
  r.model = model;
  r.map = std::filesystem::path(map).stem().string();
  r.index = index;
  r.seed = caseSeed(settings.seed, model + "@" + r.map, index);
  std::optional<PlanningTask> task =
      drawPlanningTask(model, map, r.seed, settings.min_distance, settings.max_distance);
  if (!task) {
    r.status = "not_drawn";
    return r;
  }
  io::Scenario& sc = task->scenario;
  sc.planner.time_limit = settings.time_limit;
  sc.planner.iterations = settings.iterations;
  sc.planner.seed = static_cast<unsigned>(r.seed & 0x7fffffffU);
  r.distance = (sc.goal->head<2>() - sc.start->head<2>()).norm();
  const planning::PlanResult plan = app::planScenario(sc);
  r.status = planning::to_string(plan.status);
  r.time = plan.planning_time;
  r.message = plan.message;
  auto keep = [&] {
    if (settings.failures_dir.empty()) return;
    sc.name = model + "_" + r.map + "_" + std::to_string(index);
    io::saveScenario(sc, (std::filesystem::path(settings.failures_dir) / (sc.name + ".yaml")).string());
  };
  if (plan.status != planning::PlanStatus::Planned) {
    keep();
    return r;
  }
  r.length = plan.motion.length;
  r.reversed = plan.motion.reversed_length;
  r.cusps = plan.motion.cusps;
  // The independent checker, against the map's walls.
  const check::Robot robot = check::describe(*sc.model, sc.bodies);
  check::World world;
  world.polygons = *mapWalls(map);
  const check::CheckReport report = check::checkPath(robot, world, plan.path, plan.path);
  r.checked = report.passed();
  if (!r.checked) {
    for (const std::string& v : report.violations) r.message += "; checker: " + v;
    keep();
  }
  return r;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(at);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (at - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

struct Summary {
  int tasks = 0, planned = 0, checked = 0, with_cusp = 0;
  std::vector<double> times;
  std::map<std::string, int> statuses;
};

std::map<std::pair<std::string, std::string>, Summary> summarise(const PlanningBenchReport& report) {
  std::map<std::pair<std::string, std::string>, Summary> out;
  for (const PlanningTaskResult& t : report.tasks) {
    if (t.status == "not_drawn") continue;
    for (const std::string& map : {t.map, std::string("all")}) {
      Summary& s = out[{t.model, map}];
      ++s.tasks;
      ++s.statuses[t.status];
      s.times.push_back(t.time);
      if (t.status == "planned") {
        ++s.planned;
        if (t.checked) ++s.checked;
        if (t.cusps > 0) ++s.with_cusp;
      }
    }
  }
  return out;
}

}  // namespace

PlanningBenchReport runPlanningBench(const PlanningBenchSettings& settings,
                                     const PlanningProgress& progress) {
  PlanningBenchReport report;
  report.settings = settings;
  struct Job {
    std::string model, map;
    int index;
  };
  std::vector<Job> jobs;
  for (const std::string& model : settings.models)
    for (const std::string& map : settings.maps)
      for (int i = 0; i < settings.pairs; ++i) jobs.push_back({model, map, i});
  for (const std::string& map : settings.maps) preloadMap(map);
  report.tasks.resize(jobs.size());
  const auto t0 = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next{0};
  std::mutex progress_mutex;
  const int threads = settings.threads > 0
                          ? settings.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      for (std::size_t i = next++; i < jobs.size(); i = next++) {
        report.tasks[i] = runTask(settings, jobs[i].model, jobs[i].map, jobs[i].index);
        if (progress) {
          const std::lock_guard<std::mutex> lock(progress_mutex);
          progress(report.tasks[i]);
        }
      }
    });
  for (std::thread& t : pool) t.join();
  report.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

nlohmann::json planningBenchJson(const PlanningBenchReport& report) {
  const PlanningBenchSettings& s = report.settings;
  nlohmann::json j;
  j["settings"] = {{"models", s.models},       {"maps", s.maps},
                   {"pairs", s.pairs},         {"seed", s.seed},
                   {"time_limit", s.time_limit}, {"iterations", s.iterations},
                   {"min_distance", s.min_distance}, {"max_distance", s.max_distance}};
  j["wall_time"] = report.wall_time;
  nlohmann::json summary = nlohmann::json::array();
  for (const auto& [key, v] : summarise(report)) {
    nlohmann::json e;
    e["model"] = key.first;
    e["map"] = key.second;
    e["tasks"] = v.tasks;
    e["planned"] = v.planned;
    e["checked"] = v.checked;
    e["planned_rate"] = v.tasks ? double(v.planned) / v.tasks : 0.0;
    e["cusp_share"] = v.planned ? double(v.with_cusp) / v.planned : 0.0;
    e["time_p50"] = quantile(v.times, 0.5);
    e["time_p90"] = quantile(v.times, 0.9);
    e["time_max"] = v.times.empty() ? 0.0 : *std::max_element(v.times.begin(), v.times.end());
    e["statuses"] = v.statuses;
    summary.push_back(e);
  }
  j["summary"] = summary;
  nlohmann::json tasks = nlohmann::json::array();
  for (const PlanningTaskResult& t : report.tasks)
    tasks.push_back({{"model", t.model},     {"map", t.map},         {"index", t.index},
                     {"seed", t.seed},       {"status", t.status},   {"checked", t.checked},
                     {"time", t.time},       {"distance", t.distance}, {"length", t.length},
                     {"reversed", t.reversed}, {"cusps", t.cusps},   {"message", t.message}});
  j["tasks"] = tasks;
  return j;
}

std::string planningBenchTable(const PlanningBenchReport& report) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "%-9s %-22s %6s %8s %8s %7s %8s %8s %8s\n", "model", "map",
                "tasks", "planned", "checked", "cusps", "p50 [s]", "p90 [s]", "max [s]");
  out << line;
  for (const auto& [key, v] : summarise(report)) {
    std::snprintf(line, sizeof line, "%-9s %-22s %6d %7.1f%% %7.1f%% %6.1f%% %8.3f %8.3f %8.3f\n",
                  key.first.c_str(), key.second.c_str(), v.tasks,
                  v.tasks ? 100.0 * v.planned / v.tasks : 0.0,
                  v.tasks ? 100.0 * v.checked / v.tasks : 0.0,
                  v.planned ? 100.0 * v.with_cusp / v.planned : 0.0, quantile(v.times, 0.5),
                  quantile(v.times, 0.9),
                  v.times.empty() ? 0.0 : *std::max_element(v.times.begin(), v.times.end()));
    out << line;
  }
  return out.str();
}

}  // namespace pathdeform::campaign
