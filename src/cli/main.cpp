// pathdeform: plan, deform and simulate scenarios; write result.json / trace.json and figures.
//
// Exit codes: 0 success (planned, collision-free, goal reached), 1 the run ended otherwise
// (the JSON file is written with that status), 2 bad input (nothing written), 3 internal error.

#include <signal.h>
#include <sys/time.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "pathdeform/app/run.hpp"
#include "pathdeform/io/result.hpp"
#include "pathdeform/io/scenario.hpp"
#include "pathdeform/io/trace.hpp"
#include "pathdeform/record.hpp"
#include "pathdeform/render/figures.hpp"
#include "pathdeform/render/scenario_scene.hpp"

#ifndef PATHDEFORM_VERSION
#define PATHDEFORM_VERSION "(version not set by the build)"
#endif

namespace pathdeform::cli {
/// `pathdeform campaign-merge SHARD_DIR... --out DIR` (campaign_command.cpp)
Subcommand addCampaignMergeCommand(CLI::App& app);
}  // namespace pathdeform::cli

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using pathdeform::io::Scenario;

constexpr int kExitSuccess = 0;
constexpr int kExitOtherStatus = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitInternal = 3;

constexpr const char* kFooter =
    "Exit codes:\n"
    "  0  success: deform: the path is collision-free; plan: a path was planned;\n"
    "     simulate, demo: the goal was reached\n"
    "  1  the run ended otherwise (max_iterations, no_path, stopped_blocked, ...);\n"
    "     result.json or trace.json is written with that status\n"
    "  2  bad input (scenario file, command line); nothing is written\n"
    "  3  internal error, or the output could not be written\n"
    "Scenario and output formats: docs/scenario.md.";

using pathdeform::cli::InputError;

// --- the wall-clock guard ------------------------------------------------------------------
//
// Every command runs under --max-wall-time: when it is reached, SIGALRM ends the process at
// once with exit 1 and one line on stderr, whatever it is doing (a planner that ignores its
// time limit, a deformation without a budget, a closed loop). Files are written through
// temporary names, so what was written before stays whole; the output folder's lock is a
// flock, released by the kernel with the process.

constexpr double kDefaultMaxWallTime = 86400.0;  // [s] one day: generous, but finite

char g_wall_message[200];
std::size_t g_wall_message_length = 0;

extern "C" void onWallClockLimit(int) {
  // Only async-signal-safe calls here.
  const ssize_t written = ::write(STDERR_FILENO, g_wall_message, g_wall_message_length);
  (void)written;
  ::_exit(kExitOtherStatus);
}

void armWallClockGuard(double seconds) {
  if (!(seconds > 0.0) || !std::isfinite(seconds)) return;  // 0 or inf: no guard
  // Beyond 100 years the timer's seconds would overflow: such a limit is no limit.
  if (seconds > 3.2e9) return;
  const int length = std::snprintf(
      g_wall_message, sizeof g_wall_message,
      "pathdeform: stopped: the wall-clock limit --max-wall-time %g s was reached; files "
      "written so far are whole, the run is incomplete (exit 1)\n",
      seconds);
  g_wall_message_length = length > 0 ? std::min<std::size_t>(std::size_t(length), sizeof g_wall_message - 1) : 0;
  struct sigaction action {};
  action.sa_handler = onWallClockLimit;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGALRM, &action, nullptr);
  itimerval timer{};
  const double whole = std::floor(seconds);
  timer.it_value.tv_sec = static_cast<time_t>(whole);
  timer.it_value.tv_usec = static_cast<suseconds_t>(std::ceil((seconds - whole) * 1e6));
  if (timer.it_value.tv_usec >= 1000000) {
    ++timer.it_value.tv_sec;
    timer.it_value.tv_usec = 0;
  }
  if (::setitimer(ITIMER_REAL, &timer, nullptr) != 0)
    throw std::runtime_error("--max-wall-time: cannot arm the timer (" +
                             std::string(std::strerror(errno)) + ")");
}

struct RunOptions {
  std::string out;
  int snapshots = 6;
  bool no_figures = false;
  bool quiet = false;
  bool static_demo = false;
};

void addOutOption(CLI::App& command, RunOptions& options, bool out_required) {
  auto* out = command.add_option("--out,-o", options.out, "Output directory (created if needed)");
  if (out_required)
    out->required();
  else
    out->capture_default_str();
}

