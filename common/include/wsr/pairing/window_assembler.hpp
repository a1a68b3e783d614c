#pragma once
// The pairing logic of one robot, without DDS: buffers its own CSI (forward frames from each neighbour),
// each neighbour's CSI of this robot (reverse frames) and its own poses; decides when a motion window is
// complete; then pairs forward/reverse by packet id (wsr::channel::PairByPacketId), forms F·R products
// (wsr::channel::ChannelProduct), attaches each pair's interpolated antenna position (wsr::pipeline::PositionPackets)
// and hands one LinkWindow per neighbour. Memory is bounded: every buffer has a cap and drops its oldest entries
// (counted). Time is passed in (wall-clock ns); nothing here reads a clock.
//
// When a window closes (first rule that holds, checked on every Poll):
//   1. end of stream: this robot's csi-capture and pose-provider both announced FINISHED with their
//      published counts and that many messages have arrived (finite replays; no waiting at all);
//   2. settled (settle_s > 0, live robots): the robot moved (its position left the window's first position
//      by more than motion_threshold_m on some axis) and has since stayed within motion_threshold_m of one
//      position for settle_s, in the poses' own time (a backlog delivered late is not a shorter pause).
//      "Position" here is the mean of the last 5 poses, so that sensor noise is not motion. The close
//      also waits for own CSI stamped at or after the stop (or its silence for idle_close_s): the CSI may
//      lag the poses;
//   3. idle (idle_close_s > 0): the robot moved, and own CSI and poses have both been silent for
//      idle_close_s since (a silence before any motion closes nothing).
// In settle mode a window opens only once the robot has been seen still for settle_s: a service started
// (or restarted) while the robot moves never saw that motion's start, so the rest of that motion is
// discarded (counted as partial_motion_discarded) instead of becoming a short window published as OK.
// A robot that never moves closes no window under rules 2 and 3;
// with settle_s > 0 its buffers then keep only the last pre_motion_keep_s of still data. Requests to it
// are answered NO_WINDOW by the aoa-engine at their deadline (a finite replay without motion closes by
// rule 1 and the engine answers NO_MOTION).
//
// When a closed window's link is released (checked per link, on every Poll):
//   a. the neighbour's csi-capture announced FINISHED and all its published frames arrived;
//   b. a reverse frame with an id ≥ the window's last forward id arrived (the neighbour caught up);
//   c. the neighbour has been silent for idle_close_s and min(reverse_wait_s, idle_close_s) passed since
//      the close (a stopped stream: NEIGHBOUR_STREAM_STOPPED when it also covers too little);
//   d. reverse_wait_s passed since the close.
// Reverse frames up to a released window's last forward id are used up and dropped; later frames (and
// any that arrive late for an already released window) never enter another window's pairs.
//
// Parts (part_interval_s > 0): while a window is open and the robot has moved, each link also sends, at
// most once per part_interval_s, the pairs made since its previous part (kPart), so that the aoa-engine
// sums the profile as pairs arrive. A part pairs the window so far exactly as the close will, and ships
// only pairs that the close can no longer change: a forward id ≤ the neighbour's highest reverse id so far,
// and a time inside the window's poses so far (later poses come after it, so its position is final). When a
// later part's pairing disagrees with a pair already shipped (missing, or another product or position) the
// link's parts stop and it is counted as parts_withdrawn. The release of a link with parts is two windows:
// first a kClose with only the pairs no part had (when the final pairing still has every shipped pair
// unchanged and no two pairs share a time, so that JoinParts rebuilds the whole window exactly), then the
// whole window as ever (kComplete, every pair, part_index = the parts sent), returned by a later Poll after
// the closes of the links released meanwhile: an engine that has every part answers from the close, one
// that missed a part (or any other reader) takes the whole window.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "wsr/csi/csi_record.hpp"
#include "wsr/pairing/link_window.hpp"
#include "wsr/trajectory/trajectory.hpp"

