#include "results_json.hpp"

#include <cmath>

#include "wsr/core/angles.hpp"

namespace wsr::cli {

nlohmann::json SampleToJson(const dataset::Sample& s) {
  nlohmann::json peaks = nlohmann::json::array();
  for (const ProfilePeak& p : s.top_peaks) {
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
  if (s.status == BearingStatus::kOk) {
    j["estimated_azimuth_deg"] = s.estimated_azimuth_deg;
    j["estimated_elevation_deg"] = s.estimated_elevation_deg;
    j["azimuth_error_deg"] = s.azimuth_error_deg;
    j["profile_variance"] = s.profile_variance;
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
  if (l.ok) {
    j["rx_est"] = {l.rx_est_m.x(), l.rx_est_m.y()};
    j["error_m"] = l.error_m;
  }
  return j;
}

nlohmann::json RunToWsrJson(const dataset::RunResult& run, const BearingConfig& config,
                            const std::string& displacement) {
  nlohmann::json out = nlohmann::json::object();
  int key = 1;
  for (const dataset::Sample& s : run.samples) {
    if (s.status != BearingStatus::kOk) continue;
    nlohmann::json peaks = nlohmann::json::object();
    for (std::size_t p = 0; p < s.top_peaks.size(); ++p) {
      const ProfilePeak& pk = s.top_peaks[p];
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

nlohmann::json ProfileToJson(const AoaProfile& p) {
  nlohmann::json az = nlohmann::json::array(), pol = nlohmann::json::array(), rows = nlohmann::json::array();
  for (int i = 0; i < p.grid.n_azimuth; ++i) az.push_back(p.grid.AzimuthDeg(i));
  for (int k = 0; k < p.grid.n_polar; ++k) {
    pol.push_back(p.grid.n_polar == 1 ? p.grid.polar_min_deg : p.grid.PolarDeg(k));
    nlohmann::json row = nlohmann::json::array();
    for (int i = 0; i < p.grid.n_azimuth; ++i) row.push_back(p.At(i, k));
    rows.push_back(row);
  }
  return {{"azimuth_deg", az}, {"polar_deg", pol}, {"values", rows}};
}

}  // namespace wsr::cli
