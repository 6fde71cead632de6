#pragma once
/// A scenario file's io::Scenario as the figures' render::Scene: for the command line, the
/// Python module and the tests, which hold scenarios; the renderer itself knows no file format.

#include "pathdeform/io/scenario.hpp"
#include "pathdeform/render/figures.hpp"

namespace pathdeform::render {

inline Scene sceneOf(const io::Scenario& scenario) {
  Scene scene;
  scene.name = scenario.name;
  scene.model = scenario.model;
  scene.bodies = scenario.bodies;
  scene.initial_path = scenario.initial_path;
  scene.goal = scenario.goal;
  scene.points = scenario.points;
  scene.polygons = scenario.polygons;
  scene.polygon_spacing = scenario.polygon_spacing;
  scene.known_points = scenario.obstaclePoints();
  scene.world_obstacles = scenario.world_obstacles;
  scene.map = scenario.map;
  scene.world_map = scenario.world_map;
  scene.settings = scenario.settings;
  scene.sensors = scenario.sensors;
  scene.reactive = scenario.reactive;
  return scene;
}

}  // namespace pathdeform::render
