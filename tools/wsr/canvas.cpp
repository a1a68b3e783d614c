#include "canvas.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "wsr/core/constants.hpp"
#include "wsr/core/error.hpp"

namespace wsr::cli {
namespace {

// fontconfig resolves the generic family to an installed font (DejaVu Sans on Debian).
constexpr const char* kFontFamily = "sans-serif";

// matplotlib's viridis sampled at 9 points (0..255).
constexpr double kViridisStops[9][3] = {{68, 1, 84},    {71, 44, 122}, {59, 81, 139},  {44, 113, 142}, {33, 144, 141},
                                        {39, 173, 129}, {92, 200, 99}, {170, 220, 50}, {253, 231, 37}};

}  // namespace

Rgb Viridis(double v) {
  if (!(v > 0.0)) v = 0.0;  // NaN too
  v = std::min(v, 1.0);
  const double x = v * 8.0;
  const int i = std::min(7, static_cast<int>(x));
  const double t = x - i;
  auto mix = [&](int ch) {
    return (kViridisStops[i][ch] + t * (kViridisStops[i + 1][ch] - kViridisStops[i][ch])) / 255;
  };
  return {mix(0), mix(1), mix(2)};
}

Canvas::Canvas(int width_px, int height_px)
    : surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width_px, height_px)), cr_(cairo_create(surface_)) {
  Colour({1.0, 1.0, 1.0});
  cairo_paint(cr_);
  cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  // cairo's built-in fallback font is a "user" font; an installed one is a FreeType font.
  Font(12.0, false);
  ascii_only_ = cairo_scaled_font_get_type(cairo_get_scaled_font(cr_)) == CAIRO_FONT_TYPE_USER;
  static bool warned = false;
  if (ascii_only_ && !warned) {
    warned = true;
    std::fprintf(stderr, "wsr: no font found (Debian: fonts-dejavu-core); plots use cairo's built-in font\n");
  }
}

Canvas::~Canvas() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

double Canvas::TextWidth(const std::string& utf8, double size_px, bool bold) {
  const std::string text = Printable(utf8);
  Font(size_px, bold);
  cairo_text_extents_t e;
  cairo_text_extents(cr_, text.c_str(), &e);
  return e.x_advance;
}

void Canvas::Text(const std::string& utf8, double x, double y, double size_px, HAlign h, VAlign v, Rgb colour,
                  bool bold, double angle_rad, const Rgb* halo) {
  const std::string text = Printable(utf8);
  Font(size_px, bold);
  cairo_text_extents_t te;
  cairo_text_extents(cr_, text.c_str(), &te);
  cairo_font_extents_t fe;
  cairo_font_extents(cr_, &fe);
  cairo_text_extents_t digit;  // the height of a digit: the labels of one axis line up whatever they hold
  cairo_text_extents(cr_, "0", &digit);
  const double cap = -digit.y_bearing;
  const double dx = h == HAlign::kLeft ? 0.0 : h == HAlign::kCentre ? -te.x_advance / 2 : -te.x_advance;
  const double dy = v == VAlign::kBaseline ? 0.0
                    : v == VAlign::kTop    ? cap
                    : v == VAlign::kMiddle ? cap / 2
                                           : -fe.descent;
  cairo_save(cr_);
  cairo_translate(cr_, x, y);
  cairo_rotate(cr_, angle_rad);
  cairo_move_to(cr_, dx, dy);
  if (halo) {
    cairo_text_path(cr_, text.c_str());
    Colour(*halo);
    cairo_set_line_width(cr_, 3.0);
    cairo_stroke_preserve(cr_);
    Colour(colour);
    cairo_fill(cr_);
  } else {
    Colour(colour);
    cairo_show_text(cr_, text.c_str());
  }
  cairo_restore(cr_);
}

void Canvas::Line(double x0, double y0, double x1, double y1, Rgb c, double width, bool dashed) {
  cairo_move_to(cr_, x0, y0);
  cairo_line_to(cr_, x1, y1);
  Stroke(c, width, dashed);
}

void Canvas::Polyline(const std::vector<std::pair<double, double>>& points, Rgb c, double width, bool dashed) {
  if (points.empty()) return;
  cairo_move_to(cr_, points[0].first, points[0].second);
  for (std::size_t i = 1; i < points.size(); ++i) cairo_line_to(cr_, points[i].first, points[i].second);
  Stroke(c, width, dashed);
}

void Canvas::Frame(const PixelRect& r, Rgb c) {
  cairo_rectangle(cr_, std::round(r.x) - 0.5, std::round(r.y) - 0.5, std::round(r.w) + 1, std::round(r.h) + 1);
  Stroke(c, 1.0);
}

void Canvas::Circle(double x, double y, double radius, Rgb c, double width) {
  cairo_new_sub_path(cr_);
  cairo_arc(cr_, x, y, radius, 0, 2 * kPi);
  Stroke(c, width);
}

void Canvas::FillPolygon(const std::vector<std::pair<double, double>>& points, Rgb c, double alpha) {
  if (points.empty()) return;
  cairo_move_to(cr_, points[0].first, points[0].second);
  for (const auto& [x, y] : points) cairo_line_to(cr_, x, y);
  cairo_close_path(cr_);
  cairo_set_source_rgba(cr_, c.r, c.g, c.b, alpha);
  cairo_fill(cr_);
}

