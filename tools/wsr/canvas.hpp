#pragma once
// A small drawing surface over cairo for the command line's plots (plot.hpp): aligned text in
// fontconfig's sans font, lines, frames, rings, clipping and PNG output; and the axis helpers the
// plots share (linear mapping, degree ticks, number formatting, line wrapping, viridis).

#include <cairo.h>

#include <string>
#include <utility>
#include <vector>

namespace wsr::cli {

struct Rgb {
  double r = 0.0, g = 0.0, b = 0.0;  // each in [0, 1]
};

struct PixelRect {
  double x = 0.0, y = 0.0, w = 0.0, h = 0.0;  // top-left corner and size, pixels
};

// Viridis (perceptually uniform, colour-blind safe, monotonic in lightness) for v in [0, 1]: linear
// between its values at v = 0, 1/8, ..., 1.
Rgb Viridis(double v);

enum class HAlign { kLeft, kCentre, kRight };
enum class VAlign { kTop, kMiddle, kBaseline, kBottom };  // kMiddle/kTop: of a digit's height

// A white RGB image. Without any installed font cairo falls back to its built-in stroke font, which
// has ASCII only: text is then spelled in ASCII ("deg" for °) and a warning goes to stderr once.
class Canvas {
 public:
  Canvas(int width_px, int height_px);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  void Colour(Rgb c) { cairo_set_source_rgb(cr_, c.r, c.g, c.b); }

  double TextWidth(const std::string& utf8, double size_px, bool bold = false);
  // Text anchored at (x, y), turned by angle_rad (−π/2 reads upwards); with a halo, an outline of
  // that colour under it (labels over a heat map).
  void Text(const std::string& utf8, double x, double y, double size_px, HAlign h, VAlign v, Rgb colour,
            bool bold = false, double angle_rad = 0.0, const Rgb* halo = nullptr);
  void Line(double x0, double y0, double x1, double y1, Rgb c, double width, bool dashed = false);
  void Polyline(const std::vector<std::pair<double, double>>& points, Rgb c, double width, bool dashed = false);
  void Frame(const PixelRect& r, Rgb c);  // 1 px, on whole pixels
  void Circle(double x, double y, double radius, Rgb c, double width);
  void FillPolygon(const std::vector<std::pair<double, double>>& points, Rgb c, double alpha);
  // w × h pixels, row by row, with the top-left one at (x, y).
  void Raster(double x, double y, int w, int h, const std::vector<Rgb>& pixels);
  // Viridis from 0 at the bottom edge to 1 at the top edge.
  void ViridisBar(const PixelRect& r);
  void ClipTo(const PixelRect& r);  // until Unclip()
  void Unclip();
  // Throws InputError naming the file when it cannot be written.
  void Write(const std::string& path);

 private:
  std::string Printable(const std::string& utf8) const;
  void Font(double size_px, bool bold);
  void Stroke(Rgb c, double width, bool dashed = false);

  cairo_surface_t* surface_;
  cairo_t* cr_;
  bool ascii_only_ = false;
};

// A linear axis: value lo at pixel p0, hi at p1.
struct Axis {
  double lo, hi, p0, p1;
  double operator()(double v) const { return p0 + (v - lo) / (hi - lo) * (p1 - p0); }
};

// The first of 1, 2, 5, 10, 15, 30, 45, 90, 180 degrees that cuts span_deg into at most max_ticks steps.
double DegreeStep(double span_deg, int max_ticks);
// Multiples of step in [lo, hi].
std::vector<double> Ticks(double lo, double hi, double step);
// "%.*f" with a typographic minus sign (and no "−0").
std::string Number(double v, int decimals);
std::string Degrees(double v, int decimals = 0);
// Splits 'text' at 'sep' into lines no wider than max_w_px (a part wider than that gets a line of its
// own); a line that was split ends with 'line_end'.
std::vector<std::string> Wrap(const std::string& text, const std::string& sep, const std::string& line_end,
                              double size_px, double max_w_px);

}  // namespace wsr::cli
