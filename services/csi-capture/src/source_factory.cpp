#include "source_factory.hpp"

#include "dat_replay_source.hpp"
#include "radio/air_channel_factory.hpp"
#include "simulated_source.hpp"
#include "sources/netlink_connector_source.hpp"
#include "wsr/core/clock.hpp"

namespace wsr::capture {

std::unique_ptr<CsiSource> MakeCsiSource(const csi_capture::CsiCaptureConfig& config, dds::SourceKind* kind) {
  using csi_capture::CsiSourceKind;
  switch (config.source) {
    case CsiSourceKind::kDatReplay:
      *kind = dds::SourceKind::kDatReplay;
      return std::make_unique<DatReplaySource>(config.dat_replay);
    case CsiSourceKind::kSimulated:
      *kind = dds::SourceKind::kSimulated;
      return std::make_unique<SimulatedCsiSource>(*config.simulated.scenario, config.simulated.source);
    case CsiSourceKind::kLoopbackRadio: {
      // The loopback air: this process's radio (a CsiSource and the FrameSink of its requests/replies).
      *kind = dds::SourceKind::kLoopbackRadio;
      LoopbackAirConfig air = config.loopback.air;
      if (air.t0_realtime_ns == 0) air.t0_realtime_ns = WallClockNs();  // t0_unix_ms 0: now
      return MakeLoopbackRadio(air, config.loopback.channel_model, config.loopback.room);
    }
    case CsiSourceKind::kNetlink:
      *kind = dds::SourceKind::kNetlink;
      return MakeNetlinkSource(config.netlink);
  }
  return nullptr;
}

}  // namespace wsr::capture
