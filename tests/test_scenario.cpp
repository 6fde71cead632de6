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
#include <utility>
#include <vector>

#include <sys/stat.h>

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
  EXPECT_EQ(s.settings.tangential_gradient, TangentialGradient::Keep);
  EXPECT_LE(s.initial_path.step(), 0.02 + 1e-12);
}

TEST(Scenario, SamplesAreKeptAsGivenWithAnglesUnwrapped) {
  const Scenario s = loadScenario((kData / "samples.yaml").string());
  const Path& path = s.initial_path;
  ASSERT_EQ(path.sampleCount(), 3);
  EXPECT_DOUBLE_EQ(path.length(), 0.2);
  EXPECT_DOUBLE_EQ(path.samples()(0, 1), -0.1);
  EXPECT_NEAR(path.samples()(2, 0), 3.1, 1e-12);
  EXPECT_NEAR(path.samples()(2, 1), 2 * std::numbers::pi - 3.1, 1e-12);
  EXPECT_NEAR(path.samples()(2, 2), 3.1, 1e-12);
}

TEST(Scenario, SamplesLengthDefaultsToThePolylineLength) {
  const Scenario s = parseScenario(R"(
robot: {model: unicycle}
path: {samples: [[0, 0, 0.9272952180016122], [0.03, 0.04, 0.9272952180016122],
                 [0.06, 0.08, 0.9272952180016122]]}
)");
  EXPECT_DOUBLE_EQ(s.initial_path.length(), 0.1);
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
      {trailer + p4 + "deformation: {tangential_gradient: drop}\n",
       "deformation.tangential_gradient: unknown mode \"drop\""},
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
    EXPECT_EQ(std::string(e.what()), file + ": cannot read file (No such file or directory)");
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
  EXPECT_EQ(s.source, "demo");
  EXPECT_EQ(s.model->name(), "trailer");
  EXPECT_EQ(s.bodies.size(), 2u);
  EXPECT_NEAR(s.initial_path.length(), 12.0, 1e-12);
  EXPECT_NEAR(s.initial_path.back()(0), 12.0, 1e-9);
  EXPECT_EQ(s.polygons.size(), 2u);         // the walls: the known map
  EXPECT_GE(s.world_obstacles.size(), 3u);  // the furniture: only the laser sees it
  EXPECT_EQ(s.sensors[0].frame, 0);
  EXPECT_EQ(s.sensors[0].beams, 181);
  EXPECT_DOUBLE_EQ(s.sensors[0].mount.origin.x(), 0.4);
  EXPECT_DOUBLE_EQ(s.sensors[0].range, 6.0);
  EXPECT_DOUBLE_EQ(s.simulation.speed, 0.5);
  // With the furniture known, the endpoints must be clear and the straight path collide, or
  // neither the offline nor the reactive deformation has anything to show.
  std::vector<Vec2> all = s.obstaclePoints();
  for (const auto& polygon : s.world_obstacles) {
    const auto boundary = sampleBoundary(polygon, s.polygon_spacing);
    all.insert(all.end(), boundary.begin(), boundary.end());
  }
  const Deformer deformer(*s.model, s.bodies, s.settings);
  const ObstaclePoints known(s.obstaclePoints()), everything(all);
  EXPECT_GT(deformer.clearance(s.initial_path.front(), everything), s.settings.clearance);
  EXPECT_GT(deformer.clearance(s.initial_path.back(), everything), s.settings.clearance);
  EXPECT_GT(deformer.collidingSamples(s.initial_path, everything), 0);
  EXPECT_EQ(deformer.collidingSamples(s.initial_path, known), 0);  // the map alone is clear
}

// --- maps, planning and simulation keys --------------------------------------------------------

const fs::path kShared = fs::path(PATHDEFORM_SHARED_DIR);

TEST(Scenario, MapPathIsRelativeToTheScenarioFile) {
  const Scenario s = loadScenario((kData / "plan_depot.yaml").string());
  EXPECT_EQ(s.source, (kData / "plan_depot.yaml").string());
  ASSERT_TRUE(s.map);
  EXPECT_EQ(s.map->width(), 604);
  EXPECT_EQ(s.map->height(), 307);
  EXPECT_TRUE(fs::equivalent(s.map_file, kShared / "data/maps/nav2_depot/depot.yaml"));
  EXPECT_TRUE(s.unknown_is_occupied);
  // parseScenario resolves against the directory of `source` as well.
  const Scenario t =
      parseScenario(readText(kData / "plan_depot.yaml"), (kData / "elsewhere.yaml").string());
  EXPECT_TRUE(fs::equivalent(t.map_file, s.map_file));
}

TEST(Scenario, GoalWithoutSegmentsNeedsPlanning) {
  const Scenario s = loadScenario((kData / "plan_depot.yaml").string());
  EXPECT_TRUE(s.needsPlanning());
  EXPECT_EQ(s.initial_path.sampleCount(), 0);
  ASSERT_TRUE(s.start);
  ASSERT_TRUE(s.goal);
  EXPECT_EQ(*s.start, Eigen::Vector3d(2.0, 2.0, 0.0));
  EXPECT_EQ(*s.goal, Eigen::Vector3d(10.0, 2.5, 0.0));
  EXPECT_DOUBLE_EQ(s.planner.time_limit, 2.0);
  EXPECT_DOUBLE_EQ(s.planner.turning_radius, 0.5);
  EXPECT_TRUE(s.planner.reverse);
  EXPECT_EQ(s.planner.seed, 7u);
  // Defaults that follow other keys: the clearance of deformation, the step of path.
  EXPECT_DOUBLE_EQ(s.planner.clearance, s.settings.clearance);
  EXPECT_DOUBLE_EQ(s.planner.step, 0.05);
  const Scenario t = parseScenario(R"(
robot: {model: unicycle}
path: {start: [0, 0, 0], goal: [4, 1, 0], planner: {clearance: 0.2, step: 0.1}}
deformation: {clearance: 0.08}
)");
  EXPECT_DOUBLE_EQ(t.planner.clearance, 0.2);
  EXPECT_DOUBLE_EQ(t.planner.step, 0.1);
  const Scenario u = parseScenario(R"(
robot: {model: unicycle}
path: {start: [0, 0, 0], goal: [4, 1, 0]}
deformation: {clearance: 0.08}
)");
  EXPECT_DOUBLE_EQ(u.planner.clearance, 0.08);
  EXPECT_DOUBLE_EQ(u.planner.step, 0.04);
}

