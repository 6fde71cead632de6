#pragma once
/// Randomized campaigns (issue 6): generate cases, run them on all cores, re-check every
/// result with the independent checker, gather statistics, write the failing cases out as
/// scenario files that reproduce them with one command.
///
/// Determinism: a case depends only on (seed, model, index); deformations run on iteration
/// budgets, never on time; results are gathered in index order. campaignJson() is therefore
/// the same for any thread count, except its "timing" object.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pathdeform/campaign/generator.hpp"
#include "pathdeform/check/checker.hpp"

namespace pathdeform::campaign {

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
};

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
  /// Set for failing cases only (kept so that they can be written out).
  std::shared_ptr<const GeneratedCase> generated;
  std::string file;          ///< failure file written, relative to the output directory
  int reproduced = -1;       ///< 1 the file reproduced the status, 0 it did not, -1 not tried

  bool failing() const { return !success || false_success || invariant_violation; }
};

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
  int failure_files = 0;     ///< files written in all
  bool ok() const { return false_successes == 0 && invariant_violations == 0; }
};

/// Runs the campaign; progress(done, total) is called from the workers now and then (under a
/// lock). Writes DIR/failures/<model>_<index>.yaml and DIR/campaign.json when settings.out is
/// set. Throws std::invalid_argument for bad settings.
CampaignResult runCampaign(const CampaignSettings& settings,
                           const std::function<void(int, int)>& progress = {});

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
