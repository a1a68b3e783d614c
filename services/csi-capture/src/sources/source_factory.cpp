#include "sources/source_factory.hpp"

#include "sources/capture_error.hpp"
#include "sources/sim_air_channel.hpp"
#include "wsr/core/clock.hpp"

namespace wsr::csi_capture {
namespace {

// "plane": this radio's plane-wave LOS model (exact bearing truth); "sim": the simulator's channel,
// with the image-source reflections of its default room when 'room'.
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

template <typename T>
MadeSource Made(std::unique_ptr<T> source, CsiSourceKind kind, RadioSource* radio) {
  MadeSource made;
  made.kind = kind;
  made.radio = radio;
  made.source = std::move(source);
  return made;
}

}  // namespace

MadeSource MakeCsiSource(const SourceConfig& config) {
  switch (config.kind) {
    case CsiSourceKind::kDatReplay:
      return Made(std::make_unique<DatReplaySource>(config.dat_replay), config.kind, nullptr);
    case CsiSourceKind::kSimulated:
      return Made(std::make_unique<SimulatedCsiSource>(*config.simulated.scenario, config.simulated.source),
                  config.kind, nullptr);
    case CsiSourceKind::kNetlink: {
      auto netlink = std::make_unique<NetlinkConnectorSource>(config.netlink);
      RadioSource* radio = netlink.get();
      return Made(std::move(netlink), config.kind, radio);
    }
    case CsiSourceKind::kLoopbackRadio: {
      // The loopback air: this process's radio (a CsiSource and the FrameSink of its requests/replies).
      LoopbackAirConfig air = config.loopback.air;
      if (air.t0_realtime_ns == 0) air.t0_realtime_ns = WallClockNs();  // t0_unix_ms 0: now
      auto loopback = std::make_unique<UdpLoopbackRadio>(
          air, MakeAirChannel(config.loopback.channel_model, air.channel, config.loopback.room));
      RadioSource* radio = loopback.get();
      return Made(std::move(loopback), config.kind, radio);
    }
  }
  throw CaptureSetupError("unknown CSI source kind");
}

}  // namespace wsr::csi_capture
