// ROS map_server occupancy maps: a small PGM reader (P2/P5, 8 or 16 bit) and a PNG reader
// (libpng, setjmp error handling). Pixels are classified as map_server / nav2_map_server do;
// every rejection is one line "<yaml>: image: <image>: <reason>". The YAML sidecar is io's
// (io/map_file.hpp).

#include "pathdeform/maps/occupancy_map.hpp"

#include <png.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace pathdeform::maps {

namespace {

namespace fs = std::filesystem;

/// Resource guard: larger images are refused rather than allocated.
constexpr int kMaxImageSide = 20000;  // [px] per side

using Mode = PixelRule::Mode;
using Thresholds = PixelRule;

/// Throws the one-line MapError "<file>: <field>: <reason>".
[[noreturn]] void fail(const std::string& file, const std::string& field,
                       const std::string& reason) {
  std::string message = file + ": " + field + ": " + reason;
  for (char& c : message)
    if (c == '\n' || c == '\r') c = ' ';
  throw MapError(message);
}

// --- pixels to cells -------------------------------------------------------------------------

/// (class, occupancy) of a pixel whose colour channels average to v on a 0..maxval scale.
std::pair<Cell, std::int8_t> classify(double v, double maxval, const Thresholds& t) {
  if (t.mode == Mode::Raw) {
    // The value itself is the occupancy (nav2 ignores negate here); 255 and >100 are unknown.
    const double value = std::round(v * 255.0 / maxval);
    if (value > 100.0) return {Cell::Unknown, -1};
    // The thresholds are on [0, 1]; a small slack keeps 0.65 * 100 = 65.000...01 reaching 65.
    constexpr double kSlack = 1e-9;
    const Cell cell = value >= t.occupied * 100.0 - kSlack ? Cell::Occupied
                      : value <= t.free * 100.0 + kSlack   ? Cell::Free
                                                           : Cell::Unknown;
    return {cell, static_cast<std::int8_t>(value)};
  }
  const double p = t.negate ? v / maxval : (maxval - v) / maxval;
  if (p > t.occupied) return {Cell::Occupied, 100};
  if (p < t.free) return {Cell::Free, 0};
  if (t.mode == Mode::Trinary) return {Cell::Unknown, -1};
  const double ratio = (p - t.free) / (t.occupied - t.free);
  return {Cell::Unknown, static_cast<std::int8_t>(std::lround(99.0 * std::clamp(ratio, 0.0, 1.0)))};
}

/// Fills the grid from image rows of samples (1 grey, 2 grey+alpha, 3 RGB or 4 RGBA channels).
/// A lookup table over the channel sum makes this one load per pixel.
class Rasteriser {
 public:
  Rasteriser(int width, int height, int channels, int maxval, const Thresholds& t)
      : width_(width),
        height_(height),
        channels_(channels),
        colour_channels_(channels == 2 || channels == 4 ? channels - 1 : channels),
        has_alpha_(channels == 2 || channels == 4),
        scale_mode_(t.mode == Mode::Scale) {
    const int sums = colour_channels_ * maxval + 1;
    lut_.resize(static_cast<std::size_t>(sums));
    for (int s = 0; s < sums; ++s)
      lut_[static_cast<std::size_t>(s)] = classify(double(s) / colour_channels_, maxval, t);
    const std::size_t n = std::size_t(width) * std::size_t(height);
    cells_.resize(n);
    occupancy_.resize(n);
  }

  /// One image row (row 0 = top of the image = top of the map).
  void putRow(int image_row, const std::uint16_t* samples) {
    const std::size_t base = std::size_t(height_ - 1 - image_row) * std::size_t(width_);
    for (int col = 0; col < width_; ++col) {
      const std::uint16_t* px = samples + std::size_t(col) * channels_;
      int sum = 0;
      for (int k = 0; k < colour_channels_; ++k) sum += px[k];
      auto [cell, occ] = lut_[static_cast<std::size_t>(sum)];
      // scale mode: a fully transparent pixel carries no information.
      if (scale_mode_ && has_alpha_ && px[channels_ - 1] == 0) cell = Cell::Unknown, occ = -1;
      cells_[base + col] = cell;
      occupancy_[base + col] = occ;
    }
  }

