#include "plot.hpp"

#include <cairo-svg.h>
#include <cairo.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <tuple>
#include <unordered_set>
#include <utility>

namespace pathdeform::render::plot {

Color Color::hex(unsigned rgb, double alpha) {
  return {((rgb >> 16) & 0xFFu) / 255.0, ((rgb >> 8) & 0xFFu) / 255.0, (rgb & 0xFFu) / 255.0,
          alpha};
}

Color viridis(double t) {
  // Samples of matplotlib's viridis at t = 0, 1/8, ..., 1, linearly interpolated.
  static constexpr std::array<std::array<double, 3>, 9> kStops{{{0.267, 0.005, 0.329},
                                                                {0.283, 0.141, 0.458},
                                                                {0.254, 0.265, 0.530},
                                                                {0.207, 0.372, 0.553},
                                                                {0.164, 0.471, 0.558},
                                                                {0.128, 0.567, 0.551},
                                                                {0.135, 0.659, 0.518},
                                                                {0.267, 0.749, 0.441},
                                                                {0.478, 0.821, 0.318}}};
  if (!std::isfinite(t)) t = 0.0;
  t = std::clamp(t, 0.0, 1.0) * (kStops.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(t), kStops.size() - 2);
  const double f = t - static_cast<double>(i);
  const auto& a = kStops[i];
  const auto& b = kStops[i + 1];
  return {a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2]), 1.0};
}

// ---------------------------------------------------------------------------------------
// Panel

void Panel::line(std::vector<double> xs, std::vector<double> ys, Stroke stroke, std::string label) {
  Item item;
  item.kind = Item::Kind::Line;
  item.x = std::move(xs);
  item.y = std::move(ys);
  item.stroke = std::move(stroke);
  item.label = std::move(label);
  items_.push_back(std::move(item));
}

void Panel::points(std::vector<double> xs, std::vector<double> ys, Marker marker, double size,
                   Color fill, std::string label, Stroke edge) {
  Item item;
  item.kind = Item::Kind::Points;
  item.x = std::move(xs);
  item.y = std::move(ys);
  item.marker = marker;
  item.size = size;
  item.fill = fill;
  item.stroke = std::move(edge);
  item.label = std::move(label);
  items_.push_back(std::move(item));
}

void Panel::polygon(std::vector<double> xs, std::vector<double> ys, Color fill, Stroke edge,
                    std::string label) {
  Item item;
  item.kind = Item::Kind::Polygon;
  item.x = std::move(xs);
  item.y = std::move(ys);
  item.fill = fill;
  item.stroke = std::move(edge);
  item.label = std::move(label);
  items_.push_back(std::move(item));
}

void Panel::hline(double y_value, Stroke stroke, std::string label) {
  Item item;
  item.kind = Item::Kind::HLine;
  item.y = {y_value};
  item.stroke = std::move(stroke);
  item.label = std::move(label);
  items_.push_back(std::move(item));
}

void Panel::raster(std::shared_ptr<const Raster> image) {
  if (!image || image->empty()) return;
  Item item;
  item.kind = Item::Kind::Raster;
  item.raster = std::move(image);
  items_.push_back(std::move(item));
}

void Panel::legendBox(Color fill, Stroke edge, std::string label) {
  Item item;
  item.kind = Item::Kind::Polygon;
  item.fill = fill;
  item.stroke = std::move(edge);
  item.label = std::move(label);
  item.legend_only = true;
  items_.push_back(std::move(item));
}

// ---------------------------------------------------------------------------------------
// Rasters

Raster cropRaster(const Raster& image, double x0, double y0, double x1, double y1) {
  Raster out;
  if (image.empty() || !(image.resolution > 0.0) || !(x1 >= x0) || !(y1 >= y0)) return out;
  // The rectangle's corners in pixel units of the image frame.
  const double c = std::cos(image.yaw), s = std::sin(image.yaw);
  double u0 = std::numeric_limits<double>::infinity(), v0 = u0, u1 = -u0, v1 = -u0;
  for (const auto& [px, py] : {std::pair{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}) {
    const double dx = px - image.x, dy = py - image.y;
    const double u = (c * dx + s * dy) / image.resolution,
                 v = (-s * dx + c * dy) / image.resolution;
    u0 = std::min(u0, u);
    u1 = std::max(u1, u);
    v0 = std::min(v0, v);
    v1 = std::max(v1, v);
  }
  if (!std::isfinite(u0) || !std::isfinite(u1) || !std::isfinite(v0) || !std::isfinite(v1)) {
    return out;
  }
  auto clampIndex = [](double v, int hi) {
    return static_cast<int>(std::clamp(v, 0.0, static_cast<double>(hi)));
  };
  const int c0 = clampIndex(std::floor(u0) - 1.0, image.width);
  const int c1 = clampIndex(std::ceil(u1) + 1.0, image.width);
  const int r0 = clampIndex(std::floor(v0) - 1.0, image.height);
  const int r1 = clampIndex(std::ceil(v1) + 1.0, image.height);
  if (c1 <= c0 || r1 <= r0) return out;
  out.width = c1 - c0;
  out.height = r1 - r0;
  out.yaw = image.yaw;
  out.resolution = image.resolution;
  out.x = image.x + image.resolution * (c * c0 - s * r0);
  out.y = image.y + image.resolution * (s * c0 + c * r0);
  out.rgb.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height));
  for (int r = 0; r < out.height; ++r) {
    const auto* src = image.rgb.data() + static_cast<std::size_t>(r0 + r) * image.width + c0;
    std::copy(src, src + out.width, out.rgb.begin() + static_cast<std::ptrdiff_t>(r) * out.width);
  }
  return out;
}

