#pragma once
// The two plots of the command line, drawn with cairo and written as PNG:
//  - the AOA profile of one link (wsr aoa --png, wsr profile-png): the (azimuth, elevation) map with a
//    colour bar and/or the azimuth profile, the peaks the estimate reported, the ground truth;
//  - the CDF of |azimuth error| of an evaluation (wsr eval): one panel per class of samples.

#include <optional>
#include <string>
#include <vector>

#include "canvas.hpp"
#include "wsr/aoa/bartlett_profile.hpp"
#include "wsr/pipeline/bearing_pipeline.hpp"

namespace wsr::cli {

// A peak as the estimate reported it.
struct ReportedPeak {
  double azimuth_deg = 0.0;
  double elevation_deg = 0.0;   // as reported: 0 for the planar methods, which do not estimate it
  double map_polar_deg = 90.0;  // the profile row the peak's value lies on: where it is drawn on the map
  double magnitude = 0.0;       // profile value (normalized: the maximum is 1)
};

// Everything a profile plot shows; 'wsr aoa --profile-out' writes it (results_json.hpp).
struct ProfileFigure {
  aoa::AoaProfile profile;
  std::string method;  // "planar-free-scale", "planar", "spatial" or "compat"
  std::string run, neighbour, displacement;
  std::vector<ReportedPeak> peaks;  // the reported top-N, in order: peaks[0] is the estimate (the maximum)
  std::optional<double> profile_variance;
  std::optional<bool> rejected;
  std::optional<double> truth_azimuth_deg;
  std::optional<double> truth_elevation_deg;
};

// The profile and reported peaks of an estimate made with 'config' (run, neighbour, displacement and
// truth are left for the caller). For planar-free-scale the peaks come from the azimuth profile (the
// maximum over the steered elevations); map_polar_deg is the row where that maximum lies.
ProfileFigure MakeProfileFigure(const pipeline::BearingEstimate& estimate, const pipeline::BearingConfig& config);

// "planar-free-scale" etc., or "compat", as in the profile file.
std::string MethodName(const pipeline::BearingConfig& config);

// Where a profile plot puts things. Both panels share the azimuth axis: azimuth_min_deg at the left
// edge, azimuth_max_deg at the right edge (linear). The map shows polar_min_deg at its top edge and
// polar_max_deg at its bottom edge (linear; labelled as elevation = 90° − polar); each cell is drawn
// centred on its grid angle. The azimuth-profile panel's y axis runs linearly from 0 at the bottom edge
// to kMarginalTop at the top edge.
struct ProfileLayout {
  static constexpr double kMarginalTop = 1.1;
  int width_px = 0, height_px = 0;
  bool has_map = false;       // more than one polar row
  bool has_marginal = false;  // planar methods: the azimuth profile as a line plot
  PixelRect map, marginal, colour_bar;
  double azimuth_min_deg = -180.0, azimuth_max_deg = 180.0;
  double polar_min_deg = 0.0, polar_max_deg = 180.0;
};
ProfileLayout LayoutProfile(const ProfileFigure& figure);

// Draws 'figure' (title: the given one, or one naming neighbour, run and displacement). Throws
// InputError naming the file when it cannot be written.
void DrawProfilePng(const ProfileFigure& figure, const std::string& title, const std::string& path);

// The near-field profile of one link over bearing × range (origin start_pose / end_pose): relative
// Bartlett power (maximum 1) on a grid of azimuths around the estimate and inverse ranges from the
// grid's nearest range to r = ∞ (the plane wave, the top row), at the estimate's polar angle.
struct RangeSliceFigure {
  std::string title;
  std::vector<double> azimuth_deg;          // columns, ascending
  std::vector<double> inverse_range_per_m;  // rows, descending (nearest first, 0 = ∞ last)
  std::vector<double> values;               // [row · azimuths + column], normalized
  double estimate_azimuth_deg = 0.0;
  double estimate_range_m = 0.0;  // ∞ allowed
  bool range_resolved = false;
  std::optional<double> truth_azimuth_deg;
  std::optional<double> truth_range_m;
};

// Computes the slice for an estimate that ran the near-field search (est.near_field.valid), else
// nullopt: 121 azimuths over ±15° of the estimate, 61 inverse ranges uniform from the nearest range.
std::optional<RangeSliceFigure> MakeRangeSlice(const pipeline::LinkAperture& aperture,
                                               const pipeline::BearingEstimate& estimate,
                                               const pipeline::BearingConfig& config);

// x: azimuth; y: inverse range (top: r = ∞), labelled in metres. Throws InputError naming the file
// when it cannot be written.
void DrawRangeSlicePng(const RangeSliceFigure& figure, const std::string& path);

// Empirical CDFs of |error|, one panel per class of samples.
struct CdfCurve {
  std::string label;
  std::vector<double> abs_errors_deg;
  Rgb colour;
  bool dashed = false;
};
struct CdfPanel {
  std::string title;
  std::vector<CdfCurve> curves;
};
struct CdfFigure {
  std::string title, subtitle;
  std::vector<CdfPanel> panels;
};

// Panel frames of a CDF figure; each panel's x axis runs from 0 to at least its largest error (never
// clipped), y from 0 (bottom) to 1 (top).
struct CdfLayout {
  int width_px = 0, height_px = 0;
  std::vector<PixelRect> panels;
  std::vector<double> error_max_deg;  // each panel's x axis: 0 at the left edge, this at the right edge
};
CdfLayout LayoutCdf(const CdfFigure& figure);

// Throws InputError naming the file when it cannot be written.
void DrawErrorCdfPng(const CdfFigure& figure, const std::string& path);

}  // namespace wsr::cli
