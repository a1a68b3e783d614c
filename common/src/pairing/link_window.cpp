#include "wsr/pairing/link_window.hpp"

#include <algorithm>
#include <iterator>

namespace wsr::pairing {

const char* ToString(LinkStatus status) {
  switch (status) {
    case LinkStatus::kOk:
      return "ok";
    case LinkStatus::kNoForwardPackets:
      return "no_forward_packets";
    case LinkStatus::kNeighbourStreamStopped:
      return "neighbour_stream_stopped";
  }
  return "unknown";
}

const char* ToString(LinkWindowKind kind) {
  switch (kind) {
    case LinkWindowKind::kComplete:
      return "complete";
    case LinkWindowKind::kPart:
      return "part";
    case LinkWindowKind::kClose:
      return "close";
  }
  return "unknown";
}

LinkWindow JoinParts(LinkWindow close, std::vector<pipeline::PairedPacket> part_packets) {
  part_packets.insert(part_packets.end(), std::make_move_iterator(close.packets.begin()),
                      std::make_move_iterator(close.packets.end()));
  std::stable_sort(part_packets.begin(), part_packets.end(),
                   [](const pipeline::PairedPacket& a, const pipeline::PairedPacket& b) { return a.t_s < b.t_s; });
  close.packets = std::move(part_packets);
  close.kind = LinkWindowKind::kComplete;
  return close;
}

}  // namespace wsr::pairing
