// The obstacle potential (29)-(30): shape, gradient against finite differences for every
// model and inside mode, the spatial index against a brute-force oracle and against
// nanoflann's k-d tree, the bound potential.

#include <gtest/gtest.h>
#include <nanoflann.hpp>

#include <algorithm>
#include <random>

#include "pathdeform/models.hpp"
#include "test_support.hpp"

namespace pathdeform {
namespace {

TEST(PotentialShape, IsC1AndForceIsMinusSlope) {
  const PotentialShape v{0.1, 0.6};
  EXPECT_NEAR(v.value(0.6 - 1e-9), 0.0, 1e-8);
  EXPECT_NEAR(v.force(0.6 - 1e-9), 0.0, 1e-7);
  EXPECT_EQ(v.value(0.7), 0.0);
  EXPECT_NEAR(v.force(0.0), 1 / 0.01 - 1 / 0.49, 1e-12);  // |f(0)| = 1/d0^2 - 1/(d1+d0)^2
  for (double d : {0.0, 0.05, 0.2, 0.45, 0.59}) {
    const double e = 1e-7;
    const double slope =
        (v.value(d + e) - v.value(std::max(0.0, d - e))) / (d + e - std::max(0.0, d - e));
    EXPECT_NEAR(-slope, v.force(d), 1e-5 * (1 + v.force(d)));
  }
}

struct Case {
  std::shared_ptr<KinematicModel> model;
  std::vector<Body> bodies;
};

std::vector<Case> cases() {
  std::vector<Case> all{
      {std::make_shared<Unicycle>(), {Body(0, test::box(-0.4, -0.3, 0.4, 0.3))}},
      {std::make_shared<Trailer>(0.5, 1.0), test::hilareBodies()},
      {std::make_shared<Car>(0.33, 0.42), {Body(0, test::box(-0.125, -0.155, 0.455, 0.155))}}};
  // Every model of the registry with its defaults and default bodies.
  for (const ModelDescription& d : builtInModels()) {
    std::vector<double> values;
    for (const ModelParameter& p : d.parameters) values.push_back(p.default_value);
    all.push_back({d.make(values), d.default_bodies});
  }
  return all;
}

TEST(ObstaclePotential, GradientMatchesFiniteDifferences) {
  std::mt19937 rng(test::seed());
  for (const InsideMode mode : {InsideMode::Penetration, InsideMode::Zero}) {
    for (const Case& c : cases()) {
      const int n = c.model->n();
      const ObstaclePotential U(*c.model, c.bodies, PotentialShape{0.1, 0.6}, mode);
      int checked = 0;
      for (int trial = 0; trial < 200; ++trial) {
        Vec q = test::randomVector(rng, n, -0.5, 0.5);
        const ObstaclePoints pts({Vec2(test::randomVector(rng, 2, -1.5, 1.5)),
                                  Vec2(test::randomVector(rng, 2, -1.5, 1.5))});
        Vec grad(n), scratch(n);
        const PotentialValue pv = U.evaluate(pts, q, grad);
        if (pv.U == 0.0) continue;
        const Mat fd = test::numericJacobian(
            [&](const Vec& x) { return Vec::Constant(1, U.evaluate(pts, x, scratch).U); }, q, 1e-7);
        // Near an edge switch of the closest point the potential is only C0: skip those rare
        // samples, detected as a central difference that disagrees with one-sided ones.
        const Mat fd_coarse = test::numericJacobian(
            [&](const Vec& x) { return Vec::Constant(1, U.evaluate(pts, x, scratch).U); }, q, 1e-5);
        if ((fd - fd_coarse).norm() > 1e-4 * (1 + fd.norm())) continue;
        EXPECT_LT((grad.transpose() - fd).norm(), 2e-6 * (1 + fd.norm()))
            << c.model->name() << " trial " << trial << " seed " << test::seed();
        ++checked;
      }
      EXPECT_GT(checked, 50) << c.model->name();
    }
  }
}

TEST(ObstaclePotential, InsideModes) {
  const Unicycle model;
  const std::vector<Body> bodies = {Body(0, test::box(-0.4, -0.3, 0.4, 0.3))};
  const ObstaclePoints pts({Vec2(0.0, 0.2)});  // inside, 0.1 from the left edge y = 0.3
  const Vec q = Vec::Zero(3);
  Vec grad(3);
  const ObstaclePotential paper(model, bodies, {0.1, 0.6}, InsideMode::Zero);
  PotentialValue pv = paper.evaluate(pts, q, grad);
  EXPECT_EQ(pv.U, 0.0);
  EXPECT_EQ(grad.norm(), 0.0);
  EXPECT_NEAR(pv.min_distance, -0.1, 1e-12);
  const ObstaclePotential pen(model, bodies, {0.1, 0.6}, InsideMode::Penetration);
  pv = pen.evaluate(pts, q, grad);
  EXPECT_GT(pv.U, (PotentialShape{0.1, 0.6}.value(0.0)));
  EXPECT_GT(grad[1], 0.0);  // descent moves the robot to -y: the point leaves through y = +0.3
}

/// Signed clearance by brute force: every point against every body's polygon.
double bruteClearance(const KinematicModel& model, const std::vector<Body>& bodies,
                      const std::vector<Vec2>& raw, const Vec& q) {
  Mat3X J(3, model.n());
  double brute = 1e300;
  for (const Body& b : bodies) {
    const Pose2 X = model.framePose(b.frame, q, J);
    for (const Vec2& p : raw) {
      const BoundaryPoint bp = closestBoundaryPoint(b.polygon, X.inverseApply(p));
      brute = std::min(brute, bp.inside ? -bp.distance : bp.distance);
    }
  }
  return brute;
}

TEST(ObstaclePotential, ClearanceMatchesBruteForce) {
  std::mt19937 rng(test::seed() + 7);
  const Trailer model(0.5, 1.0);
  const auto bodies = test::hilareBodies();
  const ObstaclePotential U(model, bodies, {0.1, 0.6}, InsideMode::Penetration);
  std::vector<Vec2> raw;
  for (int i = 0; i < 3000; ++i) raw.emplace_back(test::randomVector(rng, 2, -10.0, 10.0));
  const ObstaclePoints pts(raw);
  for (int trial = 0; trial < 100; ++trial) {
    Vec q = test::randomVector(rng, 4, -8.0, 8.0);
    q[3] = test::randomVector(rng, 1, -1.0, 1.0)[0];
    const double brute = bruteClearance(model, bodies, raw, q);
    EXPECT_NEAR(U.clearance(pts, q, std::numeric_limits<double>::infinity()), brute, 1e-12);
    EXPECT_NEAR(U.clearance(pts, q, 0.3), std::min(brute, 0.3), 1e-12);
  }
}

// A few points over a huge, sparse extent (a million bands, nearly all empty; a fuzz input of
// this kind spent 14 s under ASan in the success test's clearance queries): the clearance is
// still the brute-force one, near a point and far from all.
TEST(ObstaclePotential, ClearanceOverASparseHugeExtentMatchesBruteForce) {
  std::mt19937 rng(test::seed() + 11);
  const Trailer model(0.5, 1.0);
  const auto bodies = test::hilareBodies();
  const ObstaclePotential U(model, bodies, {0.1, 0.6}, InsideMode::Penetration);
  for (const int count : {2, 40, 300}) {
    std::vector<Vec2> raw;
    for (int i = 0; i < count; ++i) raw.emplace_back(test::randomVector(rng, 2, -1e6, 1e6));
    const ObstaclePoints pts(raw);
    for (int trial = 0; trial < 40; ++trial) {
      Vec q = test::randomVector(rng, 4, -1e6, 1e6);
      if (trial % 2) q.head<2>() = raw[static_cast<std::size_t>(trial) % raw.size()] +
                                   test::randomVector(rng, 2, -2.0, 2.0);
      q[2] = test::randomVector(rng, 1, -3.0, 3.0)[0];
      q[3] = test::randomVector(rng, 1, -1.0, 1.0)[0];
      const double brute = bruteClearance(model, bodies, raw, q);
      const double tolerance = 1e-9 * (1.0 + std::abs(brute));
      EXPECT_NEAR(U.clearance(pts, q, std::numeric_limits<double>::infinity()), brute, tolerance)
          << "count " << count << ", trial " << trial;
      EXPECT_NEAR(U.clearance(pts, q, 3.0), std::min(brute, 3.0), tolerance)
          << "count " << count << ", trial " << trial;
    }
  }
}

// The potential over many points (the index's rectangle queries, the two-lane box kernel, a
// layer over a base, points exactly on a body's edges) against a brute-force sum over every
// point with closestBoundaryPoint, and its gradient against the sum of one-point gradients
// (a single point takes the scalar path of the kernel).
TEST(ObstaclePotential, ManyPointsMatchBruteForceAndPointByPoint) {
  std::mt19937 rng(test::seed() + 11);
  const PotentialShape shape{0.1, 0.6};
  const Polygon hexagon = {Vec2(-0.4, -0.2), Vec2(0.1, -0.3), Vec2(0.45, 0.0),
                           Vec2(0.1, 0.3),   Vec2(-0.4, 0.2), Vec2(-0.5, 0.0)};
  std::vector<Case> all = cases();
  all.push_back({std::make_shared<Unicycle>(), {Body(0, hexagon)}});  // not a box
  for (const Case& c : all) {
    const int n = c.model->n();
    const ObstaclePotential U(*c.model, c.bodies, shape, InsideMode::Penetration);
    for (int trial = 0; trial < 20; ++trial) {
      Vec q = test::randomVector(rng, n, -1.0, 1.0);
      q[2] = test::randomVector(rng, 1, -M_PI, M_PI)[0];
      std::vector<Vec2> base, extra;
      for (int i = 0; i < 600; ++i) base.emplace_back(test::randomVector(rng, 2, -3.0, 3.0));
      for (int i = 0; i < 300; ++i) extra.emplace_back(test::randomVector(rng, 2, -2.0, 2.0));
      // Points on the first body's edges (and its corners): distance 0, or a tie.
      Mat3X J(3, n);
      const Pose2 X0 = c.model->framePose(c.bodies[0].frame, q, J);
      for (const Vec2& v : c.bodies[0].polygon) extra.push_back(X0.apply(v));
      extra.push_back(X0.apply(0.5 * (c.bodies[0].polygon[0] + c.bodies[0].polygon[1])));
      const ObstaclePoints below(base);
      const ObstaclePoints layered(below, extra);
      const std::vector<Vec2>& pts = layered.points();

      double brute_U = 0.0, brute_monitor = 0.0, brute_min = shape.d1;
      Vec sum_grad = Vec::Zero(n), grad(n), one_grad(n);
      for (const Vec2& p : pts) {
        for (const Body& b : c.bodies) {
          const BoundaryPoint bp =
              closestBoundaryPoint(b.polygon, c.model->framePose(b.frame, q, J).inverseApply(p));
          if (bp.inside) {
            brute_U += shape.value(0.0) + shape.force(0.0) * bp.distance;
            brute_monitor += shape.value(0.0);
            brute_min = std::min(brute_min, -bp.distance);
          } else if (bp.distance < shape.d1) {
            brute_U += shape.value(bp.distance);
            brute_monitor += shape.value(bp.distance);
            brute_min = std::min(brute_min, bp.distance);
          }
        }
        U.evaluate(ObstaclePoints({p}), q, one_grad);
        sum_grad += one_grad;
      }
      const PotentialValue pv = U.evaluate(layered, q, grad);
      const std::string where = c.model->name() + " trial " + std::to_string(trial) + " seed " +
                                std::to_string(test::seed());
      ASSERT_GT(brute_U, 0.0) << where;
      EXPECT_NEAR(pv.U, brute_U, 1e-10 * (1.0 + brute_U)) << where;
      EXPECT_NEAR(pv.U_monitor, brute_monitor, 1e-10 * (1.0 + brute_monitor)) << where;
      EXPECT_NEAR(pv.min_distance, brute_min, 1e-12) << where;
      EXPECT_LT((grad - sum_grad).norm(), 1e-10 * (1.0 + sum_grad.norm())) << where;
      EXPECT_NEAR(U.clearance(layered, q, shape.d1), brute_min, 1e-12) << where;
    }
  }
}

TEST(BoundPotential, GradientAndBounds) {
  const BoundPotential bp({{3, 0.42}}, PotentialShape{0.05, 0.25});
  for (double phi : {-0.41, -0.3, 0.0, 0.25, 0.4}) {
    Vec q = Vec::Zero(4);
    q[3] = phi;
    Vec g = Vec::Zero(4), s = Vec::Zero(4);
    bp.evaluate(q, g);
    const Mat fd = test::numericJacobian(
        [&](const Vec& x) {
          s.setZero();
          return Vec::Constant(1, bp.evaluate(x, s));
        },
        q, 1e-7);
    EXPECT_NEAR(g[3], fd(0, 3), 1e-4 * (1 + std::abs(fd(0, 3))));
    EXPECT_TRUE(bp.satisfied(q));
  }
  Vec q = Vec::Zero(4);
  q[3] = 0.5;
  EXPECT_FALSE(bp.satisfied(q));
  Vec g = Vec::Zero(4);
  bp.evaluate(q, g);
  EXPECT_GT(g[3], 0.0);  // descent brings phi back inside
}

}  // namespace
}  // namespace pathdeform

