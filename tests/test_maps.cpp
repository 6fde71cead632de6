// ROS map_server maps: the four shared real maps load with hand-checked cells, the tiny
// fixtures (tests/data/maps, made by us) pin down every mode, negate and every image encoding,
// boundaryPoints matches a hand-made set and a brute-force oracle, and bad input is a one-line
// MapError naming the file and the field.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "pathdeform/io/map_file.hpp"
#include "pathdeform/maps/occupancy_map.hpp"

namespace pathdeform::maps {
namespace {

namespace fs = std::filesystem;
using io::loadMap;

const fs::path kSharedMaps = fs::path(PATHDEFORM_SHARED_DIR) / "data" / "maps";
const fs::path kFixtures = fs::path(__FILE__).parent_path() / "data" / "maps";

constexpr Cell F = Cell::Free, O = Cell::Occupied, U = Cell::Unknown;

/// The message of the MapError that loading `yaml` throws ("" when none is thrown).
std::string errorOf(const fs::path& yaml) {
  try {
    loadMap(yaml.string());
  } catch (const MapError& e) {
    return e.what();
  }
  return "";
}

/// A scratch directory of this test process (parallel runs do not share files).
fs::path scratch(const std::string& name) {
  fs::path dir =
      fs::path(::testing::TempDir()) / ("pathdeform_maps_" + std::to_string(::getpid())) / name;
  fs::create_directories(dir);
  return dir;
}

/// Writes a YAML file into the scratch directory and returns its path.
fs::path writeYaml(const std::string& name, const std::string& text) {
  fs::path file = scratch("yaml") / name;
  std::ofstream(file) << text;
  return file;
}

/// A YAML for a fixture image given by absolute path (so the YAML may live anywhere).
std::string yamlFor(const std::string& image, const std::string& mode = "trinary",
                    const std::string& negate = "0") {
  return "image: " + (kFixtures / image).string() +
         "\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\nnegate: " + negate +
         "\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: " + mode + "\n";
}

/// Cells listed top row first, as one reads the image; returned row 0 at the bottom.
std::vector<Cell> topDown(int width, const std::vector<Cell>& rows_top_first) {
  const std::ptrdiff_t w = width, height = std::ptrdiff_t(rows_top_first.size()) / w;
  std::vector<Cell> cells(rows_top_first.size());
  for (std::ptrdiff_t r = 0; r < height; ++r)
    std::copy_n(rows_top_first.begin() + (height - 1 - r) * w, w, cells.begin() + r * w);
  return cells;
}

void expectCells(const OccupancyMap& map, int width, const std::vector<Cell>& rows_top_first) {
  ASSERT_EQ(map.width(), width);
  ASSERT_EQ(map.width() * map.height(), int(rows_top_first.size()));
  const std::vector<Cell> cells = topDown(width, rows_top_first);
  for (int row = 0; row < map.height(); ++row)
    for (int col = 0; col < map.width(); ++col)
      EXPECT_EQ(map.at(col, row), cells[std::size_t(row * width + col)])
          << "cell (" << col << ", " << row << ")";
}

void expectOccupancy(const OccupancyMap& map, const std::vector<int>& rows_top_first) {
  for (int row = 0; row < map.height(); ++row)
    for (int col = 0; col < map.width(); ++col)
      EXPECT_EQ(map.occupancy(col, row),
                rows_top_first[std::size_t((map.height() - 1 - row) * map.width() + col)])
          << "cell (" << col << ", " << row << ")";
}

/// A pixel of a shared map, located by hand.
struct HandCell {
  int col, image_row;
  Vec2 p_W;  ///< its centre, computed by hand in the comment above the table [m]
  Cell expected;
  int occupancy;
};

/// The world point lands in the pixel's cell, with the pixel's class.
void expectHandCells(const OccupancyMap& map, const std::vector<HandCell>& cells) {
  for (const HandCell& c : cells) {
    SCOPED_TRACE("pixel (" + std::to_string(c.col) + ", " + std::to_string(c.image_row) + ")");
    const int row = map.height() - 1 - c.image_row;
    EXPECT_LT((map.cellCentre(c.col, row) - c.p_W).norm(), 1e-4);
    int col_back = -1, row_back = -1;
    ASSERT_TRUE(map.cellOf(c.p_W, col_back, row_back));
    EXPECT_EQ(col_back, c.col);
    EXPECT_EQ(row_back, row);
    EXPECT_EQ(map.atWorld(c.p_W), c.expected);
    EXPECT_EQ(map.isFree(c.p_W), c.expected == Cell::Free);
    EXPECT_EQ(map.occupancy(c.col, row), c.occupancy);
  }
}

// --- the shared real maps ----------------------------------------------------------------------

TEST(SharedMaps, WillowGarage) {
  const OccupancyMap map =
      loadMap((kSharedMaps / "willow_garage" / "willow-full-0.05.yaml").string());
  EXPECT_EQ(map.width(), 962);
  EXPECT_EQ(map.height(), 1088);
  EXPECT_DOUBLE_EQ(map.resolution(), 0.05);
  EXPECT_EQ(map.origin().origin, Vec2(0, 0));
  EXPECT_EQ(map.origin().heading, 0.0);
  // Pixels read from the PGM bytes; grid row = 1087 - image row; origin 0, no yaw, so the
  // centre is ((col + 0.5) * 0.05, (row + 0.5) * 0.05).
  //   (261, 241) = 255, p = 0 < 0.196 -> free;     row 846: (13.075, 42.325)
  //   (137, 129) = 204, p = 51/255 = 0.2 -> unknown (just above free_thresh 0.196);
  //                                                row 958: (6.875, 47.925)
  //   (346, 576) = 0,   p = 1 > 0.65 -> occupied;  row 511: (17.325, 25.575)
  expectHandCells(map, {{261, 241, {13.075, 42.325}, F, 0},
                        {137, 129, {6.875, 47.925}, U, -1},
                        {346, 576, {17.325, 25.575}, O, 100}});
  const Eigen::Vector4d box = map.bounds();
  EXPECT_NEAR((box - Eigen::Vector4d(0, 0, 48.1, 54.4)).norm(), 0.0, 1e-9);
  EXPECT_EQ(map.atWorld({-0.01, 1.0}), Cell::Unknown);  // outside the grid
  int col = 0, row = 0;
  EXPECT_FALSE(map.cellOf({48.1, 1.0}, col, row));  // the right edge is outside
}

TEST(SharedMaps, Nav2Depot) {
  const OccupancyMap map = loadMap((kSharedMaps / "nav2_depot" / "depot.yaml").string());
  EXPECT_EQ(map.width(), 604);
  EXPECT_EQ(map.height(), 307);
  EXPECT_DOUBLE_EQ(map.resolution(), 0.05);
  EXPECT_EQ(map.origin().origin, Vec2(0, 0));
  // The depot PGM holds 254, 205 and 0. free_thresh is 0.25 here, so even the grey 205
  // (p = 50/255 = 0.196) is free: the map has no unknown cell. Grid row = 306 - image row.
  //   (137, 291) = 254 -> free;  row 15:  (6.875, 0.775)
  //   (283, 55)  = 205 -> free;  row 251: (14.175, 12.575)
  //   (481, 183) = 0 -> occupied; row 123: (24.075, 6.175)
  expectHandCells(map, {{137, 291, {6.875, 0.775}, F, 0},
                        {283, 55, {14.175, 12.575}, F, 0},
                        {481, 183, {24.075, 6.175}, O, 100}});
  int unknown = 0;
  for (int r = 0; r < map.height(); ++r)
    for (int c = 0; c < map.width(); ++c) unknown += map.at(c, r) == Cell::Unknown;
  EXPECT_EQ(unknown, 0);
}

TEST(SharedMaps, StataBasement) {
  const OccupancyMap map =
      loadMap((kSharedMaps / "f1tenth_stata_basement" / "stata_basement.yaml").string());
  EXPECT_EQ(map.width(), 1730);
  EXPECT_EQ(map.height(), 1300);
  EXPECT_DOUBLE_EQ(map.resolution(), 0.0504);
  EXPECT_DOUBLE_EQ(map.origin().origin.x(), -26.9);
  EXPECT_DOUBLE_EQ(map.origin().origin.y(), -16.5);
  // Grey PNG, grid row = 1299 - image row, centre = (-26.9 + (col + 0.5) * 0.0504,
  // -16.5 + (row + 0.5) * 0.0504):
  //   (1080, 454) = 255 -> free;    row 845: (-26.9 + 54.4572, -16.5 + 42.6132)
  //                                         = (27.5572, 26.1132)
  //   (275, 1165) = 0 -> occupied;  row 134: (-26.9 + 13.8852, -16.5 + 6.7788)
  //                                         = (-13.0148, -9.7212)
  expectHandCells(
      map, {{1080, 454, {27.5572, 26.1132}, F, 0}, {275, 1165, {-13.0148, -9.7212}, O, 100}});
  // No pixel of this map lies in 90..204, the unknown band of 0.196 < p < 0.65.
  int unknown = 0;
  for (int r = 0; r < map.height(); ++r)
    for (int c = 0; c < map.width(); ++c) unknown += map.at(c, r) == Cell::Unknown;
  EXPECT_EQ(unknown, 0);
}

TEST(SharedMaps, IntelLabWithOriginYaw) {
  const OccupancyMap map =
      loadMap((kSharedMaps / "intel_lab_benchmr" / "intel-lab.aligned.yaml").string());
  EXPECT_EQ(map.width(), 579);
  EXPECT_EQ(map.height(), 581);
  EXPECT_DOUBLE_EQ(map.resolution(), 0.05);
  EXPECT_DOUBLE_EQ(map.origin().origin.x(), -9.722);
  EXPECT_DOUBLE_EQ(map.origin().origin.y(), -23.637);
  EXPECT_DOUBLE_EQ(map.origin().heading, 0.048);
  // RGB PNG with equal channels: 255 free, 230 unknown (p = 0.098 between 0.05 and 0.5),
  // 64 occupied (p = 0.749). Grid row = 580 - image row, local centre
  // l = ((col + 0.5) * 0.05, (row + 0.5) * 0.05), and with c = cos 0.048 = 0.9988482,
  // s = sin 0.048 = 0.0479816: p = (-9.722 + c lx - s ly, -23.637 + s lx + c ly).
  //   (550, 129) = 255, row 451, l = (27.525, 22.575):
  //       x = -9.722 + 27.49330 - 1.08318 = 16.68812, y = -23.637 + 1.32069 + 22.54900 = 0.23269
  //   (517, 86) = 64, row 494, l = (25.875, 24.725):
  //       x = -9.722 + 25.84520 - 1.18634 = 14.93685, y = -23.637 + 1.24152 + 24.69652 = 2.30105
  //   (559, 55) = 230, row 525, l = (27.975, 26.275):
  //       x = -9.722 + 27.94278 - 1.26072 = 16.96006, y = -23.637 + 1.34228 + 26.24474 = 3.95002
  const std::vector<HandCell> cells = {{550, 129, {16.68812, 0.23269}, F, 0},
                                       {517, 86, {14.93685, 2.30105}, O, 100},
                                       {559, 55, {16.96006, 3.95002}, U, -1}};
  expectHandCells(map, cells);
  // Ignoring the yaw, the same points fall ((p - origin) / 0.05, floored) in other cells,
  // of another class, about 1.1 m away:
  //   (16.68812 + 9.722, 0.23269 + 23.637) / 0.05 = (528.2, 477.4) -> (528, 477), occupied
  //   (14.93685 + 9.722, 2.30105 + 23.637) / 0.05 = (493.2, 518.8) -> (493, 518), unknown
  //   (16.96006 + 9.722, 3.95002 + 23.637) / 0.05 = (533.6, 551.7) -> (533, 551), occupied
  const std::vector<std::pair<int, int>> without_yaw = {{528, 477}, {493, 518}, {533, 551}};
  const std::vector<Cell> class_without_yaw = {O, U, O};
  const OccupancyMap no_yaw = [&] {
    std::vector<Cell> all;
    for (int r = 0; r < map.height(); ++r)
      for (int c = 0; c < map.width(); ++c) all.push_back(map.at(c, r));
    return OccupancyMap(map.width(), map.height(), map.resolution(),
                        Pose2{map.origin().origin, 0.0}, all, {});
  }();
  for (std::size_t i = 0; i < cells.size(); ++i) {
    int col = 0, row = 0;
    ASSERT_TRUE(no_yaw.cellOf(cells[i].p_W, col, row));
    EXPECT_EQ(std::make_pair(col, row), without_yaw[i]);
    EXPECT_NE(std::make_pair(col, row), std::make_pair(cells[i].col, 580 - cells[i].image_row));
    EXPECT_EQ(no_yaw.atWorld(cells[i].p_W), class_without_yaw[i]);
    EXPECT_NE(no_yaw.atWorld(cells[i].p_W), map.atWorld(cells[i].p_W));
  }
}

// --- boundary points ---------------------------------------------------------------------------

TEST(BoundaryPoints, TinyMapByHand) {
  // Top row first:   O O O U      free cells (1,1), (2,1), (2,0); (2,0) is on the bottom edge,
  //                  O F F U      and adds no point for the outside.
  //                  O O F O
  const OccupancyMap map(4, 3, 0.5, Pose2{{1.0, 2.0}, 0.0},
                         topDown(4, {O, O, O, U,  //
                                     O, F, F, U,  //
                                     O, O, F, O}),
                         {});
  auto centres = [&](const std::vector<std::pair<int, int>>& cells) {
    std::set<std::pair<double, double>> out;
    for (auto [c, r] : cells) out.insert({1.0 + (c + 0.5) * 0.5, 2.0 + (r + 0.5) * 0.5});
    return out;
  };
  auto asSet = [](const std::vector<Vec2>& points) {
    std::set<std::pair<double, double>> out;
    for (const Vec2& p : points) out.insert({p.x(), p.y()});
    EXPECT_EQ(out.size(), points.size()) << "duplicate points";
    return out;
  };
  // Blocking cells 4-adjacent to a free one: (0,1), (1,0), (1,2) touch (1,1); (2,2), and the
  // unknown (3,1), touch (2,1); (1,0), (3,0) touch (2,0). Not (0,0), (0,2), (3,2).
  EXPECT_EQ(asSet(map.boundaryPoints(true)),
            centres({{0, 1}, {1, 0}, {1, 2}, {3, 1}, {2, 2}, {3, 0}}));
  EXPECT_EQ(asSet(map.boundaryPoints(false)), centres({{0, 1}, {1, 0}, {1, 2}, {2, 2}, {3, 0}}));
  EXPECT_EQ(map.occupancy(3, 1), -1);  // derived from the classes when not given
  EXPECT_EQ(map.occupancy(0, 0), 100);
  EXPECT_EQ(map.occupancy(1, 1), 0);
}

TEST(BoundaryPoints, WillowIsTheOutlineOfTheBlockingCells) {
  const OccupancyMap map =
      loadMap((kSharedMaps / "willow_garage" / "willow-full-0.05.yaml").string());
  for (const bool unknown_blocks : {true, false}) {
    auto blocking = [&](Cell c) {
      return c == Cell::Occupied || (unknown_blocks && c == Cell::Unknown);
    };
    auto touchesFree = [&](int c, int r) {
      return map.at(c - 1, r) == F || map.at(c + 1, r) == F || map.at(c, r - 1) == F ||
             map.at(c, r + 1) == F;
    };
    int blocking_cells = 0, oracle = 0;
    for (int r = 0; r < map.height(); ++r)
      for (int c = 0; c < map.width(); ++c)
        if (blocking(map.at(c, r))) {
          ++blocking_cells;
          oracle += touchesFree(c, r);
        }
    const std::vector<Vec2> points = map.boundaryPoints(unknown_blocks);
    EXPECT_EQ(int(points.size()), oracle);
    // Counts from an independent plain-Python pass over the PGM bytes (same thresholds,
    // 4-neighbourhood): 80143 of 519953 blocking cells with unknown blocking, 10108 of 15546
    // without. The unknown mass around the building keeps only its rim (about 15 %); the walls
    // alone are 1-3 px thick, so most occupied cells touch free space.
    EXPECT_EQ(points.size(), unknown_blocks ? 80143u : 10108u);
    EXPECT_EQ(blocking_cells, unknown_blocks ? 519953 : 15546);
    if (unknown_blocks) {
      EXPECT_LT(points.size() * 5, std::size_t(blocking_cells)) << "an outline, not the interior";
    }
    EXPECT_GT(points.size(), 1000u);
    for (const Vec2& p : points) {
      int c = 0, r = 0;
      ASSERT_TRUE(map.cellOf(p, c, r));
      ASSERT_LT((map.cellCentre(c, r) - p).norm(), 1e-9);
      ASSERT_TRUE(blocking(map.at(c, r)));
      ASSERT_TRUE(touchesFree(c, r));
    }
  }
}

// --- geometry of the grid ----------------------------------------------------------------------

TEST(Grid, RotatedOriginRoundTrips) {
  // Yaw pi/2: the map's x axis points along world y. Cell (1, 0) has local centre
  // (0.75, 0.25), rotated (-0.25, 0.75), so it sits at (0.75, 2.75).
  const OccupancyMap map(4, 3, 0.5, Pose2{{1.0, 2.0}, std::numbers::pi / 2},
                         std::vector<Cell>(12, F), {});
  EXPECT_LT((map.cellCentre(1, 0) - Vec2(0.75, 2.75)).norm(), 1e-12);
  // Corners: local (0,0), (2,0), (0,1.5), (2,1.5) -> (1,2), (1,4), (-0.5,2), (-0.5,4).
  EXPECT_LT((map.bounds() - Eigen::Vector4d(-0.5, 2.0, 1.0, 4.0)).norm(), 1e-12);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) {
      int col = -1, row = -1;
      ASSERT_TRUE(map.cellOf(map.cellCentre(c, r), col, row));
      EXPECT_EQ(col, c);
      EXPECT_EQ(row, r);
    }
  int col = 0, row = 0;
  EXPECT_FALSE(map.cellOf({1.1, 3.0}, col, row));  // local y < 0
  EXPECT_FALSE(map.cellOf({std::nan(""), 3.0}, col, row));
  EXPECT_EQ(map.at(-1, 0), Cell::Unknown);
  EXPECT_EQ(map.at(4, 0), Cell::Unknown);
  EXPECT_EQ(map.occupancy(0, 3), -1);
}

TEST(Grid, ConstructorRejectsInconsistentData) {
  EXPECT_THROW(OccupancyMap(2, 2, 0.5, Pose2{}, std::vector<Cell>(3, F), {}),
               std::invalid_argument);
  EXPECT_THROW(OccupancyMap(2, 2, 0.0, Pose2{}, std::vector<Cell>(4, F), {}),
               std::invalid_argument);
  EXPECT_THROW(OccupancyMap(2, 2, 0.5, Pose2{}, std::vector<Cell>(4, F), {0, 0}),
               std::invalid_argument);
}

// --- modes, negate and encodings on the tiny fixtures ------------------------------------------

// tests/data/maps/tiny.* is one 4 x 3 image (top row first) in every encoding:
//     0 255 204 128       p = (255 - v) / 255:  1    0     0.2   0.498
//    89  90 205 206                           0.651 0.647 0.19608 0.19216
//   255 255   0 100                            0    0     1     0.608
// with occupied_thresh 0.65 and free_thresh 0.196 (map_server's defaults): 89 is just
// occupied and 90 just not, 205 is just unknown and 206 just free.
const std::vector<Cell> kTinyTrinary = {O, F, U, U,  //
                                        O, U, U, F,  //
                                        F, F, O, U};

TEST(Modes, TrinaryIgnoresUnknownKeys) {
  const OccupancyMap map = loadMap((kFixtures / "tiny.yaml").string());
  EXPECT_EQ(map.height(), 3);
  EXPECT_DOUBLE_EQ(map.resolution(), 0.5);
  EXPECT_EQ(map.origin().origin, Vec2(1.0, 2.0));
  expectCells(map, 4, kTinyTrinary);
  expectOccupancy(map, {100, 0, -1, -1, 100, -1, -1, 0, 0, 0, 100, -1});
  // Image row 0 is the top: pixel (0, 0) is cell (0, 2), centre (1.25, 3.25).
  EXPECT_EQ(map.atWorld({1.25, 3.25}), Cell::Occupied);
  EXPECT_EQ(map.atWorld({1.25, 2.25}), Cell::Free);
}

TEST(Modes, Negate) {
  // negate: p = v / 255: 0 -> 0 free, 255 -> 1 occupied, 204 -> 0.8, 205, 206 occupied,
  // 128 -> 0.502, 89 -> 0.349, 90 -> 0.353, 100 -> 0.392 unknown.
  const std::vector<Cell> negated = {F, O, O, U,  //
                                     U, U, O, O,  //
                                     O, O, F, U};
  expectCells(loadMap((kFixtures / "tiny_negate.yaml").string()), 4, negated);
  // negate may also be a YAML boolean (nav2 accepts both).
  expectCells(
      loadMap(writeYaml("negate_true.yaml", yamlFor("tiny.pgm", "trinary", "true")).string()), 4,
      negated);
  expectCells(
      loadMap(writeYaml("negate_false.yaml", yamlFor("tiny.pgm", "trinary", "false")).string()), 4,
      kTinyTrinary);
}

TEST(Modes, Scale) {
  // Classes as trinary; in between, occupancy = round(99 (p - 0.196) / (0.65 - 0.196)):
  //   204: 99 * 0.004 / 0.454 = 0.87 -> 1       128: 99 * 0.30204 / 0.454 = 65.86 -> 66
  //    90: 99 * 0.45106 / 0.454 = 98.36 -> 98   205: 99 * 0.0000784 / 0.454 = 0.02 -> 0
  //   100: 99 * 0.41184 / 0.454 = 89.81 -> 90
  const OccupancyMap map = loadMap((kFixtures / "tiny_scale.yaml").string());
  expectCells(map, 4, kTinyTrinary);
  expectOccupancy(map, {100, 0, 1, 66, 100, 98, 0, 0, 0, 0, 100, 90});
}

TEST(Modes, ScaleTreatsTransparentPixelsAsUnknown) {
  // tiny_transparent.png: the tiny pattern as RGBA with alpha 0 at image (0, 0) (black, would
  // be occupied) and (3, 0) (128, would be 66).
  const OccupancyMap map = loadMap((kFixtures / "tiny_transparent.yaml").string());
  expectCells(map, 4, {U, F, U, U, O, U, U, F, F, F, O, U});
  expectOccupancy(map, {-1, 0, 1, -1, 100, 98, 0, 0, 0, 0, 100, 90});
}

TEST(Modes, Raw) {
  // raw.pgm, one row: 0 19 20 64 65 100 101 255. The value is the occupancy; above 100 it is
  // unknown. Class: >= 65 (occupied_thresh 0.65 * 100) occupied, <= 19.6 free.
  const OccupancyMap map = loadMap((kFixtures / "raw.yaml").string());
  expectCells(map, 8, {F, F, U, U, O, O, U, U});
  expectOccupancy(map, {0, 19, 20, 64, 65, 100, -1, -1});
}

TEST(Encodings, EveryEncodingOfTheTinyPatternAgrees) {
  // P2 with comments between the numbers, 16-bit P5 (v * 257), and PNG as grey, 16-bit grey,
  // Adam7-interlaced grey, grey+alpha, RGB / RGBA / palette whose channels average to v.
  for (const char* image : {"tiny.pgm", "tiny_p2.pgm", "tiny16.pgm", "tiny_grey.png",
                            "tiny_grey16.png", "tiny_interlaced.png", "tiny_ga.png", "tiny_rgb.png",
                            "tiny_rgba.png", "tiny_palette.png"}) {
    SCOPED_TRACE(image);
    const std::string name = std::string(image) + ".yaml";
    const OccupancyMap trinary = loadMap(writeYaml(name, yamlFor(image)).string());
    expectCells(trinary, 4, kTinyTrinary);
    const OccupancyMap scale = loadMap(writeYaml(name, yamlFor(image, "scale")).string());
    expectOccupancy(scale, {100, 0, 1, 66, 100, 98, 0, 0, 0, 0, 100, 90});
  }
}

TEST(Yaml, TwoNumberOriginAndDefaultMode) {
  const fs::path yaml =
      writeYaml("two_number_origin.yaml", "image: " + (kFixtures / "tiny.pgm").string() +
                                              "\nresolution: 0.25\norigin: [-1, 3]\nnegate: 0\n"
                                              "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const OccupancyMap map = loadMap(yaml.string());
  EXPECT_EQ(map.origin().origin, Vec2(-1.0, 3.0));
  EXPECT_EQ(map.origin().heading, 0.0);
  expectCells(map, 4, kTinyTrinary);
}

// --- bad input ---------------------------------------------------------------------------------

struct BadCase {
  const char* file;                // in tests/data/maps/bad
  std::vector<std::string> words;  // each must appear in the message
};

TEST(BadInput, EveryRejectionIsOneLineNamingTheFileAndField) {
  const std::vector<BadCase> cases = {
      {"missing_image.yaml", {"image", "no_such_image.pgm", "not found"}},
      {"truncated_pgm.yaml", {"image", "truncated.pgm", "truncated pixel data"}},
      {"pgm_header_garbage.yaml", {"image", "header_garbage.pgm", "height", "'x'"}},
      {"pgm_above_maxval.yaml", {"image", "above_maxval.pgm", "200", "maxval 100"}},
      {"huge_pgm.yaml", {"image", "huge.pgm", "too large", "30000 x 10"}},
      {"zero_size_pgm.yaml", {"image", "zero_size.pgm", "zero-size"}},
      {"garbage_png.yaml", {"image", "garbage.png", "corrupt PNG"}},
      {"truncated_png.yaml", {"image", "truncated.png", "corrupt PNG", "truncated"}},
      {"bad_zlib_png.yaml", {"image", "bad_zlib.png", "corrupt PNG"}},
      {"huge_png.yaml", {"image", "huge.png", "too large", "30000 x 10"}},
      {"not_an_image.yaml", {"image", "not_an_image.txt", "unsupported image format"}},
      {"negative_resolution.yaml", {"resolution", "positive", "-0.05"}},
      {"zero_resolution.yaml", {"resolution", "positive"}},
      {"string_resolution.yaml", {"resolution", "number", "fine"}},
      {"missing_resolution.yaml", {"resolution", "missing"}},
      {"free_above_occupied.yaml", {"free_thresh", "below occupied_thresh"}},
      {"threshold_above_one.yaml", {"occupied_thresh", "[0, 1]", "1.5"}},
      {"unknown_mode.yaml", {"mode", "trinary, scale or raw", "ternary"}},
      {"nan_origin.yaml", {"origin[1]", "finite"}},
      {"short_origin.yaml", {"origin", "[x, y, yaw]", "got 1 number"}},
      {"negate_two.yaml", {"negate", "0, 1, true or false"}},
      {"syntax_error.yaml", {"line ", "YAML syntax error"}},
      {"top_level_list.yaml", {"top level", "mapping"}},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.file);
    const fs::path yaml = kFixtures / "bad" / c.file;
    ASSERT_TRUE(fs::exists(yaml));
    const std::string message = errorOf(yaml);
    ASSERT_FALSE(message.empty()) << "no MapError";
    EXPECT_EQ(message.rfind(yaml.string() + ": ", 0), 0u) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    for (const std::string& word : c.words)
      EXPECT_NE(message.find(word), std::string::npos) << "'" << word << "' not in: " << message;
  }
}

TEST(BadInput, AbsurdResolutionOriginAndYawAreRefusedNamingTheField) {
  const std::string tail = "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const std::string image = "image: " + (kFixtures / "tiny.pgm").string() + "\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"resolution: 1e-30\norigin: [0, 0, 0]\n", "resolution: must be in [1e-4, 100] m per cell (got 1e-30)"},
      {"resolution: 1e6\norigin: [0, 0, 0]\n", "resolution: must be in [1e-4, 100] m per cell (got 1e+06)"},
      {"resolution: 0.5\norigin: [1e300, 0, 0]\n", "origin[0]: must be in [-1e6, 1e6] m (got 1e+300)"},
      {"resolution: 0.5\norigin: [0, -2e6]\n", "origin[1]: must be in [-1e6, 1e6] m (got -2e+06)"},
      {"resolution: 0.5\norigin: [0, 0, 1e10]\n", "origin[2]: must be in [-1000, 1000] rad (got 1e+10)"},
  };
  int i = 0;
  for (const auto& [lines, expect] : cases) {
    const fs::path yaml = writeYaml("absurd" + std::to_string(i++) + ".yaml", image + lines + tail);
    const std::string message = errorOf(yaml);
    EXPECT_EQ(message, yaml.string() + ": " + expect);
  }
  // The bounds themselves load.
  const fs::path ok = writeYaml("bounds.yaml", image + "resolution: 100\norigin: [-1e6, 1e6, 1000]\n" + tail);
  EXPECT_EQ(errorOf(ok), "");
  const fs::path fine = writeYaml("fine.yaml", image + "resolution: 1e-4\norigin: [0, 0, 0]\n" + tail);
  EXPECT_EQ(errorOf(fine), "");
}

