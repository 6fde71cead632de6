#pragma once
/// Randomized campaigns (issue 6): generate cases, run them on all cores, re-check every
/// result with the independent checker, gather statistics, write the failing cases out as
/// scenario files that reproduce them with one command.
///
/// Determinism: a case depends only on (seed, model, index); deformations run on iteration
/// budgets, never on time; results are gathered in index order. campaignJson() is therefore
/// the same for any thread count, except its "timing" object.
///
/// Shards (issue 18): a campaign can be split into N shards (`Shard`), run anywhere, and
/// merged (`mergeShards`) into the campaign.json the unsharded run writes, timing aside.

#include <algorithm>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pathdeform/campaign/generator.hpp"
#include "pathdeform/check/checker.hpp"

namespace pathdeform::campaign {

/// Shard `index` of `count` (1-based); count 0: the whole campaign, not sharded.
struct Shard {
  int index = 0;
  int count = 0;
  bool active() const { return count > 0; }
};

/// Parses "K/N" (1 <= K <= N <= 100000). Throws std::invalid_argument otherwise.
Shard parseShard(const std::string& text);

/// Thrown by mergeShards for a set of shard directories that does not make one campaign
/// (a shard missing or given twice, different settings, a file missing or malformed).
class MergeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CampaignSettings {
  std::vector<std::string> models = {"unicycle", "trailer", "car"};
  int count = 100;         ///< cases per model
  std::uint64_t seed = 1;  ///< campaign seed
  int threads = 0;         ///< worker threads; 0 = std::thread::hardware_concurrency()
  std::string out;         ///< output directory; empty: write nothing
  int max_failure_files = 100;  ///< failing cases written per model (the first by index)
  bool verify_reproduction = true;  ///< reload each written file and run it again
  /// Also count a failed result (not success) that breaks the deviation, steering or hitch
  /// bound as an invariant violation. Off by default: such results are counted apart as
  /// failed_results_outside_bounds (docs/reliability.md).
  bool strict = false;
  GeneratorSettings generator;
  check::CheckSettings check;
  /// Run only this shard of the campaign (see shardCases); its campaign.json then holds the
  /// shard's own statistics, a "shard" object, and DIR/cases.jsonl the records mergeShards
  /// needs.
  Shard shard;
};

/// The cases shard `settings.shard` runs, as positions in campaign order (t = model position
/// x count + index); every case when the campaign is not sharded. The deformation cases, in
/// campaign order, are dealt to shards 1, 2, ..., N, 1, 2, ... in turn, and the closed-loop
/// cases likewise, so that every shard has as many cases of each kind as any other, give or
/// take one; which shard runs a case depends on (model, index) and the settings alone.
std::vector<int> shardCases(const CampaignSettings& settings);

/// The outcome of one case.
struct CaseResult {
  std::string model;
  int index = 0;
  std::uint64_t seed = 0;
  CaseKind kind = CaseKind::Deform;
  std::string status;      ///< deformation Status or sim::SimStatus, as a string
  bool success = false;    ///< collision_free (deform) or goal_reached (closed loop)
  bool false_success = false;    ///< success, but the checker found a collision
  /// A hard invariant failed (endpoints, finiteness) on any result, or any invariant on a
  /// successful one (docs/reliability.md).
  bool invariant_violation = false;
  /// A failed result (not success) outside the deviation, steering or hitch bound.
  bool outside_bounds = false;
  int iterations = 0;      ///< deformation iterations (closed loop: over all cycles)
  double compute_time = 0.0;  ///< [s] wall-clock (deform: the deformation; closed loop: the run)
  check::CheckReport check;   ///< the independent checker's report
  int obstacles_on_path = 0;
  double reference_clearance = 0.0;  ///< deform: R's exact clearance [m]
  std::string message;       ///< the run's own message when it did not succeed
  std::string map;           ///< real map: the map's name (GeneratorSettings::maps)
  /// Lasers mounted (the trailer's real-map cases: 2 when one looks back from the trailer).
  int sensors = 1;
  /// Closed loop (either kind): the run touched the true world (status collision, or the
  /// checker found a contact on the driven trajectory).
  bool collision = false;
  /// With a collision: what the first contact was with, "box" (an unknown obstacle,
  /// world.obstacles) or "wall" (a known polygon or the map), and whether the robot was
  /// driving backward then (the sign of its last motion along its heading).
  std::string collision_with;
  bool collision_reversing = false;
  /// Cusps (pathMotion: changes between forward and backward motion) of the path the case
  /// starts from (deform: P; closed loop: the planned path) and of the final path (deform: the
  /// deformed path; closed loop: the path the navigator ended with); -1 when there is none.
  int cusps_initial = -1;
  int cusps_final = -1;
  /// Closed loop: cusps of the driven trajectory (steps of less than 1 mm carry no direction),
  /// and the distance its frame 0 was driven, in all and backward [m].
  int cusps_driven = -1;
  double driven = 0.0;
  double driven_backward = 0.0;
  double generate_time = 0.0;  ///< [s] wall-clock generation (real map: planning included)
  std::map<std::string, int> rejected;  ///< draws redrawn while generating (GeneratedCase)
  double plan_time = 0.0;  ///< [s] real map: the planner's time for the planned path
  /// Set for failing cases only (kept so that they can be written out).
  std::shared_ptr<const GeneratedCase> generated;
  std::string file;          ///< failure file written, relative to the output directory
  int reproduced = -1;       ///< 1 the file reproduced the status, 0 it did not, -1 not tried

