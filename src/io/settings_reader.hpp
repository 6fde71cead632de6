#pragma once
// Settings sections read from their tables (settings_schema.hpp) with the typed YAML reader
// (private to pathdeform_io): every key a table declares is read, range-checked and
// reported with the messages of docs/scenario.md, in one place for every section.

#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "pathdeform/io/settings_schema.hpp"
#include "yaml_reader.hpp"

namespace pathdeform::io::yaml {

/// A setting's unit in messages: none for lengths along the path (their unit is the inputs').
inline std::string messageUnit(const Setting& setting) {
  const std::string_view unit = setting.unit;
  return unit.empty() || unit == kUnitsOfS ? std::string() : " " + std::string(unit);
}

/// A number against the range its table declares, with the messages of docs/scenario.md.
inline void checkSetting(double value, const YAML::Node& node, const std::string& field,
                  const Setting& setting, bool integer) {
  const Range& range = setting.range;
  const std::string got = " (got " + node.Scalar() + ")", unit = messageUnit(setting);
  auto bound = [integer](double b) {
    return integer ? std::to_string(static_cast<long long>(b)) : boundText(b);
  };
  if (!range.validated) {
    if (range.sign == Sign::Positive && !(value > 0.0)) fail(field, "must be positive" + got);
    if (range.sign == Sign::NonNegative && !(value >= 0.0))
      fail(field, "must be non-negative" + got);
    if (range.sign == Sign::AtLeast && !(value >= range.lo))
      fail(field, "must be at least " + bound(range.lo) + unit + got);
  }
  if (range.hi_limit && value > range.hi) fail(field, "at most " + bound(range.hi) + unit + got);
  if (range.validated || (value >= range.lo && value <= range.hi)) return;
  if (integer)
    fail(field, "must be an integer in [" + bound(range.lo) + ", " + bound(range.hi) + "]" + got);
  if (std::isinf(range.lo)) fail(field, "must be at most " + bound(range.hi) + unit + got);
  fail(field, "must be in [" + bound(range.lo) + ", " + bound(range.hi) + "]" + unit + got);
}

/// One of an enum's values by name: "unknown direction "x" (expected optimal or simple)".
template <class E>
E toChoice(const YAML::Node& node, const std::string& field, const Setting& setting) {
  const std::string text = toString(node, field);
  const std::vector<E> values = choices(E{});
  std::string expected;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (text == to_string(values[i])) return values[i];
    expected += (i == 0 ? "" : i + 1 == values.size() ? " or " : ", ") + to_string(values[i]);
  }
  fail(field, "unknown " + std::string(setting.noun ? setting.noun : setting.key) + " " +
                  describe(node) + " (expected " + expected + ")");
}

template <class S>
void readField(const YAML::Node& node, const std::string& field, const Field<S>& setting,
               S& settings) {
  std::visit(
      [&](auto member) {
        if constexpr (!std::is_same_v<decltype(member), std::monostate>) {
          using T = std::remove_reference_t<decltype(settings.*member)>;
          if constexpr (std::is_same_v<T, double>) {
            if (setting.range.null_none && node.IsNull()) {  // none, as in the JSON files
              settings.*member = std::numeric_limits<double>::infinity();
              return;
            }
            const double value = toNumber(node, field);
            checkSetting(value, node, field, setting, false);
            settings.*member = value;
          } else if constexpr (std::is_same_v<T, bool>) {
            settings.*member = toBool(node, field);
          } else if constexpr (std::is_enum_v<T>) {
            settings.*member = toChoice<T>(node, field, setting);
          } else {  // int, unsigned
            const int value = toInt(node, field);
            checkSetting(value, node, field, setting, true);
            settings.*member = static_cast<T>(value);
          }
        }
      },
      setting.member);
}

/// Reads a settings section from its table, in the table's order; the keys the table leaves
/// to its section (by_hand, or without a member) go to by_hand(setting, value, field).
/// Returns the section's entries, for the checks between keys.
template <class S, class ByHand = std::nullptr_t>
Fields readSettings(const YAML::Node& node, S& settings, ByHand by_hand = nullptr,
                    const std::string& path = {}) {
  const Section<S>& section = schema<S>();
  std::vector<std::string> keys;
  for (const Field<S>& field : section.fields) keys.push_back(field.key);
  Fields fields(node, path.empty() ? std::string(section.path) : path, keys);
  for (const Field<S>& field : section.fields) {
    const auto value = fields.get(field.key);
    if (!value) continue;
    if (!field.by_hand && !std::holds_alternative<std::monostate>(field.member))
      readField(*value, fields.field(field.key), field, settings);
    else if constexpr (!std::is_same_v<ByHand, std::nullptr_t>)
      by_hand(field, *value, fields.field(field.key));
  }
  return fields;
}

}  // namespace pathdeform::io::yaml