  std::vector<Cell> takeCells() { return std::move(cells_); }
  std::vector<std::int8_t> takeOccupancy() { return std::move(occupancy_); }

 private:
  int width_, height_, channels_, colour_channels_;
  bool has_alpha_, scale_mode_;
  std::vector<std::pair<Cell, std::int8_t>> lut_;
  std::vector<Cell> cells_;
  std::vector<std::int8_t> occupancy_;
};

/// A decoded image, already turned into cells.
struct Raster {
  int width = 0, height = 0;
  std::vector<Cell> cells;
  std::vector<std::int8_t> occupancy;
};

/// Image errors: field "image", reason "<image file>: <what>".
class ImageFail {
 public:
  ImageFail(const std::string& yaml_file, const fs::path& image)
      : yaml_file_(yaml_file), image_(image.string()) {}
  [[noreturn]] void operator()(const std::string& reason) const {
    fail(yaml_file_, "image", image_ + ": " + reason);
  }

 private:
  const std::string& yaml_file_;
  std::string image_;
};

void checkSize(long long width, long long height, const ImageFail& bad) {
  const std::string size = std::to_string(width) + " x " + std::to_string(height);
  if (width <= 0 || height <= 0) bad("zero-size image (" + size + ")");
  if (width > kMaxImageSide || height > kMaxImageSide)
    bad("image too large (" + size + "; at most " + std::to_string(kMaxImageSide) + " per side)");
}

// --- PGM (P2 ASCII, P5 binary; Netpbm) ---------------------------------------------------------

class PgmReader {
 public:
  PgmReader(std::streambuf& in, const ImageFail& bad) : in_(in), bad_(bad) {}

  /// Skips whitespace and '#' comments (to the end of the line).
  void skipSpace() {
    for (;;) {
      const int c = in_.sgetc();
      if (c == '#') {
        int d;
        do d = in_.snextc();
        while (d != '\n' && d != '\r' && d != std::char_traits<char>::eof());
      } else if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f') {
        in_.sbumpc();
      } else {
        return;
      }
    }
  }

