#include <catch2/catch.hpp>

#include <map>
#include <set>

#include "wsr/capture/scheduler.hpp"

using namespace wsr::capture;

namespace {
const wsr::csi::MacAddress kOwn{0x00, 0x21, 0x6a, 0x30, 0xd2, 0x3c};
std::vector<Neighbour> Three() {
  return {{"b", {0, 0x21, 0x6a, 0, 0, 0x0b}, 57},
          {"c", {0, 0x21, 0x6a, 0, 0, 0x0c}, 61},
          {"d", {0, 0x21, 0x6a, 0, 0, 0x0d}, 63}};
}
constexpr int64_t kMs = 1'000'000;
}  // namespace

TEST_CASE("scheduler: one request per slot, per-packet interleave with N = 1, ids from 2") {
  SchedulerConfig cfg{kOwn, Three(), 1, 2 * kMs};
  RoundRobinScheduler s(cfg, kFirstPacketId, 100 * kMs);
  CHECK_FALSE(s.Poll(99 * kMs));  // before the first slot
  std::vector<PlannedRequest> got;
  for (int64_t t = 100 * kMs; t < 100 * kMs + 12 * kMs; t += kMs / 4) {  // poll 4x per ms
    if (auto r = s.Poll(t)) got.push_back(*r);
  }
  REQUIRE(got.size() == 6);  // 12 ms / 2 ms
  for (std::size_t i = 0; i < got.size(); ++i) {
    CHECK(got[i].packet_id == 2 + i);
    CHECK(got[i].neighbour == i % 3);
    CHECK(got[i].slot_ns == 100 * kMs + static_cast<int64_t>(i) * 2 * kMs);
    CHECK(got[i].length == Three()[i % 3].request_length);
  }
  CHECK(s.skipped_slots() == 0);
}

TEST_CASE("scheduler: N requests per visit, then the next neighbour") {
  SchedulerConfig cfg{kOwn, Three(), 3, kMs};
  RoundRobinScheduler s(cfg, kFirstPacketId, 0);
  std::vector<std::size_t> order;
  for (int64_t t = 0; t < 12 * kMs; t += kMs) order.push_back(s.Poll(t)->neighbour);
  CHECK(order == std::vector<std::size_t>{0, 0, 0, 1, 1, 1, 2, 2, 2, 0, 0, 0});
}

TEST_CASE("scheduler: a late caller skips missed slots instead of bursting") {
  SchedulerConfig cfg{kOwn, Three(), 1, kMs};
  RoundRobinScheduler s(cfg, kFirstPacketId, 0);
  REQUIRE(s.Poll(0));
  // Stalled for 10.5 ms: slots 1..9 are missed, slot 10 is sent now, one request only.
  auto r = s.Poll(10 * kMs + kMs / 2);
  REQUIRE(r);
  CHECK(r->slot_ns == 10 * kMs);
  CHECK(r->packet_id == 3);  // ids are only used by sent requests
  CHECK(r->neighbour == 1);  // and the rotation moves per sent request
  CHECK_FALSE(s.Poll(10 * kMs + kMs / 2));
  CHECK(s.skipped_slots() == 9);
  CHECK(s.next_slot_ns() == 11 * kMs);
}

TEST_CASE("scheduler: ids are reserved in blocks and never reused across restarts") {
  SchedulerConfig cfg{kOwn, Three(), 1, kMs};
  cfg.id_block = 100;
  uint32_t persisted = kFirstPacketId;  // what the state file would hold
  std::set<uint32_t> used;
  uint32_t last = 0;
  for (int run = 0; run < 4; ++run) {
    RoundRobinScheduler s(cfg, persisted, 0);
    // Each run sends a different number of requests, then "crashes" without any final write.
    const int n = 37 + 71 * run;
    for (int i = 0; i < n; ++i) {
      auto r = s.Poll(static_cast<int64_t>(i) * kMs);
      REQUIRE(r);
      if (auto p = s.TakePersistRequest()) persisted = *p;  // persisted before the id is used
      CHECK(r->packet_id < persisted);                      // the id is covered by the file
      CHECK(r->packet_id > last);                           // strictly increasing across runs
      CHECK(used.insert(r->packet_id).second);
      last = r->packet_id;
    }
  }
  CHECK(used.size() == 37 + 108 + 179 + 250);
  CHECK(*used.begin() == kFirstPacketId);
}

