// The reactive controller as a robot calls it (issue 14): one update per cycle, a typed status,
// bad input refused with the robot held still, the protective stops, and no allocation in
// update after warm-up for a scan of a fixed size.
//
// The allocation count replaces malloc itself (count_malloc.hpp): its own executable, built
// without the sanitizers.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "pathdeform/reactive/controller.hpp"
#include "pathdeform/sim/sensor.hpp"
#include "pathdeform/sim/world.hpp"
#include "test_support.hpp"

#include "count_malloc.hpp"

namespace pathdeform::reactive {
namespace {

using test::box;

std::vector<Vec2> sampled(const std::vector<Polygon>& polys, double spacing = 0.05) {
  std::vector<Vec2> out;
  for (const Polygon& p : polys)
    for (const Vec2& v : sampleBoundary(p, spacing)) out.push_back(v);
  return out;
}

/// A unicycle (Jackal-sized) down a closed 2.4 m corridor: the walls and the end caps are
/// known, a box on the path is not. Every beam of the 270° laser hits something, so every scan
/// has the same number of points.
struct Corridor {
  Unicycle model;
  std::vector<Body> bodies = {Body(0, box(-0.3, -0.25, 0.3, 0.25))};
  std::vector<Polygon> walls = {box(-2, 1.2, 12, 1.4), box(-2, -1.4, 12, -1.2),
                                box(-2, -1.4, -1.8, 1.4), box(11.8, -1.4, 12, 1.4)};
  std::vector<Polygon> truth;
  Path path;
  ControllerConfig config;
  sim::World world;
  sim::LaserSettings laser_settings;

