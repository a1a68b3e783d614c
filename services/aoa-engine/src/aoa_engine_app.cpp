#include "aoa_engine_app.hpp"

#include <algorithm>
#include <chrono>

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

void AoaEngineApp::HandleWindow(wsr_msgs::msg::LinkWindow&& msg) {
  ++status_->counters().received;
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
  const std::size_t pairs = data->packets.size();
  list.push_back({std::move(*data), frame_ok ? frame : config_.frame_id, std::nullopt, pairs});
  while (list.size() > static_cast<std::size_t>(config_.windows_per_neighbour)) list.pop_front();
  Window& w = list.back();
  context_.logger->info("window {} for {}: {} pairs", w.data.window_id, w.data.neighbour, w.pairs);
  if (config_.auto_publish) {
    Pending unasked;
    unasked.request.robot = context_.robot.name;
    unasked.neighbour = w.data.neighbour;
    Answer(unasked, w);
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
  c.estimate = pipeline::EstimateBearing(aperture, config_.bearing);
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
  context_.logger->info("bearing {}->{} window {}: {} az {:.2f} deg var {:.3f} ({} packets, {:.1f} ms)",
                        context_.robot.name, w.data.neighbour, w.data.window_id, ToString(c.estimate.status),
                        c.estimate.azimuth_deg, c.estimate.profile_variance, aperture.packets_used, compute_ms);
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
    ServicePending(WallClockNs());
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
    status_->SetCounter("last_compute_us", static_cast<uint64_t>(last_compute_ms_ * 1000));
    status_->Tick(dds::ServiceState::kRunning, std::to_string(pending_.size()) + " pending", period);
    context_.notifier->Tick();
  }
  status_->PublishNow(dds::ServiceState::kStopping, "shutting down");
  return 0;
}

}  // namespace wsr::aoa_engine