TEST(Scenario, GoalWithAPathMustBeWhereThePathEnds) {
  const Scenario s = parseScenario(R"(
robot: {model: unicycle}
path: {start: [0, 0, 0], goal: [4, 0, 0], segments: [{inputs: [1, 0], length: 4}]}
)");
  EXPECT_FALSE(s.needsPlanning());
  EXPECT_GT(s.initial_path.sampleCount(), 2);
  ASSERT_TRUE(s.goal);
  const Scenario t = parseScenario(R"(
robot: {model: unicycle}
path: {goal: [0.1, 0, 6.283185307179586], samples: [[0, 0, 0], [0.1, 0, 0]]}
)");
  EXPECT_FALSE(t.needsPlanning());
  EXPECT_FALSE(t.start);
}

TEST(Scenario, MapUnknownAndObstaclePointsIncludeTheMap) {
  const std::string text = readText(kData / "plan_depot.yaml");
  const std::string source = (kData / "x.yaml").string();
  const Scenario occupied = parseScenario(text, source);
  const Scenario free =
      parseScenario(text + "map_unknown: free\nobstacles: {points: [[1, 1]]}\n", source);
  EXPECT_FALSE(free.unknown_is_occupied);
  EXPECT_EQ(occupied.obstaclePoints().size(), occupied.map->boundaryPoints(true).size());
  const auto points = free.obstaclePoints();
  ASSERT_EQ(points.size(), 1 + free.map->boundaryPoints(false).size());
  EXPECT_EQ(points.front(), Vec2(1, 1));
}

TEST(Scenario, ReversedPathIsDrivenBackward) {
  const std::string segments =
      "robot: {model: trailer}\npath: {start: [1, 2, 0.5, 0], segments: [{inputs: [1, 0.2], "
      "length: 3}]";
  const Scenario forward = parseScenario(segments + "}\n");
  const Scenario backward = parseScenario(segments + ", reversed: true}\n");
  ASSERT_EQ(backward.initial_path.sampleCount(), forward.initial_path.sampleCount());
  EXPECT_EQ(backward.initial_path.samples(), forward.initial_path.reversed().samples());
  EXPECT_TRUE(
      backward.initial_path.back().isApprox(Eigen::Vector4d(1, 2, 0.5, 0)));  // arrives at start
  EXPECT_TRUE(backward.initial_path.front().isApprox(forward.initial_path.back()));
  // Driven backward: the recovered speed is negative.
  Mat u;
  recoverInputs(*backward.model, backward.initial_path, u);
  EXPECT_LT(u.row(0).maxCoeff(), 0.0);
}

