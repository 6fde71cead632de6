// Python bindings of maps (occupancy maps), planning (OMPL initial paths) and sim (the true
// world, laser, path follower, reactive navigator and the closed-loop simulation).

#include "bindings.hpp"

#include <random>

#include "pathdeform/io/map_file.hpp"
#include "pathdeform/maps/occupancy_map.hpp"
#include "pathdeform/planning/planner.hpp"
#include "pathdeform/reactive/follower.hpp"
#include "pathdeform/reactive/navigator.hpp"
#include "pathdeform/sim/sensor.hpp"
#include "pathdeform/sim/simulation.hpp"
#include "pathdeform/sim/world.hpp"

namespace pathdeform::python {

using namespace pybind11::literals;

namespace {

/// A grid shared with the Python World object that owns it: the new owner keeps that object
/// alive (the C++ World holds its grid only by a shared_ptr it does not hand out).
std::shared_ptr<const sim::Grid> sharedGrid(const py::object& world_obj) {
  const auto& world = world_obj.cast<const sim::World&>();
  if (!world.grid()) return nullptr;
  auto* keep = new py::object(world_obj);
  return std::shared_ptr<const sim::Grid>(world.grid(), [keep](const sim::Grid*) {
    py::gil_scoped_acquire gil;
    delete keep;
  });
}

/// A progress callback for long runs that also lets Ctrl-C through.
std::function<void(double, double)> withSignals(const py::object& progress) {
  return [progress](double fraction, double t) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!progress.is_none()) progress(fraction, t);
  };
}

/// A seeded random engine for Laser::scan.
struct Random {
  std::mt19937 engine;
  explicit Random(unsigned seed) : engine(seed) {}
};

}  // namespace