namespace {

/// An RGB24 Cairo surface of the raster, its bottom row last. The caller destroys it.
cairo_surface_t* rasterSurface(const Raster& image) {
  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.width, image.height);
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) return surface;
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int v = 0; v < image.height; ++v) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(v) * stride);
    const auto* src =
        image.rgb.data() + static_cast<std::size_t>(image.height - 1 - v) * image.width;
    for (int u = 0; u < image.width; ++u) row[u] = 0xFF000000u | (src[u] & 0xFFFFFFu);
  }
  cairo_surface_mark_dirty(surface);
  return surface;
}

cairo_status_t appendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

std::string rasterPng(const Raster& image) {
  if (image.empty() || image.rgb.size() != static_cast<std::size_t>(image.width) *
                                               static_cast<std::size_t>(image.height)) {
    throw std::runtime_error("rasterPng: empty or inconsistent raster");
  }
  cairo_surface_t* surface = rasterSurface(image);
  std::string png;
  cairo_status_t status = cairo_surface_status(surface);
  if (status == CAIRO_STATUS_SUCCESS) {
    status = cairo_surface_write_to_png_stream(surface, appendToString, &png);
  }
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(std::string("rasterPng: ") + cairo_status_to_string(status));
  }
  return png;
}

// ---------------------------------------------------------------------------------------
// Files

// ---------------------------------------------------------------------------------------
// Ticks

std::vector<double> niceTicks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) return ticks;
  const double raw = (hi - lo) / std::max(target, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  const double step = (norm < 1.5 ? 1.0 : norm < 3.0 ? 2.0 : norm < 7.0 ? 5.0 : 10.0) * mag;
  if (!(step > 0.0) || !std::isfinite(step)) return ticks;
  for (double k = std::ceil(lo / step - 1e-9); ticks.size() < 1000; k += 1.0) {
    double v = k * step;
    if (v > hi + step * 1e-9) break;
    if (std::abs(v) < step * 1e-9) v = 0.0;
    ticks.push_back(v);
  }
  return ticks;
}

std::string formatTick(double v, double step) {
  char buf[64];
  step = std::abs(step);
  if (!(step > 0.0) || !std::isfinite(step)) step = std::max(std::abs(v), 1.0);
  if (std::abs(v) < step * 1e-6) return "0";
  const double big = std::max(std::abs(v), step);
  if (step >= 1e-3 && big < 1e6) {
    const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
  }
  const int digits = std::max(
      0, static_cast<int>(std::floor(std::log10(std::abs(v))) - std::floor(std::log10(step))));
  std::snprintf(buf, sizeof buf, "%.*e", std::min(digits, 10), v);
  // "4.0e-06" -> "4.0e-6"
  std::string s = buf;
  const auto e = s.find('e');
  if (e != std::string::npos) {
    std::string mant = s.substr(0, e);
    std::string ex = s.substr(e + 1);
    const bool neg = !ex.empty() && ex[0] == '-';
    if (!ex.empty() && (ex[0] == '-' || ex[0] == '+')) ex.erase(0, 1);
    while (ex.size() > 1 && ex[0] == '0') ex.erase(0, 1);
    s = mant + "e" + (neg ? "-" : "") + ex;
  }
  return s;
}

// ---------------------------------------------------------------------------------------
// Drawing

