#pragma once
/// Every setting of the scenario file declared once, in the style of OMPL's declareParam: its
/// key, unit, valid range and meaning, and the struct member it sets (its default is that
/// member's value in a default-constructed struct). The scenario reader and its messages, the
/// writer, the JSON `settings` blocks, the Python bindings and their docstrings, and the
/// parameter tables of docs/scenario.md and the README all come from these tables.

#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "pathdeform/deformer.hpp"
#include "pathdeform/planning/planner.hpp"
#include "pathdeform/reactive/follower.hpp"
#include "pathdeform/reactive/navigator.hpp"
#include "pathdeform/sim/sensor.hpp"
#include "pathdeform/sim/simulation.hpp"

namespace pathdeform::io {

/// The unit of lengths along the path (its parameter s): written "s" in the docs' tables,
/// left out of the reader's messages.
inline constexpr const char* kUnitsOfS = "units of s";

/// What the reader says first of a value below the range.
enum class Sign {
  Any,          ///< nothing first: "must be in [lo, hi]"
  Positive,     ///< "must be positive" for a value <= 0
  NonNegative,  ///< "must be non-negative" for a value < 0
  AtLeast,      ///< "must be at least lo"
};

/// The valid values of a number setting: [lo, hi] (a missing bound is infinite).
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  Sign sign = Sign::Any;
  bool hi_open = false;    ///< [lo, hi): only for `validated` settings
  bool hi_limit = false;   ///< hi is a resource limit of the reader: "at most hi"
  bool null_none = false;  ///< null means none (infinity), and infinity is written as null
  bool zero_off = false;   ///< 0 turns it off
  /// The range is the core's DeformationSettings::validate(), which every caller meets (C++,
  /// Python, the reader): the reader checks the type and a hi_limit, then calls validate().
  bool validated = false;
};

/// What is said of a setting besides its member (one struct per key, see Field).
struct Setting {
  const char* key;                     ///< in the file, in JSON and in Python
  const char* unit = "";               ///< "" for none; kUnitsOfS for lengths along the path
  Range range{};                       ///< numbers only
  const char* meaning = "";            ///< one line (markdown: `code`)
  const char* noun = nullptr;          ///< enums: "unknown NOUN ..." (default: the key)
  /// The default as the docs write it, when the reader's is not the struct's (`path.step`)
  /// or reads better than its digits (π).
  const char* default_text = nullptr;
  /// The valid values as the docs write them, when the range says less than is checked (a
  /// bound that is another key, a slack).
  const char* valid_text = nullptr;
  const char* effect = nullptr;  ///< the README's tuning table, when it says more than meaning
  bool by_hand = false;          ///< its section's reader reads it (a check the table cannot say)
};

/// One setting of struct S. A std::monostate member is a key its section reads, writes and
/// binds by hand (sensor.body and sensor.pose, which need the model's frames).
template <class S>
struct Field : Setting {
  using Member = std::variant<std::monostate, double S::*, int S::*, unsigned S::*, bool S::*,
                              Direction S::*, InsideMode S::*, TangentialGradient S::*>;
  Member member{};
};

/// A section of the scenario file: its path ("deformation", "path.planner", ...) and fields.
template <class S>
struct Section {
  const char* path;
  std::vector<Field<S>> fields;
};

/// The table of each settings struct (src/io/settings_schema.cpp).
template <class S>
const Section<S>& schema();
template <>
const Section<DeformationSettings>& schema<DeformationSettings>();
template <>
const Section<planning::PlannerSettings>& schema<planning::PlannerSettings>();
template <>
const Section<sim::SimulationSettings>& schema<sim::SimulationSettings>();
template <>
const Section<reactive::ReactiveSettings>& schema<reactive::ReactiveSettings>();
template <>
const Section<reactive::FollowerSettings>& schema<reactive::FollowerSettings>();
template <>
const Section<sim::LaserSettings>& schema<sim::LaserSettings>();

/// The values of each enum setting, in the order the docs give them.
inline std::vector<Direction> choices(Direction) { return {Direction::Optimal, Direction::Simple}; }
inline std::vector<InsideMode> choices(InsideMode) {
  return {InsideMode::Penetration, InsideMode::Zero};
}
inline std::vector<TangentialGradient> choices(TangentialGradient) {
  return {TangentialGradient::Remove, TangentialGradient::Keep};
}

/// Calls fn(field, member) with the member pointer of every field that has one, in order.
template <class S, class Fn>
void forEachMember(Fn&& fn) {
  for (const Field<S>& field : schema<S>().fields)
    std::visit(
        [&](auto member) {
          if constexpr (!std::is_same_v<decltype(member), std::monostate>) fn(field, member);
        },
        field.member);
}

/// The JSON `settings` block of a struct: every field with a member under its key; numbers
/// that are not finite (an unlimited budget) as null, enums by name.
template <class S>
nlohmann::json settingsJson(const S& settings);

/// A setting as the docs' tables and the Python docstrings give it.
struct SettingDoc {
  std::string key;
  std::string unit;            ///< as declared (kUnitsOfS spelled out)
  std::string default_value;   ///< in a scenario file (the docs' column)
  std::string struct_default;  ///< of the default-constructed struct ("" without a member)
  std::string valid, meaning, effect;
};
/// Every setting of S, in the table's order.
template <class S>
std::vector<SettingDoc> documentation();
/// "meaning [unit]; default D; valid V" (D the struct's, and the file's when it differs): the
/// Python docstring.
std::string docstring(const SettingDoc& doc);

/// The markdown table of a section ("deformation", "path.planner", "simulation", "reactive",
/// "follower", "sensor"): key | unit | default | valid | meaning; with `tuning`, the README's
/// name | unit | default | effect. Throws std::invalid_argument for an unknown section.
std::string markdownTable(const std::string& section, bool tuning = false);
/// The text with every generated table replaced by its current version: the lines between
/// `<!-- settings: SECTION -->` (or `<!-- settings: SECTION tuning -->`) and
/// `<!-- end settings -->`. Throws std::invalid_argument for an unknown section or a marker
/// without its end.
std::string updateSettingsTables(const std::string& markdown);

}  // namespace pathdeform::io
