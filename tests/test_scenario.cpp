// Scenario files: the documented examples parse, defaults apply, and every kind of bad input
// is a ScenarioError naming the field.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "pathdeform/io/scenario.hpp"

namespace pathdeform::io {
namespace {

namespace fs = std::filesystem;

const fs::path kData = fs::path(PATHDEFORM_SOURCE_DIR) / "tests" / "data";

std::string readText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The message of the ScenarioError that parsing `text` throws ("" when none is thrown).
std::string errorOf(const std::string& text) {
  try {
    parseScenario(text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

const char* kMinimalTrailer = R"(
robot: {model: trailer}
path:
  start: [0, 0, 0, 0]
  segments: [{inputs: [1, 0], length: 8}]
)";

/// kMinimalTrailer with `extra` appended (a top-level block).
std::string minimalWith(const std::string& extra) { return std::string(kMinimalTrailer) + extra; }

TEST(Scenario, ParsesTheTrailerExample) {
  const Scenario s = loadScenario((kData / "trailer_corridor.yaml").string());
  EXPECT_EQ(s.name, "corridor");
  ASSERT_TRUE(s.model);
  EXPECT_EQ(s.model->name(), "trailer");
  const auto& trailer = dynamic_cast<const Trailer&>(*s.model);
  EXPECT_DOUBLE_EQ(trailer.l_r(), 0.65);
  EXPECT_DOUBLE_EQ(trailer.l_t(), 0.90);
  EXPECT_DOUBLE_EQ(trailer.maxHitchAngle(), 1.2217);
  ASSERT_EQ(s.bodies.size(), 2u);
  EXPECT_EQ(s.bodies[0].frame, 0);
  EXPECT_EQ(s.bodies[1].frame, 1);
  EXPECT_TRUE(isConvexCounterClockwise(s.bodies[1].polygon));

  const Path& path = s.initial_path;
  EXPECT_EQ(path.n(), 4);
  EXPECT_NEAR(path.length(), 8.0, 1e-12);
  EXPECT_LE(path.step(), 0.04 + 1e-12);
  EXPECT_TRUE(path.front().isZero());
  EXPECT_NEAR(path.back()(0), 8.0, 1e-9);  // straight ahead at u_1 = 1
  EXPECT_NEAR(path.back().tail<3>().norm(), 0.0, 1e-9);

  ASSERT_EQ(s.points.size(), 1u);
  EXPECT_EQ(s.points[0], Vec2(4.0, 0.15));
  ASSERT_EQ(s.polygons.size(), 1u);
  EXPECT_EQ(s.polygons[0].size(), 4u);
  EXPECT_DOUBLE_EQ(s.polygon_spacing, 0.05);

  const DeformationSettings& d = s.settings;
  EXPECT_EQ(d.fourier_order, 3);
  EXPECT_DOUBLE_EQ(d.d0, 0.1);
  EXPECT_DOUBLE_EQ(d.d1, 0.6);
  EXPECT_DOUBLE_EQ(d.eta_max, 0.03);
  EXPECT_DOUBLE_EQ(d.alpha, 1.0);
  EXPECT_DOUBLE_EQ(d.clearance, 0.05);
  EXPECT_EQ(d.max_iterations, 500);
  EXPECT_DOUBLE_EQ(d.time_budget, 10.0);
  EXPECT_EQ(d.stall_iterations, 100);
  EXPECT_EQ(d.direction, Direction::Optimal);
  EXPECT_EQ(d.inside, InsideMode::Penetration);
  EXPECT_TRUE(d.decoupled_correction);
  EXPECT_DOUBLE_EQ(d.rank_tolerance, 1e-10);
  EXPECT_DOUBLE_EQ(d.bound_d0, 0.05);
  EXPECT_DOUBLE_EQ(d.bound_d1, 0.25);
}

TEST(Scenario, ParsesTheUnicycleExample) {
  const Scenario s = loadScenario((kData / "unicycle.yaml").string());
  EXPECT_EQ(s.name, "unicycle");  // the file stem
  EXPECT_EQ(s.model->name(), "unicycle");
  EXPECT_EQ(s.initial_path.n(), 3);
  EXPECT_NEAR(s.initial_path.length(), 6.0, 1e-12);
  ASSERT_EQ(s.bodies.size(), 1u);
  EXPECT_EQ(s.settings.direction, Direction::Simple);
  EXPECT_EQ(s.settings.inside, InsideMode::Zero);
  // The first segment turns at 0.1 rad per unit of s for 3 units, the second goes straight.
  EXPECT_NEAR(s.initial_path.back()(2), 0.3, 1e-9);
}

TEST(Scenario, ParsesTheCarExampleAndReversesAClockwiseBody) {
  const Scenario s = loadScenario((kData / "car.yaml").string());
  EXPECT_EQ(s.name, "f1tenth");
  const auto& car = dynamic_cast<const Car&>(*s.model);
  EXPECT_DOUBLE_EQ(car.wheelbase(), 0.3302);
  EXPECT_DOUBLE_EQ(car.maxSteering(), 0.4189);
  ASSERT_EQ(s.bodies.size(), 1u);
  const Polygon& body = s.bodies[0].polygon;
  EXPECT_TRUE(isConvexCounterClockwise(body));
  EXPECT_NEAR(signedArea(body), 0.58 * 0.31, 1e-12);
  // Same vertices as written, in the other order.
  EXPECT_TRUE(std::find(body.begin(), body.end(), Vec2(-0.125, 0.155)) != body.end());
  EXPECT_TRUE(std::find(body.begin(), body.end(), Vec2(0.455, -0.155)) != body.end());
  EXPECT_DOUBLE_EQ(s.settings.time_budget, 5.0);
  EXPECT_FALSE(s.settings.decoupled_correction);
  EXPECT_LE(s.initial_path.step(), 0.02 + 1e-12);
}

TEST(Scenario, SamplesAreKeptAsGivenWithAnglesUnwrapped) {
  const Scenario s = loadScenario((kData / "samples.yaml").string());
  const Path& path = s.initial_path;
  ASSERT_EQ(path.sampleCount(), 3);
  EXPECT_DOUBLE_EQ(path.length(), 2.0);
  EXPECT_DOUBLE_EQ(path.samples()(0, 1), -1.0);
  EXPECT_NEAR(path.samples()(2, 0), 3.1, 1e-12);
  EXPECT_NEAR(path.samples()(2, 1), 2 * std::numbers::pi - 3.1, 1e-12);
  EXPECT_NEAR(path.samples()(2, 2), 3.1, 1e-12);
}

TEST(Scenario, SamplesLengthDefaultsToThePolylineLength) {
  const Scenario s = parseScenario(R"(
robot: {model: unicycle}
path: {samples: [[0, 0, 0], [3, 4, 0], [3, 5, 0]]}
)");
  EXPECT_DOUBLE_EQ(s.initial_path.length(), 6.0);
  EXPECT_EQ(s.initial_path.cells(), 2);
}

TEST(Scenario, ParsesJsonStyleText) {
  const Scenario s = loadScenario((kData / "json_style.yaml").string());
  EXPECT_EQ(s.name, "json-style");
  EXPECT_DOUBLE_EQ(dynamic_cast<const Trailer&>(*s.model).l_t(), 1.0);
  EXPECT_EQ(s.settings.fourier_order, 2);
  EXPECT_EQ(s.settings.inside, InsideMode::Zero);
  EXPECT_TRUE(std::isinf(s.settings.time_budget));  // null: unlimited

  const Scenario inline_json =
      parseScenario(R"({"robot": {"model": "unicycle"}, "path": {"start": [0, 0, 0],)"
                    R"( "segments": [{"inputs": [1, 0], "length": 2}]}})");
  EXPECT_EQ(inline_json.model->name(), "unicycle");
  EXPECT_NEAR(inline_json.initial_path.length(), 2.0, 1e-12);
}

TEST(Scenario, AppliesDefaults) {
  const Scenario s = parseScenario(kMinimalTrailer, "some/dir/minimal.yaml");
  EXPECT_EQ(s.name, "minimal");
  const auto& trailer = dynamic_cast<const Trailer&>(*s.model);
  const Trailer defaults;
  EXPECT_EQ(trailer.l_r(), defaults.l_r());
  EXPECT_EQ(trailer.l_t(), defaults.l_t());
  EXPECT_EQ(trailer.maxHitchAngle(), defaults.maxHitchAngle());
  ASSERT_EQ(s.bodies.size(), 2u);
  EXPECT_EQ(s.bodies[0].polygon, (Polygon{{-0.4, -0.3}, {0.4, -0.3}, {0.4, 0.3}, {-0.4, 0.3}}));
  EXPECT_EQ(s.bodies[1].frame, 1);
  EXPECT_EQ(s.bodies[1].polygon,
            (Polygon{{-1.3, -0.35}, {-0.2, -0.35}, {-0.2, 0.35}, {-1.3, 0.35}}));
  EXPECT_LE(s.initial_path.step(), 0.04 + 1e-12);
  EXPECT_TRUE(s.points.empty());
  EXPECT_TRUE(s.polygons.empty());
  EXPECT_DOUBLE_EQ(s.polygon_spacing, 0.05);

  const DeformationSettings d;
  EXPECT_EQ(s.settings.fourier_order, d.fourier_order);
  EXPECT_EQ(s.settings.d0, d.d0);
  EXPECT_EQ(s.settings.d1, d.d1);
  EXPECT_EQ(s.settings.eta_max, d.eta_max);
  EXPECT_EQ(s.settings.max_iterations, d.max_iterations);
  EXPECT_EQ(s.settings.time_budget, d.time_budget);
  EXPECT_EQ(s.settings.direction, d.direction);
  EXPECT_EQ(s.settings.inside, d.inside);
  EXPECT_EQ(s.settings.decoupled_correction, d.decoupled_correction);

  const Scenario car = parseScenario(R"(
robot: {model: car}
path: {start: [0, 0, 0, 0], segments: [{inputs: [1, 0], length: 1}]}
)");
  ASSERT_EQ(car.bodies.size(), 1u);
  EXPECT_NEAR(signedArea(car.bodies[0].polygon), 0.58 * 0.31, 1e-12);
  const auto& c = dynamic_cast<const Car&>(*car.model);
  EXPECT_EQ(c.wheelbase(), Car().wheelbase());

  const Scenario unicycle = parseScenario(R"(
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 1}]}
)");
  ASSERT_EQ(unicycle.bodies.size(), 1u);
  EXPECT_NEAR(signedArea(unicycle.bodies[0].polygon), 0.8 * 0.6, 1e-12);
}

TEST(Scenario, ObstaclePointsArePointsPlusSampledPolygonBoundaries) {
  const Scenario s = parseScenario(minimalWith(R"(
obstacles:
  points: [[10, 10], [11, 10]]
  polygons: [[[0, 2], [1, 2], [1, 3], [0, 3]]]
  spacing: 0.1
)"));
  const auto points = s.obstaclePoints();
  ASSERT_GE(points.size(), 2u + 40u);  // a 4 m perimeter at 0.1 m
  EXPECT_EQ(points[0], Vec2(10, 10));
  EXPECT_EQ(points[1], Vec2(11, 10));
  for (std::size_t i = 2; i < points.size(); ++i) {
    const Vec2& p = points[i];
    const bool on_boundary = std::abs(p.x()) < 1e-12 || std::abs(p.x() - 1) < 1e-12 ||
                             std::abs(p.y() - 2) < 1e-12 || std::abs(p.y() - 3) < 1e-12;
    EXPECT_TRUE(on_boundary) << p.transpose();
  }
}

/// Every file in tests/data/bad is rejected; its first line "# expect: TEXT" gives a piece
/// of the message.
TEST(Scenario, RejectsEveryBadFixture) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kData / "bad")) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    const std::string text = readText(entry.path());
    std::string expect;
    if (text.rfind("# expect: ", 0) == 0) expect = text.substr(10, text.find('\n') - 10);
    try {
      loadScenario(entry.path().string());
      ADD_FAILURE() << entry.path() << " was accepted";
    } catch (const ScenarioError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(expect), std::string::npos)
          << entry.path() << ": \"" << message << "\" lacks \"" << expect << "\"";
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
  EXPECT_GE(count, 12);
}

