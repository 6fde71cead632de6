// Campaign runner: parallel runs, the independent re-check, statistics, failing cases.

#include "pathdeform/campaign/campaign.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "pathdeform/app/run.hpp"
#include "pathdeform/deformer.hpp"
#include "pathdeform/path.hpp"
#include "pathdeform/sim/simulation.hpp"

namespace pathdeform::campaign {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// What running a scenario gives, before checking: the same calls as `pathdeform deform` and
// `pathdeform simulate` make, so that a saved scenario reproduces the run.
struct RunOutput {
  std::string status;
  std::string message;
  bool success = false;
  int iterations = 0;
  double compute_time = 0.0;
  Path path;        // deform: the deformed path
  sim::Trace trace;  // closed loop
};

RunOutput runScenario(const io::Scenario& scenario, CaseKind kind) {
  RunOutput out;
  const auto t0 = Clock::now();
  if (kind == CaseKind::Deform) {
    Deformer deformer(*scenario.model, scenario.bodies, scenario.settings);
    const ObstaclePoints obstacles = app::knownObstacles(scenario);
    out.path = scenario.initial_path;
    const DeformationResult r = deformer.deform(out.path, obstacles);
    out.status = to_string(r.status);
    out.message = r.message;
    out.success = r.status == Status::CollisionFree;
    out.iterations = r.iterations;
  } else {
    out.trace = sim::simulate(app::simulationInput(scenario));
    out.status = sim::to_string(out.trace.status);
    out.message = out.trace.message;
    out.success = out.trace.status == sim::SimStatus::GoalReached;
    for (const auto& e : out.trace.deformations) out.iterations += e.iterations;
  }
  out.compute_time = seconds(t0, Clock::now());
  return out;
}

std::string format(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

void writeText(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.parent_path() / ("." + file.filename().string() + ".tmp");
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error(tmp.string() + ": cannot write file");
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) throw std::runtime_error(file.string() + ": cannot write file (" + ec.message() + ")");
}

}  // namespace

