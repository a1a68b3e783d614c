#include "wsr/pairing/window_assembler.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>

#include "wsr/channel/pairing.hpp"

namespace wsr::pairing {

namespace {
constexpr double kNsPerS = 1e9;
// A reverse id this far below the last released one is a restarted counter (as wsr::channel::PairByPacketId's
// epochs), not a late frame.
constexpr uint32_t kRestartDrop = 1000;
int64_t Ns(double s) { return static_cast<int64_t>(s * kNsPerS); }
double SecondsBetween(int64_t later_ns, int64_t earlier_ns) { return (later_ns - earlier_ns) / kNsPerS; }
// Poses averaged for the motion and stillness decisions (AddPose).
constexpr std::size_t kMotionSmoothingPoses = 5;
bool Departs(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double threshold_m) {
  return ((a - b).cwiseAbs().array() > threshold_m).any();
}

// FNV-1a over the bits of a pair's product and position: what the engine summed from a part, so a later
// part can tell whether the pairing still gives that pair exactly the same (a digest instead of 480 bytes).
uint64_t Digest(const pipeline::PairedPacket& p) {
  uint64_t h = 1469598103934665603ULL;
  const auto mix = [&](double v) {
    uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    for (int b = 0; b < 8; ++b) {
      h ^= (bits >> (8 * b)) & 0xFF;
      h *= 1099511628211ULL;
    }
  };
  for (const auto& c : p.product) {
    mix(c.real());
    mix(c.imag());
  }
  for (int k = 0; k < 3; ++k) mix(p.position_m[k]);
  return h;
}

// Marks which of a pairing's pairs ('pairs', with their 'packets') were sent in parts. False when the parts
// disagree with it: a shipped pair is missing or its product or position differs.
template <typename Shipped>
bool MatchShipped(const Shipped& shipped, const std::vector<channel::PacketPair>& pairs,
                  const std::vector<pipeline::PairedPacket>& packets, std::vector<char>* was_shipped) {
  was_shipped->assign(pairs.size(), 0);
  std::set<typename Shipped::key_type> matched;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const typename Shipped::key_type key{pairs[k].packet_id, packets[k].t_s};
    const auto it = shipped.find(key);
    if (it == shipped.end() || !matched.insert(key).second) continue;
    if (it->second != Digest(packets[k])) return false;
    (*was_shipped)[k] = 1;
  }
  return matched.size() == shipped.size();
}
}  // namespace

uint32_t FirstWindowIdAt(int64_t now_ns) {
  constexpr int64_t kEpoch2020S = 1577836800;
  const int64_t s = now_ns / 1000000000 - kEpoch2020S;
  return static_cast<uint32_t>(std::clamp<int64_t>(s, 1, UINT32_MAX));
}

WindowAssembler::WindowAssembler(AssemblerOptions options, RobotLinks robot, uint32_t first_window_id)
    : options_(options), robot_(std::move(robot)), parts_(robot_.neighbours.size()), next_window_id_(first_window_id) {}

void WindowAssembler::AddOwnFrame(const csi::CsiRecord& record, int64_t now_ns) {
  own_frames_.push_back({record, now_ns});
  if (own_frames_.size() > static_cast<std::size_t>(options_.max_frames_per_stream)) {
    own_frames_.pop_front();
    ++stats_.overflow;
  }
  last_own_rx_ns_ = now_ns;
  if (record.format == csi::RecordFormat::kWsr && record.HostTimeS() > 0.0) {
    latest_own_host_t_s_ = std::max(latest_own_host_t_s_, record.HostTimeS());
  }
  ++stats_.own_frames;
}

