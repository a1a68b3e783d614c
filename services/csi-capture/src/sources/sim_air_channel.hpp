#pragma once
// The simulator's physical channel on the loopback air: spherical waves, image-source reflections
// of a rectangular room and wall attenuation (wsr::sim::ChannelModel), and the NIC model of
// wsr::sim::CsiSynthesizer (common phase ±φ, detection-delay slope, noise at the SNR, AGC, int8).

#include <vector>

#include "sources/air_channel.hpp"
#include "wsr/sim/channel_model.hpp"
#include "wsr/sim/csi_synth.hpp"
#include "wsr/sim/scenario.hpp"

namespace wsr::csi_capture {

struct SimChannelOptions {
  sim::RoomSpec room;  // the simulator's default room: 10 m × 10 m × 3 m, first-order images
  std::vector<sim::Wall> walls;
  sim::RadioSpec radio;  // channel, SNR, chains, AGC target, phase-slope spread
};

class SimAirChannel : public AirChannel {
 public:
  explicit SimAirChannel(const SimChannelOptions& options);
  csi::CsiRecord Synthesize(const AirRobot& tx, const AirRobot& rx, double t_s, double common_phase_rad,
                            std::mt19937_64& rng) const override;
  std::string Name() const override;

 private:
  SimChannelOptions options_;
  sim::ChannelModel model_;
  sim::CsiSynthesizer synth_;
};

}  // namespace wsr::csi_capture