namespace {

/// nanoflann's k-d tree over the same points: the library index the band index replaced,
/// kept as the oracle of its queries.
struct CloudAdaptor {
  const std::vector<pathdeform::Vec2>& points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return points[i][static_cast<int>(d)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor>,
                                                   CloudAdaptor, 2, std::uint32_t>;

}  // namespace

// A few points over a huge, sparse extent: a million bands, nearly all empty. The queries read
// the points, not the bands (a fuzz input spent 10 s under ASan in nearest()), and still find
// exactly what a brute-force pass finds.
TEST(ObstaclePoints, SparseHugeExtentMatchesBruteForce) {
  using pathdeform::Vec2;
  std::mt19937 rng(pathdeform::test::seed());
  std::uniform_real_distribution<double> coordinate(-1e6, 1e6), unit(-1.0, 1.0);
  for (const int count : {3, 60, 65, 400}) {
    std::vector<Vec2> points(static_cast<std::size_t>(count));
    for (Vec2& p : points) p = Vec2(coordinate(rng), coordinate(rng));
    const pathdeform::ObstaclePoints index(points);
    for (int query = 0; query < 100; ++query) {
      const Vec2 centre = query % 2 ? Vec2(coordinate(rng), coordinate(rng))
                                    : points[static_cast<std::size_t>(query) % points.size()] +
                                          Vec2(unit(rng), unit(rng));
      int best = -1;
      double best_d2 = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < points.size(); ++i) {
        const double d2 = (points[i] - centre).squaredNorm();
        if (d2 < best_d2) best_d2 = d2, best = static_cast<int>(i);
      }
      EXPECT_EQ(index.nearest(centre), best) << "count " << count << ", query " << query;
      const double r = std::sqrt(best_d2) * 1.5 + 1.0;
      std::vector<std::size_t> ours, theirs;
      index.forEachWithin(centre, r, [&](std::size_t i) { ours.push_back(i); });
      for (std::size_t i = 0; i < points.size(); ++i)
        if ((points[i] - centre).squaredNorm() <= r * r) theirs.push_back(i);
      std::sort(ours.begin(), ours.end());
      EXPECT_EQ(ours, theirs) << "count " << count << ", query " << query;
    }
  }
}

TEST(ObstaclePoints, QueriesMatchNanoflann) {
  using pathdeform::Vec2;
  std::mt19937 rng(pathdeform::test::seed());
  std::uniform_real_distribution<double> coordinate(-12.0, 12.0), radius(0.0, 3.0);
  for (const int count : {1, 7, 300, 5000}) {
    std::vector<Vec2> points(static_cast<std::size_t>(count));
    for (Vec2& p : points) p = Vec2(coordinate(rng), 0.3 * coordinate(rng));  // corridor-like
    const pathdeform::ObstaclePoints index(points);
    const CloudAdaptor cloud{points};
    KdTree tree(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    tree.buildIndex();
    for (int query = 0; query < 200; ++query) {
      const Vec2 centre(coordinate(rng), 0.4 * coordinate(rng));
      const double r = radius(rng);
      std::vector<std::size_t> ours;
      index.forEachWithin(centre, r, [&](std::size_t i) { ours.push_back(i); });
      std::vector<std::pair<std::uint32_t, double>> found;
      const double c[2] = {centre.x(), centre.y()};
      tree.radiusSearch(c, r * r, found, nanoflann::SearchParams(32, 0.0, false));
      std::vector<std::size_t> theirs;
      for (const auto& [i, d2] : found)
        if (d2 < r * r) theirs.push_back(i);  // strictly inside: boundary ties are either way
      std::sort(ours.begin(), ours.end());
      std::sort(theirs.begin(), theirs.end());
      std::vector<std::size_t> ours_strict;
      for (std::size_t i : ours)
        if ((points[i] - centre).squaredNorm() < r * r) ours_strict.push_back(i);
      ASSERT_EQ(ours_strict, theirs) << "count " << count << ", query " << query;
      std::uint32_t nearest_index = 0;
      double nearest_d2 = 0.0;
      tree.knnSearch(c, 1, &nearest_index, &nearest_d2);
      const int nearest = index.nearest(centre);
      ASSERT_GE(nearest, 0);
      EXPECT_DOUBLE_EQ((points[static_cast<std::size_t>(nearest)] - centre).squaredNorm(),
                       nearest_d2);
    }
  }
}
