// pathdeform bench: one iteration across sizes, reference scenarios against OMPL replanning,
// the measured peak. What is measured and how flops are counted: docs/performance.md.

#include "pathdeform/bench/bench.hpp"

#include "pathdeform/models.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <thread>
#include <time.h>

#include "pathdeform/app/run.hpp"
#include "pathdeform/deformer.hpp"
#include "pathdeform/io/scenario.hpp"
#include "pathdeform/render/bench_figures.hpp"
#include "pathdeform/reactive/controller.hpp"
#include "pathdeform/reactive/navigator.hpp"
#include "pathdeform/sim/simulation.hpp"

#ifndef PATHDEFORM_SOURCE_DIR
#define PATHDEFORM_SOURCE_DIR "."
#endif
#ifndef PATHDEFORM_BUILD_TYPE
#define PATHDEFORM_BUILD_TYPE "unknown"
#endif

namespace pathdeform::bench {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// CPU time of the calling thread [ms]: unlike wall time, it leaves out the time the thread
/// waited for a core, which on a shared machine is most of the noise.
double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  // Nearest rank: the smallest value with at least a fraction q of the samples at or below it.
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

double median(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> s = v;
  std::sort(s.begin(), s.end());
  const std::size_t m = s.size() / 2;
  return s.size() % 2 ? s[m] : 0.5 * (s[m - 1] + s[m]);
}

std::string readFirstLine(const std::string& file, const std::string& prefix = {}) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line))
    if (prefix.empty() || line.rfind(prefix, 0) == 0) return line;
  return {};
}

MachineInfo machineInfo() {
  MachineInfo m;
  std::string cpu = readFirstLine("/proc/cpuinfo", "model name");
  if (auto colon = cpu.find(':'); colon != std::string::npos) cpu = cpu.substr(colon + 2);
  m.cpu = cpu.empty() ? "unknown" : cpu;
  m.hardware_threads = static_cast<int>(std::thread::hardware_concurrency());
  m.load_before = readFirstLine("/proc/loadavg");
#if defined(__clang__)
  m.compiler = std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  m.compiler = std::string("gcc ") + __VERSION__;
#else
  m.compiler = "unknown";
#endif
  m.build_type = PATHDEFORM_BUILD_TYPE;
#ifndef NDEBUG
  m.build_type += " (assertions on)";
#endif
  return m;
}

// --- the measured peak ---------------------------------------------------------------

Peak measurePeak(bool quick) {
  Peak peak;
  peak.size = quick ? 256 : 512;
  peak.kernel = "Eigen dense matrix product C = A B (double), one thread, best of the runs";
  peak.simd = Eigen::SimdInstructionSetsInUse();
  const int s = peak.size;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Mat A(s, s), B(s, s), C(s, s);
  for (int j = 0; j < s; ++j)
    for (int i = 0; i < s; ++i) A(i, j) = U(rng), B(i, j) = U(rng);
  C.noalias() = A * B;  // warm-up
  double best = std::numeric_limits<double>::infinity();
  const int runs = quick ? 5 : 15;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = Clock::now();
    C.noalias() = A * B;
    best = std::min(best, msSince(t0));
  }
  // Keep the product alive so that it is not optimised away.
  if (!std::isfinite(C.sum())) best = std::numeric_limits<double>::quiet_NaN();
  peak.gflops = 2.0 * s * s * static_cast<double>(s) / (best * 1e6);
  return peak;
}

// --- sweeps ----------------------------------------------------------------------------

Polygon box(double x0, double x1, double y0, double y1) {
  return {Vec2(x0, y0), Vec2(x1, y0), Vec2(x1, y1), Vec2(x0, y1)};
}

struct Robot {
  std::string name;
  std::shared_ptr<const KinematicModel> model;
  std::vector<Body> bodies;
};

std::vector<Robot> robots() {
  std::vector<Robot> out;
  for (const ModelDescription& d : builtInModels()) {  // the format's defaults
    std::vector<double> values;
    for (const ModelParameter& p : d.parameters) values.push_back(p.default_value);
    std::shared_ptr<const KinematicModel> model = d.make(values);
    out.push_back({d.name, model, d.default_bodies});
  }
  return out;
}

constexpr double kSweepLength = 8.0;  // S of the sweep paths [m]

/// The spec §14 workload: a straight path of length 8 m, a 0.3 m box on it at (4, 0.3), and
/// M points in all: the box's boundary and uniform clutter over a 100 m x 100 m map around
/// the path (0.01 to 10 points per m^2), most of it far from the path.
std::vector<Vec2> sweepPoints(int M, unsigned seed) {
  std::vector<Vec2> pts = sampleBoundary(box(3.85, 4.15, 0.15, 0.45), 0.045);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> X(-46.0, 54.0), Y(-50.0, 50.0);
  while (static_cast<int>(pts.size()) < M) pts.emplace_back(X(rng), Y(rng));
  pts.resize(static_cast<std::size_t>(std::max(M, 1)));
  return pts;
}

Path sweepPath(const KinematicModel& model, int N) {
  Vec start = Vec::Zero(model.n());
  Vec u(2);
  u << 1.0, 0.0;
  return integrateInputs(model, start, {{u, kSweepLength}}, kSweepLength / N);
}

/// Point visits of the potential at every node: the points within body radius + d_1 of each
/// body's centre, as the potential's radius query finds them.
long countNear(const KinematicModel& model, const std::vector<Body>& bodies, const Path& path,
               const ObstaclePoints& pts, double d1) {
  long count = 0;
  FrameJacobian J(3, model.n());
  for (int j = 0; j < path.sampleCount(); ++j)
    for (const Body& b : bodies) {
      const Pose2 X = model.framePose(b.frame, path.sample(j), J);
      pts.forEachWithin(X.apply(b.center), b.radius + d1, [&](std::size_t) { ++count; });
    }
  return count;
}

