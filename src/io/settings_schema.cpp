// The settings tables (settings_schema.hpp): one declaration per key of the scenario file's
// settings sections, and what is generated from them here (JSON blocks, docs, docstrings).

#include "pathdeform/io/settings_schema.hpp"

#include "pathdeform/models.hpp"

#include <charconv>
#include <climits>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace pathdeform::io {

namespace {

using planning::PlannerSettings;
using reactive::FollowerSettings;
using reactive::ReactiveSettings;
using sim::LaserSettings;
using sim::SimulationSettings;

constexpr double kMaxIterations = 1e6;  // history is kept per iteration
constexpr double kMaxSeed = INT_MAX;

}  // namespace

// --- the tables ------------------------------------------------------------------------------
// In the order the writer writes the keys (and the docs list them). Ranges: docs/scenario.md.

template <>
const Section<DeformationSettings>& schema<DeformationSettings>() {
  using S = DeformationSettings;
  static const Section<S> section{
      "deformation",
      {
          {{.key = "fourier_order",
            .range = {.lo = 1, .hi = 50, .hi_limit = true, .validated = true},
            .meaning = "q: the basis has p = k(2q+1) input perturbations (spec §3.2)",
            .effect = "q: p = k(2q+1) basis functions. Small q gives smooth, large-scale swerves; "
                      "larger q works better in clutter. The trailer needs q ≥ 2 to move sideways "
                      "(spec §3.3)."},
           &S::fourier_order},
          {{.key = "d0",
            .unit = "m",
            .range = {.lo = 1e-4, .hi = 100, .validated = true},
            .meaning =
                "potential: bounds the force at contact, (29) (1/d0² stays far from overflow)",
            .effect = "bounds the repulsive force at contact, 1/d0²"},
           &S::d0},
          {{.key = "d1",
            .unit = "m",
            .range = {.hi = 100, .sign = Sign::Positive, .validated = true},
            .meaning = "potential: range of influence, (29)",
            .valid_text = "(`d0`, 100]",
            .effect = "range of influence of a point; beyond it a point has no effect"},
           &S::d1},
          {{.key = "eta_max",
            .unit = "m, rad",
            .range = {.lo = 1e-9, .hi = 1, .validated = true},
            .meaning =
                "largest displacement |η|∞ Δτ of a configuration per iteration (beyond 1 the "
                "linearisation no longer holds)",
            .effect = "largest displacement of a configuration in one iteration"},
           &S::eta_max},
          {{.key = "alpha",
            .range = {.lo = 0, .hi = 1, .validated = true},
            .meaning = "nonholonomic-deviation correction gain (spec §6)",
            .effect = "gain of the nonholonomic correction, in [0, 1]; u⊥ shrinks by (1 − αΔτ) per "
                      "step"},
           &S::alpha},
          {{.key = "clearance",
            .unit = "m",
            .range = {.lo = 0, .sign = Sign::NonNegative, .validated = true},
            .meaning = "success needs every sample this far from every obstacle point",
            .valid_text = "[0, `d1`)",
            .effect = "success requires this distance from every body to every point (reduced to "
                      "an endpoint's own clearance if that is smaller)"},
           &S::clearance},
          {{.key = "admissibility_tolerance",
            .unit = "per unit of s",
            .range = {.lo = 1e-12, .hi = 1, .validated = true},
            .meaning =
                "success also needs the path admissible: max over cells of |u_⊥| (spec §2.2) "
                "at most this; typical deformed paths reach 1e-4 … 1e-3. Also the bound that "
                "`path.samples` must meet on input"},
           &S::admissibility_tolerance},
          {{.key = "max_iterations",
            .range = {.lo = 1, .hi = kMaxIterations, .hi_limit = true, .validated = true},
            .meaning = "iteration budget",
            .effect = "iteration budget (status `max_iterations`)"},
           &S::max_iterations},
          {{.key = "time_budget",
            .unit = "s",
            .range = {.lo = 1e-6, .hi = 1e6, .sign = Sign::Positive, .null_none = true},
            .meaning = "wall-clock budget; omit it or write `null` for none",
            .effect = "wall-clock budget (status `time_budget`)"},
           &S::time_budget},
          {{.key = "stall_iterations",
            .range = {.lo = 1, .hi = kMaxIterations, .hi_limit = true, .validated = true},
            .meaning = "stop as `stalled` after this many iterations without progress",
            .effect = "give up (status `stalled`) after this many iterations without fewer "
                      "colliding samples, a lower V_c or more clearance"},
           &S::stall_iterations},
          {{.key = "direction",
            .meaning = "direction formula: the paper's L²-normalised one (spec §5.3-5.4) or "
                       "projected steepest descent (spec §5.2)",
            .effect = "`optimal`: the paper's L²-normalised direction (§5.4); `simple`: projected "
                      "steepest descent (§5.2)"},
           &S::direction},
          {{.key = "inside",
            .meaning =
                "an obstacle point inside a body counts v(0) + |f(0)|·depth (our extension), "
                "or nothing (`zero`, the paper's convention; spec §11, §15.1)",
            .noun = "inside mode",
            .effect = "how a point inside a body counts: `penetration` [I] pushes it out through "
                      "the nearest edge; `zero` is the paper's convention (no force)"},
           &S::inside},
          {{.key = "decoupled_correction",
            .meaning = "give the nonholonomic correction its own step (spec §7.3)",
            .effect = "[I] give the nonholonomic correction its own step (spec §7.3); false is the "
                      "paper's single step"},
           &S::decoupled_correction},
          {{.key = "tangential_gradient",
            .meaning = "[I] `remove` projects the component of ∇U along the path out, so moving "
                       "samples along the path (re-parameterisation, spec §15.1) earns nothing; "
                       "`keep` is the paper",
            .noun = "mode",
            .effect = "[I] project the part of ∇U along the path out, so that moving samples along "
                      "the path (re-parameterisation, spec §15.1) earns nothing and the path bends "
                      "instead; `keep` is the paper"},
           &S::tangential_gradient},
          {{.key = "prevent_new_cusps",
            .meaning = "[I] no iteration adds a cusp (a change of the robot frame's direction of "
                       "travel) to the path it deforms: a barrier on each cell's motion along the "
                       "heading, still cells (turns on the spot) kept still, a step that would "
                       "still add one halved, then refused (`stalled`); false is the paper, whose "
                       "direction leaves short reversals next to the fixed interval ends",
            .effect = "[I] never add a cusp (a reversal of the robot's direction of travel) to "
                      "the path; false is the paper, whose direction backs the robot up next to "
                      "the fixed ends of an interval"},
           &S::prevent_new_cusps},
          {{.key = "rank_tolerance",
            .range = {.lo = 0, .hi = 1, .hi_open = true, .validated = true},
            .meaning = "smallest accepted σ_min(LP)/σ_max(LP) (spec §5.5)",
            .effect = "smallest σ_min(LP)/σ_max(LP) accepted (status `rank_deficient`)"},
           &S::rank_tolerance},
          {{.key = "bound_d0",
            .unit = "rad",
            .range = {.lo = 1e-6, .hi = 10, .validated = true},
            .meaning = "coordinate-bound potential (hitch angle, steering): d_0",
            .effect = "d_0 of the potential that keeps the car's steering angle and the trailer's "
                      "hitch angle within their bounds"},
           &S::bound_d0},
          {{.key = "bound_d1",
            .unit = "rad",
            .range = {.hi = 10, .sign = Sign::Positive, .validated = true},
            .meaning = "coordinate-bound potential: range",
            .valid_text = "(`bound_d0`, 10]",
            .effect = "range of that potential"},
           &S::bound_d1},
      }};
  return section;
}