namespace {

constexpr const char* kFont = "sans";
constexpr double kTickFont = 15.0;
constexpr double kLabelFont = 17.0;
constexpr double kTitleFont = 18.0;
constexpr double kFigureTitleFont = 22.0;
constexpr double kLegendFont = 15.0;
constexpr double kTickLength = 6.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Rect {
  double x = 0, y = 0, w = 0, h = 0;
};

void setColor(cairo_t* cr, const Color& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

void setStroke(cairo_t* cr, const Stroke& s) {
  setColor(cr, s.color);
  cairo_set_line_width(cr, s.width);
  cairo_set_dash(cr, s.dash.empty() ? nullptr : s.dash.data(), static_cast<int>(s.dash.size()),
                 0.0);
}

void setFont(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double textWidth(cairo_t* cr, const std::string& text, double size, bool bold = false) {
  setFont(cr, size, bold);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  return ext.x_advance;
}

/// Draws text with its anchor at (x, y): ha 0 left .. 1 right, va 0 top .. 1 bottom.
void drawText(cairo_t* cr, const std::string& text, double x, double y, double size, double ha,
              double va, const Color& color = palette::kBlack, bool bold = false) {
  if (text.empty() || !std::isfinite(x) || !std::isfinite(y)) return;
  setFont(cr, size, bold);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  cairo_font_extents_t fext;
  cairo_font_extents(cr, &fext);
  const double height = fext.ascent + fext.descent;
  setColor(cr, color);
  cairo_move_to(cr, x - ha * ext.x_advance, y - va * height + fext.ascent);
  cairo_show_text(cr, text.c_str());
  cairo_new_path(cr);
}

double fontHeight(cairo_t* cr, double size) {
  setFont(cr, size);
  cairo_font_extents_t fext;
  cairo_font_extents(cr, &fext);
  return fext.ascent + fext.descent;
}

/// A tick label, with an optional superscript (log axes: "10" and "-3").
struct TickLabel {
  std::string base, sup;
};

double tickLabelWidth(cairo_t* cr, const TickLabel& t) {
  double w = textWidth(cr, t.base, kTickFont);
  if (!t.sup.empty()) w += textWidth(cr, t.sup, kTickFont * 0.72) + 1.0;
  return w;
}

void drawTickLabel(cairo_t* cr, const TickLabel& t, double x, double y, double ha, double va) {
  const double w = tickLabelWidth(cr, t);
  const double x0 = x - ha * w;
  drawText(cr, t.base, x0, y, kTickFont, 0.0, va);
  if (!t.sup.empty()) {
    const double bw = textWidth(cr, t.base, kTickFont);
    drawText(cr, t.sup, x0 + bw + 1.0, y - 0.35 * kTickFont, kTickFont * 0.72, 0.0, va);
  }
}

/// Data to pixels along one axis. lo, hi are in transformed units (log10 for log axes).
struct AxisMap {
  Scale scale = Scale::Linear;
  bool integer = false;
  double lo = 0.0, hi = 1.0;
  double p0 = 0.0, p1 = 1.0;  ///< pixel positions of lo and hi

  double transform(double v) const {
    if (scale == Scale::Log) return v > 0.0 ? std::log10(v) : kNaN;
    return v;
  }
  double toPixel(double v) const { return fromTransformed(transform(v)); }
  double fromTransformed(double t) const {
    if (!std::isfinite(t)) return kNaN;
    return p0 + (t - lo) / (hi - lo) * (p1 - p0);
  }
};

struct Tick {
  double t = 0.0;  ///< transformed position
  TickLabel label;
  bool major = true;
};

std::vector<Tick> computeTicks(const AxisMap& a, int target) {
  std::vector<Tick> ticks;
  if (a.scale == Scale::Log) {
    const double d0 = std::ceil(a.lo - 1e-9), d1 = std::floor(a.hi + 1e-9);
    const int decades = static_cast<int>(d1 - d0) + 1;
    if (decades >= 2) {
      const int every = std::max(1, (decades + target - 1) / std::max(target, 1));
      for (double d = d0; d <= d1 + 1e-9; d += 1.0) {
        const int e = static_cast<int>(std::lround(d));
        if ((e - static_cast<int>(d0)) % every != 0) continue;
        ticks.push_back({d, {"10", std::to_string(e)}, true});
      }
      if (every == 1 && decades <= 8) {
        for (double d = std::floor(a.lo); d <= a.hi; d += 1.0) {
          for (int m = 2; m <= 9; ++m) {
            const double t = d + std::log10(static_cast<double>(m));
            if (t > a.lo && t < a.hi) ticks.push_back({t, {}, false});
          }
        }
      }
      return ticks;
    }
    // Less than two decades: linear ticks of the values.
    const double vlo = std::pow(10.0, a.lo), vhi = std::pow(10.0, a.hi);
    const auto values = niceTicks(vlo, vhi, target);
    const double step = values.size() > 1 ? values[1] - values[0] : vhi - vlo;
    for (double v : values) {
      if (v > 0.0) ticks.push_back({std::log10(v), {formatTick(v, step), {}}, true});
    }
    return ticks;
  }
  auto values = niceTicks(a.lo, a.hi, target);
  double step = values.size() > 1 ? values[1] - values[0] : a.hi - a.lo;
  if (a.integer && step < 1.0) {
    values.clear();
    for (double v = std::ceil(a.lo); v <= a.hi && values.size() < 1000; v += 1.0) {
      values.push_back(v);
    }
    step = 1.0;
  }
  for (double v : values) ticks.push_back({v, {formatTick(v, step), {}}, true});
  return ticks;
}

/// Range of the finite transformed data of one axis.
struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
};

/// Finite (x, y) pairs of an item, in transformed units.
template <class F>
void forEachPoint(const Item& item, const AxisMap& xm, const AxisMap& ym, F&& f) {
  const std::size_t n = std::min(item.x.size(), item.y.size());
  for (std::size_t i = 0; i < n; ++i) {
    const double tx = xm.transform(item.x[i]), ty = ym.transform(item.y[i]);
    if (std::isfinite(tx) && std::isfinite(ty)) f(tx, ty);
  }
}

/// Turns a data range into a displayed range: fixed limits, degenerate spans, padding.
void finishRange(const Axis& axis, Range r, double pad_fraction, double& lo, double& hi) {
  const bool log = axis.scale == Scale::Log;
  const double fixed_lo = log ? (axis.min > 0 ? std::log10(axis.min) : kNaN) : axis.min;
  const double fixed_hi = log ? (axis.max > 0 ? std::log10(axis.max) : kNaN) : axis.max;
  if (!r.valid()) {
    r.lo = log ? 0.0 : 0.0;
    r.hi = 1.0;
  }
  if (std::isfinite(fixed_lo)) r.lo = std::min(fixed_lo, std::isfinite(fixed_hi) ? fixed_hi : r.hi);
  if (std::isfinite(fixed_hi)) r.hi = std::max(fixed_hi, r.lo);
  double span = r.hi - r.lo;
  const double scale = std::max(std::abs(r.lo), std::abs(r.hi));
  if (log) {
    if (span < 1e-9) {
      r.lo -= 0.5;
      r.hi += 0.5;
    }
  } else if (span < 1e-12 || span < 1e-9 * scale) {
    // A constant (or round-off-only) signal: show it in a sensible window.
    const double half = scale > 1e-12 ? 0.1 * scale : 1.0;
    const double c = scale > 1e-12 ? 0.5 * (r.lo + r.hi) : 0.0;
    if (!std::isfinite(fixed_lo)) r.lo = c - half;
    if (!std::isfinite(fixed_hi)) r.hi = c + half;
    if (!(r.hi > r.lo)) r.hi = r.lo + 1.0;
  }
  span = r.hi - r.lo;
  lo = std::isfinite(fixed_lo) ? r.lo : r.lo - pad_fraction * span;
  hi = std::isfinite(fixed_hi) ? r.hi : r.hi + pad_fraction * span;
}

struct LegendEntry {
  const Item* item;
};

/// True when the item has something finite to draw.
bool drawable(const Item& item, Scale xs, Scale ys) {
  if (item.legend_only) return true;
  if (item.kind == Item::Kind::Raster) {
    return item.raster && !item.raster->empty() && xs == Scale::Linear && ys == Scale::Linear;
  }
  const AxisMap xm{xs}, ym{ys};
  if (item.kind == Item::Kind::HLine) {
    return !item.y.empty() && std::isfinite(ym.transform(item.y[0]));
  }
  bool found = false;
  forEachPoint(item, xm, ym, [&](double, double) { found = true; });
  return found;
}

/// One entry per distinct label among the drawable items.
std::vector<LegendEntry> legendEntries(const Panel& panel) {
  std::vector<LegendEntry> entries;
  for (const auto& item : panel.items()) {
    if (item.label.empty() || !drawable(item, panel.x.scale, panel.y.scale)) continue;
    const bool seen = std::any_of(entries.begin(), entries.end(), [&](const LegendEntry& e) {
      return e.item->label == item.label;
    });
    if (!seen) entries.push_back({&item});
  }
  return entries;
}

void markerPath(cairo_t* cr, Marker m, double cx, double cy, double size) {
  const double r = 0.5 * size;
  switch (m) {
    case Marker::Circle:
      cairo_new_sub_path(cr);
      cairo_arc(cr, cx, cy, r, 0.0, 2.0 * M_PI);
      break;
    case Marker::Square:
      cairo_rectangle(cr, cx - r, cy - r, 2 * r, 2 * r);
      break;
    case Marker::Diamond:
      cairo_move_to(cr, cx, cy - 1.25 * r);
      cairo_line_to(cr, cx + 1.25 * r, cy);
      cairo_line_to(cr, cx, cy + 1.25 * r);
      cairo_line_to(cr, cx - 1.25 * r, cy);
      cairo_close_path(cr);
      break;
    case Marker::Triangle:
      cairo_move_to(cr, cx, cy - 1.2 * r);
      cairo_line_to(cr, cx + 1.1 * r, cy + 0.8 * r);
      cairo_line_to(cr, cx - 1.1 * r, cy + 0.8 * r);
      cairo_close_path(cr);
      break;
    case Marker::Cross:
      cairo_move_to(cr, cx - r, cy - r);
      cairo_line_to(cr, cx + r, cy + r);
      cairo_move_to(cr, cx - r, cy + r);
      cairo_line_to(cr, cx + r, cy - r);
      break;
  }
}

void drawMarker(cairo_t* cr, const Item& item, double cx, double cy) {
  markerPath(cr, item.marker, cx, cy, item.size);
  if (item.marker == Marker::Cross) {
    setStroke(cr, {item.fill, std::max(1.5, item.stroke.width), {}});
    cairo_stroke(cr);
    return;
  }
  setColor(cr, item.fill);
  if (item.stroke.width > 0.0) {
    cairo_fill_preserve(cr);
    setStroke(cr, {item.stroke.color, item.stroke.width, {}});
    cairo_stroke(cr);
  } else {
    cairo_fill(cr);
  }
}

/// The part of the raster inside the plot area, pixel edges sharp (nearest filter).
void drawRaster(cairo_t* cr, const Raster& full, const AxisMap& xm, const AxisMap& ym) {
  if (xm.scale != Scale::Linear || ym.scale != Scale::Linear) return;
  const Raster image = cropRaster(full, xm.lo, ym.lo, xm.hi, ym.hi);
  if (image.empty()) return;
  cairo_surface_t* surface = rasterSurface(image);
  if (cairo_surface_status(surface) == CAIRO_STATUS_SUCCESS) {
    const double sx = (xm.p1 - xm.p0) / (xm.hi - xm.lo), sy = (ym.p1 - ym.p0) / (ym.hi - ym.lo);
    cairo_save(cr);
    // data -> device, then the raster's frame, then its pixels (surface row 0 at the top).
    cairo_translate(cr, xm.p0 - xm.lo * sx, ym.p0 - ym.lo * sy);
    cairo_scale(cr, sx, sy);
    cairo_translate(cr, image.x, image.y);
    cairo_rotate(cr, image.yaw);
    cairo_scale(cr, image.resolution, image.resolution);
    cairo_translate(cr, 0.0, image.height);
    cairo_scale(cr, 1.0, -1.0);
    cairo_set_source_surface(cr, surface, 0.0, 0.0);
    cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
    cairo_pattern_set_extend(cairo_get_source(cr), CAIRO_EXTEND_PAD);
    cairo_rectangle(cr, 0.0, 0.0, image.width, image.height);
    cairo_fill(cr);
    cairo_restore(cr);
  }
  cairo_surface_destroy(surface);
}

void drawItem(cairo_t* cr, const Item& item, const AxisMap& xm, const AxisMap& ym,
              const Rect& plot) {
  if (item.legend_only) return;
  const std::size_t n = std::min(item.x.size(), item.y.size());
  switch (item.kind) {
    case Item::Kind::Raster:
      if (item.raster) drawRaster(cr, *item.raster, xm, ym);
      break;
    case Item::Kind::Line: {
      bool pen = false;
      for (std::size_t i = 0; i < n; ++i) {
        const double px = xm.toPixel(item.x[i]), py = ym.toPixel(item.y[i]);
        if (!std::isfinite(px) || !std::isfinite(py)) {
          pen = false;
          continue;
        }
        if (pen) {
          cairo_line_to(cr, px, py);
        } else {
          cairo_move_to(cr, px, py);
          pen = true;
        }
      }
      setStroke(cr, item.stroke);
      cairo_stroke(cr);
      break;
    }
    case Item::Kind::Points: {
      // Only markers inside the plot area, each device pixel at most once: a dense scan
      // costs what the picture shows, not what the scan holds.
      std::unordered_set<std::uint64_t> pixels;
      auto wanted = [&](double px, double py) {
        if (!std::isfinite(px) || !std::isfinite(py) || px < plot.x - item.size ||
            px > plot.x + plot.w + item.size || py < plot.y - item.size ||
            py > plot.y + plot.h + item.size) {
          return false;
        }
        if (n < 2) return true;
        const auto ix = static_cast<std::uint64_t>(static_cast<std::uint32_t>(
            static_cast<std::int32_t>(std::floor(px))));
        const auto iy = static_cast<std::uint64_t>(static_cast<std::uint32_t>(
            static_cast<std::int32_t>(std::floor(py))));
        return pixels.insert((ix << 32) | iy).second;
      };
      if (item.stroke.width <= 0.0 && item.marker != Marker::Cross) {
        // Fill-only markers: one path for all of them (a few bytes per marker in an SVG
        // instead of a whole element each).
        for (std::size_t i = 0; i < n; ++i) {
          const double px = xm.toPixel(item.x[i]), py = ym.toPixel(item.y[i]);
          if (wanted(px, py)) markerPath(cr, item.marker, px, py, item.size);
        }
        setColor(cr, item.fill);
        cairo_fill(cr);
        break;
      }
      for (std::size_t i = 0; i < n; ++i) {
        const double px = xm.toPixel(item.x[i]), py = ym.toPixel(item.y[i]);
        if (wanted(px, py)) drawMarker(cr, item, px, py);
      }
      break;
    }
    case Item::Kind::Polygon: {
      int count = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double px = xm.toPixel(item.x[i]), py = ym.toPixel(item.y[i]);
        if (!std::isfinite(px) || !std::isfinite(py)) continue;
        if (count++ == 0) {
          cairo_move_to(cr, px, py);
        } else {
          cairo_line_to(cr, px, py);
        }
      }
      if (count < 2) {
        cairo_new_path(cr);
        break;
      }
      cairo_close_path(cr);
      if (item.fill.a > 0.0) {
        setColor(cr, item.fill);
        cairo_fill_preserve(cr);
      }
      if (item.stroke.width > 0.0) {
        setStroke(cr, item.stroke);
        cairo_stroke(cr);
      } else {
        cairo_new_path(cr);
      }
      break;
    }
    case Item::Kind::HLine: {
      const double py = item.y.empty() ? kNaN : ym.toPixel(item.y[0]);
      if (!std::isfinite(py)) break;
      cairo_move_to(cr, plot.x, py);
      cairo_line_to(cr, plot.x + plot.w, py);
      setStroke(cr, item.stroke);
      cairo_stroke(cr);
      break;
    }
  }
}

constexpr double kLegendPad = 8.0;
constexpr double kLegendSample = 36.0;

double legendRowHeight(cairo_t* cr) { return fontHeight(cr, kLegendFont) + 6.0; }

std::pair<double, double> legendSize(cairo_t* cr, const std::vector<LegendEntry>& entries) {
  double text = 0.0;
  for (const auto& e : entries) text = std::max(text, textWidth(cr, e.item->label, kLegendFont));
  return {2 * kLegendPad + kLegendSample + 8.0 + text,
          2 * kLegendPad + legendRowHeight(cr) * static_cast<double>(entries.size())};
}

void drawLegendSample(cairo_t* cr, const Item& item, double x, double cy) {
  switch (item.kind) {
    case Item::Kind::Line:
    case Item::Kind::HLine: {
      Stroke s = item.stroke;
      s.width = std::min(s.width, 4.0);
      cairo_move_to(cr, x, cy);
      cairo_line_to(cr, x + kLegendSample, cy);
      setStroke(cr, s);
      cairo_stroke(cr);
      break;
    }
    case Item::Kind::Points: {
      Item m = item;
      m.size = std::clamp(item.size, 5.0, 12.0);
      drawMarker(cr, m, x + 0.5 * kLegendSample, cy);
      break;
    }
    case Item::Kind::Raster:
      break;
    case Item::Kind::Polygon:
      cairo_rectangle(cr, x + 4.0, cy - 7.0, kLegendSample - 8.0, 14.0);
      if (item.fill.a > 0.0) {
        setColor(cr, item.fill);
        cairo_fill_preserve(cr);
      }
      if (item.stroke.width > 0.0) {
        Stroke s = item.stroke;
        s.width = std::min(s.width, 2.5);
        setStroke(cr, s);
        cairo_stroke(cr);
      } else {
        cairo_new_path(cr);
      }
      break;
  }
}

void drawLegend(cairo_t* cr, const std::vector<LegendEntry>& entries, double x, double y,
                bool framed) {
  if (entries.empty()) return;
  const auto [w, h] = legendSize(cr, entries);
  if (framed) {
    cairo_rectangle(cr, x, y, w, h);
    setColor(cr, Color{1, 1, 1, 0.88});
    cairo_fill_preserve(cr);
    setStroke(cr, {Color{0.6, 0.6, 0.6}, 1.0, {}});
    cairo_stroke(cr);
  }
  const double row = legendRowHeight(cr);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double cy = y + kLegendPad + (static_cast<double>(i) + 0.5) * row;
    drawLegendSample(cr, *entries[i].item, x + kLegendPad, cy);
    drawText(cr, entries[i].item->label, x + kLegendPad + kLegendSample + 8.0, cy, kLegendFont, 0.0,
             0.5);
  }
}