  /// A decimal number; returns -1 at the end of the file.
  long long number(const char* what) {
    skipSpace();
    int c = in_.sgetc();
    if (c == std::char_traits<char>::eof()) return -1;
    if (c < '0' || c > '9')
      bad(std::string("corrupt PGM: expected a number for ") + what + " (got " + shown(c) + ")");
    long long value = 0;
    while (c >= '0' && c <= '9') {
      value = value * 10 + (c - '0');
      if (value > 1'000'000'000) bad(std::string("corrupt PGM: ") + what + " too large");
      c = in_.snextc();
    }
    return value;
  }

  int get() { return in_.sbumpc(); }
  std::streamsize read(char* buffer, std::streamsize n) { return in_.sgetn(buffer, n); }
  [[noreturn]] void bad(const std::string& reason) const { bad_(reason); }

 private:
  static std::string shown(int c) {
    if (c >= 0x21 && c < 0x7f) return std::string("'") + char(c) + "'";
    char text[8];
    std::snprintf(text, sizeof text, "0x%02x", c & 0xff);
    return text;
  }

  std::streambuf& in_;
  const ImageFail& bad_;
};

Raster readPgm(const fs::path& file, const Thresholds& t, const ImageFail& bad) {
  std::ifstream stream(file, std::ios::binary);
  if (!stream) bad("cannot read");
  PgmReader in(*stream.rdbuf(), bad);
  const int p = in.get(), kind = in.get();
  if (p != 'P' || (kind != '2' && kind != '5')) bad("not a PGM (P2 or P5) file");
  const bool ascii = kind == '2';

  const long long width = in.number("width");
  const long long height = in.number("height");
  const long long maxval = in.number("maxval");
  if (width < 0 || height < 0 || maxval < 0) bad("corrupt PGM: header ends early");
  checkSize(width, height, bad);
  if (maxval < 1 || maxval > 65535)
    bad("corrupt PGM: maxval must be in 1..65535 (got " + std::to_string(maxval) + ")");

  // A corrupt header must not make us allocate a 20000 x 20000 grid for a 20-byte file: the
  // pixels must fit in what is left (P5: 1 or 2 bytes each; P2: a digit and a separator).
  std::error_code ec;
  const std::uintmax_t file_bytes = fs::file_size(file, ec);
  const long long least = ascii ? 2 * width * height - 1 : width * height * (maxval < 256 ? 1 : 2);
  if (!ec && static_cast<long long>(file_bytes) < least)
    bad("truncated pixel data (the header says " + std::to_string(width) + " x " +
        std::to_string(height) + ", the file has only " + std::to_string(file_bytes) + " bytes)");
  const int w = int(width), h = int(height), max = int(maxval);
  Rasteriser raster(w, h, 1, max, t);
  std::vector<std::uint16_t> row(static_cast<std::size_t>(w));
  const long long expected = width * height;
  auto outOfRange = [&](long long value) {
    bad("corrupt PGM: pixel value " + std::to_string(value) + " above maxval " +
        std::to_string(max));
  };
  if (ascii) {
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        const long long v = in.number("a pixel");
        if (v < 0)
          bad("truncated pixel data (expected " + std::to_string(expected) + " values, got " +
              std::to_string(static_cast<long long>(r) * w + c) + ")");
        if (v > max) outOfRange(v);
        row[static_cast<std::size_t>(c)] = static_cast<std::uint16_t>(v);
      }
      raster.putRow(r, row.data());
    }
  } else {
    const int c = in.get();  // exactly one whitespace byte ends the header
    if (c != ' ' && c != '\t' && c != '\n' && c != '\r' && c != '\v' && c != '\f')
      bad("corrupt PGM: no whitespace after maxval");
    const int bytes = max < 256 ? 1 : 2;
    std::vector<unsigned char> buffer(static_cast<std::size_t>(w) * bytes);
    const auto row_bytes = static_cast<std::streamsize>(buffer.size());
    for (int r = 0; r < h; ++r) {
      const std::streamsize got = in.read(reinterpret_cast<char*>(buffer.data()), row_bytes);
      if (got != row_bytes)
        bad("truncated pixel data (expected " + std::to_string(expected * bytes) + " bytes, got " +
            std::to_string(static_cast<long long>(r) * row_bytes + got) + ")");
      for (int i = 0; i < w; ++i) {
        const auto k = static_cast<std::size_t>(i);
        const int v = bytes == 1 ? buffer[k] : (buffer[2 * k] << 8) | buffer[2 * k + 1];
        if (v > max) outOfRange(v);
        row[k] = static_cast<std::uint16_t>(v);
      }
      raster.putRow(r, row.data());
    }
  }
  return {w, h, raster.takeCells(), raster.takeOccupancy()};
}

// --- PNG (libpng) ----------------------------------------------------------------------------

/// libpng's handles and the error text. Lives outside the function that calls setjmp so that
/// nothing it holds is an automatic variable modified between setjmp and longjmp.
struct PngState {
  std::FILE* file = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  std::array<char, 256> error{};
  ~PngState() {
    if (png) png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
    if (file) std::fclose(file);
  }
};