template <>
const Section<PlannerSettings>& schema<PlannerSettings>() {
  using S = PlannerSettings;
  static const Section<S> section{
      "path.planner",
      {
          {{.key = "time_limit",
            .unit = "s",
            .range = {.hi = 3600, .sign = Sign::Positive, .hi_limit = true},
            .meaning = "wall-clock budget of the planner (status `no_path` when exceeded)"},
           &S::time_limit},
          {{.key = "iterations",
            .range = {.lo = 0, .hi = 1e9, .zero_off = true},
            .meaning = "[I] work budget: the searches (RRT, RRTConnect) stop after this many "
                       "iterations over all attempts (each attempt counts 500 more for its "
                       "checks), or at `time_limit`, whichever comes first; the same settings "
                       "then give the same path on any machine, loaded or not, whenever the "
                       "time limit does not bind"},
           &S::iterations},
          {{.key = "turning_radius",
            .unit = "m",
            .range = {.lo = 0, .sign = Sign::NonNegative},
            .meaning = "minimum turning radius of the reference point (Reeds-Shepp / Dubins); 0: "
                       "the unicycle turns on the spot (turn, drive, turn). "
                       "Below 1 cm only the motion checks multiply (their number grows as 1 / "
                       "radius); a path turning more than a full turn per `step` is not followed "
                       "by its samples; beyond 10⁶ radii across the world OMPL's Reeds-Shepp "
                       "arithmetic fails (it aborts from ~10⁹). The first two are refused on "
                       "reading, the last by the planner (`invalid_input`)",
            .default_text = "car: its own minimum, `wheelbase / tan(max_steering)` (0.742 for the "
                            "F1TENTH defaults); others: 0.8",
            .valid_text = "unicycle: 0, or ≥ max(0.01, `step` / 2π, world diagonal / 10⁶); "
                          "trailer: the same bound, not 0; car: ≥ its minimum",
            .by_hand = true},
           &S::turning_radius},
          {{.key = "reverse",
            .meaning = "Reeds-Shepp (forward and backward) or Dubins (forward only)"},
           &S::reverse},
          {{.key = "reverse_penalty",
            .range = {.lo = 1, .hi = 1000, .sign = Sign::AtLeast},
            .meaning = "reversing costs this many times its length: the planner returns the "
                       "cheapest path it finds (Nav2 Smac's reverse penalty)"},
           &S::reverse_penalty},
          {{.key = "clearance",
            .unit = "m",
            .range = {.lo = 0, .hi = 10, .sign = Sign::NonNegative},
            .meaning = "distance every body must keep from every known obstacle",
            .default_text = "`deformation.clearance`"},
           &S::clearance},
          {{.key = "step",
            .unit = kUnitsOfS,
            .range = {.hi = 1000, .sign = Sign::Positive},
            .meaning = "sampling step of the planned path",
            .default_text = "`path.step`",
            .valid_text = "[0.001, 1000], and at most the motion-per-cell bound above"},
           &S::step},
          {{.key = "seed",
            .range = {.lo = 0, .hi = kMaxSeed},
            .meaning = "random seed: the same seed gives the same path"},
           &S::seed},
      }};
  return section;
}