/// Where everything of a panel goes, computed before drawing.
struct PanelLayout {
  Rect plot;
  AxisMap xm, ym;
  std::vector<Tick> xticks, yticks;
  bool any = false;               ///< something finite to draw
  double data_w = 0, data_h = 0;  ///< padded data spans before the equal-aspect widening
  std::vector<LegendEntry> legend;
  double legend_w = 0, legend_h = 0;
  std::array<std::pair<double, double>, 4> corners{};  ///< legend candidates
  std::array<long, 4> covered{};                       ///< data points under each
};

constexpr double kLegendMargin = 10.0;

/// Counts data points (and points along lines) under each candidate legend box.
void legendCoverage(const Panel& panel, PanelLayout& L) {
  const double m = kLegendMargin, w = L.legend_w, h = L.legend_h;
  const Rect& plot = L.plot;
  L.corners = {{{plot.x + plot.w - m - w, plot.y + m},
                {plot.x + m, plot.y + m},
                {plot.x + plot.w - m - w, plot.y + plot.h - m - h},
                {plot.x + m, plot.y + plot.h - m - h}}};
  L.covered = {};
  auto count = [&](double px, double py) {
    for (std::size_t c = 0; c < 4; ++c) {
      const auto [lx, ly] = L.corners[c];
      if (px >= lx - 4 && px <= lx + w + 4 && py >= ly - 4 && py <= ly + h + 4) ++L.covered[c];
    }
  };
  for (const auto& item : panel.items()) {
    if (item.kind == Item::Kind::HLine) {
      const double py = item.y.empty() ? kNaN : L.ym.toPixel(item.y[0]);
      if (!std::isfinite(py)) continue;
      for (double px = plot.x; px <= plot.x + plot.w; px += 8.0) count(px, py);
      continue;
    }
    const std::size_t n = std::min(item.x.size(), item.y.size());
    double prev_x = kNaN, prev_y = kNaN;
    for (std::size_t i = 0; i < n; ++i) {
      const double px = L.xm.toPixel(item.x[i]), py = L.ym.toPixel(item.y[i]);
      if (!std::isfinite(px) || !std::isfinite(py)) {
        prev_x = kNaN;
        continue;
      }
      // Lines also count where they pass between far-apart samples.
      if (item.kind != Item::Kind::Points && std::isfinite(prev_x)) {
        const double d = std::hypot(px - prev_x, py - prev_y);
        const int steps = std::min(200, static_cast<int>(d / 8.0));
        for (int k = 1; k < steps; ++k) {
          const double f = static_cast<double>(k) / steps;
          count(prev_x + f * (px - prev_x), prev_y + f * (py - prev_y));
        }
      }
      count(px, py);
      prev_x = px;
      prev_y = py;
    }
  }
}

