// Built against the installed package. The core deforms a path; the reactive controller
// follows a path for a few cycles with a small scan; with every layer installed, each other
// library is called once (so that its archive and its private dependencies are linked).
#include <cmath>
#include <cstdio>
#include <vector>

#include <pathdeform/deformer.hpp>
#include <pathdeform/reactive/controller.hpp>
#ifdef PATHDEFORM_CONSUMER_ALL_LAYERS
#include <pathdeform/app/run.hpp>
#include <pathdeform/io/scenario.hpp>
#include <pathdeform/io/map_file.hpp>
#include <pathdeform/maps/occupancy_map.hpp>
#include <pathdeform/planning/planner.hpp>
#include <pathdeform/sim/world.hpp>
#endif

using namespace pathdeform;

namespace {

int fail(const char* what) {
  std::printf("FAILED: %s\n", what);
  return 1;
}

Polygon box(double x0, double y0, double x1, double y1) {
  return {Vec2(x0, y0), Vec2(x1, y0), Vec2(x1, y1), Vec2(x0, y1)};
}

}  // namespace

int main() {
  const Unicycle model;
  const std::vector<Body> bodies = {Body(0, box(-0.4, -0.3, 0.4, 0.3))};

  // The core: a straight path pushed away from one point.
  {
    Deformer deformer(model, bodies, {});
    Path path = integrateInputs(model, Vec::Zero(3), {{Vec2(1.0, 0.0), 6.0}}, 0.04);
    const DeformationResult r = deformer.deform(path, ObstaclePoints({Vec2(3.0, 0.1)}));
    std::printf("core: %s after %d iterations\n", to_string(r.status).c_str(), r.iterations);
    if (r.status != Status::CollisionFree) return fail("core deformation");
  }

  // The controller: 6 m straight ahead between two known walls, a few cycles at 20 Hz with a
  // scan of a small box off to the side, the robot moved by the commanded inputs.
  {
    const std::vector<Polygon> walls = {box(-1.0, 1.2, 8.0, 1.3), box(-1.0, -1.3, 8.0, -1.2)};
    reactive::KnownObstacles known{.solids = walls};
    for (const Polygon& w : walls)
      for (const Vec2& p : sampleBoundary(w, 0.05)) known.points.push_back(p);
    const Path global = integrateInputs(model, Vec::Zero(3), {{Vec2(1.0, 0.0), 6.0}}, 0.04);
    const double period = 0.05;
    reactive::Controller controller(model, bodies, reactive::ControllerConfig{}, global, known,
                                    period);
    std::vector<Vec2> scan;
    for (double y = -1.0; y <= -0.8; y += 0.05) scan.push_back(Vec2(3.0, y));
    reactive::ControllerInput in;
    reactive::ControllerOutput out;
    Vec q = Vec::Zero(3);
    double moved = 0.0;
    for (int cycle = 0; cycle < 10; ++cycle) {
      in.t = cycle * period;
      in.q = q;
      in.has_scan = cycle % 2 == 0;
      in.scan = scan;
      const reactive::ControllerStatus status = controller.update(in, out);
      if (status != reactive::ControllerStatus::Working) {
        std::printf("cycle %d: %s %s\n", cycle, reactive::to_string(status).c_str(), out.message);
        return fail("controller status");
      }
      if (out.u.size() != 2 || !out.u.allFinite()) return fail("controller inputs");
      const Vec before = q;
      q += period * Eigen::Vector3d(out.u[0] * std::cos(q[2]), out.u[0] * std::sin(q[2]), out.u[1]);
      moved += (q - before).head<2>().norm();
    }
    std::printf("reactive: working for 10 cycles, moved %.3f m, progress %.3f\n", moved,
                controller.progress());
    if (!(moved > 0.0) || !(controller.progress() > 0.0)) return fail("the robot did not move");
  }

#ifdef PATHDEFORM_CONSUMER_ALL_LAYERS
  // One call into each other layer.
  const io::Scenario demo = io::parseScenario(io::demoScenarioText(), "demo");  // io, yaml-cpp
  const ObstaclePoints known = app::knownObstacles(demo);                     // app
  const std::string yaml = io::scenarioYaml(demo);
  try {
    io::loadMap("/nonexistent/map.yaml");  // io + maps
    return fail("loadMap accepted a missing file");
  } catch (const maps::MapError&) {
  }
  const sim::World world({box(2.0, -0.5, 2.5, 0.5)});  // sim
  const double clearance = world.clearance(box(0.0, -0.3, 0.8, 0.3), 10.0);
  const ObstaclePoints far({Vec2(5.5, -1.8)});
  planning::PlanningWorld free_space;  // planning, OMPL
  free_space.obstacles = &far;
  free_space.bounds = Eigen::Vector4d(-2.0, -2.0, 6.0, 2.0);
  const planning::PlanResult plan = planning::plan(
      model, bodies, free_space, Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(3.0, 0.5, 0.0), {});
  std::printf("layers: demo %zu known points, %zu bytes of YAML; clearance %.2f m; plan %s\n",
              known.size(), yaml.size(), clearance, planning::to_string(plan.status).c_str());
  if (known.size() == 0 || yaml.empty() || std::abs(clearance - 1.2) > 1e-9)
    return fail("the layers' calls");
  if (plan.status != planning::PlanStatus::Planned) return fail("planning");
#endif
  return 0;
}