void addCommonFlags(CLI::App& command, RunOptions& options, const char* figures_help) {
  command.add_flag("--no-figures", options.no_figures, figures_help);
  command.add_flag("--quiet,-q", options.quiet,
                   "No summary line on stdout and no progress on stderr (errors still go to "
                   "stderr)");
  command.footer(kFooter);
}

void addSnapshotsOption(CLI::App& command, RunOptions& options) {
  command.add_option("--snapshots", options.snapshots, "Intermediate paths kept for the figures")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
}

std::string formatGeneral(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  return buffer;
}

std::string formatTime(double seconds) {
  if (seconds < 1.0) return formatGeneral(seconds * 1e3) + " ms";
  return formatGeneral(seconds) + " s";
}

std::string formatClearance(double value) {
  return std::isfinite(value) ? formatGeneral(value) + " m"
                              : std::string("n/a (no obstacle in range)");
}

std::string dumpJson(const json& document) {
  return document.dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
}

using pathdeform::cli::makeOutputDirectory;
using pathdeform::cli::writeAtomically;

Scenario loadScenarioFile(const std::string& file) {
  try {
    return pathdeform::io::loadScenario(file);
  } catch (const pathdeform::io::ScenarioError& e) {
    // Field errors ("path.step: ...") do not name the file; file errors already do.
    const std::string message = e.what();
    // A file name that is not UTF-8 is named by the message in printable form.
    if (message.rfind(file + ": ", 0) == 0 || !pathdeform::io::isValidUtf8(file)) throw;
    throw pathdeform::io::ScenarioError(file + ": " + message);
  }
}

void reportPlanFailure(const pathdeform::planning::PlanResult& plan, const RunOptions& options) {
  if (options.quiet || plan.message.empty()) return;
  std::cerr << "pathdeform: " << pathdeform::planning::to_string(plan.status) << ": "
            << plan.message << std::endl;
}

// A plan the planner refused as invalid input (a turning radius too small for the world, a
// dimension it cannot plan) is bad input: exit 2, nothing written.
void refuseInvalidPlan(const Scenario& scenario, const pathdeform::planning::PlanResult& plan) {
  if (plan.status == pathdeform::planning::PlanStatus::InvalidInput)
    throw pathdeform::io::ScenarioError(scenario.source + ": " + plan.message);
}

// --- deform --------------------------------------------------------------------------------

int runDeform(Scenario& scenario, const RunOptions& options) {
  const fs::path dir = makeOutputDirectory(options.out);
  const fs::path result_file = dir / "result.json";
  const pathdeform::app::DeformOutcome outcome =
      pathdeform::app::deformScenario(scenario, options.snapshots);

  if (!outcome.planned_ok()) {  // nothing to deform: result.json is the plan's
    refuseInvalidPlan(scenario, *outcome.plan);
    json document = pathdeform::io::planJson(scenario, *outcome.plan);
    document["planning"] = pathdeform::io::planningJson(scenario, *outcome.plan);
    writeAtomically(result_file, dumpJson(document));
    if (!options.quiet)
      std::cout << "planning failed: " << pathdeform::planning::to_string(outcome.plan->status)
                << " after " << formatTime(outcome.plan->planning_time) << " -> "
                << result_file.string() << std::endl;
    reportPlanFailure(*outcome.plan, options);
    return kExitOtherStatus;
  }

  const pathdeform::DeformationRecord& record = outcome.record;
  json document = pathdeform::io::resultJson(scenario, record);
  if (outcome.plan) document["planning"] = pathdeform::io::planningJson(scenario, *outcome.plan);
  writeAtomically(result_file, dumpJson(document));
  if (!options.no_figures)
    pathdeform::render::writeFigures(pathdeform::render::sceneOf(scenario), record, dir.string());

  const auto status = record.result.status;
  if (!options.quiet) {
    const auto& m = record.metrics;
    const int iterations = record.result.iterations;
    std::cout << (outcome.plan ? "planned in " + formatTime(outcome.plan->planning_time) + ", "
                               : std::string())
              << pathdeform::to_string(status) << " after " << iterations
              << (iterations == 1 ? " iteration" : " iterations") << " in "
              << formatTime(record.compute_time) << "; min clearance "
              << formatClearance(m.min_clearance) << "; endpoint error "
              << formatGeneral(m.endpoint_error) << "; max |u_perp| "
              << formatGeneral(m.max_nonholonomic_deviation) << " -> " << result_file.string()
              << std::endl;
    if (status != pathdeform::Status::CollisionFree && !record.result.message.empty())
      std::cerr << "pathdeform: " << pathdeform::to_string(status) << ": " << record.result.message
                << std::endl;
  }
  return status == pathdeform::Status::CollisionFree ? kExitSuccess : kExitOtherStatus;
}

