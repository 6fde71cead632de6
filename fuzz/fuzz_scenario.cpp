// Fuzz target: arbitrary bytes as a scenario file. parseScenario may only throw
// io::ScenarioError; a scenario it accepts must build a Deformer and its obstacle points,
// and io::scenarioYaml must write it so that it reads back to the same text.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "pathdeform/deformer.hpp"
#include "pathdeform/io/scenario.hpp"

namespace {

[[noreturn]] void bug(const char* what, const char* detail) {
  std::fprintf(stderr, "fuzz_scenario: %s: %s\n", what, detail);
  std::abort();
}

/// Relative `map:` paths resolve against the source's directory: an empty scratch
/// directory, so that the fuzzer cannot wander into the real (slow to load) maps.
const std::string& source() {
  static const std::string name = [] {
    const auto dir = std::filesystem::temp_directory_path() / "pathdeform-fuzz-scenario";
    std::filesystem::create_directories(dir);
    // `map: map.yaml` finds a tiny 8 x 8 map: walls around a free square.
    std::ofstream(dir / "map.yaml") << "image: map.pgm\nresolution: 0.5\norigin: [-1, -1, 0]\n"
                                       "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    std::string pixels;
    for (int r = 0; r < 8; ++r)
      for (int c = 0; c < 8; ++c) pixels += (r % 7 == 0 || c % 7 == 0) ? '\0' : '\xfe';
    std::ofstream(dir / "map.pgm", std::ios::binary) << "P5\n8 8\n255\n" << pixels;
    return (dir / "fuzz.yaml").string();
  }();
  return name;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  pathdeform::io::Scenario scenario;
  try {
    scenario = pathdeform::io::parseScenario(text, source());
  } catch (const pathdeform::io::ScenarioError& e) {
    const std::string message = e.what();
    if (message.empty() || message.find('\n') != std::string::npos)
      bug("error message is not one line", message.c_str());
    return 0;
  } catch (const std::exception& e) {
    bug("parseScenario threw something other than ScenarioError", e.what());
  } catch (...) {
    bug("parseScenario threw a non-std exception", "");
  }
  // Accepted: the rest of the pipeline must take it without complaint.
  if (!scenario.model) bug("accepted scenario without a model", "");
  try {
    pathdeform::Deformer deformer(*scenario.model, scenario.bodies, scenario.settings);
    const auto points = scenario.obstaclePoints();
    for (const auto& p : points)
      if (!p.allFinite()) bug("non-finite obstacle point", "");
    if (scenario.initial_path.sampleCount() > 0) {
      if (scenario.initial_path.n() != scenario.model->n()) bug("path of the wrong size", "");
      if (!scenario.initial_path.samples().allFinite()) bug("non-finite initial path", "");
    } else if (!scenario.needsPlanning()) {
      bug("accepted scenario with neither a path nor a goal", "");
    }
  } catch (const std::exception& e) {
    bug("an accepted scenario is rejected downstream", e.what());
  }
  // scenarioYaml writes what parseScenario reads back to the same scenario.
  std::string written;
  try {
    written = pathdeform::io::scenarioYaml(scenario);
    const std::string again = pathdeform::io::scenarioYaml(
        pathdeform::io::parseScenario(written, source()));
    if (again != written) {
      std::size_t at = 0;  // the first differing line, in full
      while (at < written.size() && at < again.size() && written[at] == again[at]) ++at;
      const std::size_t from = written.rfind('\n', at) == std::string::npos
                                   ? 0 : written.rfind('\n', at) + 1;
      std::fprintf(stderr, "first write: %s\nsecond write: %s\n",
                   written.substr(from, written.find('\n', at) - from).c_str(),
                   again.substr(from, again.find('\n', at) - from).c_str());
      bug("scenarioYaml does not round-trip", "");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "written:\n%s\n", written.c_str());
    bug("the written scenario does not read back", e.what());
  }
  return 0;
}
