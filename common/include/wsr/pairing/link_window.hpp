#pragma once
// One link's paired packets over one motion window of the moving robot, with the window's trajectory:
// what the pairing-service hands the aoa-engine (on the wire: wsr_msgs::msg::LinkWindow, converted in
// common/dds conversions).

#include <cstdint>
#include <string>
#include <vector>

#include "wsr/pipeline/bearing_pipeline.hpp"
#include "wsr/trajectory/trajectory.hpp"

namespace wsr::pairing {

// Why a link window cannot give a bearing (the engine answers with this instead of computing one).
enum class LinkStatus {
  kOk,
  kNoForwardPackets,        // no frame from the neighbour in this robot's CSI during the window
  kNeighbourStreamStopped,  // the neighbour's CSI stream went silent before covering the window
};
const char* ToString(LinkStatus status);  // "ok", "no_forward_packets", "neighbour_stream_stopped"

// How a window travels (wsr_msgs LinkWindow KIND_*): while it is open, optionally in parts (for an engine
// that sums as they arrive); at its close always whole, with every pair. After parts the whole window is
// preceded by a kClose: what the parts did not have, so that an engine that has every part can answer
// before the whole window (some 1.2 MB) is even written.
enum class LinkWindowKind {
  kComplete,  // the closed window: every pair, the whole trajectory, counts and status
  kPart,      // an open window's pairs made since the previous part and the poses since it
  kClose,     // the closed window after its parts 0 … part_index − 1: as kComplete, with the pairs no part had
};
const char* ToString(LinkWindowKind kind);  // "complete", "part", "close"

struct LinkWindow {
  LinkWindowKind kind = LinkWindowKind::kComplete;
  uint32_t part_index = 0;  // kPart: 0, 1, ... within the window; kComplete, kClose: the parts sent before it
  std::string robot;        // the moving robot (whose CSI holds the forward frames)
  std::string neighbour;    // the other end of the link
  uint32_t window_id = 0;
  double window_start_s = 0.0;  // first and last pose of the window (of a part: so far), robot clock
  double window_end_s = 0.0;
  int64_t last_packet_received_ns = 0;  // wall clock at which the last frame of the link arrived
  LinkStatus status = LinkStatus::kOk;
  std::string status_message;
  uint32_t packets_forward = 0;
  uint32_t packets_reverse = 0;
  uint32_t duplicate_forward = 0;
  uint32_t duplicate_reverse = 0;
  uint32_t restarts = 0;
  // Per pair: forward host time, F·R product and the antenna position at that time (PositionPackets
  // over 'trajectory').
  std::vector<pipeline::PairedPacket> packets;
  // The window's antenna positions, sorted by time (a part: those since the previous part).
  std::vector<trajectory::PoseSample> trajectory;
};

// The whole window that a kClose and the pairs of its parts 0 … close.part_index − 1 stand for: the close's
// fields with every pair, sorted by time as the pairing sorts them. The pairing-service sends a kClose only
// when no two pairs share a time, so this is its kComplete bit for bit.
LinkWindow JoinParts(LinkWindow close, std::vector<pipeline::PairedPacket> part_packets);

}  // namespace wsr::pairing
