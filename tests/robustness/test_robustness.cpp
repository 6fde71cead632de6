// Robustness of the library on bad input: every bad fixture is one ScenarioError naming its
// field, truncated and mutated scenario files never throw anything else, a 10^6-point scan
// and an empty one are handled, maps that are not regular files or whose header promises
// more pixels than the file holds are refused before anything blocks or is allocated, and
// the core's entry points reject non-finite numbers with a status. Regression tests for what
// the fuzzers found are at the end.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include "pathdeform/deformer.hpp"
#include "pathdeform/io/scenario.hpp"
#include "pathdeform/io/map_file.hpp"
#include "pathdeform/maps/occupancy_map.hpp"

namespace pathdeform {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = PATHDEFORM_SOURCE_DIR;
const fs::path kData = kSource / "tests" / "data";

std::string readFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) /
                       ("pathdeform_robustness_" + std::to_string(::getpid())) / name;
  fs::create_directories(dir);
  return dir;
}

/// "" when the text parses, else the ScenarioError's message. Any other exception fails.
std::string parseError(const std::string& text, const std::string& source) {
  try {
    io::parseScenario(text, source);
  } catch (const io::ScenarioError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a ScenarioError: " << e.what();
    return "(other exception)";
  }
  return "";
}

/// The good scenario fixtures without a map (parsing them is fast).
std::vector<fs::path> goodFixtures() {
  std::vector<fs::path> files;
  for (const char* name : {"unicycle", "car", "samples", "json_style", "simulate_tiny",
                           "trailer_corridor", "endpoint_collision"})
    files.push_back(kData / (std::string(name) + ".yaml"));
  return files;
}

TEST(BadScenario, EveryFixtureIsOneLineNamingItsField) {
  const std::regex expect_line("^# expect: (.*)$");
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kData / "bad")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().filename().string());
    ++count;
    const std::string text = readFile(entry.path());
    std::string message;
    try {
      io::loadScenario(entry.path().string());
      ADD_FAILURE() << "accepted";
      continue;
    } catch (const io::ScenarioError& e) {
      message = e.what();
    }
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    std::smatch m;
    const std::string first = text.substr(0, text.find('\n'));
    if (std::regex_match(first, m, expect_line)) {
      EXPECT_NE(message.find(m[1].str()), std::string::npos)
          << "expected '" << m[1] << "' in: " << message;
    }
  }
  EXPECT_GE(count, 40);
}

TEST(BadScenario, EveryPrefixOfAGoodFileParsesOrIsAScenarioError) {
  for (const fs::path& file : goodFixtures()) {
    const std::string text = readFile(file);
    ASSERT_FALSE(text.empty()) << file;
    EXPECT_EQ(parseError(text, file.string()), "") << file;
    for (std::size_t n = 0; n < text.size(); ++n) {
      const std::string message = parseError(text.substr(0, n), file.string());
      EXPECT_EQ(message.find('\n'), std::string::npos) << file << " cut at " << n;
    }
  }
}

TEST(BadScenario, RandomByteMutationsParseOrAreScenarioErrors) {
  const unsigned seed = 20261214;
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  const std::string alphabet = "{}[]:,-#&*!|>'\"\n .0123456789eE+naifINF\t\x01\xff";
  for (const fs::path& file : goodFixtures()) {
    const std::string text = readFile(file);
    for (int trial = 0; trial < 300; ++trial) {
      std::string mutated = text;
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int e = 0; e < edits; ++e) {
        const std::size_t at = rng() % mutated.size();
        switch (rng() % 3) {
          case 0: mutated[at] = alphabet[rng() % alphabet.size()]; break;
          case 1: mutated.erase(at, 1 + rng() % 8); break;
          default: mutated.insert(at, 1, alphabet[rng() % alphabet.size()]);
        }
        if (mutated.empty()) mutated.push_back('x');
      }
      const std::string message = parseError(mutated, file.string());
      EXPECT_EQ(message.find('\n'), std::string::npos) << file << " trial " << trial;
    }
  }
}