TEST(Scenario, ParsesTheSimulationKeys) {
  const Scenario s = parseScenario(minimalWith(R"(
world:
  obstacles: [[[2, -0.2], [2.4, -0.2], [2.4, 0.2], [2, 0.2]], [[5, 1], [6, 1], [5.5, 2]]]
sensor: {body: trailer, pose: [-1.3, 0.0, 3.14159], fov: 3.0, beams: 91, range: 7.5, noise: 0.02, rate: 12.5}
localization_error: [0.05, -0.03, 0.02]
localization_drift: [0.01, 0.0, -0.001]
simulation: {dt: 0.05, timeout: 60, speed: 0.4, seed: 9, goal_tolerance: 0.2, blocked_timeout: 3, stop_margin: 0.1, slow_down: 0.8, safety_distance: 0.03, max_tracking_error: 0.4}
reactive: {half_width: 2.0, stop_distance: 0.8, min_length: 1.0, iterations_per_cycle: 30, memory: 5, point_spacing: 0.04}
follower: {horizon: 4, lqr_step: 0.05, position_weight: 10, angle_weight: 3, input_weight: 2, turn_rate: 0.8, max_speed_factor: 1.5, max_rate: 1.5}
)"));
  ASSERT_EQ(s.world_obstacles.size(), 2u);
  EXPECT_EQ(s.world_obstacles[1].size(), 3u);
  EXPECT_TRUE(s.obstaclePoints().empty());  // the world is not what the plan knows
  EXPECT_EQ(s.sensors[0].frame, 1);
  EXPECT_DOUBLE_EQ(s.sensors[0].mount.origin.x(), -1.3);
  EXPECT_DOUBLE_EQ(s.sensors[0].mount.heading, 3.14159);
  EXPECT_DOUBLE_EQ(s.sensors[0].fov, 3.0);
  EXPECT_EQ(s.sensors[0].beams, 91);
  EXPECT_DOUBLE_EQ(s.sensors[0].range, 7.5);
  EXPECT_DOUBLE_EQ(s.sensors[0].noise, 0.02);
  EXPECT_DOUBLE_EQ(s.sensors[0].rate, 12.5);
  EXPECT_EQ(s.localization.offset, Eigen::Vector3d(0.05, -0.03, 0.02));
  EXPECT_EQ(s.localization.drift, Eigen::Vector3d(0.01, 0.0, -0.001));
  const auto& sim = s.simulation;
  EXPECT_DOUBLE_EQ(sim.dt, 0.05);
  EXPECT_DOUBLE_EQ(sim.timeout, 60);
  EXPECT_DOUBLE_EQ(sim.speed, 0.4);
  EXPECT_EQ(sim.seed, 9u);
  EXPECT_DOUBLE_EQ(sim.goal_tolerance, 0.2);
  EXPECT_DOUBLE_EQ(sim.blocked_timeout, 3);
  EXPECT_DOUBLE_EQ(sim.stop_margin, 0.1);
  EXPECT_DOUBLE_EQ(sim.slow_down, 0.8);
  EXPECT_DOUBLE_EQ(sim.safety_distance, 0.03);
  EXPECT_DOUBLE_EQ(sim.max_tracking_error, 0.4);
  const auto& r = s.reactive;
  EXPECT_DOUBLE_EQ(r.half_width, 2.0);
  EXPECT_DOUBLE_EQ(r.stop_distance, 0.8);
  EXPECT_DOUBLE_EQ(r.min_length, 1.0);
  EXPECT_EQ(r.iterations_per_cycle, 30);
  EXPECT_DOUBLE_EQ(r.memory, 5);
  EXPECT_DOUBLE_EQ(r.point_spacing, 0.04);
  const auto& f = s.follower;
  EXPECT_DOUBLE_EQ(f.horizon, 4);
  EXPECT_DOUBLE_EQ(f.lqr_step, 0.05);
  EXPECT_DOUBLE_EQ(f.position_weight, 10);
  EXPECT_DOUBLE_EQ(f.angle_weight, 3);
  EXPECT_DOUBLE_EQ(f.input_weight, 2);
  EXPECT_DOUBLE_EQ(f.turn_rate, 0.8);
  EXPECT_DOUBLE_EQ(f.max_speed_factor, 1.5);
  EXPECT_DOUBLE_EQ(f.max_rate, 1.5);
}

TEST(Scenario, SimulationKeysDefaultToTheSettingsDefaults) {
  const Scenario s = parseScenario(kMinimalTrailer);
  const sim::LaserSettings laser;
  const sim::SimulationSettings sim;
  const reactive::ReactiveSettings reactive;
  const reactive::FollowerSettings follower;
  EXPECT_EQ(s.sensors[0].frame, laser.frame);
  EXPECT_EQ(s.sensors[0].beams, laser.beams);
  EXPECT_DOUBLE_EQ(s.sensors[0].range, laser.range);
  EXPECT_DOUBLE_EQ(s.simulation.dt, sim.dt);
  EXPECT_DOUBLE_EQ(s.simulation.timeout, sim.timeout);
  EXPECT_DOUBLE_EQ(s.reactive.half_width, reactive.half_width);
  EXPECT_DOUBLE_EQ(s.follower.horizon, follower.horizon);
  EXPECT_TRUE(s.localization.offset.isZero());
  EXPECT_TRUE(s.world_obstacles.empty());
  EXPECT_FALSE(s.map);
  EXPECT_FALSE(s.goal);
  EXPECT_FALSE(s.needsPlanning());
  // 2 pi written with five decimals is a full turn.
  EXPECT_DOUBLE_EQ(parseScenario(minimalWith("sensor: {fov: 6.28319}\n")).sensors[0].fov,
                   2 * std::numbers::pi);
}

TEST(Scenario, NamesTheFieldOfEveryNewError) {
  const std::string uni = "robot: {model: unicycle}\n";
  const std::string p3 = "path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}\n";
  const std::string goal = "path: {start: [0, 0, 0], goal: [5, 0, 0]";
  const std::string depot = "map: " + (kShared / "data/maps/nav2_depot/depot.yaml").string() + "\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      // map
      {uni + goal + "}\nmap: [a]\n", "map: expected a string (got a sequence)"},
      {uni + goal + "}\nmap: ''\n", "map: must not be empty"},
      {uni + goal + "}\nmap: /no/such/map.yaml\n", "map: /no/such/map.yaml"},
      {uni + goal + "}\nmap_unknown: free\n", "map_unknown: only allowed with map"},
      {uni + goal + "}\n" + depot + "map_unknown: 1\n", "map_unknown: unknown value \"1\""},
      // path.goal, path.planner, path.reversed
      {uni + "path: {start: [0, 0, 0], goal: [1, 2, 3, 4]}\n",
       "path.goal: expected 3 numbers for model unicycle (or [x, y]: the heading left to the "
       "planner) (got 4)"},
      {uni + "path: {start: [0, 0, 0], goal: 5}\n", "path.goal: expected a sequence of 3 numbers"},
      {uni + "path: {start: [0, 0, 0], goal: [1, 2, .nan]}\n", "path.goal[2]: not a finite number"},
      {uni + "path: {goal: [1, 2, 0]}\n", "path.start: missing required key"},
      {uni + "path: {start: [0, 0, 0]}\n",
       "path.segments: missing required key (or give path.samples or path.goal)"},
      {uni + goal + ", length: 3}\n", "path.length: only allowed with path.samples"},
      // With a given path the planner block holds its replans' settings, read the same way.
      {uni + p3.substr(0, p3.size() - 2) + ", planner: {time_limit: 0}}\n",
       "path.planner.time_limit: must be positive (got 0)"},
      {uni + goal + ", planner: [1]}\n", "path.planner: expected a mapping"},
      {uni + goal + ", planner: {time_limit: 0}}\n",
       "path.planner.time_limit: must be positive (got 0)"},
      {uni + goal + ", planner: {turning_radius: -1}}\n",
       "path.planner.turning_radius: must be positive"},
      {uni + goal + ", planner: {reverse: 1}}\n", "path.planner.reverse: expected true or false"},
      {uni + goal + ", planner: {clearance: -0.1}}\n",
       "path.planner.clearance: must be non-negative"},
      {uni + goal + ", planner: {step: 0}}\n", "path.planner.step: must be positive"},
      {uni + goal + ", planner: {seed: 1.5}}\n", "path.planner.seed: expected an integer"},
      {uni + goal + ", planner: {seed: -1}}\n", "path.planner.seed: must be an integer in [0, "},
      {uni + goal + ", planner: {speed: 1}}\n", "path.planner.speed: unknown key"},
      {uni + goal + ", reversed: true}\n", "path.reversed: only allowed with path.segments"},
      {uni + "path: {start: [0, 0, 0], goal: [5, 0, 0], segments: [{inputs: [1, 0], length: 2}], "
             "reversed: true}\n",
       "path.reversed: not allowed with path.goal"},
      {uni + "path: {samples: [[0, 0, 0], [1, 0, 0]], reversed: true}\n",
       "path.reversed: only allowed with path.segments"},
      {uni + "path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}], reversed: 1}\n",
       "path.reversed: expected true or false"},
      // world
      {uni + p3 + "world: [1]\n", "world: expected a mapping (got a sequence)"},
      {uni + p3 + "world: {obstacles: 1}\n", "world.obstacles: expected a sequence"},
      {uni + p3 + "world: {obstacles: [[[0, 0], [1, 0]]]}\n",
       "world.obstacles[0]: needs at least 3 vertices (got 2)"},
      {uni + p3 + "world: {obstacles: [[[0, 0], [3, 1], [3, 0], [0, 2]]]}\n",
       "world.obstacles[0]: not a simple polygon"},
      {uni + p3 + "world: {obstacles: [[[0, 0], [1, 0], [2, 0]]]}\n",
       "world.obstacles[0]: zero area"},
      {uni + p3 + "world: {obstacles: [[[0, 0], [1, 0], [1, x]]]}\n",
       "world.obstacles[0][2][1]: expected a number"},
      // sensor
      {uni + p3 + "sensor: {body: trailer}\n",
       "sensor.body: unknown body \"trailer\" for model unicycle (bodies: robot)"},
      {uni + p3 + "sensor: {body: [robot]}\n", "sensor.body: expected a string"},
      {uni + p3 + "sensor: {pose: [0, 0]}\n",
       "sensor.pose: expected 3 numbers [x, y, yaw] (got 2)"},
      {uni + p3 + "sensor: {fov: 0}\n", "sensor.fov: must be in (0, 2 pi] (got 0)"},
      {uni + p3 + "sensor: {fov: 7}\n", "sensor.fov: must be in (0, 2 pi] (got 7)"},
      {uni + p3 + "sensor: {beams: 0}\n",
       "sensor.beams: must be an integer in [1, 100000] (got 0)"},
      {uni + p3 + "sensor: {beams: 10.5}\n", "sensor.beams: expected an integer (got 10.5)"},
      {uni + p3 + "sensor: {beams: 1e6}\n", "sensor.beams: must be an integer in [1, 100000]"},
      {uni + p3 + "sensor: {range: 0}\n", "sensor.range: must be positive (got 0)"},
      {uni + p3 + "sensor: {noise: -0.01}\n", "sensor.noise: must be non-negative (got -0.01)"},
      {uni + p3 + "sensor: {rate: 0}\n", "sensor.rate: must be positive (got 0)"},
      {uni + p3 + "sensor: {rate: \"10\"}\n", "sensor.rate: expected a number (got \"10\")"},
      {uni + p3 + "sensor: {frame: robot}\n", "sensor.frame: unknown key"},
      // localization
      {uni + p3 + "localization_error: [0.1, 0]\n",
       "localization_error: expected 3 numbers [dx, dy, dtheta] (got 2)"},
      {uni + p3 + "localization_error: 0.1\n", "localization_error: expected a sequence of 3"},
      {uni + p3 + "localization_drift: [0, 0, .inf]\n",
       "localization_drift[2]: not a finite number"},
      // simulation
      {uni + p3 + "simulation: {dt: 0}\n", "simulation.dt: must be positive (got 0)"},
      {uni + p3 + "simulation: {timeout: -1}\n", "simulation.timeout: must be positive"},
      {uni + p3 + "simulation: {speed: 0}\n", "simulation.speed: must be positive"},
      {uni + p3 + "simulation: {seed: 0.5}\n", "simulation.seed: expected an integer"},
      {uni + p3 + "simulation: {goal_tolerance: 0}\n",
       "simulation.goal_tolerance: must be positive"},
      {uni + p3 + "simulation: {blocked_timeout: 0}\n",
       "simulation.blocked_timeout: must be positive"},
      {uni + p3 + "simulation: {stop_margin: -1}\n",
       "simulation.stop_margin: must be non-negative"},
      {uni + p3 + "simulation: {safety_distance: -0.01}\n",
       "simulation.safety_distance: must be non-negative"},
      {uni + p3 + "simulation: {max_tracking_error: .nan}\n",
       "simulation.max_tracking_error: "},
      {uni + p3 + "simulation: {dt: 0.5, timeout: 0.1}\n",
       "simulation.dt: must not exceed simulation.timeout"},
      {uni + p3 + "simulation: {dt: 2, timeout: 10}\n",
       "simulation.dt: must be in [1e-4, 1] s (got 2)"},
      {uni + p3 + "simulation: {dt: 1e-4, timeout: 1000}\n", "simulation.dt: too many steps"},
      {uni + p3 + "simulation: {rate: 1}\n", "simulation.rate: unknown key"},
      {uni + p3 + "simulation: 1\n", "simulation: expected a mapping"},
      // reactive
      {uni + p3 + "reactive: {half_width: 0}\n", "reactive.half_width: must be positive"},
      {uni + p3 + "reactive: {stop_distance: -1}\n",
       "reactive.stop_distance: must be non-negative"},
      {uni + p3 + "reactive: {iterations_per_cycle: 0}\n",
       "reactive.iterations_per_cycle: must be an integer in [1, "},
      {uni + p3 + "reactive: {iterations_per_cycle: 2.5}\n",
       "reactive.iterations_per_cycle: expected an integer"},
      {uni + p3 + "reactive: {memory: -1}\n", "reactive.memory: must be non-negative"},
      {uni + p3 + "reactive: {point_spacing: 0}\n", "reactive.point_spacing: must be positive"},
      {uni + p3 + "reactive: {width: 1}\n", "reactive.width: unknown key"},
      // follower
      {uni + p3 + "follower: {horizon: 0}\n", "follower.horizon: must be positive"},
      {uni + p3 + "follower: {position_weight: -1}\n",
       "follower.position_weight: must be positive"},
      {uni + p3 + "follower: {angle_weight: 0}\n", "follower.angle_weight: must be positive"},
      {uni + p3 + "follower: {input_weight: abc}\n", "follower.input_weight: expected a number"},
      {uni + p3 + "follower: {max_speed_factor: 0.5}\n",
       "follower.max_speed_factor: must be at least 1"},
      {uni + p3 + "follower: {horizon: 1, lqr_step: 2}\n",
       "follower.lqr_step: must not exceed follower.horizon"},
      {uni + p3 + "follower: {speed: 1}\n", "follower.speed: unknown key"},
  };
  for (const auto& [text, expect] : cases) {
    const std::string message = errorOf(text);
    EXPECT_NE(message.find(expect), std::string::npos)
        << "text:\n"
        << text << "message: \"" << message << "\"\nexpected to contain: \"" << expect << "\"";
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(Scenario, MissingMapFileIsAScenarioErrorNamingTheKey) {
  try {
    loadScenario((kData / "bad" / "map_missing.yaml").string());
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("map: ", 0), 0u) << message;
    EXPECT_NE(message.find("no_such_map.yaml"), std::string::npos) << message;
  }
}


// --- issue 20: every number has a range, the path's cells are small, samples drivable, a goal
// where the path ends, polygons' repeated vertices, UTF-8, non-regular files ---------------

/// Expects parsing to fail with a message that starts with `expect`.
void expectError(const std::string& text, const std::string& expect) {
  const std::string message = errorOf(text);
  EXPECT_EQ(message.rfind(expect, 0), 0u) << "text:\n"
                                          << text << "message: \"" << message
                                          << "\"\nexpected to start with: \"" << expect << "\"";
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

const std::string kUni = "robot: {model: unicycle}\n";
const std::string kLine =
    "path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}\n";

TEST(ScenarioRanges, EveryNumberHasARangeNamedWithTheField) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      // path
      {kUni + "path: {start: [1e300, 0, 0], segments: [{inputs: [1, 0], length: 2}]}\n",
       "path.start[0]: must be in [-1e6, 1e6] m (got 1e+300)"},
      {kUni + "path: {start: [0, 0, 1e10], segments: [{inputs: [1, 0], length: 2}]}\n",
       "path.start[2]: must be in [-1000, 1000] rad (got 1e+10)"},
      {kUni + "path: {start: [0, 0, 0], goal: [0, 2e6, 0]}\n", "path.goal[1]: must be in [-1e6, 1e6] m"},
      {kUni + "path: {samples: [[0, 0, 0], [0.1, 0, 1e4]]}\n", "path.samples[1][2]: must be in [-1000, 1000] rad"},
      {kUni + "path: {start: [0, 0, 0], segments: [{inputs: [1e6, 0], length: 1e-6}]}\n",
       "path.segments[0].inputs[0]: must be in [-1000, 1000] (got 1e+06)"},
      {kUni + "path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}], step: 2000}\n",
       "path.step: must be at most 1000 (got 2000)"},
      {kUni + "path: {samples: [[0, 0, 0], [0.1, 0, 0]], length: 1e10}\n",
       "path.length: must be at most 1e9 (got 1e10)"},
      // robot
      {"robot: {model: trailer, l_r: 1e6}\npath: {start: [0, 0, 0, 0], goal: [1, 0, 0, 0]}\n",
       "robot.l_r: must be in [0.001, 100] m (got 1e6)"},
      {"robot: {model: car, wheelbase: 1e-9}\npath: {start: [0, 0, 0, 0], goal: [1, 0, 0, 0]}\n",
       "robot.wheelbase: must be in [0.001, 100] m (got 1e-9)"},
      {"robot: {model: car, max_steering: 1e-300}\npath: {start: [0, 0, 0, 0], goal: [1, 0, 0, 0]}\n",
       "robot.max_steering: must be at least 0.001 rad (got 1e-300)"},
      {"robot: {model: trailer, max_hitch_angle: 1e-9}\npath: {start: [0, 0, 0, 0], goal: [1, 0, 0, 0]}\n",
       "robot.max_hitch_angle: must be at least 0.001 rad"},
      {"robot: {model: unicycle, bodies: [{polygon: [[0, 0], [1000, 0], [0, 1]]}]}\n" + kLine,
       "robot.bodies[0].polygon[1][0]: must be in [-100, 100] m (got 1000)"},
      // obstacles, world
      {kUni + kLine + "obstacles: {points: [[1e300, 0]]}\n",
       "obstacles.points[0][0]: must be in [-1e6, 1e6] m"},
      {kUni + kLine + "obstacles: {polygons: [[[0, 5], [1, 5], [1, 1e7]]]}\n",
       "obstacles.polygons[0][2][1]: must be in [-1e6, 1e6] m"},
      {kUni + kLine + "obstacles: {spacing: 1e4}\n", "obstacles.spacing: must be in [1e-6, 1000] m"},
      {kUni + kLine + "world: {obstacles: [[[0, 5], [-1e9, 5], [1, 6]]]}\n",
       "world.obstacles[0][1][0]: must be in [-1e6, 1e6] m"},
      // sensor, localisation
      {kUni + kLine + "sensor: {pose: [1000, 0, 0]}\n", "sensor.pose[0]: must be in [-100, 100] m"},
      {kUni + kLine + "sensor: {pose: [0, 0, 1e9]}\n", "sensor.pose[2]: must be in [-1000, 1000] rad"},
      {kUni + kLine + "sensor: {range: 1e9}\n", "sensor.range: must be in [0.001, 1000] m"},
      {kUni + kLine + "sensor: {noise: 100}\n", "sensor.noise: must be in [0, 10] m"},
      {kUni + kLine + "sensor: {rate: 1e6}\n", "sensor.rate: must be in [0.001, 1000] Hz"},
      {kUni + kLine + "localization_error: [1000, 0, 0]\n",
       "localization_error[0]: must be in [-100, 100] m"},
      {kUni + kLine + "localization_drift: [0, 0, 5]\n",
       "localization_drift[2]: must be in [-1, 1] rad/m"},
      // simulation
      {kUni + kLine + "simulation: {dt: 5, timeout: 100}\n",
       "simulation.dt: must be in [1e-4, 1] s (got 5)"},
      {kUni + kLine + "simulation: {timeout: 1e7}\n", "simulation.timeout: must be in [1e-4, 1e6] s"},
      {kUni + kLine + "simulation: {speed: 1e9}\n", "simulation.speed: must be in [0.001, 100] m/s"},
      {kUni + kLine + "simulation: {goal_tolerance: 1e9}\n",
       "simulation.goal_tolerance: must be in [1e-4, 100] m"},
      {kUni + kLine + "simulation: {blocked_timeout: 1e9}\n",
       "simulation.blocked_timeout: must be in [1e-4, 1e6] s"},
      {kUni + kLine + "simulation: {stop_margin: 1e9}\n", "simulation.stop_margin: must be in [0, 10000]"},
      {kUni + kLine + "simulation: {slow_down: 1e9}\n", "simulation.slow_down: must be in [1e-4, 10000]"},
      {kUni + kLine + "simulation: {safety_distance: 100}\n",
       "simulation.safety_distance: must be in [0, 10] m"},
      {kUni + kLine + "simulation: {max_tracking_error: 1e9}\n",
       "simulation.max_tracking_error: must be in [0, 1000] m"},
      {kUni + kLine + "simulation: {max_wall_time: 1e9}\n",
       "simulation.max_wall_time: must be in [1e-6, 1e6] s"},
      {kUni + kLine + "simulation: {max_wall_time: 0}\n",
       "simulation.max_wall_time: must be positive (got 0)"},
      // reactive, follower
      {kUni + kLine + "reactive: {half_width: 1e9}\n", "reactive.half_width: must be in [0.001, 10000]"},
      {kUni + kLine + "reactive: {stop_distance: 1e9}\n", "reactive.stop_distance: must be in [0, 10000]"},
      {kUni + kLine + "reactive: {min_length: 1e9}\n", "reactive.min_length: must be in [0.001, 10000]"},
      {kUni + kLine + "reactive: {memory: 1e9}\n", "reactive.memory: must be in [0, 1e6] s"},
      {kUni + kLine + "reactive: {point_spacing: 1e-9}\n",
       "reactive.point_spacing: must be in [0.001, 10] m"},
      {kUni + kLine + "follower: {horizon: 1e9}\n", "follower.horizon: must be in [0.001, 1000] s"},
      {kUni + kLine + "follower: {lqr_step: 1e-9}\n", "follower.lqr_step: must be in [1e-4, 1000] s"},
      {kUni + kLine + "follower: {horizon: 1000, lqr_step: 0.001}\n",
       "follower.lqr_step: too many steps (horizon/lqr_step = 1e+06"},
      {kUni + kLine + "follower: {position_weight: 1e9}\n",
       "follower.position_weight: must be in [1e-6, 1e6]"},
      {kUni + kLine + "follower: {angle_weight: 1e-9}\n", "follower.angle_weight: must be in [1e-6, 1e6]"},
      {kUni + kLine + "follower: {input_weight: 1e9}\n", "follower.input_weight: must be in [1e-6, 1e6]"},
      {kUni + kLine + "follower: {turn_rate: 1e9}\n", "follower.turn_rate: must be in [0.001, 1000] rad/s"},
      {kUni + kLine + "follower: {max_rate: 1e9}\n", "follower.max_rate: must be in [0.001, 1000] rad/s"},
      {kUni + kLine + "follower: {max_speed_factor: 1e9}\n",
       "follower.max_speed_factor: must be in [1, 1000]"},
      // planner, deformation
      {kUni + "path: {start: [0, 0, 0], goal: [1, 0, 0], planner: {clearance: 100}}\n",
       "path.planner.clearance: must be in [0, 10] m"},
      {kUni + "path: {start: [0, 0, 0], goal: [1, 0, 0], planner: {step: 2000}}\n",
       "path.planner.step: must be at most 1000"},
      {kUni + "deformation: {admissibility_tolerance: 5}\n" + kLine,
       "deformation.admissibility_tolerance: must be in"},
      {kUni + "deformation: {admissibility_tolerance: -1}\n" + kLine,
       "deformation.admissibility_tolerance: must be in"},
      {kUni + "deformation: {time_budget: 1e9}\n" + kLine,
       "deformation.time_budget: must be in [1e-6, 1e6] s"},
      {kUni + "deformation: {stall_iterations: 1e7}\n" + kLine,
       "deformation.stall_iterations: at most 1000000"},
  };
  for (const auto& [text, expect] : cases) expectError(text, expect);
  // The bounds themselves are accepted.
  EXPECT_EQ(errorOf(kUni + kLine +
                    "simulation: {dt: 1, timeout: 1e6, speed: 100, max_wall_time: 1e6}\n"
                    "sensor: {range: 1000, noise: 10, rate: 1000, pose: [100, -100, 1000]}\n"
                    "reactive: {memory: 1e6, point_spacing: 0.001}\n"
                    "localization_error: [-100, 100, 3.14159]\n"),
            "");
  EXPECT_EQ(errorOf(kUni + "deformation: {admissibility_tolerance: 0.5}\n" + kLine), "");
}