void WindowAssembler::AddNeighbourFrame(const std::string& neighbour, const csi::CsiRecord& record, int64_t now_ns) {
  last_neighbour_rx_ns_[neighbour] = now_ns;
  // Only the neighbour's records of my transmissions are reverse frames of my links.
  if (record.format != csi::RecordFormat::kWsr || record.mac != robot_.mac) {
    ++stats_.foreign_frames;
    return;
  }
  const auto through = released_through_id_.find(neighbour);
  if (through != released_through_id_.end() && record.packet_id <= through->second &&
      through->second - record.packet_id <= kRestartDrop) {
    ++stats_.stale_reverse;  // late for a window that was already released: never reused
    return;
  }
  auto& buffer = reverse_[neighbour];
  buffer.push_back({record, now_ns});
  if (buffer.size() > static_cast<std::size_t>(options_.max_frames_per_stream)) {
    buffer.pop_front();
    ++stats_.overflow;
  }
  ++stats_.neighbour_frames;
}

void WindowAssembler::AddPose(const trajectory::PoseSample& pose, int64_t now_ns) {
  if (!poses_.empty() && pose.t_s < poses_.back().t_s) {
    ++stats_.overflow;  // out of order: the trajectory must stay sorted (counted with the drops)
    return;
  }
  // Still = within the threshold of one anchor position. Comparing consecutive poses instead would
  // call a slow robot with a fast pose source (0.1 m/s at 200 Hz: 0.5 mm per pose) still while moving.
  // How long the robot stood is measured in the poses' own time: a service catching up on a backlog receives
  // a pause faster than it lasted, and must not see it shorter.
  // Motion and stillness are judged on the mean of the last few poses, not on single samples: a T265's
  // ~1 mm of white noise per axis against the 6 mm threshold put two raw samples of a still robot more
  // than 6 mm apart on some axis about once in 15 000 (4.2 σ of their 1.4 mm difference), i.e. every
  // ~2.5 min at 100 Hz, and each time a window of a robot that never moved closed as settled (NO_MOTION
  // for a team whose robots wait their turn to drive). The mean of 5 divides the noise by √5 (9.5 σ).
  recent_m_.push_back(pose.position_m);
  if (recent_m_.size() > kMotionSmoothingPoses) recent_m_.pop_front();
  Eigen::Vector3d smoothed_m = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : recent_m_) smoothed_m += p;
  smoothed_m /= static_cast<double>(recent_m_.size());
  latest_pose_t_s_ = pose.t_s;
  if (poses_.empty() || Departs(smoothed_m, still_anchor_m_, options_.motion_threshold_m)) {
    still_anchor_m_ = smoothed_m;
    still_since_ns_ = now_ns;
    still_since_t_s_ = pose.t_s;
  }
  const bool settle = options_.settle_s > 0.0;
  if (settle && !seen_still_ && latest_pose_t_s_ - still_since_t_s_ >= options_.settle_s) {
    // Still long enough: the next motion starts from here. What came before the robot stopped belongs to
    // a motion whose start this assembler never saw.
    seen_still_ = true;
    DropBefore(still_since_ns_);
  }
  if ((!settle || seen_still_) && !poses_.empty() && !moved_ &&
      Departs(smoothed_m, pose_smoothed_m_.front(), options_.motion_threshold_m)) {
    moved_ = true;
    for (LinkParts& link : parts_) link.next_part_ns = now_ns + Ns(options_.part_interval_s);
    // Moving now, whatever the still anchor says: with jittering poses the anchor and the window's first
    // pose differ by up to the threshold, and a stillness dated from before the motion would close the
    // window as "settled" the moment it starts.
    still_anchor_m_ = smoothed_m;
    still_since_ns_ = now_ns;
    still_since_t_s_ = pose.t_s;
  }
  poses_.push_back(pose);
  pose_rx_ns_.push_back(now_ns);
  pose_smoothed_m_.push_back(smoothed_m);
  if (poses_.size() > static_cast<std::size_t>(options_.max_poses)) {
    poses_.pop_front();
    pose_rx_ns_.pop_front();
    pose_smoothed_m_.pop_front();
    ++stats_.overflow;
    // The window's start moved: the parts sent carried poses (and positions) the close no longer has.
    for (LinkParts& link : parts_) {
      if (link.sent > 0 && !link.withdrawn) {
        link.withdrawn = true;
        link.shipped.clear();
      }
    }
  }
  last_pose_rx_ns_ = now_ns;
  ++stats_.poses;
}

