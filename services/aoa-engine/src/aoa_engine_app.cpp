#include "aoa_engine_app.hpp"

#include <algorithm>
#include <chrono>
#include <iterator>

#include "wsr/core/clock.hpp"
#include "wsr/dds/topics.hpp"

namespace wsr::aoa_engine {

namespace {
constexpr int64_t kNsPerS = 1000000000;
}

AoaEngineApp::AoaEngineApp(const service::ServiceContext& context)
    : context_(context), config_(LoadAoaEngineConfig(context.root.Child("aoa_engine"))) {
  participant_ = std::make_unique<dds::Participant>(context.ParticipantOptions());
  status_ = std::make_unique<dds::StatusReporter>(*participant_, context.robot.name, context.service);
  bearings_ = participant_->CreateWriter<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(
      dds::BearingTopic(context.robot.name), dds::TopicKind::kBearing);
  profiles_ = participant_->CreateWriter<wsr_msgs::msg::AoaProfile, wsr_msgs::msg::AoaProfilePubSubType>(
      dds::AoaProfileTopic(context.robot.name), dds::TopicKind::kAoaProfile);
  windows_in_ = participant_->CreateReader<wsr_msgs::msg::LinkWindow, wsr_msgs::msg::LinkWindowPubSubType>(
      dds::LinkWindowTopic(context.robot.name), dds::TopicKind::kLinkWindow, 64, &notifier_);
  requests_in_ = participant_->CreateReader<wsr_msgs::msg::BearingRequest, wsr_msgs::msg::BearingRequestPubSubType>(
      dds::kBearingRequestTopic, dds::TopicKind::kBearingRequest, 1024, &notifier_);
  status_->Watch(*windows_in_);
  status_->Watch(*requests_in_);
}

void AoaEngineApp::Publish(const wsr_msgs::msg::Bearing& b) {
  if (bearings_->Write(b)) {
    ++status_->counters().published;
  } else {
    ++status_->counters().errors;
  }
}

void AoaEngineApp::Fail(uint32_t request_id, const std::string& requester, const std::string& neighbour,
                        dds::BearingCode code, const std::string& message) {
  dds::BearingContext c;
  c.request_id = request_id;
  c.requester = requester;
  c.robot = context_.robot.name;
  c.neighbour = neighbour;
  c.frame_id = config_.frame_id;
  Publish(dds::ToBearingFailure(c, code, message));
  ++answered_;
}

bool AoaEngineApp::JoinedCopy(const wsr_msgs::msg::LinkWindow& msg) const {
  if (msg.kind() != static_cast<uint8_t>(pairing::LinkWindowKind::kComplete)) return false;
  const auto list = windows_.find(msg.neighbour());
  if (list == windows_.end()) return false;
  return std::any_of(list->second.begin(), list->second.end(), [&](const Window& w) {
    return w.joined && w.data.window_id == msg.window_id() && w.pairs == msg.packet_time_s().size() &&
           w.data.window_start_s == dds::FromTimeMsg(msg.window_start());
  });
}

bool AoaEngineApp::JoinClose(pairing::LinkWindow* close) {
  const auto open = open_.find({close->neighbour, close->window_id});
  const char* why = nullptr;
  if (open == open_.end()) {
    why = "none of its parts arrived";
  } else if (open->second.window_start_s != close->window_start_s) {
    why = "its parts belong to another window of that id";
  } else if (open->second.next_part == UINT32_MAX) {
    why = "its parts were over the bounds";
  } else if (open->second.gap || open->second.next_part != close->part_index) {
    why = "a part was lost";
  } else if (open->second.packets.size() + close->packets.size() >
             static_cast<std::size_t>(config_.max_open_window_pairs)) {
    why = "it has more pairs than max_open_window_pairs";
  }
  if (why != nullptr) {
    ++closes_unjoined_;
    if (logged_++ < 20) {
      context_.logger->info("window {} for {}: its close waits for the complete window ({})", close->window_id,
                            close->neighbour, why);
    }
    return false;
  }
  *close = pairing::JoinParts(std::move(*close), std::move(open->second.packets));
  ++closes_joined_;
  return true;
}

void AoaEngineApp::HandleWindow(wsr_msgs::msg::LinkWindow&& msg) {
  ++status_->counters().received;
  if (JoinedCopy(msg)) {
    ++copies_skipped_;
    return;
  }
  std::string error;
  auto data = dds::FromLinkWindowMsg(msg, &error);
  if (!data) {
    ++status_->counters().dropped;
    if (logged_++ < 20) context_.logger->warn("malformed link window dropped: {}", error);
    return;
  }
  // A window claiming packets received in the future would satisfy every later "next motion" request.
  const int64_t ahead_ns = data->last_packet_received_ns - WallClockNs();
  if (ahead_ns > static_cast<int64_t>(config_.max_clock_ahead_s * kNsPerS)) {
    ++status_->counters().rejected;
    ++windows_ahead_;
    if (logged_++ < 20) {
      context_.logger->warn("link window {} for {}: last_packet_received {} s ahead of this host's clock: rejected",
                            data->window_id, data->neighbour, ahead_ns / kNsPerS);
    }
    return;
  }
  if (data->robot != context_.robot.name || !context_.robot.FindNeighbour(data->neighbour)) {
    ++status_->counters().rejected;
    if (logged_++ < 20) {
      context_.logger->warn("link window {}->{} is not one of this robot's links: rejected", data->robot,
                            data->neighbour);
    }
    return;
  }
  if (data->kind == pairing::LinkWindowKind::kPart) {
    HandlePart(std::move(*data));
    return;
  }
  const bool joined = data->kind == pairing::LinkWindowKind::kClose;
  if (joined && !JoinClose(&*data)) return;
  auto& list = windows_[data->neighbour];
  for (auto it = list.begin(); it != list.end(); ++it) {
    if (it->data.window_id != data->window_id) continue;
    if (it->data.window_start_s == data->window_start_s && it->pairs == data->packets.size()) {
      return;  // a re-delivery (late-joiner history)
    }
    // The same id for another window (a pairing-service whose clock went back): the newer one wins,
    // never silently dropped.
    ++window_id_reused_;
    context_.logger->warn("window {} for {} arrived again with another start ({} s, was {} s): replaced",
                          data->window_id, data->neighbour, data->window_start_s, it->data.window_start_s);
    list.erase(it);
    break;
  }
  // A frame name from the wire is kept if it is one (ROS names are short); else the configured frame.
  const std::string& frame = msg.header().frame_id();
  const bool frame_ok = !frame.empty() && frame.size() <= 256;
  Window arrived;
  arrived.frame_id = frame_ok ? frame : config_.frame_id;
  arrived.pairs = data->packets.size();
  arrived.joined = joined;
  // The window's parts are done; what was summed from them is checked against it in Compute.
  const auto open = open_.find({data->neighbour, data->window_id});
  if (open != open_.end()) {
    if (open->second.window_start_s == data->window_start_s) arrived.stream = std::move(open->second.stream);
    open_.erase(open);
  }
  arrived.data = std::move(*data);
  list.push_back(std::move(arrived));
  while (list.size() > static_cast<std::size_t>(config_.windows_per_neighbour)) list.pop_front();
  Window& w = list.back();
  context_.logger->info("window {} for {}: {} pairs{}{}", w.data.window_id, w.data.neighbour, w.pairs,
                        joined ? " (its close joined to its parts)" : "",
                        w.stream ? " (profile summed while it was open)" : "");
  if (config_.auto_publish) {
    Pending unasked;
    unasked.request.robot = context_.robot.name;
    unasked.neighbour = w.data.neighbour;
    Answer(unasked, w);
  }
}

void AoaEngineApp::HandlePart(pairing::LinkWindow&& part) {
  ++parts_;
  const std::string neighbour = part.neighbour;
  auto it = open_.find({neighbour, part.window_id});
  if (it != open_.end() && it->second.window_start_s != part.window_start_s) {
    open_.erase(it);  // the id of another window (a restarted pairing-service's clock went back)
    it = open_.end();
  }
  if (it == open_.end()) {
    // A new window of this link. Older ones still open never got their close (their pairing-service
    // restarted): keep at most the previous one, whose close may still be on its way. Whatever the ids
    // (a writer may send any), a link holds at most two open windows: the lowest ids go first.
    for (auto o = open_.begin(); o != open_.end();) {
      const bool stale = o->first.first == neighbour && o->first.second + 1 < part.window_id;
      if (stale) ++abandoned_;
      o = stale ? open_.erase(o) : std::next(o);
    }
    it = open_.emplace(std::make_pair(neighbour, part.window_id), OpenWindow{}).first;
    it->second.window_start_s = part.window_start_s;
    const auto first = open_.lower_bound({neighbour, 0});
    if (std::distance(first, open_.upper_bound({neighbour, UINT32_MAX})) > 2) {
      ++abandoned_;
      const bool newest_is_lowest = first == it;
      open_.erase(first);
      if (newest_is_lowest) return;
    }
  }
  OpenWindow& o = it->second;
  if (part.part_index < o.next_part) return;  // a re-delivery
  if (part.part_index > o.next_part) {
    ++part_gaps_;  // the complete window fills in what the lost parts had
    o.gap = true;
  }
  o.next_part = part.part_index + 1;
  const std::size_t max_poses = static_cast<std::size_t>(config_.max_open_window_poses);
  if (o.poses.size() + part.trajectory.size() > max_poses ||
      o.packets.size() + part.packets.size() > static_cast<std::size_t>(config_.max_open_window_pairs)) {
    // Over the bounds: this window is computed from the complete window, as if it had come whole.
    ++stream_overflow_;
    o.poses = std::vector<trajectory::PoseSample>();
    o.packets = std::vector<pipeline::PairedPacket>();
    o.stream.reset();
    o.next_part = UINT32_MAX;  // ignore its further parts
    return;
  }
  o.poses.insert(o.poses.end(), part.trajectory.begin(), part.trajectory.end());
  if (o.stream) {
    o.stream->AddPoses(part.trajectory);
    o.stream->AddPairs(part.packets);
  }
  o.packets.insert(o.packets.end(), std::make_move_iterator(part.packets.begin()),
                   std::make_move_iterator(part.packets.end()));
}

bool AoaEngineApp::Wanted(const std::string& neighbour) const {
  if (config_.auto_publish) return true;
  return std::any_of(pending_.begin(), pending_.end(), [&](const Pending& p) { return p.neighbour == neighbour; });
}

std::size_t AoaEngineApp::StreamingLinks() const {
  std::size_t n = 0;
  for (const auto& [name, o] : open_) n += o.stream != nullptr;
  for (const auto& [name, list] : windows_) {
    for (const Window& w : list) n += w.stream != nullptr;
  }
  return n;
}

void AoaEngineApp::StartWantedStreams() {
  if (config_.max_streaming_links <= 0 || !pipeline::StreamingBearing::Supports(config_.bearing)) return;
  for (auto& [key, o] : open_) {
    if (o.stream || o.next_part == UINT32_MAX || !Wanted(key.first)) continue;
    if (StreamingLinks() >= static_cast<std::size_t>(config_.max_streaming_links)) return;
    // From the window's first pose on; the pairs of the parts before now are added at the close.
    o.stream = std::make_unique<pipeline::StreamingBearing>(config_.bearing);
    o.stream->AddPoses(o.poses);
  }
}

dds::BearingContext AoaEngineApp::WindowContext(const Window& w) const {
  dds::BearingContext c;
  c.robot = context_.robot.name;
  c.neighbour = w.data.neighbour;
  c.window_id = w.data.window_id;
  c.window_start_s = w.data.window_start_s;
  c.window_end_s = w.data.window_end_s;
  c.last_packet_received_ns = w.data.last_packet_received_ns;
  c.frame_id = w.frame_id;
  return c;
}

const AoaEngineApp::Computed& AoaEngineApp::Compute(Window& w) {
  if (w.computed) return *w.computed;
  const int64_t begin_ns = MonotonicNs();
  Computed c;
  // Each pair carries the antenna position the pairing-service interpolated for it; the trajectory
  // gives the motion window and its start.
  pipeline::LinkAperture aperture =
      pipeline::BuildApertureFromPairs(w.data.packets, w.data.trajectory, config_.bearing);
  // The pairing-service's counts are the link's; the aperture only sees the pairs.
  aperture.packets_forward = w.data.packets_forward;
  aperture.packets_reverse = w.data.packets_reverse;
  const bool streamed = w.stream != nullptr;
  const std::size_t summed_before = streamed ? w.stream->added_packets() : 0;
  if (streamed) {
    c.estimate = w.stream->Finish(aperture);
    refolds_ += w.stream->refolds();
    w.stream.reset();
    ++streamed_;
  } else {
    c.estimate = pipeline::EstimateBearing(aperture, config_.bearing);
  }
  const double compute_ms = static_cast<double>(MonotonicNs() - begin_ns) * 1e-6;
  c.bearing = dds::ToBearingMsg(WindowContext(w), c.estimate, aperture, compute_ms);
  // Only the profile, the answer and the arrival count outlive this: the window's pairs and poses
  // (~0.6 MB) and the aperture's displacements and times (~30 kB) are of a size that differs per window.
  // Held for windows_per_neighbour windows among later windows' short-lived buffers, such blocks left
  // holes in the never-trimmed heap (KeepHeapWarm) that rarely fitted again, and RSS grew in steps for an
  // hour; a lower mmap threshold or malloc_trim would re-fault ~2.7 MB per link instead
  // (docs/performance.md, soak).
  w.data.packets = std::vector<pipeline::PairedPacket>();
  w.data.trajectory = std::vector<trajectory::PoseSample>();
  last_compute_ms_ = compute_ms;
  ++computed_;
  context_.logger->info("bearing {}->{} window {}: {} az {:.2f} deg var {:.3f} ({} packets, {:.1f} ms{})",
                        context_.robot.name, w.data.neighbour, w.data.window_id, ToString(c.estimate.status),
                        c.estimate.azimuth_deg, c.estimate.profile_variance, aperture.packets_used, compute_ms,
                        streamed ? fmt::format(", streamed: {} summed before the close", summed_before) : "");
  w.computed = std::move(c);
  return *w.computed;
}

void AoaEngineApp::Answer(const Pending& p, Window& w) {
  dds::BearingContext c = WindowContext(w);
  c.request_id = p.request.request_id;
  c.requester = p.request.requester;
  if (w.data.status != pairing::LinkStatus::kOk) {
    // The window itself is unusable (e.g. the neighbour's stream stopped): say so, compute nothing.
    wsr_msgs::msg::Bearing b = dds::ToBearingFailure(c, dds::ToBearingCode(w.data.status), w.data.status_message);
    b.packets_forward(w.data.packets_forward);
    b.packets_reverse(w.data.packets_reverse);
    Publish(b);
  } else {
    const Computed& r = Compute(w);
    wsr_msgs::msg::Bearing b = r.bearing;
    b.request_id(c.request_id);
    b.requester(c.requester);
    Publish(b);
    if (p.request.want_profile && r.estimate.status == pipeline::BearingStatus::kOk) {
      if (profiles_->Write(dds::ToAoaProfileMsg(c, r.estimate.profile))) ++status_->counters().published;
    }
  }
  if (p.request.request_id != 0) ++answered_;
}

void AoaEngineApp::HandleRequest(const wsr_msgs::msg::BearingRequest& msg, const dds::SenderId& sender) {
  ++status_->counters().received;
  std::string invalid;
  const std::optional<dds::BearingRequestData> request = dds::FromBearingRequestMsg(msg, &invalid);
  if (!request) {
    ++status_->counters().dropped;
    if (logged_++ < 20) {
      context_.logger->warn("malformed request {} from '{}' dropped: {}", msg.request_id(), msg.requester(), invalid);
    }
    // Answer only when it is recognisably addressed to this robot.
    if (msg.robot() == context_.robot.name) {
      ++bad_requests_;
      Fail(msg.request_id(), msg.requester(), msg.neighbour(), dds::BearingCode::kBadRequest, invalid);
    }
    return;
  }
  const dds::BearingRequestData& r = *request;
  if (r.robot != context_.robot.name) {
    ++other_robot_;
    return;
  }
  RequestKey key{sender, r.requester, r.request_id};
  if (!seen_requests_.insert(key).second) return;  // re-delivered
  seen_order_.push_back(key);
  if (seen_order_.size() > 4096) {
    seen_requests_.erase(seen_order_.front());
    seen_order_.pop_front();
  }
  const int64_t now_ns = WallClockNs();
  if (r.sent_ns > now_ns + static_cast<int64_t>(config_.max_clock_ahead_s * kNsPerS)) {
    ++status_->counters().rejected;
    Fail(r.request_id, r.requester, r.neighbour, dds::BearingCode::kBadRequest,
         "header.stamp is " + std::to_string((r.sent_ns - now_ns) / kNsPerS) + " s ahead of " + context_.robot.name +
             "'s clock (aoa_engine.max_clock_ahead_s " + std::to_string(config_.max_clock_ahead_s) + ")");
    return;
  }
  const double timeout_s = r.timeout_s > 0.0 ? r.timeout_s : config_.default_timeout_s;
  // From the earlier of the stamp and now: a stamp a little ahead never stretches the deadline.
  const int64_t deadline = std::min(r.sent_ns, now_ns) + static_cast<int64_t>(timeout_s * kNsPerS);
  if (deadline < now_ns) {
    // Already past its deadline (history replayed to a restarted engine): answered before, or moot.
    ++expired_;
    return;
  }
  std::vector<std::string> targets;
  if (r.neighbour.empty()) {
    for (const auto& nb : context_.robot.neighbours) targets.push_back(nb.name);
  } else if (context_.robot.FindNeighbour(r.neighbour)) {
    targets.push_back(r.neighbour);
  } else {
    Fail(r.request_id, r.requester, r.neighbour, dds::BearingCode::kUnknownNeighbour,
         "'" + r.neighbour + "' is not a neighbour of " + context_.robot.name);
    return;
  }
  // Keyed by the writing participant, not by the `requester` field: a flooder that varies the field is
  // still one participant, and one that copies another's name does not use up that one's share.
  std::size_t held = 0;
  for (const Pending& p : pending_) held += p.sender == sender;
  for (const auto& nb : targets) {
    if (held >= static_cast<std::size_t>(config_.max_pending_per_participant)) {
      ++status_->counters().rejected;
      ++over_participant_cap_;
      Fail(r.request_id, r.requester, nb, dds::BearingCode::kTooManyRequests,
           "this requester's participant already has " + std::to_string(held) + " pending requests at " +
               context_.robot.name + "'s aoa-engine (aoa_engine.max_pending_per_participant " +
               std::to_string(config_.max_pending_per_participant) + ")");
      continue;
    }
    if (pending_.size() >= static_cast<std::size_t>(config_.max_pending_requests)) {
      ++status_->counters().rejected;
      ++over_total_cap_;
      Fail(r.request_id, r.requester, nb, dds::BearingCode::kTooManyRequests,
           context_.robot.name + "'s aoa-engine has " + std::to_string(pending_.size()) +
               " pending requests (aoa_engine.max_pending_requests)");
      continue;
    }
    pending_.push_back({r, sender, nb, deadline});
    ++held;
  }
}

AoaEngineApp::Window* AoaEngineApp::Match(const Pending& p) {
  auto it = windows_.find(p.neighbour);
  if (it == windows_.end() || it->second.empty()) return nullptr;
  auto& list = it->second;
  switch (p.request.mode) {
    case dds::RequestMode::kLatest:
      return &list.back();
    case dds::RequestMode::kNextMotion: {
      for (Window& w : list) {
        if (w.data.last_packet_received_ns > p.request.sent_ns) return &w;
      }
      return nullptr;
    }
    case dds::RequestMode::kTimeWindow: {
      const double a = p.request.window_start_s;
      const double b = p.request.window_end_s;
      for (auto w = list.rbegin(); w != list.rend(); ++w) {
        if (w->data.window_start_s <= b && w->data.window_end_s >= a) return &*w;
      }
      return nullptr;
    }
  }
  return nullptr;
}

void AoaEngineApp::ServicePending(int64_t now_ns) {
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (Window* w = Match(*it)) {
      Answer(*it, *w);
      it = pending_.erase(it);
    } else if (now_ns >= it->deadline_ns) {
      const bool any = windows_.count(it->neighbour) && !windows_[it->neighbour].empty();
      Fail(it->request.request_id, it->request.requester, it->neighbour,
           any ? dds::BearingCode::kTimeout : dds::BearingCode::kNoWindow,
           std::string(any ? "no matching" : "no") + " motion window of " + context_.robot.name + " for " +
               it->neighbour + " completed before the request's deadline");
      ++timeouts_;
      it = pending_.erase(it);
    } else {
      ++it;
    }
  }
}