TEST(ScenarioRanges, AdmissibilityToleranceAndWallTimeAreRead) {
  const Scenario s = parseScenario(kUni + "deformation: {admissibility_tolerance: 0.002}\n" +
                                   kLine + "simulation: {max_wall_time: 30}\n");
  EXPECT_DOUBLE_EQ(s.settings.admissibility_tolerance, 0.002);
  EXPECT_DOUBLE_EQ(s.simulation.max_wall_time, 30.0);
  const Scenario unlimited = parseScenario(kUni + kLine + "simulation: {max_wall_time: null}\n");
  EXPECT_TRUE(std::isinf(unlimited.simulation.max_wall_time));
  const Scenario defaults = parseScenario(kUni + kLine);
  EXPECT_DOUBLE_EQ(defaults.settings.admissibility_tolerance, DeformationSettings{}.admissibility_tolerance);
  EXPECT_DOUBLE_EQ(defaults.simulation.max_wall_time, sim::SimulationSettings{}.max_wall_time);
}

TEST(ScenarioCells, AMotionPerCellFarLargerThanTheRobotIsRefused) {
  // The README tutorial's box with path.step 2: each cell jumps 2 m (the body is 0.6 m wide).
  expectError(kUni + "path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 8}], step: 2}\n",
              "path.step: too coarse: a body moves up to 2 m in one cell of the path (step 2; "
              "at most 0.15 m, a quarter of the narrowest body's width 0.6 m); use a step of "
              "at most 0.15");
  // Fast inputs over a tiny length: the step is not the problem, the inputs are.
  expectError(kUni + "path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 1}, "
                     "{inputs: [1000, 0], length: 0.001}]}\n",
              "path.segments[1].inputs: too fast for the step: a body moves up to 1.0375 m");
  // Turning on the spot moves the corners: 0.4 rad per cell at 0.5 m is 0.2 m.
  expectError(kUni + "path: {start: [0, 0, 0], segments: [{inputs: [0, 10], length: 0.3}]}\n",
              "path.segments[0].inputs: too fast for the step");
  // Two rows of samples 1 m apart.
  expectError(kUni + "path: {samples: [[0, 0, 0], [1, 0, 0]]}\n",
              "path.samples[1]: too far from the previous sample: a body moves up to 1 m");
  // The car is narrower (0.31 m): 0.1 m per cell is too much, the default 0.04 is fine.
  const std::string car = "robot: {model: car}\n";
  expectError(car + "path: {start: [0, 0, 0, 0], segments: [{inputs: [1, 0], length: 2}], "
                    "step: 0.1}\n",
              "path.step: too coarse: a body moves up to 0.1 m");
  EXPECT_EQ(errorOf(car + "path: {start: [0, 0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}\n"),
            "");
  // A planned path: its step is the motion per cell.
  expectError(kUni + "path: {start: [0, 0, 0], goal: [5, 0, 0], planner: {step: 0.5}}\n",
              "path.planner.step: too coarse for a planned path of this robot (got 0.5; at most "
              "0.15 m");
  expectError(kUni + "path: {start: [0, 0, 0], goal: [5, 0, 0], step: 0.5}\n",
              "path.step: too coarse for a planned path of this robot");
  // Just below the bound is accepted, just above refused.
  EXPECT_EQ(errorOf(kUni + "path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 3}], "
                           "step: 0.149}\n"),
            "");
  EXPECT_NE(errorOf(kUni + "path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 3}], "
                           "step: 0.1501}\n"),
            "");
}

