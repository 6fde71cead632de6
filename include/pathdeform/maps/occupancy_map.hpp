#pragma once
/// ROS map_server occupancy maps: a YAML file with its PGM or PNG image.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "pathdeform/types.hpp"

namespace pathdeform::maps {

/// A rejected map. what() is one line naming the file or field and the reason, e.g.
/// "maps/depot.yaml: resolution: must be a positive number (got 0)".
class MapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Cell : std::uint8_t { Free, Occupied, Unknown };

/// An occupancy grid in the map_server convention. Cell (col, row) has row 0 at the BOTTOM
/// of the map (the image's last row), as in a ROS OccupancyGrid; its lower-left corner is at
/// origin + R(yaw) (col res, row res) in the world frame.
class OccupancyMap {
 public:
  OccupancyMap() = default;
  OccupancyMap(int width, int height, double resolution, Pose2 origin, std::vector<Cell> cells,
               std::vector<std::int8_t> occupancy);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }  ///< [m / cell]
  const Pose2& origin() const { return origin_; }    ///< pose of cell (0, 0)'s corner [m, rad]

  /// Unknown outside the grid.
  Cell at(int col, int row) const;
  /// Occupancy as map_server publishes it: 0..100, or -1 for unknown.
  std::int8_t occupancy(int col, int row) const;
  /// World position of a cell's centre [m].
  Vec2 cellCentre(int col, int row) const;
  /// The cell containing a world point; false when outside the grid.
  bool cellOf(const Vec2& p_W, int& col, int& row) const;
  /// Cell class at a world point (Unknown outside the grid).
  Cell atWorld(const Vec2& p_W) const;
  /// True when the point is in a free cell (unknown counts as occupied when asked).
  bool isFree(const Vec2& p_W) const { return atWorld(p_W) == Cell::Free; }

  /// Obstacle points for the potential: the centres of the blocking cells (occupied, and
  /// unknown when unknown_is_occupied) that touch a free cell (4-neighbourhood). A building
  /// gives its walls' outlines, not their interiors.
  std::vector<Vec2> boundaryPoints(bool unknown_is_occupied = true) const;

  /// World-frame bounding box of the grid: (min x, min y, max x, max y) [m].
  Eigen::Vector4d bounds() const;

 private:
  int width_ = 0, height_ = 0;
  double resolution_ = 0.0;
  Pose2 origin_;
  std::vector<Cell> cells_;             // row-major, row 0 at the bottom
  std::vector<std::int8_t> occupancy_;  // idem
};

/// How the pixels of a map image become cells: the map YAML's mode, negate and thresholds,
/// as map_server / nav2_map_server read them.
struct PixelRule {
  enum class Mode { Trinary, Scale, Raw };
  Mode mode = Mode::Trinary;
  bool negate = false;
  double occupied = 0.65;  ///< occupied_thresh, on p in [0, 1]
  double free = 0.196;     ///< free_thresh, on p in [0, 1], below occupied
};

/// Reads a map image, PGM (P2/P5, 8 or 16 bit) or PNG (grey, grey+alpha, RGB, RGBA, palette;
/// colour is averaged as map_server does), into a grid of `resolution` [m / cell] whose cell
/// (0, 0) corner is at `origin`. Throws MapError "<source>: image: <image_file>: <reason>";
/// `source` is the map's YAML file. Most callers want io::loadMap (io/map_file.hpp), which
/// reads the YAML sidecar first.
OccupancyMap readMapImage(const std::string& image_file, double resolution, const Pose2& origin,
                          const PixelRule& rule, const std::string& source);

}  // namespace pathdeform::maps
