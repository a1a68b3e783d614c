#include "png_writer.hpp"

#include <png.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>

#include "wsr/core/error.hpp"

namespace wsr::cli {
namespace {

// 5×7 glyphs, one byte per row, bit 4 = leftmost column.
const std::map<char, std::array<uint8_t, 7>>& Font() {
  static const std::map<char, std::array<uint8_t, 7>> font = {
      {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}}, {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
      {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}}, {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
      {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}}, {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
      {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}}, {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
      {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}}, {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
      {'A', {0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}}, {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
      {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}}, {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
      {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}}, {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
      {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}}, {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
      {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}}, {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}},
      {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}}, {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}},
      {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}}, {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
      {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}}, {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
      {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}}, {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
      {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}}, {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
      {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}}, {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
      {'Y', {0x11, 0x11, 0x0A, 0x04, 0x04, 0x04, 0x04}}, {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
      {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}}, {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}},
      {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}}, {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}},
      {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}}, {'/', {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}},
      {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}}, {'_', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F}},
  };
  return font;
}

std::string Num(double v, int decimals = 0) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

}  // namespace

Canvas::Canvas(int width, int height, Rgb bg)
    : width_(width), height_(height), rgb_(static_cast<std::size_t>(width) * height * 3) {
  for (std::size_t p = 0; p < rgb_.size(); p += 3) {
    rgb_[p] = bg.r;
    rgb_[p + 1] = bg.g;
    rgb_[p + 2] = bg.b;
  }
}

void Canvas::Set(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  const std::size_t p = (static_cast<std::size_t>(y) * width_ + x) * 3;
  rgb_[p] = c.r;
  rgb_[p + 1] = c.g;
  rgb_[p + 2] = c.b;
}

void Canvas::Line(int x0, int y0, int x1, int y1, Rgb c) {
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  while (true) {
    Set(x0, y0, c);
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}

void Canvas::Rect(int x0, int y0, int x1, int y1, Rgb c, bool fill) {
  if (fill) {
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) Set(x, y, c);
    }
    return;
  }
  Line(x0, y0, x1, y0, c);
  Line(x1, y0, x1, y1, c);
  Line(x1, y1, x0, y1, c);
  Line(x0, y1, x0, y0, c);
}

void Canvas::Cross(int x, int y, int r, Rgb c) {
  for (int d = -1; d <= 1; ++d) {
    Line(x - r, y - r + d, x + r, y + r + d, c);
    Line(x - r, y + r + d, x + r, y - r + d, c);
  }
}

void Canvas::Text(int x, int y, const std::string& text, Rgb c, int scale) {
  const auto& font = Font();
  int cx = x;
  for (char ch : text) {
    const char up = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    const auto it = font.find(up);
    if (it != font.end()) {
      for (int row = 0; row < 7; ++row) {
        for (int col = 0; col < 5; ++col) {
          if (it->second[row] & (0x10 >> col))
            Rect(cx + col * scale, y + row * scale, cx + col * scale + scale - 1, y + row * scale + scale - 1, c, true);
        }
      }
    }
    cx += 6 * scale;
  }
}

void Canvas::WritePng(const std::string& path) const {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw InputError(path + ": cannot create PNG");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    throw InputError(path + ": PNG encoding failed");
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width_), static_cast<png_uint_32>(height_), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height_; ++y) {
    png_write_row(png, const_cast<png_bytep>(rgb_.data() + static_cast<std::size_t>(y) * width_ * 3));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(f) != 0) throw InputError(path + ": write failed");
}

Rgb ColourMap(double v) {
  v = std::clamp(v, 0.0, 1.0);
  // Piecewise-linear through dark blue, purple, orange, yellow.
  const double stops[5][3] = {{13, 8, 135}, {126, 3, 168}, {204, 71, 120}, {248, 149, 64}, {240, 249, 33}};
  const double x = v * 4.0;
  const int i = std::min(3, static_cast<int>(x));
  const double t = x - i;
  auto mix = [&](int c) { return static_cast<uint8_t>(stops[i][c] + t * (stops[i + 1][c] - stops[i][c])); };
  return {mix(0), mix(1), mix(2)};
}

