// The requester token's decision logic, driven by a small in-process "DDS": every published sample
// reaches every other live arbiter after a latency. The property checked at every 1 ms step is the
// one the token exists for, observed from outside the arbiters: at no instant do two requesters
// both have MayTransmit() true.

#include <catch2/catch.hpp>

#include <map>
#include <queue>
#include <stdexcept>
#include <string>
#include <vector>

#include "wsr/capture/channel_token.hpp"

using namespace wsr::capture;

namespace {

constexpr int64_t kMs = 1'000'000;

ChannelTokenConfig Cfg(const std::string& self) {
  ChannelTokenConfig c;
  c.self = self;
  c.channel = 108;
  c.lease_ns = 500 * kMs;
  c.heartbeat_ns = 50 * kMs;
  c.turn_ns = 1000 * kMs;
  c.claim_wait_ns = 100 * kMs;
  c.startup_listen_ns = 200 * kMs;
  c.peer_timeout_ns = 1000 * kMs;
  c.handover_guard_ns = 2 * kMs;
  return c;
}

struct Net {
  struct InFlight {
    int64_t due_ns;
    std::size_t to;
    TokenMessage m;
    bool operator>(const InFlight& o) const { return due_ns > o.due_ns; }
  };
  std::vector<ChannelTokenArbiter> nodes;
  std::vector<bool> alive;
  std::vector<std::string> names;
  std::priority_queue<InFlight, std::vector<InFlight>, std::greater<InFlight>> air;
  int64_t latency_ns = 2 * kMs;
  int64_t now_ns = 0;
  // Observations.
  int64_t overlap_ms = 0;
  std::vector<std::pair<int64_t, std::string>> transmit_starts;  // (time, who) when someone starts
  std::vector<bool> was_tx;
  std::map<std::string, int64_t> tx_ms;

  void Add(const std::string& name, int64_t start_ns = 0) { Add(Cfg(name), start_ns); }
  void Add(const ChannelTokenConfig& c, int64_t start_ns) {
    nodes.emplace_back(c, start_ns);
    alive.push_back(true);
    names.push_back(c.self);
    was_tx.push_back(false);
  }
  void Publish(std::size_t from, const TokenMessage& m) {
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (i != from) air.push({now_ns + latency_ns, i, m});
    }
  }
  void Step() {
    while (!air.empty() && air.top().due_ns <= now_ns) {
      const InFlight f = air.top();
      air.pop();
      if (alive[f.to]) nodes[f.to].OnMessage(f.m, now_ns);
    }
    int transmitting = 0;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (!alive[i]) continue;
      if (auto m = nodes[i].Poll(now_ns)) Publish(i, *m);
      const bool tx = nodes[i].MayTransmit(now_ns);
      if (tx) {
        ++transmitting;
        ++tx_ms[names[i]];
      }
      if (tx && !was_tx[i]) transmit_starts.emplace_back(now_ns, names[i]);
      was_tx[i] = tx;
    }
    if (transmitting > 1) ++overlap_ms;
    now_ns += kMs;
  }
  void RunUntil(int64_t t_ns) {
    while (now_ns < t_ns) Step();
  }
  void Kill(std::size_t i) {
    alive[i] = false;
    was_tx[i] = false;
  }
  int Holders() const {
    int n = 0;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (alive[i] && nodes[i].state() == ChannelTokenArbiter::State::kHolding) ++n;
    }
    return n;
  }
};

}  // namespace

TEST_CASE("token: two requesters started together, one transmits, turns alternate round-robin") {
  Net net;
  net.Add("A");
  net.Add("B");
  net.RunUntil(6500 * kMs);
  CHECK(net.overlap_ms == 0);
  // Listening 200 ms, then both claim seq 1; A's claim beats B's (same seq, smaller name); A holds
  // after the 100 ms claim wait, and from then on the token alternates every 1 s turn.
  REQUIRE(net.transmit_starts.size() >= 5);
  CHECK(net.transmit_starts[0].second == "A");
  CHECK(net.transmit_starts[0].first >= 300 * kMs);
  CHECK(net.transmit_starts[0].first <= 310 * kMs);
  for (std::size_t i = 1; i < net.transmit_starts.size(); ++i) {
    CHECK(net.transmit_starts[i].second != net.transmit_starts[i - 1].second);
    // A turn is 1 s; the handover reaches the next holder after the 2 ms latency + 2 ms guard.
    const int64_t dt = net.transmit_starts[i].first - net.transmit_starts[i - 1].first;
    CHECK(dt >= 1000 * kMs);
    CHECK(dt <= 1010 * kMs);
  }
  CHECK(net.nodes[0].stats().claims == 1);
  CHECK(net.nodes[1].stats().claims_lost == 1);
  CHECK(net.nodes[0].stats().handovers_sent >= 2);
  CHECK(net.nodes[1].stats().acquired_by_handover >= 2);
  // Both got about half the air time.
  CHECK(net.tx_ms["A"] > 2500);
  CHECK(net.tx_ms["B"] > 2500);
}