/// Buffers that the decoder fills; same reason to live outside the setjmp frame.
struct PngBuffers {
  long long full_width = 0, full_height = 0;  // as the header says, before the size check
  int width = 0, height = 0, channels = 0, maxval = 0;
  std::size_t source_row_bytes = 0;  // a row as stored (before the transforms), for the size test
  bool interlaced = false;
  std::vector<png_byte> bytes;  // one row, or the whole image when interlaced
  std::vector<png_bytep> rows;  // into bytes, when interlaced
  std::vector<std::uint16_t> samples;
};

void pngError(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngState*>(png_get_error_ptr(png));
  std::snprintf(state->error.data(), state->error.size(), "%s", message ? message : "error");
  png_longjmp(png, 1);
}

void pngWarning(png_structp, png_const_charp) {}  // e.g. "iCCP: known incorrect sRGB profile"

/// png_init_io's reader, with a clearer message for a short file than "Read Error".
void pngRead(png_structp png, png_bytep data, std::size_t length) {
  auto* state = static_cast<PngState*>(png_get_io_ptr(png));
  if (std::fread(data, 1, length, state->file) != length)
    png_error(png, std::ferror(state->file) ? "read error" : "unexpected end of file (truncated)");
}

/// Header and transforms; false (with state.error set) when libpng reports an error.
bool readPngHeader(PngState& state, PngBuffers& out) {
  if (setjmp(png_jmpbuf(state.png))) return false;
  png_set_read_fn(state.png, &state, pngRead);
  png_read_info(state.png, state.info);
  const png_uint_32 width = png_get_image_width(state.png, state.info);
  const png_uint_32 height = png_get_image_height(state.png, state.info);
  const int colour_type = png_get_color_type(state.png, state.info);
  const int depth = png_get_bit_depth(state.png, state.info);
  out.full_width = width;
  out.full_height = height;
  if (width == 0 || height == 0 || width > png_uint_32(kMaxImageSide) ||
      height > png_uint_32(kMaxImageSide))
    return true;  // the caller refuses the size before reading pixels
  out.width = int(width);
  out.height = int(height);
  out.source_row_bytes = png_get_rowbytes(state.png, state.info);

  // Everything becomes 1 (grey), 2 (grey+alpha), 3 (RGB) or 4 (RGBA) channels of 8 or 16 bit.
  if (colour_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(state.png);
  if (colour_type == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(state.png);
  if (png_get_valid(state.png, state.info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(state.png);
  out.interlaced = png_set_interlace_handling(state.png) > 1;
  png_read_update_info(state.png, state.info);
  out.channels = png_get_channels(state.png, state.info);
  out.maxval = png_get_bit_depth(state.png, state.info) == 16 ? 65535 : 255;
  if (png_get_rowbytes(state.png, state.info) !=
      std::size_t(out.width) * out.channels * (out.maxval == 255 ? 1 : 2))
    png_error(state.png, "unexpected row size after transforms");
  return true;
}

void unpackRow(const png_byte* bytes, PngBuffers& out) {
  const std::size_t n = std::size_t(out.width) * out.channels;
  if (out.maxval == 255) {
    for (std::size_t i = 0; i < n; ++i) out.samples[i] = bytes[i];
  } else {  // 16-bit samples are big-endian
    for (std::size_t i = 0; i < n; ++i)
      out.samples[i] = static_cast<std::uint16_t>((bytes[2 * i] << 8) | bytes[2 * i + 1]);
  }
}

/// Pixel rows; false (with state.error set) when libpng reports an error (truncated data...).
bool readPngRows(PngState& state, PngBuffers& out, Rasteriser& raster) {
  if (setjmp(png_jmpbuf(state.png))) return false;
  const std::size_t row_bytes = png_get_rowbytes(state.png, state.info);
  out.samples.resize(std::size_t(out.width) * out.channels);
  if (!out.interlaced) {
    out.bytes.resize(row_bytes);
    for (int r = 0; r < out.height; ++r) {
      png_read_row(state.png, out.bytes.data(), nullptr);
      unpackRow(out.bytes.data(), out);
      raster.putRow(r, out.samples.data());
    }
  } else {  // Adam7 passes fill the whole image
    out.bytes.resize(row_bytes * out.height);
    out.rows.resize(std::size_t(out.height));
    for (int r = 0; r < out.height; ++r) out.rows[std::size_t(r)] = &out.bytes[row_bytes * r];
    png_read_image(state.png, out.rows.data());
    for (int r = 0; r < out.height; ++r) {
      unpackRow(out.rows[std::size_t(r)], out);
      raster.putRow(r, out.samples.data());
    }
  }
  return true;
}

Raster readPng(const fs::path& file, const Thresholds& t, const ImageFail& bad) {
  PngState state;
  state.file = std::fopen(file.c_str(), "rb");
  if (!state.file) bad("cannot read");
  state.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, pngError, pngWarning);
  if (!state.png) bad("libpng: out of memory");
  state.info = png_create_info_struct(state.png);
  if (!state.info) bad("libpng: out of memory");

  PngBuffers buffers;
  if (!readPngHeader(state, buffers)) bad("corrupt PNG: " + std::string(state.error.data()));
  checkSize(buffers.full_width, buffers.full_height, bad);
  {
    std::error_code ec;
    const std::uintmax_t file_bytes = fs::file_size(file, ec);
    // The filtered rows as stored (a filter byte each); deflate's best ratio is 1032:1.
    const double raw = double(buffers.height) * (double(buffers.source_row_bytes) + 1.0);
    constexpr double kMaxDeflateRatio = 1032.0;
    if (!ec && double(file_bytes) * kMaxDeflateRatio < raw)
      bad("corrupt PNG: the header says " + std::to_string(buffers.width) + " x " +
          std::to_string(buffers.height) + ", more than the " + std::to_string(file_bytes) +
          "-byte file can hold (truncated)");
  }
  Rasteriser raster(buffers.width, buffers.height, buffers.channels, buffers.maxval, t);
  if (!readPngRows(state, buffers, raster)) bad("corrupt PNG: " + std::string(state.error.data()));
  return {buffers.width, buffers.height, raster.takeCells(), raster.takeOccupancy()};
}

Raster readImage(const std::string& source, const fs::path& image, const Thresholds& rule) {
  const ImageFail bad(source, image);
  std::error_code ec;
  if (!fs::exists(image, ec)) bad("file not found");
  if (fs::is_directory(image, ec)) bad("cannot read (a directory)");
  if (!fs::is_regular_file(image, ec)) bad("cannot read (not a regular file)");
  std::array<unsigned char, 8> magic{};
  {
    std::ifstream in(image, std::ios::binary);
    if (!in) bad("cannot read");
    in.read(reinterpret_cast<char*>(magic.data()), magic.size());
    if (in.gcount() == 0) bad("empty file");
  }
  if (magic[0] == 'P' && (magic[1] == '2' || magic[1] == '5'))
    return readPgm(image, rule, bad);
  if (png_sig_cmp(magic.data(), 0, magic.size()) == 0)
    return readPng(image, rule, bad);
  bad("unsupported image format (expected PGM P2/P5 or PNG)");
}

}  // namespace

// --- OccupancyMap ----------------------------------------------------------------------------

OccupancyMap::OccupancyMap(int width, int height, double resolution, Pose2 origin,
                           std::vector<Cell> cells, std::vector<std::int8_t> occupancy)
    : width_(width),
      height_(height),
      resolution_(resolution),
      origin_(std::move(origin)),
      cells_(std::move(cells)),
      occupancy_(std::move(occupancy)) {
  if (width < 0 || height < 0) throw std::invalid_argument("OccupancyMap: negative size");
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    throw std::invalid_argument("OccupancyMap: resolution must be positive and finite");
  if (!origin_.origin.allFinite() || !std::isfinite(origin_.heading))
    throw std::invalid_argument("OccupancyMap: origin must be finite");
  const std::size_t n = std::size_t(width) * std::size_t(height);
  if (cells_.size() != n)
    throw std::invalid_argument("OccupancyMap: cells.size() must be width * height");
  if (occupancy_.empty()) {  // derived from the classes, as trinary map_server would publish
    occupancy_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      occupancy_[i] = cells_[i] == Cell::Free ? 0 : cells_[i] == Cell::Occupied ? 100 : -1;
  }
  if (occupancy_.size() != n)
    throw std::invalid_argument("OccupancyMap: occupancy must be empty or width * height");
}

Cell OccupancyMap::at(int col, int row) const {
  if (col < 0 || row < 0 || col >= width_ || row >= height_) return Cell::Unknown;
  return cells_[std::size_t(row) * std::size_t(width_) + std::size_t(col)];
}

std::int8_t OccupancyMap::occupancy(int col, int row) const {
  if (col < 0 || row < 0 || col >= width_ || row >= height_) return -1;
  return occupancy_[std::size_t(row) * std::size_t(width_) + std::size_t(col)];
}

Vec2 OccupancyMap::cellCentre(int col, int row) const {
  return origin_.apply(Vec2((col + 0.5) * resolution_, (row + 0.5) * resolution_));
}

bool OccupancyMap::cellOf(const Vec2& p_W, int& col, int& row) const {
  const Vec2 p_O = origin_.inverseApply(p_W) / resolution_;  // in cells, in the map frame
  // The negated form also rejects NaN.
  if (!(p_O.x() >= 0.0 && p_O.x() < width_ && p_O.y() >= 0.0 && p_O.y() < height_)) return false;
  col = std::min(static_cast<int>(std::floor(p_O.x())), width_ - 1);
  row = std::min(static_cast<int>(std::floor(p_O.y())), height_ - 1);
  return true;
}

Cell OccupancyMap::atWorld(const Vec2& p_W) const {
  int col = 0, row = 0;
  return cellOf(p_W, col, row) ? at(col, row) : Cell::Unknown;
}

std::vector<Vec2> OccupancyMap::boundaryPoints(bool unknown_is_occupied) const {
  auto blocking = [&](Cell c) {
    return c == Cell::Occupied || (unknown_is_occupied && c == Cell::Unknown);
  };
  // at() is Unknown outside the grid, so a blocking cell on the edge counts only when a free
  // cell inside touches it, and a free cell on the edge adds no point for the outside: keeping
  // the robot inside the grid is the job of the free-space predicate (isFree) and the planner.
  std::vector<Vec2> points;
  for (int row = 0; row < height_; ++row)
    for (int col = 0; col < width_; ++col)
      if (blocking(at(col, row)) &&
          (at(col - 1, row) == Cell::Free || at(col + 1, row) == Cell::Free ||
           at(col, row - 1) == Cell::Free || at(col, row + 1) == Cell::Free))
        points.push_back(cellCentre(col, row));
  return points;
}

Eigen::Vector4d OccupancyMap::bounds() const {
  const double w = width_ * resolution_, h = height_ * resolution_;
  Eigen::Vector4d box(
      std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
      -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity());
  for (const Vec2& corner : {Vec2(0, 0), Vec2(w, 0), Vec2(0, h), Vec2(w, h)}) {
    const Vec2 p = origin_.apply(corner);
    box = Eigen::Vector4d(std::min(box[0], p.x()), std::min(box[1], p.y()), std::max(box[2], p.x()),
                          std::max(box[3], p.y()));
  }
  return box;
}

OccupancyMap readMapImage(const std::string& image_file, double resolution, const Pose2& origin,
                          const PixelRule& rule, const std::string& source) {
  Raster raster = readImage(source, fs::path(image_file), rule);
  return OccupancyMap(raster.width, raster.height, resolution, origin, std::move(raster.cells),
                      std::move(raster.occupancy));
}

}  // namespace pathdeform::maps
