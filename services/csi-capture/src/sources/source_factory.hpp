#pragma once
// Makes the CsiSource that csi_capture.source chose and says what it made: the source, its kind, and
// the same object seen as a radio when it is one (netlink, loopback_radio), for the radio loop.
//   dat_replay      DatReplaySource         csi_capture.dat_replay.{file, speed_factor, ...}
//   netlink         NetlinkConnectorSource  csi_capture.netlink.{group, receive_buffer_bytes, ...}
//   simulated       SimulatedCsiSource      csi_capture.simulated.{scenario_file, robot, ...}
//   loopback_radio  UdpLoopbackRadio        csi_capture.loopback_radio.{t0_unix_ms, robots, ...}

#include <memory>

#include "sources/dat_replay_source.hpp"
#include "sources/netlink_connector_source.hpp"
#include "sources/radio_source.hpp"
#include "sources/simulated_source.hpp"
#include "sources/udp_loopback_radio.hpp"
#include "wsr/capture/csi_source.hpp"

namespace wsr::csi_capture {

enum class CsiSourceKind { kDatReplay, kNetlink, kSimulated, kLoopbackRadio };

// Every source's settings (each source has its own struct); 'kind' says which one runs.
struct SourceConfig {
  CsiSourceKind kind = CsiSourceKind::kDatReplay;
  DatReplayConfig dat_replay;
  NetlinkSourceConfig netlink;
  SimulatedSettings simulated;  // simulated.scenario is loaded when kind is kSimulated
  LoopbackSettings loopback;
};

struct MadeSource {
  std::unique_ptr<capture::CsiSource> source;
  CsiSourceKind kind = CsiSourceKind::kDatReplay;
  RadioSource* radio = nullptr;  // 'source' as a radio (netlink, loopback_radio); null for the others
};

// Throws InputError for a file that cannot be read, CaptureSetupError for an OS resource (a socket, a
// port, a connector group) or an unknown channel model.
MadeSource MakeCsiSource(const SourceConfig& config);

}  // namespace wsr::csi_capture
