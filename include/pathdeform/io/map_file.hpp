#pragma once
/// ROS map_server maps as files: the YAML sidecar, read with the scenario's typed YAML reader,
/// and its image (maps::readMapImage).

#include <string>

#include "pathdeform/maps/occupancy_map.hpp"

namespace pathdeform::io {

/// Loads a map_server YAML (image, resolution, origin [x, y, yaw], negate, occupied_thresh,
/// free_thresh, mode: trinary | scale | raw; other keys are ignored, as map_server does) and
/// its PGM or PNG image, whose path is relative to the YAML file. Throws maps::MapError, one
/// line "<yaml_file>: <field>: <reason>", e.g.
/// "maps/depot.yaml: resolution: must be positive (got 0)".
maps::OccupancyMap loadMap(const std::string& yaml_file);

}  // namespace pathdeform::io
