#pragma once
/// Scenario files (YAML; JSON-style YAML too). The format is documented in docs/scenario.md.

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "pathdeform/deformer.hpp"
#include "pathdeform/geometry.hpp"
#include "pathdeform/model.hpp"
#include "pathdeform/path.hpp"

namespace pathdeform::io {

/// A rejected scenario. what() is one line, "field: reason", e.g.
/// "deformation.d0: must be a positive number (got -1)".
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A scenario after parsing and validation.
struct Scenario {
  std::string name;                             ///< file stem, or "demo"
  std::shared_ptr<const KinematicModel> model;  ///< unicycle | trailer | car
  std::vector<Body> bodies;
  Path initial_path;
  std::vector<Vec2> points;       ///< obstacles.points as given [m]
  std::vector<Polygon> polygons;  ///< obstacles.polygons as given [m]
  double polygon_spacing = 0.05;  ///< obstacles.spacing: boundary sampling [m]
  DeformationSettings settings;

  /// points plus the polygons' boundaries sampled every polygon_spacing.
  std::vector<Vec2> obstaclePoints() const;
};

/// Parses scenario text. source: a name for messages. Throws ScenarioError.
Scenario parseScenario(const std::string& text, const std::string& source = "scenario");
/// Reads and parses a scenario file. Throws ScenarioError (also for an unreadable file).
Scenario loadScenario(const std::string& file);

/// The embedded default scenario of `pathdeform demo` (YAML text).
const std::string& demoScenarioText();

}  // namespace pathdeform::io