SweepEntry timeIteration(const Robot& robot, const std::string& sweep, int N, int q, int M,
                         const BenchSettings& settings) {
  SweepEntry e;
  e.model = robot.name;
  e.sweep = sweep;
  e.N = N, e.q = q, e.M = M;
  DeformationSettings ds;
  ds.fourier_order = q;
  Deformer deformer(*robot.model, robot.bodies, ds);
  const Path initial = sweepPath(*robot.model, N);
  const ObstaclePoints pts(sweepPoints(M, settings.seed + static_cast<unsigned>(M)));
  e.N = initial.cells();
  e.p = FourierBasis(robot.model->k(), q).size();
  e.near = countNear(*robot.model, robot.bodies, initial, pts, ds.d1);

  Path work = initial;
  deformer.prepare(work);
  for (int r = 0; r < 3; ++r) {  // warm-up: caches, branch predictors, the workspace
    work.samples() = initial.samples();
    deformer.iterate(work, pts);
  }
  std::vector<double> times, cpu;
  times.reserve(static_cast<std::size_t>(settings.sweep_repeats));
  cpu.reserve(static_cast<std::size_t>(settings.sweep_repeats));
  const auto start = Clock::now();
  const int min_repeats = std::min(settings.sweep_repeats, 11);
  for (int r = 0; r < settings.sweep_repeats; ++r) {
    work.samples() = initial.samples();  // same size: a copy, no allocation
    const double c0 = threadCpuMs();
    const auto t0 = Clock::now();
    deformer.iterate(work, pts);
    times.push_back(msSince(t0));
    cpu.push_back(threadCpuMs() - c0);
    if (r + 1 >= min_repeats && msSince(start) > 1e3 * settings.sweep_seconds) break;
  }
  e.repeats = static_cast<int>(times.size());
  e.median_ms = median(times);
  e.p99_ms = quantile(times, 0.99);
  e.min_ms = quantile(times, 0.0);
  e.cpu_median_ms = median(cpu);
  e.flops = iterationFlops(robot.model->n(), robot.model->k(), e.N, e.p, e.near);
  e.gflops = e.flops / (e.median_ms * 1e6);
  return e;
}

// --- scenarios -------------------------------------------------------------------------

/// Distance from a point to the polyline of a path's (x, y).
double distanceToPolyline(const Vec2& p, const Path& path) {
  double best = std::numeric_limits<double>::infinity();
  for (int j = 0; j + 1 < path.sampleCount(); ++j) {
    const Vec2 a = path.samples().col(j).head<2>(), b = path.samples().col(j + 1).head<2>();
    const Vec2 ab = b - a;
    const double l2 = ab.squaredNorm();
    const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * ab - p).norm());
  }
  if (path.sampleCount() == 1) best = (path.samples().col(0).head<2>() - p).norm();
  return best;
}

/// Symmetric Hausdorff distance between two paths in (x, y) [m].
double hausdorff(const Path& a, const Path& b) {
  double d = 0.0;
  for (int j = 0; j < a.sampleCount(); ++j)
    d = std::max(d, distanceToPolyline(a.samples().col(j).head<2>(), b));
  for (int j = 0; j < b.sampleCount(); ++j)
    d = std::max(d, distanceToPolyline(b.samples().col(j).head<2>(), a));
  return d;
}

struct Reference {
  std::string name, description;
  io::Scenario scenario;  ///< what was known when the path was planned
  Path initial;
  std::vector<Polygon> unmapped_polygons;  ///< the obstacles not on the map
  std::vector<Vec2> unmapped;  ///< their boundary points, as the deformation sees them
  bool whole_path = false;     ///< deform the whole path at once instead of the reactive loop
  bool simulate = false;       ///< also run the closed loop for what it spends
};

std::vector<Vec2> boundaryPoints(const std::vector<Polygon>& polygons, double spacing) {
  std::vector<Vec2> out;
  for (const Polygon& p : polygons) {
    const std::vector<Vec2> b = sampleBoundary(p, spacing);
    out.insert(out.end(), b.begin(), b.end());
  }
  return out;
}

struct DeformRun {
  double ms = 0.0;
  int iterations = 0, cycles = 0;
  bool success = false;
  std::string status;
  Path result;
  double min_clearance = 0.0;
};

/// The reactive navigator of spec §13 with the robot standing at the start: the unmapped
/// obstacles arrive as one scan, and cycles run until no collision is left ahead.
DeformRun deformReactive(const Reference& ref, const std::vector<Vec2>& known) {
  const io::Scenario& sc = ref.scenario;
  DeformRun run;
  const auto t0 = Clock::now();
  reactive::ReactiveNavigator nav(*sc.model, sc.bodies, sc.settings, sc.reactive, ref.initial, known);
  std::vector<Vec2> scan = ref.unmapped;
  constexpr int kMaxCycles = 200;
  run.status = "max_cycles";
  for (int c = 0; c < kMaxCycles; ++c) {
    const reactive::CycleReport rep = nav.cycle(0.0, 0.0, scan);
    scan.clear();
    ++run.cycles;
    run.iterations += rep.iterations;
    if (rep.blocked) {
      run.status = "blocked (" + to_string(rep.status) + ")";
      break;
    }
    if (!nav.intervalActive() && rep.iterations == 0) {
      run.status = "collision_free";
      run.success = true;
      break;
    }
  }
  run.ms = msSince(t0);
  run.result = nav.path();
  return run;
}

