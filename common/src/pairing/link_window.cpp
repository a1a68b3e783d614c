#include "wsr/pairing/link_window.hpp"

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
  }
  return "unknown";
}

}  // namespace wsr::pairing