PanelLayout layoutPanel(cairo_t* cr, const Panel& panel, const Rect& cell, bool inner_legend,
                        double min_left = 0.0) {
  PanelLayout L;
  L.xm.scale = panel.x.scale;
  L.ym.scale = panel.y.scale;
  L.xm.integer = panel.x.integer;
  L.ym.integer = panel.y.integer;
  // Data ranges in transformed units.
  Range rx, ry;
  for (const auto& item : panel.items()) {
    if (item.kind == Item::Kind::HLine) {
      if (!item.y.empty()) ry.add(L.ym.transform(item.y[0]));
      continue;
    }
    if (item.kind == Item::Kind::Raster) {
      L.any = L.any || drawable(item, panel.x.scale, panel.y.scale);
      continue;
    }
    forEachPoint(item, L.xm, L.ym, [&](double tx, double ty) {
      rx.add(tx);
      ry.add(ty);
      L.any = true;
    });
  }
  const double pad = panel.equal_aspect ? 0.03 : 0.04;
  double xlo, xhi, ylo, yhi;
  finishRange(panel.x, rx, pad, xlo, xhi);
  finishRange(panel.y, ry, pad, ylo, yhi);
  L.data_w = xhi - xlo;
  L.data_h = yhi - ylo;

  if (inner_legend && panel.legend != Legend::None && L.any) L.legend = legendEntries(panel);
  if (!L.legend.empty()) std::tie(L.legend_w, L.legend_h) = legendSize(cr, L.legend);

  const double title_h = panel.title.empty() ? 0.0 : fontHeight(cr, kTitleFont) + 10.0;
  const double tick_h = fontHeight(cr, kTickFont);
  const double label_h = fontHeight(cr, kLabelFont);
  const double top = cell.y + 10.0 + title_h;
  const double bottom = cell.y + cell.h - (kTickLength + 4.0 + tick_h + 8.0 + label_h + 8.0);
  const double right = cell.x + cell.w - 24.0;
  double ylabel_w = 0.0;
  bool headroom_added = false;
  for (int pass = 0; pass < 5; ++pass) {
    const double left =
        cell.x + std::max(min_left, 10.0 + (panel.y.label.empty() ? 0.0 : label_h + 10.0) +
                                        ylabel_w + 6.0 + kTickLength);
    Rect& plot = L.plot;
    plot = {left, top, std::max(right - left, 10.0), std::max(bottom - top, 10.0)};
    AxisMap& xm = L.xm;
    AxisMap& ym = L.ym;
    xm.lo = xlo;
    xm.hi = xhi;
    ym.lo = ylo;
    ym.hi = yhi;
    if (panel.equal_aspect) {
      // Same data units per pixel on both axes: widen the tighter axis about its centre.
      const double u = std::max((xm.hi - xm.lo) / plot.w, (ym.hi - ym.lo) / plot.h);
      const double cx = 0.5 * (xm.lo + xm.hi), cy = 0.5 * (ym.lo + ym.hi);
      xm.lo = cx - 0.5 * u * plot.w;
      xm.hi = cx + 0.5 * u * plot.w;
      ym.lo = cy - 0.5 * u * plot.h;
      ym.hi = cy + 0.5 * u * plot.h;
    }
    xm.p0 = plot.x;
    xm.p1 = plot.x + plot.w;
    ym.p0 = plot.y + plot.h;
    ym.p1 = plot.y;

    // A legend that would hide data in every corner gets room above the data instead.
    if (!L.legend.empty() && !headroom_added) {
      legendCoverage(panel, L);
      const long least = *std::min_element(L.covered.begin(), L.covered.end());
      const double room = L.legend_h + 2.0 * kLegendMargin;
      if (least > 0 && !std::isfinite(panel.y.max) && room < 0.6 * plot.h) {
        yhi += (yhi - ylo) * room / (plot.h - room);
        headroom_added = true;
        continue;
      }
    }

    // Fewer ticks until the x labels do not collide.
    for (int target = std::max(3, static_cast<int>(plot.w / 110.0)); target >= 2; --target) {
      L.xticks = computeTicks(xm, target);
      double widest = 0.0, spacing = plot.w;
      double prev = kNaN;
      for (const auto& t : L.xticks) {
        if (!t.major) continue;
        widest = std::max(widest, tickLabelWidth(cr, t.label));
        const double px = xm.fromTransformed(t.t);
        if (std::isfinite(prev)) spacing = std::min(spacing, px - prev);
        prev = px;
      }
      if (widest + 14.0 < spacing) break;
    }
    L.yticks = computeTicks(ym, std::max(3, static_cast<int>(plot.h / 60.0)));
    double widest = 0.0;
    for (const auto& t : L.yticks) widest = std::max(widest, tickLabelWidth(cr, t.label));
    if (std::abs(widest - ylabel_w) < 0.5) break;
    ylabel_w = widest;
  }
  if (!L.legend.empty()) legendCoverage(panel, L);
  return L;
}

