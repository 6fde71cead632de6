#include "pathdeform/sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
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

namespace {

// One RK4 step of q' = sum_{i<k} u_i X_i(q) with the inputs held over dt.
void integrate(const KinematicModel& model, Vec& q, const Vec& u, double dt, Mat& B) {
  const int k = model.k();
  auto f = [&](const Vec& x) {
    model.fields(x, B);
    return Vec(B.leftCols(k) * u);
  };
  const Vec k1 = f(q), k2 = f(q + 0.5 * dt * k1), k3 = f(q + 0.5 * dt * k2), k4 = f(q + dt * k3);
  q += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
}

}  // namespace

Trace simulate(const SimulationInput& in, const std::function<void(double, double)>& progress) {
  const KinematicModel& model = *in.model;
  const SimulationSettings& cfg = in.simulation;
  Trace tr;
  tr.planned = in.planned;
  ReactiveNavigator nav(model, in.bodies, in.deformation, in.reactive, in.planned,
                        in.static_points);
  nav.setKnownShapes(in.static_solids, in.static_point_extent);
  const Laser laser(model, in.laser);
  FollowerSettings follow = in.follower;
  follow.speed = cfg.speed;
  const PathFollower follower(model, follow);
  std::mt19937 rng(cfg.seed);

  Mat inputs;
  recoverInputs(model, nav.path(), inputs);
  Vec q = in.planned.front();
  Mat B(model.n(), model.n());
  double t = 0.0, sigma = 0.0, travelled = 0.0, next_scan = 0.0, stopped_since = -1.0;
  double held_since = -1.0;
  double next_progress = 0.0;
  bool stopped = false, blocked = false;
  std::vector<double> ranges;
  std::vector<Vec2> scan;
  std::unordered_set<long long> seen;
  std::vector<std::pair<double, Path>> kept;
  tr.min_clearance = std::numeric_limits<double>::infinity();
  const double S = in.planned.length();
  const int steps = static_cast<int>(std::ceil(cfg.timeout / cfg.dt));
  std::vector<Vec> qs, qes;

  auto record = [&](const Vec& q_est, double scale) {
    tr.t.push_back(t);
    qs.push_back(q);
    qes.push_back(q_est);
    tr.speed_scale.push_back(scale);
  };
  // Whether the next step, from q_est to `ahead`, brings the footprint closer than
  // safety_distance to the navigator's points and closer than it is now.
  const double cap = 2.0 * cfg.safety_distance + 0.05;
  auto approaches = [&](const Vec& q_est, const Vec& ahead) {
    const double next = nav.clearance(ahead, cap);
    return next < cfg.safety_distance && next < nav.clearance(q_est, cap);
  };
  // A bounded coordinate that no control field drives alone (the trailer's hitch angle, unlike
  // the car's steering angle) cannot be held at its bound without the wheels slipping: a step
  // that takes it past the bound is refused. Returns the coordinate's index, or -1.
  const std::vector<CoordinateBound> bounds = model.bounds();
  std::vector<bool> actuated(model.n(), false);
  {
    Mat B0(model.n(), model.n());
    model.fields(in.planned.front(), B0);
    for (int j = 0; j < model.k(); ++j) {
      Eigen::Index i = 0;
      B0.col(j).cwiseAbs().maxCoeff(&i);
      if ((B0.col(j).array() != 0.0).count() == 1) actuated[static_cast<std::size_t>(i)] = true;
    }
  }
  auto pastABound = [&](const Vec& q_est, const Vec& ahead) {
    for (const auto& b : bounds)
      if (!actuated[b.index] && std::abs(ahead[b.index]) > b.max_abs &&
          std::abs(ahead[b.index]) > std::abs(q_est[b.index]))
        return b.index;
    return -1;
  };
  Vec ahead(model.n());
  Mat B_ahead(model.n(), model.n());
  auto clearanceNow = [&]() {
    double c = 10.0;
    for (const Polygon& fp : footprints(model, in.bodies, q))
      c = std::min(c, in.world.clearance(fp, c));
    return c;
  };

  tr.status = SimStatus::Timeout;
  tr.message = "the goal was not reached within the timeout";
  tr.min_clearance = clearanceNow();
  record(in.localization.estimate(q, 0.0), 0.0);
  const auto started = std::chrono::steady_clock::now();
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
      break;
    }
    const Vec q_est = in.localization.estimate(q, travelled);
    // Perception and deformation at the scan rate.
    if (t >= next_scan - 1e-9) {
      next_scan += 1.0 / in.laser.rate;
      laser.scan(in.world, q, rng, ranges);
      scan.clear();
      laser.points(ranges, q_est, scan);
      for (const Vec2& p : scan) {
        const long long key = (static_cast<long long>(std::floor(p.x() / 0.05)) << 32) ^
                              (static_cast<long long>(std::floor(p.y() / 0.05)) & 0xffffffffLL);
        if (seen.insert(key).second) tr.scan_points.push_back(p);
      }
      const CycleReport rep = nav.cycle(t, sigma, scan);
      blocked = nav.intervalActive() && rep.blocked;
      if (rep.deformed || rep.new_interval) {
        tr.deformations.push_back(
            {t, rep.sigma_a, rep.sigma_b, rep.iterations, rep.status, rep.compute_time});
        tr.compute_time += rep.compute_time;
        recoverInputs(model, nav.path(), inputs);
        if (rep.new_interval || rep.status == Status::CollisionFree)
          kept.emplace_back(t, nav.path());
      }
    }
    // The reference advances unless an interval still in collision lies ahead.
    const double allowed = nav.intervalActive() ? nav.intervalStart() - cfg.stop_margin : S;
    // v ~ sqrt(distance left): a constant deceleration that stops exactly at `allowed`.
    double scale = std::sqrt(std::clamp((allowed - sigma) / cfg.slow_down, 0.0, 1.0));
    if (sigma >= S) scale = 0.0;
    const double sdot = follower.progressRate(nav.path(), inputs, sigma) * scale;
    Vec u = follower.control(nav.path(), inputs, sigma, sdot, q_est);

    // [I] Protective stops, checked on every step before the inputs are applied: the robot is
    // held still (inputs zero, reference waiting) when it has left its path, when the
    // commanded step would bring it closer than safety_distance to a point it knows, or when
    // it would take the hitch angle past its mechanical stop.
    std::string hold;
    const bool moving = u.cwiseAbs().maxCoeff() > 0.0;
    if (moving) {
      ahead = q_est;
      integrate(model, ahead, u, cfg.dt, B_ahead);
    }
    const double error = (q_est.head<2>() - nav.path().at(sigma).head<2>()).norm();
    const int bound = moving ? pastABound(q_est, ahead) : -1;
    if (cfg.max_tracking_error > 0.0 && error > cfg.max_tracking_error)
      hold = "the robot left its path (tracking error above simulation.max_tracking_error)";
    else if (moving && cfg.safety_distance > 0.0 && approaches(q_est, ahead))
      hold = "collision monitor: the next step comes within simulation.safety_distance "
             "of an obstacle point the robot knows";
    else if (bound >= 0)
      hold = "the next step takes " + model.coordinateNames()[static_cast<std::size_t>(bound)] +
             " past its bound (held at its stop, the wheels would slip)";
    if (!hold.empty()) {
      u.setZero();
      if (held_since < 0.0) held_since = t;
    } else {
      held_since = -1.0;
    }

    const Vec2 before = q.head<2>();
    integrate(model, q, u, cfg.dt, B);
    for (const auto& b : model.bounds()) q[b.index] = std::clamp(q[b.index], -b.max_abs, b.max_abs);
    travelled += (q.head<2>() - before).norm();
    if (hold.empty())  // the reference moves cell by cell at each cell's own rate
      sigma = std::min(S, std::max(sigma, std::min(follower.advance(nav.path(), inputs, sigma,
                                                                    scale * cfg.dt),
                                                   allowed)));
    t += cfg.dt;

    const bool now_stopped = (scale == 0.0 || !hold.empty()) && sigma < S;
    if (now_stopped && !stopped) {
      ++tr.stops;
      stopped_since = t;
    }
    stopped = now_stopped;
    const Vec q_est_after = in.localization.estimate(q, travelled);
    record(q_est_after, scale);

    const double c = clearanceNow();
    tr.min_clearance = std::min(tr.min_clearance, c);
    const Vec ref = nav.path().at(sigma);
    tr.max_tracking_error =
        std::max(tr.max_tracking_error, (q_est_after.head<2>() - ref.head<2>()).norm());
    for (const auto& b : model.bounds())
      tr.max_abs_bound_ratio = std::max(tr.max_abs_bound_ratio, std::abs(q[b.index]) / b.max_abs);
    if (c <= 0.0) {
      tr.status = SimStatus::Collision;
      tr.message = "the robot touched a true obstacle at t = " + std::to_string(t) + " s";
      break;
    }
    if (sigma >= S &&
        (q_est_after.head<2>() - nav.path().back().head<2>()).norm() < cfg.goal_tolerance) {
      tr.status = SimStatus::GoalReached;
      tr.message.clear();
      break;
    }
    if (!hold.empty() && t - held_since > cfg.blocked_timeout) {
      tr.status = SimStatus::StoppedBlocked;
      tr.message = std::string("protective stop since t = ") + std::to_string(held_since) +
                   " s: " + hold;
      break;
    }
    if (stopped && blocked && t - stopped_since > cfg.blocked_timeout) {
      tr.status = SimStatus::StoppedBlocked;
      tr.message = "stopped in front of an interval that stays in collision";
      break;
    }
    if (progress && t >= next_progress) {
      progress(sigma / S, t);
      next_progress += 1.0;
    }
  }
  if (progress) progress(sigma / S, t);
  tr.time_to_goal = t;
  tr.final_path = nav.path();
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
  tr.snapshots.emplace_back(t, nav.path());
  return tr;
}

}  // namespace pathdeform::sim
