#pragma once
/// `pathdeform bench`: timings of one deformation iteration across sizes, time to a
/// collision-free path on reference scenarios against OMPL replanning from scratch, the cost
/// of one control cycle (reactive::Controller::update) in closed-loop runs, and the machine's
/// measured peak. The schema of bench.json is in docs/performance.md.

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pathdeform::bench {

/// What to run.
struct BenchSettings {
  bool quick = false;          ///< fewer sizes and repeats: the whole run under a minute
  std::string examples_dir;    ///< where the example scenarios are; empty: the source tree's
  double sweep_seconds = 0.4;  ///< time spent timing one sweep point, at most [s]
  int sweep_repeats = 400;     ///< timed iterations per sweep point, at most
  int scenario_repeats = 9;    ///< deformation runs per scenario (median)
  int replan_repeats = 5;      ///< OMPL runs per scenario, seeds 1..replan_repeats
  unsigned seed = 20041201;    ///< obstacle points of the sweeps
};

/// The settings `--quick` uses.
BenchSettings quickSettings();

/// One point of a scaling sweep: one deformation iteration (Deformer::iterate).
struct SweepEntry {
  std::string model;   ///< unicycle | trailer | car
  std::string sweep;   ///< which size varies: "N", "q" or "M"
  int N = 0;           ///< path cells (N+1 samples)
  int q = 0;           ///< Fourier order
  int p = 0;           ///< basis size k (2q+1)
  int M = 0;           ///< obstacle points in the index
  long near = 0;       ///< point visits per iteration (potential and stop test), counted
  int repeats = 0;     ///< timed iterations
  double median_ms = 0.0, p99_ms = 0.0, min_ms = 0.0;  ///< per iteration [ms]
  double cpu_median_ms = 0.0;  ///< thread CPU time per iteration (leaves out waiting) [ms]
  double flops = 0.0;   ///< floating-point operations of one iteration, from the sizes
  double gflops = 0.0;  ///< flops / median [GFLOP/s]
  double fraction_of_peak = 0.0;  ///< gflops / measured peak
};

/// Time to a collision-free path on one reference scenario, for the deformation and for
/// OMPL replanning from scratch with the same obstacles known.
struct ScenarioEntry {
  std::string name;
  std::string model;
  std::string description;
  int samples = 0;     ///< of the initial path
  int points = 0;      ///< obstacle points known to both methods
  // Deformation (the reactive navigator from a standing robot, spec §13).
  double deform_median_ms = 0.0, deform_p99_ms = 0.0;
  double deform_cpu_median_ms = 0.0;  ///< thread CPU time [ms]
  int deform_runs = 0;
  int iterations = 0;  ///< deformation iterations in total
  int cycles = 0;      ///< navigator cycles until the whole path was clear
  bool deform_success = false;
  std::string deform_status;
  double deform_max_deviation = 0.0;  ///< Hausdorff distance to the initial path in (x, y) [m]
  double deform_min_clearance = 0.0;  ///< of the result [m]
  // Replanning.
  double replan_median_ms = 0.0;  ///< over the successful runs (all runs when none succeed)
  double replan_median_all_ms = 0.0;  ///< over every run, failures included
  double replan_cpu_median_ms = 0.0;  ///< thread CPU time, as replan_median_ms [ms]
  int replan_runs = 0;
  int replan_successes = 0;
  double replan_success_rate = 0.0;
  double replan_max_deviation = 0.0;  ///< median over successful runs [m]
  double replan_time_limit = 0.0;     ///< [s]
  double ratio = 0.0;    ///< deformation median / replanning median
  double speedup = 0.0;  ///< 1 / ratio
  double cpu_ratio = 0.0;  ///< the same ratio on thread CPU time
  // What the closed loop spends (only when measured).
  bool has_reactive = false;
  double reactive_compute_s = 0.0;  ///< deformation compute of a full simulation [s]
  double reactive_wall_s = 0.0;     ///< the whole simulation's wall time [s]
  double reactive_sim_s = 0.0;      ///< simulated time [s]
  std::string reactive_status;
};

/// What one call of reactive::Controller::update costs in a closed-loop run: the bench drives
/// the controller as sim::simulate does (same input, laser, localisation, RK4 robot) and times
/// every update with steady_clock; the laser, the robot's motion and the checks are not timed.
struct ControllerEntry {
  std::string scenario;
  std::string model;
  double period_s = 0.0;   ///< the control period (the scenario's simulation.dt) [s]
  double simulated_s = 0.0;
  std::string status;      ///< the last update's status (goal_reached, blocked, ...) or timeout
  int cycles = 0;          ///< update calls timed
  double median_ms = 0.0, p99_ms = 0.0, max_ms = 0.0;  ///< over every cycle [ms]
  /// Thread CPU time per update [ms]: unlike the wall time it leaves out the time the thread
  /// waited for a core, so a max far above cpu_max_ms is preemption, not work.
  double cpu_median_ms = 0.0, cpu_p99_ms = 0.0, cpu_max_ms = 0.0;
  int scan_cycles = 0;         ///< cycles with a scan (a perception cycle ran)
  double scan_cycles_median_ms = 0.0, scan_cycles_p99_ms = 0.0;
  double plain_cycles_median_ms = 0.0;  ///< cycles without a scan: the follower and the checks
  int deform_cycles = 0;  ///< cycles that ran deformation iterations
  double deform_cycles_median_ms = 0.0, deform_cycles_max_ms = 0.0;
  double max_share_of_period = 0.0;  ///< max_ms / period
  /// reactive.cycle_budget of the run [s]; infinity: none (null in bench.json).
  double cycle_budget_s = 0.0;
  int deadline_cycles = 0;  ///< cycles whose budget stopped the deformation
  /// Cycles that replanned (the replanner runs inside update while the robot holds still),
  /// and the slowest of them [ms].
  int replan_cycles = 0;
  double replan_max_ms = 0.0;
  /// Over the cycles that did not replan: the controller's own work [ms].
  double control_p99_ms = 0.0, control_max_ms = 0.0;
  /// Every update's wall time summed over the simulated (driven) time.
  double compute_share = 0.0;
};

/// The measured peak: a dense matrix product with Eigen on one core.
struct Peak {
  double gflops = 0.0;
  int size = 0;  ///< of the square matrices
  std::string kernel;
  std::string simd;  ///< Eigen's instruction sets in use
};

struct MachineInfo {
  std::string cpu;
  int hardware_threads = 0;
  std::string load_before, load_after;  ///< /proc/loadavg
  std::string compiler;
  std::string build_type;
};

/// A target from the issue, checked on the measured figures (informative, never enforced).
struct TargetCheck {
  std::string name;
  double value = 0.0;
  double limit = 0.0;
  std::string unit;
  bool met = false;
};

struct BenchReport {
  bool quick = false;
  MachineInfo machine;
  Peak peak;
  std::vector<SweepEntry> sweeps;
  std::vector<ScenarioEntry> scenarios;
  std::vector<ControllerEntry> controller;  ///< the cost of one control cycle
  std::vector<TargetCheck> targets;
  std::vector<std::string> notes;
  double total_seconds = 0.0;
};

/// Progress messages (one line each), for stderr.
using Progress = std::function<void(const std::string&)>;

/// Runs everything. Throws std::runtime_error when a reference scenario cannot be read.
BenchReport runBench(const BenchSettings& settings, const Progress& progress = {});

/// The report as bench.json (schema_version 1, docs/performance.md).
nlohmann::json benchJson(const BenchReport& report);
/// The report as text tables for stdout.
std::string benchTable(const BenchReport& report);
/// Writes the figures (bench_scaling, bench_scenarios as PNG and SVG) into dir; returns them.
std::vector<std::string> writeBenchFigures(const BenchReport& report, const std::string& dir);

/// Flops of one iteration from the sizes: n, k, N cells, p basis functions, `near` point
/// visits (docs/performance.md gives the count).
double iterationFlops(int n, int k, int N, int p, long near);

}  // namespace pathdeform::bench
