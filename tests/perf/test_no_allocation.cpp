// After warm-up, one deformation iteration allocates nothing (style.md §3): a counting
// malloc (or, under the sanitizers, a counting global operator new), armed only around the
// calls under test (count_malloc.hpp). Its own executable, so that
// the replacement does not reach the other tests.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "pathdeform/deformer.hpp"

#include "count_malloc.hpp"

#ifndef PATHDEFORM_COUNT_MALLOC
namespace {
void* countedAllocate(std::size_t size, std::size_t alignment = 0) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (size == 0) size = 1;
  void* p = nullptr;
  if (alignment > alignof(std::max_align_t)) {
    const std::size_t rounded = (size + alignment - 1) / alignment * alignment;
    p = std::aligned_alloc(alignment, rounded);
  } else {
    p = std::malloc(size);
  }
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t size) { return countedAllocate(size); }
void* operator new[](std::size_t size) { return countedAllocate(size); }
void* operator new(std::size_t size, std::align_val_t a) {
  return countedAllocate(size, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return countedAllocate(size, static_cast<std::size_t>(a));
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return countedAllocate(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return countedAllocate(size);
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

#endif

namespace pathdeform {
namespace {

/// Counts the allocations made while `f` runs.
template <class F>
long allocationsIn(F&& f) {
  g_allocations = 0;
  g_counting = true;
  f();
  g_counting = false;
  return g_allocations.load();
}

Polygon box(double x0, double x1, double y0, double y1) {
  return {Vec2(x0, y0), Vec2(x1, y0), Vec2(x1, y1), Vec2(x0, y1)};
}

struct Case {
  std::string name;
  std::shared_ptr<const KinematicModel> model;
  std::vector<Body> bodies;
};

std::vector<Case> cases() {
  return {
      {"unicycle", std::make_shared<Unicycle>(), {Body(0, box(-0.4, 0.4, -0.3, 0.3))}},
      {"trailer",
       std::make_shared<Trailer>(),
       {Body(0, box(-0.4, 0.4, -0.3, 0.3)), Body(1, box(-1.3, -0.2, -0.35, 0.35))}},
      {"car", std::make_shared<Car>(), {Body(0, box(-0.125, 0.455, -0.155, 0.155))}},
      // A car towing two trailers: its Jacobians by AutoDiffScalar on fixed-size derivatives.
      {"car + 2 trailers",
       std::make_shared<Articulated>(Articulated::Tractor::Car,
                                     std::vector<Articulated::Link>{{0.3, 1.0, 1.2}, {0.3, 1.0, 1.2}}),
       {Body(0, box(-0.125, 0.455, -0.155, 0.155)), Body(1, box(-1.3, -0.2, -0.35, 0.35)),
        Body(2, box(-1.3, -0.2, -0.35, 0.35))}},
  };
}

/// The spec §14 box on a straight 8 m path, plus seeded clutter around it, so that the
/// radius queries find points both inside and outside the bodies.
std::vector<Vec2> obstacles(unsigned seed) {
  std::vector<Vec2> pts = sampleBoundary(box(3.85, 4.15, 0.15, 0.45), 0.045);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> X(-1.0, 9.0), Y(-2.0, 2.0);
  for (int i = 0; i < 500; ++i) pts.emplace_back(X(rng), Y(rng));
  return pts;
}

struct Variant {
  const char* name;
  void (*apply)(DeformationSettings&);
};

const Variant kVariants[] = {
    {"default", [](DeformationSettings&) {}},
    {"paper", [](DeformationSettings& s) {
       s.inside = InsideMode::Zero;
       s.decoupled_correction = false;
       s.tangential_gradient = TangentialGradient::Keep;
     }},
    {"simple", [](DeformationSettings& s) { s.direction = Direction::Simple; }},
};

TEST(NoAllocation, IterationAfterWarmUp) {
  const unsigned seed = 20041201;
  std::cout << "seed " << seed << std::endl;
  const ObstaclePoints points(obstacles(seed));
  for (const Case& c : cases()) {
    for (const Variant& v : kVariants) {
      SCOPED_TRACE(c.name + std::string(" / ") + v.name);
      DeformationSettings settings;
      settings.fourier_order = 4;
      v.apply(settings);
      Deformer deformer(*c.model, c.bodies, settings);
      Vec start = Vec::Zero(c.model->n());
      Vec u(2);
      u << 1.0, 0.0;
      Path path = integrateInputs(*c.model, start, {{u, 8.0}}, 0.04);
      deformer.prepare(path);
      for (int i = 0; i < 3; ++i) deformer.iterate(path, points);  // warm-up
      IterationReport rep;
      const long during = allocationsIn([&] {
        for (int i = 0; i < 5; ++i) rep = deformer.iterate(path, points);
      });
      EXPECT_EQ(during, 0) << "allocations in 5 iterations";
      EXPECT_TRUE(rep.updated);
    }
  }
}

TEST(NoAllocation, PotentialAndQueries) {
  const ObstaclePoints points(obstacles(7));
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const DeformationSettings settings;
    Deformer deformer(*c.model, c.bodies, settings);
    const ObstaclePotential potential(*c.model, c.bodies, PotentialShape{}, InsideMode::Penetration);
    const BoundPotential bounds(c.model->bounds(), PotentialShape{0.05, 0.25});
    Vec start = Vec::Zero(c.model->n());
    Vec u(2);
    u << 1.0, 0.0;
    const Path path = integrateInputs(*c.model, start, {{u, 8.0}}, 0.04);
    deformer.prepare(path);
    Vec grad(c.model->n());
    double sink = 0.0;
    const long during = allocationsIn([&] {
      for (int j = 0; j < path.sampleCount(); ++j) {
        const PotentialValue pv = potential.evaluate(points, path.sample(j), grad);
        sink += pv.U + bounds.evaluate(path.sample(j), grad);
        sink += potential.clearance(points, path.sample(j), settings.d1);
        sink += potential.clearance(points, path.sample(j),
                                    std::numeric_limits<double>::infinity());
        sink += deformer.clearance(path.sample(j), points);
        const Vec2 centre = path.sample(j).head<2>();
        points.forEachWithin(centre, 1.0, [&](std::size_t i) { sink += static_cast<double>(i); });
        sink += points.nearest(centre);
      }
      double lowest = 0.0;
      sink += deformer.collidingSamples(path, points, &lowest) + lowest;
    });
    EXPECT_EQ(during, 0);
    EXPECT_TRUE(std::isfinite(sink));
  }
}

// The counter itself works: an allocation inside the armed region is seen.
std::vector<double>* volatile g_escape = nullptr;  // keeps the allocation from being elided
TEST(NoAllocation, CounterSeesAllocations) {
  const long seen = allocationsIn([] { g_escape = new std::vector<double>(100); });
  delete g_escape;
  EXPECT_GE(seen, 1);
}

}  // namespace
}  // namespace pathdeform
