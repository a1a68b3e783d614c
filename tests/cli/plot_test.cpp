// The plots of 'wsr aoa --png', 'wsr profile-png' and 'wsr eval': valid PNGs of the size their layout
// declares, the estimate's marker where the axes put the reported maximum, the full error range.
// Expected pixels come from the documented axis mapping (linear between the panel edges) and the
// synthetic profile's known peak; no image is compared pixel by pixel.
#include <catch2/catch.hpp>

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "plot.hpp"
#include "results_json.hpp"
#include "run_command.hpp"
#include "test_data.hpp"
#include "wsr/core/angles.hpp"
#include "wsr/core/constants.hpp"

namespace fs = std::filesystem;
using wsr::cli::PixelRect;
using wsr::test::RunCommand;

namespace {

const std::string kWsr = WSR_CLI_PATH;

// A PNG read back with cairo (what any viewer would do); status is cairo's.
struct Image {
  cairo_surface_t* surface = nullptr;
  explicit Image(const std::string& path) : surface(cairo_image_surface_create_from_png(path.c_str())) {}
  ~Image() { cairo_surface_destroy(surface); }
  Image(const Image&) = delete;
  Image& operator=(const Image&) = delete;
  bool ok() const { return cairo_surface_status(surface) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(surface); }
  int height() const { return cairo_image_surface_get_height(surface); }
  void Rgb(int x, int y, int* r, int* g, int* b) const {
    const unsigned char* row = cairo_image_surface_get_data(surface) + y * cairo_image_surface_get_stride(surface);
    uint32_t px;
    std::memcpy(&px, row + 4 * x, 4);
    *r = (px >> 16) & 0xff;
    *g = (px >> 8) & 0xff;
    *b = px & 0xff;
  }
};

// Centroid of the strongly red pixels (the estimate's ring: no colour map or other mark is red) within
// 'r' widened by 'margin'; count = how many.
struct Centroid {
  double x = NAN, y = NAN;
  int count = 0;
};
Centroid RedCentroid(const Image& img, const PixelRect& r, int margin) {
  Centroid c;
  double sx = 0, sy = 0;
  for (int y = std::max(0, int(r.y) - margin); y < std::min(img.height(), int(r.y + r.h) + margin); ++y) {
    for (int x = std::max(0, int(r.x) - margin); x < std::min(img.width(), int(r.x + r.w) + margin); ++x) {
      int red, green, blue;
      img.Rgb(x, y, &red, &green, &blue);
      if (red > 170 && green < 90 && blue < 90) {
        sx += x + 0.5;
        sy += y + 0.5;
        ++c.count;
      }
    }
  }
  if (c.count) {
    c.x = sx / c.count;
    c.y = sy / c.count;
  }
  return c;
}

// A profile with one Gaussian bump of height 1 exactly on cell (i0, k0) and a lower one elsewhere.
wsr::aoa::AoaProfile BumpProfile(const wsr::aoa::AngleGrid& grid, int i0, int k0, int i1, int k1) {
  wsr::aoa::AoaProfile p;
  p.grid = grid;
  p.values.resize(grid.Cells());
  for (int k = 0; k < grid.n_polar; ++k) {
    for (int i = 0; i < grid.n_azimuth; ++i) {
      const double d0 = std::hypot(i - i0, k - k0), d1 = std::hypot(i - i1, k - k1);
      p.values[k * grid.n_azimuth + i] = std::exp(-d0 * d0 / 18.0) + 0.6 * std::exp(-d1 * d1 / 18.0);
    }
  }
  return p;
}

void WriteJson(const std::string& path, const nlohmann::json& j) { std::ofstream(path) << j.dump() << "\n"; }

}  // namespace