void parallelFor(int n, int threads, const std::function<void(int)>& fn) {
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (int i = next++; i < n; i = next++) {
      try {
        fn(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min(threads, n); ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

namespace {

std::string hex(std::uint64_t v) {
  char buffer[24];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(v));
  return buffer;
}

// --- what a closed-loop run did --------------------------------------------------------------

constexpr double kStillStep = 1e-3;  // a driven step shorter than this carries no direction [m]

// Configuration at time `at` of a trajectory (linear between samples, angles the short way).
Vec configurationAt(const Mat& q, const std::vector<double>& t, double at, const KinematicModel& m) {
  const auto T = static_cast<Eigen::Index>(t.size());
  if (T == 0) return {};
  Eigen::Index j = std::upper_bound(t.begin(), t.end(), at) - t.begin() - 1;
  j = std::clamp<Eigen::Index>(j, 0, T - 1);
  if (j + 1 >= T || t[static_cast<std::size_t>(j) + 1] <= t[static_cast<std::size_t>(j)])
    return q.col(j);
  const double a = std::clamp((at - t[static_cast<std::size_t>(j)]) /
                                  (t[static_cast<std::size_t>(j) + 1] - t[static_cast<std::size_t>(j)]),
                              0.0, 1.0);
  Vec d = q.col(j + 1) - q.col(j);
  for (const int i : m.angleCoordinates()) d[i] = std::remainder(d[i], 2.0 * M_PI);
  return q.col(j) + a * d;
}

// Whether the robot was driving backward at time `at`: the sign of its last step that moved
// frame 0 by kStillStep at least, along its heading.
bool reversingAt(const Mat& q, const std::vector<double>& t, double at) {
  Eigen::Index j = std::upper_bound(t.begin(), t.end(), at) - t.begin();
  j = std::min<Eigen::Index>(j, q.cols() - 1);
  for (; j >= 1; --j) {
    const Vec2 step(q(0, j) - q(0, j - 1), q(1, j) - q(1, j - 1));
    if (step.norm() < kStillStep) continue;
    return step.dot(Vec2(std::cos(q(2, j - 1)), std::sin(q(2, j - 1)))) < 0.0;
  }
  return false;
}

// What a footprint at q is nearest to: "box", an obstacle the robot did not know (a true
// polygon or point not among the scenario's known ones), or "wall", a known one (a known
// polygon or point, or a map wall: the polygons past the first `truth_polygons`).
std::string nearestObstacle(const check::Robot& robot, const check::World& world,
                            std::size_t truth_polygons, const io::Scenario& sc, ConstVecRef q) {
  double unknown = std::numeric_limits<double>::infinity(), known = unknown;
  for (const check::Polygon2& fp : check::placeFootprints(robot, q)) {
    for (std::size_t k = 0; k < world.polygons.size(); ++k) {
      const check::Polygon2& p = world.polygons[k];
      const bool is_known = k >= truth_polygons ||
                            std::find(sc.polygons.begin(), sc.polygons.end(), p) != sc.polygons.end();
      (is_known ? known : unknown) = std::min(is_known ? known : unknown, check::polygonDistance(fp, p));
    }
    for (const Vec2& p : world.points) {
      const bool is_known = std::find(sc.points.begin(), sc.points.end(), p) != sc.points.end();
      (is_known ? known : unknown) = std::min(is_known ? known : unknown, check::pointPolygonDistance(fp, p));
    }
  }
  return unknown <= known ? "box" : "wall";
}

// --- a shard's case records (DIR/cases.jsonl), everything campaignJson needs ---------------

constexpr const char* kCasesFile = "cases.jsonl";

// JSON has no NaN or infinity: they are written as strings. Finite doubles round-trip exactly
// (nlohmann writes the shortest representation that reads back to the same double).
json number(double v) {
  if (std::isfinite(v)) return v;
  return std::isnan(v) ? "nan" : v > 0 ? "inf" : "-inf";
}

double numberFrom(const json& j) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const std::string& t = j.get_ref<const std::string&>();
    if (t == "nan") return std::numeric_limits<double>::quiet_NaN();
    if (t == "inf") return std::numeric_limits<double>::infinity();
    if (t == "-inf") return -std::numeric_limits<double>::infinity();
  }
  throw MergeError("not a number: " + j.dump());
}

json invariantRecord(const check::Invariant& i) {
  return {{"value", number(i.value)}, {"bound", number(i.bound)}, {"passed", i.passed}};
}

check::Invariant invariantFrom(const json& j) {
  check::Invariant i;
  i.value = numberFrom(j.at("value"));
  i.bound = numberFrom(j.at("bound"));
  i.passed = j.at("passed").get<bool>();
  return i;
}

json caseRecord(const CaseResult& r) {
  const check::CheckReport& c = r.check;
  return {{"model", r.model},
          {"index", r.index},
          {"seed", hex(r.seed)},
          {"kind", to_string(r.kind)},
          {"status", r.status},
          {"success", r.success},
          {"false_success", r.false_success},
          {"invariant_violation", r.invariant_violation},
          {"outside_bounds", r.outside_bounds},
          {"iterations", r.iterations},
          {"compute_time", number(r.compute_time)},
          {"obstacles_on_path", r.obstacles_on_path},
          {"reference_clearance", number(r.reference_clearance)},
          {"message", r.message},
          {"map", r.map},
          {"sensors", r.sensors},
          {"collision", r.collision},
          {"collision_with", r.collision_with},
          {"collision_reversing", r.collision_reversing},
          {"cusps_initial", r.cusps_initial},
          {"cusps_final", r.cusps_final},
          {"cusps_driven", r.cusps_driven},
          {"driven", number(r.driven)},
          {"driven_backward", number(r.driven_backward)},
          {"generate_time", number(r.generate_time)},
          {"rejected", r.rejected},
          {"plan_time", number(r.plan_time)},
          {"scenario", r.generated != nullptr},
          {"file", r.file},
          {"reproduced", r.reproduced},
          {"check",
           {{"collision_free", c.collision_free},
            {"samples_checked", c.samples_checked},
            {"colliding_samples", c.colliding_samples},
            {"min_clearance", number(c.min_clearance)},
            {"first_collision", number(c.first_collision)},
            {"finite", c.finite},
            {"endpoints", invariantRecord(c.endpoints)},
            {"deviation", invariantRecord(c.deviation)},
            {"steering", invariantRecord(c.steering)},
            {"hitch", invariantRecord(c.hitch)},
            {"violations", c.violations}}}};
}

// A case record; `has_scenario` tells whether the shard could have written its file.
CaseResult caseFrom(const json& j, bool& has_scenario) {
  CaseResult r;
  r.model = j.at("model").get<std::string>();
  r.index = j.at("index").get<int>();
  r.seed = std::stoull(j.at("seed").get<std::string>(), nullptr, 16);
  const std::string kind = j.at("kind").get<std::string>();
  if (kind != "deform" && kind != "closed_loop" && kind != "real_map")
    throw MergeError("unknown kind \"" + kind + "\"");
  r.kind = kind == "deform"        ? CaseKind::Deform
           : kind == "closed_loop" ? CaseKind::ClosedLoop
                                   : CaseKind::RealMap;
  r.status = j.at("status").get<std::string>();
  r.success = j.at("success").get<bool>();
  r.false_success = j.at("false_success").get<bool>();
  r.invariant_violation = j.at("invariant_violation").get<bool>();
  r.outside_bounds = j.at("outside_bounds").get<bool>();
  r.iterations = j.at("iterations").get<int>();
  r.compute_time = numberFrom(j.at("compute_time"));
  r.obstacles_on_path = j.at("obstacles_on_path").get<int>();
  r.reference_clearance = numberFrom(j.at("reference_clearance"));
  r.message = j.at("message").get<std::string>();
  r.map = j.at("map").get<std::string>();
  r.sensors = j.at("sensors").get<int>();
  r.collision = j.at("collision").get<bool>();
  r.collision_with = j.at("collision_with").get<std::string>();
  r.collision_reversing = j.at("collision_reversing").get<bool>();
  r.cusps_initial = j.at("cusps_initial").get<int>();
  r.cusps_final = j.at("cusps_final").get<int>();
  r.cusps_driven = j.at("cusps_driven").get<int>();
  r.driven = numberFrom(j.at("driven"));
  r.driven_backward = numberFrom(j.at("driven_backward"));
  r.generate_time = numberFrom(j.at("generate_time"));
  r.rejected = j.at("rejected").get<std::map<std::string, int>>();
  r.plan_time = numberFrom(j.at("plan_time"));
  has_scenario = j.at("scenario").get<bool>();
  r.file = j.at("file").get<std::string>();
  r.reproduced = j.at("reproduced").get<int>();
  const json& c = j.at("check");
  r.check.collision_free = c.at("collision_free").get<bool>();
  r.check.samples_checked = c.at("samples_checked").get<int>();
  r.check.colliding_samples = c.at("colliding_samples").get<int>();
  r.check.min_clearance = numberFrom(c.at("min_clearance"));
  r.check.first_collision = numberFrom(c.at("first_collision"));
  r.check.finite = c.at("finite").get<bool>();
  r.check.endpoints = invariantFrom(c.at("endpoints"));
  r.check.deviation = invariantFrom(c.at("deviation"));
  r.check.steering = invariantFrom(c.at("steering"));
  r.check.hitch = invariantFrom(c.at("hitch"));
  r.check.violations = c.at("violations").get<std::vector<std::string>>();
  return r;
}

// Creates DIR/failures and removes the failure files of an earlier campaign in the same
// directory, which would be mistaken for ours.
void removeOldFailureFiles(const fs::path& failures) {
  fs::create_directories(failures);
  for (const auto& entry : fs::directory_iterator(failures)) {
    const std::string name = entry.path().filename().string();
    for (const std::string& m : campaignModels())
      if (name.rfind(m + "_", 0) == 0 && entry.path().extension() == ".yaml" &&
          name.find_first_not_of("0123456789", m.size() + 1) == name.size() - 5)
        fs::remove(entry.path());
  }
}

void checkSettings(const CampaignSettings& settings) {
  if (settings.models.empty()) throw std::invalid_argument("campaign: no model");
  for (const std::string& m : settings.models)
    if (std::find(campaignModels().begin(), campaignModels().end(), m) == campaignModels().end())
      throw std::invalid_argument("campaign: unknown model \"" + m + "\"");
  if (settings.count < 1 || settings.count > 10'000'000)
    throw std::invalid_argument("campaign: count must be in [1, 10000000] (got " +
                                std::to_string(settings.count) + ")");
  if (settings.threads < 0) throw std::invalid_argument("campaign: threads must be >= 0");
  if (settings.max_failure_files < 0)
    throw std::invalid_argument("campaign: max_failure_files must be >= 0");
  const GeneratorSettings& g = settings.generator;
  if (g.closed_loop_every < 0 || g.real_map_every < 0)
    throw std::invalid_argument("campaign: closed_loop_every and real_map_every must be >= 0");
  if (!(g.real_map_plan_time > 0.0 && g.real_map_plan_time <= 3600.0))
    throw std::invalid_argument("campaign: real_map_plan_time must be in (0, 3600] s");
  if (g.real_map_plan_iterations < 0 || g.real_map_plan_iterations > 1'000'000'000)
    throw std::invalid_argument("campaign: real_map_plan_iterations must be in [0, 1e9]");
  if (g.real_map_every > 0 && g.maps.empty())
    throw std::invalid_argument("campaign: real-map cases (real_map_every " +
                                std::to_string(g.real_map_every) + ") need maps");
  const Shard& sh = settings.shard;
  if (sh.count < 0 || (sh.active() && (sh.index < 1 || sh.index > sh.count)))
    throw std::invalid_argument("campaign: shard " + std::to_string(sh.index) + "/" +
                                std::to_string(sh.count) + " does not exist (1 <= K <= N)");
}

}  // namespace

Shard parseShard(const std::string& text) {
  const auto slash = text.find('/');
  const auto bad = [&] {
    return std::invalid_argument("shard \"" + text +
                                 "\": expected K/N with 1 <= K <= N <= 100000, e.g. 2/6");
  };
  if (slash == std::string::npos) throw bad();
  const std::string k = text.substr(0, slash), n = text.substr(slash + 1);
  const auto digits = [](const std::string& d) {
    return !d.empty() && d.size() <= 6 && d.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!digits(k) || !digits(n)) throw bad();
  Shard shard{std::stoi(k), std::stoi(n)};
  if (shard.count < 1 || shard.count > 100'000 || shard.index < 1 || shard.index > shard.count)
    throw bad();
  return shard;
}

std::vector<int> shardCases(const CampaignSettings& settings) {
  const int total = static_cast<int>(settings.models.size()) * settings.count;
  std::vector<int> mine;
  const Shard& sh = settings.shard;
  if (!sh.active()) {
    mine.resize(static_cast<std::size_t>(total));
    for (int t = 0; t < total; ++t) mine[static_cast<std::size_t>(t)] = t;
    return mine;
  }
  mine.reserve(static_cast<std::size_t>(total / sh.count + 2));
  // The cases of each kind are dealt out in turn, the kinds counted apart.
  long long dealt[3] = {0, 0, 0};
  for (int t = 0; t < total; ++t) {
    const int kind = static_cast<int>(caseKind(t % settings.count, settings.generator));
    if (dealt[kind]++ % sh.count == sh.index - 1) mine.push_back(t);
  }
  return mine;
}

CaseResult runCase(const GeneratedCase& g, const check::CheckSettings& settings) {
  CaseResult r;
  r.model = g.model;
  r.index = g.index;
  r.seed = g.seed;
  r.kind = g.kind;
  r.obstacles_on_path = g.obstacles_on_path;
  r.reference_clearance = g.reference_clearance;
  r.map = g.map;
  r.sensors = static_cast<int>(g.scenario.sensors.size());
  r.rejected = g.rejected;
  r.plan_time = g.plan_time;
  const io::Scenario& sc = g.scenario;
  const RunOutput out = runScenario(sc, g.kind);
  r.status = out.status;
  r.message = out.message;
  r.success = out.success;
  r.iterations = out.iterations;
  r.compute_time = out.compute_time;
  const check::Robot robot = check::describe(*sc.model, sc.bodies);
  const KinematicModel& model = *sc.model;
  if (sc.initial_path.sampleCount() >= 2)
    r.cusps_initial = pathMotion(model, sc.initial_path).cusps;
  if (g.kind == CaseKind::Deform) {
    r.check = check::checkPath(robot, g.truth, out.path, sc.initial_path, settings);
    if (out.path.sampleCount() >= 2) r.cusps_final = pathMotion(model, out.path).cusps;
  } else {
    const sim::Trace& tr = out.trace;
    // The true world, the map's walls included (the checker knows no grid: its occupied
    // cells are polygons).
    const check::World world = checkedWorld(g, robot, tr.q, settings.clearance_cap);
    r.check = check::checkTrajectory(robot, world, tr.q, tr.t, sc.initial_path.front(),
                                     sc.simulation.speed, settings);
    if (tr.final_path.sampleCount() >= 2) r.cusps_final = pathMotion(model, tr.final_path).cusps;
    if (tr.q.cols() >= 2 && tr.q.allFinite()) {
      const PathMotion driven =
          pathMotion(model, Path(static_cast<double>(tr.q.cols() - 1), tr.q), kStillStep);
      r.cusps_driven = driven.cusps;
      r.driven = driven.length;
      r.driven_backward = driven.reversed_length;
    }
    r.collision = out.trace.status == sim::SimStatus::Collision || !r.check.collision_free;
    if (r.collision && tr.q.cols() > 0) {
      const double at = r.check.first_collision >= 0.0 ? r.check.first_collision : tr.t.back();
      r.collision_with = nearestObstacle(robot, world, g.truth.polygons.size(), sc,
                                         configurationAt(tr.q, tr.t, at, model));
      r.collision_reversing = reversingAt(tr.q, tr.t, at);
    }
    // The navigator splices deformed intervals into the path: its ends never move. A replan
    // (issue 12) starts a new path where the robot stands (its estimate, which is exact in
    // campaign cases: no localisation error) and ends it at the goal, where the trailer's
    // angle is what the motion gives: the final path starts at the planned start or at a
    // driven configuration, and ends at the planned end (the trailers' angles aside).
    double moved = std::numeric_limits<double>::infinity();
    const Path& fp = tr.final_path;
    if (fp.sampleCount() > 0 && fp.n() == sc.initial_path.n()) {
      // Headings (and the trailer's angle) compared modulo 2 pi: a new path may wind them.
      const auto apart = [&](ConstVecRef a, ConstVecRef b) {
        Vec d = a - b;
        for (const int i : model.angleCoordinates()) d[i] = std::remainder(d[i], 2.0 * M_PI);
        return d;
      };
      double front = apart(fp.front(), sc.initial_path.front()).lpNorm<Eigen::Infinity>();
      for (Eigen::Index k = 0; k < tr.q.cols() && !(front <= settings.endpoint_tolerance); ++k)
        front = std::min(front, apart(fp.front(), tr.q.col(k)).lpNorm<Eigen::Infinity>());
      Vec back = apart(fp.back(), sc.initial_path.back());
      if (robot.kind == check::ModelKind::Trailer) back[3] = 0.0;
      for (std::size_t i = 0; i < robot.trailers.size(); ++i)  // towed trailers' angles
        back[robot.firstTrailer() + static_cast<int>(i)] = 0.0;
      moved = std::max(front, back.lpNorm<Eigen::Infinity>());
    }
    if (!(moved <= settings.endpoint_tolerance)) {
      r.check.endpoints.passed = false;
      r.check.endpoints.value = std::max(r.check.endpoints.value, moved);
      r.check.violations.push_back("endpoints: the final path's ends moved by " + format(moved));
    }
    if (!tr.final_path.samples().allFinite()) {
      r.check.finite = false;
      r.check.violations.push_back("finite: the final path holds NaN or Inf");
    }
  }
  r.false_success = r.success && !r.check.collision_free;
  // Endpoints and finiteness hold on every result. The bounds and the deviation are promises
  // about a path handed out as usable; a failed run's path may break them (the deformer's own
  // stop test counts bound violations as collisions), which is counted apart.
  const bool hard = r.check.finite && r.check.endpoints.passed;
  const bool soft = r.check.deviation.passed && r.check.steering.passed && r.check.hitch.passed;
  r.invariant_violation = !hard || (r.success && !soft);
  r.outside_bounds = !r.success && !soft;
  return r;
}

CampaignResult runCampaign(const CampaignSettings& settings,
                           const std::function<void(int, int)>& progress) {
  checkSettings(settings);
  // Every map is read (and its data built) once, before any case: a bad map is bad input.
  if (settings.generator.real_map_every > 0)
    for (const std::string& name : settings.generator.maps)
      preloadMap((fs::path(settings.generator.maps_dir) / name).string());

  CampaignResult result;
  result.settings = settings;
  result.threads = settings.threads > 0
                       ? settings.threads
                       : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int count = settings.count;
  const std::vector<int> positions = shardCases(settings);
  const int total = static_cast<int>(positions.size());
  result.cases.resize(static_cast<std::size_t>(total));
  const auto t0 = Clock::now();

  std::mutex progress_mutex;
  std::atomic<int> done{0};
  parallelFor(total, result.threads, [&](int i) {
    const int t = positions[static_cast<std::size_t>(i)];
    const std::string& model = settings.models[static_cast<std::size_t>(t / count)];
    const int index = t % count;
    CaseResult r;
    try {
      const auto g0 = Clock::now();
      const GeneratedCase g = generateCase(model, settings.seed, index, settings.generator);
      const double generate_time = seconds(g0, Clock::now());
      r = runCase(g, settings.check);
      r.generate_time = generate_time;
      if (settings.strict && r.outside_bounds) r.invariant_violation = true;
      if (r.failing()) r.generated = std::make_shared<const GeneratedCase>(g);
    } catch (const std::exception& e) {
      // A case the campaign could not even run is a defect: counted as a violation.
      r = CaseResult();
      r.model = model;
      r.index = index;
      r.seed = caseSeed(settings.seed, model, index);
      r.kind = caseKind(index, settings.generator);
      r.status = "error";
      r.message = e.what();
      r.invariant_violation = true;
      r.check.violations.push_back(std::string("error: ") + e.what());
    }
    result.cases[static_cast<std::size_t>(i)] = std::move(r);
    const int d = ++done;
    if (progress) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      progress(d, total);
    }
  });

  for (const CaseResult& r : result.cases) {
    result.false_successes += r.false_success;
    result.invariant_violations += r.invariant_violation;
    result.failed_outside_bounds += r.outside_bounds;
    result.collisions += r.collision;
  }

  if (!settings.out.empty()) {
    const fs::path dir = settings.out;
    const fs::path failures = dir / "failures";
    removeOldFailureFiles(failures);
    // The first max_failure_files failing cases of each model, by index.
    std::vector<int> written;
    std::map<std::string, int> per_model;
    for (int t = 0; t < total; ++t) {
      CaseResult& r = result.cases[static_cast<std::size_t>(t)];
      if (!r.failing() || !r.generated) continue;
      if (per_model[r.model] >= settings.max_failure_files) continue;
      ++per_model[r.model];
      r.file = "failures/" + r.model + "_" + std::to_string(r.index) + ".yaml";
      io::saveScenario(r.generated->scenario, (dir / r.file).string());
      written.push_back(t);
    }
    result.failure_files = static_cast<int>(written.size());
    if (settings.verify_reproduction) {
      parallelFor(static_cast<int>(written.size()), result.threads, [&](int i) {
        CaseResult& r = result.cases[static_cast<std::size_t>(written[static_cast<std::size_t>(i)])];
        try {
          const io::Scenario sc = io::loadScenario((dir / r.file).string());
          const RunOutput again = runScenario(sc, r.kind);
          r.reproduced = again.status == r.status && again.iterations == r.iterations;
        } catch (const std::exception&) {
          r.reproduced = 0;
        }
      });
    }
  }
  result.wall_time = seconds(t0, Clock::now());
  if (!settings.out.empty()) {
    if (settings.shard.active()) {
      std::string lines;
      for (const CaseResult& r : result.cases) lines += caseRecord(r).dump() + "\n";
      writeText(fs::path(settings.out) / kCasesFile, lines);
    }
    writeText(fs::path(settings.out) / "campaign.json", campaignJson(result).dump(2) + "\n");
  }
  return result;
}

namespace {

json readJsonFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw MergeError(file.string() + ": cannot read it (not a shard's output directory?)");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw MergeError(file.string() + ": not valid JSON (" + e.what() + ")");
  }
}

// The settings a campaign.json states (the ones campaignJson writes).
CampaignSettings settingsFrom(const json& j) {
  CampaignSettings s;
  s.models = j.at("models").get<std::vector<std::string>>();
  s.count = j.at("count").get<int>();
  s.seed = j.at("seed").get<std::uint64_t>();
  s.generator.closed_loop_every = j.at("closed_loop_every").get<int>();
  // Written only for a campaign with real-map cases.
  s.generator.real_map_every = j.value("real_map_every", 0);
  s.generator.maps_dir = j.value("maps_dir", std::string());
  s.generator.maps = j.value("maps", std::vector<std::string>());
  s.generator.real_map_plan_time = j.value("real_map_plan_time", GeneratorSettings().real_map_plan_time);
  s.generator.real_map_plan_iterations = j.value("real_map_plan_iterations", 0);
  s.max_failure_files = j.at("max_failure_files").get<int>();
  s.verify_reproduction = j.at("verify_reproduction").get<bool>();
  s.strict = j.at("strict").get<bool>();
  const json& c = j.at("check");
  s.check.refine = c.at("refine").get<int>();
  s.check.endpoint_tolerance = c.at("endpoint_tolerance").get<double>();
  s.check.deviation_bound = c.at("deviation_bound").get<double>();
  s.check.bound_tolerance = c.at("bound_tolerance").get<double>();
  return s;
}

std::string shardName(int k, int n) { return std::to_string(k) + "/" + std::to_string(n); }

std::string readBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw MergeError(file.string() + ": cannot read it");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

}  // namespace

