// Fuzz target: the core's public entry points on arbitrary numbers. The bytes choose a model
// and its parameters, robot bodies, DeformationSettings, a path (integrated from inputs, or
// samples given directly), obstacle points, and run Deformer::deform with a small iteration
// cap. Numbers include NaN, +-inf, huge and tiny values.
//
// The contract checked: a constructor either succeeds or throws std::invalid_argument (or
// std::runtime_error from a diverging integration); settings.validate() agrees with the
// Deformer constructor; deform returns a status and never reports collision_free with a
// non-finite path or moved endpoints.

#ifdef PATHDEFORM_FUZZED_DATA_PROVIDER  // the replay build (any compiler): by full path
#include PATHDEFORM_FUZZED_DATA_PROVIDER
#else
#include <fuzzer/FuzzedDataProvider.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include "pathdeform/deformer.hpp"

namespace {

using namespace pathdeform;

[[noreturn]] void bug(const char* what, const char* detail = "") {
  std::fprintf(stderr, "fuzz_deformer: %s %s\n", what, detail);
  std::abort();
}

constexpr int kMaxIterations = 20;  // per input: keeps an execution in milliseconds
constexpr int kMaxCells = 256;

/// A double: usually in [lo, hi] (where the interesting behaviour is), sometimes special.
double number(FuzzedDataProvider& in, double lo, double hi) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  switch (in.ConsumeIntegralInRange<int>(0, 15)) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return inf;
    case 2: return -inf;
    case 3: return in.ConsumeBool() ? 1e300 : -1e300;
    case 4: return in.ConsumeBool() ? 1e-300 : std::numeric_limits<double>::denorm_min();
    case 5: return 0.0;
    case 6: return in.ConsumeFloatingPoint<double>();  // anything, raw
    default: return in.ConsumeFloatingPointInRange<double>(lo, hi);
  }
}

/// Mostly the default, sometimes a fuzzed value.
double maybe(FuzzedDataProvider& in, double value, double lo, double hi) {
  return in.ConsumeIntegralInRange<int>(0, 3) == 0 ? number(in, lo, hi) : value;
}

std::unique_ptr<KinematicModel> makeModel(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(0, 2)) {
    case 0:
      return std::make_unique<Unicycle>();
    case 1: {
      const Trailer d;
      const double l_r = maybe(in, d.l_r(), 0.0, 3.0), l_t = maybe(in, d.l_t(), 0.0, 3.0);
      const double hitch = maybe(in, d.maxHitchAngle(), 0.0, 3.2);
      return std::make_unique<Trailer>(l_r, l_t, hitch);
    }
    default: {
      const Car d;
      return std::make_unique<Car>(maybe(in, d.wheelbase(), 0.0, 2.0),
                                   maybe(in, d.maxSteering(), 0.0, 1.6));
    }
  }
}

std::vector<Body> makeBodies(FuzzedDataProvider& in, const KinematicModel& model) {
  std::vector<Body> bodies;
  const int count = in.ConsumeIntegralInRange<int>(0, 3);
  for (int b = 0; b < count; ++b) {
    int frame = in.ConsumeIntegralInRange<int>(0, model.frameCount() - 1);
    if (in.ConsumeIntegralInRange<int>(0, 15) == 0) frame = in.ConsumeIntegral<int>();
    Polygon polygon;
    if (in.ConsumeBool()) {  // a box: gets past the constructor's checks
      const double x0 = number(in, -1.5, 0.0), x1 = number(in, 0.0, 1.5);
      const double y0 = number(in, -1.0, 0.0), y1 = number(in, 0.0, 1.0);
      polygon = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    } else {
      const int vertices = in.ConsumeIntegralInRange<int>(0, 8);
      for (int v = 0; v < vertices; ++v)
        polygon.emplace_back(number(in, -1.5, 1.5), number(in, -1.5, 1.5));
    }
    bodies.emplace_back(frame, std::move(polygon));
  }
  return bodies;
}

DeformationSettings makeSettings(FuzzedDataProvider& in) {
  DeformationSettings s;
  s.fourier_order = in.ConsumeIntegralInRange<int>(-1, 8);
  s.d0 = maybe(in, s.d0, -0.1, 1.0);
  s.d1 = maybe(in, s.d1, -0.1, 2.0);
  s.eta_max = maybe(in, s.eta_max, -0.1, 1.0);
  s.alpha = maybe(in, s.alpha, -0.5, 1.5);
  s.clearance = maybe(in, s.clearance, -0.1, 1.0);
  s.max_iterations = in.ConsumeIntegralInRange<int>(-1, kMaxIterations);
  s.stall_iterations = in.ConsumeIntegralInRange<int>(-1, 30);
  s.direction = in.ConsumeBool() ? Direction::Optimal : Direction::Simple;
  s.inside = in.ConsumeBool() ? InsideMode::Penetration : InsideMode::Zero;
  s.decoupled_correction = in.ConsumeBool();
  s.tangential_gradient = in.ConsumeBool() ? TangentialGradient::Remove : TangentialGradient::Keep;
  s.rank_tolerance = maybe(in, s.rank_tolerance, -0.1, 1.1);
  s.bound_d0 = maybe(in, s.bound_d0, -0.1, 0.5);
  s.bound_d1 = maybe(in, s.bound_d1, -0.1, 1.0);
  return s;
}

