#pragma once
/// The BARN benchmark (Perille, Truong, Xiao, Stone, "Benchmarking Metric Ground Navigation",
/// SSRR 2020; the ICRA BARN Navigation Challenge): a Jackal with a 270-degree laser and no map
/// crosses a field of densely packed cylinders to a goal 10 m away. Each world is a
/// closed-loop simulation on the world's map as the true world (world.map: the robot knows
/// nothing but what its laser sees), re-checked by the independent checker against the map's
/// occupied cells, and scored as the challenge scores it (docs/reliability.md).

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pathdeform/check/checker.hpp"
#include "pathdeform/io/scenario.hpp"
#include "pathdeform/sim/simulation.hpp"

namespace pathdeform::campaign {

/// One world's task, from its world_NNN.json (../shared/data/barn/README.md).
struct BarnTask {
  int world = 0;                   ///< world_index
  std::string task_file;           ///< the world_NNN.json it was read from
  std::string map_file;            ///< the map_server YAML of the true world (map.yaml)
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  ///< start x, y, yaw [m, m, rad]
  Vec2 goal = Vec2::Zero();        ///< goal x, y [m]; the heading is free
  double goal_radius = 1.0;        ///< reached within this distance [m]
  double time_limit = 100.0;       ///< [s]
  double optimal_time = 0.0;       ///< OT: the reference path's length at 2 m/s [s]
};

/// Reads every world_*.json of `dir`, sorted by world index. Throws std::invalid_argument
/// naming the file and the field for a folder without tasks or a task that cannot be read.
std::vector<BarnTask> loadBarnTasks(const std::string& dir);

/// The robot of the challenge as a scenario without a world: a unicycle with the Jackal's
/// collision box (0.458 x 0.416 m), its laser (720 beams over 270 degrees, 30 m, 0.055 m ahead
/// of the centre, 10 Hz), 1 m/s nominal speed, goal tolerance 1 m. barnScenario() puts it in
/// a world.
const std::string& barnRobotText();

/// The scenario of one world: `robot` (its model, bodies, sensors and every setting) with the
/// task's map as world.map (no known map, no known obstacles), its start, its goal as [x, y]
/// (the planner chooses the heading), its time limit as simulation.timeout and its goal
/// radius as simulation.goal_tolerance. Named "world_NNN".
io::Scenario barnScenario(const io::Scenario& robot, const BarnTask& task);

/// A run is a success when the simulation reached the goal and the independent checker
/// accepts the driven trajectory whole: no contact and every invariant (CheckReport::passed).
bool barnSuccess(sim::SimStatus status, const check::CheckReport& check);

/// The challenge's score of one run: success * OT / clip(T, 2 OT, 8 OT).
double barnScore(bool success, double traversal_time, double optimal_time);

/// One run of one world.
struct BarnRun {
  BarnTask task;
  int repeat = 0;  ///< 0 .. repeats - 1: the seeds of the sensor noise and the planner differ
  io::Scenario scenario;
  /// goal_reached, collision, timeout, stopped_blocked (the simulation's), no_path (the first
  /// plan failed) or error (the run could not be done). A goal the simulation reached where
  /// the checker finds a contact is a collision.
  std::string status;
  std::string message;
  bool success = false;    ///< goal reached, no contact, every checker invariant holds
  bool collision = false;  ///< the simulation or the checker found a contact
  /// The checker rejects the driven trajectory for another reason than a contact (not finite,
  /// moved start, axle slip, a steering or hitch bound): never a success.
  bool invariant_violation = false;
  /// From the moment the robot has moved 0.1 m from its start (the challenge's clock) to the
  /// goal; the time limit when it was not reached [s].
  double traversal_time = 0.0;
  double min_clearance = 0.0;  ///< the checker's, footprint to the map's occupied cells [m]
  double score = 0.0;
  double compute_time = 0.0;   ///< wall-clock of the whole run, planning included [s]
  int replans = 0;
  sim::Trace trace;
  check::CheckReport check;
};

struct BarnResult {
  std::vector<BarnRun> runs;  ///< task by task, each task's repeats in turn
  int repeats = 1;
  int threads = 1;
  double wall_time = 0.0;  ///< [s]
};

/// Runs every task `repeats` times (repeat r adds r to the robot's simulation.seed, the sensor
/// noise, and planner.seed) on `threads` workers (0: all cores); each run's result depends on
/// nothing else but the planner's wall-clock budget. progress(done, total) after each run.
BarnResult runBarn(const io::Scenario& robot, const std::vector<BarnTask>& tasks, int repeats = 1,
                   int threads = 0, const std::function<void(int, int)>& progress = {});

/// barn.json: per run the status, traversal time, minimum clearance and score; the summary
/// (success, collision and timeout rates over the runs, the mean score (averaged per world,
/// then over worlds, as the challenge does), the published DWA baseline beside).
nlohmann::json barnJson(const BarnResult& result);

}  // namespace pathdeform::campaign
