// pathdeform plan-bench: the planner on random start/goal pairs of real maps (issue 16,
// docs/planning.md).
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <memory>

#include "commands.hpp"
#include "pathdeform/campaign/generator.hpp"
#include "pathdeform/campaign/planning_bench.hpp"

namespace pathdeform::cli {

namespace {
struct PlanBenchOptions {
  std::string maps;
  std::string model = "trailer";
  std::string out;
  campaign::PlanningBenchSettings settings;
  bool quiet = false;
};
}  // namespace

Subcommand addPlanBenchCommand(CLI::App& app) {
  auto options = std::make_shared<PlanBenchOptions>();
  Subcommand sub;
  sub.command = app.add_subcommand(
      "plan-bench",
      "The planner on random start/goal pairs of every map of a folder (any heading, the "
      "trailer straight; the campaign's real-map robots), each planned within --time-limit, "
      "every path re-checked by the independent checker: DIR/planning.json and a table on "
      "stdout (docs/planning.md). Exit 0 when every planned path passed the checker");
  CLI::App* c = sub.command;
  c->add_option("--maps", options->maps, "Folder of map_server YAML maps")
      ->required()
      ->check(CLI::ExistingDirectory);
  c->add_option("--model", options->model, "unicycle, trailer, car or all")
      ->capture_default_str();
  c->add_option("--pairs", options->settings.pairs, "Pairs per map and model")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  c->add_option("--seed", options->settings.seed, "Seed of the draws")->capture_default_str();
  c->add_option("--time-limit", options->settings.time_limit, "Planner time limit per pair [s]")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 600.0));
  c->add_option("--iterations", options->settings.iterations,
                "planner.iterations per pair (0: the time limit alone)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000000));
  c->add_option("--threads", options->settings.threads, "Parallel plans (0: every core)")
      ->check(CLI::Range(0, 1024));
  c->add_option("--out,-o", options->out, "Output directory (created if needed)")->required();
  c->add_flag("--quiet,-q", options->quiet, "No progress and no table");
  sub.run = [options] {
    campaign::PlanningBenchSettings settings = options->settings;
    if (options->model == "all")
      settings.models = {"unicycle", "trailer", "car"};
    else if (options->model == "unicycle" || options->model == "trailer" || options->model == "car")
      settings.models = {options->model};
    else
      throw InputError("--model: expected unicycle, trailer, car or all (got " + options->model +
                       ")");
    try {
      for (const std::string& map : campaign::findMaps(options->maps))
        settings.maps.push_back((std::filesystem::path(options->maps) / map).string());
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("--maps: ") + e.what());
    }
    const std::filesystem::path dir = makeOutputDirectory(options->out);
    std::filesystem::create_directories(dir / "failures");
    settings.failures_dir = (dir / "failures").string();
    campaign::PlanningProgress progress;
    if (!options->quiet)
      progress = [](const campaign::PlanningTaskResult& t) {
        std::cerr << t.model << " " << t.map << " #" << t.index << ": " << t.status << " in "
                  << t.time << " s" << (t.status == "planned" && !t.checked ? " (CHECKER)" : "")
                  << "\n";
      };
    const campaign::PlanningBenchReport report = campaign::runPlanningBench(settings, progress);
    writeAtomically(dir / "planning.json", campaign::planningBenchJson(report).dump(2) + "\n");
    if (!options->quiet) std::cout << campaign::planningBenchTable(report) << std::flush;
    for (const campaign::PlanningTaskResult& t : report.tasks)
      if (t.status == "planned" && !t.checked) return 1;
    return 0;
  };
  return sub;
}

}  // namespace pathdeform::cli
