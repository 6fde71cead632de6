#pragma once
// The sections of the scenario reader that live in their own files (private to
// pathdeform_io), and the limits they share with scenario.cpp.

#include <yaml-cpp/yaml.h>

#include "pathdeform/io/scenario.hpp"

namespace pathdeform::io {

// Ranges of the geometry (docs/scenario.md): far beyond any robot or building, well inside
// what the arithmetic survives (a footprint at 1e6 m still has millimetre resolution).
inline constexpr double kMaxWorldCoordinate = 1e6;  // [m] start, goal, samples, obstacles, world
inline constexpr double kMaxAngle = 1e3;            // [rad] angle (and steering) coordinates
inline constexpr double kDefaultPathStep = 0.04;    // path.step, the default of planner.step

/// `path` (scenario_path.cpp): the initial path, or the planning problem, into `scenario`;
/// the robot and the deformation settings are read before it.
void readPath(const YAML::Node& node, Scenario& scenario);

}  // namespace pathdeform::io
