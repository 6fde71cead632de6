#pragma once
/// The scenario a node reads: its file, with the node's `~overrides` laid over it.

#include <ros/node_handle.h>

#include <string>

#include "pathdeform/io/scenario.hpp"

namespace pathdeform::rosio {

/// The scenario file with `overrides`, YAML text of scenario keys (e.g.
/// "{simulation: {speed: 0.3}}"; empty: none), laid over it key by key, then read and checked
/// as any scenario is. Throws io::ScenarioError naming the field.
io::Scenario loadScenario(const std::string& file, const std::string& overrides);

/// A node's `~overrides` as YAML text: a map parameter (rosparam) or YAML text (the launch
/// file's `overrides:=...`); empty when not set. Throws io::ScenarioError for another type.
std::string overridesParam(ros::NodeHandle& pnh);

}  // namespace pathdeform::rosio