void WindowAssembler::DropBefore(int64_t rx_ns) {
  while (!own_frames_.empty() && own_frames_.front().rx_ns < rx_ns) {
    own_frames_.pop_front();
    ++stats_.partial_motion_discarded;
  }
  while (!poses_.empty() && pose_rx_ns_.front() < rx_ns) {
    poses_.pop_front();
    pose_rx_ns_.pop_front();
    pose_smoothed_m_.pop_front();
    ++stats_.partial_motion_discarded;
  }
}

void WindowAssembler::TrimPreMotion(int64_t now_ns) {
  // Live robots only (settle mode): before any motion the buffers hold nothing but a still robot's
  // data; keep its last pre_motion_keep_s so that memory stays flat while it stands still.
  if (options_.settle_s <= 0.0 || moved_) return;
  const int64_t keep_from = now_ns - Ns(options_.pre_motion_keep_s);
  while (!own_frames_.empty() && own_frames_.front().rx_ns < keep_from) {
    own_frames_.pop_front();
    ++stats_.pre_motion_trimmed;
  }
  // Keep at least the newest pose: it is the still reference of the coming window.
  while (poses_.size() > 1 && pose_rx_ns_.front() < keep_from) {
    poses_.pop_front();
    pose_rx_ns_.pop_front();
    pose_smoothed_m_.pop_front();
    ++stats_.pre_motion_trimmed;
  }
  if (closed_.empty()) {
    // Reverse frames lag the forward ones by up to reverse_wait_s.
    const int64_t reverse_from = keep_from - Ns(options_.reverse_wait_s);
    for (auto& [name, buffer] : reverse_) {
      while (!buffer.empty() && buffer.front().rx_ns < reverse_from) {
        buffer.pop_front();
        ++stats_.pre_motion_trimmed;
      }
    }
  }
}

// A silence closes only a window in which the robot moved. Before the motion there is nothing to close:
// closing then answered the next-motion request NO_MOTION and split the motion that followed into a
// window of its own (a secured replay whose streams stalled before the robot drove). Settle mode also
// needs the robot seen still first; before that its data is only being trimmed.
bool WindowAssembler::IdleRuleArmed() const {
  return options_.idle_close_s > 0.0 && moved_ && (options_.settle_s <= 0.0 || seen_still_);
}

// The poses say when the robot stopped; the window also needs its own CSI up to that instant. The two
// streams come from two processes, and on a loaded host the CSI can lag the poses by seconds: closing on
// the poses alone then cut the motion's last frames off (a 20-robot team on 2 cores got ~30 of ~150
// pairs per link, TOO_FEW_PACKETS). Caught up: a frame stamped (robot clock) at or after the stop, or own
// CSI silent for idle_close_s (a stream that ended), or a source without host times (stock records).
bool WindowAssembler::OwnCsiCaughtUp(int64_t now_ns) const {
  if (latest_own_host_t_s_ <= 0.0 || latest_own_host_t_s_ >= still_since_t_s_) return true;
  return SecondsBetween(now_ns, last_own_rx_ns_) >= options_.idle_close_s;
}

bool WindowAssembler::ShouldClose(int64_t now_ns) {
  if (own_frames_.empty() && poses_.empty()) return false;
  // A finite source announced its end and every frame it published has arrived.
  if (!ends_consumed_ && own_csi_end_.finished && pose_end_.finished && own_messages_ >= own_csi_end_.published &&
      pose_messages_ >= pose_end_.published) {
    close_reason_ = "end of stream";
    return true;
  }
  if (options_.settle_s > 0.0 && moved_ && latest_pose_t_s_ - still_since_t_s_ >= options_.settle_s &&
      OwnCsiCaughtUp(now_ns)) {
    close_reason_ = "settled";
    return true;
  }
  if (IdleRuleArmed()) {
    const int64_t last = std::max(last_own_rx_ns_, last_pose_rx_ns_);
    if (SecondsBetween(now_ns, last) >= options_.idle_close_s) {
      close_reason_ = "idle";
      return true;
    }
  }
  return false;
}