TEST_CASE("token: equal claims are decided by name whatever the delivery order") {
  for (const int64_t latency_ms : {0, 1, 5, 40}) {
    for (const bool b_first : {false, true}) {
      Net net;
      net.latency_ns = latency_ms * kMs;
      // Names given in either order; "anna" < "zed" must win in both.
      if (b_first) {
        net.Add("zed");
        net.Add("anna");
      } else {
        net.Add("anna");
        net.Add("zed");
      }
      net.RunUntil(900 * kMs);
      INFO("latency " << latency_ms << " ms, order " << b_first);
      CHECK(net.overlap_ms == 0);
      REQUIRE(!net.transmit_starts.empty());
      CHECK(net.transmit_starts.front().second == "anna");
      CHECK(net.Holders() == 1);
    }
  }
}

TEST_CASE("token: a holder that dies loses the token after its lease, and the other claims it") {
  Net net;
  net.Add("A");
  net.Add("B");
  net.RunUntil(600 * kMs);
  REQUIRE(net.nodes[0].state() == ChannelTokenArbiter::State::kHolding);
  net.Kill(0);  // crash: no release, no more heartbeats
  const int64_t killed = net.now_ns;
  net.RunUntil(3000 * kMs);
  CHECK(net.overlap_ms == 0);
  REQUIRE(net.transmit_starts.back().second == "B");
  // B's expiry = A's last heartbeat (≤ 50 ms before the kill) + 2 ms latency + 500 ms lease; then
  // B claims and waits 100 ms: takeover between 0.55 s and 0.61 s after the kill.
  const int64_t takeover = net.transmit_starts.back().first - killed;
  CHECK(takeover >= 450 * kMs + 100 * kMs);
  CHECK(takeover <= 500 * kMs + 2 * kMs + 100 * kMs + 2 * kMs);
  CHECK(net.nodes[1].stats().expiries_seen == 1);
  CHECK(net.nodes[1].stats().acquired_by_claim == 1);
}

TEST_CASE("token: a handover to a requester that died expires, and a live one takes over") {
  Net net;
  net.Add("A");
  net.Add("B");
  net.Add("C");
  net.RunUntil(1250 * kMs);  // A holds (smallest name); its turn ends at ~1.3 s: it hands to B
  REQUIRE(net.nodes[0].state() == ChannelTokenArbiter::State::kHolding);
  net.Kill(1);  // B dies just before its handover; A still has it as a waiting peer (heard < 1 s ago)
  net.RunUntil(4000 * kMs);
  CHECK(net.overlap_ms == 0);
  CHECK(net.nodes[0].stats().handovers_sent >= 1);
  // The handover to B expires (500 ms); A and C both claim: A wins by name, holds a turn, and
  // hands to C (B no longer heard).
  bool c_transmitted = false;
  for (const auto& [t, who] : net.transmit_starts) {
    CHECK(who != "B");
    if (who == "C") c_transmitted = true;
  }
  CHECK(c_transmitted);
  CHECK(net.Holders() == 1);
}

TEST_CASE("token: three requesters take turns in name order") {
  Net net;
  net.Add("C");
  net.Add("A");
  net.Add("B");
  net.RunUntil(7400 * kMs);
  CHECK(net.overlap_ms == 0);
  std::string order;
  for (const auto& [t, who] : net.transmit_starts) order += who;
  CHECK(order.substr(0, 7) == "ABCABCA");
}

TEST_CASE("token: a latecomer learns the holder and waits for its turn") {
  Net net;
  net.Add("B");
  net.RunUntil(2000 * kMs);
  REQUIRE(net.Holders() == 1);
  net.Add("A", net.now_ns);  // a smaller name arriving later must not steal the token
  net.RunUntil(2150 * kMs);  // A listens for 200 ms and does not ask for a turn meanwhile
  CHECK(net.overlap_ms == 0);
  CHECK(net.nodes[1].state() == ChannelTokenArbiter::State::kListening);
  CHECK(net.nodes[1].holder() == "B");
  CHECK(net.nodes[0].state() == ChannelTokenArbiter::State::kHolding);
  // Then it asks (next heartbeat, <= 50 ms); B has held longer than a turn: it hands over at once.
  net.RunUntil(2260 * kMs);
  CHECK(net.nodes[1].state() == ChannelTokenArbiter::State::kHolding);
  CHECK(net.nodes[1].stats().claims == 0);
  CHECK(net.nodes[1].stats().acquired_by_handover == 1);
  CHECK(net.overlap_ms == 0);
}