template <>
const Section<SimulationSettings>& schema<SimulationSettings>() {
  using S = SimulationSettings;
  static const Section<S> section{
      "simulation",
      {
          {{.key = "dt",
            .unit = "s",
            .range = {.lo = 1e-4, .hi = 1, .sign = Sign::Positive},
            .meaning =
                "simulation step, and the controller's period; `trace.json` records every step",
            .valid_text = "[1e-4, 1], ≤ `timeout`"},
           &S::dt},
          {{.key = "timeout",
            .unit = "s",
            .range = {.lo = 1e-4, .hi = 1e6, .sign = Sign::Positive},
            .meaning = "the run ends as `timeout` after this (simulated time); at most 1,000,000 "
                       "steps (`timeout`/`dt`)"},
           &S::timeout},
          {{.key = "speed",
            .unit = "m/s",
            .range = {.lo = 1e-3, .hi = 100, .sign = Sign::Positive},
            .meaning = "nominal speed of the reference point"},
           &S::speed},
          {{.key = "seed",
            .range = {.lo = 0, .hi = kMaxSeed},
            .meaning = "seed of the sensor noise: the same seed gives the same trace"},
           &S::seed},
          {{.key = "goal_tolerance",
            .unit = "m",
            .range = {.lo = 1e-4, .hi = 100, .sign = Sign::Positive},
            .meaning = "position error accepted at the goal"},
           &S::goal_tolerance},
          {{.key = "blocked_timeout",
            .unit = "s",
            .range = {.lo = 1e-4, .hi = 1e6, .sign = Sign::Positive},
            .meaning = "stopped this long in front of an interval that stays in collision: "
                       "`stopped_blocked`"},
           &S::blocked_timeout},
          {{.key = "stop_margin",
            .unit = kUnitsOfS,
            .range = {.lo = 0, .hi = 1e4, .sign = Sign::NonNegative},
            .meaning = "the robot stops this far (in s) before a deformation interval still in "
                       "collision"},
           &S::stop_margin},
          {{.key = "slow_down",
            .unit = kUnitsOfS,
            .range = {.lo = 1e-4, .hi = 1e4, .sign = Sign::Positive},
            .meaning = "the reference slows down over this distance before such a stop"},
           &S::slow_down},
          {{.key = "safety_distance",
            .unit = "m",
            .range = {.lo = 0, .hi = 10, .sign = Sign::NonNegative, .zero_off = true},
            .meaning = "[I] collision monitor: the robot is held still when its next step, from "
                       "its estimate at the commanded inputs, would bring a footprint closer than "
                       "this to a point it knows (map points and remembered scan points) and "
                       "closer than it is now"},
           &S::safety_distance},
          {{.key = "max_tracking_error",
            .unit = "m",
            .range = {.lo = 0, .hi = 1e3, .sign = Sign::NonNegative, .zero_off = true},
            .meaning = "[I] the robot is held still when its estimated position is farther than "
                       "this from its reference: it has left its path"},
           &S::max_tracking_error},
          {{.key = "max_wall_time",
            .unit = "s",
            .range = {.lo = 1e-6, .hi = 1e6, .sign = Sign::Positive, .null_none = true},
            .meaning = "wall-clock budget of the whole closed loop, checked by "
                       "`pathdeform::sim::simulate` at every step (so a library user is protected "
                       "too): when exceeded the run ends as `timeout` with the message `wall-clock "
                       "budget simulation.max_wall_time = ... s exceeded at t = ... s (sim); the "
                       "robot holds still`, the robot stopped where it is. Only a run that hits it "
                       "depends on the clock. The command line's `--max-wall-time` is a second, "
                       "outer guard"},
           &S::max_wall_time},
      }};
  return section;
}