/// Offline: the whole path deformed at once with every obstacle known (`demo --static`).
DeformRun deformWhole(const Reference& ref, const ObstaclePoints& all) {
  const io::Scenario& sc = ref.scenario;
  DeformRun run;
  Path path = ref.initial;
  const auto t0 = Clock::now();
  Deformer deformer(*sc.model, sc.bodies, sc.settings);
  const DeformationResult res = deformer.deform(path, all);
  run.ms = msSince(t0);
  run.iterations = res.iterations;
  run.cycles = 1;
  run.success = res.status == Status::CollisionFree;
  run.status = to_string(res.status);
  run.result = std::move(path);
  return run;
}

ScenarioEntry runScenario(const Reference& ref, const BenchSettings& settings,
                          const Progress& progress) {
  ScenarioEntry e;
  e.name = ref.name;
  e.description = ref.description;
  e.model = ref.scenario.model->name();
  e.samples = ref.initial.sampleCount();
  const std::vector<Vec2> known = ref.scenario.obstaclePoints();
  std::vector<Vec2> everything = known;
  everything.insert(everything.end(), ref.unmapped.begin(), ref.unmapped.end());
  e.points = static_cast<int>(everything.size());
  const ObstaclePoints all(everything);

  std::vector<double> times, cpu;
  DeformRun last;
  for (int r = 0; r < settings.scenario_repeats; ++r) {
    const double c0 = threadCpuMs();
    last = ref.whole_path ? deformWhole(ref, all) : deformReactive(ref, known);
    cpu.push_back(threadCpuMs() - c0);
    times.push_back(last.ms);
  }
  e.deform_cpu_median_ms = median(cpu);
  e.deform_runs = static_cast<int>(times.size());
  e.deform_median_ms = median(times);
  e.deform_p99_ms = quantile(times, 0.99);
  e.iterations = last.iterations;
  e.cycles = last.cycles;
  e.deform_status = last.status;
  // Success is judged independently of the navigator: every sample clear of every point.
  const Deformer judge(*ref.scenario.model, ref.scenario.bodies, ref.scenario.settings);
  double min_clearance = 0.0;
  const int colliding = judge.collidingSamples(last.result, all, &min_clearance);
  e.deform_success = last.success && colliding == 0;
  e.deform_min_clearance = min_clearance;
  e.deform_max_deviation = hausdorff(last.result, ref.initial);
  if (progress) {
    std::ostringstream msg;
    msg << "  " << ref.name << ": deformation " << e.deform_median_ms << " ms (" << e.iterations
        << " iterations, " << e.deform_status << ")";
    progress(msg.str());
  }

  // Replanning from scratch, every obstacle known.
  io::Scenario plan = ref.scenario;
  plan.polygons.insert(plan.polygons.end(), ref.unmapped_polygons.begin(),
                       ref.unmapped_polygons.end());  // obstaclePoints() is now `everything`
  plan.world_obstacles.clear();
  plan.start = ref.initial.front();
  plan.goal = ref.initial.back();
  plan.initial_path = Path();
  e.replan_time_limit = plan.planner.time_limit;
  std::vector<double> ok_times, all_times, deviations, ok_cpu, all_cpu;
  for (int r = 0; r < settings.replan_repeats; ++r) {
    plan.planner.seed = static_cast<unsigned>(r + 1);
    const double c0 = threadCpuMs();
    const auto t0 = Clock::now();
    const planning::PlanResult res = app::planScenario(plan);
    const double ms = msSince(t0);
    (res.status == planning::PlanStatus::Planned ? ok_cpu : all_cpu).push_back(threadCpuMs() - c0);
    all_times.push_back(ms);
    if (res.status == planning::PlanStatus::Planned) {
      ok_times.push_back(ms);
      deviations.push_back(hausdorff(res.path, ref.initial));
    }
  }
  e.replan_runs = static_cast<int>(all_times.size());
  e.replan_successes = static_cast<int>(ok_times.size());
  e.replan_success_rate = e.replan_runs ? double(e.replan_successes) / e.replan_runs : 0.0;
  e.replan_median_all_ms = median(all_times);
  e.replan_median_ms = ok_times.empty() ? e.replan_median_all_ms : median(ok_times);
  e.replan_max_deviation =
      deviations.empty() ? std::numeric_limits<double>::quiet_NaN() : median(deviations);
  all_cpu.insert(all_cpu.end(), ok_cpu.begin(), ok_cpu.end());
  e.replan_cpu_median_ms = ok_cpu.empty() ? median(all_cpu) : median(ok_cpu);
  e.ratio = e.deform_median_ms / e.replan_median_ms;
  e.cpu_ratio = e.deform_cpu_median_ms / e.replan_cpu_median_ms;
  e.speedup = 1.0 / e.ratio;
  if (progress) {
    std::ostringstream msg;
    msg << "  " << ref.name << ": replanning " << e.replan_median_ms << " ms, "
        << e.replan_successes << "/" << e.replan_runs << " planned";
    progress(msg.str());
  }

  if (ref.simulate) {
    io::Scenario sc = ref.scenario;
    sc.initial_path = ref.initial;
    const auto t0 = Clock::now();
    const sim::Trace trace = sim::simulate(app::simulationInput(sc));
    e.has_reactive = true;
    e.reactive_wall_s = msSince(t0) * 1e-3;
    e.reactive_compute_s = trace.compute_time;
    e.reactive_sim_s = trace.t.empty() ? 0.0 : trace.t.back();
    e.reactive_status = to_string(trace.status);
  }
  return e;
}

