#pragma once
/// Figures drawn with Cairo: PNG and SVG of each.

#include <string>
#include <vector>

#include "pathdeform/io/scenario.hpp"
#include "pathdeform/record.hpp"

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

}  // namespace pathdeform::render