void DrawProfilePng(const AoaProfile& profile, const std::vector<ProfilePeak>& peaks, const double* truth_azimuth_deg,
                    const std::string& title, const std::string& path) {
  const AngleGrid& g = profile.grid;
  const int left = 60, top = 40, plot_w = 720;
  const bool curve = g.n_polar == 1;
  const int plot_h =
      curve ? 300 : std::max(180, static_cast<int>(std::lround(720.0 * g.n_polar * g.PolarStepDeg() / 360.0)));
  Canvas c(left + plot_w + 30, top + plot_h + 50);
  const Rgb black{0, 0, 0}, grey{200, 200, 200}, white{255, 255, 255}, red{220, 30, 30};
  c.Text(left, 12, title, black, 2);
  const double az0 = g.azimuth_min_deg, az_span = g.AzimuthStepDeg() * g.n_azimuth;
  auto x_of = [&](double az) { return left + static_cast<int>(std::lround((az - az0) / az_span * plot_w)); };
  if (curve) {
    for (int k = 0; k <= 4; ++k) c.Line(left, top + k * plot_h / 4, left + plot_w, top + k * plot_h / 4, grey);
    int px = -1, py = -1;
    for (int i = 0; i < g.n_azimuth; ++i) {
      const int x = x_of(g.AzimuthDeg(i));
      const int y = top + plot_h - static_cast<int>(std::lround(profile.At(i, 0) * plot_h));
      if (px >= 0) c.Line(px, py, x, y, {13, 8, 135});
      px = x;
      py = y;
    }
    for (const ProfilePeak& p : peaks)
      c.Cross(x_of(p.azimuth_deg), top + plot_h - static_cast<int>(p.magnitude * plot_h), 5, red);
  } else {
    for (int y = 0; y < plot_h; ++y) {
      const int k = std::min(g.n_polar - 1, y * g.n_polar / plot_h);
      for (int x = 0; x < plot_w; ++x) {
        const int i = std::min(g.n_azimuth - 1, x * g.n_azimuth / plot_w);
        c.Set(left + x, top + y, ColourMap(profile.At(i, k)));
      }
    }
    for (const ProfilePeak& p : peaks) {
      const int y = top + static_cast<int>(std::lround((p.polar_index + 0.5) * plot_h / g.n_polar));
      c.Cross(x_of(p.azimuth_deg), y, 6, white);
    }
    c.Text(4, top, Num(g.polar_min_deg), black);
    c.Text(4, top + plot_h - 8, Num(g.polar_min_deg + g.PolarStepDeg() * g.n_polar), black);
    c.Text(4, top + plot_h / 2, "POLAR", black);
  }
  if (truth_azimuth_deg) {
    const int x = x_of(*truth_azimuth_deg);
    for (int y = top; y < top + plot_h; y += 6) c.Line(x, y, x, y + 3, curve ? red : white);
  }
  c.Rect(left, top, left + plot_w, top + plot_h, black, false);
  for (int d = 0; d <= 8; ++d) {
    const double az = az0 + d * az_span / 8;
    const int x = x_of(az);
    c.Line(x, top + plot_h, x, top + plot_h + 4, black);
    c.Text(x - 12, top + plot_h + 8, Num(az), black);
  }
  c.Text(left + plot_w / 2 - 60, top + plot_h + 26, "AZIMUTH DEG", black);
  c.WritePng(path);
}

void DrawErrorCdfPng(const std::vector<CdfSeries>& series, double max_error_deg, const std::string& path) {
  const int left = 60, top = 40, plot_w = 640, plot_h = 400;
  Canvas c(left + plot_w + 160, top + plot_h + 50);
  const Rgb black{0, 0, 0}, grey{210, 210, 210};
  c.Text(left, 12, "CDF OF ABS AZIMUTH ERROR", black, 2);
  for (int d = 0; d <= 10; ++d) {
    const int x = left + d * plot_w / 10, y = top + plot_h - d * plot_h / 10;
    c.Line(x, top, x, top + plot_h, grey);
    c.Line(left, y, left + plot_w, y, grey);
    c.Text(x - 8, top + plot_h + 8, Num(d * max_error_deg / 10), black);
    c.Text(20, y - 3, Num(d / 10.0, 1), black);
  }
  c.Text(left + plot_w / 2 - 60, top + plot_h + 26, "ABS ERROR DEG", black);
  int legend_y = top + 10;
  for (const CdfSeries& s : series) {
    std::vector<double> e = s.abs_errors_deg;
    std::sort(e.begin(), e.end());
    int px = left, py = top + plot_h;
    for (std::size_t i = 0; i < e.size(); ++i) {
      const int x = left + static_cast<int>(std::lround(std::min(e[i], max_error_deg) / max_error_deg * plot_w));
      const int y = top + plot_h - static_cast<int>(std::lround(double(i + 1) / e.size() * plot_h));
      c.Line(px, py, x, py, s.colour);
      c.Line(x, py, x, y, s.colour);
      px = x;
      py = y;
    }
    c.Line(px, py, left + plot_w, py, s.colour);
    c.Rect(left + plot_w + 15, legend_y, left + plot_w + 35, legend_y + 6, s.colour, true);
    c.Text(left + plot_w + 42, legend_y, s.label, black);
    legend_y += 16;
  }
  c.Rect(left, top, left + plot_w, top + plot_h, black, false);
  c.WritePng(path);
}

}  // namespace wsr::cli