// --- plan ----------------------------------------------------------------------------------

int runPlan(Scenario& scenario, const RunOptions& options) {
  if (!scenario.goal)
    throw pathdeform::io::ScenarioError(scenario.source +
                                        ": path.goal: missing required key (plan needs a goal)");
  const fs::path dir = makeOutputDirectory(options.out);
  const fs::path result_file = dir / "result.json";
  // Without a map the robot knows its first scan too, as in simulate.
  const pathdeform::planning::PlanResult plan =
      pathdeform::app::planScenario(scenario, pathdeform::app::firstScan(scenario));
  refuseInvalidPlan(scenario, plan);
  writeAtomically(result_file, dumpJson(pathdeform::io::planJson(scenario, plan)));

  const bool planned = plan.status == pathdeform::planning::PlanStatus::Planned;
  if (planned && !options.no_figures) {
    // The figures of a deformation whose initial and final paths are the plan.
    pathdeform::DeformationRecord record;
    record.initial = plan.path;
    record.final = plan.path;
    record.result.status = pathdeform::Status::CollisionFree;
    record.snapshots = {{0, plan.path}};
    record.metrics.min_clearance = plan.min_clearance;
    record.compute_time = plan.planning_time;
    scenario.initial_path = plan.path;
    for (const std::string& file :
         pathdeform::render::writeFigures(pathdeform::render::sceneOf(scenario), record,
                                          dir.string())) {
      // A plan has no iterations: its convergence figure would be empty.
      if (fs::path(file).stem() == "convergence") {
        std::error_code ec;
        fs::remove(file, ec);
      }
    }
  }
  if (!options.quiet) {
    if (planned) {
      const pathdeform::PathMotion& m = plan.motion;
      std::cout << "planned in " << formatTime(plan.planning_time) << "; length "
                << formatGeneral(m.length) << " m (" << formatGeneral(m.reversed_length)
                << " m reversed, " << m.cusps << (m.cusps == 1 ? " cusp, " : " cusps, ")
                << m.turns_in_place << (m.turns_in_place == 1 ? " turn" : " turns")
                << " on the spot, max curvature " << formatGeneral(m.max_curvature) << " /m), "
                << plan.segments.size() << (plan.segments.size() == 1 ? " segment" : " segments")
                << "; min clearance " << formatClearance(plan.min_clearance) << " -> "
                << result_file.string() << std::endl;
    } else {
      std::cout << pathdeform::planning::to_string(plan.status) << " after "
                << formatTime(plan.planning_time) << " -> " << result_file.string() << std::endl;
    }
  }
  if (!planned) reportPlanFailure(plan, options);
  return planned ? kExitSuccess : kExitOtherStatus;
}

// --- simulate ------------------------------------------------------------------------------

/// Progress on stderr: one line rewritten in place on a terminal, else a line every
/// kLogEvery seconds of simulated time.
class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled), tty_(isatty(fileno(stderr)) != 0) {}

  void operator()(double fraction, double t) {
    if (!enabled_) return;
    const int percent = static_cast<int>(std::lround(100.0 * std::clamp(fraction, 0.0, 1.0)));
    if (tty_) {
      std::fprintf(stderr, "\rsimulating: %3d%% of the path, t = %.0f s ", percent, t);
      std::fflush(stderr);
      line_open_ = true;
    } else if (t >= next_log_) {
      std::fprintf(stderr, "simulating: %d%% of the path, t = %.0f s\n", percent, t);
      next_log_ = t + kLogEvery;
    }
  }
  /// Ends the in-place line before anything else is printed.
  void finish() {
    if (line_open_) std::fputc('\n', stderr);
    line_open_ = false;
  }

 private:
  static constexpr double kLogEvery = 20.0;  // [s of simulated time]
  bool enabled_, tty_;
  bool line_open_ = false;
  double next_log_ = 0.0;
};