// The sidecar is read by io's typed YAML reader, which refuses quoted numbers in a scenario;
// map_server reads them, so a map may quote its numbers, and unknown keys are ignored.
TEST(Yaml, QuotedNumbersAndUnknownKeysAreReadAsMapServerDoes) {
  const fs::path yaml = writeYaml(
      "quoted.yaml", "image: " + (kFixtures / "tiny.pgm").string() +
                         "\nresolution: \"0.5\"\norigin: ['1.0', 2.0]\nnegate: \"0\"\n"
                         "occupied_thresh: '0.65'\nfree_thresh: 0.196\nsome_tool_key: [1, 2]\n");
  const OccupancyMap map = loadMap(yaml.string());
  EXPECT_EQ(map.resolution(), 0.5);
  EXPECT_EQ(map.origin().origin, Vec2(1.0, 2.0));
  EXPECT_EQ(map.origin().heading, 0.0);
  expectCells(map, 4, kTinyTrinary);
  const fs::path bad = writeYaml("quoted_text.yaml", "image: " + (kFixtures / "tiny.pgm").string() +
                                                         "\nresolution: \"half\"\norigin: [0, 0]\n");
  EXPECT_EQ(errorOf(bad), bad.string() + ": resolution: expected a number (got \"half\")");
}

TEST(BadInput, ANonRegularMapFileIsRefusedAtOnce) {
  // A directory and a character device (the FIFO case is in tests/robustness).
  for (const std::string file : {scratch("a_directory").string(), std::string("/dev/null")}) {
    const std::string message = errorOf(file);
    EXPECT_NE(message.find("cannot read"), std::string::npos) << message;
  }
}

