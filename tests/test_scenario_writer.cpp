// Saved scenarios read back to the same scenario: scenarioYaml is a fixed point of
// parse-then-write, the values are bit-identical, and a saved scenario deforms the same way.

#include <gtest/gtest.h>

#include <filesystem>

#include "pathdeform/app/run.hpp"
#include "pathdeform/io/scenario.hpp"
#include "pathdeform/models.hpp"

namespace pathdeform::io {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = PATHDEFORM_SOURCE_DIR;

/// The scenario files of the tests and examples that parse (the others are bad on purpose).
std::vector<fs::path> goodScenarioFiles() {
  std::vector<fs::path> files;
  for (const fs::path dir : {kSource / "tests" / "data", kSource / "examples"})
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

void expectSameScenario(const Scenario& a, const Scenario& b, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.model->name(), b.model->name());
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  for (std::size_t i = 0; i < a.bodies.size(); ++i) {
    EXPECT_EQ(a.bodies[i].frame, b.bodies[i].frame);
    EXPECT_EQ(a.bodies[i].polygon, b.bodies[i].polygon);
  }
  EXPECT_EQ(a.initial_path.length(), b.initial_path.length());
  EXPECT_TRUE(a.initial_path.samples() == b.initial_path.samples()) << "samples differ";
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.polygons, b.polygons);
  EXPECT_EQ(a.world_obstacles, b.world_obstacles);
  EXPECT_EQ(a.world_map_file.empty(), b.world_map_file.empty());
  if (!a.world_map_file.empty()) EXPECT_TRUE(fs::equivalent(a.world_map_file, b.world_map_file));
  EXPECT_EQ(a.obstaclePoints(), b.obstaclePoints());
  EXPECT_EQ(a.goal.has_value(), b.goal.has_value());
  if (a.goal && b.goal) EXPECT_TRUE(*a.goal == *b.goal);
  EXPECT_EQ(a.settings.fourier_order, b.settings.fourier_order);
  EXPECT_EQ(a.settings.d1, b.settings.d1);
  EXPECT_EQ(a.settings.max_iterations, b.settings.max_iterations);
  EXPECT_EQ(a.settings.admissibility_tolerance, b.settings.admissibility_tolerance);
  EXPECT_EQ(a.simulation.max_wall_time, b.simulation.max_wall_time);
  EXPECT_EQ(a.planner.seed, b.planner.seed);
  EXPECT_EQ(a.planner.turning_radius, b.planner.turning_radius);
  EXPECT_EQ(a.sensors[0].beams, b.sensors[0].beams);
  EXPECT_EQ(a.simulation.dt, b.simulation.dt);
  EXPECT_EQ(a.reactive.half_width, b.reactive.half_width);
  EXPECT_EQ(a.follower.horizon, b.follower.horizon);
  EXPECT_TRUE(a.localization.offset == b.localization.offset);
}

