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

// Runs fn(i) for i in [0, n) on `threads` workers; the first exception is rethrown.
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

}  // namespace

CaseResult runCase(const GeneratedCase& g, const check::CheckSettings& settings) {
  CaseResult r;
  r.model = g.model;
  r.index = g.index;
  r.seed = g.seed;
  r.kind = g.kind;
  r.obstacles_on_path = g.obstacles_on_path;
  r.reference_clearance = g.reference_clearance;
  const io::Scenario& sc = g.scenario;
  const RunOutput out = runScenario(sc, g.kind);
  r.status = out.status;
  r.message = out.message;
  r.success = out.success;
  r.iterations = out.iterations;
  r.compute_time = out.compute_time;
  const check::Robot robot = check::describe(*sc.model, sc.bodies);
  if (g.kind == CaseKind::Deform) {
    r.check = check::checkPath(robot, g.truth, out.path, sc.initial_path, settings);
  } else {
    const sim::Trace& tr = out.trace;
    r.check = check::checkTrajectory(robot, g.truth, tr.q, tr.t, sc.initial_path.front(),
                                     sc.simulation.speed, settings);
    // The navigator splices deformed intervals into the path: its ends never move.
    const double moved =
        tr.final_path.sampleCount() == 0
            ? std::numeric_limits<double>::infinity()
            : std::max((tr.final_path.front() - sc.initial_path.front()).lpNorm<Eigen::Infinity>(),
                       (tr.final_path.back() - sc.initial_path.back()).lpNorm<Eigen::Infinity>());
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

  CampaignResult result;
  result.settings = settings;
  result.threads = settings.threads > 0
                       ? settings.threads
                       : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int count = settings.count;
  const int total = static_cast<int>(settings.models.size()) * count;
  result.cases.resize(static_cast<std::size_t>(total));
  const auto t0 = Clock::now();

  std::mutex progress_mutex;
  std::atomic<int> done{0};
  parallelFor(total, result.threads, [&](int t) {
    const std::string& model = settings.models[static_cast<std::size_t>(t / count)];
    const int index = t % count;
    CaseResult r;
    try {
      const GeneratedCase g = generateCase(model, settings.seed, index, settings.generator);
      r = runCase(g, settings.check);
      if (settings.strict && r.outside_bounds) r.invariant_violation = true;
      if (r.failing()) r.generated = std::make_shared<const GeneratedCase>(g);
    } catch (const std::exception& e) {
      // A case the campaign could not even run is a defect: counted as a violation.
      r = CaseResult();
      r.model = model;
      r.index = index;
      r.seed = caseSeed(settings.seed, model, index);
      r.status = "error";
      r.message = e.what();
      r.invariant_violation = true;
      r.check.violations.push_back(std::string("error: ") + e.what());
    }
    result.cases[static_cast<std::size_t>(t)] = std::move(r);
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
  }

  if (!settings.out.empty()) {
    const fs::path dir = settings.out;
    const fs::path failures = dir / "failures";
    fs::create_directories(failures);
    // Failure files of an earlier campaign in the same directory would be mistaken for ours.
    for (const auto& entry : fs::directory_iterator(failures)) {
      const std::string name = entry.path().filename().string();
      for (const std::string& m : campaignModels())
        if (name.rfind(m + "_", 0) == 0 && entry.path().extension() == ".yaml" &&
            name.find_first_not_of("0123456789", m.size() + 1) == name.size() - 5)
          fs::remove(entry.path());
    }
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
  if (!settings.out.empty())
    writeText(fs::path(settings.out) / "campaign.json", campaignJson(result).dump(2) + "\n");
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

std::string hex(std::uint64_t v) {
  char buffer[24];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(v));
  return buffer;
}

// Statistics of one model's cases of one kind.
json kindJson(const std::vector<const CaseResult*>& cases) {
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

  json models = json::object();
  json timing_models = json::object();
  int all_cases = 0, all_ok = 0;
  for (const std::string& model : s.models) {
    std::vector<const CaseResult*> deform, closed, mine;
    for (const CaseResult& r : result.cases) {
      if (r.model != model) continue;
      mine.push_back(&r);
      (r.kind == CaseKind::Deform ? deform : closed).push_back(&r);
    }
    int ok = 0, fs_count = 0, viol = 0, failing = 0, files = 0;
    json failures = json::array();
    std::vector<double> t_deform, t_closed;
    for (const CaseResult* r : mine) {
      ok += r->success;
      fs_count += r->false_success;
      viol += r->invariant_violation;
      (r->kind == CaseKind::Deform ? t_deform : t_closed).push_back(r->compute_time);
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
      if (!r->file.empty()) {
        ++files;
        const std::string out = r->file.substr(0, r->file.size() - 5);  // drop ".yaml"
        f["file"] = r->file;
        f["command"] = std::string("pathdeform ") +
                       (r->kind == CaseKind::Deform ? "deform " : "simulate ") + r->file +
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
    m["deform"] = kindJson(deform);
    m["closed_loop"] = kindJson(closed);
    m["failures"] = {{"total", failing},
                     {"files_written", files},
                     {"files_limit", s.max_failure_files},
                     {"note", "the first files_limit failing cases of the model, by index, are "
                              "written as scenario files"},
                     {"cases", std::move(failures)}};
    models[model] = std::move(m);
    timing_models[model] = {{"deform_time", percentiles(t_deform)},
                            {"closed_loop_time", percentiles(t_closed)}};
  }
  doc["models"] = std::move(models);
  json total = rateJson(all_ok, all_cases);
  total["false_successes"] = result.false_successes;
  total["invariant_violations"] = result.invariant_violations;
  total["failed_results_outside_bounds"] = result.failed_outside_bounds;
  total["failure_files"] = result.failure_files;
  doc["total"] = std::move(total);
  doc["false_successes"] = result.false_successes;
  doc["invariant_violations"] = result.invariant_violations;
  doc["timing"] = {{"note", "wall-clock figures [s]: the only part of this file that depends on "
                            "the machine and the thread count"},
                   {"threads", result.threads},
                   {"wall_time", result.wall_time},
                   {"models", std::move(timing_models)}};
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
    for (CaseKind kind : {CaseKind::Deform, CaseKind::ClosedLoop}) {
      std::vector<double> it, clear;
      int n = 0, ok = 0, fs = 0, viol = 0;
      std::map<std::string, int> statuses;
      for (const CaseResult& r : result.cases) {
        if (r.model != model || r.kind != kind) continue;
        ++n;
        ok += r.success;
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
      out << breakdown << "\n";
    }
  }
  std::snprintf(line, sizeof line,
                "false successes %d, invariant violations %d, failed results outside a bound "
                "%d, failure files %d, %d threads, %.1f s\n",
                result.false_successes, result.invariant_violations,
                result.failed_outside_bounds, result.failure_files, result.threads,
                result.wall_time);
  out << line;
  return out.str();
}

}  // namespace pathdeform::campaign
