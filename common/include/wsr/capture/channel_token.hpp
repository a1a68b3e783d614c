#pragma once
// One requester per channel at a time: the decision logic of the requester token (DDS topic
// rt/wsr/requester_token, docs/dds.md "Requester token"). Pure: no DDS, no clock; the caller passes
// CLOCK_MONOTONIC ns to every call, feeds every received token sample to OnMessage() and publishes
// whatever Poll() returns.
//
// Protocol (docs/capture.md "Requester token"):
//  * The token of a channel is (seq, holder, origin). Every requester publishes its view every
//    heartbeat; a holder's heartbeat renews its lease. Leases travel as *remaining* durations and
//    each receiver turns them into an expiry on its own clock at reception: the robots' clocks
//    are not synchronised (the dataset's hosts differ by 38–56 s), only their rates are close.
//  * A view is replaced only by a better one: higher seq, or equal seq and higher priority
//    (origin handover > claim > free, then the smaller holder name). Every requester applies the
//    same order to the same samples, so ties end the same way everywhere.
//  * The holder transmits only while its own lease runs (renewed at each heartbeat it sends; a
//    receiver's expiry is later, so the holder always stops first). After a turn (turn_ns, or
//    EndTurn()) it hands the token to the next requester that wants it, round-robin in name order:
//    it stops transmitting, then publishes (seq + 1, next, handover). The receiver starts after a
//    guard (the last reply of the old holder is then off the air).
//  * A free or expired token is claimed with (seq + 1, me, claim); the claimant waits claim_wait_ns
//    for a better claim before transmitting. A dead holder stops renewing, so its lease expires and
//    a waiting requester claims it. A handover to a dead requester expires the same way.
//  * A newcomer listens startup_listen_ns before it claims (the topic is TRANSIENT_LOCAL, so it
//    learns an existing holder within a heartbeat).
// Limitation: a holder cut off from DDS but not from the air keeps renewing its own lease while the
// others see it expire; the overlap lasts until the partition heals (then the better view wins).

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace wsr::capture {

enum class TokenOrigin : uint8_t { kFree = 0, kClaim = 1, kHandover = 2 };
const char* ToString(TokenOrigin origin);

// One sample of the token topic (the IDL type wsr_msgs::msg::RequesterToken carries the same fields).
struct TokenMessage {
  uint32_t channel = 0;
  std::string sender;         // the requester that published this sample
  bool sender_wants = false;  // the sender wants to transmit (asks for a turn)
  uint64_t seq = 0;           // token generation, +1 per claim / handover / release
  std::string holder;         // "" = free
  TokenOrigin origin = TokenOrigin::kFree;
  int64_t lease_remaining_ns = 0;  // of the holder's lease, as the sender sees it when sending
};

struct ChannelTokenConfig {
  std::string self;  // this requester's name (robot name)
  uint32_t channel = 108;
  int64_t lease_ns = 500'000'000;           // a holder silent this long has lost the token
  int64_t heartbeat_ns = 50'000'000;        // publish period; must be well below lease_ns
  int64_t turn_ns = 2'000'000'000;          // hold at most this long while another requester waits
  int64_t claim_wait_ns = 150'000'000;      // listen for a better claim before transmitting
  int64_t startup_listen_ns = 300'000'000;  // listen before the first claim
  int64_t peer_timeout_ns = 1'000'000'000;  // a requester silent this long is no longer a candidate
  int64_t handover_guard_ns = 2'000'000;    // receiver of a handover waits this long (air clears)
};
// Empty when usable, else one message per problem (named after the config keys).
std::vector<std::string> CheckChannelTokenConfig(const ChannelTokenConfig& config);

struct ChannelTokenStats {
  uint64_t claims = 0;       // claims published
  uint64_t claims_lost = 0;  // a better claim or holder was seen while claiming
  uint64_t acquired_by_claim = 0;
  uint64_t acquired_by_handover = 0;
  uint64_t handovers_sent = 0;
  uint64_t releases = 0;       // released free (nobody waiting) at Release()
  uint64_t lost = 0;           // superseded while holding (another view won)
  uint64_t lease_lapses = 0;   // own lease ran out before it was renewed (caller too slow)
  uint64_t expiries_seen = 0;  // another holder's lease expired in my view
  uint64_t messages_in = 0;
  uint64_t messages_ignored = 0;  // other channel, own echo, stale or worse
};

class ChannelTokenArbiter {
 public:
  enum class State { kListening, kIdle, kClaiming, kHolding };

  // Throws std::invalid_argument with CheckChannelTokenConfig's messages.
  ChannelTokenArbiter(ChannelTokenConfig config, int64_t now_ns);

  // Whether this requester wants to transmit (false: it never claims, and hands over at once).
  void SetWants(bool wants) { wants_ = wants; }
  bool wants() const { return wants_; }

  // A received sample (any channel, any sender, possibly stale or my own echo).
  void OnMessage(const TokenMessage& message, int64_t now_ns);

  // Advances the state machine; returns the sample to publish now, if any (claim, handover,
  // acquisition announcement, heartbeat). Call at least every heartbeat, and before each transmit
  // decision: a handover is decided here, so MayTransmit() is false right after it.
  std::optional<TokenMessage> Poll(int64_t now_ns);

  // End my turn now (the robot finished its motion): hand over at the next Poll() when someone waits.
  void EndTurn() { end_turn_ = true; }
  // Shutting down: the sample that hands over (or frees) the token when I hold or claim it.
  std::optional<TokenMessage> Release(int64_t now_ns);

  // True while I hold an unexpired lease and the handover guard has passed.
  bool MayTransmit(int64_t now_ns) const;

  State state() const { return state_; }
  const std::string& holder() const { return view_.holder; }  // as I see it ("" = free/unknown)
  uint64_t seq() const { return view_.seq; }
  // Requesters heard recently that want a turn (not me), in name order.
  std::vector<std::string> WaitingPeers(int64_t now_ns) const;
  const ChannelTokenStats& stats() const { return stats_; }
  const ChannelTokenConfig& config() const { return config_; }

 private:
  struct View {
    uint64_t seq = 0;
    std::string holder;
    TokenOrigin origin = TokenOrigin::kFree;
    int64_t expiry_ns = 0;  // my clock; holder's lease end
    bool known = false;     // any token seen or made
  };
  struct Peer {
    bool wants = false;
    int64_t last_heard_ns = 0;
  };
  // True when (seq, origin, holder) of 'm' beats the current view.
  bool Better(uint64_t seq, TokenOrigin origin, const std::string& holder) const;
  TokenMessage Make(int64_t now_ns) const;
  std::optional<std::string> NextHolder(int64_t now_ns) const;
  void Lose(int64_t now_ns);

  ChannelTokenConfig config_;
  State state_ = State::kListening;
  View view_;
  std::map<std::string, Peer> peers_;
  bool wants_ = true;
  bool end_turn_ = false;
  int64_t started_ns_ = 0;
  int64_t claim_started_ns_ = 0;
  int64_t acquired_ns_ = 0;
  int64_t transmit_from_ns_ = 0;
  int64_t next_heartbeat_ns_ = 0;
  uint64_t expired_seq_ = UINT64_MAX;  // seq whose expiry was counted
  ChannelTokenStats stats_;
};

const char* ToString(ChannelTokenArbiter::State state);

}  // namespace wsr::capture
