#pragma once
/// Figures drawn with Cairo: PNG and SVG of each.

#include <string>
#include <vector>

#include "pathdeform/io/scenario.hpp"
#include "pathdeform/record.hpp"
#include "pathdeform/sim/simulation.hpp"

namespace pathdeform::render {

/// Writes into `dir` (which must exist), each as .png and .svg:
///  - workspace: obstacle points and polygons, initial, intermediate and final paths, the
///    robot (and trailer) footprints along the final path (the paper's Fig. 9);
///  - inputs: u_1 .. u_n over s at several iterations (Fig. 10);
///  - configuration: each coordinate over s across iterations (Fig. 2);
///  - convergence: potential, colliding samples, step and |u_perp| per iteration.
/// Returns the paths of the files written.
std::vector<std::string> writeFigures(const io::Scenario& scenario, const DeformationRecord& record,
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
std::vector<std::string> writeSimulationFigures(const io::Scenario& scenario,
                                                const sim::Trace& trace, const std::string& dir);

/// A self-contained HTML page (no network access needed) that plays the run: the robot
/// driving, its footprints, the path changing as it is deformed, scan points appearing.
void writeAnimation(const io::Scenario& scenario, const sim::Trace& trace, const std::string& file);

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
