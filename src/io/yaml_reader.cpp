// The typed reading of YAML nodes shared by io's file formats (yaml_reader.hpp).

#include "yaml_reader.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string_view>

namespace pathdeform::io::yaml {

[[noreturn]] void fail(const std::string& field, const std::string& reason) {
  throw ScenarioError(field + ": " + reason);
}

std::string child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string index(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

/// Text for a one-line message: control characters become spaces, long text is cut.
std::string oneLine(std::string text) {
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  return text;
}

/// Short, one-line rendering of a node for "(got ...)".
std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Scalar:
      return "\"" + oneLine(node.Scalar()) + "\"";
    default:
      return "nothing";
  }
}

/// A message from another layer as one line (a MapError names its file: keep it whole).
std::string oneLineMessage(std::string text) {
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  return text;
}

std::string formatNumber(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

/// yaml-cpp tags quoted scalars "!" and plain ones "?".
bool isPlainScalar(const YAML::Node& node) { return node.IsScalar() && node.Tag() != "!"; }

double toNumber(const YAML::Node& node, const std::string& field) {
  if (!isPlainScalar(node)) {
    std::string hint;
    if (node.IsScalar()) {  // a quoted scalar: say so when the quotes are all that is wrong
      double ignored = 0.0;
      const std::string& text = node.Scalar();
      const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), ignored);
      if (ec == std::errc() && ptr == text.data() + text.size()) hint = "; remove the quotes";
    }
    fail(field, "expected a number (got " + describe(node) + ")" + hint);
  }
  const std::string& text = node.Scalar();
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == ".nan" || lower == ".inf" || lower == "+.inf" || lower == "-.inf")
    fail(field, "not a finite number (got " + text + ")");
  std::string_view view = text;
  if (!view.empty() && view.front() == '+') view.remove_prefix(1);
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(view.data(), view.data() + view.size(), value);
  if (ec == std::errc::invalid_argument || ptr != view.data() + view.size())
    fail(field, "expected a number (got " + describe(node) + ")");
  if (ec == std::errc::result_out_of_range) {
    // Overflow is an error; underflow (1e-400) is a tiny number.
    value = std::strtod(std::string(view).c_str(), nullptr);
  }
  if (!std::isfinite(value)) fail(field, "not a finite number (got " + text + ")");
  return value;
}

int toInt(const YAML::Node& node, const std::string& field) {
  const double value = toNumber(node, field);
  if (value != std::floor(value)) fail(field, "expected an integer (got " + node.Scalar() + ")");
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max())
    fail(field, "integer out of range (got " + node.Scalar() + ")");
  return static_cast<int>(value);
}

double toPositive(const YAML::Node& node, const std::string& field) {
  const double value = toNumber(node, field);
  if (!(value > 0.0)) fail(field, "must be positive (got " + node.Scalar() + ")");
  return value;
}