std::string examplesDir(const BenchSettings& settings) {
  if (!settings.examples_dir.empty()) return settings.examples_dir;
  return std::string(PATHDEFORM_SOURCE_DIR) + "/examples";
}

std::vector<Reference> references(const BenchSettings& settings, const Progress& progress) {
  std::vector<Reference> out;
  {
    Reference r;
    r.name = "corridor_demo";
    r.description =
        "pathdeform demo: trailer, 12 m corridor, 3 pieces of furniture not on the map "
        "(reactive navigator from standstill)";
    r.scenario = io::parseScenario(io::demoScenarioText(), "demo");
    r.initial = r.scenario.initial_path;
    r.unmapped_polygons = r.scenario.world_obstacles;
    r.unmapped = boundaryPoints(r.unmapped_polygons, r.scenario.polygon_spacing);
    r.simulate = true;
    out.push_back(r);
    Reference s = r;
    s.name = "corridor_static";
    s.description = "demo --static: the whole 12 m path deformed at once, furniture known";
    s.whole_path = true;
    s.simulate = false;
    out.push_back(std::move(s));
  }
  const std::string dir = examplesDir(settings);
  {
    Reference r;
    r.name = "stata_car";
    r.description =
        "car on the MIT Stata basement map (Reeds-Shepp plan), 2 boxes not on the map";
    r.scenario = io::loadScenario(dir + "/stata_car.yaml");
    if (progress) progress("  stata_car: planning the initial path on the map");
    const planning::PlanResult plan = app::planScenario(r.scenario);
    if (plan.status != planning::PlanStatus::Planned)
      throw std::runtime_error("stata_car: the initial path could not be planned: " +
                               plan.message);
    r.initial = plan.path;
    r.scenario.initial_path = plan.path;
    r.unmapped_polygons = r.scenario.world_obstacles;
    r.unmapped = boundaryPoints(r.unmapped_polygons, r.scenario.polygon_spacing);
    out.push_back(std::move(r));
  }
  {
    Reference r;
    r.name = "trailer_reverse";
    r.description = "trailer reversing along a curve (paper Fig. 6), 1 box not on the map";
    r.scenario = io::loadScenario(dir + "/trailer_reverse.yaml");
    r.initial = r.scenario.initial_path;
    r.unmapped_polygons = r.scenario.world_obstacles;
    r.unmapped = boundaryPoints(r.unmapped_polygons, r.scenario.polygon_spacing);
    out.push_back(std::move(r));
  }
  return out;
}

// --- the controller's cost per cycle ------------------------------------------------------

/// A closed-loop run driven like sim::simulate (the same controller, laser, noise, localisation
/// and robot, so the same trajectory), with every Controller::update timed on its own. Nothing
/// else is timed: the laser's ray casting, the robot's motion and the estimate are the
/// robot's side. The run ends at the goal, when the controller blocks or refuses its input,
/// or at the scenario's timeout; there is no collision check (sim::simulate has it).
ControllerEntry timeController(const std::string& name, io::Scenario scenario,
                               double cycle_budget = std::numeric_limits<double>::infinity()) {
  scenario.reactive.cycle_budget = cycle_budget;
  const sim::SimulationInput in = app::simulationInput(scenario);
  const KinematicModel& model = *in.model;
  const sim::SimulationSettings& cfg = in.simulation;
  ControllerEntry e;
  e.scenario = name;
  e.model = model.name();
  e.period_s = cfg.dt;
  reactive::Controller controller(
      model, in.bodies, {in.deformation, in.reactive, in.follower, cfg}, in.planned,
      {in.static_points, in.static_solids, in.static_point_extent}, cfg.dt);
  if (in.replanner) controller.setReplanner(in.replanner);
  sim::SensorRig sensors(model, in.lasers);
  std::mt19937 rng(cfg.seed);
  Vec q = in.planned.front();
  Mat B(model.n(), model.n());
  double t = 0.0, travelled = 0.0;
  std::vector<Vec2> scan;
  std::vector<reactive::LaserScan> scans;
  reactive::ControllerInput input;
  reactive::ControllerOutput output;
  const int steps = static_cast<int>(std::ceil(cfg.timeout / cfg.dt));
  std::vector<double> all, cpu, with_scan, without_scan, deforming, control, replanning;
  all.reserve(static_cast<std::size_t>(steps));
  cpu.reserve(static_cast<std::size_t>(steps));
  e.status = "timeout";
  for (int step = 0; step < steps; ++step) {
    input.t = t;
    input.q = in.localization.estimate(q, travelled);
    input.has_scan = sensors.take(t, in.world, q, input.q, rng, scan, scans);
    input.scan = scan;
    input.scans = scans;
    const double c0 = threadCpuMs();
    const auto t0 = Clock::now();
    const reactive::ControllerStatus status = controller.update(input, output);
    const double ms = msSince(t0);
    cpu.push_back(threadCpuMs() - c0);
    all.push_back(ms);
    (input.has_scan ? with_scan : without_scan).push_back(ms);
    if (output.cycle.iterations > 0) deforming.push_back(ms);
    (output.replan.ran ? replanning : control).push_back(ms);
    e.deadline_cycles += output.cycle.deadline;
    if (status != reactive::ControllerStatus::Working &&
        status != reactive::ControllerStatus::Held) {
      e.status = reactive::to_string(status);
      break;
    }
    const Vec2 before = q.head<2>();
    sim::integrate(model, q, output.u, cfg.dt, B);
    for (const auto& b : model.bounds()) q[b.index] = std::clamp(q[b.index], -b.max_abs, b.max_abs);
    travelled += (q.head<2>() - before).norm();
    t += cfg.dt;
  }
  e.simulated_s = t;
  e.cycles = static_cast<int>(all.size());
  e.median_ms = median(all);
  e.p99_ms = quantile(all, 0.99);
  e.max_ms = quantile(all, 1.0);
  e.cpu_median_ms = median(cpu);
  e.cpu_p99_ms = quantile(cpu, 0.99);
  e.cpu_max_ms = quantile(cpu, 1.0);
  e.scan_cycles = static_cast<int>(with_scan.size());
  e.scan_cycles_median_ms = median(with_scan);
  e.scan_cycles_p99_ms = quantile(with_scan, 0.99);
  e.plain_cycles_median_ms = median(without_scan);
  e.deform_cycles = static_cast<int>(deforming.size());
  e.deform_cycles_median_ms = median(deforming);
  e.deform_cycles_max_ms = quantile(deforming, 1.0);
  e.max_share_of_period = e.max_ms / (1e3 * e.period_s);
  e.cycle_budget_s = cycle_budget;
  e.replan_cycles = static_cast<int>(replanning.size());
  e.replan_max_ms = quantile(replanning, 1.0);
  e.control_p99_ms = quantile(control, 0.99);
  e.control_max_ms = quantile(control, 1.0);
  double total_ms = 0.0;
  for (double ms : all) total_ms += ms;
  e.compute_share = t > 0.0 ? 1e-3 * total_ms / t : 0.0;
  return e;
}