  bool failing() const { return !success || false_success || invariant_violation; }
  /// Cusps the deformation created: cusps of the final path beyond the initial path's.
  int cuspsCreated() const {
    return cusps_final < 0 || cusps_initial < 0 ? 0 : std::max(0, cusps_final - cusps_initial);
  }
};

/// Runs fn(i) for i in [0, n) on `threads` workers (this thread one of them); the first
/// exception is rethrown once all have finished.
void parallelFor(int n, int threads, const std::function<void(int)>& fn);

/// Runs one generated case and checks its result.
CaseResult runCase(const GeneratedCase& generated, const check::CheckSettings& check = {});

/// Everything a campaign produced, in (model, index) order.
struct CampaignResult {
  CampaignSettings settings;
  std::vector<CaseResult> cases;
  int threads = 1;           ///< threads used
  double wall_time = 0.0;    ///< [s]
  int false_successes = 0;
  int invariant_violations = 0;
  int failed_outside_bounds = 0;  ///< failed results outside a bound (see CaseResult)
  int collisions = 0;        ///< closed-loop runs (corridor or real map) that collided
  int failure_files = 0;     ///< files written in all
  /// Set by mergeShards: the number of shards merged; threads and wall_time are then sums
  /// over the shards, and shard_wall_time_max the longest shard.
  int merged_shards = 0;
  double shard_wall_time_max = 0.0;
  /// No false success, no invariant violation, and no closed-loop run that collided.
  bool ok() const { return false_successes == 0 && invariant_violations == 0 && collisions == 0; }
};

/// Runs the campaign; progress(done, total) is called from the workers now and then (under a
/// lock). Writes DIR/failures/<model>_<index>.yaml and DIR/campaign.json when settings.out is
/// set. Throws std::invalid_argument for bad settings.
CampaignResult runCampaign(const CampaignSettings& settings,
                           const std::function<void(int, int)>& progress = {});

/// Merges the output directories of the N shards of one campaign (each written by
/// runCampaign with settings.shard set, in any order) into `out`: out/campaign.json is the
/// document the unsharded run writes (timing aside: it says the shards' times), and
/// out/failures/ holds the same failure files (the first max_failure_files failing cases of
/// each model, by index, copied from the shards). `write` false: everything is read and
/// checked, nothing written. Throws MergeError naming what is wrong (nothing written),
/// std::runtime_error when out cannot be written.
CampaignResult mergeShards(const std::vector<std::string>& shard_dirs, const std::string& out,
                           bool write = true);

/// The campaign.json document. Everything outside its "timing" object is a function of the
/// settings alone (not of the thread count or the machine's speed).
nlohmann::json campaignJson(const CampaignResult& result);

/// The summary table printed by `pathdeform campaign`.
std::string summaryTable(const CampaignResult& result);

/// Wilson score interval of k successes in n trials at 95% (z = 1.96): {low, high}.
std::pair<double, double> wilsonInterval(int k, int n);

/// Nearest-rank percentile (p in [0, 100]) of values; NaN when empty.
double percentile(std::vector<double> values, double p);

}  // namespace pathdeform::campaign