void WindowAssembler::Close(int64_t now_ns) {
  ClosedWindow w;
  w.id = open_window_id_ ? *open_window_id_ : next_window_id_++;
  open_window_id_.reset();
  w.closed_ns = now_ns;
  w.poses.assign(poses_.begin(), poses_.end());
  for (std::size_t i = 0; i < robot_.neighbours.size(); ++i) {
    ClosedLink link;
    link.neighbour = robot_.neighbours[i].name;
    link.parts = std::move(parts_[i]);
    parts_[i] = LinkParts{};
    w.links.push_back(std::move(link));
  }
  // One pass over the window's own frames, moved (not copied) into their link (copied as well into
  // any further neighbour configured with the same MAC).
  for (Timed& f : own_frames_) {
    if (f.record.format != csi::RecordFormat::kWsr) continue;
    ClosedLink* target = nullptr;
    for (std::size_t i = 0; i < robot_.neighbours.size(); ++i) {
      if (f.record.mac != robot_.neighbours[i].mac) continue;
      ClosedLink& link = w.links[i];
      link.last_forward_rx_ns = std::max(link.last_forward_rx_ns, f.rx_ns);
      link.max_forward_id = std::max(link.max_forward_id, f.record.packet_id);
      if (target) target->forward.push_back(f.record);
      target = &link;
    }
    if (target) target->forward.push_back(std::move(f.record));
  }
  if (own_csi_end_.finished && pose_end_.finished) ends_consumed_ = true;
  own_frames_.clear();
  poses_.clear();
  pose_rx_ns_.clear();
  pose_smoothed_m_.clear();
  moved_ = false;
  // After a silence the robot's state is unknown: the next window again waits until it is seen still.
  if (options_.settle_s > 0.0 && close_reason_ == "idle") seen_still_ = false;
  ++stats_.windows;
  closed_.push_back(std::move(w));
}

bool WindowAssembler::ReverseComplete(const ClosedLink& link, int64_t now_ns, int64_t closed_ns) {
  const auto release = [&](const char* reason) {
    release_reason_ = reason;
    return true;
  };
  const auto end = neighbour_end_.find(link.neighbour);
  const auto count = neighbour_messages_.find(link.neighbour);
  if (end != neighbour_end_.end() && end->second.finished &&
      (count == neighbour_messages_.end() ? 0 : count->second) >= end->second.published) {
    return release("neighbour finished");
  }
  const auto rev = reverse_.find(link.neighbour);
  if (rev != reverse_.end()) {
    for (auto it = rev->second.rbegin(); it != rev->second.rend(); ++it) {
      if (it->record.packet_id >= link.max_forward_id) return release("reverse caught up");
    }
  }
  const auto last = last_neighbour_rx_ns_.find(link.neighbour);
  if (last == last_neighbour_rx_ns_.end() || SecondsBetween(now_ns, last->second) >= options_.idle_close_s) {
    // Silent neighbour: waiting longer only helps if it is merely late.
    if (SecondsBetween(now_ns, closed_ns) >= std::min(options_.reverse_wait_s, options_.idle_close_s)) {
      return release("neighbour silent");
    }
  }
  if (SecondsBetween(now_ns, closed_ns) >= options_.reverse_wait_s) return release("reverse wait expired");
  return false;
}