TEST(ScenarioCells, MotionBoundIsMeasuredOnEveryBodyIncludingTheTrailer) {
  // The trailer's own body is the narrowest (0.7 m): a quarter is 0.175, but the robot's box
  // (0.6 m) sets 0.15; a thin custom trailer body of 0.2 m sets 0.05.
  const std::string trailer =
      "robot: {model: trailer, bodies: [{frame: robot, polygon: [[-0.4, -0.3], [0.4, -0.3], "
      "[0.4, 0.3], [-0.4, 0.3]]}, {frame: trailer, polygon: [[-1.3, -0.1], [-0.2, -0.1], "
      "[-0.2, 0.1], [-1.3, 0.1]]}]}\n";
  expectError(trailer + "path: {start: [0, 0, 0, 0], segments: [{inputs: [1, 0], length: 2}], "
                        "step: 0.06}\n",
              "path.step: too coarse: a body moves up to 0.0588235 m in one cell of the path "
              "(step 0.0588235; at most 0.05 m, a quarter of the narrowest body's width 0.2 m)");
}

TEST(ScenarioSamples, SamplesThatSlideSidewaysAreRefused) {
  // A unicycle moving along its own y axis: |u_perp| = 1 on every cell.
  expectError(kUni + "path: {samples: [[0, 0, 0], [0, 0.05, 0], [0, 0.1, 0]]}\n",
              "path.samples: not admissible: |u_perp| = 1 between samples 0 and 1");
  // With the tolerance raised to its maximum, 1 is accepted.
  EXPECT_EQ(errorOf(kUni + "deformation: {admissibility_tolerance: 1}\n" +
                    "path: {samples: [[0, 0, 0], [0, 0.05, 0], [0, 0.1, 0]]}\n"),
            "");
  // Forward along the heading is admissible, whatever the heading.
  EXPECT_EQ(errorOf(kUni + "path: {samples: [[0, 0, 0.5], [0.087758, 0.047943, 0.5], "
                           "[0.175517, 0.095885, 0.5]]}\n"),
            "");
}

