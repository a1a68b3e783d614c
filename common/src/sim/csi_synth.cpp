#include "wsr/sim/csi_synth.hpp"

#include <algorithm>
#include <cmath>

namespace wsr::sim {

namespace {

int8_t QuantizeInt8(double v) { return static_cast<int8_t>(std::clamp(std::lround(v), -128L, 127L)); }

}  // namespace

CsiSynthesizer::CsiSynthesizer(const RadioSpec& radio) : radio_(radio) {}

double CsiSynthesizer::ReceivedPowerDbm(const SubcarrierResponse& h) const {
  double p = 0.0;
  for (const auto& v : h) p += std::norm(v);
  p /= kNumSubcarriers;
  return radio_.tx_power_dbm + 10.0 * std::log10(std::max(p, 1e-30));
}

SubcarrierResponse CsiSynthesizer::Impaired(const SubcarrierResponse& h, const FrameImpairments& imp) const {
  SubcarrierResponse out{};
  for (int s = 0; s < kNumSubcarriers; ++s) {
    const double phase = imp.common_phase_rad - 2.0 * kPi * SubcarrierOffsetHz(s) * imp.detection_delay_s;
    out[s] = h[s] * std::polar(1.0, phase);
  }
  return out;
}

csi::CsiRecord CsiSynthesizer::Synthesize(const SubcarrierResponse& h, const FrameImpairments& imp,
                                          const double chain_phase_rad[3], Rng& rng) const {
  const int nrx = radio_.receive_chains;
  const int nsig = std::min(radio_.signal_chains, nrx);
  const SubcarrierResponse clean = Impaired(h, imp);

  double signal_power = 0.0;
  for (const auto& v : clean) signal_power += std::norm(v);
  signal_power /= kNumSubcarriers;
  // Complex noise of total power P/SNR: each of I and Q gets half.
  const double noise_std = std::sqrt(signal_power / std::pow(10.0, radio_.snr_db / 10.0) / 2.0);

  // Noisy values of the signal chains.
  std::vector<std::complex<double>> chains(static_cast<std::size_t>(nsig) * kNumSubcarriers);
  double rx_power = 0.0;
  for (int c = 0; c < nsig; ++c) {
    const std::complex<double> rot = std::polar(1.0, chain_phase_rad[c]);
    for (int s = 0; s < kNumSubcarriers; ++s) {
      const std::complex<double> v =
          clean[s] * rot + std::complex<double>(rng.Normal(0.0, noise_std), rng.Normal(0.0, noise_std));
      chains[static_cast<std::size_t>(c) * kNumSubcarriers + s] = v;
      rx_power += std::norm(v);
    }
  }
  rx_power /= static_cast<double>(nsig) * kNumSubcarriers;
  // AGC: the NIC scales every frame so that the I/Q land in the same int8 range whatever the power.
  const double gain = radio_.iq_rms_target / std::sqrt(std::max(rx_power, 1e-300));

  csi::CsiRecord r;
  r.format = csi::RecordFormat::kWsr;
  r.nrx = static_cast<uint8_t>(nrx);
  r.ntx = 1;
  r.noise_dbm = -127;
  r.antenna_sel = 0x24;  // perm (1, 2, 3), like most dataset records
  r.rate_flags = 0x0101;
  r.iq.resize(static_cast<std::size_t>(2) * kNumSubcarriers * nrx);
  for (int s = 0; s < kNumSubcarriers; ++s) {
    for (int c = 0; c < nrx; ++c) {
      std::complex<double> q;
      if (c < nsig) {
        q = gain * chains[static_cast<std::size_t>(c) * kNumSubcarriers + s];
      } else {
        // A chain without an antenna: about one LSB of noise, as in the dataset.
        q = {rng.Normal(0.0, 0.8), rng.Normal(0.0, 0.8)};
      }
      const std::size_t m = static_cast<std::size_t>(s * nrx + c);
      r.iq[2 * m] = QuantizeInt8(q.real());
      r.iq[2 * m + 1] = QuantizeInt8(q.imag());
    }
  }

  // rssi/agc: TotalRss = 10·log10(Σ 10^(rssi/10)) − 44 − agc must equal the received power.
  const double p_dbm = ReceivedPowerDbm(h);
  const int agc = static_cast<int>(std::clamp(std::lround(radio_.rssi_target_db - 44.0 - p_dbm), 0L, 127L));
  uint8_t rssi[3] = {0, 0, 0};
  double other_mw = 0.0;
  for (int c = nsig; c < nrx; ++c) {
    rssi[c] = static_cast<uint8_t>(std::clamp(radio_.noise_chain_rssi_db + (c - nsig), 1, 255));
    other_mw += std::pow(10.0, rssi[c] / 10.0);
  }
  const double needed = std::pow(10.0, (p_dbm + 44.0 + agc) / 10.0) - other_mw;
  const double per_chain = std::max(needed / nsig, 1.0);
  const auto sig_rssi = static_cast<uint8_t>(std::clamp(std::lround(10.0 * std::log10(per_chain)), 1L, 255L));
  for (int c = 0; c < nsig; ++c) rssi[c] = sig_rssi;
  r.rssi_a_db = rssi[0];
  r.rssi_b_db = rssi[1];
  r.rssi_c_db = rssi[2];
  r.agc_db = static_cast<uint8_t>(agc);
  return r;
}

}  // namespace wsr::sim
