// Paths: integration of inputs (implicit midpoint, spec §8), input recovery, unwrapping.

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace pathdeform {
namespace {

TEST(Path, IntegratedInputsAreRecoveredExactly) {
  const Trailer model(0.65, 0.90);
  // Segment ends deliberately off the grid: cells straddling them get the mean input.
  const std::vector<InputSegment> segs = {
      {Vec2(1.0, 0.0), 2.01}, {Vec2(1.0, 0.3), 3.0}, {Vec2(-0.5, -0.2), 1.5}};
  const Path path = integrateInputs(model, Vec::Zero(4), segs, 0.04);
  EXPECT_NEAR(path.length(), 6.51, 1e-12);
  EXPECT_LE(path.step(), 0.04);
  Mat u;
  recoverInputs(model, path, u);
  for (int j = 0; j < u.cols(); ++j) {
    EXPECT_LT(u.col(j).tail(2).norm(), 1e-12) << "u_perp at cell " << j;
    const double s = (j + 0.5) * path.step();
    if (s < 1.95) EXPECT_NEAR(u(1, j), 0.0, 1e-12);
    if (s > 2.1 && s < 4.9) EXPECT_NEAR(u(1, j), 0.3, 1e-12);
    if (s > 5.1) EXPECT_NEAR(u(0, j), -0.5, 1e-12);
  }
}

TEST(Path, UnicycleCircleCloses) {
  const Unicycle model;
  const double r = 2.0;
  const Path path =
      integrateInputs(model, Vec::Zero(3), {{Vec2(1.0, 1.0 / r), 2 * M_PI * r}}, 0.01);
  EXPECT_NEAR(path.back()[2], 2 * M_PI, 1e-9);  // heading exact, and unwrapped
  EXPECT_LT(path.back().head<2>().norm(), 1e-4);
  EXPECT_NEAR(path.samples().row(1).maxCoeff(), 2 * r, 1e-4);
}

TEST(Path, InterpolationAndResampling) {
  Mat q(3, 3);
  q << 0, 1, 2, 0, 0, 2, 0, 0.5, 1;
  const Path p(4.0, q);
  EXPECT_NEAR(p.at(1.0)[0], 0.5, 1e-15);
  EXPECT_NEAR(p.at(3.0)[1], 1.0, 1e-15);
  EXPECT_NEAR(p.at(99.0)[2], 1.0, 1e-15);
  const Path r = p.resampled(8);
  EXPECT_EQ(r.cells(), 8);
  EXPECT_NEAR(r.sample(3)[0], 0.75, 1e-15);
  EXPECT_THROW(Path(0.0, q), std::invalid_argument);
  EXPECT_THROW(Path(1.0, Mat::Zero(3, 1)), std::invalid_argument);
}

TEST(Path, AnglesAreUnwrapped) {
  const Trailer model;
  Mat q = Mat::Zero(4, 4);
  q.row(2) << 3.0, -3.1, 3.0, -3.0;
  q.row(3) << 0.1, 0.2, 0.3, 0.4;
  unwrapAngles(model, q);
  EXPECT_NEAR(q(2, 1), 2 * M_PI - 3.1, 1e-12);
  EXPECT_NEAR(q(2, 2), 3.0, 1e-12);
  EXPECT_NEAR(q(2, 3), 2 * M_PI - 3.0, 1e-12);
  EXPECT_NEAR(q(3, 3), 0.4, 1e-15);
}

TEST(Basis, FourierIndexMapOfThePaper) {
  const FourierBasis b(2, 3);
  EXPECT_EQ(b.size(), 14);
  const double S = 8.0, s = 1.3, w = 2 * M_PI * s / S;
  // e_1 = (1,0), e_2 = (0,1), e_3 = (cos, 0), e_4 = (0, cos), e_5 = (sin, 0), e_6 = (0, sin).
  EXPECT_EQ(b.component(0), 0);
  EXPECT_EQ(b.component(1), 1);
  EXPECT_EQ(b.component(2), 0);
  EXPECT_EQ(b.component(3), 1);
  EXPECT_EQ(b.component(4), 0);
  EXPECT_EQ(b.component(5), 1);
  EXPECT_NEAR(b.value(2, s, S), std::cos(w), 1e-15);
  EXPECT_NEAR(b.value(5, s, S), std::sin(w), 1e-15);
  EXPECT_NEAR(b.value(13, s, S), std::sin(3 * w), 1e-15);  // e_14 = (0, sin 3w)
  Mat e(2, 14);
  b.evaluate(s, S, e);
  EXPECT_NEAR(e(1, 9), std::sin(2 * w), 1e-15);  // e_10 = (0, sin 2w)
  EXPECT_NEAR(e(1, 7), std::cos(2 * w), 1e-15);  // e_8 = (0, cos 2w)
  EXPECT_EQ(FourierBasis(3, 2).size(), 15);      // p = k (2q + 1)
}

TEST(PathMotion, CountsCuspsReversedLengthTurnsInPlaceAndCurvature) {
  const Unicycle model;
  const auto seg = [](double v, double w, double length) {
    return InputSegment{(Vec(2) << v, w).finished(), length};
  };
  // Forward 1 m on an arc of radius 2, back 0.5 m straight, a turn on the spot, back 0.3 m,
  // forward 0.2 m: cusps between forward and backward only, across the turn none.
  const Path path = integrateInputs(model, Vec::Zero(3),
                                    {seg(1, 0.5, 1.0), seg(-1, 0, 0.5), seg(0, 1, 0.7),
                                     seg(-1, 0, 0.3), seg(1, 0, 0.2)},
                                    0.01);
  const PathMotion m = pathMotion(model, path);
  EXPECT_EQ(m.cusps, 2);
  EXPECT_EQ(m.turns_in_place, 1);
  EXPECT_NEAR(m.length, 2.0, 1e-9);
  EXPECT_NEAR(m.reversed_length, 0.8, 1e-9);
  EXPECT_NEAR(m.max_curvature, 0.5, 1e-3);  // a chord of the arc turns a little faster
  const PathMotion forward = pathMotion(model, integrateInputs(model, Vec::Zero(3),
                                                               {seg(1, 0, 1.0)}, 0.05));
  EXPECT_EQ(forward.cusps, 0);
  EXPECT_EQ(forward.reversed_length, 0.0);
  EXPECT_EQ(forward.max_curvature, 0.0);
}

}  // namespace
}  // namespace pathdeform