template <>
const Section<ReactiveSettings>& schema<ReactiveSettings>() {
  using S = ReactiveSettings;
  static const Section<S> section{
      "reactive",
      {
          {{.key = "half_width",
            .unit = kUnitsOfS,
            .range = {.lo = 1e-3, .hi = 1e4, .sign = Sign::Positive},
            .meaning =
                "half the length of the deformation interval, centred on the first collision"},
           &S::half_width},
          {{.key = "stop_distance",
            .unit = kUnitsOfS,
            .range = {.lo = 0, .hi = 1e4, .sign = Sign::NonNegative},
            .meaning = "the interval starts at least this far ahead of the robot"},
           &S::stop_distance},
          {{.key = "min_length",
            .unit = kUnitsOfS,
            .range = {.lo = 1e-3, .hi = 1e4, .sign = Sign::Positive},
            .meaning = "a shorter interval is widened backward"},
           &S::min_length},
          {{.key = "iterations_per_cycle",
            .range = {.lo = 1, .hi = kMaxIterations},
            .meaning = "deformation iterations per perception cycle"},
           &S::iterations_per_cycle},
          {{.key = "cycle_budget",
            .unit = "s",
            .range = {.lo = 1e-6, .hi = 1e3, .sign = Sign::Positive, .null_none = true},
            .meaning = "[I] wall-clock budget of one control cycle: the deformation stops "
                       "before an iteration that would end past it (the deformation's status "
                       "`time_budget`); omit it or write `null` for none, so that a simulation "
                       "gives the same result on any machine. A robot sets it below its period"},
           &S::cycle_budget},
          {{.key = "memory",
            .unit = "s",
            .range = {.lo = 0, .hi = 1e6, .sign = Sign::NonNegative},
            .meaning = "scan points, and the free space the beams observed, older than this are "
                       "forgotten (a robot that waited before a blocked passage still knows the "
                       "space it came through, which it may back into)"},
           &S::memory},
          {{.key = "point_spacing",
            .unit = "m",
            .range = {.lo = 1e-3, .hi = 10, .sign = Sign::Positive},
            .meaning = "a scan point in the grid cell (of this size) of a kept or known point is "
                       "merged into it"},
           &S::point_spacing},
          {{.key = "headroom",
            .unit = "m",
            .range = {.lo = 0, .hi = 10, .sign = Sign::NonNegative},
            .meaning =
                "[I] an interval is deformed until it clears `deformation.clearance` + this "
                "(at most 0.9 `deformation.d1`), so that tracking errors keep the robot above "
                "the clearance"},
           &S::headroom},
          {{.key = "stall_cycles",
            .range = {.lo = 1, .hi = kMaxIterations},
            .meaning = "[I] cycles without fewer colliding samples before the interval is widened, "
                       "then (when it cannot grow) called blocked"},
           &S::stall_cycles},
          {{.key = "max_replans",
            .range = {.lo = 0, .hi = 1000},
            .meaning = "replans from where the robot stands, on what it knows, before it is "
                       "called blocked (0: none, the paper's behaviour)"},
           &S::max_replans},
          {{.key = "require_seen",
            .meaning = "[I] never blind: the robot moves only where every footprint it sweeps lies "
                       "in cells a sensor observed free within `memory` (or its own body "
                       "filled); false: the paper's robot, which trusts what it does not see"},
           &S::require_seen},
          {{.key = "seen_cell",
            .unit = "m",
            .range = {.lo = 0.01, .hi = 1, .sign = Sign::Positive},
            .meaning = "cell of the observed-space grid, ray-traced from every scan"},
           &S::seen_cell},
          {{.key = "seen_range",
            .unit = "m",
            .range = {.lo = 0.1, .hi = 50, .sign = Sign::Positive},
            .meaning = "beams mark space observed up to this far from the sensor"},
           &S::seen_range},
          {{.key = "seen_margin",
            .unit = "m",
            .range = {.lo = 0, .hi = 1, .sign = Sign::NonNegative},
            .meaning = "[I] cells within this of a footprint must be observed too, unless a "
                       "known or remembered obstacle point lies within twice this of them (a "
                       "beam passing beside an obstacle marks cells it partly fills); 0: the "
                       "footprint's cells alone"},
           &S::seen_margin},
          {{.key = "start_margin",
            .unit = "m",
            .range = {.lo = 0, .hi = 2, .sign = Sign::NonNegative},
            .meaning = "at the start, the space within this of the robot's bodies counts as "
                       "observed (whoever put the robot there saw it; a turn on the spot sweeps "
                       "a little of it)"},
           &S::start_margin},
          {{.key = "unseen_wait",
            .unit = "s",
            .range = {.lo = 0, .hi = 1e4, .sign = Sign::NonNegative},
            .meaning = "waiting this long before space no sensor has observed starts a replan"},
           &S::unseen_wait},
          {{.key = "look_around",
            .meaning = "[I] a robot that can turn on the spot (the unicycle), having waited "
                       "unseen_wait before unobserved space, first turns on the spot to look "
                       "(by 2 pi minus its widest sensor's field of view, at most pi, and back) "
                       "where the turn sweeps only observed space, once per place; then it "
                       "replans"},
           &S::look_around},
      }};
  return section;
}