namespace wsr::pairing {

// When windows close and links are released (the rules above). Defaults suit a finite replay; live
// robots set settle_s.
struct AssemblerOptions {
  double idle_close_s = 0.5;  // close when own CSI and poses have both been silent this long
  double settle_s = 0.0;      // close after moving, once still for this long (0 = off: replays)
  double motion_threshold_m = 0.006;
  double pre_motion_keep_s = 1.0;  // settle mode: still data kept before the motion starts
  double reverse_wait_s = 2.0;     // after closing, wait at most this long for neighbours' frames
  double stale_neighbour_s = 1.0;  // a neighbour silent this long at close "stopped"
  int max_frames_per_stream = 50000;
  int max_poses = 100000;
  double part_interval_s = 0.0;  // while moving, send each link's new pairs this often (0 = off: kComplete only)
};

// The robot whose windows are assembled, and its links: a neighbour's frames are told apart by the
// transmitter MAC in this robot's CSI, this robot's frames in the neighbour's CSI by 'mac'.
struct NeighbourLink {
  std::string name;
  csi::MacAddress mac{};
};
struct RobotLinks {
  std::string name;
  csi::MacAddress mac{};
  std::vector<NeighbourLink> neighbours;
};

// End-of-stream announcement of a finite source (its FINISHED heartbeat with the published count).
struct StreamEnd {
  bool finished = false;
  uint64_t published = 0;
};

struct AssemblerStats {
  uint64_t own_frames = 0;
  uint64_t neighbour_frames = 0;
  uint64_t foreign_frames = 0;  // a neighbour's frames from someone else (not reverse for me)
  uint64_t poses = 0;
  uint64_t overflow = 0;            // dropped by a buffer cap (or out-of-order poses)
  uint64_t stale_reverse = 0;       // reverse frames for an already released window (dropped)
  uint64_t pre_motion_trimmed = 0;  // settle mode: still frames/poses before any motion, dropped
  // Settle mode: frames/poses of a motion already under way when this assembler started (or after an
  // idle close), dropped until the robot was seen still.
  uint64_t partial_motion_discarded = 0;
  uint64_t windows = 0;
  uint64_t links_published = 0;
  uint64_t parts = 0;            // kPart link windows made
  uint64_t parts_withdrawn = 0;  // released links whose parts stopped: a later pairing contradicted one
  uint64_t closes = 0;           // kClose link windows made (each followed by its kComplete)
};

// The first window id of a pairing-service started at wall-clock 'now_ns': whole seconds since
// 2020-01-01T00:00:00Z (at least 1). A window takes seconds of motion, so a restarted service starts
// above every id its previous run used and the aoa-engine and localizer, which key windows by id, never
// mistake a new window for an old one (uint32 lasts until 2156). A clock set back can still repeat
// ids; the aoa-engine tells such a window from a re-delivery by its start time.
uint32_t FirstWindowIdAt(int64_t now_ns);

class WindowAssembler {
 public:
  // Window ids count up from 'first_window_id' (FirstWindowIdAt for a service; 1 in tests).
  WindowAssembler(AssemblerOptions options, RobotLinks robot, uint32_t first_window_id = 1);

  // Valid frames/poses received per stream, compared with the source's end-of-stream total.
  void CountOwnMessage() { ++own_messages_; }
  void CountNeighbourMessage(const std::string& neighbour) { ++neighbour_messages_[neighbour]; }
  void CountPoseMessage() { ++pose_messages_; }

  void AddOwnFrame(const csi::CsiRecord& record, int64_t now_ns);
  void AddNeighbourFrame(const std::string& neighbour, const csi::CsiRecord& record, int64_t now_ns);
  void AddPose(const trajectory::PoseSample& pose, int64_t now_ns);
  void SetOwnCsiEnd(StreamEnd end) { own_csi_end_ = end; }
  void SetPoseEnd(StreamEnd end) { pose_end_ = end; }
  void SetNeighbourEnd(const std::string& neighbour, StreamEnd end) { neighbour_end_[neighbour] = end; }

  // Closes the open window when complete and returns the link windows that are ready (released links,
  // then the parts that are due), at most
  // 'max_links' of them (the rest stay ready for the next call: a caller can publish each link as soon
  // as it is built instead of after all of them).
  std::vector<LinkWindow> Poll(int64_t now_ns, std::size_t max_links = SIZE_MAX);

  // The earliest wall-clock time at which a time-based rule (idle, settle, reverse waits, a link's next
  // part) could fire;
  // nullopt when only a new message can change anything. Count-based rules fire on the Poll that
  // follows the message, so a caller waits for messages until this time, not on a fixed tick.
  std::optional<int64_t> NextDeadlineNs() const;

  const AssemblerStats& stats() const { return stats_; }
  bool window_open() const { return !own_frames_.empty() || !poses_.empty(); }
  // Closed windows whose links are not all released yet.
  std::size_t pending_links() const;
  // Why the last window closed, and which rule released the last link (for the log).
  const std::string& last_close_reason() const { return close_reason_; }
  const std::string& last_release_reason() const { return release_reason_; }