int runSimulate(Scenario& scenario, const RunOptions& options) {
  const fs::path dir = makeOutputDirectory(options.out);
  const fs::path trace_file = dir / "trace.json";
  Progress progress(!options.quiet);
  const auto started = std::chrono::steady_clock::now();
  const pathdeform::app::SimulateOutcome outcome = pathdeform::app::simulateScenario(
      scenario, [&progress](double fraction, double t) { progress(fraction, t); });
  // The closed loop's own compute time: planning has its line in trace.json.
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() -
      (outcome.plan ? outcome.plan->planning_time : 0.0);
  progress.finish();

  if (!outcome.planned_ok()) {  // nothing was driven: trace.json says why
    refuseInvalidPlan(scenario, *outcome.plan);
    json document = {
        {"status", pathdeform::planning::to_string(outcome.plan->status)},
        {"message", outcome.plan->message},
        {"model", scenario.model->name()},
        {"coordinates", scenario.model->coordinateNames()},
        {"scenario", scenario.name},
        {"planning", pathdeform::io::planningJson(scenario, *outcome.plan)},
    };
    writeAtomically(trace_file, dumpJson(document));
    if (!options.quiet)
      std::cout << "planning failed: " << pathdeform::planning::to_string(outcome.plan->status)
                << " after " << formatTime(outcome.plan->planning_time) << " -> "
                << trace_file.string() << std::endl;
    reportPlanFailure(*outcome.plan, options);
    return kExitOtherStatus;
  }

  const pathdeform::sim::Trace& trace = outcome.trace;
  writeAtomically(trace_file, dumpJson(pathdeform::io::traceJson(
                                  scenario, trace, outcome.plan ? &*outcome.plan : nullptr)));
  if (!options.no_figures) {
    pathdeform::render::writeSimulationFigures(pathdeform::render::sceneOf(scenario), trace,
                                               dir.string());
    pathdeform::render::writeAnimation(pathdeform::render::sceneOf(scenario), trace,
                                      (dir / "animation.html").string());
  }
  if (!options.quiet) {
    const double end = trace.t.empty() ? 0.0 : trace.t.back();
    const std::size_t events = trace.deformations.size();
    std::cout << pathdeform::sim::to_string(trace.status) << " in " << formatGeneral(end)
              << " s (sim), " << formatGeneral(wall) << " s compute; min clearance "
              << formatClearance(trace.min_clearance) << "; " << events
              << (events == 1 ? " deformation; " : " deformations; ") << trace.stops
              << (trace.stops == 1 ? " stop" : " stops") << " -> " << trace_file.string()
              << std::endl;
    if (trace.status != pathdeform::sim::SimStatus::GoalReached && !trace.message.empty())
      std::cerr << "pathdeform: " << pathdeform::sim::to_string(trace.status) << ": "
                << trace.message << std::endl;
  }
  return trace.status == pathdeform::sim::SimStatus::GoalReached ? kExitSuccess : kExitOtherStatus;
}

// --- demo ----------------------------------------------------------------------------------

int runDemo(const RunOptions& options) {
  Scenario scenario = pathdeform::io::parseScenario(pathdeform::io::demoScenarioText(), "demo");
  if (!options.static_demo) return runSimulate(scenario, options);
  // Offline: the furniture is known in advance, so the whole path is deformed at once.
  scenario.polygons.insert(scenario.polygons.end(), scenario.world_obstacles.begin(),
                           scenario.world_obstacles.end());
  scenario.world_obstacles.clear();
  return runDeform(scenario, options);
}

int error(const std::string& message, int code) {
  std::cerr << "pathdeform: error: " << message << std::endl;
  return code;
}