TEST(ScenarioGoal, AGoalThatTheGivenPathDoesNotReachIsRefused) {
  expectError(kUni + "path: {start: [0, 0, 0], goal: [19, 0, 0], "
                     "segments: [{inputs: [1, 0], length: 4}]}\n",
              "path.goal: not where path.segments end: they end at [4, 0, 0], 15 m and 0 rad "
              "from the goal");
  expectError(kUni + "path: {start: [0, 0, 0], goal: [4, 0, 1.5], "
                     "segments: [{inputs: [1, 0], length: 4}]}\n",
              "path.goal: not where path.segments end");
  expectError(kUni + "path: {goal: [1, 0, 0], samples: [[0, 0, 0], [0.1, 0, 0]]}\n",
              "path.goal: not where path.samples end");
  // Within the tolerance (0.01 m, 0.01 rad; theta modulo 2 pi) it is accepted.
  EXPECT_EQ(errorOf(kUni + "path: {start: [0, 0, 0], goal: [4.005, 0.005, -6.28], "
                           "segments: [{inputs: [1, 0], length: 4}]}\n"),
            "");
  // The trailer's hitch angle at arrival is not imposed, as in planning.
  EXPECT_EQ(errorOf("robot: {model: trailer}\npath: {start: [0, 0, 0, 0], goal: [4, 0, 0, 0.5], "
                    "segments: [{inputs: [1, 0], length: 4}]}\n"),
            "");
}

