// The deformation iteration: E_i and eta_1 against finite differences of the discrete forward
// map, fixed endpoints, the boundary residual, the paper's direction against the KKT solution,
// typed statuses, and collision-free results re-checked independently.

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <algorithm>
#include <cstdio>
#include <limits>

#include "pathdeform/models.hpp"
#include "test_support.hpp"

namespace pathdeform {
namespace {

Path bumpedPath(const KinematicModel& model, double bump) {
  Path path =
      integrateInputs(model, Vec::Zero(model.n()),
                      {{Vec2(1.0, 0.0), 3.0}, {Vec2(1.0, 0.4), 2.0}, {Vec2(1.0, -0.2), 3.0}}, 0.04);
  for (int j = 1; j < path.cells(); ++j)  // a non-admissible bump: u_perp != 0
    path.samples()(1, j) += bump * std::sin(M_PI * path.s(j) / path.length());
  return path;
}

// E_i(S) and eta_1(S) are the derivatives of the discrete end configuration with respect to
// the input perturbations e_i and -alpha u_perp (spec §8: the propagators are the exact
// linearisation of q_{j+1} = q_j + h B(qbar_j) u_{j+1/2}).
TEST(Deformer, ResponsesMatchFiniteDifferencesOfTheForwardMap) {
  const Trailer model(0.5, 1.0);
  DeformationSettings settings;
  settings.fourier_order = 2;
  Deformer deformer(model, test::hilareBodies(), settings);
  Path path = bumpedPath(model, 0.05);
  const Path before = path;
  const ObstaclePoints obstacles({Vec2(4.0, 0.5)});
  deformer.prepare(path);
  deformer.iterate(path, obstacles);
  const auto in = deformer.internals();

  Mat u;
  recoverInputs(model, before, u);
  const double h = before.step(), S = before.length(), eps = 1e-6;
  const FourierBasis basis(2, 2);
  auto endpoint = [&](const Mat& cells) {
    return Vec(test::integrateCells(model, before.front(), cells, h).col(before.cells()));
  };
  for (int i = 0; i < basis.size(); ++i) {
    Mat up = u, um = u;
    for (int j = 0; j < u.cols(); ++j) {
      const double e = basis.value(i, (j + 0.5) * h, S);
      up(basis.component(i), j) += eps * e;
      um(basis.component(i), j) -= eps * e;
    }
    const Vec fd = (endpoint(up) - endpoint(um)) / (2 * eps);
    EXPECT_LT((in.L.col(i) - fd).norm(), 1e-6 * (1 + fd.norm())) << "E_" << i + 1 << "(S)";
  }
  Mat up = u, um = u;
  up.bottomRows(2) -= eps * settings.alpha * u.bottomRows(2);
  um.bottomRows(2) += eps * settings.alpha * u.bottomRows(2);
  const Vec fd = (endpoint(up) - endpoint(um)) / (2 * eps);
  EXPECT_GT(fd.norm(), 1e-4);
  EXPECT_LT((in.eta1_end - fd).norm(), 1e-6 * (1 + fd.norm())) << "eta_1(S)";
}

// The paper's formula (spec §5.4) is the solution of the KKT system of spec §5.6.
TEST(Deformer, PaperDirectionEqualsKktSolution) {
  for (bool decoupled : {false, true}) {
    const Trailer model(0.5, 1.0);
    DeformationSettings settings;
    settings.fourier_order = 3;
    settings.decoupled_correction = decoupled;
    Deformer deformer(model, test::hilareBodies(), settings);
    Path path = bumpedPath(model, 0.03);
    const ObstaclePoints obstacles(sampleBoundary(test::box(3.8, 0.1, 4.2, 0.5), 0.05));
    deformer.prepare(path);
    for (int it = 0; it < 5; ++it) {
      const IterationReport rep = deformer.iterate(path, obstacles);
      ASSERT_TRUE(rep.updated);
      const auto in = deformer.internals();
      const int p = static_cast<int>(in.lambda.size()), n = static_cast<int>(in.L.rows());
      Mat K = Mat::Zero(p + n, p + n);
      K.topLeftCorner(p, p) = in.G;
      K.topRightCorner(p, n) = in.L.transpose();
      K.bottomLeftCorner(n, p) = in.L;
      Vec rhs(p + n);
      rhs << -in.mu, -in.eta1_end;
      const Vec sol = K.fullPivLu().solve(rhs);
      EXPECT_LT((sol.head(p) - in.lambda).norm(), 1e-7 * (1 + in.lambda.norm()))
          << "iteration " << it;
      EXPECT_LT(rep.boundary_residual, 1e-9);
    }
  }
}

struct RandomCase {
  std::string name;
  std::shared_ptr<KinematicModel> model;
  std::vector<Body> bodies;
  double l_r = 0.0;
};

/// Every built-in model of the registry, at its default parameters with its default bodies
/// (a model added to models.cpp is tested here without touching this file).
std::vector<RandomCase> randomCases() {
  std::vector<RandomCase> cases;
  for (const ModelDescription& d : builtInModels()) {
    std::vector<double> values;
    for (const ModelParameter& p : d.parameters) values.push_back(p.default_value);
    RandomCase c{d.name, d.make(values), d.default_bodies};
    if (d.name == "trailer") c.l_r = modelParameter(*c.model, "l_r");
    cases.push_back(std::move(c));
  }
  return cases;
}

// Random paths with turns (forward), random obstacle boxes on and near them. After every
// iteration the endpoints are unchanged to 1e-9 and the boundary residual is below 1e-9; a
// run that reports collision_free is re-checked by the independent checker 4x finer.
TEST(Deformer, RandomScenariosKeepEndpointsAndAreReallyFree) {
  std::mt19937 rng(test::seed());
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (const RandomCase& c : randomCases()) {
    int successes = 0, runs = 0;
    for (int trial = 0; trial < 12; ++trial) {
      const double w = c.name == "car" ? 0.8 : 0.25;
      std::vector<InputSegment> segs = {{Vec2(1.0, 0.0), 1.5 + uni(rng)},
                                        {Vec2(1.0, (uni(rng) - 0.5) * w), 2.0 + 2 * uni(rng)},
                                        {Vec2(1.0, 0.0), 1.5 + uni(rng)}};
      if (c.name == "car") {  // the car steers through phi: steer, hold, steer back
        const double rate = (uni(rng) - 0.5) * 0.4;
        segs = {{Vec2(1.0, 0.0), 1.5},
                {Vec2(1.0, rate), 1.0},
                {Vec2(1.0, 0.0), 2.0 + uni(rng)},
                {Vec2(1.0, -rate), 1.0},
                {Vec2(1.0, 0.0), 1.5}};
      }
      const Path initial = integrateInputs(*c.model, Vec::Zero(c.model->n()), segs, 0.04);
      // A box of 0.2 - 0.4 m near the middle of the path, offset sideways by up to 0.3 m.
      const Vec mid = initial.at(initial.length() * (0.4 + 0.2 * uni(rng)));
      const double size = 0.2 + 0.2 * uni(rng), off = (uni(rng) - 0.5) * 0.6;
      const Vec2 centre = mid.head<2>() + off * Vec2(-std::sin(mid[2]), std::cos(mid[2]));
      const std::vector<Vec2> pts =
          sampleBoundary(test::box(centre.x() - size / 2, centre.y() - size / 2,
                                   centre.x() + size / 2, centre.y() + size / 2),
                         0.05);
      const ObstaclePoints obstacles(pts);
      DeformationSettings settings;
      settings.max_iterations = 300;
      Deformer deformer(*c.model, c.bodies, settings);
      Path path = initial;
      const auto result =
          deformer.deform(path, obstacles, [&](const IterationReport& r, const Path& p) {
            EXPECT_LT((p.front() - initial.front()).norm(), 1e-9);
            EXPECT_LT((p.back() - initial.back()).norm(), 1e-9);
            EXPECT_LT(r.boundary_residual, 1e-9)
                << c.name << " trial " << trial << " it " << r.iteration;
            EXPECT_TRUE(p.samples().allFinite());
          });
      ++runs;
      if (result.status == Status::CollisionFree) {
        ++successes;
        EXPECT_EQ(test::independentCollisions(c.name, c.l_r, c.bodies, path, pts, 4), 0)
            << c.name << " trial " << trial << " seed " << test::seed();
        Mat u;
        recoverInputs(*c.model, path, u);
        EXPECT_LT(u.bottomRows(c.model->n() - 2).cwiseAbs().maxCoeff(), 0.05);
      }
    }
    EXPECT_GE(successes, runs * 3 / 4) << c.name << ": " << successes << "/" << runs;
  }
}

// Random paths of the three models, with reversals and (unicycle) turns on the spot, and
// random obstacles on and near them, deformed to the end of the run. With prevent_new_cusps
// (the default) no iteration's path has more cusps than the path given (pathMotion), none
// when it had none, and its first and last moving cells keep their directions (no cusp where
// an interval meets the rest of a path). The paper's direction, on the same cases, adds cusps.
TEST(Deformer, NoIterationAddsACusp) {
  std::mt19937 rng(test::seed());
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const auto direction = [](const KinematicModel& model, const Path& p, bool last) {
    FrameJacobian J(3, model.n());
    for (int i = 0; i < p.cells(); ++i) {
      const int j = last ? p.cells() - 1 - i : i;
      const Pose2 a = model.framePose(0, p.sample(j), J),
                  b = model.framePose(0, p.sample(j + 1), J);
      const Vec2 d = b.origin - a.origin;
      if (d.norm() >= 1e-9)
        return d.dot(Vec2(std::cos(a.heading), std::sin(a.heading))) >= 0 ? 1 : -1;
    }
    return 0;
  };
  int paper_created = 0, paper_clean = 0, paper_successes = 0, successes = 0, runs = 0,
      with_cusps = 0;
  for (const RandomCase& c : randomCases()) {
    const KinematicModel& model = *c.model;
    for (int trial = 0; trial < 30; ++trial) {
      // 3-5 pieces: forward and reverse turns, straight runs, turns on the spot (unicycle);
      // the car steers through phi (steer, hold, steer back); the trailer reverses gently.
      std::vector<InputSegment> segs;
      const int pieces = 3 + static_cast<int>(3 * uni(rng));
      for (int k = 0; k < pieces; ++k) {
        const double pick = uni(rng);
        const double u1 = pick < 0.25 ? -1.0 : 1.0;
        if (c.name == "unicycle" && pick > 0.85) {
          segs.push_back({Vec2(0.0, uni(rng) < 0.5 ? -1.0 : 1.0), 0.3 + 1.2 * uni(rng)});
        } else if (c.name == "car") {
          const double phi_rate = (uni(rng) - 0.5) * 0.6;
          segs.push_back({Vec2(u1, phi_rate), 0.5});
          segs.push_back({Vec2(u1, 0.0), 0.5 + uni(rng)});
          segs.push_back({Vec2(u1, -phi_rate), 0.5});
        } else if (c.name == "trailer") {
          segs.push_back({Vec2(u1, (uni(rng) - 0.5) * (u1 < 0 ? 0.2 : 0.5)),
                          u1 < 0 ? 0.5 + uni(rng) : 1.0 + 2.0 * uni(rng)});
        } else {
          segs.push_back({Vec2(u1, (uni(rng) - 0.5) * 1.2), 1.0 + 2.0 * uni(rng)});
        }
      }
      const Path initial = integrateInputs(model, Vec::Zero(model.n()), segs, 0.04);
      // 1-3 obstacles, boxes or laser-like lines, around random points of the path, drawn
      // again while one of the path's ends is not clear of them (it could not move).
      std::vector<Vec2> pts;
      const Deformer probe(model, c.bodies, DeformationSettings{});
      for (int draw = 0; draw < 50; ++draw) {
        pts.clear();
        const int count = 1 + static_cast<int>(3 * uni(rng));
        for (int o = 0; o < count; ++o) {
          const Vec at = initial.at(initial.length() * (0.2 + 0.6 * uni(rng)));
          const double off = (uni(rng) - 0.5) * 0.8, size = 0.1 + 0.3 * uni(rng);
          const Vec2 centre = at.head<2>() + off * Vec2(-std::sin(at[2]), std::cos(at[2]));
          if (uni(rng) < 0.6) {
            for (const Vec2& p :
                 sampleBoundary(test::box(centre.x() - size / 2, centre.y() - size / 2,
                                          centre.x() + size / 2, centre.y() + size / 2),
                                0.05))
              pts.push_back(p);
          } else {
            const double a = M_PI * uni(rng);
            for (int i = 0; i <= 8; ++i)
              pts.push_back(centre + (size * (i / 8.0 - 0.5)) * Vec2(std::cos(a), std::sin(a)));
          }
        }
        const ObstaclePoints drawn(pts);
        if (probe.clearance(initial.front(), drawn) > 0.1 &&
            probe.clearance(initial.back(), drawn) > 0.1)
          break;
      }
      const ObstaclePoints obstacles(pts);
      DeformationSettings settings;
      settings.max_iterations = 200;
      settings.fourier_order = 2 + static_cast<int>(4 * uni(rng));
      const int cusps0 = pathMotion(model, initial).cusps;
      const int first0 = direction(model, initial, false), last0 = direction(model, initial, true);
      with_cusps += cusps0 > 0;
      const std::string what =
          c.name + " trial " + std::to_string(trial) + " seed " + std::to_string(test::seed());
      {
        Deformer deformer(model, c.bodies, settings);
        Path path = initial;
        const auto r =
            deformer.deform(path, obstacles, [&](const IterationReport& rep, const Path& p) {
              const int cusps = pathMotion(model, p).cusps;
              EXPECT_LE(cusps, cusps0) << what << " it " << rep.iteration;
              EXPECT_EQ(direction(model, p, false), first0) << what << " it " << rep.iteration;
              EXPECT_EQ(direction(model, p, true), last0) << what << " it " << rep.iteration;
              EXPECT_LT((p.front() - initial.front()).norm(), 1e-9);
              EXPECT_LT((p.back() - initial.back()).norm(), 1e-9);
            });
        EXPECT_LE(pathMotion(model, path).cusps, cusps0) << what;
        if (cusps0 == 0) EXPECT_EQ(pathMotion(model, path).cusps, 0) << what;
        ++runs;
        successes += r.status == Status::CollisionFree;
      }
      {
        settings.prevent_new_cusps = false;
        Deformer paper(model, c.bodies, settings);
        Path path = initial;
        const auto r = paper.deform(path, obstacles);
        const bool created = pathMotion(model, path).cusps > cusps0;
        paper_created += created;
        paper_clean += r.status == Status::CollisionFree && !created;
        paper_successes += r.status == Status::CollisionFree;
      }
    }
  }
  // The cases exercise the issue: the paper's direction adds cusps to some of them.
  EXPECT_GT(paper_created, 0);
  EXPECT_GT(with_cusps, 0);
  // What the paper solves without a new cusp is solved too, a case or two aside (a success of
  // the paper that needs a reversal may not be reachable without one).
  EXPECT_GE(successes, paper_clean - runs / 30)
      << successes << " vs the paper's " << paper_clean << " of " << runs;
  std::printf(
      "no new cusps: %d/%d collision-free; the paper: %d (%d without a new cusp), %d "
      "paths with new cusps; %d paths given with cusps\n",
      successes, runs, paper_successes, paper_clean, paper_created, with_cusps);
}

TEST(Deformer, TypedStatuses) {
  const Unicycle model;
  const std::vector<Body> bodies = {Body(0, test::box(-0.4, -0.3, 0.4, 0.3))};
  DeformationSettings settings;
  {  // time_budget is a deadline: none fits in 1 us (the initial test takes longer), so no
     // iteration starts and the path is unchanged; one iteration's worth lets the run go on
    DeformationSettings timed = settings;
    timed.time_budget = 1e-6;
    Deformer d(model, bodies, timed);
    Path path = integrateInputs(model, Vec::Zero(3), {{Vec2(1.0, 0.0), 4.0}}, 0.04);
    const Path before = path;
    const ObstaclePoints box({Vec2(2.0, 0.2)});
    const auto r = d.deform(path, box);
    EXPECT_EQ(r.status, Status::TimeBudget);
    EXPECT_EQ(to_string(r.status), "time_budget");
    EXPECT_EQ(r.iterations, 0);
    EXPECT_EQ(path.samples(), before.samples());
    EXPECT_NE(r.message.find("would end past the time budget"), std::string::npos) << r.message;
    d.setTimeBudget(std::numeric_limits<double>::infinity());
    EXPECT_EQ(d.deform(path, box).status, Status::CollisionFree);
    EXPECT_THROW(d.setTimeBudget(0.0), std::invalid_argument);
  }
  {  // the start inside an obstacle
    Deformer d(model, bodies, settings);
    Path path = integrateInputs(model, Vec::Zero(3), {{Vec2(1.0, 0.0), 4.0}}, 0.04);
    const auto r = d.deform(path, ObstaclePoints({Vec2(0.1, 0.0)}));
    EXPECT_EQ(r.status, Status::EndpointInCollision);
    EXPECT_EQ(to_string(r.status), "endpoint_in_collision");
  }
  {  // turning on the spot (u_1 = 0): the rotating heading still lets v_1 move x and y, the
     // paper's way: the path it finds drives back and forth
    DeformationSettings paper = settings;
    paper.prevent_new_cusps = false;
    Deformer d(model, bodies, paper);
    Path path = integrateInputs(model, Vec::Zero(3), {{Vec2(0.0, 1.0), 3.0}}, 0.04);
    const ObstaclePoints corner({Vec2(0.0, 0.45)});
    ASSERT_GT(d.collidingSamples(path, corner), 0);
    const auto r = d.deform(path, corner);
    EXPECT_EQ(r.status, Status::CollisionFree) << r.message;
    EXPECT_GT(pathMotion(model, path).cusps, 0);
  }
  {  // the same with prevent_new_cusps: a path on which the robot never moves has no direction
     // to keep, every first step gives it both: refused, typed, the path unchanged
    Deformer d(model, bodies, settings);
    Path path = integrateInputs(model, Vec::Zero(3), {{Vec2(0.0, 1.0), 3.0}}, 0.04);
    const Path before = path;
    const auto r = d.deform(path, ObstaclePoints({Vec2(0.0, 0.45)}));
    EXPECT_EQ(r.status, Status::Stalled) << r.message;
    EXPECT_NE(r.message.find("prevent_new_cusps"), std::string::npos) << r.message;
    EXPECT_EQ(r.iterations, 0);
    EXPECT_EQ((path.samples() - before.samples()).norm(), 0.0);
  }
  {  // a basis that cannot hold the endpoints within the tolerance: refused, typed (spec §5.5)
    DeformationSettings strict = settings;
    strict.rank_tolerance = 0.999;
    Deformer d(model, bodies, strict);
    Path path = integrateInputs(model, Vec::Zero(3), {{Vec2(1.0, 0.0), 6.0}}, 0.04);
    const Path before = path;
    const auto r = d.deform(path, ObstaclePoints({Vec2(3.0, 0.2)}));
    EXPECT_EQ(r.status, Status::RankDeficient);
    EXPECT_EQ(r.iterations, 0);
    EXPECT_EQ((path.samples() - before.samples()).norm(), 0.0);  // refused steps change nothing
  }
  {  // fewer stacked samples than basis functions (3 x 3 < p = 18): refused, typed, no
     // out-of-range access (found by fuzz_deformer under the sanitizers)
    Deformer d(model, bodies, settings);
    Path path = integrateInputs(model, Vec::Zero(3), {{Vec2(1.0, 0.0), 1.0}}, 0.5);
    ASSERT_EQ(path.sampleCount(), 3);
    const Path before = path;
    const ObstaclePoints on_path({Vec2(0.5, 0.32)});
    ASSERT_GT(d.collidingSamples(path, on_path), 0);
    const auto r = d.deform(path, on_path);
    EXPECT_EQ(r.status, Status::RankDeficient);
    EXPECT_NE(r.message.find("fourier_order"), std::string::npos) << r.message;
    EXPECT_EQ((path.samples() - before.samples()).norm(), 0.0);
    d.prepare(path);
    EXPECT_FALSE(d.iterate(path, on_path).updated);
  }
  {  // a wall across the corridor cannot be passed: the budget runs out or it stalls
    settings.max_iterations = 60;
    Deformer d(model, bodies, settings);
    Path path = integrateInputs(model, Vec::Zero(3), {{Vec2(1.0, 0.0), 6.0}}, 0.04);
    const auto r = d.deform(path, ObstaclePoints(sampleBoundary(test::box(2.9, -5, 3.1, 5), 0.05)));
    EXPECT_TRUE(r.status == Status::MaxIterations || r.status == Status::Stalled)
        << to_string(r.status);
    EXPECT_FALSE(r.message.empty());
  }
  {  // already free: no iteration
    Deformer d(model, bodies, settings);
    Path path = integrateInputs(model, Vec::Zero(3), {{Vec2(1.0, 0.0), 6.0}}, 0.04);
    const auto r = d.deform(path, ObstaclePoints({Vec2(3.0, 3.0)}));
    EXPECT_EQ(r.status, Status::CollisionFree);
    EXPECT_EQ(r.iterations, 0);
  }
  settings.d1 = 0.05;  // d1 <= d0
  EXPECT_THROW(Deformer(model, bodies, settings), std::invalid_argument);
}

// The smallest clearance of the bodies along the linear interpolation of every cell, sampled
// so finely that no body point moves more than 2 mm between two checks (brute force).
double denseSweptClearance(const Deformer& d, const Path& path, const ObstaclePoints& obstacles) {
  double lowest = std::numeric_limits<double>::infinity();
  for (int j = 0; j + 1 < path.sampleCount(); ++j) {
    const Vec a = path.sample(j), b = path.sample(j + 1);
    const double move = (b - a).head<2>().norm() + 1.5 * std::abs(b[2] - a[2]);
    const int m = std::max(1, static_cast<int>(std::ceil(move / 0.002)));
    for (int i = 0; i <= m; ++i)
      lowest = std::min(lowest, d.clearance(a + (double(i) / m) * (b - a), obstacles, 1.0));
  }
  return lowest;
}

// The README tutorial with path.step 2.0: samples 2 m apart jump over the box. The samples are
// all clear, the motion between them is not: no success may be claimed (issue 20).
TEST(SuccessTest, ACoarseStepThatJumpsOverABoxIsNotASuccess) {
  const Unicycle model;
  const std::vector<Body> bodies = {Body(0, test::box(-0.4, -0.3, 0.4, 0.3))};
  const Polygon box = {{2.8, -0.1}, {3.2, -0.1}, {3.2, 0.4}, {2.8, 0.4}};
  ObstaclePoints obstacles(sampleBoundary(box, 0.05));
  obstacles.setSolids({box});
  Deformer d(model, bodies, DeformationSettings{});
  Path path = integrateInputs(model, Vec::Zero(3), {{Vec2(1.0, 0.0), 6.0}}, 2.0);
  ASSERT_EQ(path.sampleCount(), 4);
  std::vector<double> clear;
  for (int j = 0; j < path.sampleCount(); ++j) clear.push_back(d.clearance(path.sample(j), obstacles, 0.6));
  ASSERT_GT(*std::min_element(clear.begin(), clear.end()), 0.05);  // the samples miss the box
  int first = -2;
  EXPECT_EQ(d.unprovenCells(path, obstacles, clear.data(), &first), 1);
  EXPECT_EQ(first, 1);  // the cell from x = 2 to x = 4 passes through it
  const auto r = d.deform(path, obstacles);
  EXPECT_NE(r.status, Status::CollisionFree) << r.message;
  EXPECT_FALSE(r.message.empty());
}

// Random coarse paths past random boxes: whenever the deformer claims success, a brute-force
// check of the motion between samples agrees, and the path is admissible.
TEST(SuccessTest, EverySuccessIsSweptClearAndAdmissible) {
  std::mt19937 rng(test::seed());
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const Unicycle model;
  const std::vector<Body> bodies = {Body(0, test::box(-0.3, -0.2, 0.3, 0.2))};
  int successes = 0, refused = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const double step = 0.05 + 1.2 * uni(rng);
    const double x0 = 1.5 + 2.0 * uni(rng), y0 = (uni(rng) - 0.5) * 0.8;
    const double w = 0.05 + 0.3 * uni(rng), hgt = 0.05 + 0.3 * uni(rng);
    const Polygon box = test::box(x0, y0, x0 + w, y0 + hgt);
    ObstaclePoints obstacles(sampleBoundary(box, 0.05));
    obstacles.setSolids({box});
    DeformationSettings settings;
    settings.max_iterations = 200;
    settings.eta_max = trial % 4 == 0 ? 1.0 : 0.03;  // a large step breaks the linearisation
    Deformer d(model, bodies, settings);
    Path path = integrateInputs(model, Vec::Zero(3),
                                {{Vec2(1.0, 0.0), 2.0}, {Vec2(1.0, 0.3 * (uni(rng) - 0.5)), 4.0}},
                                step);
    const auto r = d.deform(path, obstacles);
    if (r.status != Status::CollisionFree) {
      ++refused;
      continue;
    }
    ++successes;
    EXPECT_GT(denseSweptClearance(d, path, obstacles), 0.0) << "trial " << trial << " step " << step;
    EXPECT_LE(maxNonholonomicDeviation(model, path), settings.admissibility_tolerance)
        << "trial " << trial;
  }
  EXPECT_GT(successes, 10);  // most fine-step cases do succeed
  EXPECT_GT(refused, 0);     // and some coarse ones cannot
}

// A path that slides sideways (u_perp = 1) and touches nothing is not a success as given: the
// correction makes it admissible first (or the run fails).
TEST(SuccessTest, ANonAdmissiblePathIsCorrectedBeforeSuccess) {
  const Unicycle model;
  const std::vector<Body> bodies = {Body(0, test::box(-0.3, -0.2, 0.3, 0.2))};
  Path path = integrateInputs(model, Vec::Zero(3), {{Vec2(1.0, 0.0), 4.0}}, 0.05);
  for (int j = 1; j < path.cells(); ++j)
    path.samples()(1, j) += 0.3 * std::sin(M_PI * path.s(j) / path.length());
  ASSERT_GT(maxNonholonomicDeviation(model, path), 0.1);
  Deformer d(model, bodies, DeformationSettings{});
  const auto r = d.deform(path, ObstaclePoints({Vec2(30.0, 30.0)}));
  ASSERT_EQ(r.status, Status::CollisionFree) << r.message;
  EXPECT_GT(r.iterations, 0);
  EXPECT_LE(maxNonholonomicDeviation(model, path), 0.01);
}

// A known polygon is solid: a robot in the middle of a 20 m square is in collision although no
// boundary point is within reach, and so is the deformation's first configuration.
TEST(SuccessTest, InsideALargeSolidIsACollision) {
  const Unicycle model;
  const std::vector<Body> bodies = {Body(0, test::box(-0.3, -0.2, 0.3, 0.2))};
  const Polygon square = test::box(-10.0, -10.0, 10.0, 10.0);
  ObstaclePoints obstacles(sampleBoundary(square, 0.05));
  Deformer d(model, bodies, DeformationSettings{});
  const Vec q = Vec::Zero(3);
  EXPECT_GT(d.clearance(q, obstacles, 0.6), 0.5);  // points only: looks free
  const std::uint64_t before = obstacles.version();
  obstacles.setSolids({square});
  EXPECT_NE(obstacles.version(), before);
  // The deepest vertex, (0.3, 0.2), is 9.7 m from the nearest side.
  EXPECT_NEAR(d.clearance(q, obstacles, 0.6), -9.7, 1e-9);
  Path path = integrateInputs(model, q, {{Vec2(1.0, 0.0), 3.0}}, 0.05);
  EXPECT_EQ(d.deform(path, obstacles).status, Status::EndpointInCollision);
  // A layered set (a scan on a map) keeps the solids.
  const ObstaclePoints layered(obstacles, {Vec2(50.0, 50.0)});
  EXPECT_LT(d.clearance(q, layered, 0.6), 0.0);
  // Exact distance outside: 0.5 m from the square's right side.
  Vec outside(3);
  outside << 10.8, 0.0, 0.0;
  EXPECT_NEAR(d.clearance(outside, obstacles, 2.0), 0.5, 1e-9);
}

// A direction that is not finite ends numerical_failure, never rank_deficient (a NaN norm
// used to be dropped by std::max).
TEST(SuccessTest, NonFiniteDirectionsAreNumericalFailures) {
  // A unicycle whose extra field vanishes for 1.5 < x < 1.65: B(q) is singular there, on the
  // path, so the recovered inputs are not finite.
  const FieldModel model("singular", 3, 2, [](const Vec& q) {
    Mat B = Mat::Zero(3, 3);
    const double c = q[0] > 1.5 && q[0] < 1.65 ? 0.0 : 1.0;
    B(0, 0) = std::cos(q[2]);
    B(1, 0) = std::sin(q[2]);
    B(2, 1) = 1.0;
    B(0, 2) = -std::sin(q[2]) * c * c;
    B(1, 2) = std::cos(q[2]) * c * c;
    return B;
  });
  const std::vector<Body> bodies = {Body(0, test::box(-0.3, -0.2, 0.3, 0.2))};
  Path path = integrateInputs(model, Vec::Zero(3), {{Vec2(1.0, 0.0), M_PI}}, M_PI / 64);
  Deformer d(model, bodies, DeformationSettings{});
  const auto r = d.deform(path, ObstaclePoints(sampleBoundary(test::box(1.4, 0.1, 1.7, 0.4), 0.05)));
  EXPECT_NE(r.status, Status::CollisionFree);
  EXPECT_NE(r.status, Status::RankDeficient) << r.message;
}

TEST(SuccessTest, SettingsRangesKeepTheArithmeticFinite) {
  DeformationSettings s;
  EXPECT_EQ(s.validate(), "");
  s.d0 = 1e-160;  // 1/d0^2 overflows
  EXPECT_NE(s.validate().find("d0"), std::string::npos);
  s = {};
  s.eta_max = 1e308;
  EXPECT_NE(s.validate().find("eta_max"), std::string::npos);
  s = {};
  s.admissibility_tolerance = 0.0;
  EXPECT_NE(s.validate().find("admissibility_tolerance"), std::string::npos);
}

// A map cell seen by its centre: with the map's point extent (half a 5 cm cell's diagonal) a
// start 3 cm from a cell centre overlaps the cell, an endpoint collision; samples keep the
// extent even when `clearance` asks for less.
TEST(SuccessTest, APointExtentCoversTheMapCell) {
  const Unicycle model;
  const std::vector<Body> bodies = {Body(0, test::box(-0.3, -0.2, 0.3, 0.2))};
  DeformationSettings settings;
  settings.clearance = 0.0;
  Deformer d(model, bodies, settings);
  Path path = integrateInputs(model, Vec::Zero(3), {{Vec2(1.0, 0.0), 3.0}}, 0.05);
  ObstaclePoints cell({Vec2(0.0, 0.23)});  // 3 cm beside the body's side at the start
  Path free_path = path;
  EXPECT_EQ(d.deform(free_path, cell).status, Status::CollisionFree);
  cell.setPointExtent(0.05 * std::sqrt(0.5));
  EXPECT_EQ(d.deform(path, cell).status, Status::EndpointInCollision);
  // Farther than the extent at the ends, nearer in the middle: not a success as given.
  ObstaclePoints middle({Vec2(1.5, 0.23)});
  middle.setPointExtent(0.05 * std::sqrt(0.5));
  Path p2 = integrateInputs(model, Vec::Zero(3), {{Vec2(1.0, 0.0), 3.0}}, 0.05);
  const auto r = d.deform(p2, middle);
  if (r.status == Status::CollisionFree)
    for (int j = 0; j < p2.sampleCount(); ++j)
      EXPECT_GT(d.clearance(p2.sample(j), middle), 0.05 * std::sqrt(0.5)) << "sample " << j;
  // A layered set (a scan on the map) keeps the extent.
  EXPECT_DOUBLE_EQ(ObstaclePoints(middle, {Vec2(9.0, 9.0)}).pointExtent(), 0.05 * std::sqrt(0.5));
}

// The admissibility measure does not depend on the scale of s: a unicycle sliding 0.5 m along
// its own y axis is not admissible however long the path says it is.
TEST(SuccessTest, AdmissibilityDoesNotDependOnTheScaleOfS) {
  const Unicycle model;
  Mat q = Mat::Zero(3, 6);
  for (int j = 0; j < 6; ++j) q(1, j) = 0.1 * j;
  EXPECT_GT(maxNonholonomicDeviation(model, Path(0.5, q)), 0.9);
  EXPECT_GT(maxNonholonomicDeviation(model, Path(1e6, q)), 0.9);
  // Driving forward with a little slip: the same relative measure at any scale of s.
  Mat f = Mat::Zero(3, 6);
  for (int j = 0; j < 6; ++j) f(0, j) = 0.1 * j, f(1, j) = 0.001 * j;
  const double a = maxNonholonomicDeviation(model, Path(0.5, f));
  EXPECT_NEAR(maxNonholonomicDeviation(model, Path(5e5, f)), a, 1e-5);
  EXPECT_NEAR(a, 0.01, 1e-3);
}

}  // namespace
}  // namespace pathdeform
