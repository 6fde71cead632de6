// Python bindings of io (scenarios, result documents), app (the CLI's jobs as functions) and
// render (figures and the animation).

#include "bindings.hpp"

#include <filesystem>

#include "pathdeform/app/run.hpp"
#include "pathdeform/io/result.hpp"
#include "pathdeform/io/scenario.hpp"
#include "pathdeform/io/trace.hpp"
#include "pathdeform/render/figures.hpp"
#include "pathdeform/render/scenario_scene.hpp"

namespace pathdeform::python {

using namespace pybind11::literals;

namespace {

/// A JSON document as the Python object json.loads makes of the text the CLI writes.
py::object toPython(const nlohmann::json& document) {
  const std::string text =
      document.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return py::module_::import("json").attr("loads")(text);
}

void requireModel(const io::Scenario& scenario) {
  if (!scenario.model) throw io::ScenarioError("robot.model: the scenario has no model");
}

void requireDirectory(const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw py::value_error(dir + ": not a directory (create it first)");
}

}  // namespace

void bindIoAppRender(py::module_& root) {
  // --- io -----------------------------------------------------------------------------------
  py::module_ io_m = root.def_submodule("io", "Scenario files (YAML) and result documents.");
  // The exception is created in the package namespace (pathdeform.ScenarioError) and is the
  // same object as pathdeform.io.ScenarioError.
  py::register_exception<io::ScenarioError>(root, "ScenarioError", PyExc_ValueError);
  io_m.attr("ScenarioError") = root.attr("ScenarioError");

  py::class_<io::Scenario>(io_m, "Scenario",
                           "A scenario after parsing and validation (docs/scenario.md). Fields "
                           "of class type (settings, planner, sensor, ...) are references into "
                           "the scenario; lists and arrays (bodies, points, polygons, ...) are "
                           "copies: assign them back to change them.")
      .def(py::init<>())
      .def_readwrite("name", &io::Scenario::name, "file stem, or 'demo'")
      .def_readwrite("source", &io::Scenario::source, "the file it was read from")
      .def_property(
          "model",
          [](const io::Scenario& s) { return std::const_pointer_cast<KinematicModel>(s.model); },
          [](io::Scenario& s, std::shared_ptr<KinematicModel> model) { s.model = std::move(model); },
          "the KinematicModel (Unicycle, Trailer, Car; any model from Python)")
      .def_readwrite("bodies", &io::Scenario::bodies)
      .def_readwrite("initial_path", &io::Scenario::initial_path,
                     "empty (0 samples) when it must be planned first")
      .def_readwrite("points", &io::Scenario::points, "obstacles.points, (M, 2) [m]")
      .def_readwrite("polygons", &io::Scenario::polygons, "obstacles.polygons, (M, 2) arrays [m]")
      .def_readwrite("polygon_spacing", &io::Scenario::polygon_spacing, "boundary sampling [m]")
      .def_readwrite("settings", &io::Scenario::settings, "DeformationSettings")
      .def_readwrite("map_file", &io::Scenario::map_file, "resolved path of `map`, or ''")
      .def_property_readonly(
          "map",
          [](const io::Scenario& s) { return std::const_pointer_cast<maps::OccupancyMap>(s.map); },
          "the loaded OccupancyMap, or None")
      .def_readwrite("unknown_is_occupied", &io::Scenario::unknown_is_occupied)
      .def_readwrite("start", &io::Scenario::start, "path.start as given, or None")
      .def_readwrite("goal", &io::Scenario::goal,
                     "path.goal, or None: n numbers, or 2 ([x, y]: the heading left to the planner)")
      .def_readwrite("planner", &io::Scenario::planner, "planning.PlannerSettings")
      .def("needsPlanning", &io::Scenario::needsPlanning,
           "A goal and neither segments nor samples: deform and simulate plan first.")
      .def_readwrite("world_obstacles", &io::Scenario::world_obstacles,
                     "world.obstacles: true polygons the plan ignores [m]")
      .def_readwrite("world_map_file", &io::Scenario::world_map_file,
                     "resolved path of `world.map`, or ''")
      .def_property_readonly(
          "world_map",
          [](const io::Scenario& s) {
            return std::const_pointer_cast<maps::OccupancyMap>(s.world_map);
          },
          "world.map: the true world's OccupancyMap, which only the simulation knows, or None")
      .def_readwrite("sensors", &io::Scenario::sensors, "[sim.LaserSettings], every sensor")
      .def_property(
          "sensor", [](const io::Scenario& s) { return s.sensors.at(0); },
          [](io::Scenario& s, const sim::LaserSettings& laser) { s.sensors = {laser}; },
          "sim.LaserSettings: the first sensor; setting it leaves only that one")
      .def_readwrite("localization", &io::Scenario::localization, "sim.Localization")
      .def_readwrite("simulation", &io::Scenario::simulation, "sim.SimulationSettings")
      .def_readwrite("reactive", &io::Scenario::reactive, "sim.ReactiveSettings")
      .def_readwrite("follower", &io::Scenario::follower, "sim.FollowerSettings")
      .def("obstaclePoints", &io::Scenario::obstaclePoints,
           "(M, 2) what the planner and the deformation know [m]: points, sampled polygon "
           "boundaries, the map's blocking-cell boundary.")
      .def("__copy__", [](const io::Scenario& s) { return io::Scenario(s); })
      .def("__deepcopy__", [](const io::Scenario& s, py::dict) { return io::Scenario(s); }, "memo"_a)
      .def("__repr__", [](const io::Scenario& s) {
        return "<pathdeform.io.Scenario " + s.name + ": " + (s.model ? s.model->name() : "no model") +
               ">";
      });

  io_m.def("parseScenario", &io::parseScenario, "text"_a, "source"_a = "scenario",
           py::call_guard<py::gil_scoped_release>(),
           "Parses scenario text; source names it in messages and anchors a relative map path. "
           "Raises ScenarioError 'field: reason'.");
  io_m.def(
      "loadScenario",
      [](const std::string& file) {
        try {
          return io::loadScenario(file);
        } catch (const io::ScenarioError& e) {
          // As the CLI: field errors ("path.step: ...") get the file name in front.
          const std::string message = e.what();
          if (message.rfind(file + ": ", 0) == 0) throw;
          throw io::ScenarioError(file + ": " + message);
        }
      },
      "file"_a, py::call_guard<py::gil_scoped_release>(),
      "Reads and parses a scenario file. Raises ScenarioError with the message the CLI prints "
      "after 'pathdeform: error: ' ('FILE: field: reason').");
  io_m.def("scenarioYaml", &io::scenarioYaml, "scenario"_a,
           "The scenario as YAML text that parseScenario reads back to the same scenario. "
           "Raises ScenarioError for a model the format cannot name.");
  io_m.def("saveScenario", &io::saveScenario, "scenario"_a, "file"_a,
           py::call_guard<py::gil_scoped_release>(), "Writes scenarioYaml(scenario) to file.");
  io_m.def("demoScenarioText", &io::demoScenarioText,
           "The embedded scenario of `pathdeform demo` (YAML text).");
  io_m.def("defaultBodies", &io::defaultBodies, "model"_a,
           "The bodies of a scenario without robot.bodies: Hilare 2's box (and its trailer's) "
           "or the F1TENTH car's, polygons in their frames [m].");

  io_m.def(
      "pathJson", [](const Path& path) { return toPython(io::pathJson(path)); }, "path"_a,
      "{'s': [...], 'q': [[...], ...]} as in result.json.");
  io_m.def(
      "reportJson", [](const IterationReport& r) { return toPython(io::reportJson(r)); },
      "report"_a, "One history entry of result.json.");
  io_m.def(
      "resultJson",
      [](const io::Scenario& scenario, const DeformationRecord& record) {
        requireModel(scenario);
        return toPython(io::resultJson(scenario, record));
      },
      "scenario"_a, "record"_a, "The result.json document as a dict (non-finite -> None).");
  io_m.def(
      "traceJson",
      [](const io::Scenario& scenario, const sim::Trace& trace, const planning::PlanResult* plan) {
        requireModel(scenario);
        return toPython(io::traceJson(scenario, trace, plan));
      },
      "scenario"_a, "trace"_a, "plan"_a = nullptr, "The trace.json document as a dict.");
  io_m.def(
      "planJson",
      [](const io::Scenario& scenario, const planning::PlanResult& plan) {
        requireModel(scenario);
        return toPython(io::planJson(scenario, plan));
      },
      "scenario"_a, "plan"_a, "The result.json of `pathdeform plan` as a dict.");
  io_m.def(
      "planningJson",
      [](const io::Scenario& scenario, const planning::PlanResult& plan) {
        requireModel(scenario);
        return toPython(io::planningJson(scenario, plan));
      },
      "scenario"_a, "plan"_a, "The 'planning' block as a dict.");

  // --- app ----------------------------------------------------------------------------------
  py::module_ app_m = root.def_submodule("app", "The jobs of the command line, as functions.");
  app_m.def(
      "planningWorld",
      [](const io::Scenario& scenario, const ObstaclePoints& obstacles) {
        return app::planningWorld(scenario, obstacles);
      },
      "scenario"_a, "obstacles"_a, py::keep_alive<0, 2>(),
      "The planner's view of a scenario (keeps `obstacles` alive).");
  app_m.def(
      "planScenario",
      [](const io::Scenario& scenario) {
        requireModel(scenario);
        py::gil_scoped_release release;
        return app::planScenario(scenario);
      },
      "scenario"_a, "Plans the initial path from path.start to path.goal.");

  py::class_<app::DeformOutcome>(app_m, "DeformOutcome",
                                 "The plan when one was needed, then the deformation record.")
      .def_readwrite("plan", &app::DeformOutcome::plan, "planning.PlanResult or None")
      .def_readwrite("record", &app::DeformOutcome::record, "DeformationRecord")
      .def("planned_ok", &app::DeformOutcome::planned_ok);
  app_m.def(
      "deformScenario",
      [](io::Scenario& scenario, int snapshot_count) {
        requireModel(scenario);
        py::gil_scoped_release release;
        return app::deformScenario(scenario, snapshot_count);
      },
      "scenario"_a, "snapshot_count"_a = 6,
      "Plans first when scenario.needsPlanning() (storing the plan in initial_path), then "
      "deforms the initial path against obstaclePoints(); what `pathdeform deform` runs.");
  app_m.def(
      "simulationInput",
      [](const io::Scenario& scenario) {
        requireModel(scenario);
        return app::simulationInput(scenario);
      },
      "scenario"_a, "The simulation's input: known points, the true world, every setting.");

  py::class_<app::SimulateOutcome>(app_m, "SimulateOutcome")
      .def_readwrite("plan", &app::SimulateOutcome::plan, "planning.PlanResult or None")
      .def_readwrite("trace", &app::SimulateOutcome::trace, "sim.Trace")
      .def("planned_ok", &app::SimulateOutcome::planned_ok);
  app_m.def(
      "simulateScenario",
      [](io::Scenario& scenario, const py::object& progress) {
        requireModel(scenario);
        const std::function<void(double, double)> cb = [&progress](double fraction, double t) {
          py::gil_scoped_acquire gil;
          if (PyErr_CheckSignals() != 0) throw py::error_already_set();
          if (!progress.is_none()) progress(fraction, t);
        };
        py::gil_scoped_release release;
        return app::simulateScenario(scenario, cb);
      },
      "scenario"_a, "progress"_a = py::none(),
      "Plans first when needed, then runs the closed loop; what `pathdeform simulate` runs. "
      "progress(fraction of the path, t [s]) is called every simulated second.");

  // --- render -------------------------------------------------------------------------------
  py::module_ render_m = root.def_submodule("render", "Figures (PNG and SVG) and the animation.");
  render_m.def(
      "writeFigures",
      [](const io::Scenario& scenario, const DeformationRecord& record, const std::string& dir) {
        requireModel(scenario);
        requireDirectory(dir);
        py::gil_scoped_release release;
        return render::writeFigures(render::sceneOf(scenario), record, dir);
      },
      "scenario"_a, "record"_a, "dir"_a,
      "workspace, inputs, configuration, convergence (.png and .svg) into an existing dir; "
      "returns the files written.");
  render_m.def(
      "writeSimulationFigures",
      [](const io::Scenario& scenario, const sim::Trace& trace, const std::string& dir) {
        requireModel(scenario);
        requireDirectory(dir);
        py::gil_scoped_release release;
        return render::writeSimulationFigures(render::sceneOf(scenario), trace, dir);
      },
      "scenario"_a, "trace"_a, "dir"_a,
      "simulation, snapshots, timeline (.png and .svg) into an existing dir; returns the files.");
  render_m.def(
      "writeAnimation",
      [](const io::Scenario& scenario, const sim::Trace& trace, const std::string& file) {
        requireModel(scenario);
        py::gil_scoped_release release;
        render::writeAnimation(render::sceneOf(scenario), trace, file);
      },
      "scenario"_a, "trace"_a, "file"_a, "A self-contained HTML page that plays the run.");
}

}  // namespace pathdeform::python