/// An example scenario with its initial path planned as `simulate` plans it (on its map, or
/// without one on its first scan).
io::Scenario plannedExample(const BenchSettings& settings, const std::string& name,
                            const Progress& progress) {
  io::Scenario scenario = io::loadScenario(examplesDir(settings) + "/" + name + ".yaml");
  if (scenario.needsPlanning()) {
    if (progress) progress("  " + name + ": planning the initial path");
    const planning::PlanResult plan = app::planScenario(scenario, app::firstScan(scenario));
    if (plan.status != planning::PlanStatus::Planned)
      throw std::runtime_error(name + ": the initial path could not be planned: " + plan.message);
    scenario.initial_path = plan.path;
  }
  return scenario;
}

/// The controller's cost per cycle on the corridor demo and on the depot (a real map: the Nav2
/// depot, a TurtleBot3-sized unicycle, a path planned with OMPL, three boxes not on the map).
std::vector<ControllerEntry> timeControllers(const BenchSettings& settings,
                                             const Progress& progress) {
  std::vector<ControllerEntry> out;
  const auto report = [&](const ControllerEntry& e) {
    if (!progress) return;
    std::ostringstream msg;
    msg << "  " << e.scenario << ": update median " << e.median_ms << " ms, p99 " << e.p99_ms
        << " ms, max " << e.max_ms << " ms over " << e.cycles << " cycles (" << e.status << ")";
    progress(msg.str());
  };
  const io::Scenario demo = io::parseScenario(io::demoScenarioText(), "demo");
  out.push_back(timeController("corridor_demo", demo));
  report(out.back());
  // The same with a deadline of a quarter of the 20 ms period (reactive.cycle_budget).
  out.push_back(timeController("corridor_demo_budget", demo, 0.005));
  report(out.back());
  // Long paths: the demo's corridor and furniture with the path (and the walls) 200 m long,
  // against the same 12 m long, both timed over the first 25 s (the furniture, the deforming).
  for (const int length : {12, 200}) {
    std::string text = io::demoScenarioText();
    const auto replace = [&text](const std::string& from, const std::string& to) {
      for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
        text.replace(at, from.size(), to);
    };
    replace("length: 12.0}", "length: " + std::to_string(length) + ".0}");
    replace("12.4", std::to_string(length) + ".4");
    replace("timeout: 120.0", "timeout: 25.0");
    out.push_back(timeController("path_" + std::to_string(length) + "m_25s",
                                 io::parseScenario(text, "long path")));
    report(out.back());
  }
  std::vector<std::string> examples = {"depot_unicycle"};
  if (!settings.quick)
    examples.insert(examples.end(),
                    {"willow_trailer", "stata_car", "intel_unicycle", "barn_world_150"});
  for (const std::string& name : examples) {
    const io::Scenario example = plannedExample(settings, name, progress);
    out.push_back(timeController(name, example));
    report(out.back());
    if (settings.quick) continue;
    out.push_back(timeController(name + "_budget", example, 0.005));
    report(out.back());
  }
  return out;
}

void addTargets(BenchReport& report) {
  auto sweep = [&](const std::string& model, int N, int q, int M) -> const SweepEntry* {
    for (const SweepEntry& e : report.sweeps)
      if (e.model == model && e.N == N && e.q == q && e.M == M) return &e;
    return nullptr;
  };
  if (const SweepEntry* e = sweep("trailer", 200, 5, 1000))
    report.targets.push_back({"trailer iteration, N=200 q=5 M=1000 (aim 0.2)", e->median_ms, 1.0,
                              "ms", e->median_ms < 1.0});
  if (const SweepEntry* e = sweep("trailer", 200, 5, 100000))
    report.targets.push_back({"trailer iteration, N=200 q=5 M=100000", e->median_ms, 2.0, "ms",
                              e->median_ms < 2.0});
  for (const ScenarioEntry& s : report.scenarios) {
    if (s.name == "corridor_demo")
      report.targets.push_back({"corridor demo cleared", s.deform_median_ms, 20.0, "ms",
                                s.deform_success && s.deform_median_ms < 20.0});
    report.targets.push_back({s.name + ": replanning / deformation", s.speedup, 10.0, "x",
                              s.deform_success && s.speedup >= 10.0});
  }
}

}  // namespace

