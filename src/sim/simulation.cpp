#include "pathdeform/sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unordered_set>

namespace pathdeform::sim {

std::string to_string(SimStatus status) {
  switch (status) {
    case SimStatus::GoalReached:
      return "goal_reached";
    case SimStatus::StoppedBlocked:
      return "stopped_blocked";
    case SimStatus::Timeout:
      return "timeout";
    case SimStatus::Collision:
      return "collision";
  }
  return "unknown";
}

void integrate(const KinematicModel& model, Vec& q, const Vec& u, double dt, Mat& B) {
  const int k = model.k();
  auto f = [&](const Vec& x) {
    model.fields(x, B);
    return Vec(B.leftCols(k) * u);
  };
  const Vec k1 = f(q), k2 = f(q + 0.5 * dt * k1), k3 = f(q + 0.5 * dt * k2), k4 = f(q + dt * k3);
  q += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
}

namespace {

// Why a run that the controller calls blocked ends, naming the check.
std::string blockedMessage(const KinematicModel& model, const reactive::ControllerOutput& out) {
  if (out.hold == reactive::Hold::IntervalAhead || out.hold == reactive::Hold::Unseen)
    return reactive::describe(out.hold);
  std::string what = reactive::describe(out.hold);
  if (out.hold == reactive::Hold::CoordinateBound && out.hold_coordinate >= 0)
    what = "the next step takes " +
           model.coordinateNames()[static_cast<std::size_t>(out.hold_coordinate)] +
           " past its bound (held at its stop, the wheels would slip)";
  return "protective stop since t = " + std::to_string(out.held_since) + " s: " + what;
}

}  // namespace

Trace simulate(const SimulationInput& in, const std::function<void(double, double)>& progress) {
  const KinematicModel& model = *in.model;
  const SimulationSettings& cfg = in.simulation;
  Trace tr;
  tr.planned = in.planned;
  reactive::Controller controller(
      model, in.bodies, {in.deformation, in.reactive, in.follower, cfg}, in.planned,
      {in.static_points, in.static_solids, in.static_point_extent}, cfg.dt);
  if (in.replanner) controller.setReplanner(in.replanner);
  SensorRig sensors(model, in.lasers);
  std::mt19937 rng(cfg.seed);

  Vec q = in.planned.front();
  Mat B(model.n(), model.n());
  double t = 0.0, travelled = 0.0, next_progress = 0.0;
  std::vector<Vec2> scan;
  std::vector<reactive::LaserScan> scans;
  std::unordered_set<long long> seen;
  std::vector<std::pair<double, Path>> kept;
  const double S = in.planned.length();
  const int steps = static_cast<int>(std::ceil(cfg.timeout / cfg.dt));
  std::vector<Vec> qs, qes;
  reactive::ControllerInput input;
  reactive::ControllerOutput output;

  auto record = [&](const Vec& q_est, double scale, double clearance, double error) {
    tr.t.push_back(t);
    qs.push_back(q);
    qes.push_back(q_est);
    tr.speed_scale.push_back(scale);
    tr.clearance.push_back(clearance);
    tr.tracking_error.push_back(error);
  };
  auto clearanceNow = [&]() {
    double c = 10.0;
    for (const Polygon& fp : footprints(model, in.bodies, q))
      c = std::min(c, in.world.clearance(fp, c));
    return c;
  };
  // Holds: a new one starts when the reason changes; each ends with the step after it.
  auto noteHold = [&](reactive::Hold hold) {
    const bool open = !tr.holds.empty() && tr.holds.back().end >= t - 1e-12;
    if (hold == reactive::Hold::None || hold == reactive::Hold::AtGoal) return;
    if (open && tr.holds.back().reason == hold)
      tr.holds.back().end = t + cfg.dt;
    else
      tr.holds.push_back({t, t + cfg.dt, hold});
  };

  tr.status = SimStatus::Timeout;
  tr.message = "the goal was not reached within the timeout";
  tr.min_clearance = clearanceNow();
  record(in.localization.estimate(q, 0.0), 0.0, tr.min_clearance, 0.0);
  const auto started = std::chrono::steady_clock::now();
  bool ran_out = true;  // of simulated time
  for (int step = 0; step < steps; ++step) {
    // The wall-clock budget, checked once per step: the run stops here, the robot holding
    // still (no further input is applied).
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() >
        cfg.max_wall_time) {
      tr.status = SimStatus::Timeout;
      std::ostringstream why;
      why << "wall-clock budget simulation.max_wall_time = " << cfg.max_wall_time
          << " s exceeded at t = " << t << " s (sim); the robot holds still";
      tr.message = why.str();
      ran_out = false;
      break;
    }
    input.t = t;
    input.q = in.localization.estimate(q, travelled);
    // Each laser at its rate, seen from the estimated pose.
    input.has_scan = sensors.take(t, in.world, q, input.q, rng, scan, scans);
    input.scan = scan;
    input.scans = scans;
    const reactive::ControllerStatus status = controller.update(input, output);
    if (output.replan.ran) {
      tr.replans.push_back({t, output.replan.reason, output.replan.planned,
                            output.replan.planning_time, output.replan.message, q.head<2>()});
      tr.compute_time += output.replan.planning_time;
      if (output.replan.planned) kept.emplace_back(t, controller.path());
    }
    if (status == reactive::ControllerStatus::Held) noteHold(output.hold);
    if (output.looking != 0.0) {
      if (!tr.looks.empty() && tr.looks.back().end >= t - 1e-12 &&
          tr.looks.back().angle == output.looking)
        tr.looks.back().end = t + cfg.dt;
      else
        tr.looks.push_back({t, t + cfg.dt, output.looking, q.head<2>()});
    }
    if (status == reactive::ControllerStatus::GoalReached) {
      tr.status = SimStatus::GoalReached;
      tr.message.clear();
      break;
    }
    if (status == reactive::ControllerStatus::Blocked) {
      tr.status = SimStatus::StoppedBlocked;
      tr.message = blockedMessage(model, output);
      if (!tr.replans.empty() && !tr.replans.back().planned)
        tr.message += "; replan " + std::to_string(tr.replans.size()) +
                      " found no path: " + tr.replans.back().message;
      else if (controller.replans() > 0)
        tr.message += "; after " + std::to_string(controller.replans()) + " replans";
      break;
    }
    if (status == reactive::ControllerStatus::InvalidInput) {  // a bug of this driver
      tr.status = SimStatus::StoppedBlocked;
      tr.message = std::string("the controller refused its input: ") + output.message;
      break;
    }
    if (input.has_scan)  // a scan the controller used (not one taken at the goal)
      for (const Vec2& p : scan) {
        const long long key = (static_cast<long long>(std::floor(p.x() / 0.05)) << 32) ^
                              (static_cast<long long>(std::floor(p.y() / 0.05)) & 0xffffffffLL);
        if (seen.insert(key).second) tr.scan_points.push_back(p);
      }
    const reactive::CycleReport& rep = output.cycle;
    if (rep.deformed || rep.new_interval) {
      tr.deformations.push_back(
          {t, rep.sigma_a, rep.sigma_b, rep.iterations, rep.status, rep.compute_time});
      tr.compute_time += rep.compute_time;
      if (rep.new_interval || rep.status == Status::CollisionFree)
        kept.emplace_back(t, controller.path());
    }

    // The true robot moves with the commanded inputs.
    const Vec2 before = q.head<2>();
    integrate(model, q, output.u, cfg.dt, B);
    for (const auto& b : model.bounds()) q[b.index] = std::clamp(q[b.index], -b.max_abs, b.max_abs);
    travelled += (q.head<2>() - before).norm();
    t += cfg.dt;
    const Vec q_est_after = in.localization.estimate(q, travelled);
    const double c = clearanceNow();
    tr.min_clearance = std::min(tr.min_clearance, c);
    const Vec ref = controller.path().at(controller.progress());
    const double error = (q_est_after.head<2>() - ref.head<2>()).norm();
    tr.max_tracking_error = std::max(tr.max_tracking_error, error);
    record(q_est_after, output.speed_scale, c, error);
    for (const auto& b : model.bounds())
      tr.max_abs_bound_ratio = std::max(tr.max_abs_bound_ratio, std::abs(q[b.index]) / b.max_abs);
    if (c <= 0.0) {
      tr.status = SimStatus::Collision;
      tr.message = "the robot touched a true obstacle at t = " + std::to_string(t) + " s";
      break;
    }
    if (progress && t >= next_progress) {
      progress(controller.progress() / S, t);
      next_progress += 1.0;
    }
  }
  // Reached on the last step: no later update saw it.
  if (ran_out && tr.status == SimStatus::Timeout &&
      controller.atGoal(in.localization.estimate(q, travelled))) {
    tr.status = SimStatus::GoalReached;
    tr.message.clear();
  }
  if (progress) progress(controller.progress() / S, t);
  tr.time_to_goal = t;
  tr.stops = controller.stops();
  tr.final_path = controller.path();
  tr.q.resize(model.n(), static_cast<Eigen::Index>(qs.size()));
  tr.q_estimated.resize(model.n(), static_cast<Eigen::Index>(qs.size()));
  for (std::size_t i = 0; i < qs.size(); ++i) {
    tr.q.col(static_cast<Eigen::Index>(i)) = qs[i];
    tr.q_estimated.col(static_cast<Eigen::Index>(i)) = qes[i];
  }
  // Snapshots: the planned path, evenly spread moments of change, the final path.
  tr.snapshots.emplace_back(0.0, in.planned);
  const std::size_t want = static_cast<std::size_t>(std::max(0, cfg.snapshot_count));
  for (std::size_t i = 0; i < want && i < kept.size(); ++i)
    tr.snapshots.push_back(kept[kept.size() <= want ? i : i * kept.size() / want]);
  tr.snapshots.emplace_back(t, controller.path());
  return tr;
}

}  // namespace pathdeform::sim
