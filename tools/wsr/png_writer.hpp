#pragma once
// Small raster canvas written as PNG (libpng), with just enough drawing for profile heat maps and
// error CDFs: pixels, lines, rectangles, a colour map and a 5×7 bitmap font.

#include <cstdint>
#include <string>
#include <vector>

#include "wsr/aoa/bartlett_profile.hpp"
#include "wsr/aoa/peaks.hpp"

namespace wsr::cli {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
};

class Canvas {
 public:
  Canvas(int width, int height, Rgb background = {255, 255, 255});
  int width() const { return width_; }
  int height() const { return height_; }
  void Set(int x, int y, Rgb c);
  void Line(int x0, int y0, int x1, int y1, Rgb c);
  void Rect(int x0, int y0, int x1, int y1, Rgb c, bool fill);
  void Cross(int x, int y, int r, Rgb c);
  // Upper-case letters, digits and " -.:%+/" in a 5×7 font scaled by 'scale'.
  void Text(int x, int y, const std::string& text, Rgb c, int scale = 1);
  // Throws InputError naming the file when it cannot be written.
  void WritePng(const std::string& path) const;

 private:
  int width_, height_;
  std::vector<uint8_t> rgb_;
};

// Perceptual-ish colour map (dark blue → yellow) for v in [0, 1].
Rgb ColourMap(double v);

// Heat map (azimuth across, polar down) or, for planar profiles, a curve; peaks marked; the
// ground-truth azimuth as a dashed line when given.
void DrawProfilePng(const AoaProfile& profile, const std::vector<ProfilePeak>& peaks, const double* truth_azimuth_deg,
                    const std::string& title, const std::string& path);

// Empirical CDF of |error| for up to a few labelled series.
struct CdfSeries {
  std::string label;
  std::vector<double> abs_errors_deg;
  Rgb colour;
};
void DrawErrorCdfPng(const std::vector<CdfSeries>& series, double max_error_deg, const std::string& path);

}  // namespace wsr::cli