void bindMapsPlanningSim(py::module_& root) {
  // --- maps ---------------------------------------------------------------------------------
  py::module_ maps_m = root.def_submodule("maps", "ROS map_server occupancy maps.");
  py::register_exception<maps::MapError>(maps_m, "MapError", PyExc_ValueError);

  py::enum_<maps::Cell>(maps_m, "Cell")
      .value("Free", maps::Cell::Free)
      .value("Occupied", maps::Cell::Occupied)
      .value("Unknown", maps::Cell::Unknown);

  py::class_<maps::OccupancyMap, std::shared_ptr<maps::OccupancyMap>>(
      maps_m, "OccupancyMap",
      "An occupancy grid in the map_server convention; cell (col, row) has row 0 at the bottom.")
      .def("width", &maps::OccupancyMap::width)
      .def("height", &maps::OccupancyMap::height)
      .def("resolution", &maps::OccupancyMap::resolution, "[m / cell]")
      .def("origin", &maps::OccupancyMap::origin, "pose of cell (0, 0)'s corner [m, rad]")
      .def("at", &maps::OccupancyMap::at, "col"_a, "row"_a, "Unknown outside the grid.")
      .def("occupancy", &maps::OccupancyMap::occupancy, "col"_a, "row"_a, "0..100, or -1 unknown")
      .def("cellCentre", &maps::OccupancyMap::cellCentre, "col"_a, "row"_a, "[m]")
      .def(
          "cellOf",
          [](const maps::OccupancyMap& map, const Vec2& p) -> py::object {
            int col = 0, row = 0;
            if (!map.cellOf(p, col, row)) return py::none();
            return py::make_tuple(col, row);
          },
          "p_W"_a, "(col, row) of the cell containing a world point [m], or None outside.")
      .def("atWorld", &maps::OccupancyMap::atWorld, "p_W"_a)
      .def("isFree", &maps::OccupancyMap::isFree, "p_W"_a)
      .def("boundaryPoints", &maps::OccupancyMap::boundaryPoints, "unknown_is_occupied"_a = true,
           "(M, 2) centres [m] of the blocking cells next to free ones.")
      .def("bounds", &maps::OccupancyMap::bounds, "(min x, min y, max x, max y) [m]")
      .def(
          "occupancyArray",
          [](const maps::OccupancyMap& map) {
            // Python addition, for plotting: (height, width), row 0 at the BOTTOM (imshow with
            // origin="lower").
            py::array_t<std::int8_t> out({map.height(), map.width()});
            auto a = out.mutable_unchecked<2>();
            for (int r = 0; r < map.height(); ++r)
              for (int c = 0; c < map.width(); ++c) a(r, c) = map.occupancy(c, r);
            return out;
          },
          "(height, width) int8 occupancy (0..100, -1 unknown), row 0 at the bottom. Python "
          "addition, for plotting.");
  maps_m.def(
      "loadMap",
      [](const std::string& file) { return std::make_shared<maps::OccupancyMap>(io::loadMap(file)); },
      "yaml_file"_a, py::call_guard<py::gil_scoped_release>(),
      "Loads a map_server YAML and its PGM/PNG image. Raises MapError.");

  // --- planning -----------------------------------------------------------------------------
  py::module_ plan_m = root.def_submodule("planning", "Initial paths with OMPL (Reeds-Shepp / Dubins).");
  py::class_<planning::PlannerSettings> ps(plan_m, "PlannerSettings", "Every planner parameter.");
  addStructProtocol<planning::PlannerSettings>(ps, bindSettings<planning::PlannerSettings>(ps));

  py::enum_<planning::PlanStatus> pstatus(plan_m, "PlanStatus");
  pstatus.value("Planned", planning::PlanStatus::Planned)
      .value("StartInvalid", planning::PlanStatus::StartInvalid)
      .value("GoalInvalid", planning::PlanStatus::GoalInvalid)
      .value("NoPath", planning::PlanStatus::NoPath)
      .value("InvalidInput", planning::PlanStatus::InvalidInput);
  setEnumStr<planning::PlanStatus>(pstatus, [](planning::PlanStatus v) { return to_string(v); });
  plan_m.def("to_string", py::overload_cast<planning::PlanStatus>(&planning::to_string), "status"_a);

  py::class_<planning::PlanningWorld>(
      plan_m, "PlanningWorld",
      "The world the planner sees: obstacle points, a free-space predicate is_free(p) for the "
      "reference point of every body frame (None: everywhere free) and the sampled bounds (min "
      "x, min y, max x, max y) [m]. Keeps its ObstaclePoints alive.",
      py::dynamic_attr())
      .def(py::init([](const ObstaclePoints* obstacles, std::function<bool(const Vec2&)> is_free,
                       const Eigen::Vector4d& bounds) {
             planning::PlanningWorld world;
             world.obstacles = obstacles;
             world.is_free = std::move(is_free);
             world.bounds = bounds;
             return world;
           }),
           "obstacles"_a = nullptr, "is_free"_a = nullptr,
           "bounds"_a = Eigen::Vector4d::Zero().eval(), py::keep_alive<1, 2>())
      .def_property(
          "obstacles",
          [](const planning::PlanningWorld& w) -> py::object {
            if (!w.obstacles) return py::none();
            return py::cast(w.obstacles, py::return_value_policy::reference);
          },
          [](py::object self, py::object obstacles) {
            auto& w = self.cast<planning::PlanningWorld&>();
            w.obstacles = obstacles.is_none() ? nullptr : &obstacles.cast<const ObstaclePoints&>();
            self.attr("_obstacles") = obstacles;  // keeps it alive
          })
      .def_readwrite("is_free", &planning::PlanningWorld::is_free)
      .def_readwrite("bounds", &planning::PlanningWorld::bounds)
      .def_readwrite("may_reverse", &planning::PlanningWorld::may_reverse,
                     "where the robot may drive backwards or turn on the spot: a test of a "
                     "configuration (n numbers), or None: anywhere");

  py::class_<planning::PlanResult> pr(plan_m, "PlanResult");
  pr.def(py::init<>())
      .def_readwrite("status", &planning::PlanResult::status)
      .def_readwrite("path", &planning::PlanResult::path, "N+1 samples when Planned")
      .def_readwrite("segments", &planning::PlanResult::segments,
                     "the inputs that integrate to path from the start")
      .def_readwrite("planning_time", &planning::PlanResult::planning_time, "[s]")
      .def_readwrite("iterations", &planning::PlanResult::iterations,
                     "iterations of the searches over all attempts (settings.iterations)")
      .def_readwrite("min_clearance", &planning::PlanResult::min_clearance, "[m]")
      .def_readwrite("motion", &planning::PlanResult::motion,
                     "PathMotion of the path when Planned: length, reversed length, cusps, ...")
      .def_readwrite("message", &planning::PlanResult::message);
  addStructProtocol<planning::PlanResult>(
      pr, {"status", "path", "segments", "planning_time", "iterations", "min_clearance", "motion",
           "message"});

  plan_m.def(
      "plan",
      [](const KinematicModel& model, const std::vector<Body>& bodies,
         const planning::PlanningWorld& world, const Vec& start, const Vec& goal,
         const planning::PlannerSettings& settings) {
        py::gil_scoped_release release;
        return planning::plan(model, bodies, world, start, goal, settings);
      },
      "model"_a, "bodies"_a, "world"_a, "start"_a, "goal"_a,
      "settings"_a = planning::PlannerSettings{},
      "Plans from start to goal (n numbers each, or a goal [x, y] whose heading the planner "
      "chooses) an admissible, collision-free path.");

  // --- sim ----------------------------------------------------------------------------------
  py::module_ sim_m = root.def_submodule("sim", "The reactive simulation (spec §13).");

  py::class_<sim::LaserSettings> ls(sim_m, "LaserSettings");
  ls.def_readwrite("frame", &sim::LaserSettings::frame,
                   "body frame it is mounted on (0 robot, 1 trailer); `body` in the scenario file")
      .def_readwrite("mount", &sim::LaserSettings::mount,
                     "pose in that frame [m, m, rad]; `pose` in the scenario file");
  std::vector<std::string> laser_fields{"frame", "mount"};
  for (const std::string& name : bindSettings<sim::LaserSettings>(ls)) laser_fields.push_back(name);
  addStructProtocol<sim::LaserSettings>(ls, laser_fields);

  py::class_<sim::Localization> loc(sim_m, "Localization",
                                    "q_est = q_true + offset + drift * distance travelled on (x, y, theta).");
  loc.def_readwrite("offset", &sim::Localization::offset, "[m, m, rad]")
      .def_readwrite("drift", &sim::Localization::drift, "[m/m, m/m, rad/m]")
      .def("estimate", &sim::Localization::estimate, "q_true"_a, "distance_travelled"_a);
  addStructProtocol<sim::Localization>(loc, {"offset", "drift"});

  py::class_<sim::SimulationSettings> ss(sim_m, "SimulationSettings");
  std::vector<std::string> simulation_fields = bindSettings<sim::SimulationSettings>(ss);
  ss.def_readwrite("snapshot_count", &sim::SimulationSettings::snapshot_count,
                   "paths kept at several moments for the figures (not a scenario setting)");
  simulation_fields.push_back("snapshot_count");
  addStructProtocol<sim::SimulationSettings>(ss, simulation_fields);

  // --- reactive: the controller's parts (C++ pathdeform::reactive) --------------------------
  py::module_ reactive_m =
      root.def_submodule("reactive", "The reactive controller's parts (spec §13).");
  py::class_<reactive::ReactiveSettings> rs(reactive_m, "ReactiveSettings");
  addStructProtocol<reactive::ReactiveSettings>(rs, bindSettings<reactive::ReactiveSettings>(rs));

  py::class_<reactive::FollowerSettings> fs(reactive_m, "FollowerSettings");
  addStructProtocol<reactive::FollowerSettings>(fs, bindSettings<reactive::FollowerSettings>(fs));

  py::enum_<sim::SimStatus> sstatus(sim_m, "SimStatus");
  sstatus.value("GoalReached", sim::SimStatus::GoalReached)
      .value("StoppedBlocked", sim::SimStatus::StoppedBlocked)
      .value("Timeout", sim::SimStatus::Timeout)
      .value("Collision", sim::SimStatus::Collision);
  setEnumStr<sim::SimStatus>(sstatus, [](sim::SimStatus v) { return to_string(v); });
  sim_m.def("to_string", py::overload_cast<sim::SimStatus>(&sim::to_string), "status"_a);

  py::class_<sim::DeformationEvent> de(sim_m, "DeformationEvent");
  de.def_readwrite("t", &sim::DeformationEvent::t, "[s]")
      .def_readwrite("sigma_a", &sim::DeformationEvent::sigma_a, "[units of s]")
      .def_readwrite("sigma_b", &sim::DeformationEvent::sigma_b, "[units of s]")
      .def_readwrite("iterations", &sim::DeformationEvent::iterations)
      .def_readwrite("status", &sim::DeformationEvent::status)
      .def_readwrite("compute_time", &sim::DeformationEvent::compute_time, "[s]");
  addStructProtocol<sim::DeformationEvent>(
      de, {"t", "sigma_a", "sigma_b", "iterations", "status", "compute_time"});

  py::class_<reactive::CycleReport> cr(reactive_m, "CycleReport", "What one perception cycle did.");
  cr.def_readwrite("deformed", &reactive::CycleReport::deformed)
      .def_readwrite("sigma_a", &reactive::CycleReport::sigma_a, "[units of s]")
      .def_readwrite("sigma_b", &reactive::CycleReport::sigma_b, "[units of s]")
      .def_readwrite("iterations", &reactive::CycleReport::iterations)
      .def_readwrite("status", &reactive::CycleReport::status)
      .def_readwrite("compute_time", &reactive::CycleReport::compute_time, "[s]")
      .def_readwrite("new_interval", &reactive::CycleReport::new_interval)
      .def_readwrite("blocked", &reactive::CycleReport::blocked);
  addStructProtocol<reactive::CycleReport>(
      cr, {"deformed", "sigma_a", "sigma_b", "iterations", "status", "compute_time",
           "new_interval", "blocked"});

  py::class_<sim::Grid, std::shared_ptr<sim::Grid>>(sim_m, "Grid",
                                                    "A blocking grid given by its cell test.")
      .def(py::init([](std::function<bool(const Vec2&)> blocked, double resolution,
                       std::vector<Vec2> boundary) {
             return std::make_shared<sim::Grid>(sim::Grid{std::move(blocked), resolution,
                                                          std::move(boundary)});
           }),
           "blocked"_a, "resolution"_a = 0.05, "boundary"_a = std::vector<Vec2>{})
      .def_readonly("blocked", &sim::Grid::blocked, "blocked(p) -> bool, p [m]")
      .def_readonly("resolution", &sim::Grid::resolution, "[m]")
      .def_readonly("boundary", &sim::Grid::boundary, "(M, 2) [m]");

  py::class_<sim::World>(sim_m, "World", "The true obstacles of a simulation.")
      .def(py::init<>())
      .def(py::init([](std::vector<Polygon> obstacles, std::shared_ptr<sim::Grid> grid) {
             return sim::World(std::move(obstacles), std::move(grid));
           }),
           "obstacles"_a, "grid"_a = nullptr,
           "obstacles: simple polygons ((M, 2) arrays) in the world frame [m]; grid: optional.")
      .def("obstacles", &sim::World::obstacles)
      .def("castRay", &sim::World::castRay, "p"_a, "angle"_a, "max_range"_a,
           "Distance [m] from p along `angle` [rad] to the first obstacle, or max_range.")
      .def("clearance", &sim::World::clearance, "footprint_W"_a, "cap"_a,
           "Distance [m] between a world-frame polygon and the obstacles (0 when touching).");
  sim_m.def(
      "footprints",
      [](const KinematicModel& model, const std::vector<Body>& bodies, ConstVecRef q) {
        checkSize(q, model.n(), "q");
        return sim::footprints(model, bodies, q);
      },
      "model"_a, "bodies"_a, "q"_a, "The body polygons placed at q, in the world frame [m].");

  py::class_<Random>(sim_m, "Random", "A seeded std::mt19937 for Laser.scan.")
      .def(py::init<unsigned>(), "seed"_a = 1u);

  py::class_<sim::Laser>(sim_m, "Laser", "A simulated 2D laser scanner. Keeps its model alive.")
      .def(py::init<const KinematicModel&, sim::LaserSettings>(), "model"_a, "settings"_a,
           py::keep_alive<1, 2>())
      .def("settings", &sim::Laser::settings, py::return_value_policy::reference_internal)
      .def("pose", &sim::Laser::pose, "q"_a, "Pose of the laser in the world [m, m, rad].")
      .def(
          "scan",
          [](const sim::Laser& self, const sim::World& world, ConstVecRef q_true, Random& rng) {
            std::vector<double> ranges;
            self.scan(world, q_true, rng.engine, ranges);
            return ranges;
          },
          "world"_a, "q_true"_a, "rng"_a, "Ranges [m] of every beam, with Gaussian noise.")
      .def(
          "points",
          [](const sim::Laser& self, const std::vector<double>& ranges, ConstVecRef q_est) {
            std::vector<Vec2> out;
            self.points(ranges, q_est, out);
            return out;
          },
          "ranges"_a, "q_est"_a, "(M, 2) end points [m] of the beams that hit something.");

  reactive_m.def(
      "inputsAt",
      [](const Path& path, const Mat& inputs, double s) { return Vec(reactive::inputsAt(path, inputs, s)); },
      "path"_a, "inputs"_a, "s"_a);
  reactive_m.def("configurationError", &reactive::configurationError, "model"_a, "q"_a, "q_ref"_a,
                 "q - q_ref with angles wrapped to (-pi, pi].");
  py::class_<reactive::PathFollower>(reactive_m, "PathFollower",
                                     "TV-LQR path following. Keeps its model alive.")
      .def(py::init<const KinematicModel&, reactive::FollowerSettings, double>(), "model"_a,
           "settings"_a, "speed"_a, py::keep_alive<1, 2>(), "speed: nominal speed [m/s]")
      .def("progressRate", &reactive::PathFollower::progressRate, "path"_a, "inputs"_a, "s"_a,
           "ds/dt at s for full speed [units of s / s].")
      .def(
          "control",
          [](reactive::PathFollower& self, const Path& path, const Mat& inputs, double s,
             double sdot, ConstVecRef q_est) { return self.control(path, inputs, s, sdot, q_est); },
          "path"_a, "inputs"_a, "s"_a, "sdot"_a, "q_est"_a, "Inputs u (k) toward the reference at s.")
      .def("settings", &reactive::PathFollower::settings, py::return_value_policy::reference_internal);

  py::class_<reactive::ReactiveNavigator>(reactive_m, "ReactiveNavigator",
                                     "The reactive loop of spec §13. Keeps its model alive.")
      .def(py::init<const KinematicModel&, std::vector<Body>, DeformationSettings,
                    reactive::ReactiveSettings, Path, std::vector<Vec2>>(),
           "model"_a, "bodies"_a, "deformation"_a, "reactive"_a, "global_path"_a,
           "static_points"_a, py::keep_alive<1, 2>())
      .def(
          "cycle",
          [](reactive::ReactiveNavigator& self, double t, double sigma_robot,
             const std::vector<Vec2>& scan_points) { return self.cycle(t, sigma_robot, scan_points); },
          "t"_a, "sigma_robot"_a, "scan_points"_a,
           py::call_guard<py::gil_scoped_release>(),
           "One perception cycle at time t [s] with the robot at sigma_robot [units of s] and a "
           "fresh scan ((M, 2) points [m]).")
      .def("path", &reactive::ReactiveNavigator::path, py::return_value_policy::reference_internal)
      .def("intervalActive", &reactive::ReactiveNavigator::intervalActive)
      .def("intervalStart", &reactive::ReactiveNavigator::intervalStart)
      .def("points", &reactive::ReactiveNavigator::points);

  // The names these had in pathdeform.sim before the controller moved to its own layer.
  for (const char* name : {"ReactiveSettings", "FollowerSettings", "CycleReport", "PathFollower",
                           "ReactiveNavigator", "inputsAt", "configurationError"})
    sim_m.attr(name) = reactive_m.attr(name);

  py::class_<sim::SimulationInput>(sim_m, "SimulationInput",
                                   "Everything a closed-loop run needs (app.simulationInput "
                                   "builds it from a scenario).")
      .def(py::init<>())
      .def_property(
          "model",
          [](const sim::SimulationInput& in) { return std::const_pointer_cast<KinematicModel>(in.model); },
          [](sim::SimulationInput& in, std::shared_ptr<KinematicModel> model) { in.model = std::move(model); })
      .def_readwrite("bodies", &sim::SimulationInput::bodies)
      .def_readwrite("planned", &sim::SimulationInput::planned, "the initial path")
      .def_readwrite("static_points", &sim::SimulationInput::static_points,
                     "(M, 2) known obstacles [m]")
      .def_property(
          "world",
          [](py::object self) -> py::object {
            return py::cast(&self.cast<sim::SimulationInput&>().world,
                            py::return_value_policy::reference_internal, self);
          },
          [](sim::SimulationInput& in, const py::object& world) {
            const auto& w = world.cast<const sim::World&>();
            in.world = sim::World(w.obstacles(), sharedGrid(world));
          },
          "the true obstacles")
      .def_readwrite("lasers", &sim::SimulationInput::lasers, "every sensor (LaserSettings)")
      .def_property(
          "laser", [](const sim::SimulationInput& in) { return in.lasers.at(0); },
          [](sim::SimulationInput& in, const sim::LaserSettings& s) { in.lasers = {s}; },
          "the first sensor; setting it leaves only that one")
      .def_readwrite("localization", &sim::SimulationInput::localization)
      .def_readwrite("deformation", &sim::SimulationInput::deformation)
      .def_readwrite("reactive", &sim::SimulationInput::reactive)
      .def_readwrite("follower", &sim::SimulationInput::follower)
      .def_readwrite("simulation", &sim::SimulationInput::simulation);

  py::class_<sim::HoldEvent>(sim_m, "HoldEvent", "A stretch of time the robot was held or waited.")
      .def_readonly("start", &sim::HoldEvent::start, "[s]")
      .def_readonly("end", &sim::HoldEvent::end, "[s]")
      .def_property_readonly(
          "reason", [](const sim::HoldEvent& h) { return std::string(reactive::to_string(h.reason)); },
          "'interval_ahead', 'tracking_error', 'collision_monitor', 'coordinate_bound', 'unseen'");
  py::class_<sim::ReplanEvent>(sim_m, "ReplanEvent", "A replan during the run.")
      .def_readonly("t", &sim::ReplanEvent::t, "[s]")
      .def_property_readonly(
          "reason",
          [](const sim::ReplanEvent& r) { return std::string(reactive::to_string(r.reason)); },
          "'unseen', 'interval_blocked' or 'held'")
      .def_readonly("planned", &sim::ReplanEvent::planned)
      .def_readonly("planning_time", &sim::ReplanEvent::planning_time, "[s] wall-clock")
      .def_readonly("message", &sim::ReplanEvent::message)
      .def_readonly("position", &sim::ReplanEvent::position, "the robot's true position [m]");

  py::class_<sim::LookEvent>(sim_m, "LookEvent",
                             "A turn on the spot to look where no sensor had (reactive.look_around).")
      .def_readonly("start", &sim::LookEvent::start, "[s]")
      .def_readonly("end", &sim::LookEvent::end, "[s]")
      .def_readonly("angle", &sim::LookEvent::angle, "signed, out and then back [rad]")
      .def_readonly("position", &sim::LookEvent::position, "the robot's true position [m]");

  py::class_<sim::Trace>(sim_m, "Trace",
                         "The record of a closed-loop run. Arrays are read-only views (no copy).")
      .def_readonly("status", &sim::Trace::status)
      .def_readonly("message", &sim::Trace::message)
      .def_property_readonly(
          "t", [](py::object self) { return valuesView(self.cast<sim::Trace&>().t, self); },
          "simulation times [s], (T,)")
      .def_property_readonly(
          "q", [](py::object self) { return matrixView(self.cast<sim::Trace&>().q, self); },
          "true configurations, (n, T)")
      .def_property_readonly(
          "q_estimated",
          [](py::object self) { return matrixView(self.cast<sim::Trace&>().q_estimated, self); },
          "the robot's estimates, (n, T)")
      .def_property_readonly(
          "speed_scale",
          [](py::object self) { return valuesView(self.cast<sim::Trace&>().speed_scale, self); },
          "(T,), 0 while stopped")
      .def_property_readonly(
          "clearance",
          [](py::object self) { return valuesView(self.cast<sim::Trace&>().clearance, self); },
          "(T,) true footprints to the true world [m]")
      .def_property_readonly(
          "tracking_error",
          [](py::object self) { return valuesView(self.cast<sim::Trace&>().tracking_error, self); },
          "(T,) estimated position to the reference [m]")
      .def_readonly("holds", &sim::Trace::holds, "every hold or wait, with its reason")
      .def_readonly("replans", &sim::Trace::replans, "every replan")
      .def_readonly("looks", &sim::Trace::looks, "every turn on the spot to look")
      .def_readonly("planned", &sim::Trace::planned)
      .def_readonly("final_path", &sim::Trace::final_path)
      .def_readonly("deformations", &sim::Trace::deformations)
      .def_readonly("snapshots", &sim::Trace::snapshots, "(time [s], Path) pairs")
      .def_property_readonly(
          "scan_points",
          [](py::object self) { return pointsView(self.cast<sim::Trace&>().scan_points, self); },
          "(M, 2) every scan point seen, thinned to 5 cm [m]")
      .def_readonly("min_clearance", &sim::Trace::min_clearance,
                    "true footprints against the true obstacles [m]")
      .def_readonly("time_to_goal", &sim::Trace::time_to_goal, "[s]")
      .def_readonly("max_tracking_error", &sim::Trace::max_tracking_error, "[m]")
      .def_readonly("max_abs_bound_ratio", &sim::Trace::max_abs_bound_ratio)
      .def_readonly("stops", &sim::Trace::stops)
      .def_readonly("compute_time", &sim::Trace::compute_time, "deformation time [s]")
      .def("__repr__", [](const sim::Trace& t) {
        return "<pathdeform.sim.Trace " + to_string(t.status) + ", " + std::to_string(t.t.size()) +
               " steps>";
      });

  sim_m.def(
      "simulate",
      [](const sim::SimulationInput& input, const py::object& progress) {
        if (!input.model) throw py::value_error("SimulationInput.model: not set");
        const auto cb = withSignals(progress);
        py::gil_scoped_release release;
        return sim::simulate(input, cb);
      },
      "input"_a, "progress"_a = py::none(),
      "Runs the closed loop; progress(fraction of the path, t [s]) is called every simulated "
      "second.");
}

}  // namespace pathdeform::python
