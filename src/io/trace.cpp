// trace.json of `pathdeform simulate` and result.json of `pathdeform plan` (format in
// docs/scenario.md).

#include "pathdeform/io/trace.hpp"

#include <cmath>

#include "pathdeform/io/result.hpp"
#include "pathdeform/io/settings_schema.hpp"

namespace pathdeform::io {

namespace {

using nlohmann::json;

/// A number, or null when it is not finite (JSON has no NaN or infinity).
json number(double value) {
  if (!std::isfinite(value)) return nullptr;
  return value;
}

/// A per-step value rounded to 1e-6 (a micrometre, a microradian): the shortest decimal
/// that round-trips is then short, which keeps a trajectory of thousands of steps small.
json fine(double value) {
  if (!std::isfinite(value)) return nullptr;
  const double r = std::round(value * 1e6) / 1e6;
  return r == 0.0 ? 0.0 : r;  // no "-0.0"
}

json vectorJson(const Eigen::Ref<const Vec>& v) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(number(v[i]));
  return out;
}

/// {"t": [...], "q": [[...], ...]}: one row per column of q.
json trajectoryJson(const std::vector<double>& t, const Mat& q) {
  json ts = json::array(), qs = json::array();
  const Eigen::Index count = std::min<Eigen::Index>(static_cast<Eigen::Index>(t.size()), q.cols());
  for (Eigen::Index j = 0; j < count; ++j) {
    ts.push_back(fine(t[static_cast<std::size_t>(j)]));
    json row = json::array();
    for (Eigen::Index i = 0; i < q.rows(); ++i) row.push_back(fine(q(i, j)));
    qs.push_back(std::move(row));
  }
  return {{"t", std::move(ts)}, {"q", std::move(qs)}};
}

json segmentsJson(const std::vector<InputSegment>& segments) {
  json out = json::array();
  for (const auto& s : segments)
    out.push_back({{"inputs", vectorJson(s.inputs)}, {"length", number(s.length)}});
  return out;
}

std::string modelName(const Scenario& scenario) {
  return scenario.model ? scenario.model->name() : std::string();
}

std::vector<std::string> coordinates(const Scenario& scenario) {
  return scenario.model ? scenario.model->coordinateNames() : std::vector<std::string>{};
}

json simulationSettingsJson(const Scenario& s) {
  json sensors = json::array();
  for (const sim::LaserSettings& laser : s.sensors) {
    json sensor = settingsJson(laser);
    sensor["body"] = s.model ? s.model->frameName(laser.frame) : std::string();
    sensor["pose"] = {number(laser.mount.origin.x()), number(laser.mount.origin.y()),
                      number(laser.mount.heading)};
    sensors.push_back(std::move(sensor));
  }
  json first = sensors.empty() ? json(nullptr) : sensors.front();
  return {
      {"simulation", settingsJson(s.simulation)},
      {"sensor", std::move(first)},  // the first of `sensors`
      {"sensors", std::move(sensors)},
      {"localization_error", vectorJson(s.localization.offset)},
      {"localization_drift", vectorJson(s.localization.drift)},
      {"reactive", settingsJson(s.reactive)},
      {"follower", settingsJson(s.follower)},
  };
}

}  // namespace

json planningJson(const Scenario& scenario, const planning::PlanResult& plan) {
  const bool planned = plan.status == planning::PlanStatus::Planned;
  // The motion of the planned path (PlanResult::motion, pathMotion); null when not planned.
  json motion = nullptr;
  if (planned)
    motion = {{"length", number(plan.motion.length)},
              {"reversed_length", number(plan.motion.reversed_length)},
              {"cusps", plan.motion.cusps},
              {"turns_in_place", plan.motion.turns_in_place},
              {"max_curvature", number(plan.motion.max_curvature)}};
  return {
      {"status", planning::to_string(plan.status)},
      {"message", plan.message},
      {"planning_time", number(plan.planning_time)},
      {"iterations", plan.iterations},
      {"min_clearance", planned ? number(plan.min_clearance) : json(nullptr)},
      {"path_motion", std::move(motion)},
      {"start", scenario.start ? vectorJson(*scenario.start) : json(nullptr)},
      {"goal", scenario.goal ? vectorJson(*scenario.goal) : json(nullptr)},
      {"segments", segmentsJson(plan.segments)},
      {"planner", settingsJson(scenario.planner)},
  };
}