/// Layout and drawing of one panel inside `cell`.
void drawPanel(cairo_t* cr, const Panel& panel, const Rect& cell, bool inner_legend,
               double min_left) {
  const PanelLayout L = layoutPanel(cr, panel, cell, inner_legend, min_left);
  const Rect& plot = L.plot;
  const AxisMap& xm = L.xm;
  const AxisMap& ym = L.ym;

  // Grid.
  cairo_save(cr);
  setStroke(cr, {Color{0.88, 0.88, 0.88}, 1.0, {}});
  for (const auto& t : L.xticks) {
    if (!t.major) continue;
    const double px = std::round(xm.fromTransformed(t.t)) + 0.5;
    cairo_move_to(cr, px, plot.y);
    cairo_line_to(cr, px, plot.y + plot.h);
  }
  for (const auto& t : L.yticks) {
    if (!t.major) continue;
    const double py = std::round(ym.fromTransformed(t.t)) + 0.5;
    cairo_move_to(cr, plot.x, py);
    cairo_line_to(cr, plot.x + plot.w, py);
  }
  cairo_stroke(cr);
  cairo_restore(cr);

  // Items, clipped to the plot area.
  cairo_save(cr);
  cairo_rectangle(cr, plot.x, plot.y, plot.w, plot.h);
  cairo_clip(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const auto& item : panel.items()) drawItem(cr, item, xm, ym, plot);
  cairo_restore(cr);

  if (!L.any && !panel.empty_message.empty()) {
    const double w = textWidth(cr, panel.empty_message, kLabelFont) + 16.0;
    const double h = fontHeight(cr, kLabelFont) + 8.0;
    cairo_rectangle(cr, plot.x + 0.5 * (plot.w - w), plot.y + 0.5 * (plot.h - h), w, h);
    setColor(cr, Color{1, 1, 1, 1});
    cairo_fill(cr);
    drawText(cr, panel.empty_message, plot.x + 0.5 * plot.w, plot.y + 0.5 * plot.h, kLabelFont, 0.5,
             0.5, palette::kGrey);
  }

  // Frame, ticks, tick labels.
  setStroke(cr, {palette::kBlack, 1.0, {}});
  cairo_rectangle(cr, std::round(plot.x) + 0.5, std::round(plot.y) + 0.5, std::round(plot.w),
                  std::round(plot.h));
  cairo_stroke(cr);
  for (const auto& t : L.xticks) {
    const double px = std::round(xm.fromTransformed(t.t)) + 0.5;
    const double len = t.major ? kTickLength : 0.6 * kTickLength;
    cairo_move_to(cr, px, plot.y + plot.h);
    cairo_line_to(cr, px, plot.y + plot.h + len);
    setStroke(cr, {palette::kBlack, 1.0, {}});
    cairo_stroke(cr);
    if (t.major) drawTickLabel(cr, t.label, px, plot.y + plot.h + kTickLength + 4.0, 0.5, 0.0);
  }
  for (const auto& t : L.yticks) {
    const double py = std::round(ym.fromTransformed(t.t)) + 0.5;
    const double len = t.major ? kTickLength : 0.6 * kTickLength;
    cairo_move_to(cr, plot.x - len, py);
    cairo_line_to(cr, plot.x, py);
    setStroke(cr, {palette::kBlack, 1.0, {}});
    cairo_stroke(cr);
    if (t.major) drawTickLabel(cr, t.label, plot.x - kTickLength - 4.0, py, 1.0, 0.5);
  }

  // Axis labels and title.
  drawText(cr, panel.x.label, plot.x + 0.5 * plot.w, cell.y + cell.h - 8.0, kLabelFont, 0.5, 1.0);
  if (!panel.y.label.empty()) {
    cairo_save(cr);
    cairo_translate(cr, cell.x + 10.0, plot.y + 0.5 * plot.h);
    cairo_rotate(cr, -0.5 * M_PI);
    drawText(cr, panel.y.label, 0.0, 0.0, kLabelFont, 0.5, 0.0);
    cairo_restore(cr);
  }
  drawText(cr, panel.title, plot.x + 0.5 * plot.w, cell.y + 8.0, kTitleFont, 0.5, 0.0,
           palette::kBlack, true);

  // Legend inside, in the corner hiding the fewest data points (upper right on ties).
  if (L.legend.empty()) return;
  const auto best = static_cast<std::size_t>(
      std::distance(L.covered.begin(), std::min_element(L.covered.begin(), L.covered.end())));
  drawLegend(cr, L.legend, L.corners[best].first, L.corners[best].second, true);
}

