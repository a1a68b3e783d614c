#include "plot.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "wsr/aoa/near_field.hpp"
#include "wsr/core/angles.hpp"
#include "wsr/core/error.hpp"

namespace wsr::cli {
namespace {

constexpr Rgb kBlack{0.0, 0.0, 0.0};
constexpr Rgb kWhite{1.0, 1.0, 1.0};
constexpr Rgb kInk{0.13, 0.13, 0.13};        // axes, labels
constexpr Rgb kMuted{0.38, 0.38, 0.38};      // subtitles, notes
constexpr Rgb kGridLine{0.88, 0.88, 0.88};   // background grid
constexpr Rgb kMaxMarker{0.92, 0.06, 0.06};  // peak 1 (the estimate): the only red on a profile plot
constexpr Rgb kCurve{0.17, 0.27, 0.53};      // the azimuth profile
constexpr Rgb kTruthLine{0.25, 0.25, 0.25};  // ground truth on a white panel

// Sizes in pixels.
constexpr double kTitlePx = 18.0, kSubtitlePx = 13.5, kLabelPx = 14.0, kTickPx = 12.5, kLegendPx = 13.0;

constexpr double kSubtitleLine = 18;  // pixels between subtitle lines

void RingMarker(Canvas& c, double x, double y, double radius, Rgb colour, Rgb halo) {
  c.Circle(x, y, radius, halo, 5.0);
  c.Circle(x, y, radius, colour, 2.5);
}

void PlusMarker(Canvas& c, double x, double y, double arm, Rgb colour, Rgb halo) {
  for (const auto& [w, col] : {std::pair{5.0, halo}, std::pair{2.0, colour}}) {
    c.Line(x - arm, y, x + arm, y, col, w);
    c.Line(x, y - arm, x, y + arm, col, w);
  }
}

// Puts peak numbers next to their markers without covering another number or marker: the first
// free spot of a few around the marker, else the first.
class LabelPlacer {
 public:
  explicit LabelPlacer(const PixelRect& bounds) : bounds_(bounds) {}
  void Reserve(double x, double y, double radius) { circles_.push_back({x, y, radius}); }
  // Top-left corner for a w × h label beside a marker of 'radius' at (x, y); the spot is then taken.
  std::pair<double, double> Place(double x, double y, double radius, double w, double h) {
    const double d = radius * 0.75 + 2;
    const std::pair<double, double> spots[] = {{x + d, y - d - h},
                                               {x - d - w, y - d - h},
                                               {x + radius + 3, y - h / 2},
                                               {x - radius - 3 - w, y - h / 2},
                                               {x + d, y + d},
                                               {x - d - w, y + d},
                                               {x - w / 2, y - radius - 3 - 2 * h},
                                               {x - w / 2, y + radius + 3 + h}};
    for (const auto& [sx, sy] : spots) {
      const Box b{sx - 1, sy - 1, sx + w + 1, sy + h + 1};
      if (b.x0 < bounds_.x || b.y0 < bounds_.y || b.x1 > bounds_.x + bounds_.w || b.y1 > bounds_.y + bounds_.h)
        continue;
      if (std::any_of(boxes_.begin(), boxes_.end(), [&](const Box& t) { return Overlap(b, t); })) continue;
      if (std::any_of(circles_.begin(), circles_.end(), [&](const Circle& c) { return Overlap(b, c); })) continue;
      boxes_.push_back(b);
      return {sx, sy};
    }
    boxes_.push_back({spots[0].first, spots[0].second, spots[0].first + w, spots[0].second + h});
    return spots[0];
  }