CampaignResult mergeShards(const std::vector<std::string>& shard_dirs, const std::string& out,
                           bool write) {
  if (shard_dirs.empty()) throw MergeError("campaign-merge: no shard directory given");
  struct Loaded {
    fs::path dir;
    json doc;
    Shard shard;
  };
  std::vector<Loaded> loaded;
  for (const std::string& d : shard_dirs) {
    Loaded l;
    l.dir = d;
    std::error_code ec;
    if (!out.empty() && fs::exists(out, ec) && fs::equivalent(l.dir, out, ec))
      throw MergeError(l.dir.string() + ": the output directory cannot be one of the shards'");
    l.doc = readJsonFile(l.dir / "campaign.json");
    if (!l.doc.contains("shard"))
      throw MergeError((l.dir / "campaign.json").string() +
                       ": not a shard's campaign.json (run pathdeform campaign with --shard K/N)");
    try {
      l.shard.index = l.doc.at("shard").at("index").get<int>();
      l.shard.count = l.doc.at("shard").at("count").get<int>();
    } catch (const json::exception& e) {
      throw MergeError((l.dir / "campaign.json").string() + ": bad \"shard\" (" + e.what() + ")");
    }
    loaded.push_back(std::move(l));
  }
  const Loaded& first = loaded.front();
  const int n = first.shard.count;
  std::vector<const Loaded*> by_index(static_cast<std::size_t>(std::max(n, 0) + 1), nullptr);
  for (const Loaded& l : loaded) {
    if (l.shard.count != n || l.shard.index < 1 || l.shard.index > n)
      throw MergeError(l.dir.string() + ": shard " + shardName(l.shard.index, l.shard.count) +
                       ", but " + first.dir.string() + " is shard " +
                       shardName(first.shard.index, n) + ": not shards of one campaign");
    if (l.doc.at("settings") != first.doc.at("settings"))
      throw MergeError(l.dir.string() + ": its settings differ from those of " +
                       first.dir.string() + ": not shards of one campaign");
    const Loaded*& slot = by_index[static_cast<std::size_t>(l.shard.index)];
    if (slot)
      throw MergeError("shard " + shardName(l.shard.index, n) + " given twice: " +
                       slot->dir.string() + " and " + l.dir.string());
    slot = &l;
  }
  std::string missing;
  int missing_count = 0;
  for (int k = 1; k <= n; ++k)
    if (!by_index[static_cast<std::size_t>(k)]) {
      if (++missing_count <= 20) missing += (missing.empty() ? "" : ", ") + shardName(k, n);
    }
  if (missing_count > 0)
    throw MergeError(std::to_string(missing_count) + " of " + std::to_string(n) +
                     " shards missing: " + missing + (missing_count > 20 ? ", ..." : ""));

  CampaignResult result;
  try {
    result.settings = settingsFrom(first.doc.at("settings"));
    checkSettings(result.settings);
  } catch (const std::exception& e) {
    throw MergeError((first.dir / "campaign.json").string() + ": bad settings (" + e.what() + ")");
  }
  CampaignSettings& settings = result.settings;
  const int count = settings.count;
  const int total = static_cast<int>(settings.models.size()) * count;
  result.cases.resize(static_cast<std::size_t>(total));
  std::vector<char> has_scenario(static_cast<std::size_t>(total), 0);
  std::vector<const Loaded*> source(static_cast<std::size_t>(total), nullptr);
  result.threads = 0;
  for (int k = 1; k <= n; ++k) {
    const Loaded& l = *by_index[static_cast<std::size_t>(k)];
    settings.shard = {k, n};
    const std::vector<int> expected = shardCases(settings);
    const fs::path file = l.dir / kCasesFile;
    std::ifstream in(file, std::ios::binary);
    if (!in) throw MergeError(file.string() + ": cannot read it");
    std::string line;
    std::size_t i = 0;
    int line_number = 0;
    while (std::getline(in, line)) {
      ++line_number;
      if (line.empty()) continue;
      const std::string where = file.string() + ":" + std::to_string(line_number);
      bool scenario = false;
      CaseResult r;
      try {
        r = caseFrom(json::parse(line), scenario);
      } catch (const std::exception& e) {
        throw MergeError(where + ": not a case record (" + e.what() + ")");
      }
      const auto m = std::find(settings.models.begin(), settings.models.end(), r.model);
      const int t = m == settings.models.end() || r.index < 0 || r.index >= count
                        ? -1
                        : static_cast<int>(m - settings.models.begin()) * count + r.index;
      if (i >= expected.size() || t != expected[i])
        throw MergeError(where + ": case " + r.model + " " + std::to_string(r.index) +
                         " is not the next case of shard " + shardName(k, n));
      if (r.seed != caseSeed(settings.seed, r.model, r.index) ||
          r.kind != caseKind(r.index, settings.generator))
        throw MergeError(where + ": case " + r.model + " " + std::to_string(r.index) +
                         " was not generated with these settings");
      has_scenario[static_cast<std::size_t>(t)] = scenario;
      source[static_cast<std::size_t>(t)] = &l;
      result.cases[static_cast<std::size_t>(t)] = std::move(r);
      ++i;
    }
    if (i != expected.size())
      throw MergeError(file.string() + ": " + std::to_string(i) + " cases, shard " +
                       shardName(k, n) + " has " + std::to_string(expected.size()) +
                       " (an unfinished shard?)");
    try {
      const json& timing = l.doc.at("timing");
      result.threads += timing.at("threads").get<int>();
      const double wall = timing.at("wall_time").get<double>();
      result.wall_time += wall;
      result.shard_wall_time_max = std::max(result.shard_wall_time_max, wall);
    } catch (const json::exception& e) {
      throw MergeError((l.dir / "campaign.json").string() + ": bad \"timing\" (" + e.what() + ")");
    }
  }
  settings.shard = {};
  settings.out = out;
  result.merged_shards = n;

  // The failure files the unsharded run writes: the first max_failure_files failing cases of
  // each model, by index, that have a scenario. Each is among the first max_failure_files of
  // its own shard, so its shard wrote it.
  std::map<std::string, int> per_model;
  std::vector<std::pair<fs::path, std::string>> copies;  // source file, name in out
  for (int t = 0; t < total; ++t) {
    CaseResult& r = result.cases[static_cast<std::size_t>(t)];
    const std::string file = r.file;
    r.file.clear();
    const int reproduced = r.reproduced;
    r.reproduced = -1;
    if (!r.failing() || !has_scenario[static_cast<std::size_t>(t)]) continue;
    if (per_model[r.model] >= settings.max_failure_files) continue;
    ++per_model[r.model];
    const std::string name = "failures/" + r.model + "_" + std::to_string(r.index) + ".yaml";
    if (file != name)
      throw MergeError(source[static_cast<std::size_t>(t)]->dir.string() + ": no failure file " +
                       name + " in its case record " + r.model + " " + std::to_string(r.index));
    r.file = name;
    r.reproduced = reproduced;
    copies.emplace_back(source[static_cast<std::size_t>(t)]->dir / name, name);
  }
  for (const CaseResult& r : result.cases) {
    result.false_successes += r.false_success;
    result.invariant_violations += r.invariant_violation;
    result.failed_outside_bounds += r.outside_bounds;
    result.collisions += r.collision;
  }
  result.failure_files = static_cast<int>(copies.size());

  // Read everything before writing anything.
  std::vector<std::string> bytes;
  bytes.reserve(copies.size());
  for (const auto& [from, name] : copies) bytes.push_back(readBytes(from));
  if (write && !out.empty()) {
    const fs::path dir = out;
    removeOldFailureFiles(dir / "failures");
    for (std::size_t i = 0; i < copies.size(); ++i) writeText(dir / copies[i].second, bytes[i]);
    writeText(dir / "campaign.json", campaignJson(result).dump(2) + "\n");
  }
  return result;
}