Path makePath(FuzzedDataProvider& in, const KinematicModel& model) {
  const int n = model.n(), k = model.k();
  if (in.ConsumeBool()) {  // integrated from piecewise-constant inputs
    Vec start(n);
    for (int i = 0; i < n; ++i) start[i] = number(in, -2.0, 2.0);
    if (model.name() != "unicycle") start[3] = number(in, -0.5, 0.5);
    std::vector<InputSegment> segments(in.ConsumeIntegralInRange<std::size_t>(0, 4));
    double S = 0.0;
    for (auto& segment : segments) {
      segment.inputs.resize(in.ConsumeIntegralInRange<int>(0, 8) == 0 ? k + 1 : k);
      for (auto& u : segment.inputs) u = number(in, -1.5, 1.5);
      segment.length = number(in, -0.5, 6.0);
      S += segment.length;
    }
    double max_step = number(in, 0.0, 0.5);
    // A grid of more than kMaxCells cells is valid but slow: keep executions fast, except
    // for absurd ratios that the integrator must refuse rather than allocate.
    const double ratio = S / max_step;
    if (std::isfinite(ratio) && ratio > kMaxCells && ratio < 1e12) max_step = S / kMaxCells;
    return integrateInputs(model, start, segments, max_step);
  }
  const int cells = in.ConsumeIntegralInRange<int>(0, 64);
  Mat samples(n, cells + 1);
  Vec q(n);
  for (int i = 0; i < n; ++i) q[i] = number(in, -2.0, 2.0);
  for (int j = 0; j <= cells; ++j) {
    for (int i = 0; i < n; ++i) q[i] += number(in, -0.2, 0.2);
    samples.col(j) = q;
  }
  return Path(number(in, 0.0, 10.0), std::move(samples));
}

std::vector<Vec2> makePoints(FuzzedDataProvider& in) {
  std::vector<Vec2> points(in.ConsumeIntegralInRange<std::size_t>(0, 48));
  for (auto& p : points) p = Vec2(number(in, -3.0, 8.0), number(in, -3.0, 3.0));
  return points;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  std::unique_ptr<KinematicModel> model;
  try {
    model = makeModel(in);
  } catch (const std::invalid_argument&) {
    return 0;  // rejected parameters
  }
  std::vector<Body> bodies = makeBodies(in, *model);
  const DeformationSettings settings = makeSettings(in);
  const std::string problem = settings.validate();
  Path path;
  try {
    path = makePath(in, *model);
  } catch (const std::invalid_argument&) {
    return 0;
  } catch (const std::runtime_error&) {
    return 0;  // the integration diverged
  }
  const std::vector<Vec2> points = makePoints(in);

  std::unique_ptr<Deformer> deformer;
  try {
    deformer = std::make_unique<Deformer>(*model, bodies, settings);
  } catch (const std::invalid_argument& e) {
    const std::string why = e.what();
    if (!problem.empty() && why.find(problem) == std::string::npos)
      bug("constructor's message does not carry validate()'s:", why.c_str());
    return 0;
  }
  if (!problem.empty()) bug("validate() rejects settings the Deformer accepts:", problem.c_str());

  const ObstaclePoints obstacles(points);
  const Vec first = path.front(), last = path.back();
  const DeformationResult result = deformer->deform(path, obstacles);
  if (result.iterations < 0 || result.iterations > settings.max_iterations)
    bug("iteration count out of range");
  if (result.status != Status::CollisionFree && result.message.empty())
    bug("a failure status without a message:", to_string(result.status).c_str());
  if (result.status == Status::CollisionFree) {
    if (!path.samples().allFinite()) bug("collision_free with a non-finite path");
    // Bitwise: the endpoints are never touched.
    if (!(path.front().array() == first.array()).all() ||
        !(path.back().array() == last.array()).all())
      bug("collision_free with moved endpoints");
    int colliding = deformer->collidingSamples(path, obstacles);
    if (colliding != 0) bug("collision_free but samples collide");
  }
  return 0;
}
