#include "results_json.hpp"

#include <cmath>
#include <optional>

#include "wsr/core/angles.hpp"
#include "wsr/core/error.hpp"

namespace wsr::cli {

nlohmann::json SampleToJson(const dataset::Sample& s) {
  nlohmann::json peaks = nlohmann::json::array();
  for (const aoa::ProfilePeak& p : s.top_peaks) {
    peaks.push_back(
        {{"azimuth_deg", p.azimuth_deg}, {"elevation_deg", 90.0 - p.polar_deg}, {"magnitude", p.magnitude}});
  }
  nlohmann::json j = {{"set", s.set},
                      {"location", s.location},
                      {"run", s.run},
                      {"neighbour", s.neighbour},
                      {"mac", s.mac},
                      {"rx_id", s.rx_id},
                      {"status", ToString(s.status)},
                      {"groundtruth_azimuth_deg", s.groundtruth_azimuth_deg},
                      {"groundtruth_elevation_deg", 90.0 - s.groundtruth_polar_deg},
                      {"estimated_azimuth_deg", nullptr},
                      {"estimated_elevation_deg", nullptr},
                      {"azimuth_error_deg", nullptr},
                      {"profile_variance", nullptr},
                      {"rejected", s.rejected},
                      {"top_peaks", peaks},
                      {"packets_forward", s.packets_forward},
                      {"packets_reverse", s.packets_reverse},
                      {"packets_paired", s.packets_paired},
                      {"packets_used", s.packets_used},
                      {"compute_ms", s.compute_ms}};
  if (s.status == pipeline::BearingStatus::kOk) {
    j["estimated_azimuth_deg"] = s.estimated_azimuth_deg;
    j["estimated_elevation_deg"] = s.estimated_elevation_deg;
    j["azimuth_error_deg"] = s.azimuth_error_deg;
    j["profile_variance"] = s.profile_variance;
    j["profile_channels"] = s.profile_channels;
    j["origin"] = ToString(s.origin);
    j["origin_offset_m"] = {s.bearing_origin_m.x(), s.bearing_origin_m.y(), s.bearing_origin_m.z()};
    j["aperture_centroid_m"] = {s.aperture_centroid_m.x(), s.aperture_centroid_m.y(), s.aperture_centroid_m.z()};
    j["plane_azimuth_deg"] = s.plane_azimuth_deg;
    j["groundtruth_range_m"] = s.groundtruth_range_m;
    // Finite values only (JSON has no NaN/∞): null when not estimated or unbounded.
    const auto finite = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    j["estimated_range_m"] = finite(s.estimated_range_m);
    j["range_sigma_m"] = finite(s.range_sigma_m);
    j["range_resolved"] = s.range_resolved;
    j["range_error_m"] = finite(s.range_error_m);
    j["single_neighbour_error_m"] = finite(s.single_neighbour_error_m);
    if (s.near_field) {
      // The near-field ridge: per inverse range (1/m, nearest first, 0 = plane wave), the best
      // normalized power and its azimuth from the origin.
      j["range_ridge"] = {{"inverse_range_per_m", s.near_field->ridge_inverse_range_per_m},
                          {"power", s.near_field->ridge_power},
                          {"azimuth_deg", s.near_field->ridge_azimuth_deg}};
    }
  } else {
    j["detail"] = s.detail;
  }
  return j;
}

nlohmann::json LocalizationToJson(const dataset::RunLocalization& l) {
  nlohmann::json j = {{"set", l.set},
                      {"location", l.location},
                      {"run", l.run},
                      {"status", l.status},
                      {"rx_true", {l.rx_true_m.x(), l.rx_true_m.y()}},
                      {"rx_est", nullptr},
                      {"error_m", nullptr},
                      {"rays_used", l.rays_used}};
  if (l.ranges_used > 0) j["ranges_used"] = l.ranges_used;
  if (l.ok) {
    j["rx_est"] = {l.rx_est_m.x(), l.rx_est_m.y()};
    j["error_m"] = l.error_m;
  }
  return j;
}

nlohmann::json RunToWsrJson(const dataset::RunResult& run, const pipeline::BearingConfig& config,
                            const std::string& displacement) {
  nlohmann::json out = nlohmann::json::object();
  int key = 1;
  for (const dataset::Sample& s : run.samples) {
    if (s.status != pipeline::BearingStatus::kOk) continue;
    nlohmann::json peaks = nlohmann::json::object();
    for (std::size_t p = 0; p < s.top_peaks.size(); ++p) {
      const aoa::ProfilePeak& pk = s.top_peaks[p];
      const double az_err = WrapDeg180(s.groundtruth_azimuth_deg - pk.azimuth_deg);
      const double el_err = WrapDeg180(s.groundtruth_polar_deg - pk.polar_deg);
      peaks[std::to_string(p + 1)] = {{"estimated_azimuth", pk.azimuth_deg},
                                      {"estimated_elevation", pk.polar_deg},
                                      {"azimuth_error", az_err},
                                      {"elevation_error", el_err},
                                      {"Total_AOA_Error", std::sqrt(az_err * az_err + el_err * el_err)},
                                      {"magnitude", pk.magnitude}};
    }
    auto pos = [](const Eigen::Vector3d& v) {
      return nlohmann::json{{"x", v.x()}, {"y", v.y()}, {"z", v.z()}, {"yaw", 0.0}};
    };
    out[std::to_string(key++)] = {
        {"a_INFO_Transmitting_robot",
         {{"Name", s.neighbour},
          {"MAC_ID", s.mac},
          {"groundtruth_position",
           {{"x", s.neighbour_position_m.x()}, {"y", s.neighbour_position_m.y()}, {"z", s.neighbour_position_m.z()}}},
          {"groundtruth_azimuth", s.groundtruth_azimuth_deg},
          {"groundtruth_elevation", s.groundtruth_polar_deg}}},
        {"b_INFO_Receiving_robot",
         {{"id", s.rx_id},
          {"displacement_type", displacement},
          {"estimated_start_position", pos(s.estimated_start_position_m)},
          {"groundtruth_start_position", pos(s.rx_start_position_m)}}},
        {"c_INFO_Performance",
         {{"azimuth_profile_resolution", config.grid.n_azimuth},
          {"elevation_profile_resolution", config.grid.n_polar},
          {"Forward_channel_packets", s.packets_reverse},  // swapped as published (docs/reference-algorithm.md §11)
          {"Reverse_channel_packets", s.packets_forward},
          {"Packets_Used", s.packets_used},
          {"time(sec)", s.compute_ms / 1000.0},
          {"memory(GB)", 0.0}}},
        {"d_INFO_AOA_profile",
         {{"Profile_variance", s.profile_variance},
          {"Top_N_threshold", 100.0 * config.peaks.min_relative_magnitude},
          {"Peaks_above_threshold", s.peaks_above_threshold},
          {"Top_N_peaks", peaks}}}};
  }
  return out;
}

nlohmann::json ProfileFigureToJson(const ProfileFigure& f) {
  const aoa::AoaProfile& p = f.profile;
  const aoa::AngleGrid& g = p.grid;
  nlohmann::json az = nlohmann::json::array(), pol = nlohmann::json::array(), rows = nlohmann::json::array();
  for (int i = 0; i < g.n_azimuth; ++i) az.push_back(g.AzimuthDeg(i));
  for (int k = 0; k < g.n_polar; ++k) {
    pol.push_back(g.n_polar == 1 ? g.polar_min_deg : g.PolarDeg(k));
    nlohmann::json row = nlohmann::json::array();
    for (int i = 0; i < g.n_azimuth; ++i) row.push_back(p.At(i, k));
    rows.push_back(row);
  }
  nlohmann::json peaks = nlohmann::json::array();
  for (const ReportedPeak& pk : f.peaks) {
    peaks.push_back({{"azimuth_deg", pk.azimuth_deg},
                     {"elevation_deg", pk.elevation_deg},
                     {"map_polar_deg", pk.map_polar_deg},
                     {"magnitude", pk.magnitude}});
  }
  nlohmann::json truth = nullptr;
  if (f.truth_azimuth_deg) {
    truth = {{"azimuth_deg", *f.truth_azimuth_deg}, {"elevation_deg", nullptr}};
    if (f.truth_elevation_deg) truth["elevation_deg"] = *f.truth_elevation_deg;
  }
  nlohmann::json j = {{"run", f.run},
                      {"neighbour", f.neighbour},
                      {"displacement", f.displacement},
                      {"method", f.method},
                      {"grid",
                       {{"n_azimuth", g.n_azimuth},
                        {"n_polar", g.n_polar},
                        {"azimuth_min_deg", g.azimuth_min_deg},
                        {"azimuth_max_deg", g.azimuth_max_deg},
                        {"polar_min_deg", g.polar_min_deg},
                        {"polar_max_deg", g.polar_max_deg},
                        {"inclusive_endpoints", g.inclusive_endpoints}}},
                      {"azimuth_deg", az},
                      {"polar_deg", pol},
                      {"values", rows},
                      {"peaks", peaks},
                      {"profile_variance", nullptr},
                      {"rejected", nullptr},
                      {"groundtruth", truth}};
  if (f.profile_variance) j["profile_variance"] = *f.profile_variance;
  if (f.rejected) j["rejected"] = *f.rejected;
  return j;
}

namespace {

double NumberField(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) {
    throw InputError(where + ": '" + key + "' must be a number");
  }
  return j[key].get<double>();
}

std::optional<double> OptionalNumber(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || j[key].is_null()) return std::nullopt;
  return NumberField(j, key, where);
}

