#pragma once
// The typed reading of YAML nodes shared by io's file formats (private to pathdeform_io):
// every rejection is a ScenarioError "field: reason" naming the field by its full path, with
// one rendering of a node ("(got ...)") and one number formatting.

#include <yaml-cpp/yaml.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "pathdeform/io/scenario.hpp"

namespace pathdeform::io::yaml {

[[noreturn]] void fail(const std::string& field, const std::string& reason);

std::string child(const std::string& path, const std::string& key);

std::string index(const std::string& path, std::size_t i);

/// Text for a one-line message: control characters become spaces, long text is cut.
std::string oneLine(std::string text);

/// Short, one-line rendering of a node for "(got ...)".
std::string describe(const YAML::Node& node);

/// A message from another layer as one line (a MapError names its file: keep it whole).
std::string oneLineMessage(std::string text);

std::string formatNumber(double value);

/// yaml-cpp tags quoted scalars "!" and plain ones "?".
bool isPlainScalar(const YAML::Node& node);

double toNumber(const YAML::Node& node, const std::string& field);

int toInt(const YAML::Node& node, const std::string& field);

double toPositive(const YAML::Node& node, const std::string& field);

/// A bound as written in messages and docs: 1e-4, 0.5, 1e6.
std::string boundText(double value);

/// A range [lo, hi] (closed) of a number that is not a setting (a coordinate, a robot length),
/// with its unit for messages ("m", "rad", "" for none). Every number has one: it keeps the
/// arithmetic that uses it finite. The settings' ranges are in their tables.
struct Bounds {
  double lo, hi;
  const char* unit;
};

/// "must be in [lo, hi] unit (got ...)".
[[noreturn]] void failRange(const std::string& field, const Bounds& range, const std::string& got);
double checkRange(double value, const YAML::Node& node, const std::string& field,
                  const Bounds& range);
/// A positive number within range ("must be positive" for a value <= 0).
double toPositiveIn(const YAML::Node& node, const std::string& field, const Bounds& range);

/// A positive number at most hi ("must be positive" for a value <= 0): for the settings
/// whose lower bound is another guard's (a step: the sample count; a planned step: its floor).
double toPositiveAtMost(const YAML::Node& node, const std::string& field, double hi,
                        const char* unit);

/// An angle bound in the open interval (0, upper), and at least 1e-3 rad: below that the
/// turning radius it implies (wheelbase / tan) is no longer a number a planner can use.
double toOpenInterval(const YAML::Node& node, const std::string& field, double upper,
                      const std::string& upper_text);

bool toBool(const YAML::Node& node, const std::string& field);

std::string toString(const YAML::Node& node, const std::string& field);

std::vector<double> toNumbers(const YAML::Node& node, const std::string& field, std::size_t count,
                              const std::string& note);

Vec toVec(const YAML::Node& node, const std::string& field, int count, const std::string& note);

/// A point [x, y] with |x|, |y| <= limit [m].
Vec2 toPoint(const YAML::Node& node, const std::string& field, double limit);

// --- YAML files -------------------------------------------------------------------------------

/// The bytes of the regular file `file`, at most max_bytes. A FIFO, a directory or a device
/// is refused without blocking: ScenarioError "<field>: cannot read file (a FIFO; <kind> is a
/// regular file)", "<field>: cannot read file (<errno text>)", "<field>: file too large ...".
std::string readFile(const std::string& file, std::size_t max_bytes, const std::string& field,
                     const std::string& kind);

/// The one document of a YAML text, or a null node when it holds none. ScenarioError
/// "<field>: YAML syntax error at line L, column C: ...", "<field>: expected one YAML document
/// (got N)"; with `utf8`, also "<field>: not valid UTF-8 at line L, column C (byte B); <kind>
/// is UTF-8 text".
YAML::Node loadDocument(const std::string& text, const std::string& field, bool utf8,
                        const std::string& kind);

/// The text with every byte of an invalid UTF-8 sequence replaced by '?', for messages.
std::string printable(const std::string& text);

/// A mapping's entries after checking that every key is known and given once.
class Fields {
 public:
  Fields(const YAML::Node& node, std::string path, const std::vector<std::string>& allowed)
      : path_(std::move(path)) {
    if (!node.IsMap()) fail(path_, "expected a mapping (got " + describe(node) + ")");
    for (const auto& entry : node) {
      if (!entry.first.IsScalar())
        fail(path_, "keys must be strings (got " + describe(entry.first) + ")");
      const std::string key = entry.first.Scalar();
      const std::string field = child(path_, oneLine(key));
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        fail(field, "unknown key");
      if (!entries_.emplace(key, entry.second).second) fail(field, "duplicate key");
    }
  }

  std::optional<YAML::Node> get(const std::string& key) const {
    auto it = entries_.find(key);
    if (it == entries_.end()) return std::nullopt;
    return it->second;
  }
  YAML::Node require(const std::string& key) const {
    auto node = get(key);
    if (!node) fail(child(path_, key), "missing required key");
    return *node;
  }
  bool has(const std::string& key) const { return entries_.count(key) != 0; }
  std::string field(const std::string& key) const { return child(path_, key); }

 private:
  std::string path_;
  std::map<std::string, YAML::Node> entries_;
};

template <class Fn>
void forEach(const YAML::Node& node, const std::string& field, Fn&& fn) {
  if (!node.IsSequence()) fail(field, "expected a sequence (got " + describe(node) + ")");
  std::size_t i = 0;  // iterators: yaml-cpp's node[i] is not constant-time
  for (const auto& element : node) {
    fn(element, index(field, i), i);
    ++i;
  }
}


}  // namespace pathdeform::io::yaml
