#include "wsr/capture/channel_token.hpp"

#include <algorithm>
#include <stdexcept>

namespace wsr::capture {

const char* ToString(TokenOrigin origin) {
  switch (origin) {
    case TokenOrigin::kFree:
      return "free";
    case TokenOrigin::kClaim:
      return "claim";
    case TokenOrigin::kHandover:
      return "handover";
  }
  return "?";
}

const char* ToString(ChannelTokenArbiter::State state) {
  switch (state) {
    case ChannelTokenArbiter::State::kListening:
      return "listening";
    case ChannelTokenArbiter::State::kIdle:
      return "idle";
    case ChannelTokenArbiter::State::kClaiming:
      return "claiming";
    case ChannelTokenArbiter::State::kHolding:
      return "holding";
  }
  return "?";
}

std::vector<std::string> CheckChannelTokenConfig(const ChannelTokenConfig& c) {
  std::vector<std::string> e;
  if (c.self.empty()) e.push_back("token: self (the requester name) is empty");
  if (c.lease_ns <= 0) e.push_back("token.lease_ms must be > 0");
  if (c.heartbeat_ns <= 0) e.push_back("token.heartbeat_ms must be > 0");
  // Two heartbeats per lease at least: one lost sample must not end a live holder's lease.
  if (c.heartbeat_ns > 0 && c.lease_ns > 0 && c.heartbeat_ns * 3 > c.lease_ns) {
    e.push_back("token.heartbeat_ms must be at most a third of token.lease_ms");
  }
  if (c.turn_ns <= 0) e.push_back("token.turn_s must be > 0");
  if (c.claim_wait_ns < 0) e.push_back("token.claim_wait_ms must be >= 0");
  if (c.claim_wait_ns >= c.lease_ns) e.push_back("token.claim_wait_ms must be below token.lease_ms");
  if (c.startup_listen_ns < c.heartbeat_ns) {
    e.push_back("token.startup_listen_ms must be at least token.heartbeat_ms (learn the holder first)");
  }
  if (c.peer_timeout_ns < c.heartbeat_ns * 2) e.push_back("token.peer_timeout_ms must be at least 2 heartbeats");
  if (c.handover_guard_ns < 0) e.push_back("token.handover_guard_ms must be >= 0");
  return e;
}

namespace {
int Rank(TokenOrigin o) { return static_cast<int>(o); }
}  // namespace

ChannelTokenArbiter::ChannelTokenArbiter(ChannelTokenConfig config, int64_t now_ns)
    : config_(std::move(config)), started_ns_(now_ns), next_heartbeat_ns_(now_ns) {
  const auto errors = CheckChannelTokenConfig(config_);
  if (!errors.empty()) {
    std::string msg = "requester token config refused:";
    for (const auto& e : errors) msg += " " + e + ";";
    throw std::invalid_argument(msg);
  }
}

bool ChannelTokenArbiter::Better(uint64_t seq, TokenOrigin origin, const std::string& holder) const {
  if (!view_.known) return true;
  if (seq != view_.seq) return seq > view_.seq;
  if (Rank(origin) != Rank(view_.origin)) return Rank(origin) > Rank(view_.origin);
  return holder < view_.holder;  // equal claims: the smaller name wins, everywhere alike
}

void ChannelTokenArbiter::Lose(int64_t) {
  if (state_ == State::kClaiming) ++stats_.claims_lost;
  if (state_ == State::kHolding) ++stats_.lost;
  state_ = State::kIdle;
}

void ChannelTokenArbiter::OnMessage(const TokenMessage& m, int64_t now_ns) {
  ++stats_.messages_in;
  if (m.channel != config_.channel || m.sender == config_.self || m.sender.empty()) {
    ++stats_.messages_ignored;
    return;
  }
  Peer& p = peers_[m.sender];
  p.wants = m.sender_wants;
  p.last_heard_ns = now_ns;
  const int64_t remaining = std::max<int64_t>(0, m.lease_remaining_ns);

  if (Better(m.seq, m.origin, m.holder)) {
    const bool mine_before = state_ == State::kClaiming || state_ == State::kHolding;
    view_.seq = m.seq;
    view_.holder = m.holder;
    view_.origin = m.origin;
    view_.expiry_ns = now_ns + remaining;
    view_.known = true;
    if (m.holder == config_.self) {
      if (m.origin == TokenOrigin::kHandover && state_ != State::kListening) {
        if (state_ != State::kHolding) {
          state_ = State::kHolding;
          acquired_ns_ = now_ns;
          transmit_from_ns_ = now_ns + config_.handover_guard_ns;
          ++stats_.acquired_by_handover;
          next_heartbeat_ns_ = now_ns;  // announce at once: the others stop counting the old lease
        }
        view_.expiry_ns = now_ns + config_.lease_ns;
      } else if (state_ != State::kHolding && state_ != State::kClaiming) {
        // A token naming me that I neither hold nor claim: left over from a previous run of mine.
        view_.expiry_ns = now_ns;
      }
    } else if (mine_before) {
      Lose(now_ns);
    }
    return;
  }
  if (m.seq == view_.seq && m.holder == view_.holder && m.origin == view_.origin) {
    // Only the holder's own samples prove it alive; relays by others never extend a lease.
    if (m.sender == view_.holder && !m.holder.empty()) {
      view_.expiry_ns = std::max(view_.expiry_ns, now_ns + remaining);
    }
    return;
  }
  ++stats_.messages_ignored;  // stale or worse: its sender will adopt the better view from us
}

TokenMessage ChannelTokenArbiter::Make(int64_t now_ns) const {
  TokenMessage m;
  m.channel = config_.channel;
  m.sender = config_.self;
  // A newcomer does not ask for turns until it has listened: a handover must never reach a
  // requester that cannot yet tell it from a leftover of its previous run.
  m.sender_wants = wants_ && state_ != State::kListening;
  m.seq = view_.seq;
  m.holder = view_.holder;
  m.origin = view_.origin;
  m.lease_remaining_ns = view_.known ? std::max<int64_t>(0, view_.expiry_ns - now_ns) : 0;
  return m;
}

std::vector<std::string> ChannelTokenArbiter::WaitingPeers(int64_t now_ns) const {
  std::vector<std::string> out;
  for (const auto& [name, p] : peers_) {
    if (name != config_.self && p.wants && now_ns - p.last_heard_ns <= config_.peer_timeout_ns) out.push_back(name);
  }
  return out;
}

std::optional<std::string> ChannelTokenArbiter::NextHolder(int64_t now_ns) const {
  const auto waiting = WaitingPeers(now_ns);  // sorted by name (std::map)
  if (waiting.empty()) return std::nullopt;
  for (const auto& n : waiting) {
    if (n > config_.self) return n;  // round-robin: the next name after mine, wrapping
  }
  return waiting.front();
}

std::optional<TokenMessage> ChannelTokenArbiter::Poll(int64_t now_ns) {
  if (state_ == State::kListening && now_ns - started_ns_ >= config_.startup_listen_ns) state_ = State::kIdle;

  if (state_ == State::kIdle) {
    const bool free = !view_.known || view_.holder.empty() || now_ns >= view_.expiry_ns;
    if (view_.known && !view_.holder.empty() && now_ns >= view_.expiry_ns && view_.holder != config_.self &&
        expired_seq_ != view_.seq) {
      ++stats_.expiries_seen;
      expired_seq_ = view_.seq;
    }
    if (wants_ && free) {
      view_.seq += 1;
      view_.holder = config_.self;
      view_.origin = TokenOrigin::kClaim;
      view_.expiry_ns = now_ns + config_.lease_ns;
      view_.known = true;
      state_ = State::kClaiming;
      claim_started_ns_ = now_ns;
      ++stats_.claims;
      next_heartbeat_ns_ = now_ns + config_.heartbeat_ns;
      return Make(now_ns);
    }
  }

  if (state_ == State::kClaiming && now_ns - claim_started_ns_ >= config_.claim_wait_ns) {
    state_ = State::kHolding;
    acquired_ns_ = now_ns;
    transmit_from_ns_ = now_ns;
    end_turn_ = false;
    ++stats_.acquired_by_claim;
  }

  if (state_ == State::kHolding) {
    if (now_ns >= view_.expiry_ns) {
      // Not renewed in time (the caller stalled): the others may already have claimed it.
      ++stats_.lease_lapses;
      state_ = State::kIdle;
    } else {
      const bool turn_over = !wants_ || end_turn_ || now_ns - acquired_ns_ >= config_.turn_ns;
      const auto next = turn_over ? NextHolder(now_ns) : std::nullopt;
      if (next || !wants_) {
        view_.seq += 1;
        view_.holder = next ? *next : std::string();
        view_.origin = next ? TokenOrigin::kHandover : TokenOrigin::kFree;
        view_.expiry_ns = next ? now_ns + config_.lease_ns : now_ns;
        state_ = State::kIdle;
        end_turn_ = false;
        if (next)
          ++stats_.handovers_sent;
        else
          ++stats_.releases;
        next_heartbeat_ns_ = now_ns + config_.heartbeat_ns;
        return Make(now_ns);
      }
      end_turn_ = false;  // nobody waits: keep the token for another turn
    }
  }

  if (now_ns >= next_heartbeat_ns_) {
    if (state_ == State::kHolding || state_ == State::kClaiming) view_.expiry_ns = now_ns + config_.lease_ns;
    next_heartbeat_ns_ = now_ns + config_.heartbeat_ns;
    return Make(now_ns);
  }
  return std::nullopt;
}

std::optional<TokenMessage> ChannelTokenArbiter::Release(int64_t now_ns) {
  wants_ = false;
  if (state_ != State::kHolding && state_ != State::kClaiming) return std::nullopt;
  const auto next = NextHolder(now_ns);
  view_.seq += 1;
  view_.holder = next ? *next : std::string();
  view_.origin = next ? TokenOrigin::kHandover : TokenOrigin::kFree;
  view_.expiry_ns = next ? now_ns + config_.lease_ns : now_ns;
  state_ = State::kIdle;
  if (next)
    ++stats_.handovers_sent;
  else
    ++stats_.releases;
  return Make(now_ns);
}

bool ChannelTokenArbiter::MayTransmit(int64_t now_ns) const {
  return state_ == State::kHolding && now_ns >= transmit_from_ns_ && now_ns < view_.expiry_ns;
}

}  // namespace wsr::capture