double iterationFlops(int n_, int k_, int N_, int p_, long near) {
  const double n = n_, k = k_, N = N_, p = p_, m = n * (N + 1);
  const double cells = N * ((16.0 / 3.0) * n * n * n + 6.0 * n * n     // 1. LU, solves, A
                            + 2.0 * n * n + 2.0 * n * (n - k)           // 2. eta_1
                            + 2.0 * n * n * p + 2.0 * n * k * p);       // 3. E_i
  const double nodes = (N + 1) * (2.0 * n * p + n * p + 8.0 * n         // 5. mu, W, tangent
                                  + 4.0 * n * p + 10.0 * n);            // 9. eta, 11. update
  const double qr = 2.0 * m * p * p - (2.0 / 3.0) * p * p * p;           // 6. Householder QR
  const double small = p * p * n + 14.0 * p * n * n + 6.0 * p * p;      // 7-8. SVD, lambda
  const double points = static_cast<double>(near) * ((80.0 + 6.0 * n)   // 4. potential
                                                     + 60.0);           // stop test
  return cells + nodes + qr + small + points;
}

BenchSettings quickSettings() {
  BenchSettings s;
  s.quick = true;
  s.sweep_seconds = 0.04;
  s.sweep_repeats = 40;
  s.scenario_repeats = 3;
  s.replan_repeats = 2;
  return s;
}

BenchReport runBench(const BenchSettings& settings, const Progress& progress) {
  const auto t0 = Clock::now();
  BenchReport report;
  report.quick = settings.quick;
  report.machine = machineInfo();
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };

  say("peak: dense matrix product");
  report.peak = measurePeak(settings.quick);

  const std::vector<int> Ns = settings.quick ? std::vector<int>{100, 500, 2000}
                                             : std::vector<int>{100, 200, 500, 1000, 2000};
  const std::vector<int> qs =
      settings.quick ? std::vector<int>{1, 5, 10} : std::vector<int>{1, 2, 3, 5, 7, 10};
  const std::vector<int> Ms = settings.quick ? std::vector<int>{100, 1000, 100000}
                                             : std::vector<int>{100, 1000, 10000, 100000};
  for (const Robot& robot : robots()) {
    say("sweeps: " + robot.name);
    for (int N : Ns) report.sweeps.push_back(timeIteration(robot, "N", N, 5, 1000, settings));
    for (int q : qs) report.sweeps.push_back(timeIteration(robot, "q", 200, q, 1000, settings));
    for (int M : Ms) report.sweeps.push_back(timeIteration(robot, "M", 200, 5, M, settings));
  }
  for (SweepEntry& e : report.sweeps) e.fraction_of_peak = e.gflops / report.peak.gflops;

  say("reference scenarios");
  for (const Reference& ref : references(settings, progress))
    report.scenarios.push_back(runScenario(ref, settings, progress));

  say("controller: the cost of one update in closed-loop runs");
  report.controller = timeControllers(settings, progress);

  addTargets(report);
  report.notes.push_back(
      "Timings share the machine with whatever else runs (see machine.load_before/after); "
      "ratios are measured in the same process and are the robust figures.");
  report.machine.load_after = readFirstLine("/proc/loadavg");
  report.total_seconds = msSince(t0) * 1e-3;
  return report;
}

// --- output ----------------------------------------------------------------------------

namespace {
nlohmann::json number(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}
}  // namespace

