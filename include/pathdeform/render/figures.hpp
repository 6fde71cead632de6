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

}  // namespace pathdeform::render