TEST_CASE("profile-png draws the estimate's marker on the reported maximum of a synthetic 3D profile") {
  const std::string dir = wsr::test::MakeTempDir("wsr_plot3d");
  // Full sphere, 1° cells: the maximum on azimuth −180 + 220 = 40°, polar 60° (elevation 30°).
  wsr::cli::ProfileFigure f;
  f.profile = BumpProfile(wsr::aoa::FullSphereGrid(360, 180), 220, 60, 60, 100);
  f.method = "spatial";
  f.neighbour = "tx9";
  f.peaks = {{40.0, 30.0, 60.0, 1.0}, {-120.0, -10.0, 100.0, 0.6}};
  f.truth_azimuth_deg = 45.0;
  f.truth_elevation_deg = 28.0;
  WriteJson(dir + "/p.json", wsr::cli::ProfileFigureToJson(f));
  const auto r = RunCommand(kWsr + " profile-png --profile " + dir + "/p.json --out " + dir + "/p.png");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);

  const wsr::cli::ProfileLayout l = wsr::cli::LayoutProfile(f);
  REQUIRE(l.has_map);
  CHECK_FALSE(l.has_marginal);
  const Image img(dir + "/p.png");
  REQUIRE(img.ok());
  CHECK(img.width() == l.width_px);
  CHECK(img.height() == l.height_px);
  // Linear axes between the map's edges: azimuth −180° … 180° across, polar 0° … 180° down.
  const double x = l.map.x + (40.0 + 180.0) / 360.0 * l.map.w;
  const double y = l.map.y + 60.0 / 180.0 * l.map.h;
  const Centroid c = RedCentroid(img, l.map, 12);
  REQUIRE(c.count > 20);
  CHECK(std::abs(c.x - x) < 1.5);
  CHECK(std::abs(c.y - y) < 1.5);
  fs::remove_all(dir);
}

TEST_CASE("planar-free-scale peaks are drawn on the row of their maximum and on the azimuth profile") {
  // The steered window θ 65°…115° in 1° rows; the maximum on azimuth −75° (index 105), row 10 (θ 75°).
  wsr::aoa::AngleGrid grid{360, 50, -180.0, 180.0, 65.0, 115.0, false};
  wsr::pipeline::BearingEstimate est;
  est.profile = BumpProfile(grid, 105, 10, 300, 40);
  // As the estimator reports planar-free-scale peaks: from the azimuth profile, θ = 90°.
  wsr::aoa::ProfilePeak peak;
  peak.azimuth_index = 105;
  peak.azimuth_deg = -75.0;
  peak.polar_deg = 90.0;
  peak.magnitude = 1.0;
  est.top_peaks = {peak};
  wsr::pipeline::BearingConfig config;
  config.method = wsr::pipeline::SteeringMethod::kPlanarFreeScale;
  const wsr::cli::ProfileFigure f = wsr::cli::MakeProfileFigure(est, config);
  REQUIRE(f.peaks.size() == 1);
  CHECK(f.peaks[0].map_polar_deg == Approx(75.0));
  CHECK(f.peaks[0].elevation_deg == Approx(0.0));  // planar methods report no elevation

  const std::string dir = wsr::test::MakeTempDir("wsr_plotpfs");
  WriteJson(dir + "/p.json", wsr::cli::ProfileFigureToJson(f));
  const auto r = RunCommand(kWsr + " profile-png --profile " + dir + "/p.json --out " + dir + "/p.png");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const wsr::cli::ProfileLayout l = wsr::cli::LayoutProfile(f);
  REQUIRE(l.has_map);
  REQUIRE(l.has_marginal);
  const Image img(dir + "/p.png");
  REQUIRE(img.ok());
  CHECK(img.width() == l.width_px);
  CHECK(img.height() == l.height_px);
  const double x = l.map.x + (-75.0 + 180.0) / 360.0 * l.map.w;
  const Centroid on_map = RedCentroid(img, l.map, 0);
  REQUIRE(on_map.count > 20);
  CHECK(std::abs(on_map.x - x) < 1.5);
  CHECK(std::abs(on_map.y - (l.map.y + (75.0 - 65.0) / 50.0 * l.map.h)) < 1.5);
  // Azimuth profile: power 0 at the bottom edge, kMarginalTop at the top edge.
  const Centroid on_profile = RedCentroid(img, l.marginal, 0);
  REQUIRE(on_profile.count > 20);
  CHECK(std::abs(on_profile.x - x) < 1.5);
  CHECK(std::abs(on_profile.y - (l.marginal.y + (1.0 - 1.0 / l.kMarginalTop) * l.marginal.h)) < 1.5);
  fs::remove_all(dir);
}

