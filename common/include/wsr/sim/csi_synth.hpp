#pragma once
// Turns a channel response into what an Intel 5300 logs for one received frame: common phase offset
// and detection-delay slope, receiver noise at the configured SNR, AGC normalisation and int8
// quantisation, and header fields (rssi/agc) chosen so that TotalRssDbm() returns the received power.

#include <cstdint>

#include "wsr/csi/csi_record.hpp"
#include "wsr/sim/channel_model.hpp"
#include "wsr/sim/rng.hpp"
#include "wsr/sim/scenario.hpp"

namespace wsr::sim {

struct FrameImpairments {
  double common_phase_rad = 0.0;   // +φ on one direction, −φ on the other
  double detection_delay_s = 0.0;  // phase −2π·Δf_s·τ across subcarriers (zero at the band centre)
};

class CsiSynthesizer {
 public:
  explicit CsiSynthesizer(const RadioSpec& radio);

  // Received power (dBm) of a response: tx power + 10·log10(mean_s |h_s|²).
  double ReceivedPowerDbm(const SubcarrierResponse& h) const;

  // A complete 3×1 (receive_chains × 1) record with CSI, rssi, agc, noise −127, antenna_sel 0x24
  // (perm 1,2,3) and rate 0x101; time, MAC, id, NIC counters are left for the caller.
  // 'chain_phase_rad' is a fixed phase of each signal chain relative to chain A (0 for A).
  csi::CsiRecord Synthesize(const SubcarrierResponse& h, const FrameImpairments& imp, const double chain_phase_rad[3],
                            Rng& rng) const;

  // The noise-free, unquantised chain-A value the record would carry before AGC (for tests).
  SubcarrierResponse Impaired(const SubcarrierResponse& h, const FrameImpairments& imp) const;

 private:
  RadioSpec radio_;
};

}  // namespace wsr::sim