int mainImpl(int argc, char** argv) {
  CLI::App app{
      "pathdeform: reactive path deformation for nonholonomic mobile robots\n"
      "(Lamiraux, Bonnafous, Lefebvre 2004). Plans a scenario's initial path on its map,\n"
      "deforms it away from obstacles, or drives it in a simulation where a laser finds the\n"
      "obstacles the map did not show and the path is deformed on the fly.",
      "pathdeform"};
  app.set_version_flag("--version", std::string("pathdeform ") + PATHDEFORM_VERSION);
  app.require_subcommand(1);
  app.footer(kFooter);
  // Global options may also follow the subcommand: pathdeform simulate x.yaml --max-wall-time 60
  app.fallthrough();
  double max_wall_time = kDefaultMaxWallTime;
  app.add_option("--max-wall-time", max_wall_time,
                 "Wall-clock limit of the whole command [s]: when reached, the run stops with "
                 "exit 1 and a message on stderr; 0 or inf: no limit")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            double value = 0.0;
            try {
              std::size_t used = 0;
              value = std::stod(text, &used);
              if (used != text.size()) return "expected a number of seconds (got " + text + ")";
            } catch (const std::exception&) {
              return "expected a number of seconds (got " + text + ")";
            }
            if (!(value >= 0.0)) return "must be 0, positive or inf (got " + text + ")";
            return {};
          },
          "SECONDS", "seconds"))
      ->capture_default_str();
  std::string scenario_file;

  RunOptions deform_options;
  auto* deform = app.add_subcommand(
      "deform", "Deform a scenario's path (planned first when it has only a goal): result.json");
  deform->add_option("scenario", scenario_file, "Scenario file (format: docs/scenario.md)")
      ->required();
  addOutOption(*deform, deform_options, true);
  addSnapshotsOption(*deform, deform_options);
  addCommonFlags(*deform, deform_options, "Write result.json only");

  RunOptions plan_options;
  auto* plan = app.add_subcommand(
      "plan", "Plan a scenario's path from path.start to path.goal on its map: result.json");
  plan->add_option("scenario", scenario_file, "Scenario file with path.goal")->required();
  addOutOption(*plan, plan_options, true);
  addCommonFlags(*plan, plan_options, "Write result.json only");

  RunOptions simulate_options;
  auto* simulate = app.add_subcommand(
      "simulate",
      "Drive a scenario in closed loop; a simulated laser finds what the map does not show and "
      "the path ahead is deformed: trace.json, figures, animation.html");
  simulate->add_option("scenario", scenario_file, "Scenario file (format: docs/scenario.md)")
      ->required();
  addOutOption(*simulate, simulate_options, true);
  addCommonFlags(*simulate, simulate_options, "Write trace.json only");

  RunOptions demo_options;
  demo_options.out = "pathdeform-demo";
  auto* demo = app.add_subcommand(
      "demo",
      "The built-in demo: Hilare 2 and its trailer in a corridor with furniture not on its map "
      "(simulate; --static: the offline deformation)");
  addOutOption(*demo, demo_options, false);
  demo->add_flag("--static", demo_options.static_demo,
                 "Offline deformation of the whole path (result.json) instead of the simulation");
  addSnapshotsOption(*demo, demo_options);
  addCommonFlags(*demo, demo_options, "Write the JSON file only");

  const pathdeform::cli::Subcommand bench = pathdeform::cli::addBenchCommand(app);
  const pathdeform::cli::Subcommand campaign = pathdeform::cli::addCampaignCommand(app);
  const pathdeform::cli::Subcommand campaign_merge = pathdeform::cli::addCampaignMergeCommand(app);
  const pathdeform::cli::Subcommand barn = pathdeform::cli::addBarnCommand(app);
  const pathdeform::cli::Subcommand plan_bench = pathdeform::cli::addPlanBenchCommand(app);
  plan_bench.command->footer(kFooter);
  bench.command->footer(kFooter);
  barn.command->footer(kFooter);
  campaign.command->footer(kFooter);
  campaign_merge.command->footer(kFooter);

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return error(std::string(e.what()) + " (run with --help for usage)", kExitBadInput);
  }
  armWallClockGuard(max_wall_time);

  if (deform->parsed()) {
    Scenario scenario = loadScenarioFile(scenario_file);
    return runDeform(scenario, deform_options);
  }
  if (plan->parsed()) {
    Scenario scenario = loadScenarioFile(scenario_file);
    return runPlan(scenario, plan_options);
  }
  if (simulate->parsed()) {
    Scenario scenario = loadScenarioFile(scenario_file);
    return runSimulate(scenario, simulate_options);
  }
  if (bench.command->parsed()) return bench.run();
  if (campaign.command->parsed()) return campaign.run();
  if (campaign_merge.command->parsed()) return campaign_merge.run();
  if (barn.command->parsed()) return barn.run();
  if (plan_bench.command->parsed()) return plan_bench.run();
  return runDemo(demo_options);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return mainImpl(argc, argv);
  } catch (const pathdeform::io::ScenarioError& e) {
    return error(e.what(), kExitBadInput);
  } catch (const InputError& e) {
    return error(e.what(), kExitBadInput);
  } catch (const std::exception& e) {
    return error(std::string("internal error: ") + e.what(), kExitInternal);
  } catch (...) {
    return error("internal error: unknown exception", kExitInternal);
  }
}
