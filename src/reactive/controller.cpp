#include "pathdeform/reactive/controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace pathdeform::reactive {

std::string to_string(ControllerStatus status) {
  switch (status) {
    case ControllerStatus::Working:
      return "working";
    case ControllerStatus::GoalReached:
      return "goal_reached";
    case ControllerStatus::Held:
      return "held";
    case ControllerStatus::Blocked:
      return "blocked";
    case ControllerStatus::InvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

const char* describe(Hold hold) {
  switch (hold) {
    case Hold::None:
      return "";
    case Hold::IntervalAhead:
      return "stopped in front of an interval that stays in collision";
    case Hold::TrackingError:
      return "the robot left its path (tracking error above simulation.max_tracking_error)";
    case Hold::CollisionMonitor:
      return "collision monitor: the next step comes within simulation.safety_distance of an "
             "obstacle point the robot knows";
    case Hold::CoordinateBound:
      return "the next step takes a coordinate past its bound (held at its stop, the wheels "
             "would slip)";
    case Hold::Unseen:
      return "waiting: the path ahead sweeps space no sensor has observed (reactive.require_seen)";
    case Hold::AtGoal:
      return "at the goal";
  }
  return "";
}

const char* to_string(Hold hold) {
  switch (hold) {
    case Hold::None:
      return "none";
    case Hold::IntervalAhead:
      return "interval_ahead";
    case Hold::TrackingError:
      return "tracking_error";
    case Hold::CollisionMonitor:
      return "collision_monitor";
    case Hold::CoordinateBound:
      return "coordinate_bound";
    case Hold::Unseen:
      return "unseen";
    case Hold::AtGoal:
      return "at_goal";
  }
  return "unknown";
}

const char* to_string(ReplanReason reason) {
  switch (reason) {
    case ReplanReason::Unseen:
      return "unseen";
    case ReplanReason::IntervalBlocked:
      return "interval_blocked";
    case ReplanReason::Held:
      return "held";
  }
  return "unknown";
}

namespace {

void checkSettings(const ControllerSettings& s, double period) {
  const auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("controller: ") + name + " must be positive and finite");
  };
  const auto nonNegative = [](double v, const char* name) {
    if (!(v >= 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("controller: ") + name +
                                  " must be non-negative and finite");
  };
  positive(period, "period");
  positive(s.speed, "speed");
  positive(s.goal_tolerance, "goal_tolerance");
  positive(s.slow_down, "slow_down");
  nonNegative(s.blocked_timeout, "blocked_timeout");
  nonNegative(s.stop_margin, "stop_margin");
  nonNegative(s.safety_distance, "safety_distance");
  nonNegative(s.max_tracking_error, "max_tracking_error");
}

}  // namespace

Controller::Controller(const KinematicModel& model, std::vector<Body> bodies,
                       const ControllerConfig& config, Path global, KnownObstacles known,
                       double period)
    : model_(model),
      settings_(config.controller),
      reactive_(config.reactive),
      period_(period),
      nav_((checkSettings(config.controller, period), model), std::move(bodies),
           config.deformation, config.reactive, std::move(global), std::move(known.points)),
      follower_(model, config.follower, config.controller.speed),
      seen_(config.reactive.seen_cell,
            // Beams are traced this far; footprints are asked up to the look-ahead beyond.
            config.reactive.seen_range + 4.0 + config.controller.slow_down +
                config.controller.stop_margin) {
  if (nav_.path().sampleCount() < 2 || nav_.path().n() != model.n())
    throw std::invalid_argument("controller: the path needs at least two samples of size n");
  goal_ = nav_.path().back();
  // An unobserved cell beside a footprint is the inside of a surface the robot knows (a wall
  // of the map, a face its sensors hit) when a point of that surface lies near it.
  explained_ = [this, r = 2.0 * reactive_.seen_margin](const Vec2& c) {
    return nav_.pointWithin(c, r);
  };
  nav_.setKnownShapes(std::move(known.solids), known.point_extent);
  recoverInputs(model_, nav_.path(), inputs_);
  // A bounded coordinate that no control field drives alone (the trailer's hitch angle, unlike
  // the car's steering angle) cannot be held at its bound without the wheels slipping: a step
  // that takes it past the bound is refused.
  const int n = model_.n();
  actuated_.assign(static_cast<std::size_t>(n), false);
  Mat B0(n, n);
  model_.fields(nav_.path().front(), B0);
  for (int j = 0; j < model_.k(); ++j) {
    Eigen::Index i = 0;
    B0.col(j).cwiseAbs().maxCoeff(&i);
    if ((B0.col(j).array() != 0.0).count() == 1) actuated_[static_cast<std::size_t>(i)] = true;
  }
  bounds_ = model_.bounds();
  ahead_.resize(n), k1_.resize(n), k2_.resize(n), k3_.resize(n), k4_.resize(n), x_.resize(n);
  B_.resize(n, n);
  J_.resize(3, n);
  std::size_t most = 0;
  for (const Body& b : nav_.bodies()) most = std::max(most, b.polygon.size());
  corners_.reserve(most);
  look_q_.resize(n);
  // The input that turns the robot on the spot: a field with a single non-zero coordinate
  // (turnRate checks at each look that it moves no body's frame origin).
  for (int j = 0; j < model_.k() && turn_input_ < 0; ++j) {
    if ((B0.col(j).array() != 0.0).count() != 1) continue;
    turn_input_ = j;
    if (turnRate(nav_.path().front()) == 0.0) turn_input_ = -1;
  }
  if (turn_input_ >= 0) {
    const Pose2 X0 = model_.framePose(0, nav_.path().front(), J_);
    for (const Body& b : nav_.bodies()) {
      const Pose2 X = model_.framePose(b.frame, nav_.path().front(), J_);
      for (const Vec2& v : b.polygon) reach_ = std::max(reach_, (X.apply(v) - X0.origin).norm());
    }
  }
}

// Whether every body's footprint at q lies in space observed at or after `since`.
bool Controller::observed(ConstVecRef q, double since) {
  return observed(q, since, reactive_.seen_margin);
}

bool Controller::observed(ConstVecRef q, double since, double margin) {
  return coverTime(q, since, margin) >= since;
}

// FreeSpace::coverTime of every body's footprint at q: the oldest of theirs.
double Controller::coverTime(ConstVecRef q, double since, double margin) {
  double oldest = std::numeric_limits<double>::infinity();
  for (const Body& b : nav_.bodies()) {
    const Pose2 X = model_.framePose(b.frame, q, J_);
    corners_.clear();
    for (const Vec2& v : b.polygon) corners_.push_back(X.apply(v));
    oldest = std::min(oldest, seen_.coverTime(corners_, since, margin, explained_));
    if (!(oldest >= since)) break;
  }
  return oldest;
}

// The robot's own bodies fill their footprints: observed free (grown by margin at the start).
// What was observed within seen_margin of them stays observed while they stand there.
void Controller::markBody(double t, ConstVecRef q, double margin, double since) {
  for (const Body& b : nav_.bodies()) {
    const Pose2 X = model_.framePose(b.frame, q, J_);
    corners_.clear();
    for (const Vec2& v : b.polygon) corners_.push_back(X.apply(v));
    seen_.addPolygon(t, corners_, margin);
    if (reactive_.seen_margin > margin) seen_.refresh(t, corners_, reactive_.seen_margin, since);
  }
}

// How far along the path the reference may go with every footprint up to there observed:
// the sample before the first unobserved one within the look-ahead (the distance over which
// the reference slows down, and the stop margin), or infinity when all are observed.
// The answers are kept per sample (cover_time_) while the path, the known points and the
// grid's version stay the same: between two scans the robot asks about the same footprints.
double Controller::observedUntil(double since) {
  const Path& path = nav_.path();
  const CoverKey key{nav_.pathVersion(), nav_.pointsVersion(), seen_.version()};
  if (!(key == cover_key_) || cover_time_.size() != std::size_t(path.sampleCount())) {
    cover_time_.assign(std::size_t(path.sampleCount()), -std::numeric_limits<double>::infinity());
    cover_key_ = key;
  }
  const double h = path.step();
  const double look = settings_.slow_down + settings_.stop_margin;
  const int N = path.cells();
  const int j0 = std::clamp(static_cast<int>(std::floor(sigma_ / h)), 0, N);
  const int j1 = std::clamp(static_cast<int>(std::ceil((sigma_ + look) / h)), j0, N);
  for (int j = j0 + 1; j <= j1; ++j) {
    double& covered = cover_time_[std::size_t(j)];
    if (!(covered >= since)) covered = coverTime(path.sample(j), since, reactive_.seen_margin);
    if (!(covered >= since)) return std::max(sigma_, (j - 1) * h);
  }
  return std::numeric_limits<double>::infinity();
}

void Controller::resetPath() {
  recoverInputs(model_, nav_.path(), inputs_);
  sigma_ = 0.0;
  blocked_ = stopped_ = false;
  stopped_since_ = held_since_ = unseen_since_ = -1.0;
  last_hold_ = Hold::None;
  look_.active = false;
  last_hold_coordinate_ = -1;
}

// Frame 0's turn rate per unit of the turning input at q when that input turns every body on
// the spot about frame 0's origin (no frame origin moves, every heading turns alike), else 0.
double Controller::turnRate(ConstVecRef q) {
  if (turn_input_ < 0) return 0.0;
  model_.fields(q, B_);
  const auto b = B_.col(turn_input_);
  model_.framePose(0, q, J_);
  const double w = J_.row(2).dot(b);
  if (!(std::abs(w) > 1e-12) || !std::isfinite(w)) return 0.0;
  for (const Body& body : nav_.bodies()) {
    model_.framePose(body.frame, q, J_);
    const Eigen::Vector3d v = J_ * b;
    if (std::abs(v[0]) > 1e-12 || std::abs(v[1]) > 1e-12 || std::abs(v[2] - w) > 1e-12 * std::abs(w))
      return 0.0;
  }
  return w;
}

// Starts a look (reactive.look_around) when the robot can turn on the spot here, has a sensor
// that does not see all round, has not looked from here yet, and a turn sweeps only observed
// space that keeps safety_distance from every point it knows: out to one side by 2 pi minus
// the widest field of view (a sensor ahead of the turning centre leaves a blind wedge beside
// the robot after one turn, so to the other side as well when that side is clear), then back.
bool Controller::startLook(const Vec& q_est, double since) {
  if (!reactive_.look_around || !reactive_.require_seen || !(fov_ > 0.0)) return false;
  constexpr double kPi = std::numbers::pi;
  const double angle = std::min(2.0 * kPi - fov_ + 0.1, kPi - 0.05);
  if (!(angle > 0.05)) return false;  // the sensors see all round
  if (looked_ && (look_q_ - q_est).cwiseAbs().maxCoeff() < 0.05)
    return false;  // looked from here already
  look_q_ = q_est, looked_ = true;
  const double w = turnRate(q_est);
  if (w == 0.0) return false;
  // Frame 0's heading turns by w per unit of the input; the footprint's farthest vertex moves
  // at most half a grid cell between two checked headings.
  const double dalpha = std::min(0.05, 0.5 * seen_.cell() / std::max(reach_, 1e-3));
  const int steps = static_cast<int>(std::ceil(angle / dalpha));
  Eigen::Index i = 0;
  B_.col(turn_input_).cwiseAbs().maxCoeff(&i);
  const double per_radian = B_(i, turn_input_) / w;  // coordinate i per radian of heading
  const double keep = std::max(settings_.safety_distance, 0.0);
  const auto clear = [&](double dir) {
    for (int m = 1; m <= steps; ++m) {
      x_ = q_est;
      x_[i] += dir * angle * double(m) / double(steps) * per_radian;
      if (!observed(x_, since, 0.0) || !(nav_.clearance(x_, keep + 0.05) > keep)) return false;
    }
    return true;
  };
  look_ = Look{};
  for (const double dir : {1.0, -1.0})
    if (clear(dir)) look_.targets[look_.count++] = dir * angle;
  if (look_.count == 0) return false;
  look_.targets[look_.count++] = 0.0;
  look_.active = true;
  look_.start = model_.framePose(0, q_est, J_).heading;
  look_.angle = look_.targets[0];
  ++looks_;
  return true;
}

// One cycle of the look under way: the turning input towards each target heading in turn
// (relative to where it began), the last one the heading it began at. False when it is over
// (or cut short by the collision monitor or unobserved space); the caller then goes on as
// usual.
bool Controller::look(const Vec& q_est, double since, ControllerOutput& out) {
  const double w = turnRate(q_est);
  // Every target lies within pi of the start: the turn so far, wrapped, is unambiguous.
  const double turned =
      std::remainder(model_.framePose(0, q_est, J_).heading - look_.start, 2.0 * std::numbers::pi);
  double remaining = look_.targets[look_.next] - turned;
  while (std::abs(remaining) < 1e-3 && look_.next + 1 < look_.count)
    remaining = look_.targets[++look_.next] - turned;
  if (w == 0.0 || std::abs(remaining) < 1e-3) {
    look_.active = false;
    return false;
  }
  const double rate = std::min(follower_.settings().turn_rate, std::abs(remaining) / period_);
  out.u.setZero();
  out.u[turn_input_] = std::copysign(rate, remaining) / w;
  step(q_est, out.u, period_, ahead_);
  if (approaches(q_est, ahead_) || !observed(ahead_, since, 0.0)) {
    out.u.setZero();
    look_.active = false;
    return false;
  }
  out.looking = look_.angle;
  out.status = ControllerStatus::Working;
  out.hold = Hold::None;
  out.speed_scale = 0.0;
  return true;
}

// Asks the replanner for a path from q_est to the goal on what the robot knows; installs it.
bool Controller::replan(double t, const Vec& q_est, ReplanReason reason, ControllerOutput& out) {
  if (!replanner_ || replans_ >= reactive_.max_replans) return false;
  ++replans_;
  ReplanRequest request;
  request.t = t;
  request.start = q_est;
  request.goal = goal_;
  request.reason = reason;
  request.attempt = replans_;
  request.known_points = nav_.points();
  // Near the robot, backing up (or turning on the spot) only into space observed now: the
  // sensors look forward. Beyond seen_range they will have looked there by the time the robot
  // arrives, driving forward; the look-ahead checks it again then.
  if (reactive_.require_seen)
    request.may_reverse = [this, since = t - reactive_.memory, from = Vec2(q_est.head<2>()),
                           range = reactive_.seen_range](ConstVecRef q) {
      return (q.head<2>() - from).norm() > range || observed(q, since);
    };
  const auto t0 = std::chrono::steady_clock::now();
  ReplanResult result = replanner_(request);
  out.replan.ran = true;
  out.replan.reason = reason;
  out.replan.planning_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const bool usable = result.planned && result.path.sampleCount() >= 2 &&
                      result.path.n() == model_.n() && result.path.samples().allFinite();
  out.replan.planned = usable;
  if (!usable) {
    out.replan.message = result.planned ? "the replanner's path is not usable" : result.message;
    return false;
  }
  nav_.setPath(std::move(result.path));
  resetPath();
  return true;
}

// One RK4 step of q' = sum_{i<k} u_i X_i(q) with the inputs held over dt, into out.
void Controller::step(ConstVecRef q, const Vec& u, double dt, Vec& out) {
  const int k = model_.k();
  const auto f = [&](const Vec& x, Vec& dx) {
    model_.fields(x, B_);
    dx.noalias() = B_.leftCols(k) * u;
  };
  x_ = q;
  f(x_, k1_);
  x_ = q + 0.5 * dt * k1_;
  f(x_, k2_);
  x_ = q + 0.5 * dt * k2_;
  f(x_, k3_);
  x_ = q + dt * k3_;
  f(x_, k4_);
  out = q;
  out += dt / 6.0 * (k1_ + 2 * k2_ + 2 * k3_ + k4_);
}

// Whether the next step, from q_est to `ahead`, brings the footprint closer than
// safety_distance to the navigator's points and closer than it is now.
bool Controller::approaches(ConstVecRef q_est, ConstVecRef ahead) const {
  const double cap = 2.0 * settings_.safety_distance + 0.05;
  const double next = nav_.clearance(ahead, cap);
  return next < settings_.safety_distance && next < nav_.clearance(q_est, cap);
}

int Controller::pastABound(ConstVecRef q_est, ConstVecRef ahead) const {
  for (const auto& b : bounds_)
    if (!actuated_[b.index] && std::abs(ahead[b.index]) > b.max_abs &&
        std::abs(ahead[b.index]) > std::abs(q_est[b.index]))
      return b.index;
  return -1;
}

bool Controller::atGoal(ConstVecRef q_est) const {
  const Path& path = nav_.path();
  return sigma_ >= path.length() &&
         (q_est.head<2>() - path.back().head<2>()).norm() < settings_.goal_tolerance;
}

ControllerStatus Controller::update(const ControllerInput& in, ControllerOutput& out) {
  using Clock = std::chrono::steady_clock;
  // reactive.cycle_budget: the deformation ends early enough for the rest of the cycle (the
  // longest recent time from its end to the return, decaying by 5 % a cycle) to fit.
  const bool budgeted = std::isfinite(reactive_.cycle_budget);
  const Clock::time_point entry = budgeted ? Clock::now() : Clock::time_point{};
  struct TailTimer {
    Clock::time_point from{};
    double* tail;
    ~TailTimer() {
      if (from != Clock::time_point{})
        *tail = std::max(std::chrono::duration<double>(Clock::now() - from).count(),
                         0.95 * *tail);
    }
  } tail_timer{{}, &tail_seconds_};
  const int n = model_.n(), k = model_.k();
  if (out.u.size() != k) out.u.resize(k);
  if (out.reference.size() != n) out.reference.resize(n);
  out.u.setZero();
  out.speed_scale = 0.0;
  out.hold = Hold::None;
  out.hold_coordinate = -1;
  out.cycle = CycleReport{};
  out.looking = 0.0;
  out.replan.ran = out.replan.planned = false;
  out.replan.planning_time = 0.0;
  out.replan.message.clear();
  out.message = "";
  const auto refuse = [&](const char* why) {
    out.status = ControllerStatus::InvalidInput;
    out.message = why;
    out.progress = sigma_;
    interpolate(nav_.path(), sigma_, out.reference);
    return out.status;
  };
  // A robot in doubt holds still: bad input gives zero inputs and changes nothing.
  if (!std::isfinite(in.t)) return refuse("t: not finite");
  if (in.t < last_t_) return refuse("t: earlier than the previous call's");
  if (in.q.size() != n) return refuse("q: not of the model's size n");
  if (!in.q.allFinite()) return refuse("q: not finite");
  if (in.has_scan) {
    for (const Vec2& p : in.scan)
      if (!p.allFinite()) return refuse("scan: a point is not finite");
    for (const LaserScan& scan : in.scans)
      if (!scan.pose.origin.allFinite() || !std::isfinite(scan.pose.heading) ||
          !std::isfinite(scan.angle_min) || !std::isfinite(scan.angle_increment) ||
          !(scan.range_max >= 0.0))
        return refuse("scans: a scan's pose, angles or range_max is not finite");
  }
  last_t_ = in.t;
  if (in.has_scan)
    for (const LaserScan& scan : in.scans)
      if (scan.ranges.size() > 1)
        fov_ = std::max(fov_, std::abs(scan.angle_increment) * double(scan.ranges.size() - 1));
  const double t = in.t;
  const Vec& q_est = in.q;
  const double since = t - reactive_.memory;  // observed space older than this is forgotten

  // The ends of the previous cycle's wait or hold (stopped_since_, held_since_ and
  // unseen_since_ are set by that cycle): the goal, then the timeouts.
  out.progress = sigma_;
  interpolate(nav_.path(), sigma_, out.reference);
  if (atGoal(q_est)) {
    out.status = ControllerStatus::GoalReached;
    out.hold = Hold::AtGoal;
    return out.status;
  }
  const auto blocked = [&](Hold hold, double since_when) {
    terminal_ = true;
    last_hold_ = hold;
    blocked_since_ = since_when;
    out.status = ControllerStatus::Blocked;
    out.hold = hold;
    out.hold_coordinate = hold == Hold::CoordinateBound ? last_hold_coordinate_ : -1;
    out.held_since = since_when;
    return out.status;
  };
  if (terminal_) return blocked(last_hold_, blocked_since_);
  // Stuck: held, or waiting before a blocked interval, longer than blocked_timeout, or
  // waiting before unobserved space longer than unseen_wait. The robot replans from where it
  // stands; with no replan left (or none found) it is blocked for good.
  {
    bool stuck = true;
    ReplanReason reason = ReplanReason::Held;
    Hold hold = last_hold_;
    double since_when = held_since_;
    if (last_hold_ != Hold::None && last_hold_ != Hold::Unseen &&
        t - held_since_ > settings_.blocked_timeout) {
      reason = ReplanReason::Held;
    } else if (stopped_ && blocked_ && t - stopped_since_ > settings_.blocked_timeout) {
      reason = ReplanReason::IntervalBlocked, hold = Hold::IntervalAhead;
      since_when = stopped_since_;
    } else if (unseen_since_ >= 0.0 && t - unseen_since_ > reactive_.unseen_wait) {
      reason = ReplanReason::Unseen, hold = Hold::Unseen;
      since_when = unseen_since_;
    } else {
      stuck = false;
    }
    // Waiting before unobserved space: a robot that can turns on the spot to look first.
    if (stuck && reason == ReplanReason::Unseen && !look_.active && startLook(q_est, since)) {
      stuck = false;
      unseen_since_ = -1.0;
    }
    if (stuck) {
      if (!replan(t, q_est, reason, out)) {
        if (!replanner_ || replans_ >= reactive_.max_replans) return blocked(hold, since_when);
        // None found (in the planner's budget): wait as long again, then try another seed on
        // what the robot will have observed by then.
        if (reason == ReplanReason::Held) held_since_ = t;
        if (reason == ReplanReason::IntervalBlocked) stopped_since_ = t;
        if (reason == ReplanReason::Unseen) unseen_since_ = t;
        out.status = ControllerStatus::Held;
        out.hold = hold;
        out.held_since = since_when;
        return out.status;
      }
      out.progress = sigma_;
      interpolate(nav_.path(), sigma_, out.reference);
      out.status = ControllerStatus::Held;  // this cycle; the new path from the next one
      out.hold = hold;
      return out.status;
    }
  }
  const Path& path = nav_.path();
  const double S = path.length();

  // What the sensors observe: the space their beams crossed, and the robot's own bodies (at
  // the start grown by start_margin, and by the margin kept beyond a footprint, so that the
  // robot may sweep start_margin around where it was put).
  if (reactive_.require_seen) {
    if (in.has_scan)
      for (const LaserScan& scan : in.scans) seen_.addScan(t, scan, reactive_.seen_range);
    markBody(t, q_est,
             started_ || reactive_.start_margin == 0.0
                 ? 0.0
                 : reactive_.start_margin + reactive_.seen_margin,
             since);
  }
  started_ = true;

  // Perception and deformation when a scan came.
  if (in.has_scan) {
    const Clock::time_point deadline =
        budgeted ? entry + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(reactive_.cycle_budget - tail_seconds_))
                 : Clock::time_point::max();
    out.cycle = nav_.cycle(t, sigma_, in.scan, deadline);
    if (budgeted) tail_timer.from = Clock::now();
    blocked_ = nav_.intervalActive() && out.cycle.blocked;
    if (out.cycle.deformed || out.cycle.new_interval) {
      recoverInputs(model_, path, inputs_);
      interpolate(path, sigma_, out.reference);
    }
  }

  if (look_.active) {
    if (look(q_est, since, out)) {
      stopped_ = false;
      held_since_ = unseen_since_ = -1.0;
      last_hold_ = Hold::None;
      return out.status;
    }
    // Over, or cut short: a robot still before unobserved space replans after unseen_wait.
  }

  // The reference advances unless an interval still in collision lies ahead, or space no
  // sensor has observed.
  const double before_interval =
      nav_.intervalActive() ? nav_.intervalStart() - settings_.stop_margin : S;
  const double before_unseen =
      reactive_.require_seen ? observedUntil(since) : std::numeric_limits<double>::infinity();
  const double allowed = std::min(before_interval, before_unseen);
  // v ~ sqrt(distance left): a constant deceleration that stops exactly at `allowed`.
  double scale = std::sqrt(std::clamp((allowed - sigma_) / settings_.slow_down, 0.0, 1.0));
  if (sigma_ >= S) scale = 0.0;
  const double sdot = follower_.progressRate(path, inputs_, sigma_) * scale;
  follower_.control(path, inputs_, sigma_, sdot, q_est, out.u);

  // [I] Protective stops, checked before the inputs are applied: the robot is held still
  // (inputs zero, reference waiting) when it has left its path, when the commanded step would
  // bring it closer than safety_distance to a point it knows or sweep space no sensor has
  // observed, or when it would take an unactuated coordinate past its bound.
  Hold hold = Hold::None;
  const bool moving = out.u.cwiseAbs().maxCoeff() > 0.0;
  if (moving) step(q_est, out.u, period_, ahead_);
  const double error = (q_est.head<2>() - out.reference.head<2>()).norm();
  const int bound = moving ? pastABound(q_est, ahead_) : -1;
  if (settings_.max_tracking_error > 0.0 && error > settings_.max_tracking_error)
    hold = Hold::TrackingError;
  else if (moving && settings_.safety_distance > 0.0 && approaches(q_est, ahead_))
    hold = Hold::CollisionMonitor;
  else if (moving && reactive_.require_seen && !observed(ahead_, since))
    hold = Hold::Unseen;
  else if (bound >= 0)
    hold = Hold::CoordinateBound;
  if (hold != Hold::None) {
    out.u.setZero();
    if (hold != Hold::Unseen && held_since_ < 0.0) held_since_ = t;
    out.hold_coordinate = hold == Hold::CoordinateBound ? bound : -1;
  } else {
    held_since_ = -1.0;
    // The reference moves cell by cell at each cell's own rate.
    sigma_ = std::min(S, std::max(sigma_, std::min(follower_.advance(path, inputs_, sigma_,
                                                                     scale * period_),
                                                   allowed)));
  }
  if (hold == Hold::Unseen || hold == Hold::None) held_since_ = -1.0;
  last_hold_ = hold;
  last_hold_coordinate_ = out.hold_coordinate;
  out.speed_scale = scale;
  out.held_since = held_since_;
  // Stopped: waiting (scale 0) or held, short of the goal. The stop starts with the next cycle.
  const bool now_stopped = (scale == 0.0 || hold != Hold::None) && sigma_ < S;
  if (now_stopped && !stopped_) {
    ++stops_;
    stopped_since_ = t + period_;
  }
  stopped_ = now_stopped;
  // Waiting before unobserved space (the limit that binds), or held by it.
  const bool unseen = hold == Hold::Unseen ||
                      (hold == Hold::None && scale == 0.0 && sigma_ < S &&
                       before_unseen < before_interval);
  if (!unseen)
    unseen_since_ = -1.0;
  else if (unseen_since_ < 0.0)
    unseen_since_ = t;

  if (hold != Hold::None) {
    out.hold = hold;
    out.status = ControllerStatus::Held;
    if (hold == Hold::Unseen) out.held_since = unseen_since_;
  } else if (scale == 0.0 && sigma_ < S && unseen) {
    out.hold = Hold::Unseen;
    out.held_since = unseen_since_;
    out.status = ControllerStatus::Held;
  } else if (scale == 0.0 && sigma_ < S && nav_.intervalActive()) {
    out.hold = Hold::IntervalAhead;
    out.status = ControllerStatus::Held;
  } else {
    out.status = ControllerStatus::Working;
  }
  return out.status;
}

}  // namespace pathdeform::reactive
