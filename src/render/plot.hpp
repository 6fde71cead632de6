#pragma once
/// A small plotting layer over Cairo, private to pathdeform_render: a Figure is a grid of
/// Panels (axes with ticks, labels, title, legend) holding line series, point markers,
/// polygons and horizontal reference lines in data coordinates. The same drawing code writes
/// PNG and SVG. Sizes are in pixels (points for SVG). A panel may also hold a raster (an
/// occupancy map) placed in data coordinates; it is drawn cropped to what is visible.

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "pathdeform/io/files.hpp"

namespace pathdeform::render::plot {

/// RGBA, each in [0, 1].
struct Color {
  double r = 0.0, g = 0.0, b = 0.0, a = 1.0;

  Color withAlpha(double alpha) const { return {r, g, b, alpha}; }
  /// From 0xRRGGBB.
  static Color hex(unsigned rgb, double alpha = 1.0);
};

/// Okabe-Ito colour-blind-safe palette (prints well in grey too).
namespace palette {
inline const Color kBlack{0.0, 0.0, 0.0};
inline const Color kOrange = Color::hex(0xE69F00);
inline const Color kSkyBlue = Color::hex(0x56B4E9);
inline const Color kGreen = Color::hex(0x009E73);
inline const Color kYellow = Color::hex(0xF0E442);
inline const Color kBlue = Color::hex(0x0072B2);
inline const Color kVermillion = Color::hex(0xD55E00);
inline const Color kPurple = Color::hex(0xCC79A7);
inline const Color kGrey{0.45, 0.45, 0.45};
}  // namespace palette

/// Perceptually uniform sequential ramp (viridis), t in [0, 1].
Color viridis(double t);

/// A raster in data coordinates, in the occupancy-map convention: pixel (col, row), row 0 at
/// the BOTTOM, covers the square whose lower-left corner is origin + R(yaw) (col res, row res).
struct Raster {
  int width = 0, height = 0;
  std::vector<std::uint32_t> rgb;  ///< 0xRRGGBB, row-major, row 0 at the bottom
  double x = 0.0, y = 0.0;         ///< origin: lower-left corner of pixel (0, 0) [data units]
  double yaw = 0.0;                ///< [rad]
  double resolution = 1.0;         ///< side of a pixel [data units]

  bool empty() const { return width <= 0 || height <= 0; }
};

/// The whole pixels of `image` that cover the data rectangle [x0, x1] x [y0, y1] (plus a
/// one-pixel border), as a raster of its own (origin moved accordingly); empty when none do.
Raster cropRaster(const Raster& image, double x0, double y0, double x1, double y1);
/// The raster as PNG bytes, one pixel per cell, the bottom row last (as an image file shows
/// it). Throws std::runtime_error when Cairo fails.
std::string rasterPng(const Raster& image);

/// Stroke of a line or outline.
struct Stroke {
  Color color;
  double width = 1.5;          ///< [px]
  std::vector<double> dash{};  ///< on/off lengths [px]; empty = solid
};

enum class Marker { Circle, Square, Diamond, Triangle, Cross };

enum class Scale { Linear, Log };

/// One axis: label (with unit), scale and optional fixed limits (NaN = automatic).
struct Axis {
  std::string label;
  Scale scale = Scale::Linear;
  bool integer = false;  ///< ticks at whole numbers only (iteration counts)
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
};

/// Something drawn in a panel. Non-finite coordinates are skipped (they break a line).
/// Markers of a Points item are drawn at most once per device pixel, only inside the plot.
struct Item {
  enum class Kind { Line, Points, Polygon, HLine, Raster } kind = Kind::Line;
  std::vector<double> x, y;  ///< data; HLine uses y[0]
  Stroke stroke;             ///< line, polygon outline (width 0 = none), marker edge
  Color fill{0, 0, 0, 0};    ///< polygon and marker fill
  Marker marker = Marker::Circle;
  double size = 6.0;                     ///< marker diameter [px]
  std::string label;                     ///< legend entry; empty = not in the legend
  std::shared_ptr<const Raster> raster;  ///< Kind::Raster
  bool legend_only = false;              ///< drawn in the legend only (a raster's shades)
};

/// Where a panel's legend goes.
enum class Legend {
  None,  ///< no legend
  Auto,  ///< inside, in the corner that covers the fewest data points
};

/// One set of axes.
class Panel {
 public:
  std::string title;
  Axis x, y;
  bool equal_aspect = false;  ///< one data unit is as long on both axes
  Legend legend = Legend::Auto;
  bool visible = true;                    ///< false leaves the grid cell empty
  std::string empty_message = "no data";  ///< shown when nothing finite is plotted

  void line(std::vector<double> xs, std::vector<double> ys, Stroke stroke, std::string label = {});
  void points(std::vector<double> xs, std::vector<double> ys, Marker marker, double size,
              Color fill, std::string label = {}, Stroke edge = {Color{0, 0, 0, 0}, 0.0});
  /// A closed polygon; fill alpha 0 for an outline only, stroke width 0 for a fill only.
  void polygon(std::vector<double> xs, std::vector<double> ys, Color fill, Stroke edge,
               std::string label = {});
  void hline(double y_value, Stroke stroke, std::string label = {});
  /// A raster under the items added after it. It does not widen the automatic axis ranges
  /// (set x, y min and max to choose the view) and is skipped on log axes.
  void raster(std::shared_ptr<const Raster> image);
  /// A legend entry drawn as a filled box, with nothing in the plot (a raster's shades).
  void legendBox(Color fill, Stroke edge, std::string label);

  const std::vector<Item>& items() const { return items_; }

 private:
  std::vector<Item> items_;
};

/// A grid of panels with an optional title and an optional legend strip on the right.
class Figure {
 public:
  Figure(int width, int height, int rows = 1, int cols = 1);

  int width() const { return width_; }
  int height() const { return height_; }
  int rows() const { return rows_; }
  int cols() const { return cols_; }
  Panel& panel(int index) { return panels_.at(static_cast<std::size_t>(index)); }
  Panel& panel(int row, int col) { return panel(row * cols_ + col); }
  const std::vector<Panel>& panels() const { return panels_; }

  std::string title;
  /// When >= 0, that panel's legend entries go in a strip at the right of the figure, and no
  /// panel draws a legend inside (the shared legend of a multi-panel figure).
  int side_legend_panel = -1;
  /// The plot areas of a column start at the same x (panels over a shared axis).
  bool align_columns = false;

  /// For an equal-aspect first panel: sets the height (within the bounds) so that the data
  /// fill the panel's width, instead of leaving bands of empty space.
  void fitHeightToData(int min_height, int max_height);

  /// Each is drawn in memory, then written with writeFileAtomically. Throws
  /// std::runtime_error when the file cannot be written (nothing is left behind then).
  void writePng(const std::string& file) const;
  void writeSvg(const std::string& file) const;
  /// dir/stem.png and dir/stem.svg, their paths appended to `written`.
  void writePngAndSvg(const std::string& dir, const std::string& stem,
                      std::vector<std::string>& written) const;

 private:
  int width_, height_, rows_, cols_;
  std::vector<Panel> panels_;
};

/// io::writeFileAtomically: every figure goes through a temporary file and a rename.
using io::writeFileAtomically;

/// "Nice" tick positions (1, 2, 5 x 10^k) covering [lo, hi], about `target` of them.
std::vector<double> niceTicks(double lo, double hi, int target);
/// Tick label text for value v on a linear axis with tick spacing `step`.
std::string formatTick(double v, double step);

}  // namespace pathdeform::render::plot