LinkWindow WindowAssembler::Build(const ClosedWindow& w, ClosedLink& link, int64_t now_ns,
                                  std::optional<LinkWindow>* close) {
  LinkWindow d;
  d.robot = robot_.name;
  d.neighbour = link.neighbour;
  d.window_id = w.id;
  d.trajectory = w.poses;
  if (!w.poses.empty()) {
    d.window_start_s = w.poses.front().t_s;
    d.window_end_s = w.poses.back().t_s;
  }
  // Every buffered reverse frame takes part in the pairing (as the offline pipeline pairs whole logs);
  // those up to this window's last forward id are used up, so they are moved, the rest copied.
  std::vector<csi::CsiRecord> reverse;
  std::vector<int64_t> reverse_rx;
  uint32_t max_reverse_id = 0;
  auto& buffer = reverse_[link.neighbour];
  reverse.reserve(buffer.size());
  reverse_rx.reserve(buffer.size());
  for (Timed& t : buffer) {
    max_reverse_id = std::max(max_reverse_id, t.record.packet_id);
    reverse_rx.push_back(t.rx_ns);
    if (t.record.packet_id <= link.max_forward_id) {
      reverse.push_back(std::move(t.record));
    } else {
      reverse.push_back(t.record);
    }
  }
  d.packets_forward = static_cast<uint32_t>(link.forward.size());
  d.packets_reverse = static_cast<uint32_t>(reverse.size());
  d.last_packet_received_ns = link.last_forward_rx_ns;

  const channel::PairingResult pr = channel::PairByPacketId(link.forward, reverse);
  d.duplicate_forward = static_cast<uint32_t>(pr.stats.duplicate_forward);
  d.duplicate_reverse = static_cast<uint32_t>(pr.stats.duplicate_reverse);
  d.restarts = static_cast<uint32_t>(pr.stats.restarts);
  for (const channel::PacketPair& p : pr.pairs) {
    d.last_packet_received_ns = std::max(d.last_packet_received_ns, reverse_rx[p.reverse]);
  }
  // Each pair's antenna position travels with it: the engine takes it from here instead of
  // interpolating again.
  d.packets = pipeline::PairedPackets(pr, link.forward, reverse, w.poses);
  d.part_index = link.parts.sent;
  // A close stands for this window only if the parts' pairs are all in it unchanged (one lookup and
  // digest per pair, against the 1.2 MB it saves on the wire before the engine can answer) and the pairs'
  // order by time is unique (so that JoinParts orders them as here).
  std::vector<char> was_shipped;
  bool closes = link.parts.sent > 0 && !link.parts.withdrawn;
  if (closes && !MatchShipped(link.parts.shipped, pr.pairs, d.packets, &was_shipped)) {
    link.parts.withdrawn = true;
    closes = false;
  }
  for (std::size_t k = 1; closes && k < d.packets.size(); ++k) closes = d.packets[k].t_s != d.packets[k - 1].t_s;
  if (link.parts.withdrawn) ++stats_.parts_withdrawn;
  link.parts.shipped.clear();

  // A neighbour whose stream went silent before covering the window is reported as such, instead of
  // whatever the remaining packets would give.
  const auto last = last_neighbour_rx_ns_.find(link.neighbour);
  const double silent_s = last == last_neighbour_rx_ns_.end() ? std::numeric_limits<double>::infinity()
                                                              : SecondsBetween(now_ns, last->second);
  const auto end = neighbour_end_.find(link.neighbour);
  const bool finished = end != neighbour_end_.end() && end->second.finished;
  uint32_t min_forward_id = link.max_forward_id;
  for (const auto& f : link.forward) min_forward_id = std::min(min_forward_id, f.packet_id);
  const bool short_coverage =
      reverse.empty() || max_reverse_id + (link.max_forward_id - min_forward_id) / 10 < link.max_forward_id;
  if (link.forward.empty()) {
    d.status = LinkStatus::kNoForwardPackets;
    d.status_message =
        "no frames from " + link.neighbour + " in " + robot_.name + "'s CSI during window " + std::to_string(w.id);
  } else if (short_coverage && !finished && silent_s >= options_.stale_neighbour_s) {
    d.status = LinkStatus::kNeighbourStreamStopped;
    d.status_message =
        link.neighbour + "'s CSI stream stopped: " +
        (std::isfinite(silent_s) ? "silent for " + std::to_string(silent_s) + " s" : std::string("never received")) +
        ", " + std::to_string(reverse.size()) + " reverse frames (last id " + std::to_string(max_reverse_id) +
        ") for forward ids up to " + std::to_string(link.max_forward_id);
  }
  // Reverse frames up to this window's last id are used up (wherever they are in the buffer: a
  // reordered frame must not survive into the next window), and so is any that arrives later.
  buffer.erase(std::remove_if(buffer.begin(), buffer.end(),
                              [&](const Timed& t) { return t.record.packet_id <= link.max_forward_id; }),
               buffer.end());
  if (!link.forward.empty()) released_through_id_[link.neighbour] = link.max_forward_id;
  ++stats_.links_published;
  if (closes) {
    std::vector<pipeline::PairedPacket> all = std::move(d.packets);
    LinkWindow c = d;
    c.kind = LinkWindowKind::kClose;
    for (std::size_t k = 0; k < all.size(); ++k) {
      if (!was_shipped[k]) c.packets.push_back(all[k]);
    }
    d.packets = std::move(all);
    *close = std::move(c);
    ++stats_.closes;
  }
  return d;
}