nlohmann::json benchJson(const BenchReport& r) {
  nlohmann::json j;
  j["schema_version"] = 1;
  j["quick"] = r.quick;
  j["total_seconds"] = number(r.total_seconds);
  j["machine"] = {{"cpu", r.machine.cpu},
                  {"hardware_threads", r.machine.hardware_threads},
                  {"load_before", r.machine.load_before},
                  {"load_after", r.machine.load_after},
                  {"compiler", r.machine.compiler},
                  {"build_type", r.machine.build_type}};
  j["build_type"] = r.machine.build_type;
  j["peak"] = {{"gflops", number(r.peak.gflops)},
               {"size", r.peak.size},
               {"kernel", r.peak.kernel},
               {"simd", r.peak.simd}};
  nlohmann::json sweeps = nlohmann::json::array();
  for (const SweepEntry& e : r.sweeps)
    sweeps.push_back({{"model", e.model},
                      {"sweep", e.sweep},
                      {"N", e.N},
                      {"q", e.q},
                      {"p", e.p},
                      {"M", e.M},
                      {"near", e.near},
                      {"repeats", e.repeats},
                      {"median_ms", number(e.median_ms)},
                      {"p99_ms", number(e.p99_ms)},
                      {"min_ms", number(e.min_ms)},
                      {"cpu_median_ms", number(e.cpu_median_ms)},
                      {"flops", number(e.flops)},
                      {"gflops", number(e.gflops)},
                      {"fraction_of_peak", number(e.fraction_of_peak)}});
  j["sweeps"] = std::move(sweeps);
  nlohmann::json scenarios = nlohmann::json::array();
  for (const ScenarioEntry& s : r.scenarios) {
    nlohmann::json e = {
        {"name", s.name},
        {"model", s.model},
        {"description", s.description},
        {"samples", s.samples},
        {"points", s.points},
        {"deform",
         {{"median_ms", number(s.deform_median_ms)},
          {"cpu_median_ms", number(s.deform_cpu_median_ms)},
          {"p99_ms", number(s.deform_p99_ms)},
          {"runs", s.deform_runs},
          {"iterations", s.iterations},
          {"cycles", s.cycles},
          {"success", s.deform_success},
          {"status", s.deform_status},
          {"max_deviation", number(s.deform_max_deviation)},
          {"min_clearance", number(s.deform_min_clearance)}}},
        {"replan",
         {{"median_ms", number(s.replan_median_ms)},
          {"cpu_median_ms", number(s.replan_cpu_median_ms)},
          {"median_all_ms", number(s.replan_median_all_ms)},
          {"runs", s.replan_runs},
          {"successes", s.replan_successes},
          {"success_rate", number(s.replan_success_rate)},
          {"max_deviation", number(s.replan_max_deviation)},
          {"time_limit_s", number(s.replan_time_limit)}}},
        {"ratio", number(s.ratio)},
        {"cpu_ratio", number(s.cpu_ratio)},
        {"speedup", number(s.speedup)},
    };
    if (s.has_reactive)
      e["reactive_loop"] = {{"compute_s", number(s.reactive_compute_s)},
                            {"wall_s", number(s.reactive_wall_s)},
                            {"simulated_s", number(s.reactive_sim_s)},
                            {"status", s.reactive_status}};
    scenarios.push_back(std::move(e));
  }
  j["scenarios"] = std::move(scenarios);
  nlohmann::json controller = nlohmann::json::array();
  for (const ControllerEntry& c : r.controller)
    controller.push_back({{"scenario", c.scenario},
                          {"model", c.model},
                          {"period_s", number(c.period_s)},
                          {"simulated_s", number(c.simulated_s)},
                          {"status", c.status},
                          {"cycles", c.cycles},
                          {"median_ms", number(c.median_ms)},
                          {"p99_ms", number(c.p99_ms)},
                          {"max_ms", number(c.max_ms)},
                          {"cpu_median_ms", number(c.cpu_median_ms)},
                          {"cpu_p99_ms", number(c.cpu_p99_ms)},
                          {"cpu_max_ms", number(c.cpu_max_ms)},
                          {"scan_cycles", c.scan_cycles},
                          {"scan_cycles_median_ms", number(c.scan_cycles_median_ms)},
                          {"scan_cycles_p99_ms", number(c.scan_cycles_p99_ms)},
                          {"plain_cycles_median_ms", number(c.plain_cycles_median_ms)},
                          {"deform_cycles", c.deform_cycles},
                          {"deform_cycles_median_ms", number(c.deform_cycles_median_ms)},
                          {"deform_cycles_max_ms", number(c.deform_cycles_max_ms)},
                          {"max_share_of_period", number(c.max_share_of_period)},
                          {"cycle_budget_s", number(c.cycle_budget_s)},
                          {"deadline_cycles", c.deadline_cycles},
                          {"replan_cycles", c.replan_cycles},
                          {"replan_max_ms", number(c.replan_max_ms)},
                          {"control_p99_ms", number(c.control_p99_ms)},
                          {"control_max_ms", number(c.control_max_ms)},
                          {"compute_share", number(c.compute_share)}});
  j["controller"] = std::move(controller);
  nlohmann::json targets = nlohmann::json::array();
  for (const TargetCheck& t : r.targets)
    targets.push_back({{"name", t.name},
                       {"value", number(t.value)},
                       {"limit", number(t.limit)},
                       {"unit", t.unit},
                       {"met", t.met}});
  j["targets"] = std::move(targets);
  j["notes"] = r.notes;
  return j;
}

