#include "sources/air_channel.hpp"

#include <algorithm>
#include <cmath>

#include "wsr/core/angles.hpp"
#include "wsr/core/constants.hpp"

namespace wsr::csi_capture {

double RobotMotion::EndTimeS() const {
  if (radius_m <= 0.0 || sweep_deg == 0.0 || speed_mps <= 0.0) return wait_s;
  return wait_s + radius_m * std::abs(DegToRad(sweep_deg)) / speed_mps;
}

Eigen::Vector3d RobotMotion::PositionAt(double t_s) const {
  if (radius_m <= 0.0 || sweep_deg == 0.0 || speed_mps <= 0.0 || t_s <= wait_s) return start_m;
  const double sweep = DegToRad(sweep_deg);
  const double turned = std::min(std::abs(sweep), speed_mps * (t_s - wait_s) / radius_m);
  const double dir = sweep > 0 ? 1.0 : -1.0;
  const double h = DegToRad(heading_deg);
  // Centre to the left (CCW) or right of the start heading.
  const Eigen::Vector3d centre = start_m + dir * radius_m * Eigen::Vector3d(-std::sin(h), std::cos(h), 0.0);
  const double a0 = h - dir * kPi / 2.0;
  const double a = a0 + dir * turned;
  return centre + radius_m * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
}

double PlaneWaveLosChannel::PathLengthM(const AirRobot& tx, const AirRobot& rx, double t_s) const {
  const Eigen::Vector3d s_tx = tx.motion.start_m, s_rx = rx.motion.start_m;
  const Eigen::Vector3d delta = s_rx - s_tx;
  const double d0 = delta.norm();
  const Eigen::Vector3d u = d0 > 0 ? Eigen::Vector3d(delta / d0) : Eigen::Vector3d(1, 0, 0);
  return d0 + u.dot((rx.motion.PositionAt(t_s) - s_rx) - (tx.motion.PositionAt(t_s) - s_tx));
}

csi::CsiRecord PlaneWaveLosChannel::Synthesize(const AirRobot& tx, const AirRobot& rx, double t_s,
                                               double common_phase_rad, std::mt19937_64& rng) const {
  std::normal_distribution<double> normal(0.0, 1.0);
  const double d = PathLengthM(tx, rx, t_s);
  const double fc = ChannelCentreHz(params_.channel);
  const double delay_s = params_.delay_std_ns * 1e-9 * normal(rng);
  const double noise_sigma = params_.iq_rms / std::sqrt(std::pow(10.0, params_.snr_db / 10.0));
  const int nrx = std::clamp(params_.receive_chains, 1, 3);

  csi::CsiRecord r;
  r.nrx = static_cast<uint8_t>(nrx);
  r.ntx = 1;
  r.iq.resize(2 * kNumSubcarriers * nrx);
  auto q = [](double v) { return static_cast<int8_t>(std::clamp(std::lround(v), -128L, 127L)); };
  for (int s = 0; s < kNumSubcarriers; ++s) {
    const double f = fc + SubcarrierOffsetHz(s);
    const double phase =
        -2.0 * kPi * f * d / kSpeedOfLightMps + common_phase_rad - 2.0 * kPi * SubcarrierOffsetHz(s) * delay_s;
    for (int c = 0; c < nrx; ++c) {
      const double amp = c == 0 ? params_.iq_rms : 0.0;
      const double re = amp * std::cos(phase) + noise_sigma / std::sqrt(2.0) * normal(rng);
      const double im = amp * std::sin(phase) + noise_sigma / std::sqrt(2.0) * normal(rng);
      const std::size_t m = static_cast<std::size_t>(s * nrx + c);
      r.iq[2 * m] = q(re);
      r.iq[2 * m + 1] = q(im);
    }
  }
  // Header fields so that TotalRssDbm() gives the free-space received power.
  const double lambda = kSpeedOfLightMps / fc;
  const double p_rx_dbm = params_.tx_power_dbm + 20.0 * std::log10(lambda / (4.0 * kPi * std::max(d, 0.1)));
  r.rssi_a_db = 39;
  r.rssi_b_db = nrx > 1 ? 11 : 0;
  r.rssi_c_db = nrx > 2 ? 11 : 0;
  double sum = std::pow(10.0, r.rssi_a_db / 10.0);
  if (r.rssi_b_db) sum += std::pow(10.0, r.rssi_b_db / 10.0);
  if (r.rssi_c_db) sum += std::pow(10.0, r.rssi_c_db / 10.0);
  r.agc_db = static_cast<uint8_t>(std::clamp(std::lround(10.0 * std::log10(sum) - 44.0 - p_rx_dbm), 0L, 127L));
  r.noise_dbm = -127;
  r.antenna_sel = 0x24;  // perm 1,2,3
  r.rate_flags = 0x101;  // HT MCS 1, as every dataset record
  return r;
}

}  // namespace wsr::csi_capture