std::vector<LinkWindow> WindowAssembler::Poll(int64_t now_ns, std::size_t max_links) {
  if (ShouldClose(now_ns)) {
    Close(now_ns);
  } else {
    TrimPreMotion(now_ns);
  }
  std::vector<LinkWindow> out;
  for (auto& w : closed_) {
    for (auto it = w.links.begin(); it != w.links.end() && out.size() < max_links;) {
      if (ReverseComplete(*it, now_ns, w.closed_ns)) {
        std::optional<LinkWindow> close;
        LinkWindow whole = Build(w, *it, now_ns, &close);
        if (close) {
          out.push_back(std::move(*close));
          after_close_.push_back(std::move(whole));
        } else {
          out.push_back(std::move(whole));
        }
        it = w.links.erase(it);
      } else {
        ++it;
      }
    }
  }
  while (!closed_.empty() && closed_.front().links.empty()) closed_.pop_front();
  while (!after_close_.empty() && out.size() < max_links) {
    out.push_back(std::move(after_close_.front()));
    after_close_.pop_front();
  }
  if (PartsDue()) {
    for (std::size_t i = 0; i < parts_.size() && out.size() < max_links; ++i) {
      LinkParts& link = parts_[i];
      if (link.withdrawn || now_ns < link.next_part_ns) continue;
      // From this Poll, not from the due time: a service that fell behind sends one part, not a burst.
      link.next_part_ns = now_ns + Ns(options_.part_interval_s);
      if (std::optional<LinkWindow> part = MakePart(i)) out.push_back(std::move(*part));
    }
  }
  return out;
}

bool WindowAssembler::PartsDue() const { return options_.part_interval_s > 0.0 && moved_ && window_open(); }

