#pragma once
/// Scenario files (YAML; JSON-style YAML too). The format is documented in docs/scenario.md.

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "pathdeform/deformer.hpp"
#include "pathdeform/geometry.hpp"
#include "pathdeform/maps/occupancy_map.hpp"
#include "pathdeform/model.hpp"
#include "pathdeform/path.hpp"
#include "pathdeform/planning/planner.hpp"
#include "pathdeform/sim/simulation.hpp"

namespace pathdeform::io {

/// A rejected scenario. what() is one line, "field: reason", e.g.
/// "deformation.d0: must be a positive number (got -1)".
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A scenario after parsing and validation.
struct Scenario {
  std::string name;                             ///< file stem, or "demo"
  std::string source;                           ///< the file it was read from, or "demo"
  std::shared_ptr<const KinematicModel> model;  ///< unicycle | trailer | car
  std::vector<Body> bodies;
  Path initial_path;              ///< empty (0 samples) when it must be planned first
  std::vector<Vec2> points;       ///< obstacles.points as given [m]
  std::vector<Polygon> polygons;  ///< obstacles.polygons as given [m]
  double polygon_spacing = 0.05;  ///< obstacles.spacing: boundary sampling [m]
  DeformationSettings settings;

  // --- maps and planning (`map`, `map_unknown`, `path.goal`, `path.planner`) ---
  std::string map_file;                           ///< resolved path of `map`, empty when none
  std::shared_ptr<const maps::OccupancyMap> map;  ///< loaded map, or null
  bool unknown_is_occupied = true;                ///< `map_unknown: occupied | free`
  std::optional<Vec> start;                       ///< `path.start` as given (none with samples)
  /// `path.goal`: n numbers, or 2 ([x, y]: the heading, and the other coordinates, are the
  /// planner's choice).
  std::optional<Vec> goal;
  planning::PlannerSettings planner;              ///< `path.planner`
  /// A goal and neither segments nor samples: deform and simulate plan first.
  bool needsPlanning() const { return goal.has_value() && initial_path.sampleCount() == 0; }

  // --- simulation (`world`, `sensor`, `localization_error`, `simulation`, ...) ---
  std::vector<Polygon> world_obstacles;  ///< `world.obstacles`: true polygons the plan ignores
  /// `world.map`: a map of the true world that only the simulation knows (the laser sees its
  /// occupied cells, the robot can hit them); in its place the top-level `map`, when given, is
  /// the true world too. Its resolved path, empty when none.
  std::string world_map_file;
  std::shared_ptr<const maps::OccupancyMap> world_map;
  /// The map a figure draws: the known one, or else the true world's.
  const std::shared_ptr<const maps::OccupancyMap>& drawnMap() const {
    return map ? map : world_map;
  }
  /// `sensors` (a list), or `sensor` (one); the default: one LaserSettings{}.
  std::vector<sim::LaserSettings> sensors = {sim::LaserSettings{}};
  sim::Localization localization;        ///< `localization_error`, `localization_drift`
  sim::SimulationSettings simulation;    ///< `simulation`
  reactive::ReactiveSettings reactive;        ///< `reactive`
  reactive::FollowerSettings follower;        ///< `follower`

  /// What the planner and the deformation know: points, the polygons' boundaries sampled
  /// every polygon_spacing, and the map's blocking-cell boundary (unknown_is_occupied).
  std::vector<Vec2> obstaclePoints() const;
};

/// The bodies of a scenario without `robot.bodies` (docs/scenario.md): pathdeform::
/// defaultBodies (models.hpp), the registry's default bodies of the model and a box per towed
/// trailer; for a model that is not built in, the unicycle's (Hilare 2's box [-0.4, 0.4] x
/// [-0.3, 0.3] m).
std::vector<Body> defaultBodies(const KinematicModel& model);

/// Parses scenario text. source: a name for messages; a relative `map` path is resolved
/// against its directory. Throws ScenarioError.
Scenario parseScenario(const std::string& text, const std::string& source = "scenario");
/// Reads and parses a scenario file. Throws ScenarioError (also for an unreadable file, and at
/// once, without blocking, for a FIFO, a directory or anything else that is not a regular
/// file).
Scenario loadScenario(const std::string& file);

/// The reader's rule on given path samples (n x T): "" when no point of any body moves more
/// than a quarter of the narrowest body's width between consecutive samples, otherwise where
/// and by how much (a file with these samples is refused).
std::string samplesMotionProblem(const KinematicModel& model, const std::vector<Body>& bodies,
                                 const Mat& samples);

/// The scenario as YAML text that parseScenario reads back to the same scenario: the initial
/// path as its samples (or start and goal when it must be planned), obstacles as given, the
/// map by its resolved file path, every setting written out. Throws ScenarioError for a
/// model the format cannot name (a FieldModel).
std::string scenarioYaml(const Scenario& scenario);
/// Writes scenarioYaml(scenario) to file. Throws ScenarioError when it cannot be written.
void saveScenario(const Scenario& scenario, const std::string& file);

/// True when text is valid UTF-8 (RFC 3629: shortest forms, no surrogates, at most U+10FFFF);
/// otherwise sets *bad_offset (when given) to the first byte of the first invalid sequence.
/// Scenario text and file names must be UTF-8: they end up in result files.
bool isValidUtf8(std::string_view text, std::size_t* bad_offset = nullptr);

/// The embedded default scenario of `pathdeform demo` (YAML text).
const std::string& demoScenarioText();

}  // namespace pathdeform::io
