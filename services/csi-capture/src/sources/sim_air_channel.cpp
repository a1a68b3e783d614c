#include "sources/sim_air_channel.hpp"

#include "wsr/sim/rng.hpp"

namespace wsr::csi_capture {

SimAirChannel::SimAirChannel(const SimChannelOptions& options)
    : options_(options), model_(options.room, options.walls, options.radio.channel), synth_(options.radio) {}

csi::CsiRecord SimAirChannel::Synthesize(const AirRobot& tx, const AirRobot& rx, double t_s, double common_phase_rad,
                                         std::mt19937_64& rng) const {
  const sim::SubcarrierResponse h = model_.Response(tx.motion.PositionAt(t_s), rx.motion.PositionAt(t_s));
  sim::Rng draw(rng(), 0);  // the simulator's portable generator, seeded from this radio's stream
  sim::FrameImpairments imp;
  imp.common_phase_rad = common_phase_rad;
  imp.detection_delay_s = 1e-9 * options_.radio.phase_slope_std_ns * draw.Normal();
  const double chain_phase_rad[3] = {0.0, 0.7, 1.9};
  return synth_.Synthesize(h, imp, chain_phase_rad, draw);
}

std::string SimAirChannel::Name() const {
  return std::string("simulator (") + (options_.room.enabled ? "room images" : "free space") + ", " +
         std::to_string(options_.walls.size()) + " walls)";
}

}  // namespace wsr::csi_capture