TEST_CASE("scheduler: refuses bad construction and stops below 2^31") {
  SchedulerConfig cfg{kOwn, Three(), 1, kMs};
  CHECK_THROWS_AS(RoundRobinScheduler(cfg, 1, 0), std::invalid_argument);
  CHECK_THROWS_AS(RoundRobinScheduler(cfg, 0x80000000u, 0), std::invalid_argument);
  SchedulerConfig empty{kOwn, {}, 1, kMs};
  CHECK_THROWS_AS(RoundRobinScheduler(empty, 2, 0), std::invalid_argument);
  SchedulerConfig zero{kOwn, Three(), 0, kMs};
  CHECK_THROWS_AS(RoundRobinScheduler(zero, 2, 0), std::invalid_argument);

  RoundRobinScheduler s(cfg, kMaxPacketId - 2, 0);
  CHECK(s.Poll(0)->packet_id == kMaxPacketId - 2);
  CHECK(s.Poll(kMs)->packet_id == kMaxPacketId - 1);
  CHECK(s.exhausted());
  CHECK_FALSE(s.Poll(2 * kMs));  // 2^31 - 1 is never sent: the driver's signed int
}

TEST_CASE("guardrails: refuse even, short, duplicate and own lengths") {
  CHECK(CheckNeighbourTable(Three(), 59, kOwn).ok());
  CHECK(CheckNeighbourTable(Three(), 59, kOwn).warnings.empty());

  auto even = Three();
  even[1].request_length = 60;
  auto r = CheckNeighbourTable(even, 59, kOwn);
  REQUIRE_FALSE(r.ok());
  CHECK(r.errors[0].find("'c'") != std::string::npos);
  CHECK(r.errors[0].find("even") != std::string::npos);

  auto shortl = Three();
  shortl[0].request_length = 31;
  CHECK_FALSE(CheckNeighbourTable(shortl, 59, kOwn).ok());
  shortl[0].request_length = 33;  // the minimum is legal
  CHECK(CheckNeighbourTable(shortl, 59, kOwn).ok());

  auto dup = Three();
  dup[2].request_length = 57;
  r = CheckNeighbourTable(dup, 59, kOwn);
  REQUIRE(r.errors.size() == 1);
  CHECK(r.errors[0].find("already used by 'b'") != std::string::npos);

  r = CheckNeighbourTable(Three(), 61, kOwn);
  REQUIRE(r.errors.size() == 1);
  CHECK(r.errors[0].find("own ack_len 61") != std::string::npos);
  CHECK_FALSE(CheckNeighbourTable(Three(), 58, kOwn).ok());

  auto mac = Three();
  mac[1].mac = mac[0].mac;
  CHECK_FALSE(CheckNeighbourTable(mac, 59, kOwn).ok());
  mac = Three();
  mac[1].mac = kOwn;
  CHECK_FALSE(CheckNeighbourTable(mac, 59, kOwn).ok());
}

TEST_CASE("guardrails: warn when a reply length (L+1 or L+5) is someone's length") {
  auto t = Three();
  t[2].request_length = 65;
  t[1].request_length = 62;  // = 57 + 5: b's replies look like requests for c (and 62 is even)
  const auto r = CheckNeighbourTable(t, 0, kOwn);
  CHECK_FALSE(r.ok());
  REQUIRE(r.warnings.size() == 1);
  CHECK(r.warnings[0].find("57 + 5") != std::string::npos);
  t[1].request_length = 58;  // = 57 + 1
  REQUIRE(CheckNeighbourTable(t, 0, kOwn).warnings.size() == 1);
}
