// The BARN benchmark: one closed-loop run per world, re-checked and scored.

#include "pathdeform/campaign/barn.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <regex>
#include <stdexcept>
#include <thread>

#include "pathdeform/app/run.hpp"
#include "pathdeform/campaign/campaign.hpp"
#include "pathdeform/campaign/generator.hpp"
#include "pathdeform/io/map_file.hpp"

namespace pathdeform::campaign {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using Clock = std::chrono::steady_clock;

/// The challenge's clock starts when the robot has moved this far from its start [m].
constexpr double kClockStartDistance = 0.1;

/// The published baseline (the challenge README, 2022: ROS move_base with DWA in Gazebo, 50
/// worlds x 10 runs).
constexpr double kDwaSuccess = 0.88, kDwaCollision = 0.048, kDwaTimeout = 0.072;
constexpr double kDwaMeanTime = 33.5;

double number(const json& j, const std::string& file, const std::string& field) {
  const json* node = &j;
  std::size_t from = 0;
  while (from <= field.size()) {
    const std::size_t dot = std::min(field.find('.', from), field.size());
    const std::string key = field.substr(from, dot - from);
    if (!node->is_object() || !node->contains(key))
      throw std::invalid_argument(file + ": " + field + ": missing");
    node = &(*node)[key];
    from = dot + 1;
  }
  if (!node->is_number() || !std::isfinite(node->get<double>()))
    throw std::invalid_argument(file + ": " + field + ": expected a finite number");
  return node->get<double>();
}

BarnTask readTask(const fs::path& file) {
  const std::string name = file.string();
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(name + ": cannot read the file");
  json j;
  try {
    j = json::parse(in);
  } catch (const std::exception& e) {
    throw std::invalid_argument(name + ": not JSON (" + std::string(e.what()) + ")");
  }
  BarnTask task;
  task.task_file = name;
  task.world = static_cast<int>(number(j, name, "world_index"));
  if (!j.contains("map") || !j["map"].is_object() || !j["map"].contains("yaml") ||
      !j["map"]["yaml"].is_string())
    throw std::invalid_argument(name + ": map.yaml: expected the map's YAML file name");
  task.map_file = (file.parent_path() / j["map"]["yaml"].get<std::string>()).lexically_normal().string();
  task.start = {number(j, name, "start.x"), number(j, name, "start.y"),
                number(j, name, "start.yaw")};
  task.goal = {number(j, name, "goal.x"), number(j, name, "goal.y")};
  task.goal_radius = number(j, name, "goal.radius");
  task.time_limit = number(j, name, "time_limit_s");
  task.optimal_time = number(j, name, "score.optimal_time_s");
  if (!(task.goal_radius > 0.0)) throw std::invalid_argument(name + ": goal.radius: must be positive");
  if (!(task.time_limit > 0.0)) throw std::invalid_argument(name + ": time_limit_s: must be positive");
  if (!(task.optimal_time > 0.0))
    throw std::invalid_argument(name + ": score.optimal_time_s: must be positive");
  return task;
}

/// Seconds from t = 0 until the robot is kClockStartDistance from its start (0 if never).
double clockStart(const sim::Trace& trace) {
  for (Eigen::Index k = 0; k < trace.q.cols(); ++k)
    if ((trace.q.col(k).head<2>() - trace.q.col(0).head<2>()).norm() >= kClockStartDistance)
      return trace.t[static_cast<std::size_t>(k)];
  return 0.0;
}

BarnRun runOne(const io::Scenario& robot, const BarnTask& task, int repeat) {
  BarnRun run;
  run.task = task;
  run.repeat = repeat;
  const auto t0 = Clock::now();
  try {
    run.scenario = barnScenario(robot, task);
    run.scenario.simulation.seed += static_cast<unsigned>(repeat);
    run.scenario.planner.seed += static_cast<unsigned>(repeat);
    io::Scenario sc = run.scenario;  // simulateScenario stores the plan in it
    app::SimulateOutcome outcome = app::simulateScenario(sc);
    run.compute_time = std::chrono::duration<double>(Clock::now() - t0).count();
    run.traversal_time = task.time_limit;
    if (!outcome.planned_ok()) {
      run.status = "no_path";
      run.message = outcome.plan->message;
      return run;
    }
    run.trace = std::move(outcome.trace);
    const sim::Trace& tr = run.trace;
    run.replans = static_cast<int>(tr.replans.size());
    run.message = tr.message;
    // The checker against the map's occupied cells near the trajectory.
    const check::Robot checked = check::describe(*sc.model, sc.bodies);
    GeneratedCase g;
    g.map_walls = mapWalls(task.map_file);
    const check::CheckSettings settings;
    const check::World world = checkedWorld(g, checked, tr.q, settings.clearance_cap);
    run.check = check::checkTrajectory(checked, world, tr.q, tr.t, sc.initial_path.front(),
                                       sc.simulation.speed, settings);
    run.min_clearance = run.check.min_clearance;
    run.collision = tr.status == sim::SimStatus::Collision || !run.check.collision_free;
    // A success is one the checker accepts whole: no contact, and every invariant of the
    // driven trajectory (finite, its start, no axle slip, the steering and hitch bounds).
    run.invariant_violation = !run.check.invariantsHold();
    run.success = barnSuccess(tr.status, run.check);
    run.status = run.collision ? "collision" : sim::to_string(tr.status);
    if (run.collision && tr.status != sim::SimStatus::Collision)
      run.message = "the checker found a contact the simulation did not report";
    else if (run.invariant_violation)
      run.message = "the checker rejects the trajectory: " + run.check.violations.front();
    if (run.success) run.traversal_time = tr.time_to_goal - clockStart(tr);
    run.score = barnScore(run.success, run.traversal_time, task.optimal_time);
  } catch (const std::exception& e) {
    run.status = "error";
    run.message = e.what();
    run.compute_time = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  return run;
}

double rate(const std::vector<BarnRun>& runs, const std::function<bool(const BarnRun&)>& test) {
  if (runs.empty()) return 0.0;
  return static_cast<double>(std::count_if(runs.begin(), runs.end(), test)) /
         static_cast<double>(runs.size());
}

json finite(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

std::vector<BarnTask> loadBarnTasks(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::invalid_argument("barn: " + dir + ": not a folder");
  static const std::regex pattern(R"(world_\d+\.json)");
  std::vector<BarnTask> tasks;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.is_regular_file() && std::regex_match(entry.path().filename().string(), pattern))
      tasks.push_back(readTask(entry.path()));
  if (ec) throw std::invalid_argument("barn: " + dir + ": " + ec.message());
  if (tasks.empty())
    throw std::invalid_argument("barn: " + dir + ": no world_NNN.json task files in it");
  std::sort(tasks.begin(), tasks.end(),
            [](const BarnTask& a, const BarnTask& b) { return a.world < b.world; });
  return tasks;
}

const std::string& barnRobotText() {
  static const std::string text = R"(# The BARN challenge's robot: a Clearpath Jackal as a unicycle, its collision box, its laser.
name: barn
robot:
  model: unicycle
  bodies: [{frame: robot, polygon: [[-0.229, -0.208], [0.229, -0.208], [0.229, 0.208], [-0.229, 0.208]]}]
path: {start: [-2.25, 3.0, 1.57], goal: [-2.25, 13.0]}
sensor: {body: robot, pose: [0.055, 0.0, 0.0], fov: 4.71239, beams: 720, range: 30.0, noise: 0.01, rate: 10.0}
simulation: {dt: 0.02, timeout: 100.0, speed: 1.0, goal_tolerance: 1.0}
)";
  return text;
}

io::Scenario barnScenario(const io::Scenario& robot, const BarnTask& task) {
  if (!robot.model) throw std::invalid_argument("barn: the robot scenario has no model");
  io::Scenario sc = robot;
  char name[32];
  std::snprintf(name, sizeof name, "world_%03d", task.world);
  sc.name = name;
  sc.map.reset();
  sc.map_file.clear();
  sc.points.clear();
  sc.polygons.clear();
  sc.world_obstacles.clear();
  try {
    sc.world_map = std::make_shared<const maps::OccupancyMap>(io::loadMap(task.map_file));
  } catch (const std::exception& e) {
    throw std::invalid_argument(task.task_file + ": map.yaml: " + e.what());
  }
  sc.world_map_file = task.map_file;
  sc.initial_path = Path();
  Vec start = Vec::Zero(sc.model->n());
  start.head<3>() = task.start;
  sc.start = start;
  sc.goal = Vec(task.goal);
  sc.simulation.timeout = task.time_limit;
  sc.simulation.goal_tolerance = task.goal_radius;
  return sc;
}

bool barnSuccess(sim::SimStatus status, const check::CheckReport& check) {
  return status == sim::SimStatus::GoalReached && check.passed();
}

double barnScore(bool success, double traversal_time, double optimal_time) {
  if (!success || !(optimal_time > 0.0) || !std::isfinite(traversal_time)) return 0.0;
  return optimal_time / std::clamp(traversal_time, 2.0 * optimal_time, 8.0 * optimal_time);
}

BarnResult runBarn(const io::Scenario& robot, const std::vector<BarnTask>& tasks, int repeats,
                   int threads, const std::function<void(int, int)>& progress) {
  if (repeats < 1) throw std::invalid_argument("barn: repeats: at least 1 (got " + std::to_string(repeats) + ")");
  BarnResult result;
  result.repeats = repeats;
  result.threads =
      threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int total = static_cast<int>(tasks.size()) * repeats;
  result.runs.resize(static_cast<std::size_t>(total));
  const auto t0 = Clock::now();
  std::mutex progress_mutex;
  int done = 0;
  parallelFor(total, result.threads, [&](int i) {
    result.runs[static_cast<std::size_t>(i)] =
        runOne(robot, tasks[static_cast<std::size_t>(i / repeats)], i % repeats);
    const std::lock_guard<std::mutex> lock(progress_mutex);
    ++done;
    if (progress) progress(done, total);
  });
  result.wall_time = std::chrono::duration<double>(Clock::now() - t0).count();
  return result;
}

json barnJson(const BarnResult& result) {
  const std::vector<BarnRun>& runs = result.runs;
  json worlds = json::array();
  double time_sum = 0.0;
  int successes = 0;
  double min_clearance = std::numeric_limits<double>::infinity();
  std::map<int, std::pair<double, int>> world_scores;  // world -> (sum, runs)
  for (const BarnRun& r : runs) {
    world_scores[r.task.world].first += r.score;
    ++world_scores[r.task.world].second;
    if (r.success) {
      ++successes;
      time_sum += r.traversal_time;
    }
    if (r.status != "no_path" && r.status != "error")
      min_clearance = std::min(min_clearance, r.min_clearance);
    worlds.push_back({
        {"world", r.task.world},
        {"repeat", r.repeat},
        {"status", r.status},
        {"message", r.message},
        {"success", r.success},
        {"collision", r.collision},
        {"invariant_violation", r.invariant_violation},
        {"traversal_time", finite(r.traversal_time)},
        {"optimal_time", r.task.optimal_time},
        {"score", r.score},
        {"min_clearance", finite(r.min_clearance)},
        {"replans", r.replans},
        {"stops", r.trace.stops},
        {"compute_time", r.compute_time},
        {"checker_violations", r.check.violations},
    });
  }
  const auto status_rate = [&](const char* status) {
    return rate(runs, [status](const BarnRun& r) { return r.status == status; });
  };
  double score_sum = 0.0;
  for (const auto& [world, sum_runs] : world_scores) score_sum += sum_runs.first / sum_runs.second;
  const double n = static_cast<double>(std::max<std::size_t>(1, world_scores.size()));
  json summary = {
      {"worlds", world_scores.size()},
      {"runs", runs.size()},
      {"repeats", result.repeats},
      {"success_rate", rate(runs, [](const BarnRun& r) { return r.success; })},
      {"collision_rate", rate(runs, [](const BarnRun& r) { return r.collision; })},
      {"invariant_violation_rate",
       rate(runs, [](const BarnRun& r) { return r.invariant_violation; })},
      {"timeout_rate", status_rate("timeout")},
      {"stopped_blocked_rate", status_rate("stopped_blocked")},
      {"no_path_rate", status_rate("no_path")},
      {"error_rate", status_rate("error")},
      {"mean_score", score_sum / n},
      {"mean_traversal_time", successes > 0 ? json(time_sum / successes) : json(nullptr)},
      {"min_clearance", finite(min_clearance)},
      {"threads", result.threads},
      {"wall_time", result.wall_time},
  };
  json settings;
  if (!runs.empty()) {
    const io::Scenario& sc = runs.front().scenario;
    settings = {{"model", sc.model ? sc.model->name() : ""},
                {"speed", sc.simulation.speed},
                {"clearance", sc.settings.clearance},
                {"planner_clearance", sc.planner.clearance},
                {"seed", sc.simulation.seed}};
  }
  return {
      {"benchmark", "BARN (Perille et al. 2020), score = success * OT / clip(T, 2 OT, 8 OT)"},
      {"summary", std::move(summary)},
      {"settings", std::move(settings)},
      {"baseline_dwa",
       {{"source", "the-barn-challenge README (2022): move_base + DWA, Gazebo, 50 worlds x 10 runs"},
        {"success_rate", kDwaSuccess},
        {"collision_rate", kDwaCollision},
        {"timeout_rate", kDwaTimeout},
        {"mean_time", kDwaMeanTime}}},
      {"worlds", std::move(worlds)},
  };
}

}  // namespace pathdeform::campaign