/// The figure's title height, side legend and the cell of every panel.
struct FigureLayout {
  std::vector<LegendEntry> side_entries;
  double side_x = 0, side_y = 0;
  std::vector<Rect> cells;
};

FigureLayout layoutFigure(cairo_t* cr, const Figure& fig) {
  FigureLayout F;
  Rect area{0.0, 0.0, static_cast<double>(fig.width()), static_cast<double>(fig.height())};
  if (!fig.title.empty()) {
    const double h = fontHeight(cr, kFigureTitleFont) + 18.0;
    area.y += h;
    area.h -= h;
  }
  const int side = fig.side_legend_panel;
  if (side >= 0 && side < static_cast<int>(fig.panels().size())) {
    F.side_entries = legendEntries(fig.panels()[static_cast<std::size_t>(side)]);
  }
  if (!F.side_entries.empty()) {
    const double side_w = legendSize(cr, F.side_entries).first + 16.0;
    area.w -= side_w;
    F.side_x = area.x + area.w + 4.0;
    F.side_y = area.y + 10.0 + fontHeight(cr, kTitleFont) + 10.0;
  }
  const double cw = area.w / fig.cols(), ch = area.h / fig.rows();
  for (int r = 0; r < fig.rows(); ++r) {
    for (int c = 0; c < fig.cols(); ++c)
      F.cells.push_back({area.x + c * cw, area.y + r * ch, cw, ch});
  }
  return F;
}

