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

std::string hex(std::uint64_t v) {
  char buffer[24];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(v));
  return buffer;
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
  if (kind != "deform" && kind != "closed_loop") throw MergeError("unknown kind \"" + kind + "\"");
  r.kind = kind == "deform" ? CaseKind::Deform : CaseKind::ClosedLoop;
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
  long long dealt[2] = {0, 0};
  for (int t = 0; t < total; ++t) {
    const int kind = caseKind(t % settings.count, settings.generator) == CaseKind::Deform ? 0 : 1;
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
  checkSettings(settings);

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
                "%d, failure files %d, ",
                result.false_successes, result.invariant_violations,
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