void Canvas::Raster(double x, double y, int w, int h, const std::vector<Rgb>& pixels) {
  if (w <= 0 || h <= 0 || pixels.size() != static_cast<std::size_t>(w) * h) return;
  cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_surface_flush(img);
  unsigned char* data = cairo_image_surface_get_data(img);
  const int stride = cairo_image_surface_get_stride(img);
  auto byte = [](double v) { return static_cast<uint32_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      const Rgb& p = pixels[static_cast<std::size_t>(row) * w + col];
      const uint32_t px = (byte(p.r) << 16) | (byte(p.g) << 8) | byte(p.b);  // native-endian xRGB
      std::memcpy(data + static_cast<std::size_t>(row) * stride + 4 * col, &px, 4);
    }
  }
  cairo_surface_mark_dirty(img);
  cairo_set_source_surface(cr_, img, x, y);
  cairo_paint(cr_);
  cairo_surface_destroy(img);
}

void Canvas::ViridisBar(const PixelRect& r) {
  cairo_pattern_t* grad = cairo_pattern_create_linear(0, r.y + r.h, 0, r.y);
  for (int s = 0; s < 9; ++s) {
    cairo_pattern_add_color_stop_rgb(grad, s / 8.0, kViridisStops[s][0] / 255, kViridisStops[s][1] / 255,
                                     kViridisStops[s][2] / 255);
  }
  cairo_rectangle(cr_, r.x, r.y, r.w, r.h);
  cairo_set_source(cr_, grad);
  cairo_fill(cr_);
  cairo_pattern_destroy(grad);
}

void Canvas::ClipTo(const PixelRect& r) {
  cairo_save(cr_);
  cairo_rectangle(cr_, r.x, r.y, r.w, r.h);
  cairo_clip(cr_);
}

void Canvas::Unclip() { cairo_restore(cr_); }

void Canvas::Write(const std::string& path) {
  cairo_surface_flush(surface_);
  const cairo_status_t status = cairo_surface_write_to_png(surface_, path.c_str());
  if (status != CAIRO_STATUS_SUCCESS) {
    throw InputError(path + ": cannot write PNG (" + cairo_status_to_string(status) + ")");
  }
}

std::string Canvas::Printable(const std::string& utf8) const {
  if (!ascii_only_) return utf8;
  static const std::pair<const char*, const char*> kAscii[] = {{"(\u00b0", "(deg"}, {"\u2212", "-"}, {"\u00b0", " deg"},
                                                               {"\u00d7", "x"},     {"\u00b7", "|"}, {"\u2013", "-"},
                                                               {"\u2264", "<="}};
  std::string out = utf8;
  for (const auto& [from, to] : kAscii) {
    for (std::size_t at = out.find(from); at != std::string::npos; at = out.find(from, at + std::strlen(to))) {
      out.replace(at, std::strlen(from), to);
    }
  }
  return out;
}

void Canvas::Font(double size_px, bool bold) {
  cairo_select_font_face(cr_, kFontFamily, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, size_px);
}

void Canvas::Stroke(Rgb c, double width, bool dashed) {
  Colour(c);
  cairo_set_line_width(cr_, width);
  const double dash[2] = {6.0, 4.0};
  cairo_set_dash(cr_, dash, dashed ? 2 : 0, 0.0);
  cairo_stroke(cr_);
  cairo_set_dash(cr_, dash, 0, 0.0);
}

double DegreeStep(double span_deg, int max_ticks) {
  for (const double s : {1.0, 2.0, 5.0, 10.0, 15.0, 30.0, 45.0, 90.0}) {
    if (span_deg / s <= max_ticks + 1e-9) return s;
  }
  return 180.0;
}

std::vector<double> Ticks(double lo, double hi, double step) {
  std::vector<double> t;
  const double a = std::min(lo, hi), b = std::max(lo, hi);
  for (double v = std::ceil(a / step - 1e-9) * step; v <= b + 1e-9 * step; v += step) {
    t.push_back(std::abs(v) < 1e-9 ? 0.0 : v);
  }
  return t;
}

std::string Number(double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  std::string s = buf;
  if (s[0] == '-' && std::strtod(buf, nullptr) == 0.0) s.erase(0, 1);
  if (s[0] == '-') s.replace(0, 1, "\u2212");
  return s;
}

std::string Degrees(double v, int decimals) { return Number(v, decimals) + "\u00b0"; }

std::vector<std::string> Wrap(const std::string& text, const std::string& sep, const std::string& line_end,
                              double size_px, double max_w_px) {
  std::vector<std::string> parts;
  for (std::size_t from = 0;;) {
    const std::size_t at = text.find(sep, from);
    parts.push_back(text.substr(from, at == std::string::npos ? std::string::npos : at - from));
    if (at == std::string::npos) break;
    from = at + sep.size();
  }
  Canvas measure(1, 1);
  std::vector<std::string> lines;
  std::string line;
  for (const std::string& part : parts) {
    const std::string joined = line.empty() ? part : line + sep + part;
    if (!line.empty() && measure.TextWidth(joined + line_end, size_px) > max_w_px) {
      lines.push_back(line + line_end);
      line = part;
    } else {
      line = joined;
    }
  }
  lines.push_back(line);
  return lines;
}

}  // namespace wsr::cli
