#pragma once
/// Random, reproducible campaign scenarios (issue 6). Every case is a function of
/// (campaign seed, model, index) alone, so that its outcome does not depend on which thread
/// runs it or in which order. The ranges of every random quantity are in docs/reliability.md.
///
/// Deformation cases are feasible by construction: a reference path R is drawn first (turns,
/// reversals, turns on the spot), a perturbed initial path P is made from it by a lateral
/// bump on one stretch, admissible and with the same endpoints, and obstacles are placed so
/// that they touch P's footprints, stay clear of R's swept footprints by clearance + 0.05 m,
/// and do not lie between R and P. R is then a collision-free path homotopic to P.
/// Closed-loop cases drive a straight corridor whose walls are known, with unknown boxes on
/// the path that always leave a gap wider than the robot.
/// Real-map cases (issue 12) drive a path planned by the project's planner on a real map
/// (known to the robot and part of the true world) between a start and a goal drawn anywhere
/// in its free space with any heading, with unknown boxes put on the planned path where the
/// map leaves room beside them; a 270-degree laser looks forward.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pathdeform/check/checker.hpp"
#include "pathdeform/io/scenario.hpp"

namespace pathdeform::campaign {

/// How a case is run and judged.
enum class CaseKind {
  Deform,      ///< offline deformation of P; success = collision_free
  ClosedLoop,  ///< reactive simulation (sim::simulate); success = goal_reached
  RealMap,     ///< reactive simulation on a real map; success = goal_reached
};
/// "deform", "closed_loop", "real_map".
std::string to_string(CaseKind kind);

/// The models a campaign knows: "unicycle", "trailer", "car", and two articulated vehicles
/// (issue 16): "car_trailer" (a car towing one trailer), "two_trailers" (a unicycle towing
/// two).
const std::vector<std::string>& campaignModels();
/// The models with a real robot for the real-map cases: "unicycle", "trailer", "car". The
/// real-map turns of the others are deformation cases.
const std::vector<std::string>& realMapModels();

struct GeneratorSettings {
  /// One case in this many is a closed-loop simulation (index % every == every - 1); 0: none.
  int closed_loop_every = 20;
  /// One case in this many is a closed-loop run on a real map (index % every == 0, taking
  /// precedence over closed_loop_every); 0: none. Needs `maps`.
  int real_map_every = 0;
  /// The folder the maps were found in, as given (findMaps); the files are maps_dir/name.
  std::string maps_dir;
  /// The map_server YAML files of the real-map cases, relative to maps_dir; the real-map
  /// cases of a model take them in turn (case index / real_map_every, modulo their number).
  std::vector<std::string> maps;
  /// The planner's budgets in real-map cases (the first plan and every replan): its work,
  /// path.planner.iterations (about 1 s of search on a 2-core machine of 2026), and its
  /// wall-clock cap, path.planner.time_limit [s]. A case is a function of (seed, model,
  /// index) alone while the cap does not bind (campaign.json's timing counts the plans that
  /// came within 5 % of it); 0 iterations: the time alone, which a loaded machine cuts short.
  int real_map_plan_iterations = 20000;
  double real_map_plan_time = 10.0;
};

/// The kind of case `index`: real map when real_map_every > 0 and index % real_map_every == 0,
/// else closed loop when index % closed_loop_every == closed_loop_every - 1, else deform.
CaseKind caseKind(int index, const GeneratorSettings& settings);

/// Whether a kind is a closed-loop simulation (ClosedLoop or RealMap).
inline bool isClosedLoop(CaseKind kind) { return kind != CaseKind::Deform; }

/// The map_server YAML files in `dir` and in its immediate subfolders, relative to dir and
/// sorted, e.g. {"f1tenth_stata_basement/stata_basement.yaml", ...}. Throws
/// std::invalid_argument when dir is not a folder or holds none.
std::vector<std::string> findMaps(const std::string& dir);

/// Loads (once per process; later calls return the cached map) the map of a file and the data
/// the generator draws on it. Throws std::invalid_argument naming the file when it is not a
/// valid map. Thread-safe.
void preloadMap(const std::string& file);

/// One generated case: the scenario to run and what the checker needs.
struct GeneratedCase {
  std::string model;  ///< "unicycle", "trailer", "car"
  int index = 0;
  std::uint64_t seed = 0;  ///< the case's own seed
  CaseKind kind = CaseKind::Deform;
  io::Scenario scenario;  ///< name "<model>_<index>"; everything a scenario file can hold
  check::World truth;     ///< the true obstacles: what the checker tests against
  Path reference;         ///< deform: the free reference path R (same endpoints as P)
  double reference_clearance = 0.0;  ///< deform: exact clearance of R from `truth` [m]
  int obstacles_on_path = 0;         ///< obstacles touching P (deform) or the planned path
  /// Real map: the map's name (relative to GeneratorSettings::maps_dir), empty otherwise.
  std::string map;
  /// Real map: the map's occupied cells as polygons (runs of cells merged into rectangles, in
  /// the world frame), shared by every case on that map. They are true obstacles besides
  /// `truth` (which holds the boxes): checkedWorld() joins them. Null otherwise.
  std::shared_ptr<const std::vector<check::Polygon2>> map_walls;
  /// Draws redrawn before this case was made, by the construction rule they broke (e.g.
  /// "not planned": the planner found no path between the drawn start and goal).
  std::map<std::string, int> rejected;
  double plan_time = 0.0;  ///< real map: the planner's time for the planned path [s]
};

/// The occupied cells of a map_server map as polygons (runs of cells merged into rectangles,
/// in the world frame), read once per file and shared. Throws std::invalid_argument when the
/// map cannot be read.
std::shared_ptr<const std::vector<check::Polygon2>> mapWalls(const std::string& file);

/// What the checker tests a result against: `truth` plus the map walls (when the case has
/// a map) that lie within reach of the configurations q (n x T): no farther from their
/// bounding box than the robot's reach from its frame origin plus `cap`, so that no contact
/// and no distance up to `cap` is lost.
check::World checkedWorld(const GeneratedCase& generated, const check::Robot& robot,
                          const Mat& q, double cap);

/// The case's seed, a hash of (seed, model, index).
/// A planning task on a real map (issue 16's measurement): the campaign's real-map robot of
/// `model` (unicycle, trailer, car), start and goal anywhere in one passage component of the
/// map (cells at least the robot's half-width + 5 cm from blocking ones, 4-connected), any
/// heading, the trailer straight, `min_distance` to `max_distance` apart, both footprints
/// 10 cm from blocking cells; the planner's defaults (its budget is the caller's). nullopt
/// when no such pair was drawn.
struct PlanningTask {
  io::Scenario scenario;
};
std::optional<PlanningTask> drawPlanningTask(const std::string& model, const std::string& map_file,
                                             std::uint64_t seed, double min_distance,
                                             double max_distance);

std::uint64_t caseSeed(std::uint64_t seed, const std::string& model, int index);

/// Whether a trailer's real-map case of this case seed carries a rear laser on the trailer
/// besides the forward one (half of them): a hash of the seed, apart from the draw's random
/// stream, so that its start, goal and boxes are those it would have without.
bool hasRearSensor(std::uint64_t case_seed);

/// Generates case `index` of `model` for a campaign seed. Throws std::invalid_argument for an
/// unknown model, and for a real-map case without maps.
GeneratedCase generateCase(const std::string& model, std::uint64_t seed, int index,
                           const GeneratorSettings& settings = {});

}  // namespace pathdeform::campaign
