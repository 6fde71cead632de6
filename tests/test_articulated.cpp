// A unicycle or car towing trailers (issue 16): the model against the trailer and car models
// it generalises and against the rolling constraints, the scenario format, the planner, the
// deformation and the closed loop, each result re-checked by the independent checker.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "../src/planning/field_search.hpp"
#include "pathdeform/app/run.hpp"
#include "pathdeform/check/checker.hpp"
#include "pathdeform/io/scenario.hpp"
#include "pathdeform/models.hpp"
#include "test_support.hpp"

#include <Eigen/SVD>

namespace pathdeform {
namespace {

using Link = Articulated::Link;
using Tractor = Articulated::Tractor;

Vec randomConfiguration(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> pos(-5.0, 5.0), angle(-1.0, 1.0), heading(-3.1, 3.1);
  Vec q(n);
  q[0] = pos(rng);
  q[1] = pos(rng);
  q[2] = heading(rng);
  for (int i = 3; i < n; ++i) q[i] = angle(rng);
  return q;
}

std::string summary(const check::CheckReport& report) {
  std::string all;
  for (const std::string& v : report.violations) all += v + "; ";
  return all;
}

std::vector<Articulated> variants() {
  return {Articulated(Tractor::Unicycle, {{0.65, 0.9}}),
          Articulated(Tractor::Unicycle, {{0.3, 0.8}, {-0.2, 0.7, 1.0}, {0.0, 1.1}}),
          Articulated(Tractor::Car, {{0.0, 8.1, 1.2}}, 3.6, 0.55),
          Articulated(Tractor::Car, {{0.4, 1.0}, {0.5, 1.2}})};
}

TEST(Articulated, OneTrailerBehindAUnicycleIsTheTrailerModel) {
  std::mt19937 rng(test::seed());
  const Trailer trailer(0.65, 0.90);
  const Articulated towing(Tractor::Unicycle, {{0.65, 0.90, trailer.maxHitchAngle()}});
  ASSERT_EQ(towing.n(), 4);
  EXPECT_EQ(towing.bounds().at(0).index, 3);
  EXPECT_EQ(towing.bounds().at(0).max_abs, trailer.maxHitchAngle());
  for (int trial = 0; trial < 100; ++trial) {
    const Vec q = randomConfiguration(rng, 4);
    const Vec u = test::randomVector(rng, 4, -2.0, 2.0);
    Mat B1(4, 4), B2(4, 4), A1(4, 4), A2(4, 4), D1(4, 4), D2(4, 4);
    trailer.fields(q, B1);
    towing.fields(q, B2);
    EXPECT_LT((B1 - B2).cwiseAbs().maxCoeff(), 1e-14);
    trailer.contractedJacobian(q, u, A1);
    towing.contractedJacobian(q, u, A2);
    EXPECT_LT((A1 - A2).cwiseAbs().maxCoeff(), 1e-13);
    for (int i = 0; i < 4; ++i) {
      trailer.fieldJacobian(i, q, D1);
      towing.fieldJacobian(i, q, D2);
      EXPECT_LT((D1 - D2).cwiseAbs().maxCoeff(), 1e-14) << "field " << i;
    }
    Mat3X J1(3, 4), J2(3, 4);
    const Pose2 X1 = trailer.framePose(1, q, J1), X2 = towing.framePose(1, q, J2);
    EXPECT_LT((X1.origin - X2.origin).norm(), 1e-14);
    EXPECT_NEAR(X1.heading, X2.heading, 1e-14);
    EXPECT_LT((J1 - J2).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(Articulated, ACarWithoutTrailersIsTheCarModel) {
  std::mt19937 rng(test::seed() + 1);
  const Car car(2.79, 0.70);
  const Articulated alone(Tractor::Car, {}, 2.79, 0.70);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec q = randomConfiguration(rng, 4);
    const Vec u = test::randomVector(rng, 4, -2.0, 2.0);
    Mat B1(4, 4), B2(4, 4), A1(4, 4), A2(4, 4);
    car.fields(q, B1);
    alone.fields(q, B2);
    EXPECT_LT((B1 - B2).cwiseAbs().maxCoeff(), 1e-14);
    car.contractedJacobian(q, u, A1);
    alone.contractedJacobian(q, u, A2);
    EXPECT_LT((A1 - A2).cwiseAbs().maxCoeff(), 1e-13);
  }
}

// Along X_1 and X_2 no wheel axle slides sideways: the tractor's, every trailer's (positions
// walked along the chain here, by the test's own arithmetic), and the car's front axle; the
// extra fields are the trailers' rolling constraints, so they are orthogonal to X_1, X_2.
TEST(Articulated, TheControlFieldsKeepEveryAxleRolling) {
  std::mt19937 rng(test::seed() + 2);
  for (const Articulated& m : variants()) {
    const int n = m.n(), first = m.firstTrailerCoordinate();
    // Axle t (0: the tractor's frame origin) and its heading.
    auto axle = [&](const Vec& q, int t) {
      Vec2 a(q[0], q[1]);
      double heading = q[2];
      for (int i = 0; i < t; ++i) {
        const Link& link = m.trailers()[i];
        a -= link.hitch * Vec2(std::cos(heading), std::sin(heading));
        heading += q[first + i];
        a -= link.length * Vec2(std::cos(heading), std::sin(heading));
      }
      return std::pair<Vec2, double>(a, heading);
    };
    for (int trial = 0; trial < 50; ++trial) {
      const Vec q = randomConfiguration(rng, n);
      Mat B(n, n);
      m.fields(q, B);
      for (int field = 0; field < 2; ++field) {
        const double e = 1e-6;
        for (int t = 0; t <= m.trailerCount(); ++t) {
          const Vec2 v = (axle(q + e * B.col(field), t).first -
                          axle(q - e * B.col(field), t).first) / (2 * e);
          const double heading = axle(q, t).second;
          EXPECT_LT(std::abs(v.dot(Vec2(-std::sin(heading), std::cos(heading)))), 1e-8)
              << m.name() << " field " << field << " axle " << t;
        }
        if (m.tractor() == Tractor::Car) {
          auto front = [&](const Vec& x) {
            return Vec2(x[0] + m.wheelbase() * std::cos(x[2]),
                        x[1] + m.wheelbase() * std::sin(x[2]));
          };
          const Vec2 v = (front(q + e * B.col(field)) - front(q - e * B.col(field))) / (2 * e);
          const double heading = q[2] + q[3];
          EXPECT_LT(std::abs(v.dot(Vec2(-std::sin(heading), std::cos(heading)))), 1e-8);
        }
        for (int t = 0; t < m.trailerCount(); ++t)
          EXPECT_LT(std::abs(B.col(first + t).dot(B.col(field))), 1e-12) << m.name();
      }
      const Eigen::JacobiSVD<Mat> svd(B);
      EXPECT_GT(svd.singularValues().minCoeff(), 1e-3) << m.name();
    }
  }
}

TEST(Articulated, JacobiansMatchFiniteDifferences) {
  std::mt19937 rng(test::seed() + 3);
  for (const Articulated& m : variants()) {
    const int n = m.n();
    for (int trial = 0; trial < 30; ++trial) {
      const Vec q = randomConfiguration(rng, n);
      const Vec u = test::randomVector(rng, n, -2.0, 2.0);
      Mat A(n, n);
      m.contractedJacobian(q, u, A);
      const Mat A_fd = test::numericJacobian(
          [&](const Vec& x) {
            Mat B(n, n);
            m.fields(x, B);
            return Vec(B * u);
          },
          q, 1e-6);
      EXPECT_LT((A - A_fd).cwiseAbs().maxCoeff(), 2e-7 * (1 + A_fd.cwiseAbs().maxCoeff()))
          << m.name();
      for (int f = 0; f < m.frameCount(); ++f) {
        Mat3X J(3, n);
        m.framePose(f, q, J);
        const Mat J_fd = test::numericJacobian(
            [&](const Vec& x) {
              Mat3X scratch(3, n);
              const Pose2 X = m.framePose(f, x, scratch);
              return Vec(Eigen::Vector3d(X.origin.x(), X.origin.y(), X.heading));
            },
            q, 1e-6);
        EXPECT_LT((J - J_fd).cwiseAbs().maxCoeff(), 1e-7) << m.name() << " frame " << f;
      }
    }
  }
}

TEST(Articulated, RefusesImpossibleDimensions) {
  EXPECT_THROW(Articulated(Tractor::Unicycle, {{0.5, 0.0}}), std::invalid_argument);
  EXPECT_THROW(Articulated(Tractor::Unicycle, {{0.5, 1.0, 3.2}}), std::invalid_argument);
  EXPECT_THROW(Articulated(Tractor::Car, {{0.5, 1.0}}, 0.0, 0.4), std::invalid_argument);
  EXPECT_THROW(Articulated(Tractor::Unicycle, std::vector<Link>(11, Link{})),
               std::invalid_argument);
}

// --- the scenario format ---------------------------------------------------------------------

constexpr const char* kTwoTrailers = R"(
robot:
  model: unicycle
  trailers:
    - {hitch: 0.3, length: 0.8}
    - {hitch: 0.2, length: 0.7, max_angle: 1.0}
obstacles:
  polygons:
    - [[4.0, -0.6], [4.6, -0.6], [4.6, 0.3], [4.0, 0.3]]
path:
  start: [0.0, 0.0, 0.0, 0.0, 0.0]
  goal: [9.0, 0.5, 0.0, 0.0, 0.0]
  planner: {seed: 3, iterations: 200000, time_limit: 30}
)";

TEST(ArticulatedScenario, ReadsWritesAndReadsBackTheTrailers) {
  const io::Scenario s = io::parseScenario(kTwoTrailers);
  const auto* m = dynamic_cast<const Articulated*>(s.model.get());
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->name(), "unicycle+2 trailers");
  ASSERT_EQ(m->trailerCount(), 2);
  EXPECT_EQ(m->trailers()[1].hitch, 0.2);
  EXPECT_EQ(m->trailers()[1].max_angle, 1.0);
  EXPECT_NEAR(m->trailers()[0].max_angle, 70.0 * M_PI / 180.0, 1e-12);
  ASSERT_EQ(s.bodies.size(), 3u);  // the tractor's box and one per trailer
  EXPECT_EQ(s.bodies[2].frame, 2);
  EXPECT_EQ(m->frameName(2), "trailer2");
  const io::Scenario back = io::parseScenario(io::scenarioYaml(s));
  const auto* b = dynamic_cast<const Articulated*>(back.model.get());
  ASSERT_NE(b, nullptr);
  ASSERT_EQ(b->trailerCount(), 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(b->trailers()[i].hitch, m->trailers()[i].hitch);
    EXPECT_EQ(b->trailers()[i].length, m->trailers()[i].length);
    EXPECT_EQ(b->trailers()[i].max_angle, m->trailers()[i].max_angle);
  }
  EXPECT_EQ(back.bodies.size(), 3u);
}

void expectError(const std::string& yaml, const std::string& field, const std::string& reason) {
  try {
    io::parseScenario(yaml);
    FAIL() << "accepted: " << yaml;
  } catch (const io::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
  }
}

TEST(ArticulatedScenario, NamesTheFieldOfABadTrailer) {
  const std::string tail = "path: {length: 1.0, samples: [[0,0,0,0], [1,0,0,0]]}\n";
  expectError("robot: {model: trailer, trailers: [{hitch: 0.3, length: 0.8}]}\n" + tail,
              "robot.trailers", "use model: unicycle or car");
  expectError("robot: {model: unicycle, trailers: [{hitch: 0.3, length: -1}]}\n" + tail,
              "robot.trailers[0].length", "positive");
  expectError("robot: {model: unicycle, trailers: [{length: 1}]}\n" + tail,
              "robot.trailers[0].hitch", "");
  expectError("robot: {model: unicycle, trailers: [{hitch: 0, length: 1, max_angle: 4}]}\n" + tail,
              "robot.trailers[0].max_angle", "(0, pi)");
  expectError("robot: {model: unicycle, trailers: [{hitch: 0, length: 1, mass: 4}]}\n" + tail,
              "robot.trailers[0].mass", "");
  expectError("robot: {model: unicycle, trailers: []}\n" + tail, "robot.trailers",
              "at least one trailer");
  expectError("robot: {model: car, trailers: [{hitch: 0, length: 1}], bodies: [{frame: trailer2, "
              "polygon: [[0,0],[1,0],[1,1]]}]}\n" + tail,
              "frame", "trailer1");
}

// --- planning, deformation and the closed loop, judged by the checker --------------------------

check::World checkWorld(const io::Scenario& s) {
  check::World w;
  w.points = s.obstaclePoints();
  for (const Polygon& p : s.polygons) w.polygons.push_back(p);
  return w;
}

TEST(ArticulatedScenario, TwoTrailersArePlannedDeformedAndDrivenAroundABox) {
  io::Scenario s = io::parseScenario(kTwoTrailers);
  const planning::PlanResult plan = app::planScenario(s);
  ASSERT_EQ(plan.status, planning::PlanStatus::Planned) << plan.message;
  const check::Robot robot = check::describe(*s.model, s.bodies);
  const check::CheckReport planned =
      check::checkPath(robot, checkWorld(s), plan.path, plan.path, check::CheckSettings{});
  EXPECT_TRUE(planned.passed()) << summary(planned);
  EXPECT_LE(planned.hitch.value, 1.0 + 1e-9);

  // Deformation: the planned path, with a box put on it that the planner did not know.
  io::Scenario d = s;
  d.initial_path = plan.path;
  d.goal.reset();
  int middle = plan.path.sampleCount() / 2;
  const Vec q_mid = plan.path.sample(middle);
  for (int i = -3; i <= 3; ++i)
    d.points.push_back(Vec2(q_mid[0] + 0.05 * i, q_mid[1] + 0.25));
  const app::DeformOutcome deformed = app::deformScenario(d);
  const Path& result = deformed.record.final;
  ASSERT_GT(result.sampleCount(), 0);
  const check::CheckReport after =
      check::checkPath(robot, checkWorld(d), result, plan.path, check::CheckSettings{});
  EXPECT_TRUE(after.passed()) << summary(after);
  EXPECT_EQ(deformed.record.result.status, Status::CollisionFree) << deformed.record.result.message;
}

// The search imposes the goal's hitch angles (within kGoalHitchTolerance), is deterministic,
// and backs a car with a trailer to a goal behind it.
TEST(ArticulatedPlanning, ImposesTheGoalsHitchAnglesDeterministically) {
  io::Scenario s = io::parseScenario(R"(
robot:
  model: unicycle
  trailers: [{hitch: 0.3, length: 0.8}, {hitch: 0.2, length: 0.7}]
obstacles:
  polygons: [[[-3, -4], [14, -4], [14, -3.8], [-3, -3.8]], [[-3, 4.8], [14, 4.8], [14, 5], [-3, 5]]]
path:
  start: [0.0, 0.0, 0.0, 0.4, -0.3]
  goal: [6.0, 1.0, 0.3, 0.0, 0.0]
  planner: {iterations: 200000, time_limit: 600}
)");
  const planning::PlanResult a = app::planScenario(s);
  ASSERT_EQ(a.status, planning::PlanStatus::Planned) << a.message;
  const Vec end = a.path.back();
  EXPECT_LT((end.head<2>() - s.goal->head<2>()).norm(), 1e-3);
  for (int i = 3; i < 5; ++i)
    EXPECT_LE(std::abs(end[i] - (*s.goal)[i]), planning::kGoalHitchTolerance) << i;
  const check::CheckReport report =
      check::checkPath(check::describe(*s.model, s.bodies), checkWorld(s), a.path, a.path);
  EXPECT_TRUE(report.passed()) << summary(report);
  const planning::PlanResult b = app::planScenario(s);
  ASSERT_EQ(b.status, planning::PlanStatus::Planned);
  EXPECT_EQ(a.path.samples(), b.path.samples());
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(ArticulatedPlanning, ACarWithATrailerBacksToAGoalBehindIt) {
  io::Scenario s = io::parseScenario(R"(
robot:
  model: car
  wheelbase: 0.5
  max_steering: 0.5
  trailers: [{hitch: 0.1, length: 0.8, max_angle: 1.0}]
  bodies:
    - {frame: robot, polygon: [[-0.2, -0.25], [0.7, -0.25], [0.7, 0.25], [-0.2, 0.25]]}
    - {frame: trailer1, polygon: [[-1.1, -0.3], [-0.1, -0.3], [-0.1, 0.3], [-1.1, 0.3]]}
obstacles:
  polygons: [[[-6, -3.5], [6, -3.5], [6, -3.3], [-6, -3.3]], [[-6, 3.3], [6, 3.3], [6, 3.5], [-6, 3.5]]]
path:
  start: [0.0, 0.0, 0.0, 0.0, 0.0]
  goal: [-3.0, 0.3, 0.0, 0.0, 0.0]
  planner: {iterations: 300000, time_limit: 600}
)");
  const planning::PlanResult plan = app::planScenario(s);
  ASSERT_EQ(plan.status, planning::PlanStatus::Planned) << plan.message;
  EXPECT_GT(plan.motion.reversed_length, 1.0);
  const check::Robot robot = check::describe(*s.model, s.bodies);
  const check::CheckReport report = check::checkPath(robot, checkWorld(s), plan.path, plan.path);
  EXPECT_TRUE(report.passed()) << summary(report);
  EXPECT_TRUE(report.steering.passed);
  EXPECT_LE(std::abs(plan.path.back()[4]), planning::kGoalHitchTolerance);
}

TEST(ArticulatedPlanning, AGoalWhoseTrailerCollidesIsInvalid) {
  io::Scenario s = io::parseScenario(R"(
robot:
  model: unicycle
  trailers: [{hitch: 0.3, length: 0.8}]
obstacles:
  polygons: [[[4.0, -2.0], [5.0, -2.0], [5.0, -1.0], [4.0, -1.0]]]
path:
  start: [0.0, 0.0, 0.0, 0.0]
  goal: [5.5, -0.2, 0.0, 1.0]
)");
  const planning::PlanResult plan = app::planScenario(s);
  EXPECT_EQ(plan.status, planning::PlanStatus::GoalInvalid) << plan.message;
  EXPECT_NE(plan.message.find("trailer1"), std::string::npos) << plan.message;
}

// --- a model known by its fields alone ----------------------------------------------------------
// Issue 16: "it works for a FieldModel too, through its fields alone". A FieldModel that calls
// an Articulated's fields and frame poses is planned by the field search (the planner sees a
// FieldModel, not the Articulated); the checker judges its paths with the Articulated itself.

namespace field {

std::shared_ptr<FieldModel> imitation(const std::shared_ptr<const Articulated>& a) {
  std::vector<FieldModel::Frame> frames;
  for (int f = 0; f < a->frameCount(); ++f)
    frames.push_back({a->frameName(f), [a, f](const Vec& q) {
                        Mat3X J(3, a->n());
                        return a->framePose(f, q, J);
                      }});
  return std::make_shared<FieldModel>(
      "imitation", a->n(), 2,
      [a](const Vec& q) {
        Mat B(a->n(), a->n());
        a->fields(q, B);
        return B;
      },
      frames, a->angleCoordinates(), a->bounds());
}

double endError(const KinematicModel& model, const Vec& q, const Vec& goal) {
  double worst = 0.0;
  const std::vector<int> angles = model.angleCoordinates();
  for (int i = 0; i < model.n(); ++i) {
    const bool angle = std::find(angles.begin(), angles.end(), i) != angles.end();
    const double e = angle ? std::remainder(q[i] - goal[i], 2.0 * std::numbers::pi) : q[i] - goal[i];
    worst = std::max(worst, std::abs(e));
  }
  return worst;
}

}  // namespace field

// Steering by shooting: from random configurations to random ones nearby, every coordinate
// reached to 1e-10 along a path integrated from its inputs (admissible by construction).
TEST(FieldPlanning, ShootingEndsExactlyAtTheGoal) {
  const auto towing = std::make_shared<Articulated>(Tractor::Unicycle,
                                                    std::vector<Link>{{0.3, 0.8}, {0.2, 0.7}});
  const auto model = field::imitation(towing);
  std::mt19937 rng(test::seed() + 16);
  std::uniform_real_distribution<double> offset(-1.0, 1.0), angle(-0.3, 0.3);
  int converged = 0;
  const int trials = 20;
  for (int trial = 0; trial < trials; ++trial) {
    Vec from = Vec::Zero(5), goal(5);
    from[2] = 3.0 * offset(rng);
    from[3] = angle(rng);
    from[4] = angle(rng);
    goal << from[0] + 1.5 * std::cos(from[2]) + 0.3 * offset(rng),
        from[1] + 1.5 * std::sin(from[2]) + 0.3 * offset(rng), from[2] + 0.5 * offset(rng),
        angle(rng), angle(rng);
    const std::vector<InputSegment> segs =
        planning::shoot(*model, from, goal, model->angleCoordinates(), 6, 10, 0.04);
    if (segs.empty()) continue;
    ++converged;
    ASSERT_EQ(segs.size(), 6u);
    const Path path = integrateInputs(*model, from, segs, 0.04);
    EXPECT_EQ(path.cells(), 60);
    EXPECT_LT(field::endError(*model, path.back(), goal), 1e-9) << "trial " << trial;
    EXPECT_LT(maxNonholonomicDeviation(*towing, path), 1e-9) << "trial " << trial;
  }
  EXPECT_GE(converged, trials * 9 / 10);
}

// Through a gap in a wall, with every coordinate of the goal imposed (the hitch angles too,
// exactly rather than within kGoalHitchTolerance); deterministic; forward only when asked.
TEST(FieldPlanning, TwoTrailersThroughAGapEveryCoordinateExact) {
  const auto towing = std::make_shared<Articulated>(Tractor::Unicycle,
                                                    std::vector<Link>{{0.3, 0.8}, {0.2, 0.7}});
  const auto model = field::imitation(towing);
  ASSERT_EQ(planningKind(*model), PlanningKind::None);
  const std::vector<Body> bodies = defaultBodies(*towing);
  planning::PlanningWorld world;
  world.polygons = {{{2.4, -3.0}, {2.6, -3.0}, {2.6, 0.0}, {2.4, 0.0}},
                    {{2.4, 2.0}, {2.6, 2.0}, {2.6, 5.0}, {2.4, 5.0}}};
  world.bounds = Eigen::Vector4d(-3.0, -3.0, 9.0, 5.0);
  Vec start(5), goal(5);
  start << 0.0, -1.0, 0.0, 0.2, -0.1;
  goal << 6.0, 2.5, 0.3, -0.2, 0.1;
  planning::PlannerSettings settings;
  settings.time_limit = 120.0;
  settings.iterations = 100000;
  const planning::PlanResult a = planning::plan(*model, bodies, world, start, goal, settings);
  ASSERT_EQ(a.status, planning::PlanStatus::Planned) << a.message;
  EXPECT_LT(field::endError(*model, a.path.back(), goal), 1e-6) << a.message;
  EXPECT_LT((a.path.sample(0) - start).norm(), 1e-15);
  check::World truth;
  truth.polygons.assign(world.polygons.begin(), world.polygons.end());
  const check::Robot robot = check::describe(*towing, bodies);
  const check::CheckReport report = check::checkPath(robot, truth, a.path, a.path);
  EXPECT_TRUE(report.passed()) << summary(report);
  EXPECT_TRUE(report.hitch.passed);
  const planning::PlanResult b = planning::plan(*model, bodies, world, start, goal, settings);
  ASSERT_EQ(b.status, planning::PlanStatus::Planned) << b.message;
  EXPECT_EQ(a.path.samples(), b.path.samples());

  settings.reverse = false;
  const planning::PlanResult forward = planning::plan(*model, bodies, world, start, goal, settings);
  ASSERT_EQ(forward.status, planning::PlanStatus::Planned) << forward.message;
  EXPECT_EQ(forward.motion.reversed_length, 0.0) << forward.message;
  EXPECT_LT(field::endError(*model, forward.path.back(), goal), 1e-6);
  EXPECT_TRUE(check::checkPath(robot, truth, forward.path, forward.path).passed());
}

// A goal no motion can reach (inside a closed pen) ends no_path on the work budget, and a goal
// whose trailer collides is refused before any search.
TEST(FieldPlanning, SaysNoPathAndGoalInvalid) {
  const auto towing = std::make_shared<Articulated>(Tractor::Unicycle, std::vector<Link>{{0.65, 0.9}});
  const auto model = field::imitation(towing);
  const std::vector<Body> bodies = defaultBodies(*towing);
  planning::PlanningWorld world;
  world.polygons = {{{3.0, -1.5}, {6.0, -1.5}, {6.0, -1.3}, {3.0, -1.3}},
                    {{3.0, 1.3}, {6.0, 1.3}, {6.0, 1.5}, {3.0, 1.5}},
                    {{3.0, -1.3}, {3.2, -1.3}, {3.2, 1.3}, {3.0, 1.3}},
                    {{5.8, -1.3}, {6.0, -1.3}, {6.0, 1.3}, {5.8, 1.3}}};
  world.bounds = Eigen::Vector4d(-2.0, -3.0, 8.0, 3.0);
  Vec start = Vec::Zero(4), goal(4);
  goal << 5.3, 0.0, 0.0, 0.0;
  planning::PlannerSettings settings;
  settings.time_limit = 60.0;
  settings.iterations = 4000;
  const planning::PlanResult enclosed = planning::plan(*model, bodies, world, start, goal, settings);
  EXPECT_EQ(enclosed.status, planning::PlanStatus::NoPath) << enclosed.message;
  EXPECT_NE(enclosed.message.find("work budget"), std::string::npos) << enclosed.message;
  goal << 4.2, 0.0, 0.0, 0.0;  // the trailer across the pen's wall
  const planning::PlanResult invalid = planning::plan(*model, bodies, world, start, goal, settings);
  EXPECT_EQ(invalid.status, planning::PlanStatus::GoalInvalid) << invalid.message;
}

// Backing a trailer into a bay (the paper's Fig. 6 manoeuvre, planned): the goal tree grown
// backwards from the goal and an exact shot end the route on the goal itself, the hitch angle
// included (the Reeds-Shepp shots alone meet it within kGoalHitchTolerance); the trailer
// enters the bay backwards.
TEST(ArticulatedPlanning, ATrailerBacksIntoABayEndingExactlyOnTheGoal) {
  io::Scenario s = io::parseScenario(R"(
robot: {model: trailer, l_r: 0.65, l_t: 0.90}
obstacles:
  polygons:
    - [[-6, 0], [6, 0], [6, 0.2], [-6, 0.2]]
    - [[-1.0, -2.6], [-0.8, -2.6], [-0.8, 0], [-1.0, 0]]
    - [[0.8, -2.6], [1.0, -2.6], [1.0, 0], [0.8, 0]]
    - [[-6, -8.2], [6, -8.2], [6, -8], [-6, -8]]
    - [[-6.2, -8], [-6, -8], [-6, 0], [-6.2, 0]]
    - [[6, -8], [6.2, -8], [6.2, 0], [6, 0]]
path:
  start: [-3.0, -5.0, 0.0, 0.0]
  goal: [0.0, -2.45, -1.5707963267948966, 0.0]
  planner: {iterations: 200000, time_limit: 600}
)");
  const planning::PlanResult plan = app::planScenario(s);
  ASSERT_EQ(plan.status, planning::PlanStatus::Planned) << plan.message;
  EXPECT_NE(plan.message.find("an exact shot"), std::string::npos) << plan.message;
  EXPECT_LT(field::endError(*s.model, plan.path.back(), *s.goal), 1e-9) << plan.message;
  // The last metre is driven backwards: the trailer goes into the bay first.
  const Path& path = plan.path;
  const int last = path.cells() - 1;
  const Vec a = path.sample(last - 25), b = path.sample(last);
  EXPECT_LT((b.head<2>() - a.head<2>()).dot(Vec2(std::cos(b[2]), std::sin(b[2]))), -0.5);
  const check::CheckReport report =
      check::checkPath(check::describe(*s.model, s.bodies), checkWorld(s), path, path);
  EXPECT_TRUE(report.passed()) << summary(report);
}

}  // namespace
}  // namespace pathdeform
