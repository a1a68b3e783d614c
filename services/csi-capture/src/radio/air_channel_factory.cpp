#include "radio/air_channel_factory.hpp"

#include "sources/capture_error.hpp"
#include "radio/sim_air_channel.hpp"

namespace wsr::capture {

std::unique_ptr<AirChannel> MakeAirChannel(const std::string& model, const ChannelParams& params, bool room) {
  if (model == "plane") return std::make_unique<PlaneWaveLosChannel>(params);
  if (model == "sim") {
    SimChannelOptions so;
    so.room.enabled = room;
    so.radio.channel = params.channel;
    so.radio.snr_db = params.snr_db;
    so.radio.receive_chains = params.receive_chains;
    so.radio.tx_power_dbm = params.tx_power_dbm;
    so.radio.iq_rms_target = params.iq_rms;
    so.radio.phase_slope_std_ns = params.delay_std_ns;
    return std::make_unique<SimAirChannel>(so);
  }
  throw CaptureSetupError("unknown channel model '" + model + "' (expected sim or plane)");
}

std::unique_ptr<UdpLoopbackRadio> MakeLoopbackRadio(const LoopbackAirConfig& config, const std::string& model,
                                                    bool room) {
  return std::make_unique<UdpLoopbackRadio>(config, MakeAirChannel(model, config.channel, room));
}

}  // namespace wsr::capture