std::string benchTable(const BenchReport& r) {
  std::ostringstream out;
  char line[256];
  out << "machine: " << r.machine.cpu << ", " << r.machine.hardware_threads << " threads, load "
      << r.machine.load_before << " -> " << r.machine.load_after << "\n";
  out << "build: " << r.machine.build_type << ", " << r.machine.compiler << "\n";
  std::snprintf(line, sizeof line, "peak: %.2f GFLOP/s (%s, %dx%d, %s)\n\n", r.peak.gflops,
                "Eigen GEMM", r.peak.size, r.peak.size, r.peak.simd.c_str());
  out << line;
  out << "one deformation iteration (Deformer::iterate)\n";
  std::snprintf(line, sizeof line, "%-9s %-5s %5s %3s %4s %7s %8s %9s %9s %9s %9s %7s %6s\n",
                "model", "sweep", "N", "q", "p", "M", "near", "median ms", "p99 ms", "cpu ms",
                "MFLOP", "GFLOP/s", "%peak");
  out << line;
  for (const SweepEntry& e : r.sweeps) {
    std::snprintf(line, sizeof line,
                  "%-9s %-5s %5d %3d %4d %7d %8ld %9.4f %9.4f %9.4f %9.3f %7.2f %6.1f\n",
                  e.model.c_str(), e.sweep.c_str(), e.N, e.q, e.p, e.M, e.near, e.median_ms,
                  e.p99_ms, e.cpu_median_ms, e.flops * 1e-6, e.gflops,
                  100.0 * e.fraction_of_peak);
    out << line;
  }
  out << "\ntime to a collision-free path: deformation against OMPL replanning from scratch\n";
  std::snprintf(line, sizeof line, "%-16s %6s %6s %10s %8s %5s %4s %7s %10s %10s %6s %7s %8s %8s\n",
                "scenario", "samples", "points", "deform ms", "cpu ms", "iters", "ok", "dev m",
                "replan ms", "cpu ms", "ok", "dev m", "speedup", "cpu x");
  out << line;
  for (const ScenarioEntry& s : r.scenarios) {
    char ok[16];
    std::snprintf(ok, sizeof ok, "%d/%d", s.replan_successes, s.replan_runs);
    std::snprintf(line, sizeof line,
                  "%-16s %6d %6d %10.2f %8.2f %5d %4s %7.3f %10.1f %10.1f %6s %7.3f %8.1f %8.1f\n",
                  s.name.c_str(), s.samples, s.points, s.deform_median_ms,
                  s.deform_cpu_median_ms, s.iterations, s.deform_success ? "yes" : "no",
                  s.deform_max_deviation, s.replan_median_ms, s.replan_cpu_median_ms, ok,
                  s.replan_max_deviation, s.speedup, 1.0 / s.cpu_ratio);
    out << line;
  }
  for (const ScenarioEntry& s : r.scenarios)
    if (s.has_reactive) {
      std::snprintf(line, sizeof line,
                    "%s closed loop: %.3f s of deformation compute, %.1f s wall, %.1f s driven "
                    "(%s)\n",
                    s.name.c_str(), s.reactive_compute_s, s.reactive_wall_s, s.reactive_sim_s,
                    s.reactive_status.c_str());
      out << line;
    }
  out << "\none control cycle (reactive::Controller::update) in a closed-loop run\n";
  std::snprintf(line, sizeof line,
                "%-16s %-9s %6s %9s %8s %8s %8s %8s %6s %9s %9s %9s %7s %8s %8s\n", "scenario",
                "model", "cycles", "median ms", "p99 ms", "max ms", "cpu p99", "cpu max", "scans",
                "scan med", "scan p99", "plain med", "deform", "def med", "def max");
  out << line;
  for (const ControllerEntry& c : r.controller) {
    std::snprintf(line, sizeof line,
                  "%-16s %-9s %6d %9.4f %8.3f %8.3f %8.3f %8.3f %6d %9.4f %9.3f %9.4f %7d %8.3f "
                  "%8.3f\n",
                  c.scenario.c_str(), c.model.c_str(), c.cycles, c.median_ms, c.p99_ms, c.max_ms,
                  c.cpu_p99_ms, c.cpu_max_ms, c.scan_cycles, c.scan_cycles_median_ms,
                  c.scan_cycles_p99_ms, c.plain_cycles_median_ms, c.deform_cycles,
                  c.deform_cycles_median_ms, c.deform_cycles_max_ms);
    out << line;
  }
  for (const ControllerEntry& c : r.controller) {
    std::snprintf(line, sizeof line,
                  "%s: %.1f s driven (%s), period %.0f ms, the slowest update %.0f %% of it; "
                  "without the %d replanning cycles (max %.1f ms): p99 %.3f ms, max %.3f ms; "
                  "compute %.2f %% of the driven time",
                  c.scenario.c_str(), c.simulated_s, c.status.c_str(), 1e3 * c.period_s,
                  100.0 * c.max_share_of_period, c.replan_cycles, c.replan_max_ms,
                  c.control_p99_ms, c.control_max_ms, 100.0 * c.compute_share);
    out << line;
    if (std::isfinite(c.cycle_budget_s)) {
      std::snprintf(line, sizeof line, "; cycle budget %.1f ms, the deadline stopped %d cycles",
                    1e3 * c.cycle_budget_s, c.deadline_cycles);
      out << line;
    }
    out << "\n";
  }
  out << "\ntargets (informative)\n";
  for (const TargetCheck& t : r.targets) {
    std::snprintf(line, sizeof line, "  %-52s %10.3f %-2s (limit %g) %s\n", t.name.c_str(),
                  t.value, t.unit.c_str(), t.limit, t.met ? "met" : "NOT met");
    out << line;
  }
  std::snprintf(line, sizeof line, "\ntotal %.1f s%s\n", r.total_seconds, r.quick ? " (quick)" : "");
  out << line;
  return out.str();
}

std::vector<std::string> writeBenchFigures(const BenchReport& r, const std::string& dir) {
  render::BenchFigureData data;
  for (const std::string& sweep : {std::string("N"), std::string("q"), std::string("M")}) {
    render::BenchScalingPanel panel;
    panel.title = sweep == "N"   ? "path samples N (q = 5, M = 1000)"
                  : sweep == "q" ? "Fourier order q (N = 200, M = 1000)"
                                 : "obstacle points M (N = 200, q = 5)";
    panel.x_label = sweep == "N" ? "N (cells)" : sweep == "q" ? "q" : "M (points)";
    for (const Robot& robot : robots()) {
      render::BenchSeries series;
      series.label = robot.name;
      for (const SweepEntry& e : r.sweeps) {
        if (e.model != robot.name || e.sweep != sweep) continue;
        series.x.push_back(sweep == "N" ? e.N : sweep == "q" ? e.q : e.M);
        series.median_ms.push_back(e.median_ms);
        series.p99_ms.push_back(e.p99_ms);
      }
      if (!series.x.empty()) panel.series.push_back(std::move(series));
    }
    data.scaling.push_back(std::move(panel));
  }
  for (const ScenarioEntry& s : r.scenarios)
    data.scenarios.push_back({s.name, s.deform_median_ms, s.replan_median_ms, s.deform_success,
                              s.replan_success_rate});
  data.peak_gflops = r.peak.gflops;
  return render::writeBenchFigures(data, dir);
}

}  // namespace pathdeform::bench