TEST_CASE("the error CDF's axis reaches the largest error and the curve climbs to 1 there") {
  const std::string dir = wsr::test::MakeTempDir("wsr_plotcdf");
  wsr::cli::CdfFigure f;
  f.title = "test";
  // Pure red: the only red in the figure. Half the samples at 5°, half at 170°.
  f.panels.push_back({"one", {{"errors", {5.0, 5.0, 170.0, 170.0}, {1.0, 0.0, 0.0}, false}}});
  wsr::cli::DrawErrorCdfPng(f, dir + "/cdf.png");
  const wsr::cli::CdfLayout l = wsr::cli::LayoutCdf(f);
  REQUIRE(l.panels.size() == 1);
  CHECK(l.error_max_deg[0] >= 170.0);
  CHECK(l.error_max_deg[0] <= 180.0);
  const Image img(dir + "/cdf.png");
  REQUIRE(img.ok());
  CHECK(img.width() == l.width_px);
  CHECK(img.height() == l.height_px);
  const PixelRect& p = l.panels[0];
  auto x_of = [&](double e) { return p.x + e / l.error_max_deg[0] * p.w; };
  auto y_of = [&](double frac) { return p.y + (1.0 - frac) * p.h; };
  // The rise from 0.5 to 1 at 170°: a thin column of red around x(170), half-way up.
  const Centroid rise = RedCentroid(img, {x_of(170.0) - 3, y_of(0.75) - 3, 6, 6}, 0);
  CHECK(rise.count > 0);
  CHECK(std::abs(rise.x - x_of(170.0)) < 1.5);
  // Between 5° and 170° the curve stays at 0.5.
  const Centroid flat = RedCentroid(img, {x_of(90.0) - 3, y_of(0.5) - 3, 6, 6}, 0);
  CHECK(flat.count > 0);
  CHECK(std::abs(flat.y - y_of(0.5)) < 1.5);
  fs::remove_all(dir);
}