json planJson(const Scenario& scenario, const planning::PlanResult& plan) {
  json out = {
      {"status", planning::to_string(plan.status)},
      {"message", plan.message},
      {"model", modelName(scenario)},
      {"coordinates", coordinates(scenario)},
      {"scenario", scenario.name},
      {"map", scenario.map_file.empty() ? json(nullptr) : json(scenario.map_file)},
  };
  json block = planningJson(scenario, plan);
  for (auto& [key, value] : block.items())
    if (!out.contains(key)) out[key] = value;
  const bool planned = plan.status == planning::PlanStatus::Planned && plan.path.sampleCount() > 0;
  out["path"] = planned ? pathJson(plan.path) : json{{"s", json::array()}, {"q", json::array()}};
  return out;
}

json traceJson(const Scenario& scenario, const sim::Trace& trace,
               const planning::PlanResult* plan) {
  json deformations = json::array();
  for (const auto& d : trace.deformations)
    deformations.push_back({{"t", number(d.t)},
                            {"sigma_a", number(d.sigma_a)},
                            {"sigma_b", number(d.sigma_b)},
                            {"iterations", d.iterations},
                            {"status", to_string(d.status)},
                            {"compute_time", number(d.compute_time)}});
  json snapshots = json::array();
  for (const auto& [t, path] : trace.snapshots)
    snapshots.push_back({{"t", number(t)}, {"path", pathJson(path)}});
  json scan = json::array();
  for (const Vec2& p : trace.scan_points) scan.push_back({fine(p.x()), fine(p.y())});
  json speed = json::array();
  for (double v : trace.speed_scale) speed.push_back(fine(v));

  json clearance = json::array(), error = json::array();
  for (double v : trace.clearance) clearance.push_back(fine(v));
  for (double v : trace.tracking_error) error.push_back(fine(v));
  json holds = json::array();
  for (const auto& h : trace.holds)
    holds.push_back(
        {{"start", fine(h.start)}, {"end", fine(h.end)}, {"reason", reactive::to_string(h.reason)}});
  json replans = json::array();
  for (const auto& r : trace.replans)
    replans.push_back({{"t", fine(r.t)},
                       {"reason", reactive::to_string(r.reason)},
                       {"planned", r.planned},
                       {"planning_time", number(r.planning_time)},
                       {"message", r.message},
                       {"position", {fine(r.position.x()), fine(r.position.y())}}});

  json looks = json::array();
  for (const auto& l : trace.looks)
    looks.push_back({{"start", fine(l.start)},
                     {"end", fine(l.end)},
                     {"angle", fine(l.angle)},
                     {"position", {fine(l.position.x()), fine(l.position.y())}}});

  json trajectory = trajectoryJson(trace.t, trace.q);
  trajectory["speed_scale"] = std::move(speed);
  trajectory["clearance"] = std::move(clearance);
  trajectory["tracking_error"] = std::move(error);
  const bool reached = trace.status == sim::SimStatus::GoalReached;
  json out = {
      {"status", sim::to_string(trace.status)},
      {"message", trace.message},
      {"model", modelName(scenario)},
      {"coordinates", coordinates(scenario)},
      {"scenario", scenario.name},
      {"map", scenario.map_file.empty() ? json(nullptr) : json(scenario.map_file)},
      {"trajectory", std::move(trajectory)},
      {"estimated_trajectory", trajectoryJson(trace.t, trace.q_estimated)},
      {"planned_path", pathJson(trace.planned)},
      {"final_path", pathJson(trace.final_path)},
      {"deformations", std::move(deformations)},
      {"holds", std::move(holds)},
      {"replans", std::move(replans)},
      {"looks", std::move(looks)},
      {"metrics",
       {{"min_clearance", number(trace.min_clearance)},
        {"time_to_goal", reached ? fine(trace.time_to_goal) : json(nullptr)},
        {"end_time", fine(trace.t.empty() ? 0.0 : trace.t.back())},
        {"max_tracking_error", number(trace.max_tracking_error)},
        {"stops", trace.stops},
        {"replans", static_cast<int>(trace.replans.size())},
        {"max_bound_ratio", number(trace.max_abs_bound_ratio)},
        {"compute_time", number(trace.compute_time)}}},
      {"snapshots", std::move(snapshots)},
      {"scan_points", std::move(scan)},
      {"settings", simulationSettingsJson(scenario)},
  };
  if (plan) out["planning"] = planningJson(scenario, *plan);
  return out;
}

}  // namespace pathdeform::io
