// The figures of the prototype in spec §14, reproduced in kind: Hilare 2 + trailer with
// l_r = 0.5 m, l_t = 1.0 m, a straight 8 m path (N = 200), d0 = 0.1, d1 = 0.6, alpha = 1,
// eta_max = 0.03, q = 2.

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace pathdeform {
namespace {

struct Outcome {
  DeformationResult result;
  Path path;
  double max_residual = 0.0, max_u_perp = 0.0, max_abs_y = 0.0;
};

DeformationSettings paperSettings() {
  DeformationSettings s;
  s.fourier_order = 2;
  s.clearance = 0.0;
  s.inside = InsideMode::Zero;
  s.decoupled_correction = false;
  s.tangential_gradient = TangentialGradient::Keep;
  s.prevent_new_cusps = false;
  return s;
}

Outcome run(const DeformationSettings& settings, const std::vector<Vec2>& points,
            double speed = 1.0, double turn = 0.0) {
  const Trailer model(0.5, 1.0);
  Deformer deformer(model, test::hilareBodies(), settings);
  Vec start = Vec::Zero(4);
  Outcome r;
  r.path = integrateInputs(model, start, {{Vec2(speed, turn), 8.0}}, 0.04);
  r.result = deformer.deform(
      r.path, ObstaclePoints(points), [&](const IterationReport& rep, const Path& p) {
        r.max_residual = std::max(r.max_residual, rep.boundary_residual);
        r.max_u_perp = std::max(r.max_u_perp, rep.max_u_perp);
        r.max_abs_y = std::max(r.max_abs_y, p.samples().row(1).cwiseAbs().maxCoeff());
      });
  return r;
}

std::vector<Vec2> box28(double cx = 4.0, double cy = 0.3) {
  return sampleBoundary(test::box(cx - 0.15, cy - 0.15, cx + 0.15, cy + 0.15), 0.3 / 7 + 1e-9);
}

TEST(Prototype, BoxClearsInAboutADozenIterations) {
  ASSERT_EQ(box28().size(), 28u);
  const Outcome r = run(paperSettings(), box28());
  EXPECT_EQ(r.result.status, Status::CollisionFree);
  EXPECT_GE(r.result.iterations, 9);
  EXPECT_LE(r.result.iterations, 15);  // spec §14: 12
  const Path initial =
      integrateInputs(Trailer(0.5, 1.0), Vec::Zero(4), {{Vec2(1.0, 0.0), 8.0}}, 0.04);
  EXPECT_LT((r.path.back() - initial.back()).norm(), 1e-12);
  EXPECT_LT((r.path.front() - initial.front()).norm(), 1e-12);
  EXPECT_LT(r.max_residual, 1e-11);  // spec: <= 6e-13
  EXPECT_LT(r.max_u_perp, 1e-2);     // spec: 3.5e-3
  EXPECT_GT(r.max_u_perp, 1e-4);
}

TEST(Prototype, DecoupledCorrectionKeepsUPerpSmall) {
  DeformationSettings s = paperSettings();
  s.decoupled_correction = true;
  const Outcome r = run(s, box28());
  EXPECT_EQ(r.result.status, Status::CollisionFree);
  EXPECT_LE(r.result.iterations, 15);
  EXPECT_LT(r.max_u_perp, 1e-3);  // spec: 4.6e-4 against 3.5e-3 coupled
}

TEST(Prototype, SimpleDirectionAlsoClears) {
  DeformationSettings s = paperSettings();
  s.direction = Direction::Simple;
  const Outcome r = run(s, box28());
  EXPECT_EQ(r.result.status, Status::CollisionFree);  // spec: 13 iterations
  EXPECT_LE(r.result.iterations, 20);
  EXPECT_LT(r.max_residual, 1e-8);
}

// Spec §3.3: with q = 1 the four endpoint equations use up all of v_2: no lateral motion.
TEST(Prototype, FourierOrderOneGivesNoLateralMotion) {
  DeformationSettings s = paperSettings();
  s.fourier_order = 1;
  s.max_iterations = 100;
  const Outcome r = run(s, box28());
  EXPECT_NE(r.result.status, Status::CollisionFree);
  EXPECT_LT(r.max_abs_y, 1e-6);
  s.fourier_order = 3;
  const Outcome r3 = run(s, box28());
  EXPECT_EQ(r3.result.status, Status::CollisionFree);  // spec: 11 iterations
  EXPECT_LE(r3.result.iterations, 15);
}

// Spec §14/§15.1: a single point buried inside the body is not removed by the paper's
// inside = 0 potential; the penetration extension removes it in about a dozen iterations.
TEST(Prototype, SinglePointNeedsThePenetrationPotential) {
  DeformationSettings s = paperSettings();
  s.max_iterations = 300;
  s.stall_iterations = 300;
  const Outcome paper = run(s, {Vec2(4.0, 0.15)});
  EXPECT_NE(paper.result.status, Status::CollisionFree);
  s.inside = InsideMode::Penetration;
  const Outcome pen = run(s, {Vec2(4.0, 0.15)});
  EXPECT_EQ(pen.result.status, Status::CollisionFree);
  EXPECT_LE(pen.result.iterations, 20);  // spec: 11
}

TEST(Prototype, ReversePathClears) {
  const Outcome r = run(paperSettings(), box28(-4.0, 0.3), -1.0);
  EXPECT_EQ(r.result.status, Status::CollisionFree);  // spec: 12 iterations
  EXPECT_LE(r.result.iterations, 20);
  EXPECT_LT(r.max_residual, 1e-8);  // spec: 4e-13, badly conditioned
}

// Spec §6: u_perp is multiplied by (1 - alpha delta tau) per iteration.
TEST(Prototype, AlphaDecayOfANonAdmissibleBump) {
  const Trailer model(0.5, 1.0);
  for (double alpha : {0.5, 1.0}) {
    DeformationSettings s = paperSettings();
    s.alpha = alpha;
    s.eta_max = 1.0;  // full steps: delta tau = 1
    Deformer deformer(model, test::hilareBodies(), s);
    Path path = integrateInputs(model, Vec::Zero(4), {{Vec2(1.0, 0.0), 8.0}}, 0.04);
    for (int j = 1; j < path.cells(); ++j)
      path.samples()(1, j) += 0.05 * std::exp(-std::pow((path.s(j) - 4.0) / 0.5, 2));
    deformer.prepare(path);
    const ObstaclePoints none;
    std::vector<double> u_perp;
    for (int it = 0; it < 6; ++it) {
      const IterationReport r = deformer.iterate(path, none);
      ASSERT_TRUE(r.updated);
      EXPECT_NEAR(r.correction_step, 1.0, 1e-12);
      u_perp.push_back(r.max_u_perp);
    }
    EXPECT_GT(u_perp[0], 1e-3);
    if (alpha == 0.5) {
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(u_perp[i + 1] / u_perp[i], 0.5, 0.05) << i;
    } else {
      EXPECT_LT(u_perp[2], 1e-6 * u_perp[0]);  // one step removes u_perp to first order
    }
  }
}

}  // namespace
}  // namespace pathdeform
