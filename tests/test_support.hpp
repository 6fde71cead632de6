#pragma once
// Shared helpers of the core tests: seeded random numbers, finite differences, a discrete
// integrator of cell inputs and an independent collision checker.

#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "pathdeform/deformer.hpp"
#include "pathdeform/geometry.hpp"
#include "pathdeform/model.hpp"
#include "pathdeform/path.hpp"

namespace pathdeform::test {

/// Seed of every randomised test; override with PATHDEFORM_TEST_SEED.
inline unsigned seed() {
  const char* env = std::getenv("PATHDEFORM_TEST_SEED");
  return env ? static_cast<unsigned>(std::stoul(env)) : 20041201u;
}

inline Vec randomVector(std::mt19937& rng, int n, double lo, double hi) {
  std::uniform_real_distribution<double> d(lo, hi);
  Vec v(n);
  for (int i = 0; i < n; ++i) v[i] = d(rng);
  return v;
}

/// Central finite difference of a vector function f: R^n -> R^m, m x n.
inline Mat numericJacobian(const std::function<Vec(const Vec&)>& f, const Vec& x, double h) {
  const Vec f0 = f(x);
  Mat J(f0.size(), x.size());
  for (int j = 0; j < x.size(); ++j) {
    Vec a = x, b = x;
    a[j] += h;
    b[j] -= h;
    J.col(j) = (f(a) - f(b)) / (2.0 * h);
  }
  return J;
}

/// q_{j+1} = q_j + h B((q_j + q_{j+1})/2) u_{j+1/2} with all n cell inputs (spec §8): the
/// forward map whose exact linearisation the deformer integrates.
inline Mat integrateCells(const KinematicModel& model, const Vec& q0, const Mat& u, double h) {
  const int n = model.n();
  Mat q(n, u.cols() + 1);
  q.col(0) = q0;
  Mat B(n, n);
  for (int j = 0; j < u.cols(); ++j) {
    Vec x = q.col(j);
    model.fields(x, B);
    x += h * B * u.col(j);
    for (int it = 0; it < 100; ++it) {
      const Vec m = 0.5 * (q.col(j) + x);
      model.fields(m, B);
      const Vec next = q.col(j) + h * B * u.col(j);
      if ((next - x).lpNorm<Eigen::Infinity>() < 1e-15) {
        x = next;
        break;
      }
      x = next;
    }
    q.col(j + 1) = x;
  }
  return q;
}

inline Polygon box(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

/// The spec §14 robot: Hilare 2 box and trailer box.
inline std::vector<Body> hilareBodies() {
  return {Body(0, box(-0.4, -0.3, 0.4, 0.3)), Body(1, box(-1.4, -0.35, -0.3, 0.35))};
}

/// Independent collision check: footprints are placed with their own trigonometry (not the
/// model's frame functions) and tested with the even-odd rule against every point, on a path
/// resampled `refine` times finer. Returns the number of colliding resampled configurations.
inline int independentCollisions(const std::string& model, double l_r,
                                 const std::vector<Body>& bodies, const Path& path,
                                 const std::vector<Vec2>& points, int refine = 4) {
  const Path fine = path.resampled(path.cells() * refine);
  int count = 0;
  for (int j = 0; j < fine.sampleCount(); ++j) {
    const Vec q = fine.sample(j);
    bool hit = false;
    for (const Body& b : bodies) {
      double ox = q[0], oy = q[1], th = q[2];
      if (b.frame == 1 && model == "trailer") {
        ox = q[0] - l_r * std::cos(q[2]);
        oy = q[1] - l_r * std::sin(q[2]);
        th = q[2] + q[3];
      }
      Polygon world;
      for (const Vec2& v : b.polygon)
        world.emplace_back(ox + std::cos(th) * v.x() - std::sin(th) * v.y(),
                           oy + std::sin(th) * v.x() + std::cos(th) * v.y());
      for (const Vec2& p : points)
        if (pointInPolygon(world, p)) hit = true;
    }
    count += hit;
  }
  return count;
}

}  // namespace pathdeform::test