template <>
const Section<FollowerSettings>& schema<FollowerSettings>() {
  using S = FollowerSettings;
  constexpr Range kWeight{.lo = 1e-6, .hi = 1e6, .sign = Sign::Positive};
  static const Section<S> section{
      "follower",
      {
          {{.key = "horizon",
            .unit = "s",
            .range = {.lo = 1e-3, .hi = 1e3, .sign = Sign::Positive},
            .meaning = "LQR horizon"},
           &S::horizon},
          {{.key = "lqr_step",
            .unit = "s",
            .range = {.lo = 1e-4, .hi = 1e3, .sign = Sign::Positive},
            .meaning = "discretisation step of the horizon",
            .valid_text = "[1e-4, 1000], ≤ `horizon`, `horizon`/`lqr_step` ≤ 10⁵"},
           &S::lqr_step},
          {{.key = "position_weight", .unit = "1/m²", .range = kWeight, .meaning = "Q on x, y"},
           &S::position_weight},
          {{.key = "angle_weight",
            .unit = "1/rad²",
            .range = kWeight,
            .meaning = "Q on every angle coordinate"},
           &S::angle_weight},
          {{.key = "input_weight", .range = kWeight, .meaning = "R on the inputs"},
           &S::input_weight},
          {{.key = "turn_rate",
            .unit = "rad/s",
            .range = {.lo = 1e-3, .hi = 1e3, .sign = Sign::Positive},
            .meaning = "nominal rate of u_2 where the path turns on the spot"},
           &S::turn_rate},
          {{.key = "max_speed_factor",
            .range = {.lo = 1, .hi = 1e3, .sign = Sign::AtLeast},
            .meaning = "|u_1| ≤ factor × speed"},
           &S::max_speed_factor},
          {{.key = "max_rate",
            .unit = "rad/s",
            .range = {.lo = 1e-3, .hi = 1e3, .sign = Sign::Positive},
            .meaning = "|u_2| ≤ max_rate"},
           &S::max_rate},
      }};
  return section;
}

