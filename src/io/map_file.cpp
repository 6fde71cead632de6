// The map_server YAML sidecar, read with io's typed YAML reader (yaml_reader.hpp): one
// rendering of a node, one number formatting, one error type (ScenarioError, turned into
// the map's MapError "<yaml>: <field>: <reason>" at the end). The image is maps'.

#include "pathdeform/io/map_file.hpp"

#include <cmath>
#include <filesystem>

#include "yaml_reader.hpp"

namespace pathdeform::io {

namespace {

namespace fs = std::filesystem;
using namespace yaml;

constexpr std::uintmax_t kMaxYamlBytes = 1u << 20;  // a map YAML is a dozen lines
// Ranges of the YAML's numbers (docs/scenario.md): a 20,000-cell side at 100 m per cell is
// 2,000 km, and 1e-4 m (0.1 mm) cells are finer than any sensor; the origin is where the
// scenario's coordinates may be (|x|, |y| <= 1e6 m).
constexpr Bounds kResolution{1e-4, 100.0, "m per cell"};
constexpr Bounds kOrigin{-1e6, 1e6, "m"};
constexpr Bounds kOriginYaw{-1e3, 1e3, "rad"};
constexpr Bounds kThreshold{0.0, 1.0, ""};

/// The YAML's number: map_server reads quoted numbers too, so the quotes are not an error here.
double number(const YAML::Node& node, const std::string& field) {
  if (node.IsScalar() && !isPlainScalar(node)) {
    YAML::Node plain(node.Scalar());  // the same text, as a plain scalar
    return toNumber(plain, field);
  }
  return toNumber(node, field);
}

double inRange(double value, const std::string& field, const Bounds& range) {
  if (!(value >= range.lo && value <= range.hi)) failRange(field, range, formatNumber(value));
  return value;
}

double numberIn(const YAML::Node& node, const std::string& field, const Bounds& range) {
  return inRange(number(node, field), field, range);
}

/// negate: map_server reads it as an int; nav2 also accepts a YAML boolean.
bool flag(const YAML::Node& node, const std::string& field) {
  if (node.IsScalar()) {
    const std::string& text = node.Scalar();
    if (text == "0") return false;
    if (text == "1") return true;
    bool value = false;
    if (YAML::convert<bool>::decode(node, value)) return value;
  }
  fail(field, "must be 0, 1, true or false (got " + describe(node) + ")");
}

YAML::Node require(const YAML::Node& root, const std::string& key) {
  const YAML::Node node = root[key];
  if (!node) fail(key, "missing (map_server requires it)");
  return node;
}

maps::OccupancyMap readMap(const std::string& yaml_file) {
  // Map files in the wild are not always UTF-8 (a comment in Latin-1): not required here.
  const YAML::Node root =
      loadDocument(readFile(yaml_file, kMaxYamlBytes, "file", "a map YAML"), "YAML", false,
                   "a map YAML");
  if (root.IsNull()) fail("image", "missing (the file is empty)");
  if (!root.IsMap()) fail("(top level)", "must be a mapping (got " + describe(root) + ")");

  // Keys we do not know are ignored: map files in the wild carry extra ones.
  const YAML::Node image_node = require(root, "image");
  if (!image_node.IsScalar() || image_node.Scalar().empty())
    fail("image", "must be a file name (got " + describe(image_node) + ")");
  fs::path image(image_node.Scalar());
  if (image.is_relative()) image = fs::path(yaml_file).parent_path() / image;

  const double resolution = number(require(root, "resolution"), "resolution");
  if (resolution <= 0.0) fail("resolution", "must be positive (got " + formatNumber(resolution) + ")");
  inRange(resolution, "resolution", kResolution);

  const YAML::Node origin_node = require(root, "origin");
  if (!origin_node.IsSequence())
    fail("origin", "must be [x, y, yaw] (got " + describe(origin_node) + ")");
  if (origin_node.size() < 2 || origin_node.size() > 3)
    fail("origin", "must be [x, y, yaw] (got " + std::to_string(origin_node.size()) + " numbers)");
  Pose2 origin;
  origin.origin.x() = numberIn(origin_node[0], "origin[0]", kOrigin);
  origin.origin.y() = numberIn(origin_node[1], "origin[1]", kOrigin);
  origin.heading = origin_node.size() == 3 ? numberIn(origin_node[2], "origin[2]", kOriginYaw) : 0.0;

  maps::PixelRule rule;
  rule.negate = flag(require(root, "negate"), "negate");
  rule.occupied = numberIn(require(root, "occupied_thresh"), "occupied_thresh", kThreshold);
  rule.free = numberIn(require(root, "free_thresh"), "free_thresh", kThreshold);
  if (!(rule.free < rule.occupied))
    fail("free_thresh", "must be below occupied_thresh (" + formatNumber(rule.occupied) +
                            "), got " + formatNumber(rule.free));
  if (const YAML::Node mode = root["mode"]) {
    const std::string name = mode.IsScalar() ? mode.Scalar() : "";
    if (name == "trinary")
      rule.mode = maps::PixelRule::Mode::Trinary;
    else if (name == "scale")
      rule.mode = maps::PixelRule::Mode::Scale;
    else if (name == "raw")
      rule.mode = maps::PixelRule::Mode::Raw;
    else
      fail("mode", "must be trinary, scale or raw (got " + describe(mode) + ")");
  }
  return maps::readMapImage(image.string(), resolution, origin, rule, yaml_file);
}

}  // namespace

maps::OccupancyMap loadMap(const std::string& yaml_file) {
  try {
    return readMap(yaml_file);
  } catch (const ScenarioError& e) {  // "field: reason" from the YAML reader
    throw maps::MapError(oneLineMessage(yaml_file + ": " + e.what()));
  } catch (const YAML::Exception& e) {  // conversions we did not foresee
    throw maps::MapError(oneLineMessage(yaml_file + ": YAML: " + e.msg));
  }
}

}  // namespace pathdeform::io
