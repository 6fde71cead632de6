// The independent checker (issue 6): its exact geometry against brute-force oracles, its poses
// against the models' own frames, and every check on paths built to pass or to fail it.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "pathdeform/check/checker.hpp"
#include "pathdeform/check/geometry.hpp"
#include "pathdeform/path.hpp"

namespace pathdeform::check {
namespace {

unsigned seed() {
  const char* env = std::getenv("PATHDEFORM_TEST_SEED");
  return env ? static_cast<unsigned>(std::stoul(env)) : 20041201u;
}

Polygon2 box(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

// A random star-shaped simple polygon around c: vertices at increasing angles, random radii.
Polygon2 randomStar(std::mt19937& rng, const Vec2& c, double r0, double r1, int m) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Polygon2 p;
  for (int i = 0; i < m; ++i) {
    const double a = 2.0 * M_PI * (i + 0.1 + 0.8 * u(rng)) / m;
    const double r = r0 + (r1 - r0) * u(rng);
    p.emplace_back(c.x() + r * std::cos(a), c.y() + r * std::sin(a));
  }
  return p;
}

// Brute force: the boundary sampled every `step`.
std::vector<Vec2> densely(const Polygon2& p, double step) {
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 a = p[i], b = p[(i + 1) % p.size()];
    const int m = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    for (int k = 0; k < m; ++k) out.push_back(a + (b - a) * (double(k) / m));
  }
  return out;
}

TEST(CheckGeometry, SegmentIntersectionCases) {
  const Vec2 o(0, 0), x(1, 0), y(0, 1), xy(1, 1);
  EXPECT_TRUE(segmentsIntersect(o, xy, x, y));                        // crossing
  EXPECT_TRUE(segmentsIntersect(o, x, Vec2(0.5, 0), Vec2(0.5, 1)));   // T: end on segment
  EXPECT_TRUE(segmentsIntersect(o, x, x, xy));                        // shared end point
  EXPECT_TRUE(segmentsIntersect(o, x, Vec2(0.5, 0), Vec2(2, 0)));     // collinear overlap
  EXPECT_FALSE(segmentsIntersect(o, x, Vec2(1.5, 0), Vec2(2, 0)));    // collinear, apart
  EXPECT_FALSE(segmentsIntersect(o, x, Vec2(0, 0.1), Vec2(1, 0.1)));  // parallel
  EXPECT_FALSE(segmentsIntersect(o, x, Vec2(0.5, 0.01), Vec2(0.5, 1)));
  EXPECT_NEAR(segmentSegmentDistance(o, x, Vec2(0.5, 0.25), Vec2(0.5, 1)), 0.25, 1e-15);
  EXPECT_NEAR(pointSegmentDistance(Vec2(2, 1), o, x), std::sqrt(2.0), 1e-15);
}

TEST(CheckGeometry, ContainmentOfNonConvexPolygons) {
  // An L: the notch (1.5, 1.5) is outside, the arms are inside, edges and vertices count.
  const Polygon2 L = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  EXPECT_TRUE(pointInOrOnPolygon(L, Vec2(0.5, 1.5)));
  EXPECT_TRUE(pointInOrOnPolygon(L, Vec2(1.5, 0.5)));
  EXPECT_FALSE(pointInOrOnPolygon(L, Vec2(1.5, 1.5)));
  EXPECT_TRUE(pointInOrOnPolygon(L, Vec2(1.5, 1.0)));  // on an edge
  EXPECT_TRUE(pointInOrOnPolygon(L, Vec2(1.0, 1.0)));  // on the reflex vertex
  EXPECT_TRUE(pointInOrOnPolygon(L, Vec2(2.0, 0.0)));  // on a vertex
  EXPECT_FALSE(pointInOrOnPolygon(L, Vec2(-1e-12, 1.0)));
  // Clockwise works the same.
  const Polygon2 Lcw(L.rbegin(), L.rend());
  EXPECT_FALSE(pointInOrOnPolygon(Lcw, Vec2(1.5, 1.5)));
  EXPECT_TRUE(pointInOrOnPolygon(Lcw, Vec2(0.5, 1.5)));
  // A box in the notch does not touch the L; one crossing the reflex corner does; one inside
  // an arm touches through containment only.
  EXPECT_FALSE(polygonsIntersect(L, box(1.2, 1.2, 1.8, 1.8)));
  EXPECT_NEAR(polygonDistance(L, box(1.2, 1.2, 1.8, 1.8)), 0.2, 1e-15);
  EXPECT_TRUE(polygonsIntersect(L, box(0.9, 0.9, 1.1, 1.1)));
  EXPECT_TRUE(polygonsIntersect(L, box(0.2, 0.2, 0.4, 0.4)));
  EXPECT_TRUE(polygonsIntersect(box(0.2, 0.2, 0.4, 0.4), L));
  EXPECT_TRUE(polygonsIntersect(L, box(2.0, 0.0, 3.0, 1.0)));  // touching along an edge
  EXPECT_TRUE(isSimplePolygon(L));
  EXPECT_FALSE(isSimplePolygon({{0, 0}, {1, 1}, {1, 0}, {0, 1}}));  // bow tie
  EXPECT_FALSE(isSimplePolygon({{0, 0}, {1, 0}, {2, 0}}));          // no area
}

// Random star polygons against the dense-boundary oracle: the exact distance is never larger
// than the sampled one and within the sampling error of it; containment agrees with the
// winding of the dense boundary.
TEST(CheckGeometry, DistancesAgreeWithBruteForce) {
  const unsigned s = seed();
  std::mt19937 rng(s);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  const double step = 1e-3;
  for (int trial = 0; trial < 200; ++trial) {
    const Polygon2 a = randomStar(rng, Vec2(u(rng), u(rng)), 0.2, 1.0, 3 + trial % 9);
    const Polygon2 b = randomStar(rng, Vec2(u(rng), u(rng)), 0.2, 1.0, 3 + trial % 7);
    ASSERT_TRUE(isSimplePolygon(a)) << "seed " << s << " trial " << trial;
    const std::vector<Vec2> da = densely(a, step), db = densely(b, step);
    double brute = std::numeric_limits<double>::infinity();
    for (const Vec2& p : da)
      for (std::size_t i = 0; i < b.size(); ++i)
        brute = std::min(brute, pointSegmentDistance(p, b[i], b[(i + 1) % b.size()]));
    const double exact = polygonDistance(a, b);
    if (polygonsIntersect(a, b)) {
      EXPECT_EQ(exact, 0.0);
      // Intersecting: boundaries cross (brute ~ 0) or one contains the other.
      const bool contained = pointInOrOnPolygon(b, a.front()) || pointInOrOnPolygon(a, b.front());
      EXPECT_TRUE(brute < 2 * step || contained) << "seed " << s << " trial " << trial;
    } else {
      EXPECT_LE(exact, brute + 1e-12) << "seed " << s << " trial " << trial;
      EXPECT_GE(exact, brute - step) << "seed " << s << " trial " << trial;
    }
    const Vec2 p(u(rng), u(rng));
    double pd = std::numeric_limits<double>::infinity();
    for (const Vec2& v : da) pd = std::min(pd, (v - p).norm());
    if (pointInOrOnPolygon(a, p))
      EXPECT_EQ(pointPolygonDistance(a, p), 0.0);
    else
      EXPECT_NEAR(pointPolygonDistance(a, p), pd, step) << "seed " << s << " trial " << trial;
  }
}

// Outlines prepared once give the same answers as the one-shot functions, either orientation.
TEST(CheckGeometry, PreparedOutlinesAgreeWithTheOneShotFunctions) {
  std::mt19937 rng(seed() + 3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 300; ++trial) {
    Polygon2 a = randomStar(rng, Vec2(u(rng), u(rng)), 0.2, 1.0, 3 + trial % 9);
    const Polygon2 b = randomStar(rng, Vec2(u(rng), u(rng)), 0.2, 1.0, 3 + trial % 5);
    if (trial % 2) std::reverse(a.begin(), a.end());
    const Outline A(a), B(b);
    const double d = A.distance(B);
    EXPECT_EQ(d, B.distance(A)) << "trial " << trial;
    EXPECT_EQ(d, polygonDistance(a, b)) << "trial " << trial;
    EXPECT_EQ(d == 0.0, polygonsIntersect(a, b)) << "trial " << trial;
    const Vec2 p(u(rng), u(rng));
    EXPECT_NEAR(A.distance(p), pointPolygonDistance(a, p), 1e-15) << "trial " << trial;
    EXPECT_EQ(A.distance(p) == 0.0, pointInOrOnPolygon(a, p)) << "trial " << trial;
  }
  // Touching along an edge, at a vertex, and one inside the other: distance 0.
  const Outline unit(box(0, 0, 1, 1));
  EXPECT_EQ(unit.distance(Outline(box(1, 0, 2, 1))), 0.0);
  EXPECT_EQ(unit.distance(Outline(box(1, 1, 2, 2))), 0.0);
  EXPECT_EQ(unit.distance(Outline(box(0.4, 0.4, 0.6, 0.6))), 0.0);
  EXPECT_EQ(Outline(box(0.4, 0.4, 0.6, 0.6)).distance(unit), 0.0);
  EXPECT_NEAR(unit.distance(Outline(box(1.5, 2, 3, 3))), std::hypot(0.5, 1.0), 1e-15);
}

// Why an outline is refused, with the edges named; random vertex sets agree with a brute-force
// test of every pair of non-adjacent edges.
TEST(CheckGeometry, PolygonProblemsNameTheirCause) {
  EXPECT_EQ(polygonProblem({{0, 0}, {1, 0}, {1, 1}, {0, 1}}), "");
  EXPECT_EQ(polygonProblem({{0, 0}, {1, 0}}), "fewer than 3 vertices");
  EXPECT_EQ(polygonProblem({{0, 0}, {1, 0}, {1, 0}, {0, 1}}), "vertex 2 repeats vertex 1");
  EXPECT_EQ(polygonProblem({{0, 0}, {1, 0}, {2, 0}}), "zero area");
  EXPECT_EQ(polygonProblem({{0, 0}, {2, 2}, {2, 0}, {0, 1}}),
            "not a simple polygon (edges 0 and 2 cross)");
  EXPECT_EQ(polygonProblem({{0, 0}, {2, 0}, {1, 0}, {1, 1}}),
            "not a simple polygon (edges 0 and 1 overlap)");
  std::mt19937 rng(seed() + 4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int simple = 0;
  for (int trial = 0; trial < 500; ++trial) {
    Polygon2 p(static_cast<std::size_t>(4 + trial % 5));
    for (Vec2& v : p) v = Vec2(u(rng), u(rng));
    bool crossing = false;
    const std::size_t m = p.size();
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t j = i + 2; j < m; ++j)
        if (!(i == 0 && j == m - 1) &&
            segmentSegmentDistance(p[i], p[(i + 1) % m], p[j], p[(j + 1) % m]) == 0.0)
          crossing = true;
    EXPECT_EQ(isSimplePolygon(p), !crossing) << "trial " << trial << ": " << polygonProblem(p);
    simple += !crossing;
  }
  EXPECT_GT(simple, 50);  // both kinds were drawn
  EXPECT_LT(simple, 450);
}

// The checker's own poses match the models' frames (which it never calls itself).
TEST(Checker, PosesMatchTheModelsFrames) {
  std::mt19937 rng(seed() + 1);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const Unicycle uni;
  const Trailer trailer(0.55, 1.05, 1.1);
  const Car car(0.35, 0.4);
  const Polygon robot_box = {{-0.4, -0.3}, {0.4, -0.3}, {0.4, 0.3}, {-0.4, 0.3}};
  const Polygon trailer_box = {{-1.3, -0.35}, {-0.2, -0.35}, {-0.2, 0.35}, {-1.3, 0.35}};
  for (const KinematicModel* m : std::vector<const KinematicModel*>{&uni, &trailer, &car}) {
    std::vector<Body> bodies = {Body(0, robot_box)};
    if (m == &trailer) bodies.emplace_back(1, trailer_box);
    const Robot robot = describe(*m, bodies);
    EXPECT_EQ(to_string(robot.kind), m->name());
    for (int trial = 0; trial < 50; ++trial) {
      Vec q(m->n());
      for (int i = 0; i < m->n(); ++i) q[i] = u(rng);
      const std::vector<Polygon2> placed = placeFootprints(robot, q);
      ASSERT_EQ(placed.size(), bodies.size());
      FrameJacobian J(3, m->n());
      for (std::size_t b = 0; b < bodies.size(); ++b) {
        const Pose2 X = m->framePose(bodies[b].frame, q, J);
        for (std::size_t v = 0; v < bodies[b].polygon.size(); ++v)
          EXPECT_LT((placed[b][v] - X.apply(bodies[b].polygon[v])).norm(), 1e-12);
      }
    }
  }
  const Trailer t2;
  EXPECT_DOUBLE_EQ(describe(t2, {}).l_r, 0.65);
  EXPECT_DOUBLE_EQ(describe(car, {}).max_steering, 0.4);
  const FieldModel field("custom", 3, 2, [](const Vec& q) {
    Mat B(3, 3);
    B << std::cos(q[2]), 0, -std::sin(q[2]), std::sin(q[2]), 0, std::cos(q[2]), 0, 1, 0;
    return B;
  });
  EXPECT_THROW(describe(field, {}), std::invalid_argument);
  EXPECT_THROW(describe(uni, {Body(1, robot_box)}), std::invalid_argument);
}

Robot unicycleRobot() {
  Robot r;
  r.footprints = {{0, box(-0.4, -0.3, 0.4, 0.3)}};
  return r;
}

Path straight(const KinematicModel& m, double length, double step = 0.04) {
  return integrateInputs(m, Vec::Zero(m.n()), {{Vec2(1.0, 0.0), length}}, step);
}

TEST(Checker, CollisionsAndClearanceOnAStraightPath) {
  const Unicycle m;
  const Robot robot = unicycleRobot();
  const Path path = straight(m, 6.0);
  World world;
  world.polygons = {box(2.0, 0.8, 2.5, 1.2)};  // 0.5 m beside the body's side
  CheckReport r = checkPath(robot, world, path, path);
  EXPECT_TRUE(r.passed()) << r.violations.front();
  EXPECT_NEAR(r.min_clearance, 0.5, 1e-12);
  // 4 cm cells, 1.1 x 4 cm of motion each: 5 checks per cell to stay within 1 cm.
  EXPECT_EQ(r.samples_checked, path.cells() * 5 + 1);
  EXPECT_TRUE(r.violations.empty());

  world.polygons.push_back(box(3.0, 0.25, 3.2, 0.5));  // overlaps the body's side
  r = checkPath(robot, world, path, path);
  EXPECT_FALSE(r.collision_free);
  EXPECT_TRUE(r.invariantsHold());
  EXPECT_EQ(r.min_clearance, 0.0);
  EXPECT_NEAR(r.first_collision, 2.6, 0.011);  // the nose reaches x = 3.0 at s = 2.6
  ASSERT_EQ(r.violations.size(), 1u);
  EXPECT_NE(r.violations[0].find("collision: body 0 (robot) touches polygon 1"),
            std::string::npos)
      << r.violations[0];

  World points;
  points.points = {Vec2(4.0, 0.3)};  // exactly on the body's side: touching is a collision
  r = checkPath(robot, points, path, path);
  EXPECT_FALSE(r.collision_free);
  points.points = {Vec2(4.0, 0.31)};
  r = checkPath(robot, points, path, path);
  EXPECT_TRUE(r.collision_free);
  EXPECT_NEAR(r.min_clearance, 0.01, 1e-12);
}

// The cells far from every obstacle are not tested one by one (their footprints, grown by the
// cell's motion, stay farther than the cap from the world's box): the clearance, the first
// collision and the count of checked samples are those of testing them all, which an
// infinite cap still does. Random paths of a two-trailer robot, seeded.
TEST(Checker, CellsFarFromTheWorldCountAsCheckedWithTheSameAnswer) {
  const Articulated m(Articulated::Tractor::Unicycle, {{0.6, 0.9, 1.2}, {0.3, 0.8, 1.2}});
  Robot robot;
  robot.kind = ModelKind::Unicycle;
  robot.trailers = {{0.6, 0.9, 1.2}, {0.3, 0.8, 1.2}};
  robot.footprints = {{0, box(-0.3, -0.25, 0.3, 0.25)},
                      {1, box(-1.1, -0.3, -0.2, 0.3)},
                      {2, box(-1.0, -0.3, -0.2, 0.3)}};
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> turn(-0.4, 0.4), where(-1.0, 8.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<InputSegment> segs;
    for (int k = 0; k < 4; ++k) segs.push_back({Vec2(1.0, turn(rng)), 2.0});
    const Path path = integrateInputs(m, Vec::Zero(m.n()), segs, 0.04);
    World world;
    const Vec2 p(where(rng), 0.5 * where(rng));
    world.points = {p};
    world.polygons = {box(p.x() + 0.2, p.y(), p.x() + 0.5, p.y() + 0.3)};
    for (double cap : {0.3, 1.0}) {
      SCOPED_TRACE("trial " + std::to_string(trial) + ", cap " + std::to_string(cap));
      const double culled = pathClearance(robot, world, path, 4, cap);
      const double all = pathClearance(robot, world, path, 4,
                                       std::numeric_limits<double>::infinity());
      EXPECT_EQ(culled, std::min(all, cap));
    }
  }
}

// A body inside a large obstacle polygon, far from its boundary, still collides (a checker
// that looked only at boundary points would miss it).
TEST(Checker, BodyInsideALargePolygonCollides) {
  const Unicycle m;
  const Path path = straight(m, 2.0);
  World world;
  world.polygons = {box(-5, -5, 5, 5)};
  const CheckReport r = checkPath(unicycleRobot(), world, path, path);
  EXPECT_FALSE(r.collision_free);
  EXPECT_EQ(r.colliding_samples, r.samples_checked);
}

// Four times finer sampling sees what the samples alone miss: on a coarse turn on the spot,
// a corner sweeps a point that no sample footprint contains.
TEST(Checker, FinerSamplingCatchesCollisionsBetweenSamples) {
  const Unicycle m;
  const Path path = integrateInputs(m, Vec::Zero(3), {{Vec2(0.0, 1.0), M_PI / 2}}, M_PI / 4);
  ASSERT_EQ(path.cells(), 2);
  const double r = std::hypot(0.4, 0.3);
  // The corner (0.4, 0.3) at heading theta is at radius r, angle atan2(0.3, 0.4) + theta.
  const double a = std::atan2(0.3, 0.4) + M_PI / 8;
  World world;
  world.points = {Vec2((r - 0.002) * std::cos(a), (r - 0.002) * std::sin(a))};
  CheckSettings coarse;
  coarse.refine = 1;
  coarse.max_motion = 10.0;  // no subdivision by motion
  EXPECT_TRUE(checkPath(unicycleRobot(), world, path, path, coarse).collision_free);
  EXPECT_FALSE(checkPath(unicycleRobot(), world, path, path).collision_free);
}

// Samples 2 m apart on either side of a 40 cm box (the README tutorial with path.step 2.0):
// no sample footprint touches it, but the motion between them does. The checker bounds the
// motion between two checks (1 cm), whatever `refine` says.
TEST(Checker, TheMotionBetweenSamplesIsChecked) {
  const Unicycle m;
  const Path path = integrateInputs(m, Vec::Zero(3), {{Vec2(1.0, 0.0), 6.0}}, 2.0);
  ASSERT_EQ(path.cells(), 3);
  World world;
  world.polygons = {box(2.8, -0.1, 3.2, 0.4)};
  CheckSettings one;
  one.refine = 1;
  const CheckReport r = checkPath(unicycleRobot(), world, path, path, one);
  EXPECT_FALSE(r.collision_free);
  EXPECT_GE(r.samples_checked, 600);  // 6 m of motion, 1 cm apart
  ASSERT_FALSE(r.violations.empty());
  EXPECT_NE(r.violations.front().find("collision"), std::string::npos);
  // A cell moving a kilometre cannot be checked 1 cm apart within the budget: a violation.
  CheckSettings budget;
  budget.max_checks_per_cell = 1000;
  const Path far = integrateInputs(m, Vec::Zero(3), {{Vec2(1.0, 0.0), 1000.0}}, 500.0);
  const CheckReport f = checkPath(unicycleRobot(), World{}, far, far, budget);
  EXPECT_FALSE(f.collision_free);
  ASSERT_FALSE(f.violations.empty());
  EXPECT_NE(f.violations.front().find("too far to check"), std::string::npos);
}

TEST(Checker, TrailerBodyIsPlacedBehindTheHitch) {
  const Trailer m(0.65, 0.90);
  Robot robot = describe(m, {Body(0, {{-0.4, -0.3}, {0.4, -0.3}, {0.4, 0.3}, {-0.4, 0.3}}),
                             Body(1, {{-1.3, -0.35}, {-0.2, -0.35}, {-0.2, 0.35}, {-1.3, 0.35}})});
  Path path = straight(m, 3.0);
  World world;
  // Robot centre at x in [0, 3]; the trailer spans x - 0.65 - [0.2, 1.3] behind it.
  world.points = {Vec2(-1.0, 0.32)};
  const CheckReport r = checkPath(robot, world, path, path);
  EXPECT_FALSE(r.collision_free);
  EXPECT_NE(r.violations[0].find("body 1 (trailer)"), std::string::npos) << r.violations[0];
  EXPECT_EQ(r.first_collision, 0.0);
  // The trailer spans x - 1.95 .. x - 0.85: the point is inside it while x <= 0.95.
  EXPECT_NEAR(r.colliding_samples * path.step() / 5, 0.95, 0.02);  // 5 checks per cell
}

TEST(Checker, EndpointsFiniteAndBounds) {
  const Car m(0.33, 0.42);
  Robot robot = describe(m, {Body(0, {{-0.125, -0.155}, {0.455, -0.155}, {0.455, 0.155},
                                      {-0.125, 0.155}})});
  const Path initial = integrateInputs(
      m, Vec::Zero(4), {{Vec2(1.0, 0.3), 1.0}, {Vec2(1.0, 0.0), 1.0}, {Vec2(1.0, -0.3), 1.0}},
      0.04);
  const World none;
  CheckReport r = checkPath(robot, none, initial, initial);
  EXPECT_TRUE(r.passed());
  EXPECT_NEAR(r.steering.value, 0.3, 1e-9);
  EXPECT_LT(r.deviation.value, 1e-3);  // admissible by construction
  EXPECT_EQ(r.min_clearance, CheckSettings{}.clearance_cap);

  Path moved = initial;
  moved.samples()(1, moved.cells()) += 2e-9;
  r = checkPath(robot, none, moved, initial);
  EXPECT_FALSE(r.endpoints.passed);
  EXPECT_NEAR(r.endpoints.value, 2e-9, 1e-15);
  moved.samples()(1, moved.cells()) -= 2e-9 - 5e-10;
  EXPECT_TRUE(checkPath(robot, none, moved, initial).endpoints.passed);

  Path steer = initial;
  steer.samples()(3, 30) = 0.43;
  r = checkPath(robot, none, steer, initial);
  EXPECT_FALSE(r.steering.passed);
  EXPECT_TRUE(r.hitch.passed);
  EXPECT_FALSE(r.violations.empty());

  Path bad = initial;
  bad.samples()(0, 5) = std::nan("");
  r = checkPath(robot, none, bad, initial);
  EXPECT_FALSE(r.finite);
  EXPECT_FALSE(r.passed());
  EXPECT_THROW(checkPath(unicycleRobot(), none, initial, initial), std::invalid_argument);

  const Trailer t(0.65, 0.9, 1.0);
  const Robot tr = describe(t, {});
  Path jack = straight(t, 2.0);
  jack.samples()(3, 10) = -1.01;
  r = checkPath(tr, none, jack, straight(t, 2.0));
  EXPECT_FALSE(r.hitch.passed);
  EXPECT_NEAR(r.hitch.value, 1.01, 1e-12);
}

// Admissible paths of every model have (almost) no axle slip; a sideways bump has a lot.
TEST(Checker, NonholonomicDeviation) {
  const Unicycle uni;
  const Trailer trailer;
  const Car car;
  const std::vector<InputSegment> segs = {
      {Vec2(1.0, 0.4), 2.0}, {Vec2(-1.0, -0.3), 1.5}, {Vec2(0.0, 1.0), 1.0}};
  const std::vector<InputSegment> car_segs = {
      {Vec2(1.0, 0.3), 1.0}, {Vec2(1.0, 0.0), 1.5}, {Vec2(-1.0, -0.3), 2.0}};
  for (const KinematicModel* m : std::vector<const KinematicModel*>{&uni, &trailer, &car}) {
    const Robot robot = describe(*m, {});
    const Path p = integrateInputs(*m, Vec::Zero(m->n()), m == &car ? car_segs : segs, 0.04);
    EXPECT_LT(maxAxleSlip(robot, p.samples(), p.step()), 2e-3) << m->name();
    Path bumped = p;
    for (int j = 1; j < p.cells(); ++j)
      bumped.samples()(1, j) += 0.1 * std::exp(-std::pow((p.s(j) - 1.0) / 0.3, 2));
    EXPECT_GT(maxAxleSlip(robot, bumped.samples(), bumped.step()), 0.1) << m->name();
    const CheckReport r = checkPath(robot, World{}, bumped, p);
    EXPECT_FALSE(r.deviation.passed);
    EXPECT_TRUE(r.endpoints.passed);
  }
}

TEST(Checker, TrajectoryInTime) {
  const Unicycle m;
  const Path p = straight(m, 3.0, 0.01);
  std::vector<double> t;
  for (int j = 0; j < p.sampleCount(); ++j) t.push_back(0.02 * j);  // 0.5 m/s
  World world;
  world.polygons = {box(2.0, -0.1, 2.2, 0.1)};
  CheckReport r = checkTrajectory(unicycleRobot(), world, p.samples(), t, p.front(), 0.5);
  EXPECT_FALSE(r.collision_free);
  EXPECT_NEAR(r.first_collision, 0.02 * 160, 0.02);  // nose at x = 2.0 when x = 1.6
  EXPECT_TRUE(r.invariantsHold());
  EXPECT_LT(r.deviation.value, 1e-9);
  r = checkTrajectory(unicycleRobot(), World{}, p.samples(), t, Vec::Ones(3), 0.5);
  EXPECT_FALSE(r.endpoints.passed);
  t.pop_back();
  EXPECT_THROW(checkTrajectory(unicycleRobot(), world, p.samples(), t, p.front(), 0.5),
               std::invalid_argument);
}

}  // namespace
}  // namespace pathdeform::check
