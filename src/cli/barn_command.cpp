// pathdeform barn: the BARN benchmark on a folder of its worlds (docs/reliability.md).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <unistd.h>

#include "commands.hpp"
#include "pathdeform/campaign/barn.hpp"
#include "pathdeform/io/trace.hpp"
#include "pathdeform/render/figures.hpp"

namespace pathdeform::cli {

namespace {

struct BarnOptions {
  std::string dir;
  std::string out;
  std::string robot;
  std::vector<int> worlds;
  double speed = 0.0;      // 0: the robot file's
  double clearance = -1.0;  // < 0: the robot file's
  int threads = 0;
  int repeats = 1;
  bool quiet = false;
  bool no_figure = false;
};

std::string worldName(int world) {
  char name[32];
  std::snprintf(name, sizeof name, "world_%03d", world);
  return name;
}

}  // namespace

Subcommand addBarnCommand(CLI::App& app) {
  auto options = std::make_shared<BarnOptions>();
  Subcommand sub;
  sub.command = app.add_subcommand(
      "barn",
      "The BARN benchmark: one closed-loop run per world of a folder of BARN worlds (e.g. "
      "../shared/data/barn), the robot without a map, on all cores, re-checked by the "
      "independent checker and scored as the challenge scores it: DIR/barn.json, DIR/barn.png, "
      "every world's scenario in DIR/worlds/ (the failures' trace.json beside). Exit 0 when "
      "no run collided, 1 otherwise (docs/reliability.md)");
  CLI::App* c = sub.command;
  c->add_option("worlds_dir", options->dir, "Folder of world_NNN.json tasks and their maps")
      ->required()
      ->check(CLI::ExistingDirectory);
  c->add_option("--out,-o", options->out, "Output directory (created if needed)")->required();
  c->add_option("--robot", options->robot,
                "A scenario file whose robot, sensors and settings are used in every world "
                "(its world, path and map are replaced); default: the challenge's Jackal");
  c->add_option("--worlds", options->worlds, "Only these world indices (e.g. --worlds 0 10 20)");
  c->add_option("--speed", options->speed, "Nominal speed [m/s] (default: the robot file's, 1)")
      ->check(CLI::Range(0.01, 2.0));
  c->add_option("--clearance", options->clearance,
                "Clearance the deformation and the planner keep [m] (default: the robot file's)")
      ->check(CLI::Range(0.0, 1.0));
  c->add_option("--repeats", options->repeats,
                "Runs per world, each with its own seeds for the sensor noise and the planner "
                "(the challenge runs each world several times)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  c->add_option("--threads,-j", options->threads,
                "Worker threads (0: all cores; the results do not depend on it)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  c->add_flag("--no-figure", options->no_figure, "Write barn.json only");
  c->add_flag("--quiet,-q", options->quiet, "No progress on stderr");

  sub.run = [options]() {
    io::Scenario robot = options->robot.empty()
                             ? io::parseScenario(campaign::barnRobotText(), "barn robot")
                             : io::loadScenario(options->robot);
    if (options->speed > 0.0) robot.simulation.speed = options->speed;
    if (options->clearance >= 0.0) {
      robot.settings.clearance = options->clearance;
      robot.planner.clearance = options->clearance;
      if (const std::string problem = robot.settings.validate(); !problem.empty())
        throw InputError("barn: --clearance: " + problem);
    }
    std::vector<campaign::BarnTask> tasks;
    try {
      tasks = campaign::loadBarnTasks(options->dir);
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());
    }
    if (!options->worlds.empty()) {
      const std::set<int> wanted(options->worlds.begin(), options->worlds.end());
      std::vector<campaign::BarnTask> kept;
      for (const campaign::BarnTask& t : tasks)
        if (wanted.count(t.world)) kept.push_back(t);
      for (const int w : wanted) {
        bool found = false;
        for (const campaign::BarnTask& t : kept) found = found || t.world == w;
        if (!found)
          throw InputError("barn: --worlds: no task for world " + std::to_string(w) + " in " +
                           options->dir);
      }
      tasks = std::move(kept);
    }
    // Every world's scenario is built (its map read) before any output: bad input exits 2.
    for (const campaign::BarnTask& t : tasks) {
      try {
        campaign::barnScenario(robot, t);
      } catch (const std::invalid_argument& e) {
        throw InputError(e.what());
      }
    }
    const std::filesystem::path out = makeOutputDirectory(options->out);

    const bool tty = isatty(fileno(stderr)) != 0;
    auto progress = [&](int done, int total) {
      if (options->quiet) return;
      std::fprintf(stderr, tty ? "\rbarn: %d of %d worlds " : "barn: %d of %d worlds\n", done,
                   total);
      if (tty && done == total) std::fputc('\n', stderr);
      std::fflush(stderr);
    };
    const campaign::BarnResult result = campaign::runBarn(robot, tasks, options->repeats, options->threads, progress);

    const std::filesystem::path worlds = out / "worlds";
    std::filesystem::create_directories(worlds);
    std::vector<render::GridRun> grid;
    bool ok = true;
    for (const campaign::BarnRun& r : result.runs) {
      const std::string name =
          worldName(r.task.world) + (result.repeats > 1 ? "_" + std::to_string(r.repeat) : "");
      io::saveScenario(r.scenario, (worlds / (name + ".yaml")).string());
      if (!r.success && r.trace.t.size() > 0)
        writeAtomically(worlds / (name + ".trace.json"),
                        io::traceJson(r.scenario, r.trace).dump(1) + "\n");
      ok = ok && !r.collision && r.status != "error";
      if (r.repeat == 0) {
        render::GridRun g;
        g.map = r.scenario.world_map;
        g.start = r.task.start.head<2>();
        g.goal = r.task.goal;
        g.goal_radius = r.task.goal_radius;
        grid.push_back(std::move(g));
      }
      render::GridRun::Track track;
      if (r.trace.q.cols() > 0) track.xy = r.trace.q.topRows(2);
      track.failed = !r.success;
      grid.back().tracks.push_back(std::move(track));
    }
    // Titles (short: the panels are narrow): world, the run's time and score, or its status;
    // with repeats, successes and mean score. The figure's title says so.
    for (std::size_t w = 0; w < grid.size(); ++w) {
      const auto first = result.runs.begin() + static_cast<std::ptrdiff_t>(w * result.repeats);
      const campaign::BarnRun& r = *first;
      char title[96];
      if (result.repeats == 1) {
        if (r.success)
          std::snprintf(title, sizeof title, "%d: %.1f s, %.2f", r.task.world,
                        r.traversal_time, r.score);
        else
          std::snprintf(title, sizeof title, "%d: %s", r.task.world, r.status.c_str());
      } else {
        int reached = 0;
        double score = 0.0;
        for (auto it = first; it != first + result.repeats; ++it) {
          reached += it->success ? 1 : 0;
          score += it->score;
        }
        std::snprintf(title, sizeof title, "%d: %d/%d, %.2f", r.task.world, reached,
                      result.repeats, score / result.repeats);
      }
      grid[w].title = title;
    }
    const nlohmann::json report = campaign::barnJson(result);
    writeAtomically(out / "barn.json", report.dump(1) + "\n");
    const nlohmann::json& s = report["summary"];
    char line[256];
    std::snprintf(line, sizeof line,
                  "BARN, %d worlds x %d: success %.1f %%, collision %.1f %%, timeout %.1f %%, mean "
                  "score %.3f (DWA: 88 %%, 4.8 %%, 7.2 %%)",
                  s["worlds"].get<int>(), s["repeats"].get<int>(), 100.0 * s["success_rate"].get<double>(),
                  100.0 * s["collision_rate"].get<double>(),
                  100.0 * s["timeout_rate"].get<double>(), s["mean_score"].get<double>());
    if (!options->no_figure) {
      // The figure's title: the summary without the baseline, and what the panels say.
      char heading[256];
      std::snprintf(heading, sizeof heading,
                    "BARN, %d worlds x %d: success %.1f %%, collision %.1f %%, mean score %.3f; "
                    "panels: %s",
                    s["worlds"].get<int>(), s["repeats"].get<int>(),
                    100.0 * s["success_rate"].get<double>(),
                    100.0 * s["collision_rate"].get<double>(), s["mean_score"].get<double>(),
                    result.repeats == 1 ? "world: time, score" : "world: goals reached, mean score");
      render::writeRunGrid(grid, heading, out.string(), "barn");
    }
    std::cout << line << "\n-> " << (out / "barn.json").string() << std::endl;
    return ok ? 0 : 1;
  };
  return sub;
}

}  // namespace pathdeform::cli
