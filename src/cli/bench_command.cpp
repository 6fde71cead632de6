// pathdeform bench [--quick] [--out DIR]: timings (docs/performance.md) as bench.json, a
// table on stdout and figures.

#include <iostream>

#include "commands.hpp"
#include "pathdeform/bench/bench.hpp"

namespace pathdeform::cli {

namespace {
struct BenchOptions {
  bool quick = false;
  bool no_figures = false;
  bool quiet = false;
  std::string out = "pathdeform-bench";
  std::string examples;
};
}  // namespace

Subcommand addBenchCommand(CLI::App& app) {
  auto options = std::make_shared<BenchOptions>();
  Subcommand sub;
  sub.command = app.add_subcommand(
      "bench",
      "Benchmarks on a release build: one deformation iteration across path samples N, "
      "Fourier order q and obstacle points M; time to a collision-free path on reference "
      "scenarios against OMPL replanning from scratch; the measured peak. Writes "
      "DIR/bench.json, figures and a table on stdout (schema: docs/performance.md)");
  sub.command->add_flag("--quick", options->quick,
                        "Fewer sizes and repeats (under a minute): a smoke check");
  sub.command->add_option("--out,-o", options->out, "Output directory (created if needed)")
      ->capture_default_str();
  sub.command->add_option("--examples", options->examples,
                          "Directory of the example scenarios (default: the source tree's)");
  sub.command->add_flag("--no-figures", options->no_figures, "Write bench.json only");
  sub.command->add_flag("--quiet,-q", options->quiet, "No table and no progress");
  sub.run = [options] {
    const std::filesystem::path dir = makeOutputDirectory(options->out);
    bench::BenchSettings settings = options->quick ? bench::quickSettings() : bench::BenchSettings{};
    settings.examples_dir = options->examples;
    if (!settings.examples_dir.empty() && !std::filesystem::is_directory(settings.examples_dir))
      throw InputError("--examples: " + settings.examples_dir + " is not a directory");
    bench::Progress progress;
    if (!options->quiet) progress = [](const std::string& s) { std::cerr << s << std::endl; };
    const bench::BenchReport report = bench::runBench(settings, progress);
    writeAtomically(dir / "bench.json", bench::benchJson(report).dump(2) + "\n");
    if (!options->no_figures) bench::writeBenchFigures(report, dir.string());
    if (!options->quiet) std::cout << bench::benchTable(report) << std::flush;
    return 0;
  };
  return sub;
}

}  // namespace pathdeform::cli