TEST(Scenario, NamesTheFieldOfEveryError) {
  const std::string p4 = "path: {start: [0, 0, 0, 0], segments: [{inputs: [1, 0], length: 8}]}\n";
  const std::string trailer = "robot: {model: trailer}\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"robot: {model: boat}\n" + p4, "robot.model: unknown model \"boat\""},
      {"robot: {model: [trailer]}\n" + p4, "robot.model: expected unicycle, trailer or car"},
      {"robot: {}\n" + p4, "robot.model: missing required key"},
      {trailer + p4 + "extra: 1\n", "extra: unknown key"},
      {trailer + "path: {start: [0, 0, 0, 0], segments: [{inputs: [1, 0], length: 8, u: 1}]}\n",
       "path.segments[0].u: unknown key"},
      {"robot: {model: unicycle, wheelbase: 1}\npath: {start: [0, 0, 0], segments: []}\n",
       "robot.wheelbase: unknown key for model unicycle"},
      {"robot: {model: car, max_steering: 1.6}\n" + p4, "robot.max_steering: must be in (0, pi/2)"},
      {"robot: {model: trailer, l_t: 0}\n" + p4, "robot.l_t: must be positive (got 0)"},
      {"robot: {model: trailer, bodies: []}\n" + p4, "robot.bodies: needs at least one body"},
      {"robot: {model: trailer, bodies: [{polygon: [[0, 0], [1, 0], [1, 1], [0, 1], [1, 0]]}]}\n" +
           p4,
       "robot.bodies[0].polygon: vertex 4 repeats vertex 1"},
      {"robot: {model: trailer, bodies: [{frame: robot}]}\n" + p4,
       "robot.bodies[0].polygon: missing required key"},
      {"robot: {model: trailer, bodies: [{polygon: [[0, 0], [1, 0], [1, 1], [0, 1]], "
       "frame: 7}]}\n" +
           p4,
       "robot.bodies[0].frame: unknown frame \"7\""},
      // A pentagram turns left at every vertex but winds twice.
      {"robot: {model: trailer, bodies: [{polygon: [[1, 0], [-0.809, 0.588], [0.309, -0.951], "
       "[0.309, 0.951], [-0.809, -0.588]]}]}\n" +
           p4,
       "robot.bodies[0].polygon: not convex"},
      {trailer + "path: {start: [0, 0, 0, 0, 0], segments: [{inputs: [1, 0], length: 8}]}\n",
       "path.start: expected 4 numbers for model trailer (got 5)"},
      {"robot: {model: unicycle}\n" + p4,
       "path.start: expected 3 numbers for model unicycle (got 4)"},
      {trailer + "path: {start: 0, segments: [{inputs: [1, 0], length: 8}]}\n",
       "path.start: expected a sequence of 4 numbers for model trailer (got \"0\")"},
      {trailer + "path: {segments: [{inputs: [1, 0], length: 8}]}\n",
       "path.start: missing required key"},
      {trailer + "path: {start: [0, 0, 0, 0], segments: []}\n",
       "path.segments: needs at least one segment"},
      {trailer + "path: {start: [0, 0, 0, 0], segments: [{inputs: [1, 0]}]}\n",
       "path.segments[0].length: missing required key"},
      {trailer + "path: {start: [0, 0, 0, 0], segments: [{inputs: [1, 0], length: 8}], step: 0}\n",
       "path.step: must be positive (got 0)"},
      {trailer +
           "path: {start: [0, 0, 0, 0], segments: [{inputs: [1, 0], length: 8}], length: 8}\n",
       "path.length: only allowed with path.samples"},
      {trailer + "path: {start: [0, 0, 0, 0], samples: [[0, 0, 0, 0], [1, 0, 0, 0]]}\n",
       "path.start: not allowed with path.samples"},
      {trailer + "path: {samples: [[0, 0, 0, 0]]}\n",
       "path.samples: needs at least 2 samples (got 1)"},
      {trailer + "path: {samples: [[0, 0, 0, 0], [0, 0, 1, 0]]}\n", "path.length: missing"},
      {trailer + "path: {samples: [[0, 0, 0, 0], [1, 0, 0, 0]], length: -1}\n",
       "path.length: must be positive (got -1)"},
      {trailer + "path: {samples: [[0, 0, 0, 0], [1, 0, 0, 1e400]]}\n",
       "path.samples[1][3]: not a finite number"},
      {trailer + p4 + "obstacles: {points: [[1, 2, 3]]}\n",
       "obstacles.points[0]: expected 2 numbers [x, y] (got 3)"},
      {trailer + p4 + "obstacles: {points: [[1, 2], [3, -.inf]]}\n",
       "obstacles.points[1][1]: not a finite number"},
      {trailer + p4 + "obstacles: {points: [[1, 2], [3, .NaN]]}\n",
       "obstacles.points[1][1]: not a finite number"},
      {trailer + p4 + "obstacles: {points: [[1, nan]]}\n",
       "obstacles.points[0][1]: not a finite number"},
      {trailer + p4 + "obstacles: {points: [[1, \"2\"]]}\n",
       "obstacles.points[0][1]: expected a number (got \"2\"); remove the quotes"},
      {trailer + p4 + "obstacles: {points: [[1, ~]]}\n",
       "obstacles.points[0][1]: expected a number (got null)"},
      {trailer + p4 + "obstacles: {points: [[1, 0x10]]}\n",
       "obstacles.points[0][1]: expected a number (got \"0x10\")"},
      {trailer + p4 + "obstacles: {polygons: [[[0, 0], [1, 0]]]}\n",
       "obstacles.polygons[0]: needs at least 3 vertices (got 2)"},
      {trailer + p4 + "obstacles: {polygons: [[[0, 0], [1, 0], [2, 0]]]}\n",
       "obstacles.polygons[0]: zero area"},
      {trailer + p4 + "obstacles: {spacing: -0.1}\n", "obstacles.spacing: must be positive"},
      {trailer + p4 + "obstacles: {polygons: [[[0, 0], [1000, 0], [1000, 1000]]], spacing: 1e-3}\n",
       "obstacles.spacing: too many boundary samples"},
      {trailer + p4 + "deformation: {d0: abc}\n",
       "deformation.d0: expected a number (got \"abc\")"},
      {trailer + p4 + "deformation: {d0: \"abc\"}\n",
       "deformation.d0: expected a number (got \"abc\")"},
      {trailer + p4 + "deformation: {fourier_order: 2.5}\n",
       "deformation.fourier_order: expected an integer (got 2.5)"},
      {trailer + p4 + "deformation: {fourier_order: 1000}\n",
       "deformation.fourier_order: at most 50"},
      {trailer + p4 + "deformation: {max_iterations: 1e12}\n", "deformation.max_iterations"},
      {trailer + p4 + "deformation: {max_iterations: 1e9}\n",
       "deformation.max_iterations: at most"},
      {trailer + p4 + "deformation: {inside: outside}\n",
       "deformation.inside: unknown inside mode \"outside\""},
      {trailer + p4 + "deformation: {time_budget: -1}\n",
       "deformation.time_budget: must be positive"},
      {trailer + p4 + "deformation: {decoupled_correction: \"true\"}\n",
       "deformation.decoupled_correction: expected true or false"},
      {trailer + p4 + "deformation: {speed: 3}\n", "deformation.speed: unknown key"},
      {trailer + p4 + "deformation: [1, 2]\n", "deformation: expected a mapping (got a sequence)"},
      {trailer + p4 + "name: [a]\n", "name: expected a string (got a sequence)"},
      {trailer + p4 + "name: ''\n", "name: must not be empty"},
      {"just a string\n", "scenario: expected a mapping at the top level"},
      {trailer + p4 + "---\n" + trailer + p4, "scenario: expected one YAML document (got 2)"},
      {"", "scenario: empty document"},
      {"# only a comment\n", "scenario: empty document"},
      {"robot:\n  model: trailer\n    l_r: 1\n", "scenario: YAML syntax error at line 3"},
      {"robot: {model: trailer\n", "scenario: YAML syntax error at line"},
      {"robot: [1, 2\n", "scenario: YAML syntax error at line"},
      {"robot: {model: *undefined_anchor}\n", "scenario: YAML syntax error at line 1"},
  };
  for (const auto& [text, expect] : cases) {
    const std::string message = errorOf(text);
    EXPECT_NE(message.find(expect), std::string::npos)
        << "text:\n"
        << text << "message: \"" << message << "\"\nexpected to contain: \"" << expect << "\"";
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(Scenario, DeformationSettingsAreValidated) {
  // The ranges are DeformationSettings::validate()'s; the message names the field.
  for (const char* bad : {"d0: -0.1", "d0: 0", "d1: 0.05", "eta_max: 0", "alpha: -0.5",
                          "alpha: 1.5", "max_iterations: 0", "fourier_order: 0"}) {
    const std::string message = errorOf(minimalWith(std::string("deformation: {") + bad + "}\n"));
    const std::string field =
        std::string("deformation.") + std::string(bad).substr(0, std::string(bad).find(':'));
    EXPECT_EQ(message.rfind(field, 0), 0u) << bad << " -> \"" << message << "\"";
  }
}

TEST(Scenario, GuardsResourceBlowups) {
  // 1e9 m at 0.04 m would be 2.5e10 samples; 1 m at 9e-7 m just over the 1e6 guard.
  EXPECT_NE(errorOf(R"(
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 1e9}]}
)")
                .find("path.step: too many samples"),
            std::string::npos);
  EXPECT_NE(errorOf(R"(
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 1}], step: 9e-7}
)")
                .find("path.step: too many samples"),
            std::string::npos);
}

