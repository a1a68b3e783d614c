#include "wsr/capture/scheduler.hpp"

#include <map>
#include <set>
#include <stdexcept>

#include "wsr/capture/mpdu.hpp"

namespace wsr::capture {

RoundRobinScheduler::RoundRobinScheduler(SchedulerConfig config, uint32_t persisted_next_id, int64_t start_ns)
    : config_(std::move(config)),
      next_id_(persisted_next_id),
      reserved_until_(persisted_next_id),
      next_slot_ns_(start_ns) {
  if (config_.neighbours.empty()) throw std::invalid_argument("scheduler: empty neighbour table");
  if (config_.requests_per_visit < 1) throw std::invalid_argument("scheduler: requests_per_visit < 1");
  if (config_.slot_period_ns <= 0) throw std::invalid_argument("scheduler: slot period must be > 0");
  if (config_.id_block < 1) throw std::invalid_argument("scheduler: id_block must be >= 1");
  if (persisted_next_id < kFirstPacketId || persisted_next_id > kMaxPacketId) {
    throw std::invalid_argument("scheduler: persisted next id " + std::to_string(persisted_next_id) +
                                " outside [2, 2^31)");
  }
}

std::optional<PlannedRequest> RoundRobinScheduler::Poll(int64_t now_ns) {
  if (now_ns < next_slot_ns_ || exhausted()) return std::nullopt;
  const int64_t behind = (now_ns - next_slot_ns_) / config_.slot_period_ns;
  skipped_slots_ += static_cast<uint64_t>(behind);
  const int64_t slot = next_slot_ns_ + behind * config_.slot_period_ns;
  next_slot_ns_ = slot + config_.slot_period_ns;

  if (next_id_ >= reserved_until_) {
    const uint64_t until = static_cast<uint64_t>(next_id_) + config_.id_block;
    reserved_until_ = static_cast<uint32_t>(until > kMaxPacketId ? kMaxPacketId : until);
    persist_ = reserved_until_;
  }
  PlannedRequest r;
  r.packet_id = next_id_++;
  r.neighbour = neighbour_;
  r.length = config_.neighbours[neighbour_].request_length;
  r.slot_ns = slot;
  ++sent_;
  if (++in_visit_ >= config_.requests_per_visit) {
    in_visit_ = 0;
    neighbour_ = (neighbour_ + 1) % config_.neighbours.size();
  }
  return r;
}

std::optional<uint32_t> RoundRobinScheduler::TakePersistRequest() {
  auto p = persist_;
  persist_.reset();
  return p;
}

GuardrailReport CheckNeighbourTable(const std::vector<Neighbour>& neighbours, uint32_t own_length,
                                    const csi::MacAddress& own_mac) {
  GuardrailReport rep;
  auto check_length = [&rep](const std::string& who, uint32_t len) {
    if (len % 2 == 0) {
      rep.errors.push_back(who + ": request length " + std::to_string(len) +
                           " is even (replies are L+1/L+5 and must never match a length)");
    }
    if (len < kMinRequestLength) {
      rep.errors.push_back(who + ": request length " + std::to_string(len) + " is below " +
                           std::to_string(kMinRequestLength) + " (24-byte header + id + FCS + 1)");
    }
  };
  if (neighbours.empty()) rep.errors.push_back("neighbour table is empty");
  std::map<uint32_t, std::string> by_length;
  std::set<std::string> names;
  std::map<csi::MacAddress, std::string> macs;
  for (const Neighbour& n : neighbours) {
    const std::string who = "neighbour '" + n.name + "'";
    if (n.name.empty()) rep.errors.push_back("a neighbour has an empty name");
    if (!names.insert(n.name).second) rep.errors.push_back(who + ": duplicate name");
    check_length(who, n.request_length);
    auto [it, fresh] = by_length.emplace(n.request_length, n.name);
    if (!fresh) {
      rep.errors.push_back(who + ": request length " + std::to_string(n.request_length) + " already used by '" +
                           it->second + "'");
    }
    if (n.mac == kMagicMac) rep.errors.push_back(who + ": MAC is the CSI tool's magic MAC");
    if (n.mac == own_mac) rep.errors.push_back(who + ": MAC equals my own MAC " + csi::FormatMac(own_mac));
    auto [mit, mfresh] = macs.emplace(n.mac, n.name);
    if (!mfresh)
      rep.errors.push_back(who + ": MAC " + csi::FormatMac(n.mac) + " already used by '" + mit->second + "'");
  }
  if (own_length != 0) {
    check_length("own ack_len", own_length);
    auto it = by_length.find(own_length);
    if (it != by_length.end()) {
      rep.errors.push_back("own ack_len " + std::to_string(own_length) + " is neighbour '" + it->second +
                           "''s request length: my kernel would answer requests meant for it");
    }
  }
  // A frame of length L_j + 1 / L_j + 5 is what robot j's reply looks like to the driver / on air;
  // if that is someone's ack_len, replies trigger replies. Impossible with odd lengths, so this only
  // fires alongside an even-length error, but it names the robots involved.
  std::map<uint32_t, std::string> all = by_length;
  if (own_length != 0) all.emplace(own_length, "me");
  for (const auto& [len, name] : all) {
    for (uint32_t extra : {1u, 5u}) {
      auto hit = all.find(len + extra);
      if (hit != all.end()) {
        rep.warnings.push_back("length " + std::to_string(hit->first) + " ('" + hit->second + "') equals '" + name +
                               "''s " + std::to_string(len) + " + " + std::to_string(extra) +
                               ": its replies would trigger '" + hit->second + "'");
      }
    }
  }
  return rep;
}

}  // namespace wsr::capture
