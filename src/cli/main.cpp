// pathdeform: deform a scenario's path and write result.json and figures.
//
// Exit codes: 0 collision-free, 1 the run ended otherwise (result.json written), 2 bad input
// (nothing written), 3 internal error.

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

#include "pathdeform/io/result.hpp"
#include "pathdeform/io/scenario.hpp"
#include "pathdeform/record.hpp"
#include "pathdeform/render/figures.hpp"

#ifndef PATHDEFORM_VERSION
#define PATHDEFORM_VERSION "(version not set by the build)"
#endif

namespace {

namespace fs = std::filesystem;
using pathdeform::io::Scenario;

constexpr int kExitCollisionFree = 0;
constexpr int kExitOtherStatus = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitInternal = 3;

constexpr const char* kFooter =
    "Exit codes:\n"
    "  0  the deformed path is collision-free\n"
    "  1  the run ended otherwise (max_iterations, stalled, endpoint_in_collision, ...);\n"
    "     result.json is written with that status\n"
    "  2  bad input (scenario file, command line); nothing is written\n"
    "  3  internal error, or the output could not be written\n"
    "Scenario and result formats: docs/scenario.md.";

/// Bad input that is not in the scenario (an unusable --out), exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunOptions {
  std::string out;
  int snapshots = 6;
  bool no_figures = false;
  bool quiet = false;
};

void addRunOptions(CLI::App& command, RunOptions& options, bool out_required) {
  auto* out = command.add_option("--out,-o", options.out, "Output directory (created if needed)");
  if (out_required)
    out->required();
  else
    out->capture_default_str();
  command.add_option("--snapshots", options.snapshots, "Intermediate paths kept for the figures")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  command.add_flag("--no-figures", options.no_figures, "Write result.json only");
  command.add_flag("--quiet,-q", options.quiet,
                   "No summary line on stdout (errors still go to stderr)");
  command.footer(kFooter);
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

/// Writes text to `file` through a temporary file in the same directory, so that a reader
/// never sees a half-written file.
void writeAtomically(const fs::path& file, const std::string& text) {
  const fs::path temporary = file.parent_path() / ("." + file.filename().string() + ".tmp");
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error(temporary.string() + ": cannot write file");
  }
  std::error_code ec;
  fs::rename(temporary, file, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw std::runtime_error(file.string() + ": cannot write file");
  }
}

int run(const Scenario& scenario, const RunOptions& options) {
  const fs::path dir = options.out;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError(options.out + ": cannot create output directory" +
                     (ec ? " (" + ec.message() + ")" : std::string()));

  pathdeform::Deformer deformer(*scenario.model, scenario.bodies, scenario.settings);
  const pathdeform::ObstaclePoints obstacles(scenario.obstaclePoints());
  const pathdeform::DeformationRecord record =
      pathdeform::recordDeformation(deformer, scenario.initial_path, obstacles, options.snapshots);

  const fs::path result_file = dir / "result.json";
  writeAtomically(result_file,
                  pathdeform::io::resultJson(scenario, record)
                          .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) +
                      "\n");
  if (!options.no_figures) pathdeform::render::writeFigures(scenario, record, dir.string());

  const auto status = record.result.status;
  if (!options.quiet) {
    const auto& m = record.metrics;
    const int iterations = record.result.iterations;
    std::cout << pathdeform::to_string(status) << " after " << iterations
              << (iterations == 1 ? " iteration" : " iterations") << " in "
              << formatTime(record.compute_time) << "; min clearance "
              << (std::isfinite(m.min_clearance) ? formatGeneral(m.min_clearance) + " m"
                                                 : std::string("n/a (no obstacle in range)"))
              << "; endpoint error " << formatGeneral(m.endpoint_error) << "; max |u_perp| "
              << formatGeneral(m.max_nonholonomic_deviation) << " -> " << result_file.string()
              << std::endl;
    if (status != pathdeform::Status::CollisionFree && !record.result.message.empty())
      std::cerr << "pathdeform: " << pathdeform::to_string(status) << ": " << record.result.message
                << std::endl;
  }
  return status == pathdeform::Status::CollisionFree ? kExitCollisionFree : kExitOtherStatus;
}

int error(const std::string& message, int code) {
  std::cerr << "pathdeform: error: " << message << std::endl;
  return code;
}

int mainImpl(int argc, char** argv) {
  CLI::App app{
      "pathdeform: reactive path deformation for nonholonomic mobile robots\n"
      "(Lamiraux, Bonnafous, Lefebvre 2004). Deforms a scenario's initial path away from\n"
      "its obstacles and writes DIR/result.json and figures.",
      "pathdeform"};
  app.set_version_flag("--version", std::string("pathdeform ") + PATHDEFORM_VERSION);
  app.require_subcommand(1);
  app.footer(kFooter);

  RunOptions deform_options;
  std::string scenario_file;
  auto* deform = app.add_subcommand("deform", "Deform the path of a scenario file (YAML or JSON)");
  deform->add_option("scenario", scenario_file, "Scenario file (format: docs/scenario.md)")
      ->required();
  addRunOptions(*deform, deform_options, true);

  RunOptions demo_options;
  demo_options.out = "pathdeform-demo";
  auto* demo = app.add_subcommand(
      "demo", "Run the built-in demo: Hilare 2 with its trailer in a furnished corridor");
  addRunOptions(*demo, demo_options, false);

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return error(std::string(e.what()) + " (run with --help for usage)", kExitBadInput);
  }

  if (deform->parsed()) {
    std::optional<Scenario> scenario;
    try {
      scenario = pathdeform::io::loadScenario(scenario_file);
    } catch (const pathdeform::io::ScenarioError& e) {
      // Field errors ("path.step: ...") do not name the file; file errors already do.
      const std::string message = e.what();
      if (message.rfind(scenario_file + ": ", 0) == 0) throw;
      throw pathdeform::io::ScenarioError(scenario_file + ": " + message);
    }
    return run(*scenario, deform_options);
  }
  return run(pathdeform::io::parseScenario(pathdeform::io::demoScenarioText(), "demo"),
             demo_options);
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