/// A unicycle driving 6 m along y = 0 with `points` as obstacles.points.
std::string scanScenario(const std::string& points) {
  return "robot: {model: unicycle}\n"
         "path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 6}], step: 0.1}\n"
         "deformation: {max_iterations: 5}\n"
         "obstacles:\n  points: " +
         points + "\n";
}

TEST(Scans, EmptyScanIsCollisionFree) {
  const io::Scenario scenario = io::parseScenario(scanScenario("[]"), "empty_scan.yaml");
  EXPECT_TRUE(scenario.obstaclePoints().empty());
  Deformer deformer(*scenario.model, scenario.bodies, scenario.settings);
  Path path = scenario.initial_path;
  EXPECT_EQ(deformer.deform(path, ObstaclePoints(scenario.obstaclePoints())).status,
            Status::CollisionFree);
}

TEST(Scans, MillionPointScanIsHandled) {
  // 10^6 points on a ring of radius 3..4 m around (3, 10): far from the path, so the run
  // is collision-free, but every point goes through the parser and the k-d tree.
  const unsigned seed = 7;
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI), radius(3.0, 4.0);
  std::string points = "[";
  constexpr int kPoints = 1'000'000;
  points.reserve(kPoints * 28);
  char buffer[64];
  for (int i = 0; i < kPoints; ++i) {
    const double a = angle(rng), r = radius(rng);
    std::snprintf(buffer, sizeof buffer, "%s[%.4f, %.4f]", i ? ", " : "", 3.0 + r * std::cos(a),
                  10.0 + r * std::sin(a));
    points += buffer;
  }
  points += "]";
  const io::Scenario scenario = io::parseScenario(scanScenario(points), "million.yaml");
  ASSERT_EQ(scenario.points.size(), std::size_t(kPoints));
  Deformer deformer(*scenario.model, scenario.bodies, scenario.settings);
  Path path = scenario.initial_path;
  EXPECT_EQ(deformer.deform(path, ObstaclePoints(scenario.obstaclePoints())).status,
            Status::CollisionFree);
}

TEST(Maps, NotARegularFileIsRefusedWithoutBlocking) {
  const fs::path dir = scratch("fifo");
  const fs::path fifo = dir / "map.yaml";
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    io::loadMap(fifo.string());
    ADD_FAILURE() << "a FIFO was loaded";
  } catch (const maps::MapError& e) {
    EXPECT_NE(std::string(e.what()).find("file: cannot read file (a FIFO; a map YAML is a regular file)"),
              std::string::npos)
        << e.what();
  }
  // The image a FIFO too.
  const fs::path image = dir / "image.pgm";
  fs::remove(image);
  ASSERT_EQ(::mkfifo(image.c_str(), 0600), 0);
  const fs::path yaml = dir / "fifo_image.yaml";
  std::ofstream(yaml) << "image: image.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\n"
                         "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  try {
    io::loadMap(yaml.string());
    ADD_FAILURE() << "a FIFO image was loaded";
  } catch (const maps::MapError& e) {
    EXPECT_NE(std::string(e.what()).find("image: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
}

TEST(Maps, HeaderPromisingMorePixelsThanTheFileHoldsIsTruncated) {
  const fs::path dir = scratch("huge_header");
  const fs::path yaml = dir / "map.yaml";
  std::ofstream(yaml) << "image: image.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\n"
                         "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  for (const std::string header : {"P5\n20000 20000\n255\n", "P2\n20000 20000\n255\n",
                                   "P5\n20000 20000\n65535\n"}) {
    std::ofstream(dir / "image.pgm", std::ios::binary) << header << "\x01\x02\x03";
    try {
      io::loadMap(yaml.string());
      ADD_FAILURE() << "loaded";
    } catch (const maps::MapError& e) {
      EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("20000 x 20000"), std::string::npos) << e.what();
    }
  }
}

