#pragma once
/// Figures drawn with Cairo: PNG and SVG of each.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pathdeform/deformer.hpp"
#include "pathdeform/maps/occupancy_map.hpp"
#include "pathdeform/record.hpp"
#include "pathdeform/sim/simulation.hpp"

namespace pathdeform::render {

/// What the figures draw besides a result: the robot, what it knew and the true world. A
/// plain value; `sceneOf` (render/scenario_scene.hpp) fills it from a scenario file's
/// io::Scenario, a program can fill it itself.
struct Scene {
  std::string name;                             ///< in the titles
  std::shared_ptr<const KinematicModel> model;  ///< required
  std::vector<Body> bodies;
  Path initial_path;         ///< drawn when a result has no path of its own
  std::optional<Vec> goal;   ///< n numbers, or [x, y]
  std::vector<Vec2> points;  ///< known obstacle points as given [m]
  std::vector<Polygon> polygons;  ///< known polygons [m]
  double polygon_spacing = 0.05;  ///< their boundary sampling [m]
  /// Everything known as points (the deformation's view: points, sampled polygon boundaries,
  /// the map's blocking-cell boundary) [m].
  std::vector<Vec2> known_points;
  std::vector<Polygon> world_obstacles;            ///< true polygons the robot did not know [m]
  std::shared_ptr<const maps::OccupancyMap> map;   ///< the map the robot knew, or null
  std::shared_ptr<const maps::OccupancyMap> world_map;  ///< the true world's map, or null
  DeformationSettings settings;  ///< its clearance and d1 are drawn
  std::vector<sim::LaserSettings> sensors;
  reactive::ReactiveSettings reactive;  ///< its iterations_per_cycle is drawn

  /// The map a figure draws: the known one, or else the true world's.
  const std::shared_ptr<const maps::OccupancyMap>& drawnMap() const {
    return map ? map : world_map;
  }
  const std::vector<Vec2>& obstaclePoints() const { return known_points; }
};

/// Writes into `dir` (which must exist), each as .png and .svg:
///  - workspace: obstacle points and polygons, initial, intermediate and final paths, the
///    robot (and trailer) footprints along the final path (the paper's Fig. 9);
///  - inputs: u_1 .. u_n over s at several iterations (Fig. 10);
///  - configuration: each coordinate over s across iterations (Fig. 2);
///  - convergence: potential, colliding samples, step and |u_perp| per iteration.
/// Returns the paths of the files written.
std::vector<std::string> writeFigures(const Scene& scenario, const DeformationRecord& record,
                                      const std::string& dir);

/// Figures of a simulation, each as .png and .svg, into `dir`:
///  - simulation: the map (when the scenario has one: free, occupied and unknown in distinct
///    shades, in the map's frame), the known obstacles, the true obstacles the plan did not
///    know (distinct colour), the planned path, the executed trajectory with robot (and
///    trailer) footprints at regular intervals, the scan points accumulated;
///  - snapshots: a strip of panels, the path at several moments (trace.snapshots) with the
///    robot where it was then (the paper's Fig. 6);
///  - timeline: speed scale, tracking error, clearance and deformation compute time over t.
/// Returns the paths of the files written.
std::vector<std::string> writeSimulationFigures(const Scene& scenario,
                                                const sim::Trace& trace, const std::string& dir);

/// A self-contained HTML page (no network access needed) that plays the run: the robot
/// driving, its footprints, the path changing as it is deformed, scan points appearing.
void writeAnimation(const Scene& scenario, const sim::Trace& trace, const std::string& file);

/// One world in a grid of worlds (a benchmark), with its runs.
struct GridRun {
  std::shared_ptr<const maps::OccupancyMap> map;  ///< the world drawn under the runs
  struct Track {
    Mat xy;               ///< the driven trajectory, 2 x T [m]
    bool failed = false;  ///< drawn in red, its end marked with a cross
  };
  std::vector<Track> tracks;
  Vec2 start = Vec2::Zero(), goal = Vec2::Zero();  ///< [m]
  double goal_radius = 0.0;  ///< [m]
  std::string title;         ///< the panel's title, e.g. "10: 10.6 s, score 0.50"
};

/// The worlds in a grid of panels (at most `columns` per row), each its map, its runs'
/// trajectories, start and goal circle, failed runs in red with a cross where they ended:
/// dir/stem.png and .svg.
/// Returns the paths of the files written.
std::vector<std::string> writeRunGrid(const std::vector<GridRun>& runs, const std::string& title,
                                      const std::string& dir, const std::string& stem,
                                      int columns = 6);

}  // namespace pathdeform::render
