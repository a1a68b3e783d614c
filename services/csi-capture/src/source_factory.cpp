#include "source_factory.hpp"

#include "dat_replay_source.hpp"
#include "radio/air_channel_factory.hpp"
#include "radio_config.hpp"
#include "simulated_source.hpp"
#include "wsr/sim/scenario_loader.hpp"
#include "sources/netlink_connector_source.hpp"

namespace wsr::capture {

const std::vector<std::string>& KnownSourceKinds() {
  static const std::vector<std::string> kinds{"dat_replay", "netlink", "simulated", "loopback_radio"};
  return kinds;
}

namespace {

std::unique_ptr<CsiSource> MakeReplay(const service::ConfigNode& section) {
  const service::ConfigNode r = section.Child("dat_replay");
  DatReplayConfig c;
  c.path = r.Path("file");
  c.speed_factor = r.Double("speed_factor", 1.0, 0.0, 1000.0);
  c.reference_time_s = r.Double("reference_time_s", 0.0, 0.0, 1e10);
  c.start_at_unix_ms = static_cast<int64_t>(r.Double("start_at_unix_ms", 0.0, 0.0, 1e14));
  c.max_gap_s = r.Double("max_gap_s", 2.0, 0.001, 3600.0);
  c.loop = r.Bool("loop", false);
  return std::make_unique<DatReplaySource>(c);
}

std::unique_ptr<CsiSource> MakeSimulated(const service::ConfigNode& section, const service::RobotConfig& robot) {
  const service::ConfigNode s = section.Child("simulated");
  const std::string scenario_path = s.Path("scenario_file");
  SimulatedSourceConfig c;
  c.robot = s.String("robot", robot.name);
  c.speed_factor = s.Double("speed_factor", 1.0, 0.0, 1000.0);
  c.start_at_unix_ms = static_cast<int64_t>(s.Double("start_at_unix_ms", 0.0, 0.0, 1e14));
  return std::make_unique<SimulatedCsiSource>(sim::LoadScenarioFile(scenario_path), c);
}

// The loopback air: this process's radio (a CsiSource and the FrameSink of its requests/replies).
std::unique_ptr<CsiSource> MakeLoopback(const service::ConfigNode& section, const service::RobotConfig& robot) {
  LoopbackSettings l = LoadLoopbackSettings(section, robot);
  l.air.stock_kernel = section.Enum("kernel", {"wsr", "stock"}, "wsr") == "stock";
  l.air.kernel_responder = true;
  return MakeLoopbackRadio(l.air, l.channel_model, l.room);
}

std::unique_ptr<CsiSource> MakeNetlink(const service::ConfigNode& section) {
  NetlinkSourceConfig c;
  if (const auto n = section.OptionalChild("netlink")) {
    c.group = static_cast<uint32_t>(n->Int("group", static_cast<int>(c.group), 1, 31));
    c.receive_buffer_bytes = n->Int("receive_buffer_bytes", c.receive_buffer_bytes, 65536, 1 << 30);
    c.only_csi = n->Bool("only_csi", c.only_csi);
  }
  return MakeNetlinkSource(c);
}

}  // namespace

std::unique_ptr<CsiSource> MakeCsiSource(const service::ConfigNode& section, const service::RobotConfig& robot,
                                         dds::SourceKind* kind) {
  const std::string source = section.Enum("source", KnownSourceKinds(), "dat_replay");
  if (source == "dat_replay") {
    *kind = dds::SourceKind::kDatReplay;
    return MakeReplay(section);
  }
  if (source == "simulated") {
    *kind = dds::SourceKind::kSimulated;
    return MakeSimulated(section, robot);
  }
  if (source == "loopback_radio") {
    *kind = dds::SourceKind::kLoopbackRadio;
    return MakeLoopback(section, robot);
  }
  if (source == "netlink") {
    *kind = dds::SourceKind::kNetlink;
    return MakeNetlink(section);
  }
  section.Fail("source", "unknown source kind '" + source + "'");
}

}  // namespace wsr::capture