template <>
const Section<LaserSettings>& schema<LaserSettings>() {
  using S = LaserSettings;
  static const Section<S> section{
      "sensor",
      {
          // body and pose name the model's frames: the sensor's reader and writer do them.
          {{.key = "body",
            .meaning = "the body frame it is mounted on",
            .default_text = "`robot`",
            .valid_text = "`robot`, `trailer` (trailer model)"},
           {}},
          {{.key = "pose",
            .unit = "m, m, rad",
            .meaning = "its pose in that frame; `[-1.3, 0, 3.14159]` on the trailer looks backward "
                       "from its rear",
            .default_text = "[0, 0, 0]",
            .valid_text = "x, y in [-100, 100], yaw in [-1000, 1000]"},
           {}},
          // 2 pi written with a few decimals (6.28319) is a full turn: read by hand.
          {{.key = "fov",
            .unit = "rad",
            .range = {.hi = 2 * std::numbers::pi, .sign = Sign::Positive},
            .meaning = "field of view, centred on the mount's x axis",
            .default_text = "π",
            .valid_text = "(0, 2π]",
            .by_hand = true},
           &S::fov},
          {{.key = "beams",
            .range = {.lo = 1, .hi = 1e5},
            .meaning = "number of beams, spread evenly over `fov`"},
           &S::beams},
          {{.key = "range",
            .unit = "m",
            .range = {.lo = 1e-3, .hi = 1e3, .sign = Sign::Positive},
            .meaning = "maximum range; a beam that hits nothing gives no point"},
           &S::range},
          {{.key = "noise",
            .unit = "m",
            .range = {.lo = 0, .hi = 10, .sign = Sign::NonNegative},
            .meaning = "standard deviation of the range noise (seeded by `simulation.seed`)"},
           &S::noise},
          {{.key = "rate",
            .unit = "Hz",
            .range = {.lo = 1e-3, .hi = 1e3, .sign = Sign::Positive},
            .meaning = "scans per second; the reactive loop runs once per scan"},
           &S::rate},
      }};
  return section;
}

// --- JSON ------------------------------------------------------------------------------------

namespace {

nlohmann::json jsonValue(double value) {
  if (!std::isfinite(value)) return nullptr;  // JSON has no NaN or infinity
  return value;
}
nlohmann::json jsonValue(int value) { return value; }
nlohmann::json jsonValue(unsigned value) { return value; }
nlohmann::json jsonValue(bool value) { return value; }
template <class E>  // an enum
nlohmann::json jsonValue(E value) {
  static_assert(std::is_enum_v<E>);
  return to_string(value);
}

}  // namespace

template <class S>
nlohmann::json settingsJson(const S& settings) {
  nlohmann::json out = nlohmann::json::object();
  forEachMember<S>(
      [&](const Field<S>& field, auto member) { out[field.key] = jsonValue(settings.*member); });
  return out;
}

// --- docs ------------------------------------------------------------------------------------