void drawFigure(cairo_t* cr, const Figure& fig) {
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);
  drawText(cr, fig.title, fig.width() * 0.5, 12.0, kFigureTitleFont, 0.5, 0.0, palette::kBlack,
           true);
  const FigureLayout F = layoutFigure(cr, fig);
  // Panels of a column share their left edge when asked (a common time axis).
  std::vector<double> min_left(static_cast<std::size_t>(fig.cols()), 0.0);
  if (fig.align_columns) {
    for (std::size_t i = 0; i < fig.panels().size(); ++i) {
      const auto& panel = fig.panels()[i];
      if (!panel.visible) continue;
      const PanelLayout L = layoutPanel(cr, panel, F.cells[i], F.side_entries.empty());
      auto& m = min_left[i % static_cast<std::size_t>(fig.cols())];
      m = std::max(m, L.plot.x - F.cells[i].x);
    }
  }
  for (std::size_t i = 0; i < fig.panels().size(); ++i) {
    const auto& panel = fig.panels()[i];
    // With a shared legend strip, no panel repeats it inside.
    if (panel.visible) {
      drawPanel(cr, panel, F.cells[i], F.side_entries.empty(),
                min_left[i % static_cast<std::size_t>(fig.cols())]);
    }
  }
  if (!F.side_entries.empty()) drawLegend(cr, F.side_entries, F.side_x, F.side_y, false);
}

bool hasRaster(const Figure& fig) {
  for (const auto& panel : fig.panels()) {
    for (const auto& item : panel.items()) {
      if (item.kind == Item::Kind::Raster) return true;
    }
  }
  return false;
}

/// Cairo 1.16 writes no smoothing hint with an image: viewers would blur the map's cells.
/// Every <image> of the SVG gets one (other images are at device resolution: no change).
std::string pixelatedImages(const std::string& text) {
  const std::string tag = "<image ";
  const std::string hint =
      R"(<image image-rendering="optimizeSpeed" style="image-rendering:pixelated" )";
  std::string out;
  out.reserve(text.size() + 1024);
  std::size_t from = 0;
  for (std::size_t at; (at = text.find(tag, from)) != std::string::npos; from = at + tag.size()) {
    out.append(text, from, at - from);
    out += hint;
  }
  out.append(text, from, std::string::npos);
  return out;
}

void check(cairo_status_t status, const std::string& what, const std::string& file) {
  if (status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error("cannot write " + what + " '" + file +
                             "': " + cairo_status_to_string(status));
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Figure

Figure::Figure(int width, int height, int rows, int cols)
    : width_(std::max(width, 16)),
      height_(std::max(height, 16)),
      rows_(std::max(rows, 1)),
      cols_(std::max(cols, 1)),
      panels_(static_cast<std::size_t>(rows_ * cols_)) {}

void Figure::fitHeightToData(int min_height, int max_height) {
  if (panels_.empty() || !panels_[0].equal_aspect) return;
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
  cairo_t* cr = cairo_create(surface);
  for (int pass = 0; pass < 3; ++pass) {
    const FigureLayout F = layoutFigure(cr, *this);
    const PanelLayout L = layoutPanel(cr, panels_[0], F.cells[0], F.side_entries.empty());
    if (!(L.data_w > 0.0) || !(L.data_h > 0.0)) break;
    const double want = L.plot.w * L.data_h / L.data_w;
    double h = height_ + (want - L.plot.h) * rows_;
    if (!F.side_entries.empty())
      h = std::max(h, F.side_y + legendSize(cr, F.side_entries).second + 16.0);
    const int fitted = std::clamp(static_cast<int>(std::lround(h)), min_height, max_height);
    if (fitted == height_) break;
    height_ = fitted;
  }
  cairo_destroy(cr);
  cairo_surface_destroy(surface);
}

void Figure::writePng(const std::string& file) const {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_, height_);
  cairo_t* cr = cairo_create(surface);
  drawFigure(cr, *this);
  const cairo_status_t draw_status = cairo_status(cr);
  cairo_destroy(cr);
  cairo_status_t status = draw_status;
  std::string png;
  if (status == CAIRO_STATUS_SUCCESS) {
    status = cairo_surface_write_to_png_stream(surface, appendToString, &png);
  }
  cairo_surface_destroy(surface);
  check(status, "PNG", file);
  writeFileAtomically(file, png);
}

void Figure::writePngAndSvg(const std::string& dir, const std::string& stem,
                            std::vector<std::string>& written) const {
  const std::string base = (std::filesystem::path(dir) / stem).string();
  writePng(base + ".png");
  written.push_back(base + ".png");
  writeSvg(base + ".svg");
  written.push_back(base + ".svg");
}

void Figure::writeSvg(const std::string& file) const {
  std::string svg;
  cairo_surface_t* surface =
      cairo_svg_surface_create_for_stream(appendToString, &svg, width_, height_);
  cairo_status_t status = cairo_surface_status(surface);
  if (status == CAIRO_STATUS_SUCCESS) {
    cairo_t* cr = cairo_create(surface);
    drawFigure(cr, *this);
    status = cairo_status(cr);
    cairo_destroy(cr);
    cairo_surface_finish(surface);
    if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_status(surface);
  }
  cairo_surface_destroy(surface);
  check(status, "SVG", file);
  writeFileAtomically(file, hasRaster(*this) ? pixelatedImages(svg) : svg);
}

}  // namespace pathdeform::render::plot