TEST(Scenario, GuardsPolygonSizes) {
  auto circle = [](int m, double r) {
    std::string text = "[";
    for (int i = 0; i < m; ++i) {
      const double t = 2 * std::numbers::pi * i / m;
      text += (i ? ", [" : "[") + std::to_string(r * std::cos(t)) + ", " +
              std::to_string(r * std::sin(t)) + "]";
    }
    return text + "]";
  };
  EXPECT_NE(errorOf(minimalWith("obstacles: {polygons: [" + circle(10001, 100) + "]}\n"))
                .find("obstacles.polygons[0]: too many vertices (got 10001"),
            std::string::npos);
  // Aliases repeat a polygon at no cost in the file, not in the checks: the totals are bounded.
  std::string many = "obstacles:\n  spacing: 1000\n  polygons: [&p " + circle(5000, 100);
  for (int i = 0; i < 40; ++i) many += ", *p";
  EXPECT_NE(errorOf(minimalWith(many + "]\n")).find("obstacles.polygons: too many vertices in all"),
            std::string::npos);
  EXPECT_NE(errorOf("robot: {model: unicycle, bodies: [{polygon: " + circle(1001, 0.3) +
                    "}]}\npath: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 1}]}\n")
                .find("robot.bodies[0].polygon: too many vertices"),
            std::string::npos);
  std::string bodies = "robot: {model: unicycle, bodies: [&b {polygon: " + circle(8, 0.3) + "}";
  for (int i = 0; i < 100; ++i) bodies += ", *b";
  EXPECT_NE(
      errorOf(bodies + "]}\npath: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 1}]}\n")
          .find("robot.bodies: too many bodies (got 101"),
      std::string::npos);
  // A many-sided convex body is fine.
  EXPECT_EQ(errorOf("robot: {model: unicycle, bodies: [{polygon: " + circle(1000, 0.3) +
                    "}]}\npath: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 1}]}\n"),
            "");
}

