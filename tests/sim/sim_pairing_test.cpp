// Pairing by packet id on simulated logs recovers the expected share of packets given the loss.
#include <catch2/catch.hpp>

#include <cmath>

#include "sim_support.hpp"

using namespace wsr;

namespace {

struct LinkCount {
  std::size_t requests = 0;  // requests addressed to this neighbour
  std::size_t pairs = 0;
  std::size_t reverse_records = 0;
};

std::vector<LinkCount> CountPairs(const sim::Scenario& s) {
  sim::SimulatedTeam team(s);
  const sim::StepOutput out = team.RunToEnd();
  const std::size_t rq = team.requester();
  const auto& nbs = team.neighbours();
  std::vector<LinkCount> counts(nbs.size());
  const uint64_t requests = team.stats().requests;
  for (std::size_t k = 0; k < nbs.size(); ++k) {
    // Round robin: request i goes to neighbour i mod N.
    counts[k].requests = static_cast<std::size_t>(requests / nbs.size() + (k < requests % nbs.size() ? 1 : 0));
    const auto fwd = channel::FilterByMac(simtest::RecordsOf(out, rq), s.robots[nbs[k]].mac);
    const auto rev = channel::FilterByMac(simtest::RecordsOf(out, nbs[k]), s.robots[rq].mac);
    counts[k].reverse_records = rev.size();
    counts[k].pairs = channel::PairByPacketId(fwd, rev).pairs.size();
  }
  return counts;
}

}  // namespace

TEST_CASE("without loss every request pairs with its reply") {
  sim::Scenario s = sim::DefaultScenario();
  s.radio.loss_probability = 0.0;
  s.duration_s = 5.0;
  for (const LinkCount& c : CountPairs(s)) {
    CHECK(c.requests > 500);
    CHECK(c.pairs == c.requests);
  }
}

TEST_CASE("with frame loss p the pairs are the binomial share (1 - p)^2 of the requests") {
  for (double p : {0.05, 0.2, 0.4}) {
    sim::Scenario s = sim::DefaultScenario();
    s.radio.loss_probability = p;
    s.duration_s = 6.0;
    for (const LinkCount& c : CountPairs(s)) {
      // A pair needs the request and the reply: both survive with (1 − p)², independently per packet.
      const double q = (1 - p) * (1 - p);
      const double mean = c.requests * q, sigma = std::sqrt(c.requests * q * (1 - q));
      INFO("p = " << p << ": " << c.pairs << " pairs of " << c.requests << " requests");
      CHECK(static_cast<double>(c.pairs) >= mean - 4 * sigma);
      CHECK(static_cast<double>(c.pairs) <= mean + 4 * sigma);
      // Reverse records (requests heard) are the (1 − p) share.
      const double mr = c.requests * (1 - p), sr = std::sqrt(c.requests * p * (1 - p));
      CHECK(std::abs(static_cast<double>(c.reverse_records) - mr) <= 4 * sr);
    }
  }
}

TEST_CASE("overheard frames (HEAD driver) do not disturb pairing by id") {
  sim::Scenario s = sim::DefaultScenario();
  s.radio.loss_probability = 0.0;
  s.radio.log_overheard = true;
  s.duration_s = 4.0;
  sim::SimulatedTeam team(s);
  const sim::StepOutput out = team.RunToEnd();
  const std::size_t rq = team.requester();
  const auto& nbs = team.neighbours();
  const std::size_t n = nbs.size();
  for (std::size_t k = 0; k < n; ++k) {
    const auto log = simtest::RecordsOf(out, nbs[k]);
    std::size_t other_slots = 0, other_macs = 0;
    for (const csi::CsiRecord& r : log) {
      if (r.mac == s.robots[rq].mac && (r.packet_id - s.radio.first_packet_id) % n != k) ++other_slots;
      if (r.mac != s.robots[rq].mac) ++other_macs;
    }
    CHECK(other_slots > 100);  // requests meant for the others
    CHECK(other_macs > 100);   // the other neighbours' replies
    const auto fwd = channel::FilterByMac(simtest::RecordsOf(out, rq), s.robots[nbs[k]].mac);
    const auto rev = channel::FilterByMac(log, s.robots[rq].mac);
    const channel::PairingResult pr = channel::PairByPacketId(fwd, rev);
    CHECK(pr.pairs.size() == fwd.size());  // every reply finds its request, no false pairs
    for (const channel::PacketPair& p : pr.pairs) CHECK((p.packet_id - s.radio.first_packet_id) % n == k);
  }
}