 private:
  struct Box {
    double x0, y0, x1, y1;
  };
  struct Circle {
    double x, y, r;
  };
  static bool Overlap(const Box& a, const Box& b) { return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1; }
  static bool Overlap(const Box& a, const Circle& c) {
    const double dx = c.x - std::clamp(c.x, a.x0, a.x1), dy = c.y - std::clamp(c.y, a.y0, a.y1);
    return dx * dx + dy * dy < c.r * c.r;
  }
  PixelRect bounds_;
  std::vector<Box> boxes_;
  std::vector<Circle> circles_;
};

// Ring markers for the peaks with their numbers, and '+' for the truth points: the other peaks
// first, then the truth, then peak 1 (the estimate, red) on top.
void DrawPeakMarks(Canvas& c, const std::vector<std::pair<double, double>>& at,
                   const std::vector<std::pair<double, double>>& truth, const PixelRect& bounds, Rgb ring,
                   Rgb ring_halo, Rgb text, Rgb text_halo, bool numbered) {
  LabelPlacer placer(bounds);
  for (std::size_t i = 0; i < at.size(); ++i) placer.Reserve(at[i].first, at[i].second, i == 0 ? 8.5 : 7.0);
  for (const auto& [x, y] : truth) placer.Reserve(x, y, 10.0);
  for (std::size_t i = at.size(); i-- > 1;) RingMarker(c, at[i].first, at[i].second, 6.0, ring, ring_halo);
  for (const auto& [x, y] : truth) PlusMarker(c, x, y, 9, kWhite, kBlack);
  if (!at.empty()) RingMarker(c, at[0].first, at[0].second, 7.5, kMaxMarker, kWhite);
  for (std::size_t i = 0; numbered && i < at.size(); ++i) {
    const std::string label = std::to_string(i + 1);
    const double w = c.TextWidth(label, kTickPx, true), h = kTickPx * 0.75;
    const auto [lx, ly] = placer.Place(at[i].first, at[i].second, i == 0 ? 7.5 : 6.0, w, h);
    c.Text(label, lx, ly + h, kTickPx, HAlign::kLeft, VAlign::kBaseline, text, true, 0.0, &text_halo);
  }
}

// --- profile -------------------------------------------------------------------------------------

constexpr double kProfileLeft = 84, kProfileWidth = 720, kProfileRight = 122, kProfileTop = 74;
constexpr const char* kSubtitleSep = "  \u00b7  ";
constexpr double kPanelGap = 14, kXAxisBand = 50, kLegendRow = 22, kPeakRow = 19;

bool IsSpatial(const ProfileFigure& f) { return f.method == "spatial"; }

int NearestIndex(double v, double first, double step, int n, bool wraps) {
  if (n <= 1 || step == 0.0) return 0;
  long i = std::lround((v - first) / step);
  if (wraps) return static_cast<int>(((i % n) + n) % n);
  return static_cast<int>(std::clamp<long>(i, 0, n - 1));
}

// An azimuth moved into the axis range when the axis is the full circle.
double OnAzimuthAxis(const ProfileLayout& l, double az_deg) {
  if (l.azimuth_max_deg - l.azimuth_min_deg < 360.0 - 1e-9) return az_deg;
  while (az_deg < l.azimuth_min_deg) az_deg += 360.0;
  while (az_deg > l.azimuth_max_deg) az_deg -= 360.0;
  return az_deg;
}

double ProfileMax(const aoa::AoaProfile& p) {
  double m = 0.0;
  for (double v : p.values) m = std::max(m, v);
  return m > 0.0 ? m : 1.0;
}

// Legend of a profile plot: what each mark is (flowed into rows), then the reported peaks (a table).
enum class Mark { kMaxRing, kPeakRingOnMap, kPeakRingOnWhite, kTruthPlus, kTruthLine, kCurveLine, kNone };
struct LegendItem {
  Mark mark;
  std::string text;
  double x = 0.0;
  int row = 0;
};
constexpr double kMarkWidth = 28, kItemGap = 26;

std::vector<LegendItem> FlowLegend(const ProfileFigure& f, bool has_map, bool has_marginal) {
  const bool truth_point = f.method == "spatial" && f.truth_azimuth_deg && f.truth_elevation_deg;
  std::vector<LegendItem> items;
  if (!f.peaks.empty()) items.push_back({Mark::kMaxRing, "1: estimate (the maximum)"});
  if (f.peaks.size() > 1) {
    items.push_back({has_map ? Mark::kPeakRingOnMap : Mark::kPeakRingOnWhite,
                     (f.peaks.size() == 2 ? std::string("2") : "2\u2013" + std::to_string(f.peaks.size())) +
                         ": other reported peaks"});
  }
  if (truth_point) {
    items.push_back({Mark::kTruthPlus, "ground truth"});
  } else if (f.truth_azimuth_deg) {
    items.push_back({Mark::kTruthLine, "ground-truth azimuth"});
  }
  if (has_map && has_marginal)
    items.push_back({Mark::kCurveLine, "azimuth profile: maximum over the steered elevations"});
  if (f.peaks.empty()) items.push_back({Mark::kNone, "the profile file lists no reported peaks"});
  Canvas measure(1, 1);
  double x = 0.0;
  int row = 0;
  for (LegendItem& it : items) {
    const double w = (it.mark == Mark::kNone ? 0.0 : kMarkWidth) + measure.TextWidth(it.text, kLegendPx);
    if (x > 0.0 && x + w > kProfileWidth) {
      x = 0.0;
      ++row;
    }
    it.x = x;
    it.row = row;
    x += w + kItemGap;
  }
  return items;
}

int LegendRows(const std::vector<LegendItem>& items) { return items.empty() ? 0 : items.back().row + 1; }

int PeakColumns(const ProfileFigure& f) { return f.method == "spatial" ? 3 : 4; }
int PeakTableRows(const ProfileFigure& f) {
  return f.peaks.empty() ? 0 : 1 + static_cast<int>((f.peaks.size() + PeakColumns(f) - 1) / PeakColumns(f));
}

// Each pixel takes the colour of the nearest grid cell, so cells are centred on their angles.
void DrawHeatMap(Canvas& c, const ProfileLayout& l, const aoa::AoaProfile& p, double scale) {
  const int w = static_cast<int>(std::lround(l.map.w)), h = static_cast<int>(std::lround(l.map.h));
  const aoa::AngleGrid& g = p.grid;
  std::vector<int> column(w);
  for (int x = 0; x < w; ++x) {
    const double az = l.azimuth_min_deg + (x + 0.5) / w * (l.azimuth_max_deg - l.azimuth_min_deg);
    column[x] = NearestIndex(az, g.azimuth_min_deg, g.AzimuthStepDeg(), g.n_azimuth, g.AzimuthWraps());
  }
  std::vector<Rgb> pixels;
  pixels.reserve(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    const double polar = l.polar_min_deg + (y + 0.5) / h * (l.polar_max_deg - l.polar_min_deg);
    const int k = NearestIndex(polar, g.polar_min_deg, g.PolarStepDeg(), g.n_polar, false);
    for (int x = 0; x < w; ++x) pixels.push_back(Viridis(p.At(column[x], k) / scale));
  }
  c.Raster(l.map.x, l.map.y, w, h, pixels);
}

void DrawColourBar(Canvas& c, const PixelRect& r) {
  c.ViridisBar(r);
  c.Frame(r, kInk);
  const Axis y{0.0, 1.0, r.y + r.h, r.y};
  for (int t = 0; t <= 5; ++t) {
    const double v = t / 5.0;
    c.Line(r.x + r.w, y(v), r.x + r.w + 4, y(v), kInk, 1.0);
    c.Text(Number(v, 1), r.x + r.w + 7, y(v), kTickPx, HAlign::kLeft, VAlign::kMiddle, kInk);
  }
  c.Text("relative power", r.x + r.w + 48, r.y + r.h / 2, kLabelPx, HAlign::kCentre, VAlign::kBottom, kInk, false,
         -kPi / 2);
}

void DrawAzimuthTicks(Canvas& c, const ProfileLayout& l, const PixelRect& r, bool labels) {
  const Axis x{l.azimuth_min_deg, l.azimuth_max_deg, r.x, r.x + r.w};
  const double step = DegreeStep(l.azimuth_max_deg - l.azimuth_min_deg, 8);
  for (double t : Ticks(l.azimuth_min_deg, l.azimuth_max_deg, step)) {
    c.Line(std::round(x(t)) + 0.5, r.y + r.h, std::round(x(t)) + 0.5, r.y + r.h + 5, kInk, 1.0);
    if (labels) c.Text(Degrees(t), x(t), r.y + r.h + 9, kTickPx, HAlign::kCentre, VAlign::kTop, kInk);
  }
}

std::string DefaultTitle(const ProfileFigure& f) {
  std::string t = "AoA profile";
  std::string sep = ": ";
  if (!f.neighbour.empty()) {
    t += sep + "neighbour " + f.neighbour;
    sep = ", ";
  }
  if (!f.run.empty()) {
    t += sep + "run " + f.run;
    sep = ", ";
  }
  if (!f.displacement.empty()) t += sep + "displacement " + f.displacement;
  return t;
}

std::string Subtitle(const ProfileFigure& f) {
  const aoa::AngleGrid& g = f.profile.grid;
  const std::string sep = kSubtitleSep;
  std::string s = (f.method.empty() ? std::string("profile") : f.method) + ", " + std::to_string(g.n_azimuth) +
                  (g.n_polar > 1 ? " \u00d7 " + std::to_string(g.n_polar) + " cells" : " azimuth cells");
  if (!f.peaks.empty()) {
    s += sep + "estimate " + Degrees(f.peaks[0].azimuth_deg, 1);
    if (IsSpatial(f)) s += ", elevation " + Degrees(f.peaks[0].elevation_deg, 1);
    if (f.truth_azimuth_deg) {
      s += sep + "truth " + Degrees(WrapDeg180(*f.truth_azimuth_deg), 1) + " (error " +
           Degrees(WrapDeg180(*f.truth_azimuth_deg - f.peaks[0].azimuth_deg), 1) + ")";
    }
  } else if (f.truth_azimuth_deg) {
    s += sep + "truth " + Degrees(WrapDeg180(*f.truth_azimuth_deg), 1);
  }
  if (f.profile_variance) {
    s += sep + "profile variance " + Number(*f.profile_variance, 2);
    if (f.rejected) s += *f.rejected ? " (rejected)" : " (kept)";
  }
  return s;
}

std::vector<std::string> SubtitleLines(const ProfileFigure& f) {
  return Wrap(Subtitle(f), kSubtitleSep, "", kSubtitlePx, kProfileWidth + kProfileRight - 20);
}

}  // namespace

std::string MethodName(const pipeline::BearingConfig& config) {
  return config.compat ? "compat" : ToString(config.method);
}

ProfileFigure MakeProfileFigure(const pipeline::BearingEstimate& est, const pipeline::BearingConfig& config) {
  ProfileFigure f;
  f.profile = est.profile;
  f.method = MethodName(config);
  f.profile_variance = est.profile_variance;
  f.rejected = est.rejected;
  const aoa::AngleGrid& g = est.profile.grid;
  const bool peaks_on_marginal = !config.compat && config.method != pipeline::SteeringMethod::kSpatial && g.n_polar > 1;
  for (const aoa::ProfilePeak& p : est.top_peaks) {
    ReportedPeak r;
    r.azimuth_deg = p.azimuth_deg;
    r.elevation_deg = 90.0 - p.polar_deg;
    r.magnitude = p.magnitude;
    r.map_polar_deg = g.n_polar > 1 ? p.polar_deg : g.polar_min_deg;
    if (peaks_on_marginal && p.azimuth_index >= 0 && p.azimuth_index < g.n_azimuth) {
      // The azimuth profile is the maximum over the steered rows: find the row it came from.
      int best = 0;
      for (int k = 1; k < g.n_polar; ++k) {
        if (est.profile.At(p.azimuth_index, k) > est.profile.At(p.azimuth_index, best)) best = k;
      }
      r.map_polar_deg = g.PolarDeg(best);
    }
    f.peaks.push_back(r);
  }
  return f;
}

ProfileLayout LayoutProfile(const ProfileFigure& f) {
  const aoa::AngleGrid& g = f.profile.grid;
  ProfileLayout l;
  l.has_map = g.n_polar > 1;
  l.has_marginal = !l.has_map || f.method == "planar_free_scale";
  l.azimuth_min_deg = g.azimuth_min_deg;
  l.azimuth_max_deg = g.azimuth_max_deg;
  l.polar_min_deg = g.polar_min_deg;
  l.polar_max_deg = g.polar_max_deg;
  double y = kProfileTop + (SubtitleLines(f).size() - 1) * kSubtitleLine;
  if (l.has_map) {
    // The same degrees per pixel on both axes where it fits; a narrow steered window is stretched.
    const double ratio = kProfileWidth / (l.azimuth_max_deg - l.azimuth_min_deg);
    const double h = std::clamp(std::round((l.polar_max_deg - l.polar_min_deg) * ratio), 180.0, 400.0);
    l.map = {kProfileLeft, y, kProfileWidth, h};
    l.colour_bar = {kProfileLeft + kProfileWidth + 20, y, 16, h};
    y += h + (l.has_marginal ? kPanelGap : 0.0);
  }
  if (l.has_marginal) {
    const double h = l.has_map ? 190.0 : 300.0;
    l.marginal = {kProfileLeft, y, kProfileWidth, h};
    y += h;
  }
  y += kXAxisBand + 8 + LegendRows(FlowLegend(f, l.has_map, l.has_marginal)) * kLegendRow + 6 +
       PeakTableRows(f) * kPeakRow + 10;
  l.width_px = static_cast<int>(kProfileLeft + kProfileWidth + kProfileRight);
  l.height_px = static_cast<int>(std::ceil(y));
  return l;
}

void DrawProfilePng(const ProfileFigure& f, const std::string& title, const std::string& path) {
  const aoa::AoaProfile& p = f.profile;
  const aoa::AngleGrid& g = p.grid;
  if (g.n_azimuth < 1 || g.n_polar < 1 || p.values.size() != static_cast<std::size_t>(g.Cells())) {
    throw InputError(path + ": the profile to draw has no cells or the wrong number of values");
  }
  const ProfileLayout l = LayoutProfile(f);
  Canvas c(l.width_px, l.height_px);
  const double scale = ProfileMax(p);

  c.Text(title.empty() ? DefaultTitle(f) : title, kProfileLeft, 28, kTitlePx, HAlign::kLeft, VAlign::kBaseline, kInk,
         true);
  const std::vector<std::string> subtitle = SubtitleLines(f);
  for (std::size_t i = 0; i < subtitle.size(); ++i) {
    c.Text(subtitle[i], kProfileLeft, 52 + i * kSubtitleLine, kSubtitlePx, HAlign::kLeft, VAlign::kBaseline, kMuted);
  }

  const PixelRect& bottom = l.has_marginal ? l.marginal : l.map;
  const bool spatial = IsSpatial(f);
  const bool truth_point = spatial && f.truth_azimuth_deg && f.truth_elevation_deg;

  if (l.has_map) {
    DrawHeatMap(c, l, p, scale);
    const Axis x{l.azimuth_min_deg, l.azimuth_max_deg, l.map.x, l.map.x + l.map.w};
    const Axis y{l.polar_min_deg, l.polar_max_deg, l.map.y, l.map.y + l.map.h};
    c.ClipTo(l.map);
    if (f.truth_azimuth_deg && !truth_point) {
      const double tx = x(OnAzimuthAxis(l, *f.truth_azimuth_deg));
      c.Line(tx, l.map.y, tx, l.map.y + l.map.h, kWhite, 1.5, true);
    }
    c.Unclip();
    std::vector<std::pair<double, double>> at, truth;
    for (const ReportedPeak& pk : f.peaks) at.emplace_back(x(OnAzimuthAxis(l, pk.azimuth_deg)), y(pk.map_polar_deg));
    if (truth_point) truth.emplace_back(x(OnAzimuthAxis(l, *f.truth_azimuth_deg)), y(90.0 - *f.truth_elevation_deg));
    // With the azimuth profile below, the numbers are there (same azimuth axis); here they would crowd.
    DrawPeakMarks(c, at, truth, {l.map.x, l.map.y - 12, l.map.w, l.map.h + 12}, kWhite, kBlack, kWhite, kBlack,
                  !l.has_marginal);
    c.Frame(l.map, kInk);
    const double step = DegreeStep(l.polar_max_deg - l.polar_min_deg, static_cast<int>(l.map.h / 40));
    for (double t : Ticks(90.0 - l.polar_max_deg, 90.0 - l.polar_min_deg, step)) {
      const double ty = std::round(y(90.0 - t)) + 0.5;
      c.Line(l.map.x - 5, ty, l.map.x, ty, kInk, 1.0);
      c.Text(Degrees(t), l.map.x - 8, ty, kTickPx, HAlign::kRight, VAlign::kMiddle, kInk);
    }
    c.Text(spatial ? "elevation (\u00b0)" : "steered elevation (\u00b0)", l.map.x - 52, l.map.y + l.map.h / 2, kLabelPx,
           HAlign::kCentre, VAlign::kBaseline, kInk, false, -kPi / 2);
    DrawAzimuthTicks(c, l, l.map, !l.has_marginal);
    DrawColourBar(c, l.colour_bar);
  }

  if (l.has_marginal) {
    const PixelRect& r = l.marginal;
    const Axis x{l.azimuth_min_deg, l.azimuth_max_deg, r.x, r.x + r.w};
    const Axis y{0.0, ProfileLayout::kMarginalTop, r.y + r.h, r.y};
    const double step = DegreeStep(l.azimuth_max_deg - l.azimuth_min_deg, 8);
    for (double t : Ticks(l.azimuth_min_deg, l.azimuth_max_deg, step)) {
      c.Line(std::round(x(t)) + 0.5, r.y, std::round(x(t)) + 0.5, r.y + r.h, kGridLine, 1.0);
    }
    for (int t = 0; t <= 5; ++t) {
      const double ty = std::round(y(t / 5.0)) + 0.5;
      c.Line(r.x, ty, r.x + r.w, ty, kGridLine, 1.0);
      c.Line(r.x - 5, ty, r.x, ty, kInk, 1.0);
      c.Text(Number(t / 5.0, 1), r.x - 8, ty, kTickPx, HAlign::kRight, VAlign::kMiddle, kInk);
    }
    c.Text("relative power", r.x - 52, r.y + r.h / 2, kLabelPx, HAlign::kCentre, VAlign::kBaseline, kInk, false,
           -kPi / 2);
    // The azimuth profile: the profile itself when planar, else its maximum over the steered rows.
    std::vector<std::pair<double, double>> curve;
    for (int i = 0; i < g.n_azimuth; ++i) {
      double v = 0.0;
      for (int k = 0; k < g.n_polar; ++k) v = std::max(v, p.At(i, k));
      curve.emplace_back(x(g.AzimuthDeg(i)), y(v / scale));
    }
    c.ClipTo(r);
    std::vector<std::pair<double, double>> area = curve;
    area.insert(area.begin(), {curve.front().first, y(0.0)});
    area.emplace_back(curve.back().first, y(0.0));
    c.FillPolygon(area, kCurve, 0.12);
    c.Polyline(curve, kCurve, 1.6);
    if (f.truth_azimuth_deg) {
      const double tx = x(OnAzimuthAxis(l, *f.truth_azimuth_deg));
      c.Line(tx, r.y, tx, r.y + r.h, kTruthLine, 1.5, true);
    }
    c.Unclip();
    std::vector<std::pair<double, double>> at;
    for (const ReportedPeak& pk : f.peaks)
      at.emplace_back(x(OnAzimuthAxis(l, pk.azimuth_deg)), y(pk.magnitude / scale));
    DrawPeakMarks(c, at, {}, r, kInk, kWhite, kInk, kWhite, true);
    c.Frame(r, kInk);
    DrawAzimuthTicks(c, l, r, true);
  }
  c.Text("azimuth (\u00b0, counter-clockwise from the trajectory frame's +x)", bottom.x + bottom.w / 2,
         bottom.y + bottom.h + 44, kLabelPx, HAlign::kCentre, VAlign::kBaseline, kInk);

  // Legend: what each mark is, then the reported peaks.
  const std::vector<LegendItem> legend = FlowLegend(f, l.has_map, l.has_marginal);
  const double legend_y = bottom.y + bottom.h + kXAxisBand + 8;
  for (const LegendItem& it : legend) {
    const double mx = kProfileLeft + it.x, my = legend_y + (it.row + 0.5) * kLegendRow;
    switch (it.mark) {
      case Mark::kMaxRing:
        RingMarker(c, mx + 12, my, 6.5, kMaxMarker, kWhite);
        break;
      case Mark::kPeakRingOnMap:
        RingMarker(c, mx + 12, my, 5.5, kWhite, kBlack);
        break;
      case Mark::kPeakRingOnWhite:
        RingMarker(c, mx + 12, my, 5.5, kInk, kWhite);
        break;
      case Mark::kTruthPlus:
        PlusMarker(c, mx + 12, my, 7, kWhite, kBlack);
        break;
      case Mark::kTruthLine:
        c.Line(mx, my, mx + 22, my, kTruthLine, 1.5, true);
        break;
      case Mark::kCurveLine:
        c.Line(mx, my, mx + 22, my, kCurve, 1.6);
        break;
      case Mark::kNone:
        break;
    }
    c.Text(it.text, mx + (it.mark == Mark::kNone ? 0.0 : kMarkWidth), my, kLegendPx, HAlign::kLeft, VAlign::kMiddle,
           kInk);
  }
  const double table_y = legend_y + LegendRows(legend) * kLegendRow + 6;
  if (!f.peaks.empty()) {
    c.Text(spatial ? "reported peaks: azimuth, elevation (relative power)" : "reported peaks: azimuth (relative power)",
           kProfileLeft, table_y + 0.5 * kPeakRow, kLegendPx, HAlign::kLeft, VAlign::kMiddle, kMuted);
  }
  const int columns = PeakColumns(f);
  const double column_w = kProfileWidth / columns;
  for (std::size_t i = 0; i < f.peaks.size(); ++i) {
    const ReportedPeak& pk = f.peaks[i];
    std::string text = std::to_string(i + 1) + ":  " + Degrees(pk.azimuth_deg, 1);
    if (spatial) text += ", " + Degrees(pk.elevation_deg, 1);
    text += "  (" + Number(pk.magnitude / scale, 2) + ")";
    const double tx = kProfileLeft + static_cast<double>(i % columns) * column_w;
    const double ty = table_y + (1.5 + static_cast<double>(i / columns)) * kPeakRow;
    c.Text(text, tx, ty, kLegendPx, HAlign::kLeft, VAlign::kMiddle, kInk, i == 0);
  }
  c.Write(path);
}

// --- error CDF -----------------------------------------------------------------------------------

namespace {

constexpr double kCdfLeft = 76, kCdfPanelW = 440, kCdfPanelH = 330, kCdfGap = 64, kCdfRight = 28, kCdfTop = 100;
constexpr double kCdfLegendRow = 20;

std::size_t MaxCurves(const CdfFigure& f) {
  std::size_t n = 0;
  for (const CdfPanel& p : f.panels) n = std::max(n, p.curves.size());
  return n;
}

// The x range of a panel: 0 to a round number of degrees at or beyond its largest error (≤ 180°).
std::pair<double, double> ErrorAxis(const CdfPanel& panel) {
  double max_err = 0.0;
  for (const CdfCurve& c : panel.curves) {
    for (double e : c.abs_errors_deg) {
      if (std::isfinite(e)) max_err = std::max(max_err, std::abs(e));
    }
  }
  max_err = std::max(max_err, 10.0);
  const double step = DegreeStep(max_err, 6);
  double hi = std::ceil(max_err / step - 1e-9) * step;
  if (hi - max_err < 0.02 * hi && hi < 180.0) hi += step;  // keep the last step off the frame
  return {std::min(hi, std::max(180.0, max_err)), step};
}

std::vector<std::string> CdfSubtitleLines(const CdfFigure& f, std::size_t n_panels) {
  return Wrap(f.subtitle, "; ", ";", kSubtitlePx, n_panels * kCdfPanelW + (n_panels - 1) * kCdfGap);
}

}  // namespace

CdfLayout LayoutCdf(const CdfFigure& f) {
  CdfLayout l;
  const std::size_t n = std::max<std::size_t>(1, f.panels.size());
  const double top = kCdfTop + (CdfSubtitleLines(f, n).size() - 1) * kSubtitleLine;
  for (std::size_t i = 0; i < n; ++i) {
    l.panels.push_back({kCdfLeft + i * (kCdfPanelW + kCdfGap), top, kCdfPanelW, kCdfPanelH});
    l.error_max_deg.push_back(i < f.panels.size() ? ErrorAxis(f.panels[i]).first : 180.0);
  }
  l.width_px = static_cast<int>(kCdfLeft + n * kCdfPanelW + (n - 1) * kCdfGap + kCdfRight);
  l.height_px = static_cast<int>(top + kCdfPanelH + 52 + MaxCurves(f) * kCdfLegendRow + 14);
  return l;
}

void DrawErrorCdfPng(const CdfFigure& f, const std::string& path) {
  const CdfLayout l = LayoutCdf(f);
  Canvas c(l.width_px, l.height_px);
  c.Text(f.title, kCdfLeft, 28, kTitlePx, HAlign::kLeft, VAlign::kBaseline, kInk, true);
  const std::vector<std::string> subtitle = CdfSubtitleLines(f, l.panels.size());
  for (std::size_t i = 0; i < subtitle.size(); ++i) {
    c.Text(subtitle[i], kCdfLeft, 52 + i * kSubtitleLine, kSubtitlePx, HAlign::kLeft, VAlign::kBaseline, kMuted);
  }
  if (f.panels.empty()) {
    const PixelRect& r = l.panels[0];
    c.Frame(r, kInk);
    c.Text("no valid samples", r.x + r.w / 2, r.y + r.h / 2, kLabelPx, HAlign::kCentre, VAlign::kMiddle, kMuted);
  }
  for (std::size_t pi = 0; pi < f.panels.size(); ++pi) {
    const CdfPanel& panel = f.panels[pi];
    const PixelRect& r = l.panels[pi];
    const double x_max = l.error_max_deg[pi], step = ErrorAxis(panel).second;
    const Axis x{0.0, x_max, r.x, r.x + r.w};
    const Axis y{0.0, 1.0, r.y + r.h, r.y};
    c.Text(panel.title, r.x, r.y - 12, kLabelPx + 1, HAlign::kLeft, VAlign::kBaseline, kInk, true);
    for (double t : Ticks(0.0, x_max, step)) {
      const double tx = std::round(x(t)) + 0.5;
      c.Line(tx, r.y, tx, r.y + r.h, kGridLine, 1.0);
      c.Line(tx, r.y + r.h, tx, r.y + r.h + 5, kInk, 1.0);
      c.Text(Degrees(t), tx, r.y + r.h + 9, kTickPx, HAlign::kCentre, VAlign::kTop, kInk);
    }
    for (int t = 0; t <= 10; ++t) {
      const double ty = std::round(y(t / 10.0)) + 0.5;
      c.Line(r.x, ty, r.x + r.w, ty, kGridLine, 1.0);
      if (t % 2 == 0) {
        c.Line(r.x - 5, ty, r.x, ty, kInk, 1.0);
        c.Text(Number(t / 10.0, 1), r.x - 8, ty, kTickPx, HAlign::kRight, VAlign::kMiddle, kInk);
      }
    }
    c.Text("|azimuth error| (\u00b0)", r.x + r.w / 2, r.y + r.h + 44, kLabelPx, HAlign::kCentre, VAlign::kBaseline,
           kInk);
    c.Text("fraction of samples with |error| \u2264 x", r.x - 46, r.y + r.h / 2, kLabelPx, HAlign::kCentre,
           VAlign::kBaseline, kInk, false, -kPi / 2);
    // Dashed curves first, so that the solid ones stay on top where they coincide.
    c.ClipTo({r.x - 2, r.y - 2, r.w + 4, r.h + 4});
    for (const bool dashed : {true, false}) {
      for (const CdfCurve& curve : panel.curves) {
        if (curve.dashed != dashed || curve.abs_errors_deg.empty()) continue;
        std::vector<double> e;
        for (double v : curve.abs_errors_deg) {
          if (std::isfinite(v)) e.push_back(std::abs(v));
        }
        std::sort(e.begin(), e.end());
        std::vector<std::pair<double, double>> pts = {{x(0.0), y(0.0)}};
        for (std::size_t i = 0; i < e.size(); ++i) {
          pts.emplace_back(x(e[i]), pts.back().second);
          pts.emplace_back(x(e[i]), y(static_cast<double>(i + 1) / e.size()));
        }
        pts.emplace_back(x(x_max), pts.back().second);
        c.Polyline(pts, curve.colour, 2.0, dashed);
      }
    }
    c.Unclip();
    c.Frame(r, kInk);
    double ly = r.y + r.h + 52 + kCdfLegendRow / 2;
    for (const CdfCurve& curve : panel.curves) {
      c.Line(r.x + 2, ly, r.x + 34, ly, curve.colour, 2.0, curve.dashed);
      c.Text(curve.label, r.x + 42, ly, kLegendPx, HAlign::kLeft, VAlign::kMiddle, kInk);
      ly += kCdfLegendRow;
    }
  }
  c.Write(path);
}

std::optional<RangeSliceFigure> MakeRangeSlice(const pipeline::LinkAperture& aperture,
                                               const pipeline::BearingEstimate& est,
                                               const pipeline::BearingConfig& config) {
  if (!est.near_field.valid || config.compat) return std::nullopt;
  RangeSliceFigure f;
  f.estimate_azimuth_deg = est.near_field.azimuth_deg;
  f.estimate_range_m = est.near_field.range_m;
  f.range_resolved = est.near_field.range_resolved;
  const int n_az = 121, n_s = 61;
  for (int i = 0; i < n_az; ++i) f.azimuth_deg.push_back(f.estimate_azimuth_deg - 15.0 + 0.25 * i);
  const double s_max = 1.0 / std::max(1e-3, config.near_field.range_min_m);
  for (int k = 0; k < n_s; ++k) f.inverse_range_per_m.push_back(s_max * (n_s - 1 - k) / (n_s - 1));
  std::vector<aoa::NearFieldCell> cells;
  for (double s : f.inverse_range_per_m) {
    for (double az : f.azimuth_deg) cells.push_back(aoa::NearFieldCell{WrapDeg180(az), est.near_field.polar_deg, s});
  }
  aoa::ProfileOptions options;
  options.dimension = config.method == pipeline::SteeringMethod::kPlanar ? aoa::ProfileDimension::kPlanar
                                                                         : aoa::ProfileDimension::kSpatial;
  options.threads = std::max(1, config.threads);
  f.values = aoa::NearFieldPowers(aperture.data, est.origin_m, cells, options);
  const double max = f.values.empty() ? 0.0 : *std::max_element(f.values.begin(), f.values.end());
  if (max > 0.0) {
    for (double& v : f.values) v /= max;
  }
  return f;
}

void DrawRangeSlicePng(const RangeSliceFigure& f, const std::string& path) {
  const int n_az = static_cast<int>(f.azimuth_deg.size()), n_s = static_cast<int>(f.inverse_range_per_m.size());
  if (n_az < 2 || n_s < 2 || f.values.size() != static_cast<std::size_t>(n_az) * n_s) {
    throw InputError(path + ": the range slice to draw has no cells or the wrong number of values");
  }
  const PixelRect map{80, 70, 484, 366};  // 4 px per azimuth cell, 6 per inverse-range row
  const PixelRect bar{map.x + map.w + 24, map.y, 16, map.h};
  Canvas c(static_cast<int>(bar.x + bar.w + 160), static_cast<int>(map.y + map.h + 70));
  c.Text(f.title, map.x, 28, kTitlePx, HAlign::kLeft, VAlign::kBaseline, kInk, true);
  char sub[160];
  std::snprintf(sub, sizeof sub, "near field: bearing %.1f deg, range %s m%s", f.estimate_azimuth_deg,
                std::isfinite(f.estimate_range_m) ? Number(f.estimate_range_m, 2).c_str() : "inf",
                f.range_resolved ? "" : " (unresolved)");
  c.Text(sub, map.x, 50, kSubtitlePx, HAlign::kLeft, VAlign::kBaseline, kMuted);
  // Rows top to bottom: r = ∞ (s = 0) first; the figure stores nearest first.
  const int cw = static_cast<int>(map.w / n_az), ch = static_cast<int>(map.h / n_s);
  std::vector<Rgb> pixels(static_cast<std::size_t>(cw * n_az) * ch * n_s);
  for (int row = 0; row < n_s; ++row) {
    const int k = n_s - 1 - row;
    for (int i = 0; i < n_az; ++i) {
      const Rgb colour = Viridis(std::clamp(f.values[static_cast<std::size_t>(k) * n_az + i], 0.0, 1.0));
      for (int py = 0; py < ch; ++py) {
        for (int px = 0; px < cw; ++px)
          pixels[static_cast<std::size_t>(row * ch + py) * cw * n_az + i * cw + px] = colour;
      }
    }
  }
  c.Raster(map.x, map.y, cw * n_az, ch * n_s, pixels);
  c.Frame(PixelRect{map.x, map.y, static_cast<double>(cw * n_az), static_cast<double>(ch * n_s)}, kInk);
  const double s_max = f.inverse_range_per_m.front();
  const Axis x{f.azimuth_deg.front(), f.azimuth_deg.back(), map.x + cw / 2.0, map.x + cw * (n_az - 0.5)};
  const Axis y{0.0, s_max, map.y + ch / 2.0, map.y + ch * (n_s - 0.5)};
  for (double t : Ticks(f.azimuth_deg.front(), f.azimuth_deg.back(), 5.0)) {
    c.Line(x(t), map.y + ch * n_s, x(t), map.y + ch * n_s + 5, kInk, 1.0);
    c.Text(Number(WrapDeg180(t), 0), x(t), map.y + ch * n_s + 20, kTickPx, HAlign::kCentre, VAlign::kBaseline, kInk);
  }
  c.Text("azimuth from the origin (deg)", map.x + map.w / 2, map.y + ch * n_s + 44, kLabelPx, HAlign::kCentre,
         VAlign::kBaseline, kInk);
  for (double r : {1.0, 1.5, 2.0, 3.0, 5.0, 10.0, 1e300}) {
    const double s = r >= 1e300 ? 0.0 : 1.0 / r;
    if (s > s_max * (1.0 + 1e-9)) continue;
    c.Line(map.x - 5, y(s), map.x, y(s), kInk, 1.0);
    c.Text(r >= 1e300 ? "inf" : Number(r, r < 2 ? 1 : 0), map.x - 8, y(s), kTickPx, HAlign::kRight, VAlign::kMiddle,
           kInk);
  }
  c.Text("range (m)", map.x - 52, map.y + map.h / 2, kLabelPx, HAlign::kCentre, VAlign::kMiddle, kInk, false, -kPi / 2);
  c.ClipTo(map);
  const double est_s = std::isfinite(f.estimate_range_m) && f.estimate_range_m > 0 ? 1.0 / f.estimate_range_m : 0.0;
  PlusMarker(c, x(f.estimate_azimuth_deg), y(est_s), 7, kMaxMarker, kWhite);
  if (f.truth_azimuth_deg && f.truth_range_m && *f.truth_range_m > 0) {
    const double tx = f.estimate_azimuth_deg + WrapDeg180(*f.truth_azimuth_deg - f.estimate_azimuth_deg);
    RingMarker(c, x(tx), y(1.0 / *f.truth_range_m), 8, kWhite, kBlack);
  }
  c.Unclip();
  c.ViridisBar(bar);
  c.Frame(bar, kInk);
  c.Text("1", bar.x + bar.w + 6, bar.y, kTickPx, HAlign::kLeft, VAlign::kMiddle, kInk);
  c.Text("0", bar.x + bar.w + 6, bar.y + bar.h, kTickPx, HAlign::kLeft, VAlign::kMiddle, kInk);
  c.Write(path);
}

}  // namespace wsr::cli