int AoaEngineApp::Run() {
  const auto period = std::chrono::milliseconds(static_cast<int>(config_.status_period_s * 1000));
  status_->PublishNow(dds::ServiceState::kRunning, "ready");
  context_.notifier->Ready("answering bearing requests for " + context_.robot.name);
  while (!stop_) {
    notifier_.Wait(std::chrono::milliseconds(50));
    for (auto& [msg, rx_ns] : windows_in_->queue().TakeAll()) {
      (void)rx_ns;
      HandleWindow(std::move(msg));
    }
    for (auto& received : requests_in_->queue().TakeAllWithSenders()) HandleRequest(received.sample, received.sender);
    StartWantedStreams();
    ServicePending(WallClockNs());
    // A closed window's sums are kept only for an answer now: nobody asked, so free them (a later
    // request computes it at once).
    for (auto& [neighbour, list] : windows_) {
      for (Window& w : list) {
        if (!w.computed) w.stream.reset();
      }
    }
    status_->SetCounter("pending_requests", pending_.size());
    status_->SetCounter("answered_requests", answered_);
    status_->SetCounter("timeouts", timeouts_);
    status_->SetCounter("expired_requests", expired_);
    status_->SetCounter("bearings_computed", computed_);
    status_->SetCounter("requests_for_other_robots", other_robot_);
    status_->SetCounter("window_id_reused", window_id_reused_);
    status_->SetCounter("bad_requests", bad_requests_);
    status_->SetCounter("requests_over_participant_cap", over_participant_cap_);
    status_->SetCounter("requests_over_total_cap", over_total_cap_);
    status_->SetCounter("windows_ahead_of_clock", windows_ahead_);
    status_->SetCounter("window_parts", parts_);
    status_->SetCounter("bearings_streamed", streamed_);
    status_->SetCounter("streaming_links", StreamingLinks());
    status_->SetCounter("window_part_gaps", part_gaps_);
    status_->SetCounter("window_closes_joined", closes_joined_);
    status_->SetCounter("window_closes_unjoined", closes_unjoined_);
    status_->SetCounter("complete_copies_skipped", copies_skipped_);
    status_->SetCounter("abandoned_open_windows", abandoned_);
    status_->SetCounter("open_windows_over_bounds", stream_overflow_);
    status_->SetCounter("stream_refolds", refolds_);
    status_->SetCounter("last_compute_us", static_cast<uint64_t>(last_compute_ms_ * 1000));
    status_->Tick(dds::ServiceState::kRunning, std::to_string(pending_.size()) + " pending", period);
    context_.notifier->Tick();
  }
  status_->PublishNow(dds::ServiceState::kStopping, "shutting down");
  return 0;
}

}  // namespace wsr::aoa_engine
