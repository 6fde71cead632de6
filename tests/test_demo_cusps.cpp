// The demo's first reactive deformations (issue 12): the robot at the start, the first scan,
// the first cycles of the navigator. The paper's minimum-norm direction slows the cells next
// to the fixed ends of the interval [1.0, 7.8] m until the robot backs up there (the hooks of
// docs/figures/demo_snapshots.png); with deformation.prevent_new_cusps (the default) the
// navigator's path keeps no cusp.

#include <gtest/gtest.h>

#include <random>

#include "pathdeform/app/run.hpp"
#include "pathdeform/reactive/navigator.hpp"
#include "pathdeform/sim/sensor.hpp"

namespace pathdeform {
namespace {

// The most cusps of the navigator's whole path over its first `cycles` cycles, the robot
// standing at the start and seeing the first scan.
int cuspsOfTheFirstCycles(bool prevent_new_cusps, int cycles) {
  io::Scenario scenario = io::parseScenario(io::demoScenarioText(), "demo");
  scenario.settings.prevent_new_cusps = prevent_new_cusps;
  const sim::SimulationInput in = app::simulationInput(scenario);
  const KinematicModel& model = *in.model;
  const sim::Laser laser(model, in.lasers.front());
  std::mt19937 rng(in.simulation.seed);
  std::vector<double> ranges;
  std::vector<Vec2> scan;
  const Vec q0 = in.planned.front();
  laser.scan(in.world, q0, rng, ranges);
  laser.points(ranges, q0, scan);
  reactive::ReactiveNavigator nav(model, in.bodies, in.deformation, in.reactive, in.planned,
                                  in.static_points);
  nav.setKnownShapes(in.static_solids, in.static_point_extent);
  int most = 0;
  for (int c = 0; c < cycles; ++c) {
    const reactive::CycleReport rep = nav.cycle(0.1 * c, 0.0, scan);
    EXPECT_TRUE(rep.ran);
    most = std::max(most, pathMotion(model, nav.path()).cusps);
  }
  return most;
}

TEST(DemoCusps, TheFirstReactiveDeformationsAddNoCusp) {
  const io::Scenario demo = io::parseScenario(io::demoScenarioText(), "demo");
  ASSERT_EQ(pathMotion(*demo.model, demo.initial_path).cusps, 0);  // a straight line
  EXPECT_EQ(cuspsOfTheFirstCycles(true, 3), 0);
  // The test keeps its point: the paper's direction makes the hooks here.
  EXPECT_GT(cuspsOfTheFirstCycles(false, 3), 0);
}

}  // namespace
}  // namespace pathdeform