TEST(ScenarioWriter, EveryGoodScenarioRoundTrips) {
  int checked = 0;
  for (const fs::path& file : goodScenarioFiles()) {
    Scenario original;
    try {
      original = loadScenario(file.string());
    } catch (const ScenarioError&) {
      continue;  // a bad-input fixture
    }
    const std::string text = scenarioYaml(original);
    const Scenario reread = parseScenario(text, file.string());
    expectSameScenario(original, reread, file.string());
    EXPECT_EQ(scenarioYaml(reread), text) << file << ": write(parse(write(s))) != write(s)";
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

TEST(ScenarioWriter, TheDemoRoundTrips) {
  const Scenario demo = parseScenario(demoScenarioText(), "demo");
  expectSameScenario(demo, parseScenario(scenarioYaml(demo), "demo"), "demo");
}

TEST(ScenarioWriter, ASavedScenarioDeformsTheSameWay) {
  const fs::path dir = fs::temp_directory_path() / "pathdeform_writer_test";
  fs::create_directories(dir);
  Scenario original = loadScenario((kSource / "tests" / "data" / "trailer_corridor.yaml").string());
  const std::string saved = (dir / "saved.yaml").string();
  saveScenario(original, saved);
  Scenario reread = loadScenario(saved);
  const auto a = app::deformScenario(original);
  const auto b = app::deformScenario(reread);
  EXPECT_EQ(a.record.result.status, b.record.result.status);
  EXPECT_EQ(a.record.result.iterations, b.record.result.iterations);
  EXPECT_TRUE(a.record.final.samples() == b.record.final.samples());
  fs::remove_all(dir);
}

TEST(ScenarioWriter, AFieldModelHasNoNameInTheFormat) {
  Scenario s = parseScenario("robot: {model: unicycle}\npath: {start: [0, 0, 0], segments: "
                             "[{inputs: [1, 0], length: 2}]}\n");
  s.model = std::make_shared<FieldModel>(
      "mine", 3, 2, [](const Vec& q) {
        Mat B = Mat::Zero(3, 2);
        B(0, 0) = std::cos(q[2]);
        B(1, 0) = std::sin(q[2]);
        B(2, 1) = 1.0;
        return B;
      });
  try {
    scenarioYaml(s);
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("robot.model"), std::string::npos) << e.what();
  }
}

// A given path's planner settings (its replans') are written when they are not the ones the
// reader derives, and read back; the derived ones are not written.
TEST(ScenarioWriter, TheReplansPlannerSettingsOfAGivenPathRoundTrip) {
  const std::string text =
      "robot: {model: car}\npath: {start: [0, 0, 0, 0], segments: [{inputs: [1, 0], "
      "length: 2}]}\n";
  const Scenario plain = parseScenario(text);
  EXPECT_EQ(scenarioYaml(plain).find("planner:"), std::string::npos);
  Scenario budget = plain;
  budget.planner.iterations = 20000;
  budget.planner.time_limit = 10.0;
  const std::string written = scenarioYaml(budget);
  EXPECT_NE(written.find("planner:"), std::string::npos);
  const Scenario back = parseScenario(written);
  EXPECT_EQ(back.planner.iterations, 20000);
  EXPECT_EQ(back.planner.time_limit, 10.0);
  EXPECT_EQ(back.planner.turning_radius, plain.planner.turning_radius);
  EXPECT_EQ(back.planner.clearance, plain.planner.clearance);
  EXPECT_EQ(scenarioYaml(back), written);
}

TEST(ScenarioWriter, NewSettingsRoundTrip) {
  const std::string text =
      "robot: {model: unicycle}\npath: {start: [0, 0, 0], segments: [{inputs: [1, 0], "
      "length: 2}]}\ndeformation: {admissibility_tolerance: 0.0025}\n";
  for (const std::string wall : {"simulation: {max_wall_time: 12.5}\n",
                                 "simulation: {max_wall_time: null}\n"}) {
    const Scenario a = parseScenario(text + wall);
    const Scenario b = parseScenario(scenarioYaml(a));
    EXPECT_EQ(b.settings.admissibility_tolerance, 0.0025);
    EXPECT_EQ(b.simulation.max_wall_time, a.simulation.max_wall_time) << wall;
  }
}

TEST(ScenarioWriter, SaveGoesThroughATemporaryFile) {
  const fs::path dir = fs::temp_directory_path() / "pathdeform_writer_atomic";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Scenario s = parseScenario(demoScenarioText(), "demo");
  const fs::path file = dir / "saved.yaml";
  saveScenario(s, file.string());
  saveScenario(s, file.string());  // replaced whole
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
  EXPECT_EQ(names, std::vector<std::string>{"saved.yaml"});  // no temporary left behind
  EXPECT_EQ(scenarioYaml(loadScenario(file.string())), scenarioYaml(parseScenario(scenarioYaml(s), file.string())));
  fs::remove_all(dir);
}

TEST(ScenarioWriter, AnUnwritableFileIsAScenarioError) {
  const Scenario s = parseScenario(demoScenarioText(), "demo");
  EXPECT_THROW(saveScenario(s, "/nonexistent-dir/x.yaml"), ScenarioError);
}

// Every parameter of every registered model, at a value other than its default, is read
// from `robot` and written back bit for bit; a key of another model is refused by name.
TEST(ScenarioWriter, EveryModelParameterRoundTrips) {
  for (const ModelDescription& d : builtInModels()) {
    SCOPED_TRACE(d.name);
    std::string robot = "robot:\n  model: " + d.name + "\n";
    std::vector<double> values;
    for (const ModelParameter& p : d.parameters) {
      const double v = p.kind == ModelParameter::Kind::Length ? 0.1 + p.default_value / 3.0
                                                               : 0.37 * p.max;
      values.push_back(v);
      char text[64];
      std::snprintf(text, sizeof text, "%.17g", v);
      robot += "  " + p.key + ": " + text + "\n";
    }
    const Vec start = Vec::Zero(d.make(values)->n());
    std::string path = "path: {start: [";
    for (int i = 0; i < start.size(); ++i) path += (i ? ", " : "") + std::string("0");
    path += "], segments: [{inputs: [1, 0], length: 1}]}\n";
    const Scenario s = parseScenario(robot + path);
    ASSERT_NE(describeModel(*s.model), nullptr);
    EXPECT_EQ(describeModel(*s.model)->values(*s.model), values);
    EXPECT_EQ(s.bodies.size(), d.default_bodies.size());
    const Scenario back = parseScenario(scenarioYaml(s));
    EXPECT_EQ(describeModel(*back.model)->values(*back.model), values);
    for (const ModelDescription& other : builtInModels())
      for (const ModelParameter& p : other.parameters) {
        if (&other == &d) continue;
        try {
          parseScenario(robot + "  " + p.key + ": 0.5\n" + path);
          ADD_FAILURE() << p.key << " accepted";
        } catch (const ScenarioError& e) {
          EXPECT_EQ(std::string(e.what()), "robot." + p.key + ": unknown key for model " + d.name +
                                               " (only for " + other.name + ")");
        }
      }
  }
}

}  // namespace
}  // namespace pathdeform::io