  explicit Corridor(bool with_box = true) {
    truth = walls;
    if (with_box) truth.push_back(box(4.0, -0.2, 4.4, 0.3));
    world = sim::World(truth);
    path = integrateInputs(model, Vec::Zero(3), {{Vec2(1.0, 0.0), 9.0}}, 0.04);
    laser_settings.mount = Pose2{Vec2(0.3, 0.0), 0.0};
    laser_settings.fov = 4.71239;
    laser_settings.beams = 271;
    laser_settings.range = 30.0;
    laser_settings.noise = 0.0;
  }
  KnownObstacles known() const { return {sampled(walls), walls, 0.0}; }
};

/// Drives the controller with exact integration and the laser every `scan_every` cycles;
/// calls inspect(cycle, output) after each update. Returns the last status.
template <class Inspect>
ControllerStatus drive(Corridor& c, Controller& controller, int cycles, int scan_every,
                       Inspect&& inspect) {
  sim::LaserSettings laser = c.laser_settings;
  laser.rate = 1.0 / (scan_every * controller.period());  // a scan every scan_every cycles
  sim::SensorRig sensors(c.model, {laser});
  std::mt19937 rng(1);
  std::vector<Vec2> scan;
  std::vector<LaserScan> scans;
  ControllerInput in;
  ControllerOutput out;
  Vec q = c.path.front();
  in.q = q;
  Mat B(3, 3);
  ControllerStatus status = ControllerStatus::Working;
  for (int i = 0; i < cycles; ++i) {
    in.t = i * controller.period();
    in.q = q;
    in.has_scan = sensors.take(in.t, c.world, q, q, rng, scan, scans);
    in.scan = scan;
    in.scans = scans;
    status = controller.update(in, out);
    inspect(i, out);
    if (status == ControllerStatus::GoalReached || status == ControllerStatus::Blocked) break;
    // Exact motion of the unicycle over the period, in small Euler steps.
    const int sub = 10;
    const double h = controller.period() / sub;
    for (int s = 0; s < sub; ++s) {
      c.model.fields(q, B);
      q += h * B.leftCols(2) * out.u;
    }
  }
  return status;
}

TEST(Controller, DrivesAroundAnUnknownBoxToTheGoal) {
  Corridor c;
  Controller controller(c.model, c.bodies, c.config, c.path, c.known(), 0.05);
  int deformed = 0, working = 0;
  double closest = 10.0;
  Vec q_last;
  const ControllerStatus status = drive(c, controller, 2000, 2, [&](int, const ControllerOutput& out) {
    deformed += out.cycle.deformed;
    working += out.status == ControllerStatus::Working;
    EXPECT_EQ(out.u.size(), 2);
    EXPECT_TRUE(out.u.allFinite());
  });
  EXPECT_EQ(status, ControllerStatus::GoalReached);
  EXPECT_GT(deformed, 0);
  EXPECT_GT(working, 100);
  // The final path goes around the box with its full footprint.
  const Path& p = controller.path();
  for (int j = 0; j < p.sampleCount(); ++j)
    for (const Polygon& fp : sim::footprints(c.model, c.bodies, p.sample(j)))
      closest = std::min(closest, c.world.clearance(fp, 10.0));
  EXPECT_GT(closest, 0.0);
  (void)q_last;
}

// reactive.cycle_budget: a deadline no iteration fits in stops every deformation before its
// first iteration, says so, and the robot waits before the interval, short of the box; an
// ample one changes nothing (the same path, no deadline reported).
TEST(Controller, ACycleBudgetStopsTheDeformationBeforeItsDeadlineAndSaysSo) {
  const auto run = [](double budget, int& deadlines, int& iterations, double& farthest) {
    Corridor c;
    c.config.reactive.cycle_budget = budget;
    Controller controller(c.model, c.bodies, c.config, c.path, c.known(), 0.05);
    deadlines = iterations = 0;
    farthest = -1.0;
    const ControllerStatus status =
        drive(c, controller, 600, 2, [&](int, const ControllerOutput& out) {
          deadlines += out.cycle.deadline;
          iterations += out.cycle.iterations;
          if (out.cycle.deadline) {
            EXPECT_EQ(out.cycle.status, Status::TimeBudget);
          }
          farthest = std::max(farthest, out.reference[0]);
        });
    return std::make_pair(status, controller.path().samples());
  };
  int deadlines = 0, iterations = 0;
  double farthest = 0.0;
  const auto [none_status, none_path] =
      run(std::numeric_limits<double>::infinity(), deadlines, iterations, farthest);
  EXPECT_EQ(none_status, ControllerStatus::GoalReached);
  EXPECT_EQ(deadlines, 0);
  EXPECT_GT(iterations, 0);

  const auto [ample_status, ample_path] = run(1.0, deadlines, iterations, farthest);
  EXPECT_EQ(ample_status, ControllerStatus::GoalReached);
  EXPECT_EQ(deadlines, 0);
  EXPECT_EQ(ample_path, none_path);

  const auto [tiny_status, tiny_path] = run(1e-6, deadlines, iterations, farthest);
  EXPECT_EQ(tiny_status, ControllerStatus::Held);  // waiting before the interval
  EXPECT_GT(deadlines, 10);
  EXPECT_EQ(iterations, 0);
  EXPECT_LT(farthest + 0.3, 4.0);  // the robot's front stays short of the box at x = 4
}

// The navigator tests a path sample again only when the sample was deformed, when new scan
// points come near its footprints, or when it collided and points were forgotten: after every
// cycle, every answer it kept is the answer of a test now. With a short memory (points
// forgotten all the time) and a noisy laser (a cell's point moves at each sighting).
TEST(Controller, TheKeptCollisionAnswersAreThoseOfATestNow) {
  for (const double memory : {30.0, 0.5}) {
    Corridor c;
    c.config.reactive.memory = memory;
    c.config.reactive.require_seen = false;  // with a short memory, nothing would stay observed
    c.laser_settings.noise = 0.02;
    Controller controller(c.model, c.bodies, c.config, c.path, c.known(), 0.05);
    int checked = 0, deformed = 0;
    drive(c, controller, 700, 2, [&](int, const ControllerOutput& out) {
      if (!out.cycle.ran) return;
      ++checked;
      deformed += out.cycle.deformed;
      ASSERT_EQ(controller.navigator().staleChecks(), 0) << "memory " << memory;
    });
    EXPECT_GT(checked, 100);
    EXPECT_GT(deformed, 0);
  }
}

// A point that made samples collide is forgotten (reactive.memory): those samples are clear
// again at once, though neither they nor the points near them were sighted again.
TEST(Controller, SamplesAForgottenPointMadeCollideAreClearAgain) {
  Corridor c;
  ReactiveNavigator nav(c.model, c.bodies, c.config.deformation, c.config.reactive, c.path, {});
  const std::vector<Vec2> at_goal = {Vec2(8.9, 0.0)};
  const CycleReport first = nav.cycle(0.0, 0.0, at_goal);
  EXPECT_TRUE(first.blocked);  // the goal itself collides: nothing to deform
  EXPECT_TRUE(nav.intervalActive());
  EXPECT_EQ(nav.staleChecks(), 0);
  const CycleReport later = nav.cycle(c.config.reactive.memory + 1.0, 0.0, {});
  EXPECT_EQ(nav.points().size(), 0u);
  EXPECT_EQ(nav.staleChecks(), 0);
  EXPECT_FALSE(later.blocked);
  EXPECT_FALSE(nav.intervalActive());
}

TEST(Controller, RefusesBadInputAndHoldsStill) {
  Corridor c;
  Controller controller(c.model, c.bodies, c.config, c.path, c.known(), 0.05);
  ControllerInput in;
  ControllerOutput out;
  in.t = 1.0;
  in.q = Vec::Zero(2);  // wrong size
  EXPECT_EQ(controller.update(in, out), ControllerStatus::InvalidInput);
  EXPECT_NE(std::string(out.message).find("q:"), std::string::npos) << out.message;
  EXPECT_EQ(out.u, Vec::Zero(2));
  in.q = Vec::Zero(3);
  in.q[1] = std::nan("");
  EXPECT_EQ(controller.update(in, out), ControllerStatus::InvalidInput);
  in.q = Vec::Zero(3);
  const std::vector<Vec2> bad = {Vec2(1.0, std::numeric_limits<double>::infinity())};
  in.has_scan = true;
  in.scan = bad;
  EXPECT_EQ(controller.update(in, out), ControllerStatus::InvalidInput);
  EXPECT_NE(std::string(out.message).find("scan:"), std::string::npos) << out.message;
  in.has_scan = false;
  EXPECT_EQ(controller.update(in, out), ControllerStatus::Working);
  EXPECT_GT(out.u[0], 0.0);
  in.t = 0.5;  // back in time
  EXPECT_EQ(controller.update(in, out), ControllerStatus::InvalidInput);
  EXPECT_NE(std::string(out.message).find("t:"), std::string::npos) << out.message;
  EXPECT_EQ(out.u, Vec::Zero(2));

  ControllerConfig bad_config;
  bad_config.controller.speed = -1.0;
  EXPECT_THROW(Controller(c.model, c.bodies, bad_config, c.path, c.known(), 0.05),
               std::invalid_argument);
  EXPECT_THROW(Controller(c.model, c.bodies, c.config, c.path, c.known(), 0.0),
               std::invalid_argument);
}

// A wall across the corridor: the interval cannot clear, the robot waits before it (Held,
// IntervalAhead) and, after blocked_timeout, the controller reports Blocked with zero inputs.
TEST(Controller, WaitsBeforeAWallThenReportsBlocked) {
  Corridor c(false);
  c.truth.push_back(box(4.0, -1.2, 4.3, 1.2));
  c.world = sim::World(c.truth);
  c.config.controller.blocked_timeout = 3.0;
  Controller controller(c.model, c.bodies, c.config, c.path, c.known(), 0.05);
  bool waited = false;
  double first_wait = -1.0, blocked_at = -1.0;
  const ControllerStatus status = drive(c, controller, 1200, 2, [&](int i, const ControllerOutput& out) {
    if (out.status == ControllerStatus::Held && out.hold == Hold::IntervalAhead) {
      waited = true;
      if (first_wait < 0.0) first_wait = i * 0.05;
    }
    if (out.status == ControllerStatus::Blocked) {
      blocked_at = i * 0.05;
      EXPECT_EQ(out.u, Vec::Zero(2));
    }
  });
  EXPECT_EQ(status, ControllerStatus::Blocked);
  EXPECT_TRUE(waited);
  EXPECT_GE(blocked_at - first_wait, 3.0 - 0.1);
  EXPECT_LT(controller.progress(), 4.0 - 0.3);  // stopped short of the wall
}

// The same wall, with a replanner that finds nothing: each failed replan is tried again after
// the same wait (another attempt number, for another seed), max_replans times, then Blocked.
// The request lets the robot back up near it only into observed space: where it drove (its
// body filled it), not 1 m behind where it started (no sensor looked there), and anywhere
// beyond seen_range.
TEST(Controller, RetriesAFailedReplanAfterTheSameWaitThenReportsBlocked) {
  Corridor c(false);
  c.truth.push_back(box(4.0, -1.2, 4.3, 1.2));
  c.world = sim::World(c.truth);
  c.config.controller.blocked_timeout = 1.0;
  c.config.reactive.max_replans = 3;
  Controller controller(c.model, c.bodies, c.config, c.path, c.known(), 0.05);
  std::vector<int> attempts;
  std::vector<double> times;
  controller.setReplanner([&](const ReplanRequest& request) {
    attempts.push_back(request.attempt);
    times.push_back(request.t);
    EXPECT_TRUE(static_cast<bool>(request.may_reverse));
    if (request.may_reverse) {
      Vec behind = c.path.front(), far_away = request.start;
      behind[0] -= std::cos(behind[2]);
      behind[1] -= std::sin(behind[2]);
      EXPECT_LT((behind.head<2>() - request.start.head<2>()).norm(),
                c.config.reactive.seen_range);
      far_away[0] -= (c.config.reactive.seen_range + 1.0) * std::cos(request.start[2]);
      far_away[1] -= (c.config.reactive.seen_range + 1.0) * std::sin(request.start[2]);
      EXPECT_FALSE(request.may_reverse(behind));
      EXPECT_TRUE(request.may_reverse(far_away));
      EXPECT_TRUE(request.may_reverse(request.start));    // its own footprint
      EXPECT_TRUE(request.may_reverse(c.path.sample(10)));  // where it drove
    }
    ReplanResult none;
    none.message = "no path (test)";
    return none;
  });
  int failed_reports = 0;
  const ControllerStatus status = drive(c, controller, 1200, 2, [&](int, const ControllerOutput& out) {
    if (out.replan.ran && !out.replan.planned) ++failed_reports;
    if (out.status == ControllerStatus::Blocked) EXPECT_EQ(out.u, Vec::Zero(2));
  });
  EXPECT_EQ(status, ControllerStatus::Blocked);
  EXPECT_EQ(attempts, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(failed_reports, 3);
  ASSERT_EQ(times.size(), 3u);
  for (std::size_t i = 1; i < times.size(); ++i) EXPECT_GE(times[i] - times[i - 1], 1.0 - 1e-9);
}

// A unicycle whose path backs up 3 m with its laser looking forward: after the start margin
// every step backward sweeps space no sensor has observed. With no replanner, it turns on the
// spot to look (once, out by 2 pi - 270 degrees + 0.1 rad and back), sees the corridor behind
// it, and backs up to the goal. Without look_around it waits unseen_wait and is blocked.
TEST(Controller, TurnsOnTheSpotToLookBeforeBackingIntoUnobservedSpace) {
  for (const bool look_around : {true, false}) {
    SCOPED_TRACE(look_around ? "look_around" : "without");
    Corridor c(false);
    Vec start(3);
    start << 5.0, 0.0, 0.0;
    c.path = integrateInputs(c.model, start, {{Vec2(-1.0, 0.0), 3.0}}, 0.04);
    c.config.reactive.look_around = look_around;
    Controller controller(c.model, c.bodies, c.config, c.path, c.known(), 0.05);
    double most = 0.0, angle = 0.0;
    Hold last_hold = Hold::None;
    bool held_unseen_before_look = false;
    const ControllerStatus status = drive(c, controller, 1200, 2, [&](int, const ControllerOutput& out) {
      if (out.looking != 0.0) {
        angle = out.looking;
        EXPECT_EQ(out.status, ControllerStatus::Working);
        EXPECT_EQ(out.u[0], 0.0) << "a look turns on the spot";
        if (last_hold == Hold::Unseen) held_unseen_before_look = true;
      }
      most = std::max(most, std::abs(out.looking));
      last_hold = out.hold;
    });
    if (look_around) {
      EXPECT_EQ(status, ControllerStatus::GoalReached);
      EXPECT_EQ(controller.looks(), 1);
      EXPECT_NEAR(std::abs(angle), 2.0 * M_PI - 4.71239 + 0.1, 1e-3);
      EXPECT_TRUE(held_unseen_before_look);
    } else {
      EXPECT_EQ(status, ControllerStatus::Blocked);
      EXPECT_EQ(controller.looks(), 0);
      EXPECT_EQ(most, 0.0);
    }
    EXPECT_EQ(controller.replans(), 0);
  }
}

#ifdef PATHDEFORM_COUNT_MALLOC
// After warm-up, update allocates nothing (style.md §3, Drake's hot-loop test): cycles with
// and without a scan, while the deformation works on its intervals. Warm-up is the scan memory
// filling up (its queue grows to memory x rate x beams) and, for the deformation, the first
// cycle on an interval of a length not deformed before (its workspace is sized then and kept).
TEST(ControllerAllocation, UpdateAllocatesNothingAfterWarmUp) {
  Corridor c(false);
  c.config.reactive.memory = 2.0;  // [s]: a short warm-up
  c.config.reactive.iterations_per_cycle = 2;  // the deformation spans many cycles
  Controller controller(c.model, c.bodies, c.config, c.path, c.known(), 0.05);
  const int warm_up = 100;         // 5 s: the memory's queue reaches its steady capacity
  const int box_appears = 120;     // then a box is put 3 m ahead of the robot
  sim::SensorRig sensors(c.model, {c.laser_settings});
  std::mt19937 rng(1);
  std::vector<Vec2> scan;
  std::vector<LaserScan> scans;
  ControllerInput in;
  ControllerOutput out;
  Vec q = c.path.front();
  Mat B(3, 3);
  std::size_t scan_size = 0;
  std::vector<int> sizes_seen;  // interval lengths deformed so far [cells]
  long counted = 0, deforming = 0, first_sizes = 0;
  const double h = c.path.step();
  for (int i = 0; i < 800; ++i) {
    if (i == box_appears) {
      c.truth.push_back(box(q.x() + 3.0, -0.2, q.x() + 3.4, 0.3));
      c.world = sim::World(c.truth);
    }
    in.t = i * controller.period();
    in.q = q;
    in.has_scan = sensors.take(in.t, c.world, q, q, rng, scan, scans);  // every 2 cycles
    if (in.has_scan) {
      in.scan = scan;
      in.scans = scans;
      if (i == 0) scan_size = scan.size();
      ASSERT_EQ(scan.size(), scan_size) << "the corridor is closed: every beam hits";
    }
    g_allocations = 0;
    g_counting = true;
    const ControllerStatus status = controller.update(in, out);
    g_counting = false;
    const long allocations = g_allocations.load();
    bool new_size = false;
    if (out.cycle.deformed) {
      const int cells = int(std::lround((out.cycle.sigma_b - out.cycle.sigma_a) / h));
      new_size = std::find(sizes_seen.begin(), sizes_seen.end(), cells) == sizes_seen.end();
      if (new_size) sizes_seen.push_back(cells);
    }
    if (i >= warm_up) {
      if (new_size) {
        ++first_sizes;
      } else {
        ++counted;
        deforming += out.cycle.deformed;
        EXPECT_EQ(allocations, 0) << "cycle " << i << " allocated (deformed "
                                  << out.cycle.deformed << ", new interval "
                                  << out.cycle.new_interval << ")";
      }
    }
    if (status == ControllerStatus::GoalReached) break;
    c.model.fields(q, B);
    q += controller.period() * B.leftCols(2) * out.u;
  }
  EXPECT_EQ(out.status, ControllerStatus::GoalReached);
  EXPECT_GT(counted, 100);
  EXPECT_GT(deforming, 5) << "the test must cover deformation cycles";
  EXPECT_LE(first_sizes, 8);
  std::printf("counted %ld cycles, %ld of them deforming; %ld first cycles on a new length\n",
              counted, deforming, first_sizes);
}
#endif

}  // namespace
}  // namespace pathdeform::reactive