// A part re-pairs the whole window so far (PairByPacketId sorts both id lists: O(n log n) in the link's
// frames), instead of keeping an incremental pairing: that way a part is by construction what the close
// will compute, epochs, duplicates and reordering included, and the close's check stays a comparison.
// That is acceptable for the windows this serves (~1000 frames per link, ten seconds of motion at
// 100 Hz): one part costs ~0.9 ms per link there (wsr-pairing-parts-bench, docs/performance.md "Link
// window parts"), i.e. < 1 % of a core per link at the service's 2 parts a second, and a window long
// enough to make it matter is bounded by max_frames_per_stream.
std::optional<LinkWindow> WindowAssembler::MakePart(std::size_t i) {
  LinkParts& link = parts_[i];
  const NeighbourLink& nb = robot_.neighbours[i];
  // The same forward frames as Close() selects, and the same reverse buffer as Build() pairs with.
  std::vector<csi::CsiRecord> forward;
  int64_t last_forward_rx_ns = 0;
  for (const Timed& f : own_frames_) {
    if (f.record.format != csi::RecordFormat::kWsr || f.record.mac != nb.mac) continue;
    forward.push_back(f.record);
    last_forward_rx_ns = std::max(last_forward_rx_ns, f.rx_ns);
  }
  std::vector<csi::CsiRecord> reverse;
  std::vector<int64_t> reverse_rx;
  uint32_t max_reverse_id = 0;
  const auto buffer = reverse_.find(nb.name);
  if (buffer != reverse_.end()) {
    reverse.reserve(buffer->second.size());
    reverse_rx.reserve(buffer->second.size());
    for (const Timed& t : buffer->second) {
      reverse.push_back(t.record);
      reverse_rx.push_back(t.rx_ns);
      max_reverse_id = std::max(max_reverse_id, t.record.packet_id);
    }
  }
  const channel::PairingResult pr = channel::PairByPacketId(forward, reverse);
  const std::vector<trajectory::PoseSample> poses(poses_.begin(), poses_.end());
  const std::vector<pipeline::PairedPacket> packets = pipeline::PairedPackets(pr, forward, reverse, poses);
  std::vector<char> was_shipped;
  if (!MatchShipped(link.shipped, pr.pairs, packets, &was_shipped)) {
    // The pairing changed under pairs already sent (an id restart, a dropped frame): the close will
    // withdraw them, so sending more would only be forgotten too.
    link.withdrawn = true;
    link.shipped.clear();
    return std::nullopt;
  }
  LinkWindow d;
  d.kind = LinkWindowKind::kPart;
  d.robot = robot_.name;
  d.neighbour = nb.name;
  d.window_start_s = poses.front().t_s;
  d.window_end_s = poses.back().t_s;
  d.last_packet_received_ns = last_forward_rx_ns;
  // The counts and status are the close's (a part's status is kOk, its counts 0).
  for (std::size_t k = 0; k < pr.pairs.size(); ++k) {
    const pipeline::PairedPacket& p = packets[k];
    // Final only: both frames are in (a pair by id always has its id within the reverse stream so far;
    // checked as the wire contract states it), and the pair lies inside the poses so far, so later poses
    // cannot move its interpolated position.
    if (was_shipped[k] || pr.pairs[k].packet_id > max_reverse_id || p.t_s < d.window_start_s ||
        p.t_s > d.window_end_s || !p.position_m.allFinite()) {
      continue;
    }
    link.shipped.emplace(ShippedKey{pr.pairs[k].packet_id, p.t_s}, Digest(p));
    d.last_packet_received_ns = std::max(d.last_packet_received_ns, reverse_rx[pr.pairs[k].reverse]);
    d.packets.push_back(p);
  }
  d.trajectory.assign(poses.begin() + static_cast<std::ptrdiff_t>(std::min(link.poses_sent, poses.size())),
                      poses.end());
  if (d.packets.empty() && d.trajectory.empty()) return std::nullopt;
  link.poses_sent = poses.size();
  if (!open_window_id_) open_window_id_ = next_window_id_++;
  d.window_id = *open_window_id_;
  d.part_index = link.sent++;
  ++stats_.parts;
  return d;
}

std::size_t WindowAssembler::pending_links() const {
  std::size_t n = 0;
  for (const auto& w : closed_) n += w.links.size();
  return n;
}

std::optional<int64_t> WindowAssembler::NextDeadlineNs() const {
  std::optional<int64_t> next;
  auto consider = [&](int64_t t) {
    if (!next || t < *next) next = t;
  };
  if (window_open()) {
    if (IdleRuleArmed()) consider(std::max(last_own_rx_ns_, last_pose_rx_ns_) + Ns(options_.idle_close_s));
    if (options_.settle_s > 0.0 && moved_) {
      consider(still_since_ns_ + Ns(options_.settle_s));
      consider(last_own_rx_ns_ + Ns(options_.idle_close_s));  // settled, own CSI behind and then silent
    }
  }
  if (PartsDue()) {
    for (const LinkParts& link : parts_) {
      if (!link.withdrawn) consider(link.next_part_ns);
    }
  }
  for (const auto& w : closed_) {
    for (const auto& link : w.links) {
      consider(w.closed_ns + Ns(options_.reverse_wait_s));
      // The "neighbour silent" rule needs both its silence and the shorter wait since the close.
      const auto last = last_neighbour_rx_ns_.find(link.neighbour);
      const int64_t silent_at = last == last_neighbour_rx_ns_.end() ? 0 : last->second + Ns(options_.idle_close_s);
      consider(std::max(silent_at, w.closed_ns + Ns(std::min(options_.reverse_wait_s, options_.idle_close_s))));
    }
  }
  return next;
}

}  // namespace wsr::pairing