 private:
  struct Timed {
    csi::CsiRecord record;
    int64_t rx_ns = 0;
  };
  // A pair sent in a part: (forward packet id, t_s), and a digest of its product and position.
  using ShippedKey = std::pair<uint32_t, double>;
  // One link's parts of the open window (moved into its ClosedLink at the close). 'shipped' holds only
  // pairs of forward frames still in the window (every part checks it), so it is bounded by the frame cap.
  struct LinkParts {
    int64_t next_part_ns = 0;
    uint32_t sent = 0;           // parts made
    std::size_t poses_sent = 0;  // the window's poses already sent in parts (a prefix of poses_)
    bool withdrawn = false;      // the pairing contradicted a part: no more parts
    std::map<ShippedKey, uint64_t> shipped;
  };
  struct ClosedLink {
    std::string neighbour;
    LinkParts parts;
    std::vector<csi::CsiRecord> forward;
    int64_t last_forward_rx_ns = 0;
    uint32_t max_forward_id = 0;
  };
  struct ClosedWindow {
    uint32_t id = 0;
    int64_t closed_ns = 0;
    std::vector<trajectory::PoseSample> poses;
    std::vector<ClosedLink> links;
  };

  bool ShouldClose(int64_t now_ns);
  bool OwnCsiCaughtUp(int64_t now_ns) const;
  bool IdleRuleArmed() const;
  void Close(int64_t now_ns);
  bool ReverseComplete(const ClosedLink& link, int64_t now_ns, int64_t closed_ns);
  // The released link's whole window and, when its parts allow (above), its kClose in 'close'.
  LinkWindow Build(const ClosedWindow& window, ClosedLink& link, int64_t now_ns, std::optional<LinkWindow>* close);
  bool PartsDue() const;
  std::optional<LinkWindow> MakePart(std::size_t link);
  void TrimPreMotion(int64_t now_ns);
  void DropBefore(int64_t rx_ns);

  AssemblerOptions options_;
  RobotLinks robot_;
  std::deque<Timed> own_frames_;
  std::deque<trajectory::PoseSample> poses_;
  std::deque<int64_t> pose_rx_ns_;  // parallel to poses_
  // Parallel to poses_: the mean of the last kMotionSmoothingPoses positions when each arrived (the
  // motion decisions' view of where the robot was; the window itself keeps every raw pose).
  std::deque<Eigen::Vector3d> pose_smoothed_m_;
  std::deque<Eigen::Vector3d> recent_m_;  // the last kMotionSmoothingPoses positions, across windows
  int64_t last_own_rx_ns_ = 0;
  double latest_own_host_t_s_ = 0.0;  // newest own WSR record's host time (robot clock); 0: none had one
  int64_t last_pose_rx_ns_ = 0;
  // Settle detection: the robot is "still" while it stays within the threshold of still_anchor_m_.
  Eigen::Vector3d still_anchor_m_{0, 0, 0};
  int64_t still_since_ns_ = 0;    // arrival time of the anchor pose (what came before it is dropped)
  double still_since_t_s_ = 0.0;  // its own time: settle_s is measured from here to latest_pose_t_s_
  double latest_pose_t_s_ = 0.0;
  bool moved_ = false;
  bool seen_still_ = false;  // settle mode: the robot was still for settle_s since start (or the last idle close)
  std::map<std::string, std::deque<Timed>> reverse_;     // per neighbour: its frames of me
  std::map<std::string, uint32_t> released_through_id_;  // per neighbour: last forward id of a released window
  std::map<std::string, int64_t> last_neighbour_rx_ns_;
  std::map<std::string, StreamEnd> neighbour_end_;
  std::map<std::string, uint64_t> neighbour_messages_;
  uint64_t own_messages_ = 0;
  uint64_t pose_messages_ = 0;
  StreamEnd own_csi_end_;
  StreamEnd pose_end_;
  bool ends_consumed_ = false;  // a window was already closed by these end-of-stream marks
  std::deque<ClosedWindow> closed_;
  std::deque<LinkWindow> after_close_;  // whole windows whose kClose went out, due after the next closes
  std::vector<LinkParts> parts_;        // per neighbour (robot_.neighbours' order), of the open window
  // The open window's id once its first part carried it (the close then keeps it); unset otherwise,
  // and the close takes the next id then.
  std::optional<uint32_t> open_window_id_;
  uint32_t next_window_id_ = 1;
  AssemblerStats stats_;
  std::string close_reason_;
  std::string release_reason_;
};

}  // namespace wsr::pairing