std::pair<double, double> wilsonInterval(int k, int n) {
  if (n <= 0) return {0.0, 1.0};
  const double z = 1.959963984540054, p = double(k) / n, z2n = z * z / n;
  const double centre = (p + z2n / 2) / (1 + z2n);
  const double half = z / (1 + z2n) * std::sqrt(p * (1 - p) / n + z2n / (4.0 * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(p / 100.0 * static_cast<double>(values.size()));
  const auto i = static_cast<std::size_t>(std::clamp(rank, 1.0, double(values.size()))) - 1;
  return values[i];
}

namespace {

json percentiles(const std::vector<double>& v) {
  return {{"p50", percentile(v, 50)},
          {"p90", percentile(v, 90)},
          {"p99", percentile(v, 99)},
          {"max", percentile(v, 100)}};
}

json rateJson(int k, int n) {
  const auto [lo, hi] = wilsonInterval(k, n);
  return {{"cases", n},
          {"successes", k},
          {"success_rate", n ? double(k) / n : std::numeric_limits<double>::quiet_NaN()},
          {"wilson95", {lo, hi}}};
}

double minOf(const std::vector<double>& v) {
  return v.empty() ? std::numeric_limits<double>::quiet_NaN()
                   : *std::min_element(v.begin(), v.end());
}
double maxOf(const std::vector<double>& v) {
  return v.empty() ? std::numeric_limits<double>::quiet_NaN()
                   : *std::max_element(v.begin(), v.end());
}

// Statistics of one model's cases of one kind.
json kindJson(const std::vector<const CaseResult*>& cases, bool closed_loop) {
  std::map<std::string, int> statuses;
  std::vector<double> iterations, iterations_ok, clearance_ok, deviation, endpoint, bound;
  int successes = 0, false_successes = 0, violations = 0, outside = 0;
  for (const CaseResult* r : cases) {
    ++statuses[r->status];
    outside += r->outside_bounds;
    successes += r->success;
    false_successes += r->false_success;
    violations += r->invariant_violation;
    iterations.push_back(r->iterations);
    if (r->success) {
      iterations_ok.push_back(r->iterations);
      clearance_ok.push_back(r->check.min_clearance);
    }
    deviation.push_back(r->check.deviation.value);
    endpoint.push_back(r->check.endpoints.value);
    bound.push_back(std::max(r->check.steering.bound > 0 ? r->check.steering.value / r->check.steering.bound : 0.0,
                             r->check.hitch.bound > 0 ? r->check.hitch.value / r->check.hitch.bound : 0.0));
  }
  json j = rateJson(successes, static_cast<int>(cases.size()));
  j["status_counts"] = statuses;
  j["false_successes"] = false_successes;
  j["invariant_violations"] = violations;
  j["failed_results_outside_bounds"] = outside;
  j["iterations"] = percentiles(iterations);
  j["iterations_of_successes"] = percentiles(iterations_ok);
  j["min_clearance"] = minOf(clearance_ok);  // exact, of the successful results [m]
  j["clearance_of_successes_p50"] = percentile(clearance_ok, 50);
  j["max_deviation"] = maxOf(deviation);
  j["max_endpoint_error"] = maxOf(endpoint);
  j["max_bound_ratio"] = maxOf(bound);
  // Cusps the deformation created: the final path against the path the case started from.
  int with_created = 0, created = 0;
  long long initial = 0, final_cusps = 0;
  for (const CaseResult* r : cases) {
    with_created += r->cuspsCreated() > 0;
    created += r->cuspsCreated();
    initial += std::max(0, r->cusps_initial);
    final_cusps += std::max(0, r->cusps_final);
  }
  j["cusps"] = {{"cases_with_created_cusps", with_created},
                {"created", created},
                {"initial", initial},
                {"final", final_cusps}};
  if (!closed_loop) return j;

  // What the runs did and why they failed.
  int collisions = 0;
  long long driven_cusps = 0;
  double driven = 0.0, backward = 0.0;
  std::map<std::string, int> causes;
  for (const CaseResult* r : cases) {
    collisions += r->collision;
    driven_cusps += std::max(0, r->cusps_driven);
    driven += r->driven;
    backward += r->driven_backward;
    if (!r->failing()) continue;
    const std::string cause =
        r->status == "error" ? "error"
        : r->collision       ? "collision_" + std::string(r->collision_reversing ? "reversing" : "forward") +
                               "_into_" + (r->collision_with.empty() ? "unknown" : r->collision_with)
        : r->invariant_violation ? "invariant_violation"
                                 : r->status;
    ++causes[cause];
  }
  j["collisions"] = collisions;
  j["failures_by_cause"] = causes;
  j["driven"] = {{"distance", driven},
                 {"backward", backward},
                 {"backward_fraction", driven > 0.0 ? backward / driven : 0.0},
                 {"cusps", driven_cusps}};
  return j;
}

// The real-map runs of one model: the counts issue 12 asks for, in all and per map.
json realMapJson(const std::vector<const CaseResult*>& cases, const std::vector<std::string>& maps) {
  json j = kindJson(cases, true);
  auto counts = [](const std::vector<const CaseResult*>& of) {
    int goal = 0, collisions = 0, blocked = 0, timeouts = 0;
    for (const CaseResult* r : of) {
      goal += r->status == "goal_reached";
      collisions += r->collision;
      blocked += r->status == "stopped_blocked";
      timeouts += r->status == "timeout";
    }
    return json{{"runs", of.size()},
                {"goal_reached", goal},
                {"collisions", collisions},
                {"stopped_blocked", blocked},
                {"timeouts", timeouts}};
  };
  const json all = counts(cases);
  for (const auto& [key, value] : all.items()) j[key] = value;
  json per_map = json::object();
  for (const std::string& name : maps) {
    std::vector<const CaseResult*> on;
    for (const CaseResult* r : cases)
      if (r->map == name) on.push_back(r);
    per_map[name] = counts(on);
  }
  j["maps"] = std::move(per_map);
  // Forward-looking lasers only, or a rear one on the trailer as well.
  std::vector<const CaseResult*> forward, rear;
  for (const CaseResult* r : cases) (r->sensors > 1 ? rear : forward).push_back(r);
  j["sensors"] = {{"forward_only", counts(forward)}, {"with_rear", counts(rear)}};
  std::map<std::string, int> rejected;
  for (const CaseResult* r : cases)
    for (const auto& [why, n] : r->rejected) rejected[why] += n;
  j["rejected_draws"] = rejected;
  return j;
}

}  // namespace

json campaignJson(const CampaignResult& result) {
  const CampaignSettings& s = result.settings;
  json doc;
  doc["settings"] = {
      {"models", s.models},
      {"count", s.count},
      {"seed", s.seed},
      {"closed_loop_every", s.generator.closed_loop_every},
      {"max_failure_files", s.max_failure_files},
      {"verify_reproduction", s.verify_reproduction},
      {"strict", s.strict},
      {"check",
       {{"refine", s.check.refine},
        {"endpoint_tolerance", s.check.endpoint_tolerance},
        {"deviation_bound", s.check.deviation_bound},
        {"bound_tolerance", s.check.bound_tolerance}}},
      {"paths", "failure files are relative to the directory of campaign.json; run the "
                "commands from there"}};
  const bool real_maps = s.generator.real_map_every > 0;
  if (real_maps) {
    doc["settings"]["real_map_every"] = s.generator.real_map_every;
    doc["settings"]["maps_dir"] = s.generator.maps_dir;
    doc["settings"]["maps"] = s.generator.maps;
    doc["settings"]["real_map_plan_time"] = s.generator.real_map_plan_time;
    doc["settings"]["real_map_plan_iterations"] = s.generator.real_map_plan_iterations;
  }

  json models = json::object();
  json timing_models = json::object();
  int all_cases = 0, all_ok = 0;
  for (const std::string& model : s.models) {
    std::vector<const CaseResult*> deform, closed, real, mine;
    for (const CaseResult& r : result.cases) {
      if (r.model != model) continue;
      mine.push_back(&r);
      (r.kind == CaseKind::Deform ? deform : r.kind == CaseKind::ClosedLoop ? closed : real)
          .push_back(&r);
    }
    int ok = 0, fs_count = 0, viol = 0, failing = 0, files = 0;
    json failures = json::array();
    std::vector<double> t_deform, t_closed, t_real, t_real_generate, t_plan;
    int near_limit = 0;
    int collisions = 0;
    for (const CaseResult* r : mine) {
      ok += r->success;
      fs_count += r->false_success;
      viol += r->invariant_violation;
      collisions += r->collision;
      if (r->kind == CaseKind::RealMap) {
        t_real_generate.push_back(r->generate_time);
        t_plan.push_back(r->plan_time);
        near_limit += r->plan_time >= 0.95 * s.generator.real_map_plan_time;
      }
      (r->kind == CaseKind::Deform       ? t_deform
       : r->kind == CaseKind::ClosedLoop ? t_closed
                                         : t_real)
          .push_back(r->compute_time);
      if (!r->failing()) continue;
      ++failing;
      const std::string reason = r->false_success        ? "false_success"
                                 : r->invariant_violation ? "invariant_violation"
                                                          : "status";
      json f = {{"index", r->index},
                {"kind", to_string(r->kind)},
                {"status", r->status},
                {"reason", reason},
                {"seed", hex(r->seed)},
                {"iterations", r->iterations},
                {"violations", r->check.violations}};
      if (r->kind == CaseKind::RealMap) f["map"] = r->map;
      if (r->collision) {
        f["collision_with"] = r->collision_with;
        f["collision_reversing"] = r->collision_reversing;
      }
      if (!r->file.empty()) {
        ++files;
        const std::string out = r->file.substr(0, r->file.size() - 5);  // drop ".yaml"
        f["file"] = r->file;
        f["command"] = std::string("pathdeform ") +
                       (isClosedLoop(r->kind) ? "simulate " : "deform ") + r->file +
                       " --out " + out;
        f["reproduced"] = r->reproduced < 0 ? json(nullptr) : json(r->reproduced == 1);
      } else {
        f["file"] = nullptr;
      }
      failures.push_back(std::move(f));
    }
    all_cases += static_cast<int>(mine.size());
    all_ok += ok;
    json m = rateJson(ok, static_cast<int>(mine.size()));
    m["false_successes"] = fs_count;
    m["invariant_violations"] = viol;
    m["collisions"] = collisions;
    m["deform"] = kindJson(deform, false);
    m["closed_loop"] = kindJson(closed, true);
    if (real_maps) m["real_map"] = realMapJson(real, s.generator.maps);
    m["failures"] = {{"total", failing},
                     {"files_written", files},
                     {"files_limit", s.max_failure_files},
                     {"note", "the first files_limit failing cases of the model, by index, are "
                              "written as scenario files"},
                     {"cases", std::move(failures)}};
    models[model] = std::move(m);
    timing_models[model] = {{"deform_time", percentiles(t_deform)},
                            {"closed_loop_time", percentiles(t_closed)}};
    if (real_maps) {
      timing_models[model]["real_map_time"] = percentiles(t_real);
      timing_models[model]["real_map_generate_time"] = percentiles(t_real_generate);
      timing_models[model]["real_map_plan_time"] = percentiles(t_plan);
      timing_models[model]["real_map_plans_near_time_limit"] = near_limit;
    }
  }
  doc["models"] = std::move(models);
  json total = rateJson(all_ok, all_cases);
  total["false_successes"] = result.false_successes;
  total["invariant_violations"] = result.invariant_violations;
  total["failed_results_outside_bounds"] = result.failed_outside_bounds;
  total["collisions"] = result.collisions;
  total["failure_files"] = result.failure_files;
  doc["total"] = std::move(total);
  doc["false_successes"] = result.false_successes;
  doc["invariant_violations"] = result.invariant_violations;
  doc["collisions"] = result.collisions;
  doc["timing"] = {{"note", "wall-clock figures [s]: the only part of this file that depends on "
                            "the machine and the thread count"},
                   {"threads", result.threads},
                   {"wall_time", result.wall_time},
                   {"models", std::move(timing_models)}};
  if (result.merged_shards > 0) {
    doc["timing"]["note"] =
        "wall-clock figures [s]: the only part of this file that depends on the machine, the "
        "thread count and the sharding; merged from shards: threads and wall_time are sums "
        "over the shards";
    doc["timing"]["shards"] = result.merged_shards;
    doc["timing"]["shard_wall_time_max"] = result.shard_wall_time_max;
  }
  if (s.shard.active())
    doc["shard"] = {{"index", s.shard.index},
                    {"count", s.shard.count},
                    {"cases", result.cases.size()},
                    {"cases_file", kCasesFile},
                    {"note", "one shard of a campaign: the statistics above are the shard's; "
                             "pathdeform campaign-merge merges the N shards into the campaign's"}};
  return doc;
}

std::string summaryTable(const CampaignResult& result) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "%-9s %-11s %6s %6s %7s %17s %6s %6s %15s %9s\n", "model",
                "kind", "cases", "ok", "rate", "95% interval", "false", "viol", "iter p50/p90/max",
                "min clear");
  out << line;
  for (const std::string& model : result.settings.models) {
    for (CaseKind kind : {CaseKind::Deform, CaseKind::ClosedLoop, CaseKind::RealMap}) {
      std::vector<double> it, clear;
      int n = 0, ok = 0, fs = 0, viol = 0, collisions = 0, reversing = 0, cusps = 0;
      int rear = 0, rear_ok = 0;  // runs with a rear laser, and of those the successes
      std::map<std::string, int> statuses;
      for (const CaseResult& r : result.cases) {
        if (r.model != model || r.kind != kind) continue;
        ++n;
        collisions += r.collision;
        reversing += r.collision && r.collision_reversing;
        cusps += r.cuspsCreated();
        ok += r.success;
        rear += r.sensors > 1;
        rear_ok += r.sensors > 1 && r.success;
        fs += r.false_success;
        viol += r.invariant_violation;
        ++statuses[r.status];
        it.push_back(r.iterations);
        if (r.success) clear.push_back(r.check.min_clearance);
      }
      if (n == 0) continue;
      const auto [lo, hi] = wilsonInterval(ok, n);
      char iters[40];
      std::snprintf(iters, sizeof iters, "%.0f/%.0f/%.0f", percentile(it, 50), percentile(it, 90),
                    percentile(it, 100));
      std::snprintf(line, sizeof line, "%-9s %-11s %6d %6d %6.1f%% [%6.1f%%, %5.1f%%] %6d %6d %15s %9.4f\n",
                    model.c_str(), to_string(kind).c_str(), n, ok, 100.0 * ok / n, 100.0 * lo,
                    100.0 * hi, fs, viol, iters, minOf(clear));
      out << line;
      std::string breakdown = "          ";
      for (const auto& [status, c] : statuses) breakdown += " " + status + " " + std::to_string(c);
      if (isClosedLoop(kind))
        breakdown += " | collisions " + std::to_string(collisions) + " (reversing " +
                     std::to_string(reversing) + "), cusps created " + std::to_string(cusps);
      if (rear > 0)
        breakdown += " | with a rear laser " + std::to_string(rear_ok) + "/" +
                     std::to_string(rear) + ", forward only " + std::to_string(ok - rear_ok) +
                     "/" + std::to_string(n - rear);
      out << breakdown << "\n";
    }
  }
  std::snprintf(line, sizeof line,
                "false successes %d, invariant violations %d, closed-loop collisions %d, "
                "failed results outside a bound %d, failure files %d, ",
                result.false_successes, result.invariant_violations, result.collisions,
                result.failed_outside_bounds, result.failure_files);
  out << line;
  const Shard& sh = result.settings.shard;
  if (result.merged_shards > 0)
    std::snprintf(line, sizeof line, "%d shard%s merged (%.1f s of shard wall time, longest %.1f s)\n",
                  result.merged_shards, result.merged_shards == 1 ? "" : "s", result.wall_time,
                  result.shard_wall_time_max);
  else if (sh.active())
    std::snprintf(line, sizeof line, "shard %d/%d, %d threads, %.1f s\n", sh.index, sh.count,
                  result.threads, result.wall_time);
  else
    std::snprintf(line, sizeof line, "%d threads, %.1f s\n", result.threads, result.wall_time);
  out << line;
  return out.str();
}

}  // namespace pathdeform::campaign