TEST(Scenario, MissingFileIsAScenarioError) {
  const std::string file = (kData / "no_such_file.yaml").string();
  try {
    loadScenario(file);
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), file + ": cannot read file");
  }
  EXPECT_THROW(loadScenario(kData.string()), ScenarioError);  // a directory
}

TEST(Scenario, SyntaxErrorMessagesNameTheFileAndLine) {
  const std::string file = (kData / "bad" / "syntax_error.yaml").string();
  try {
    loadScenario(file);
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(file + ": YAML syntax error at line ", 0), 0u)
        << e.what();
  }
}

/// Any prefix and any byte-mutation of a valid file parses or throws ScenarioError: nothing
/// else escapes, nothing crashes.
TEST(Scenario, NeverThrowsAnythingButScenarioError) {
  const std::string text = readText(kData / "trailer_corridor.yaml");
  auto check = [](const std::string& candidate) {
    try {
      parseScenario(candidate);
    } catch (const ScenarioError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "escaped: " << e.what() << "\ntext:\n" << candidate;
    }
  };
  for (std::size_t cut = 0; cut <= text.size(); cut += 7) check(text.substr(0, cut));
  const unsigned seed = 20040601;
  std::mt19937 random(seed);
  const std::string alphabet = "{}[]:,-#&*!|>'\"%@` \n\t0123456789.eE+abc~";
  for (int trial = 0; trial < 300; ++trial) {
    std::string mutated = text;
    for (int m = 0; m < 3; ++m)
      mutated[random() % mutated.size()] = alphabet[random() % alphabet.size()];
    SCOPED_TRACE("seed " + std::to_string(seed) + ", trial " + std::to_string(trial));
    check(mutated);
  }
  check(std::string(100000, '['));  // deep nesting
  check(std::string("robot: ") + std::string(5000, '{'));
}

TEST(Scenario, DemoParses) {
  const Scenario s = parseScenario(demoScenarioText(), "demo");
  EXPECT_EQ(s.name, "demo");
  EXPECT_EQ(s.model->name(), "trailer");
  EXPECT_EQ(s.bodies.size(), 2u);
  EXPECT_NEAR(s.initial_path.length(), 12.0, 1e-12);
  EXPECT_NEAR(s.initial_path.back()(0), 12.0, 1e-9);
  EXPECT_GE(s.polygons.size(), 4u);  // two walls and furniture
  // The endpoints must be clear of the furniture and walls, or no deformation can succeed.
  const Deformer deformer(*s.model, s.bodies, s.settings);
  const ObstaclePoints obstacles(s.obstaclePoints());
  EXPECT_GT(deformer.clearance(s.initial_path.front(), obstacles), s.settings.clearance);
  EXPECT_GT(deformer.clearance(s.initial_path.back(), obstacles), s.settings.clearance);
  // ... while the straight path collides.
  EXPECT_GT(deformer.collidingSamples(s.initial_path, obstacles), 0);
}

}  // namespace
}  // namespace pathdeform::io
