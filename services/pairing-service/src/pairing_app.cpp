#include "pairing_app.hpp"

#include <algorithm>
#include <cstdio>

#include "wsr/core/clock.hpp"
#include "wsr/dds/conversions.hpp"
#include "wsr/dds/topics.hpp"

namespace wsr::pairing_service {

PairingApp::PairingApp(const service::ServiceContext& context)
    : context_(context),
      config_(LoadPairingConfig(context.root.Child("pairing_service"))),
      assembler_(config_.assembler, LinksOf(context.robot), pairing::FirstWindowIdAt(WallClockNs())),
      pose_gate_(config_.pose_gate) {
  const std::size_t cap = static_cast<std::size_t>(config_.assembler.max_frames_per_stream);
  participant_ = std::make_unique<dds::Participant>(context.ParticipantOptions());
  status_ = std::make_unique<dds::StatusReporter>(*participant_, context.robot.name, context.service);
  writer_ = participant_->CreateWriter<wsr_msgs::msg::LinkWindow, wsr_msgs::msg::LinkWindowPubSubType>(
      dds::LinkWindowTopic(context.robot.name), dds::TopicKind::kLinkWindow);
  own_csi_ = participant_->CreateReader<wsr_msgs::msg::CsiFrame, wsr_msgs::msg::CsiFramePubSubType>(
      dds::CsiTopic(context.robot.name), dds::TopicKind::kCsi, cap, &notifier_);
  // Of a neighbour's CSI only its captures of this robot's packets (the reverse frames), on that link's
  // own topic: the rest of its stream never reaches this robot (docs/dds.md, "Per-link CSI").
  for (const auto& nb : context.robot.neighbours) {
    neighbour_csi_[nb.name] = participant_->CreateReader<wsr_msgs::msg::CsiFrame, wsr_msgs::msg::CsiFramePubSubType>(
        dds::LinkCsiTopic(nb.name, context.robot.name), dds::TopicKind::kCsi, cap, &notifier_);
  }
  poses_ = participant_->CreateReader<geometry_msgs::msg::PoseStamped, geometry_msgs::msg::PoseStampedPubSubType>(
      dds::PoseTopic(context.robot.name), dds::TopicKind::kPose, static_cast<std::size_t>(config_.assembler.max_poses),
      &notifier_);
  statuses_ = participant_->CreateReader<wsr_msgs::msg::ServiceStatus, wsr_msgs::msg::ServiceStatusPubSubType>(
      dds::kStatusTopic, dds::TopicKind::kStatusFeed, 1000, &notifier_);
  status_->Watch(*own_csi_);
  for (const auto& [name, reader] : neighbour_csi_) status_->Watch(*reader);
  status_->Watch(*poses_);
  status_->Watch(*statuses_);
}

void PairingApp::HandleFrame(const std::string& stream_robot, const wsr_msgs::msg::CsiFrame& frame, int64_t rx_ns) {
  auto& counters = status_->counters();
  ++counters.received;
  const bool own = stream_robot == context_.robot.name;
  const dds::CsiFrameDecode decoded = dds::FromCsiFrameMsg(frame);
  if (decoded.robot != stream_robot) {
    ++counters.rejected;
    if (logged_drops_++ < 20) {
      context_.logger->warn("frame on {}'s topic claims robot '{}': rejected", stream_robot, decoded.robot);
    }
    return;
  }
  if (!decoded.record) {
    ++counters.dropped;
    if (logged_drops_++ < 20) {
      context_.logger->warn("malformed frame {} from {} dropped: {}", decoded.frame_seq, stream_robot, decoded.error);
    }
    return;
  }
  // A record stamped in the future would become the newest frame of its stream and make every real one
  // look late (stock records carry no host time: 0).
  const double host_time_s = decoded.record->HostTimeS();
  if (host_time_s > 0.0 &&
      trajectory::AheadOfClock(host_time_s, static_cast<double>(rx_ns) * 1e-9, config_.max_csi_clock_ahead_s)) {
    ++counters.rejected;
    ++frames_ahead_;
    if (logged_drops_++ < 20) {
      context_.logger->warn("frame {} from {} stamped {:.0f} s ahead of this host's clock: rejected", decoded.frame_seq,
                            stream_robot, host_time_s - static_cast<double>(rx_ns) * 1e-9);
    }
    return;
  }
  // Only frames that csi-capture could have published count towards its end-of-stream total, so that
  // a burst of garbage from another writer cannot close a window early.
  if (own) {
    assembler_.CountOwnMessage();
    assembler_.AddOwnFrame(*decoded.record, rx_ns);
  } else {
    assembler_.CountNeighbourMessage(stream_robot);
    assembler_.AddNeighbourFrame(stream_robot, *decoded.record, rx_ns);
  }
}

void PairingApp::Drain() {
  for (auto& [frame, rx_ns] : own_csi_->queue().TakeAll()) HandleFrame(context_.robot.name, frame, rx_ns);
  for (auto& [name, reader] : neighbour_csi_) {
    for (auto& [frame, rx_ns] : reader->queue().TakeAll()) HandleFrame(name, frame, rx_ns);
  }
  for (auto& [msg, rx_ns] : poses_->queue().TakeAll()) {
    ++status_->counters().received;
    std::string error;
    const auto pose = dds::FromPoseMsg(msg, &error);
    if (!pose) {
      ++status_->counters().dropped;
      if (logged_drops_++ < 20) context_.logger->warn("malformed pose dropped: {}", error);
      continue;
    }
    const trajectory::PoseVerdict verdict = pose_gate_.Check(*pose, static_cast<double>(rx_ns) * 1e-9);
    if (verdict != trajectory::PoseVerdict::kAccepted) {
      ++status_->counters().rejected;
      ++(verdict == trajectory::PoseVerdict::kAheadOfClock ? poses_ahead_ : poses_too_fast_);
      if (logged_drops_++ < 20) {
        context_.logger->warn("pose at {:.3f} s ({:.2f}, {:.2f}, {:.2f}) m rejected: {}", pose->t_s,
                              pose->position_m.x(), pose->position_m.y(), pose->position_m.z(), ToString(verdict));
      }
      continue;
    }
    assembler_.CountPoseMessage();
    pose_frame_id_ = msg.header().frame_id();  // the windows' (and so the bearings') frame
    assembler_.AddPose(*pose, rx_ns);
  }
  for (auto& [msg, rx_ns] : statuses_->queue().TakeAll()) {
    (void)rx_ns;
    std::string error;
    const auto s = dds::FromServiceStatusMsg(msg, &error);
    if (!s) {
      if (logged_drops_++ < 20) context_.logger->warn("malformed status heartbeat ignored: {}", error);
      continue;
    }
    const pairing::StreamEnd end{s->state == dds::ServiceState::kFinished, s->published};
    if (s->robot == context_.robot.name && s->service == "csi-capture") assembler_.SetOwnCsiEnd(end);
    if (s->robot == context_.robot.name && s->service == "pose-provider") assembler_.SetPoseEnd(end);
    if (s->service == "csi-capture" && context_.robot.FindNeighbour(s->robot)) {
      // The link's topic ends at the neighbour's count of this robot's frames; a neighbour that does not
      // report it never counts as finished (the time rules release the link).
      const auto from_me = s->published_from.find(context_.robot.mac);
      const bool counted = from_me != s->published_from.end();
      assembler_.SetNeighbourEnd(s->robot, {end.finished && counted, counted ? from_me->second : 0});
    }
  }
}

int PairingApp::Run() {
  const auto period = std::chrono::milliseconds(static_cast<int>(config_.status_period_s * 1000));
  status_->PublishNow(dds::ServiceState::kRunning, "pairing");
  context_.notifier->Ready("pairing " + std::to_string(context_.robot.neighbours.size()) + " links");
  while (!stop_) {
    // Every received sample wakes the loop (the readers notify), so a window closes and a link is
    // released on the message that completes it; the timeout only serves the time-based rules (idle,
    // settle, reverse waits), the heartbeat and the watchdog (50 ms at most: a WatchdogSec of 0.3 s
    // pings every 0.15 s, and a loaded machine adds its own delay).
    auto timeout = std::chrono::milliseconds(50);
    if (const auto deadline = assembler_.NextDeadlineNs()) {
      const int64_t until_ms = (*deadline - WallClockNs()) / 1000000 + 1;
      timeout = std::chrono::milliseconds(std::clamp<int64_t>(until_ms, 1, timeout.count()));
    }
    notifier_.Wait(timeout);
    Drain();
    // One link at a time: each is published as soon as it is built, so the aoa-engine starts on the
    // first while the next is paired.
    for (;;) {
      const int64_t poll_ns = WallClockNs();
      const std::vector<pairing::LinkWindow> ready = assembler_.Poll(poll_ns, 1);
      if (ready.empty()) break;
      const pairing::LinkWindow& w = ready.front();
      const double built_ms = (WallClockNs() - poll_ns) * 1e-6;
      wsr_msgs::msg::LinkWindow m = dds::ToLinkWindowMsg(w);
      m.header().frame_id(pose_frame_id_);
      const bool written = writer_->Write(m);
      if (!written) {
        ++status_->counters().errors;
      } else if (w.kind == pairing::LinkWindowKind::kPart) {
        ++parts_published_;
      } else if (w.kind == pairing::LinkWindowKind::kClose) {
        ++closes_published_;
      } else {
        ++status_->counters().published;
      }
      if (w.kind == pairing::LinkWindowKind::kClose) {
        context_.logger->info(
            "window {} {}->{}: close after {} parts, {} pairs the parts did not have (built in "
            "{:.1f} ms, {:.1f} ms after its last packet)",
            w.window_id, w.robot, w.neighbour, w.part_index, w.packets.size(), built_ms,
            (WallClockNs() - w.last_packet_received_ns) * 1e-6);
        Drain();
        continue;
      }
      if (w.kind == pairing::LinkWindowKind::kPart) {
        // A part every part_interval_s per link: the log keeps to the windows.
        context_.logger->debug("window {} {}->{}: part {}, {} pairs, {} poses (built in {:.1f} ms)", w.window_id,
                               w.robot, w.neighbour, w.part_index, w.packets.size(), w.trajectory.size(), built_ms);
        Drain();
        continue;
      }
      // A window without packets has no last packet to measure from (its time is 0).
      char after[64] = "without packets";
      if (w.last_packet_received_ns > 0) {
        std::snprintf(after, sizeof(after), "%.1f ms after its last packet",
                      (WallClockNs() - w.last_packet_received_ns) * 1e-6);
      }
      const std::string sent = w.part_index > 0 ? " (after " + std::to_string(w.part_index) + " parts)" : "";
      context_.logger->info(
          "window {} {}->{}: {} forward, {} reverse, {} pairs{}, {} poses, published {} "
          "(closed: {}; released: {}; built in {:.1f} ms){}{}",
          w.window_id, w.robot, w.neighbour, w.packets_forward, w.packets_reverse, w.packets.size(), sent,
          w.trajectory.size(), after, assembler_.last_close_reason(), assembler_.last_release_reason(), built_ms,
          w.status == pairing::LinkStatus::kOk ? "" : ", ", w.status_message);
      Drain();  // frames that arrived meanwhile belong to the next window: keep the queues short
    }
    const pairing::AssemblerStats& st = assembler_.stats();
    status_->SetCounter("own_frames", st.own_frames);
    status_->SetCounter("reverse_frames", st.neighbour_frames);
    status_->SetCounter("foreign_frames", st.foreign_frames);
    status_->SetCounter("poses", st.poses);
    status_->SetCounter("buffer_overflow", st.overflow);
    status_->SetCounter("stale_reverse_frames", st.stale_reverse);
    status_->SetCounter("pre_motion_trimmed", st.pre_motion_trimmed);
    status_->SetCounter("partial_motion_discarded", st.partial_motion_discarded);
    status_->SetCounter("windows", st.windows);
    status_->SetCounter("parts_published", parts_published_);
    status_->SetCounter("parts_withdrawn", st.parts_withdrawn);
    status_->SetCounter("closes_published", closes_published_);
    status_->SetCounter("poses_ahead_of_clock", poses_ahead_);
    status_->SetCounter("poses_too_fast", poses_too_fast_);
    status_->SetCounter("frames_ahead_of_clock", frames_ahead_);
    status_->SetCounter("pending_links", assembler_.pending_links());
    status_->Tick(dds::ServiceState::kRunning, assembler_.window_open() ? "window open" : "idle", period);
    context_.notifier->Tick();
  }
  status_->PublishNow(dds::ServiceState::kStopping, "shutting down");
  return 0;
}

}  // namespace wsr::pairing_service