TEST_CASE("wsr aoa writes the reported peaks and the truth into the profile file, and profile-png draws it") {
  const std::string root = wsr::test::RealRunsDir();
  const std::string d = root + "/Dataset/2D-Displacement_raw_data/LOS_Set_A/0627_2D-multi-link_A_L1/";
  const std::string out = wsr::test::MakeTempDir("wsr_plotaoa");
  const auto r =
      RunCommand(kWsr + " aoa --rx-csi " + d + "csi_rx_2021-06-27_202550.dat --tx-csi tx3=" + d +
                 "csi_tx3_2021-06-27_202550.dat --trajectory t265:" + d +
                 "t265_rx_trajectory_2021-06-27_202550_.csv --groundtruth " + d +
                 "groundtruth_positions.json --profile-out " + out + " --png " + out + " --json " + out + "/aoa.json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  std::ifstream in_aoa(out + "/aoa.json"), in_profile(out + "/tx3_profile.json");
  const auto sample = nlohmann::json::parse(in_aoa)["samples"][0];
  const auto profile = nlohmann::json::parse(in_profile);
  // The file's peaks are the estimate's (same order, azimuth and magnitude), and its truth the sample's.
  REQUIRE(profile["peaks"].size() == sample["top_peaks"].size());
  REQUIRE_FALSE(profile["peaks"].empty());
  for (std::size_t i = 0; i < profile["peaks"].size(); ++i) {
    CHECK(profile["peaks"][i]["azimuth_deg"].get<double>() == sample["top_peaks"][i]["azimuth_deg"].get<double>());
    CHECK(profile["peaks"][i]["magnitude"].get<double>() == sample["top_peaks"][i]["magnitude"].get<double>());
  }
  CHECK(profile["peaks"][0]["azimuth_deg"].get<double>() == sample["estimated_azimuth_deg"].get<double>());
  CHECK(profile["groundtruth"]["azimuth_deg"].get<double>() == sample["groundtruth_azimuth_deg"].get<double>());
  CHECK(profile["displacement"] == "t265");
  CHECK(profile["neighbour"] == "tx3");
  CHECK(profile["method"] == "planar_free_scale");

  const wsr::cli::ProfileLayout l =
      wsr::cli::LayoutProfile(wsr::cli::ProfileFigureFromJson(profile, out + "/tx3_profile.json"));
  for (const std::string& png : {out + "/tx3_profile.png", out + "/again.png"}) {
    if (png == out + "/again.png") {
      const auto again = RunCommand(kWsr + " profile-png --profile " + out + "/tx3_profile.json --out " + png);
      INFO(again.err);
      REQUIRE(again.exit_code == 0);
    }
    const Image img(png);
    REQUIRE(img.ok());
    CHECK(img.width() == l.width_px);
    CHECK(img.height() == l.height_px);
  }
  fs::remove_all(out);
}

TEST_CASE("wsr eval writes an error CDF with a LOS and an NLOS panel") {
  const std::string root = wsr::test::RealRunsDir();
  const std::string out = wsr::test::MakeTempDir("wsr_plotcdf_eval");
  const auto r = RunCommand(kWsr + " eval --dataset " + root + " --displacement t265 --jobs 2 --out " + out);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const Image img(out + "/error_cdf.png");
  REQUIRE(img.ok());
  wsr::cli::CdfFigure two;
  two.panels.resize(2);
  CHECK(img.width() == wsr::cli::LayoutCdf(two).width_px);
  CHECK(img.height() > 400);
  fs::remove_all(out);
}

TEST_CASE("without any font the plot is still written") {
  const std::string dir = wsr::test::MakeTempDir("wsr_plotnofont");
  // A fontconfig configuration that knows no font directory.
  std::ofstream(dir + "/fonts.conf") << "<?xml version=\"1.0\"?>\n<!DOCTYPE fontconfig SYSTEM \"fonts.dtd\">\n"
                                     << "<fontconfig><cachedir>" << dir << "/cache</cachedir></fontconfig>\n";
  wsr::cli::ProfileFigure f;
  f.profile = BumpProfile(wsr::aoa::AngleGrid{360, 1, -180.0, 180.0, 90.0, 90.0, false}, 100, 0, 250, 0);
  f.method = "planar";
  f.peaks = {{-80.0, 0.0, 90.0, 1.0}};
  WriteJson(dir + "/p.json", wsr::cli::ProfileFigureToJson(f));
  const auto r = RunCommand("FONTCONFIG_FILE=" + dir + "/fonts.conf " + kWsr + " profile-png --profile " + dir +
                            "/p.json --out " + dir + "/p.png");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const Image img(dir + "/p.png");
  REQUIRE(img.ok());
  CHECK(img.width() == wsr::cli::LayoutProfile(f).width_px);
  fs::remove_all(dir);
}

TEST_CASE("profile-png names the file and the field of a broken profile and exits 2") {
  const std::string dir = wsr::test::MakeTempDir("wsr_plotbad");
  wsr::cli::ProfileFigure f;
  f.profile = BumpProfile(wsr::aoa::AngleGrid{360, 1, -180.0, 180.0, 90.0, 90.0, false}, 100, 0, 250, 0);
  f.method = "planar";
  f.peaks = {{-80.0, 0.0, 90.0, 1.0}};
  nlohmann::json j = wsr::cli::ProfileFigureToJson(f);
  j["peaks"][0].erase("magnitude");
  WriteJson(dir + "/bad.json", j);
  const auto r = RunCommand(kWsr + " profile-png --profile " + dir + "/bad.json --out " + dir + "/p.png");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find(dir + "/bad.json") != std::string::npos);
  CHECK(r.err.find("peaks[0]") != std::string::npos);
  CHECK(r.err.find("magnitude") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/p.png"));
  // A field of the wrong type is named the same way.
  j = wsr::cli::ProfileFigureToJson(f);
  j["grid"]["inclusive_endpoints"] = "yes";
  WriteJson(dir + "/bad2.json", j);
  const auto r2 = RunCommand(kWsr + " profile-png --profile " + dir + "/bad2.json --out " + dir + "/p.png");
  CHECK(r2.exit_code == 2);
  CHECK(r2.err.find(dir + "/bad2.json") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("a profile file from before the peaks were written is drawn, with a note that it lists none") {
  const std::string dir = wsr::test::MakeTempDir("wsr_plotold");
  // The earlier --profile-out layout: only the angles and the values.
  nlohmann::json az = nlohmann::json::array(), row = nlohmann::json::array();
  for (int i = 0; i < 360; ++i) {
    az.push_back(-180.0 + i);
    row.push_back(std::exp(-(i - 100) * (i - 100) / 50.0));
  }
  WriteJson(dir + "/old.json", {{"azimuth_deg", az}, {"polar_deg", {90.0}}, {"values", {row}}});
  const auto r = RunCommand(kWsr + " profile-png --profile " + dir + "/old.json --out " + dir + "/p.png");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("no reported peaks") != std::string::npos);
  const Image img(dir + "/p.png");
  CHECK(img.ok());
  fs::remove_all(dir);
}

TEST_CASE("The range slice of a spherical wave peaks at the source's bearing and range from the start") {
  // A 1 m semicircle from the origin and a point source 3 m away at 20°: h_t = e^{−jκ|q − d_t|}.
  const double kappa = wsr::TwoWayWavenumberRadPerM(wsr::ChannelCentreHz(108));
  const Eigen::Vector3d q(3.0 * std::cos(wsr::DegToRad(20.0)), 3.0 * std::sin(wsr::DegToRad(20.0)), 0.0);
  wsr::pipeline::LinkAperture aperture;
  wsr::aoa::SubcarrierChannel ch;
  ch.wavenumber_rad_per_m = kappa;
  for (int t = 0; t < 900; ++t) {
    const double a = wsr::kPi * t / 899.0;
    const Eigen::Vector3d d(0.32 * std::sin(a), 0.32 * (1.0 - std::cos(a)), 0.0);
    aperture.data.displacement_m.push_back(d);
    ch.values.push_back(std::polar(1.0, -kappa * (q - d).norm()));
  }
  aperture.data.channels.push_back(ch);
  wsr::pipeline::BearingConfig config;
  config.method = wsr::pipeline::SteeringMethod::kPlanar;
  config.origin = wsr::pipeline::BearingOrigin::kStartPose;
  const wsr::pipeline::BearingEstimate est = wsr::pipeline::EstimateBearing(aperture, config);
  const std::optional<wsr::cli::RangeSliceFigure> slice = wsr::cli::MakeRangeSlice(aperture, est, config);
  REQUIRE(slice.has_value());
  const std::size_t best =
      static_cast<std::size_t>(std::max_element(slice->values.begin(), slice->values.end()) - slice->values.begin());
  const std::size_t n_az = slice->azimuth_deg.size();
  CHECK(slice->values[best] == Approx(1.0));
  // The grid's steps: 0.25° of azimuth, 1/60 m⁻¹ of inverse range (the truth is 1/3 m⁻¹).
  CHECK(std::abs(slice->azimuth_deg[best % n_az] - 20.0) <= 0.25);
  CHECK(std::abs(slice->inverse_range_per_m[best / n_az] - 1.0 / 3.0) <= 1.0 / 60.0);
  const std::string dir = wsr::test::MakeTempDir("wsr_plotrange");
  wsr::cli::DrawRangeSlicePng(*slice, dir + "/range.png");
  const Image img(dir + "/range.png");
  CHECK(img.ok());
  std::filesystem::remove_all(dir);
}