TEST_CASE("token: release, not wanting, end of turn") {
  Net net;
  net.Add("A");
  net.Add("B");
  net.RunUntil(500 * kMs);
  REQUIRE(net.nodes[0].state() == ChannelTokenArbiter::State::kHolding);
  SECTION("Release hands over to the waiting requester") {
    const auto m = net.nodes[0].Release(net.now_ns);
    REQUIRE(m);
    CHECK(m->origin == TokenOrigin::kHandover);
    CHECK(m->holder == "B");
    CHECK_FALSE(net.nodes[0].MayTransmit(net.now_ns));
    net.Publish(0, *m);
    net.RunUntil(520 * kMs);
    CHECK(net.nodes[1].state() == ChannelTokenArbiter::State::kHolding);
    // A no longer wants: B keeps the token past its turn.
    net.RunUntil(3000 * kMs);
    CHECK(net.nodes[1].state() == ChannelTokenArbiter::State::kHolding);
    CHECK(net.overlap_ms == 0);
  }
  SECTION("EndTurn hands over before the turn is over") {
    net.nodes[0].EndTurn();
    net.RunUntil(520 * kMs);
    CHECK(net.nodes[1].state() == ChannelTokenArbiter::State::kHolding);
  }
  SECTION("a holder that stops wanting with nobody waiting frees the token") {
    net.nodes[1].SetWants(false);
    net.RunUntil(700 * kMs);  // B's heartbeat tells A it no longer waits
    net.nodes[0].SetWants(false);
    net.RunUntil(720 * kMs);
    CHECK(net.nodes[0].state() == ChannelTokenArbiter::State::kIdle);
    CHECK(net.nodes[1].holder().empty());
    CHECK(net.nodes[0].stats().releases == 1);
    net.nodes[1].SetWants(true);  // a free token is claimed without waiting for a lease
    net.RunUntil(850 * kMs);
    CHECK(net.nodes[1].state() == ChannelTokenArbiter::State::kHolding);
  }
}

TEST_CASE("token: stale, foreign-channel and own samples are ignored, and a restarted holder does not resume") {
  ChannelTokenArbiter a(Cfg("A"), 0);
  TokenMessage m;
  m.channel = 36;  // another channel
  m.sender = "B";
  m.seq = 9;
  m.holder = "B";
  m.origin = TokenOrigin::kClaim;
  m.lease_remaining_ns = 400 * kMs;
  a.OnMessage(m, 0);
  CHECK(a.holder().empty());
  m.channel = 108;
  m.sender = "A";  // my own echo
  a.OnMessage(m, 0);
  CHECK(a.holder().empty());
  m.sender = "B";
  a.OnMessage(m, 0);
  CHECK(a.holder() == "B");
  CHECK(a.seq() == 9);
  TokenMessage old = m;
  old.seq = 8;
  old.holder = "C";
  old.sender = "C";
  a.OnMessage(old, 1 * kMs);
  CHECK(a.holder() == "B");  // stale
  CHECK(a.stats().messages_ignored == 3);

  // A relay (not from the holder) does not extend B's lease: it expires at 400 ms.
  TokenMessage relay = m;
  relay.sender = "C";
  relay.lease_remaining_ns = 500 * kMs;
  a.OnMessage(relay, 300 * kMs);
  a.Poll(350 * kMs);  // still listening until 300 ms, then idle; B's lease runs until 400 ms
  CHECK(a.state() == ChannelTokenArbiter::State::kIdle);
  const auto claim = a.Poll(401 * kMs);
  REQUIRE(claim);
  CHECK(claim->origin == TokenOrigin::kClaim);
  CHECK(claim->seq == 10);

  // A fresh run of "B" hears the token that names it (from its previous run): it does not transmit,
  // and treats that token as dead.
  ChannelTokenArbiter b(Cfg("B"), 0);
  TokenMessage leftover = m;
  leftover.sender = "C";
  leftover.holder = "B";
  leftover.origin = TokenOrigin::kHandover;
  b.OnMessage(leftover, 10 * kMs);
  CHECK_FALSE(b.MayTransmit(20 * kMs));
  CHECK(b.state() == ChannelTokenArbiter::State::kListening);
  b.Poll(250 * kMs);
  CHECK(b.state() == ChannelTokenArbiter::State::kClaiming);
}

TEST_CASE("token: a caller that stalls past its lease stops transmitting") {
  ChannelTokenArbiter a(Cfg("A"), 0);
  a.Poll(200 * kMs);  // claim
  a.Poll(300 * kMs);  // hold (renews at the heartbeat)
  REQUIRE(a.MayTransmit(301 * kMs));
  CHECK_FALSE(a.MayTransmit(801 * kMs));  // no Poll for > lease: not allowed, even before Poll
  a.Poll(900 * kMs);
  CHECK(a.stats().lease_lapses == 1);
  CHECK(a.state() != ChannelTokenArbiter::State::kHolding);
}

TEST_CASE("token: configuration guardrails") {
  ChannelTokenConfig c = Cfg("A");
  CHECK(CheckChannelTokenConfig(c).empty());
  c.heartbeat_ns = 200 * kMs;  // > lease / 3
  CHECK(CheckChannelTokenConfig(c).size() == 1);
  c = Cfg("");
  CHECK_THROWS_AS(ChannelTokenArbiter(c, 0), std::invalid_argument);
  c = Cfg("A");
  c.claim_wait_ns = c.lease_ns;
  CHECK(!CheckChannelTokenConfig(c).empty());
}