TEST(ScenarioPolygons, ARepeatedVertexIsNamedAndAClosingOneDropped) {
  // The first vertex repeated at the end (GIS style) is dropped, everywhere.
  const Scenario s = parseScenario(kUni + kLine +
                                   "obstacles: {polygons: [[[0, 2], [1, 2], [1, 3], [0, 2]]]}\n"
                                   "world: {obstacles: [[[0, 5], [1, 5], [1, 6], [0, 6], [0, 5]]]}\n");
  ASSERT_EQ(s.polygons.size(), 1u);
  EXPECT_EQ(s.polygons[0].size(), 3u);
  ASSERT_EQ(s.world_obstacles.size(), 1u);
  EXPECT_EQ(s.world_obstacles[0].size(), 4u);
  const Scenario body = parseScenario(
      "robot: {model: unicycle, bodies: [{polygon: [[-0.4, -0.3], [0.4, -0.3], [0.4, 0.3], "
      "[-0.4, 0.3], [-0.4, -0.3]]}]}\n" +
      kLine);
  EXPECT_EQ(body.bodies[0].polygon.size(), 4u);
  // Any other repeat is named as such, not as crossing edges.
  expectError(kUni + kLine + "obstacles: {polygons: [[[0, 2], [1, 2], [1, 2], [1, 3]]]}\n",
              "obstacles.polygons[0]: vertex 2 repeats vertex 1");
  expectError(kUni + kLine + "world: {obstacles: [[[0, 5], [1, 5], [0, 5], [1, 6], [0, 6]]]}\n",
              "world.obstacles[0]: vertex 2 repeats vertex 0");
  // A closing repeat of a two-vertex "polygon" leaves too few vertices.
  expectError(kUni + kLine + "obstacles: {polygons: [[[0, 2], [1, 2], [0, 2]]]}\n",
              "obstacles.polygons[0]: needs at least 3 vertices (got 2)");
}

TEST(ScenarioText, Utf8IsValidatedStrictly) {
  EXPECT_TRUE(isValidUtf8("plain"));
  EXPECT_TRUE(isValidUtf8("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\xa4\x96"));  // é € 🤖
  std::size_t at = 99;
  EXPECT_FALSE(isValidUtf8("caf\xe9", &at));  // Latin-1
  EXPECT_EQ(at, 3u);
  EXPECT_FALSE(isValidUtf8("\xc0\xaf"));          // overlong '/'
  EXPECT_FALSE(isValidUtf8("\xe0\x80\xaf"));      // overlong
  EXPECT_FALSE(isValidUtf8("\xed\xa0\x80"));      // a surrogate
  EXPECT_FALSE(isValidUtf8("\xf4\x90\x80\x80"));  // above U+10FFFF
  EXPECT_FALSE(isValidUtf8("\xe2\x82"));          // truncated
  EXPECT_FALSE(isValidUtf8("\x80"));              // a lone continuation byte
}

TEST(ScenarioText, InvalidUtf8AnywhereIsRefusedWithItsPlace) {
  expectError("name: \"caf\xe9\"\n" + kUni + kLine, "scenario: not valid UTF-8 at line 1, column 11");
  expectError(kUni + kLine + "# a comment in Latin-1: \xe9t\xe9\n",
              "scenario: not valid UTF-8 at line 3, column 25");
  EXPECT_EQ(parseScenario("name: \"caf\xc3\xa9\"\n" + kUni + kLine).name, "caf\xc3\xa9");
}