namespace {

/// A number as the docs' tables write it: 1e-4, 0.001, 1000, 10⁶, 2³¹−1.
std::string docsNumber(double value) {
  if (value == INT_MAX) return "2³¹−1";
  const double exponent = std::log10(std::abs(value));
  if (std::abs(value) >= 1e4 && exponent == std::round(exponent)) {
    static const char* const kSuperscript[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
    std::string digits = std::to_string(static_cast<int>(exponent)), out = "10";
    for (const char d : digits) out += kSuperscript[d - '0'];
    return (value < 0 ? "-" : "") + out;
  }
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  std::string text(buffer, end);
  if (const auto e = text.find("e-0"); e != std::string::npos) text.erase(e + 2, 1);  // 1e-4
  return text;
}

/// A default: integral doubles keep a decimal ("120.0"), as the struct declares them.
std::string defaultNumber(double value) {
  if (std::isinf(value)) return "unlimited";
  std::string text = docsNumber(value);
  if (text.find_first_not_of("-0123456789") == std::string::npos) text += ".0";
  return text;
}

std::string defaultText(double value) { return defaultNumber(value); }
std::string defaultText(int value) { return std::to_string(value); }
std::string defaultText(unsigned value) { return std::to_string(value); }
std::string defaultText(bool value) { return value ? "true" : "false"; }
template <class E>  // an enum
std::string defaultText(E value) {
  static_assert(std::is_enum_v<E>);
  return "`" + to_string(value) + "`";
}

std::string numberRange(const Range& r) {
  std::string text;
  if (std::isfinite(r.lo))
    text = "[" + docsNumber(r.lo);
  else if (r.sign == Sign::Positive)
    text = std::isfinite(r.hi) ? "(0" : "> 0";
  else if (r.sign == Sign::NonNegative)
    text = std::isfinite(r.hi) ? "[0" : "≥ 0";
  if (std::isfinite(r.hi))
    text += (text.empty() ? "≤ " : ", ") + docsNumber(r.hi) + (r.hi_open ? ")" : "]");
  else if (std::isfinite(r.lo))
    text = "≥ " + docsNumber(r.lo);
  if (r.zero_off) text += " (0: off)";
  if (r.null_none) text += ", or null for none";
  return text;
}

template <class T>
std::string validText(const Setting& setting, T) {
  if constexpr (std::is_same_v<T, bool>) {
    return "true, false";
  } else if constexpr (std::is_enum_v<T>) {
    std::string text;
    for (const T choice : choices(T{}))
      text += (text.empty() ? "`" : ", `") + to_string(choice) + "`";
    return text;
  } else if constexpr (std::is_integral_v<T>) {
    return "integer " + docsNumber(setting.range.lo) + " … " + docsNumber(setting.range.hi);
  } else {
    return numberRange(setting.range);
  }
}

/// A unit as the tables write it: lengths along the path in "s".
std::string tableUnit(const std::string& unit) { return unit == kUnitsOfS ? "s" : unit; }

template <class S>
SettingDoc document(const Field<S>& field) {
  static const S defaults{};
  SettingDoc doc{field.key,
                 field.unit,
                 "",
                 "",
                 "",
                 field.meaning,
                 field.effect ? field.effect : field.meaning};
  std::visit(
      [&](auto member) {
        if constexpr (!std::is_same_v<decltype(member), std::monostate>) {
          doc.struct_default = doc.default_value = defaultText(defaults.*member);
          doc.valid = validText(field, defaults.*member);
        }
      },
      field.member);
  if (field.default_text) doc.default_value = field.default_text;
  if (field.valid_text) doc.valid = field.valid_text;
  return doc;
}

/// A table cell: '|' would end it.
std::string cell(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

template <class S>
std::string table(bool tuning) {
  std::string out = tuning ? "| name | unit | default | effect |\n|---|---|---|---|\n"
                           : "| key | unit | default | valid | meaning |\n|---|---|---|---|---|\n";
  for (const SettingDoc& doc : documentation<S>()) {
    if (tuning)
      out += "| `" + doc.key + "` | " + (doc.unit.empty() ? "–" : cell(tableUnit(doc.unit))) +
             " | " + cell(doc.default_value) + " | " + cell(doc.effect) + " |\n";
    else
      out += "| `" + doc.key + "` | " + cell(tableUnit(doc.unit)) + " | " +
             cell(doc.default_value) + " | " + cell(doc.valid) + " | " + cell(doc.meaning) + " |\n";
  }
  return out;
}

}  // namespace

template <class S>
std::vector<SettingDoc> documentation() {
  std::vector<SettingDoc> docs;
  for (const Field<S>& field : schema<S>().fields) docs.push_back(document(field));
  return docs;
}

std::string docstring(const SettingDoc& doc) {
  std::string text = doc.meaning;
  if (!doc.unit.empty()) text += " [" + doc.unit + "]";
  text += "; default " + (doc.struct_default.empty() ? doc.default_value : doc.struct_default);
  if (!doc.struct_default.empty() && doc.default_value != doc.struct_default)
    text += " (in a scenario file: " + doc.default_value + ")";
  if (!doc.valid.empty()) text += "; valid " + doc.valid;
  return text;
}

/// The `robot` table: the model key, every registered model's parameters, bodies.
std::string robotTable() {
  const auto cell = [](std::string text) {  // a table cell: | escaped
    std::string out;
    for (const char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
  };
  const auto num = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.5g", v);
    return std::string(text);
  };
  std::string models;
  for (const ModelDescription& d : builtInModels())
    models += (models.empty() ? "" : ", ") + ("`" + d.name + "` (" + d.summary + ")");
  std::string out =
      "| key | unit | default | models | meaning |\n|---|---|---|---|---|\n"
      "| `model` | | required | | " + cell(models) + ". All have k = 2 inputs. |\n";
  for (const ModelDescription& d : builtInModels())
    for (const ModelParameter& p : d.parameters) {
      const std::string max = p.max_text == "pi" ? "π" : p.max_text == "pi/2" ? "π/2" : num(p.max);
      const std::string range = p.kind == ModelParameter::Kind::Length
                                    ? "in [" + num(p.min) + ", " + max + "]"
                                    : "in [" + num(p.min) + ", " + max + ")";
      out += "| `" + p.key + "` | " + p.unit + " | " + num(p.default_value) + " | " + d.name +
             " | " + cell(p.meaning) + ", " + range + " |\n";
    }
  out += "| `trailers` | m, rad | none | unicycle, car | the trailers it tows, in order: list of "
         "`{hitch, length, max_angle}` (below), at most " +
         std::to_string(Articulated::kMaxTrailers) + " |\n";
  out += "| `bodies` | m | see below | all | list of `{frame, polygon}` |\n";
  return out;
}

std::string markdownTable(const std::string& section, bool tuning) {
  if (section == "robot") return robotTable();
  if (section == schema<DeformationSettings>().path) return table<DeformationSettings>(tuning);
  if (section == schema<PlannerSettings>().path) return table<PlannerSettings>(tuning);
  if (section == schema<SimulationSettings>().path) return table<SimulationSettings>(tuning);
  if (section == schema<ReactiveSettings>().path) return table<ReactiveSettings>(tuning);
  if (section == schema<FollowerSettings>().path) return table<FollowerSettings>(tuning);
  if (section == schema<LaserSettings>().path) return table<LaserSettings>(tuning);
  throw std::invalid_argument("no settings section \"" + section + "\"");
}

std::string updateSettingsTables(const std::string& markdown) {
  static const std::string kBegin = "<!-- settings: ", kEnd = "<!-- end settings -->";
  std::istringstream in(markdown);
  std::string out, line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    out += line + "\n";
    if (line.rfind(kBegin, 0) != 0) continue;
    const auto close = line.find(" -->");
    if (close == std::string::npos)
      throw std::invalid_argument("line " + std::to_string(line_number) + ": a marker ends in -->");
    std::string section = line.substr(kBegin.size(), close - kBegin.size());
    const bool tuning = section.ends_with(" tuning");
    if (tuning) section.resize(section.size() - std::string(" tuning").size());
    out += markdownTable(section, tuning);
    bool ended = false;
    while (!ended && std::getline(in, line)) {
      ++line_number;
      ended = line == kEnd;
    }
    if (!ended) throw std::invalid_argument("the table of " + section + " has no " + kEnd);
    out += kEnd + "\n";
  }
  if (!markdown.empty() && markdown.back() != '\n') out.pop_back();
  return out;
}

template nlohmann::json settingsJson(const DeformationSettings&);
template nlohmann::json settingsJson(const PlannerSettings&);
template nlohmann::json settingsJson(const SimulationSettings&);
template nlohmann::json settingsJson(const ReactiveSettings&);
template nlohmann::json settingsJson(const FollowerSettings&);
template nlohmann::json settingsJson(const LaserSettings&);
template std::vector<SettingDoc> documentation<DeformationSettings>();
template std::vector<SettingDoc> documentation<PlannerSettings>();
template std::vector<SettingDoc> documentation<SimulationSettings>();
template std::vector<SettingDoc> documentation<ReactiveSettings>();
template std::vector<SettingDoc> documentation<FollowerSettings>();
template std::vector<SettingDoc> documentation<LaserSettings>();

}  // namespace pathdeform::io