TEST(Core, NonFinitePathIsInvalidInput) {
  const Unicycle model;
  Deformer deformer(model, {Body(0, {{-0.4, -0.3}, {0.4, -0.3}, {0.4, 0.3}, {-0.4, 0.3}})}, {});
  Mat samples = Mat::Zero(3, 11);
  for (int j = 0; j <= 10; ++j) samples(0, j) = 0.1 * j;
  for (double bad : {std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
    Mat q = samples;
    q(1, 5) = bad;
    Path path(1.0, q);
    const auto result = deformer.deform(path, ObstaclePoints({Vec2(0.5, 0.2)}));
    EXPECT_EQ(result.status, Status::InvalidInput);
    EXPECT_FALSE(result.message.empty());
  }
}

TEST(Core, SettingsValidateNamesTheField) {
  DeformationSettings s;
  s.d0 = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(s.validate().rfind("d0:", 0), 0u) << s.validate();
  s = {};
  s.eta_max = std::numeric_limits<double>::infinity();
  EXPECT_EQ(s.validate().rfind("eta_max:", 0), 0u) << s.validate();
  const Unicycle model;
  EXPECT_THROW(Deformer(model, {}, s), std::invalid_argument);
}

// --- regressions: inputs the fuzzers found (see also regressions/<target>/) ---------------

// fuzz_scenario: yaml-cpp 0.7's LoadAll never returns (and eats memory) when a ',' stands
// where a document's node should start.
TEST(Regression, StrayCommaIsASyntaxErrorNotAHang) {
  for (const std::string text : {", a", "- a\n, b", "[a], b", "\"a\", b", "--- , a",
                                 "robot: {model: unicycle}\n---\n, b"}) {
    const std::string message = parseError(text, "stray.yaml");
    EXPECT_NE(message.find("YAML syntax error at line"), std::string::npos) << message;
    EXPECT_NE(message.find("unexpected ','"), std::string::npos) << message;
  }
  EXPECT_NE(parseError("a: 1\n---\nb: 2\n", "two.yaml").find("expected one YAML document (got 2)"),
            std::string::npos);
}

// fuzz_scenario: yaml-cpp quotes the offending character, which may be a newline.
TEST(Regression, SyntaxErrorMessageIsOneLine) {
  for (const std::string text : {"name: \"a\\\rb\"\n", "name: \"a\\\x0b\"\n"}) {
    const std::string message = parseError(text, "escape.yaml");
    EXPECT_NE(message.find("unknown escape character"), std::string::npos) << message;
    EXPECT_EQ(message.find_first_of("\r\n\x0b"), std::string::npos) << message;
  }
}

// fuzz_scenario: a turn of pi or more per step did not read back the same as path.samples.
TEST(Regression, StepTooCoarseForTheTurnIsRejected) {
  const std::string message = parseError(
      "robot: {model: car}\npath: {start: [0, 0, 0, 1.5679], segments: [{inputs: [1, 0], "
      "length: 4}], step: 0.02}\n",
      "coarse.yaml");
  EXPECT_EQ(message.rfind("path.step: too coarse for these inputs: theta turns by", 0), 0u)
      << message;
}

// fuzz_deformer: a non-finite or absurd cell count was cast to int (undefined behaviour).
TEST(Regression, IntegrateInputsRefusesNonFiniteOrHugeGrids) {
  const Unicycle model;
  const Vec start = Vec::Zero(3);
  auto segment = [](double length) { return InputSegment{Eigen::Vector2d(1.0, 0.0), length}; };
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(integrateInputs(model, start, {segment(inf)}, inf), std::invalid_argument);
  EXPECT_THROW(integrateInputs(model, start, {segment(inf)}, 0.1), std::invalid_argument);
  EXPECT_THROW(integrateInputs(model, start, {segment(1.0)}, inf), std::invalid_argument);
  EXPECT_THROW(integrateInputs(model, start, {segment(1e300)}, 1e-300), std::invalid_argument);
  EXPECT_EQ(integrateInputs(model, start, {segment(1.0)}, 0.1).cells(), 10);
}

}  // namespace
}  // namespace pathdeform
