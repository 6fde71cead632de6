// pathdeform campaign: randomized, reproducible campaigns re-checked by the independent
// checker (docs/reliability.md).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>
#include <unistd.h>

#include "commands.hpp"
#include "pathdeform/campaign/campaign.hpp"

namespace pathdeform::cli {

namespace {

struct CampaignOptions {
  std::string model = "all";
  int count = 100;
  std::uint64_t seed = 1;
  std::string out;
  int threads = 0;
  int max_failure_files = 100;
  int closed_loop_every = 20;
  std::string maps;
  int real_map_every = -1;  // -1: not given (10 with --maps, none without)
  double real_map_plan_time = campaign::GeneratorSettings().real_map_plan_time;
  int real_map_plan_iterations = campaign::GeneratorSettings().real_map_plan_iterations;
  bool no_verify = false;
  bool strict = false;
  bool quiet = false;
  std::string shard;
};

struct MergeOptions {
  std::vector<std::string> shards;
  std::string out;
};

/// "a,b" -> {"a", "b"} (an empty name stays, and the check names it).
std::vector<std::string> splitModels(const std::string& value) {
  std::vector<std::string> out;
  std::string::size_type start = 0;
  for (;;) {
    const auto comma = value.find(',', start);
    out.push_back(value.substr(start, comma - start));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

}  // namespace

Subcommand addCampaignCommand(CLI::App& app) {
  auto options = std::make_shared<CampaignOptions>();
  Subcommand sub;
  sub.command = app.add_subcommand(
      "campaign",
      "Random, reproducible scenarios per model (deformations and closed-loop runs), run on all "
      "cores and re-checked by the independent checker: DIR/campaign.json, failing cases in "
      "DIR/failures/. Exit 0 when there is no false success, no invariant violation and no "
      "closed-loop run that collided, 1 otherwise (docs/reliability.md)");
  CLI::App* c = sub.command;
  // The models the campaign draws robots for (the registry's, campaignModels()), or all.
  std::vector<std::string> models = campaign::campaignModels();
  std::string model_help;
  for (const std::string& m : models) model_help += m + ", ";
  models.push_back("all");
  c->add_option("--model,-m", options->model,
                model_help + "all, or several separated by commas (car_trailer,two_trailers)")
      ->check(CLI::Validator(
          [models, model_help](std::string& value) -> std::string {
            if (value == "all") return {};
            for (const std::string& m : splitModels(value))
              if (m == "all" || std::find(models.begin(), models.end(), m) == models.end())
                return "unknown model '" + m + "' (expected " + model_help + "or all)";
            return {};
          },
          "MODEL[,MODEL...]"))
      ->capture_default_str();
  c->add_option("--count,-n", options->count, "Scenarios per model")
      ->check(CLI::Range(1, 10'000'000))
      ->capture_default_str();
  c->add_option("--seed,-s", options->seed, "Campaign seed: the same seed gives the same cases")
      ->capture_default_str();
  c->add_option("--out,-o", options->out, "Output directory (created if needed)")->required();
  c->add_option("--threads,-j", options->threads,
                "Worker threads (0: all cores; the results do not depend on it)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  c->add_option("--max-failure-files", options->max_failure_files,
                "Failing cases written as scenario files, per model (the first by index)")
      ->check(CLI::Range(0, 10'000'000))
      ->capture_default_str();
  c->add_option("--closed-loop-every", options->closed_loop_every,
                "One case in this many is a closed-loop simulation (0: none)")
      ->check(CLI::Range(0, 1'000'000))
      ->capture_default_str();
  c->add_option("--maps", options->maps,
                "Folder of map_server maps (YAML files in it and in its subfolders, e.g. "
                "../shared/data/maps): adds closed-loop cases on them, start and goal drawn in "
                "free space, the path planned, unknown boxes on it (docs/reliability.md)")
      ->check(CLI::ExistingDirectory);
  c->add_option("--real-map-every", options->real_map_every,
                "One case in this many (index % K == 0) is a real-map run; needs --maps "
                "(default with --maps: 10; 1: every case)")
      ->check(CLI::Range(1, 1'000'000));
  c->add_option("--real-map-plan-iterations", options->real_map_plan_iterations,
                "The planner's work budget in real-map cases (first plan and replans): "
                "iterations of its searches (path.planner.iterations); 0: the time alone")
      ->check(CLI::Range(0, 1'000'000'000))
      ->capture_default_str();
  c->add_option("--real-map-plan-time", options->real_map_plan_time,
                "The planner's wall-clock cap in real-map cases (first plan and replans) [s]")
      ->check(CLI::Range(1e-3, 3600.0))
      ->capture_default_str();
  c->add_flag("--no-verify", options->no_verify,
              "Do not reload and re-run the written failure files");
  c->add_flag("--strict", options->strict,
              "Also count a failed result outside the deviation, steering or hitch bound as an "
              "invariant violation");
  c->add_flag("--quiet,-q", options->quiet, "No progress on stderr (the table is still printed)");
  c->add_option("--shard", options->shard,
                "Run only shard K of N (K/N, 1 <= K <= N): the cases of each kind are dealt to "
                "the shards in turn; DIR gets the shard's campaign.json, cases.jsonl and failure "
                "files, for pathdeform campaign-merge")
      ->check([](const std::string& text) {
        try {
          campaign::parseShard(text);
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      });

  sub.run = [options]() {
    campaign::CampaignSettings settings;
    if (options->model != "all") settings.models = splitModels(options->model);
    settings.count = options->count;
    settings.seed = options->seed;
    settings.threads = options->threads;
    settings.max_failure_files = options->max_failure_files;
    settings.generator.closed_loop_every = options->closed_loop_every;
    if (options->maps.empty()) {
      if (options->real_map_every > 0)
        throw InputError("campaign: --real-map-every needs --maps DIR");
    } else {
      settings.generator.real_map_every = options->real_map_every > 0 ? options->real_map_every : 10;
      settings.generator.maps_dir = options->maps;
      settings.generator.real_map_plan_time = options->real_map_plan_time;
      settings.generator.real_map_plan_iterations = options->real_map_plan_iterations;
      try {
        settings.generator.maps = campaign::findMaps(options->maps);
        for (const std::string& name : settings.generator.maps)  // bad maps: exit 2, before any output
          campaign::preloadMap((std::filesystem::path(options->maps) / name).string());
      } catch (const std::invalid_argument& e) {
        throw InputError(e.what());
      }
    }
    settings.verify_reproduction = !options->no_verify;
    settings.strict = options->strict;
    if (!options->shard.empty()) settings.shard = campaign::parseShard(options->shard);
    settings.out = makeOutputDirectory(options->out).string();

    const bool tty = isatty(fileno(stderr)) != 0;
    int last_percent = -1;
    auto progress = [&](int done, int total) {
      if (options->quiet) return;
      const int percent = static_cast<int>(100LL * done / total);
      if (percent == last_percent && done != total) return;
      if (!tty && percent % 10 != 0 && done != total) return;
      last_percent = percent;
      std::fprintf(stderr, tty ? "\rcampaign: %d of %d cases (%d%%) " : "campaign: %d of %d cases (%d%%)\n",
                   done, total, percent);
      if (tty && done == total) std::fputc('\n', stderr);
      std::fflush(stderr);
    };
    campaign::CampaignResult result;
    try {
      result = campaign::runCampaign(settings, progress);
    } catch (const std::invalid_argument& e) {  // bad settings, a map that does not load
      throw InputError(e.what());
    }
    std::cout << campaign::summaryTable(result)
              << "-> " << (std::filesystem::path(settings.out) / "campaign.json").string()
              << std::endl;
    return result.ok() ? 0 : 1;
  };
  return sub;
}

Subcommand addCampaignMergeCommand(CLI::App& app) {
  auto options = std::make_shared<MergeOptions>();
  Subcommand sub;
  sub.command = app.add_subcommand(
      "campaign-merge",
      "Merge the output directories of the N shards of one campaign (pathdeform campaign "
      "--shard K/N) into DIR/campaign.json and DIR/failures/: the result of the unsharded "
      "campaign with the same settings, timing aside. Exit 0 when there is no false success "
      "and no invariant violation, 1 otherwise, 2 when the shards do not make one campaign "
      "(docs/reliability.md)");
  CLI::App* c = sub.command;
  c->add_option("shards", options->shards, "The shards' output directories, in any order")
      ->required();
  c->add_option("--out,-o", options->out, "Output directory (created if needed)")->required();
  sub.run = [options]() {
    checkOutputName(options->out);
    // Every shard is read (and checked) before the output folder is made.
    std::string out = options->out;
    campaign::CampaignResult result;
    try {
      campaign::mergeShards(options->shards, options->out, false);
      out = makeOutputDirectory(options->out).string();
      result = campaign::mergeShards(options->shards, out);
    } catch (const campaign::MergeError& e) {
      throw InputError(std::string("campaign-merge: ") + e.what());
    }
    std::cout << campaign::summaryTable(result)
              << "-> " << (std::filesystem::path(out) / "campaign.json").string() << std::endl;
    return result.ok() ? 0 : 1;
  };
  return sub;
}

}  // namespace pathdeform::cli
