// The scenario of `pathdeform demo`, after the paper's Fig. 7: Hilare 2 towing its trailer
// down a corridor with furniture left and right of the straight initial path. The walls are
// the known map (`obstacles`); the furniture is not on it (`world.obstacles`): only the laser
// finds it while the robot drives. `pathdeform demo --static` deforms the same path offline
// with the furniture known in advance.

#include "pathdeform/io/scenario.hpp"

namespace pathdeform::io {

const std::string& demoScenarioText() {
  static const std::string text =
      R"yaml(# pathdeform demo: Hilare 2 and its trailer in a corridor (after Lamiraux et al. 2004, Fig. 7).
name: demo
robot:
  model: trailer
  l_r: 0.65
  l_t: 0.90
  # bodies: the defaults, robot box [-0.4, 0.4] x [-0.3, 0.3] and trailer box
  # [-1.3, -0.2] x [-0.35, 0.35] in the trailer (hitch) frame.
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 12.0}   # straight ahead for 12 m
  step: 0.04
obstacles:
  spacing: 0.05
  polygons:
    # The known map. Corridor walls: 2.4 m wide, 14.6 m long, 0.2 m thick.
    - [[-2.2, 1.2], [12.4, 1.2], [12.4, 1.4], [-2.2, 1.4]]
    - [[-2.2, -1.4], [12.4, -1.4], [12.4, -1.2], [-2.2, -1.2]]
world:
  obstacles:
    # Furniture left in the corridor, not on the map, partly on the path, staggered.
    - [[2.75, 0.15], [3.35, 0.15], [3.35, 0.65], [2.75, 0.65]]      # cabinet, left
    - [[5.8, -0.6], [6.3, -0.6], [6.3, -0.15], [5.8, -0.15]]        # chair, right
    - [[8.6, 0.2], [9.0, 0.2], [9.0, 0.6], [8.6, 0.6]]              # bin, left
sensor: {body: robot, pose: [0.4, 0.0, 0.0], fov: 3.14159, beams: 181, range: 6.0, noise: 0.01, rate: 10.0}
simulation: {dt: 0.02, timeout: 120.0, speed: 0.5}
deformation:
  fourier_order: 4
  max_iterations: 500
)yaml";
  return text;
}

}  // namespace pathdeform::io