/// A bound as written in messages and docs: 1e-4, 0.5, 1e6.
std::string boundText(double value) {
  char buffer[32];
  if (value != 0.0 && (std::abs(value) < 1e-3 || std::abs(value) >= 1e5)) {
    std::snprintf(buffer, sizeof buffer, "%.5e", value);
    std::string text = buffer;  // 1.00000e-04 -> 1e-4, 1.00000e+06 -> 1e6
    const auto e = text.find('e');
    std::string mantissa = text.substr(0, e), exponent = text.substr(e + 1);
    mantissa.erase(mantissa.find_last_not_of('0') + 1);
    if (mantissa.back() == '.') mantissa.pop_back();
    const bool negative = exponent.front() == '-';
    exponent.erase(0, 1);
    exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
    return mantissa + "e" + (negative ? "-" : "") + exponent;
  }
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

[[noreturn]] void failRange(const std::string& field, const Bounds& range, const std::string& got) {
  fail(field, "must be in [" + boundText(range.lo) + ", " + boundText(range.hi) + "]" +
                  (*range.unit ? std::string(" ") + range.unit : std::string()) + " (got " +
                  got + ")");
}

double checkRange(double value, const YAML::Node& node, const std::string& field,
                  const Bounds& range) {
  if (!(value >= range.lo && value <= range.hi)) failRange(field, range, node.Scalar());
  return value;
}

/// A positive number within range ("must be positive" for a value <= 0).
double toPositiveIn(const YAML::Node& node, const std::string& field, const Bounds& range) {
  return checkRange(toPositive(node, field), node, field, range);
}

/// A positive number at most hi ("must be positive" for a value <= 0): for the settings
/// whose lower bound is another guard's (a step: the sample count; a planned step: its floor).
double toPositiveAtMost(const YAML::Node& node, const std::string& field, double hi,
                        const char* unit) {
  const double value = toPositive(node, field);
  if (!(value <= hi))
    fail(field, "must be at most " + boundText(hi) + (*unit ? std::string(" ") + unit : "") +
                    " (got " + node.Scalar() + ")");
  return value;
}

/// An angle bound in the open interval (0, upper), and at least 1e-3 rad: below that the
/// turning radius it implies (wheelbase / tan) is no longer a number a planner can use.
double toOpenInterval(const YAML::Node& node, const std::string& field, double upper,
                      const std::string& upper_text) {
  constexpr double kMinAngleBound = 1e-3;  // [rad]
  const double value = toNumber(node, field);
  if (!(value > 0.0 && value < upper))
    fail(field, "must be in (0, " + upper_text + ") (got " + node.Scalar() + ")");
  if (value < kMinAngleBound)
    fail(field, "must be at least " + boundText(kMinAngleBound) + " rad (got " + node.Scalar() +
                    ")");
  return value;
}

bool toBool(const YAML::Node& node, const std::string& field) {
  bool value = false;
  if (!isPlainScalar(node) || !YAML::convert<bool>::decode(node, value))
    fail(field, "expected true or false (got " + describe(node) + ")");
  return value;
}

std::string toString(const YAML::Node& node, const std::string& field) {
  if (!node.IsScalar()) fail(field, "expected a string (got " + describe(node) + ")");
  // Names end up in result files, figure titles and file names: no control characters
  // (U+0000..U+001F, U+007F), which the YAML writer cannot carry through (a NUL) or which
  // break a line of text.
  for (const char c : node.Scalar())
    if ((unsigned char)c < 0x20 || c == 0x7f) {
      char code[8];
      std::snprintf(code, sizeof code, "U+%04X", unsigned((unsigned char)c));
      fail(field, std::string("contains the control character ") + code +
                      "; a string here is printable text");
    }
  // The text was checked, but yaml-cpp decodes some byte sequences around a NUL into bytes
  // that are not UTF-8 (found by fuzz_scenario): check what it returns too.
  if (!isValidUtf8(node.Scalar(), nullptr))
    fail(field, "is not valid UTF-8 after decoding; a string here is printable text");
  return node.Scalar();
}

std::vector<double> toNumbers(const YAML::Node& node, const std::string& field, std::size_t count,
                              const std::string& note) {
  if (!node.IsSequence())
    fail(field, "expected a sequence of " + std::to_string(count) + " numbers" + note + " (got " +
                    describe(node) + ")");
  if (node.size() != count)
    fail(field, "expected " + std::to_string(count) + " numbers" + note + " (got " +
                    std::to_string(node.size()) + ")");
  std::vector<double> values(count);
  std::size_t i = 0;
  for (const auto& element : node) {
    values[i] = toNumber(element, index(field, i));
    ++i;
  }
  return values;
}

Vec toVec(const YAML::Node& node, const std::string& field, int count, const std::string& note) {
  const auto values = toNumbers(node, field, static_cast<std::size_t>(count), note);
  return Eigen::Map<const Vec>(values.data(), count);
}

/// A point [x, y] with |x|, |y| <= limit [m].
Vec2 toPoint(const YAML::Node& node, const std::string& field, double limit) {
  const auto xy = toNumbers(node, field, 2, " [x, y]");
  const Bounds range{-limit, limit, "m"};
  for (std::size_t i = 0; i < 2; ++i)
    if (!(std::abs(xy[i]) <= limit)) failRange(index(field, i), range, formatNumber(xy[i]));
  return {xy[0], xy[1]};
}

}  // namespace pathdeform::io::yaml