fs::path scratchDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("pathdeform_test_scenario_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(ScenarioText, ALatin1FileNameIsRefused) {
  const fs::path dir = scratchDir("latin1");
  const fs::path file = dir / "caf\xe9.yaml";  // the stem would become the scenario's name
  {
    std::ofstream out(file);
    out << kUni << kLine;
  }
  try {
    loadScenario(file.string());
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("caf?.yaml: the file name is not valid UTF-8 (byte"), std::string::npos)
        << message;
    EXPECT_TRUE(isValidUtf8(message)) << message;
  }
  expectError(kUni + kLine, "");  // sanity: the text itself is fine
  EXPECT_THROW(parseScenario(kUni + kLine, (dir / "caf\xe9.yaml").string()), ScenarioError);
  fs::remove_all(dir);
}

TEST(ScenarioFiles, AFifoADirectoryOrADeviceIsRefusedAtOnce) {
  const fs::path dir = scratchDir("fifo");
  const fs::path fifo = dir / "scenario.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Without a writer a blocking open would never return: the test would hang here.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {fifo.string(), "cannot read file (a FIFO; a scenario is a regular file)"},
      {dir.string(), "cannot read file (a directory; a scenario is a regular file)"},
      {"/dev/null", "cannot read file (a character device; a scenario is a regular file)"},
  };
  for (const auto& [file, reason] : cases) {
    try {
      loadScenario(file);
      ADD_FAILURE() << file << " was read";
    } catch (const ScenarioError& e) {
      EXPECT_EQ(std::string(e.what()), file + ": " + reason);
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace pathdeform::io

namespace pathdeform::io {
namespace {

TEST(Scenario, SensorsAreAListAndSensorIsAListOfOne) {
  const std::string robot = R"(
robot: {model: trailer}
path: {start: [0, 0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}
)";
  const Scenario one = parseScenario(robot + "sensor: {body: robot, beams: 91}\n");
  ASSERT_EQ(one.sensors.size(), 1u);
  EXPECT_EQ(one.sensors[0].beams, 91);
  const Scenario two = parseScenario(robot + R"(sensors:
  - {body: robot, pose: [0.4, 0, 0], fov: 4.71239}
  - {body: trailer, pose: [-1.3, 0, 3.14159], fov: 3.14159, rate: 5}
)");
  ASSERT_EQ(two.sensors.size(), 2u);
  EXPECT_EQ(two.sensors[0].frame, 0);
  EXPECT_EQ(two.sensors[1].frame, 1);
  EXPECT_DOUBLE_EQ(two.sensors[1].rate, 5.0);
  // Written back: a list again, read back the same.
  const Scenario again = parseScenario(scenarioYaml(two));
  ASSERT_EQ(again.sensors.size(), 2u);
  EXPECT_EQ(again.sensors[1].frame, 1);
  EXPECT_DOUBLE_EQ(again.sensors[1].mount.heading, 3.14159);
  EXPECT_EQ(parseScenario(scenarioYaml(one)).sensors.size(), 1u);
  // Errors name the field.
  const auto message = [&](const std::string& tail) {
    try {
      parseScenario(robot + tail);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("sensors: []\n").find("sensors"), std::string::npos);
  EXPECT_NE(message("sensor: {}\nsensors: [{}]\n").find("not both"), std::string::npos);
  EXPECT_NE(message("sensors: [{}, {fov: 7}]\n").find("sensors[1].fov"), std::string::npos)
      << message("sensors: [{}, {fov: 7}]\n");
  EXPECT_NE(message("sensors: [{body: wheel}]\n").find("sensors[0].body"), std::string::npos);
}

// --- issue 13: world.map (the true world, known to the simulation only), goal [x, y] -----------

TEST(Scenario, WorldMapIsTheTrueWorldAndNotKnown) {
  const std::string text =
      "robot: {model: unicycle}\n"
      "world: {map: " + (kShared / "data/barn/world_010.yaml").string() + "}\n"
      "path: {start: [-2.25, 3.0, 1.57], goal: [-2.25, 13.0]}\n";
  const Scenario s = parseScenario(text, "barn.yaml");
  EXPECT_FALSE(s.map);  // the robot knows no map
  ASSERT_TRUE(s.world_map);
  EXPECT_EQ(s.world_map->width(), 150);
  EXPECT_EQ(s.world_map->height(), 330);
  EXPECT_TRUE(fs::equivalent(s.world_map_file, kShared / "data/barn/world_010.yaml"));
  EXPECT_EQ(s.drawnMap(), s.world_map);
  EXPECT_TRUE(s.obstaclePoints().empty());
  // [x, y]: the heading is the planner's.
  ASSERT_TRUE(s.goal);
  EXPECT_EQ(*s.goal, Eigen::Vector2d(-2.25, 13.0));
  EXPECT_TRUE(s.needsPlanning());
  // Relative to the scenario's folder, like `map`.
  const Scenario t = parseScenario(
      "robot: {model: car}\nworld: {map: world_010.yaml}\npath: {start: [-2.25, 3, 1.57, 0], "
      "goal: [-2.25, 13]}\n",
      (kShared / "data/barn/scenario.yaml").string());
  EXPECT_TRUE(fs::equivalent(t.world_map_file, s.world_map_file));
  EXPECT_EQ(t.goal->size(), 2);
}

TEST(Scenario, WorldMapErrorsNameTheKey) {
  const std::string head = "robot: {model: unicycle}\npath: {start: [0, 0, 0], goal: [1, 1]}\n";
  for (const auto& [world, expect] : std::vector<std::pair<std::string, std::string>>{
           {"world: {map: /no/such/world.yaml}\n", "world.map: /no/such/world.yaml"},
           {"world: {map: ''}\n", "world.map: must not be empty"},
           {"world: {map: [a]}\n", "world.map: expected a string"},
           {"world: {maps: a.yaml}\n", "world.maps"}}) {
    try {
      parseScenario(head + world);
      FAIL() << world;
    } catch (const ScenarioError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(expect, 0), 0u) << e.what();
    }
  }
  // A goal of 3 numbers for the car (4 coordinates) is neither [x, y] nor a configuration.
  try {
    parseScenario("robot: {model: car}\npath: {start: [0, 0, 0, 0], goal: [1, 1, 0]}\n");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("path.goal"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[x, y]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pathdeform::io