TEST(BadInput, UnreadableOrEmptyYaml) {
  const std::string missing = (kFixtures / "bad" / "no_such.yaml").string();
  EXPECT_EQ(errorOf(missing).rfind(missing + ": file: cannot read", 0), 0u) << errorOf(missing);
  EXPECT_NE(errorOf(kFixtures / "bad").find("a directory"), std::string::npos);
  const fs::path empty = writeYaml("empty.yaml", "");
  EXPECT_NE(errorOf(empty).find("image: missing"), std::string::npos) << errorOf(empty);
}

TEST(BadInput, GarbageNeverCrashes) {
  // Every prefix of a good PGM and PNG, and of a YAML, either loads or is a MapError.
  const fs::path dir = scratch("prefixes");
  for (const char* image : {"tiny.pgm", "tiny_p2.pgm", "tiny_rgba.png", "tiny_interlaced.png"}) {
    std::ifstream in(kFixtures / image, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), {});
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      std::ofstream(dir / image, std::ios::binary) << bytes.substr(0, n);
      const fs::path yaml = dir / "map.yaml";
      std::ofstream(yaml) << "image: " << image
                          << "\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\n"
                             "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
      // A cut after the last pixel may still load; otherwise the image is to blame.
      const std::string message = errorOf(yaml);
      if (!message.empty()) {
        EXPECT_NE(message.find("image: "), std::string::npos) << image << " cut at " << n;
      }
      if (n < bytes.size() / 2) {
        EXPECT_FALSE(message.empty()) << image << " cut at " << n;
      }
    }
  }
  const std::string yaml_text = yamlFor("tiny.pgm");
  for (std::size_t n = 0; n < yaml_text.size(); ++n) {
    const fs::path yaml = dir / "cut.yaml";
    std::ofstream(yaml) << yaml_text.substr(0, n);
    try {
      loadMap(yaml.string());
    } catch (const MapError&) {
    }
  }
}

}  // namespace
}  // namespace pathdeform::maps