std::string OptionalString(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || j[key].is_null()) return "";
  if (!j[key].is_string()) throw InputError(where + ": '" + key + "' must be a string");
  return j[key].get<std::string>();
}

ProfileFigure ProfileFromJsonUnchecked(const nlohmann::json& j, const std::string& path) {
  if (!j.is_object()) throw InputError(path + ": not a wsr profile (a JSON object)");
  for (const char* key : {"azimuth_deg", "polar_deg", "values"}) {
    if (!j.contains(key) || !j[key].is_array()) {
      throw InputError(path + ": not a wsr profile ('" + key + "' must be an array)");
    }
  }
  ProfileFigure f;
  const auto& az = j["azimuth_deg"];
  const auto& pol = j["polar_deg"];
  const auto& values = j["values"];
  if (az.size() < 2 || pol.empty() || values.size() != pol.size()) {
    throw InputError(path + ": inconsistent profile sizes (" + std::to_string(az.size()) + " azimuths, " +
                     std::to_string(pol.size()) + " polar angles, " + std::to_string(values.size()) + " rows)");
  }
  aoa::AngleGrid& g = f.profile.grid;
  if (j.contains("grid")) {
    const auto& jg = j["grid"];
    const std::string where = path + ": grid";
    g.n_azimuth = static_cast<int>(NumberField(jg, "n_azimuth", where));
    g.n_polar = static_cast<int>(NumberField(jg, "n_polar", where));
    g.azimuth_min_deg = NumberField(jg, "azimuth_min_deg", where);
    g.azimuth_max_deg = NumberField(jg, "azimuth_max_deg", where);
    g.polar_min_deg = NumberField(jg, "polar_min_deg", where);
    g.polar_max_deg = NumberField(jg, "polar_max_deg", where);
    g.inclusive_endpoints = jg.value("inclusive_endpoints", false);
    if (g.n_azimuth != static_cast<int>(az.size()) || g.n_polar != static_cast<int>(pol.size())) {
      throw InputError(where + ": n_azimuth/n_polar do not match the azimuth_deg/polar_deg arrays");
    }
    if (!(g.azimuth_max_deg > g.azimuth_min_deg) || g.polar_max_deg < g.polar_min_deg ||
        (g.n_polar > 1 && !(g.polar_max_deg > g.polar_min_deg))) {
      throw InputError(where + ": empty or reversed angle range");
    }
  } else {
    // A profile from before the grid was written: a half-open grid from the sample angles.
    const double az_step = az[1].get<double>() - az[0].get<double>();
    if (!(az_step > 0.0)) throw InputError(path + ": azimuth_deg must increase");
    g.n_azimuth = static_cast<int>(az.size());
    g.n_polar = static_cast<int>(pol.size());
    g.azimuth_min_deg = az[0].get<double>();
    g.azimuth_max_deg = g.azimuth_min_deg + az_step * g.n_azimuth;
    g.polar_min_deg = pol[0].get<double>();
    g.polar_max_deg =
        pol.size() > 1 ? g.polar_min_deg + (pol[1].get<double>() - pol[0].get<double>()) * g.n_polar : g.polar_min_deg;
  }
  for (std::size_t k = 0; k < values.size(); ++k) {
    const auto& row = values[k];
    if (!row.is_array() || row.size() != az.size()) {
      throw InputError(path + ": values[" + std::to_string(k) + "] must hold " + std::to_string(az.size()) +
                       " numbers");
    }
    for (const auto& v : row) {
      if (!v.is_number()) throw InputError(path + ": values[" + std::to_string(k) + "] holds a non-number");
      f.profile.values.push_back(v.get<double>());
    }
  }
  f.run = OptionalString(j, "run", path);
  f.neighbour = OptionalString(j, "neighbour", path);
  f.displacement = OptionalString(j, "displacement", path);
  f.method = OptionalString(j, "method", path);
  f.profile_variance = OptionalNumber(j, "profile_variance", path);
  if (j.contains("rejected") && j["rejected"].is_boolean()) f.rejected = j["rejected"].get<bool>();
  if (j.contains("peaks")) {
    if (!j["peaks"].is_array()) throw InputError(path + ": 'peaks' must be an array");
    for (std::size_t i = 0; i < j["peaks"].size(); ++i) {
      const auto& jp = j["peaks"][i];
      const std::string where = path + ": peaks[" + std::to_string(i) + "]";
      ReportedPeak pk;
      pk.azimuth_deg = NumberField(jp, "azimuth_deg", where);
      pk.elevation_deg = OptionalNumber(jp, "elevation_deg", where).value_or(0.0);
      pk.map_polar_deg = OptionalNumber(jp, "map_polar_deg", where).value_or(90.0 - pk.elevation_deg);
      pk.magnitude = NumberField(jp, "magnitude", where);
      f.peaks.push_back(pk);
    }
  }
  if (j.contains("groundtruth") && !j["groundtruth"].is_null()) {
    const std::string where = path + ": groundtruth";
    f.truth_azimuth_deg = NumberField(j["groundtruth"], "azimuth_deg", where);
    f.truth_elevation_deg = OptionalNumber(j["groundtruth"], "elevation_deg", where);
  }
  return f;
}

}  // namespace

ProfileFigure ProfileFigureFromJson(const nlohmann::json& j, const std::string& path) {
  try {
    return ProfileFromJsonUnchecked(j, path);
  } catch (const nlohmann::json::exception& e) {  // a field of the wrong type
    throw InputError(path + ": " + e.what());
  }
}

}  // namespace wsr::cli
