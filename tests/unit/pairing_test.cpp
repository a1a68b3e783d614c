// Pairing by packet id (duplicates, gaps, unsorted, restarts), the CFO-cancelling product and the
// centre value.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "wsr/channel/pairing.hpp"
#include "wsr/core/angles.hpp"
#include "wsr/core/constants.hpp"

namespace {

wsr::csi::CsiRecord Rec(uint32_t id, double t) {
  wsr::csi::CsiRecord r;
  r.nrx = 1;
  r.ntx = 1;
  r.packet_id = id;
  r.host_time_sec = static_cast<uint32_t>(std::floor(t));
  r.host_time_usec = static_cast<uint32_t>(std::lround((t - std::floor(t)) * 1e6));
  r.iq.assign(60, 1);
  return r;
}

}  // namespace

TEST_CASE("Ids pair one to one, skipping gaps on either side") {
  std::vector<wsr::csi::CsiRecord> f, r;
  for (uint32_t id = 1; id <= 100; ++id) {
    if (id % 7 != 0) f.push_back(Rec(id, 10 + id * 0.01));
    if (id % 5 != 0) r.push_back(Rec(id + 0, 50 + id * 0.01));  // neighbour clock offset by 40 s
  }
  const auto p = wsr::channel::PairByPacketId(f, r);
  // Pairs: ids divisible by neither 7 nor 5 → 100 − 14 − 20 + 2 = 68.
  CHECK(p.pairs.size() == 68);
  for (const auto& pair : p.pairs) {
    CHECK(f[pair.forward].packet_id == r[pair.reverse].packet_id);
    CHECK(pair.t_s == Approx(f[pair.forward].HostTimeS()));  // the moving robot's clock
  }
  CHECK(p.stats.unmatched_forward == f.size() - 68);
}

TEST_CASE("Duplicates keep the first copy, unsorted input pairs the same") {
  std::vector<wsr::csi::CsiRecord> f, r;
  for (uint32_t id = 2; id < 50; ++id) {
    f.push_back(Rec(id, id));
    r.push_back(Rec(id, id + 100));
  }
  f.push_back(Rec(10, 999));  // a duplicate id later in the log
  std::mt19937 rng(3);
  std::shuffle(r.begin(), r.end(), rng);
  const auto p = wsr::channel::PairByPacketId(f, r);
  CHECK(p.pairs.size() == 48);
  CHECK(p.stats.duplicate_forward == 1);
  for (const auto& pair : p.pairs) CHECK(pair.t_s < 999);
  CHECK(std::is_sorted(p.pairs.begin(), p.pairs.end(), [](const auto& a, const auto& b) { return a.t_s < b.t_s; }));
}

TEST_CASE("A restarted requester's ids start a new epoch and never pair across epochs") {
  std::vector<wsr::csi::CsiRecord> f, r;
  // Epoch 1: ids 2..3001; restart; epoch 2: ids 2..1001 again (different packets).
  for (uint32_t id = 2; id <= 3001; ++id) {
    f.push_back(Rec(id, id * 0.001));
    r.push_back(Rec(id, 100 + id * 0.001));
  }
  for (uint32_t id = 2; id <= 1001; ++id) {
    f.push_back(Rec(id, 10 + id * 0.001));
    r.push_back(Rec(id, 110 + id * 0.001));
  }
  const auto p = wsr::channel::PairByPacketId(f, r);
  CHECK(p.pairs.size() == 4000);
  CHECK(p.stats.restarts == 2);  // one per log
  for (const auto& pair : p.pairs) {
    // Forward index ≥ 3000 (epoch 2) must pair with reverse index ≥ 3000.
    CHECK((pair.forward >= 3000) == (pair.reverse >= 3000));
  }
}

TEST_CASE("No common id gives no pairs, while the timestamp fallback pairs synchronized clocks") {
  std::vector<wsr::csi::CsiRecord> f, r;
  for (uint32_t id = 1; id <= 20; ++id) {
    f.push_back(Rec(id, 5 + id * 0.01));
    r.push_back(Rec(id + 1000000, 5 + id * 0.01 - 0.0003));  // 300 µs earlier, other ids
  }
  CHECK(wsr::channel::PairByPacketId(f, r).pairs.empty());
  const auto t = wsr::channel::PairByTimestamp(f, r);
  CHECK(t.pairs.size() == 20);
}

TEST_CASE("Forward times reverse cancels the per-packet phase offset and doubles the path phase") {
  // Model (docs/reference-algorithm.md §4): F = A e^{−j2πfτ} e^{+jψ}, R = A e^{−j2πfτ} e^{−jψ}.
  const double tau_s = 12e-9, psi = 1.234;
  wsr::csi::CsiRecord f, r;
  f.nrx = r.nrx = 1;
  f.ntx = r.ntx = 1;
  f.iq.resize(60);
  r.iq.resize(60);
  for (int s = 0; s < 30; ++s) {
    const double fr = wsr::SubcarrierOffsetHz(s);
    const std::complex<double> fwd = 100.0 * std::polar(1.0, -2 * wsr::kPi * fr * tau_s + psi);
    const std::complex<double> rev = 100.0 * std::polar(1.0, -2 * wsr::kPi * fr * tau_s - psi);
    f.iq[2 * s] = static_cast<int8_t>(std::lround(fwd.real()));
    f.iq[2 * s + 1] = static_cast<int8_t>(std::lround(fwd.imag()));
    r.iq[2 * s] = static_cast<int8_t>(std::lround(rev.real()));
    r.iq[2 * s + 1] = static_cast<int8_t>(std::lround(rev.imag()));
  }
  const auto p = wsr::channel::ChannelProduct(f, r);
  for (int s = 0; s < 30; ++s) {
    const double expected = -4 * wsr::kPi * wsr::SubcarrierOffsetHz(s) * tau_s;
    CHECK(std::abs(wsr::WrapRadPi(std::arg(p[s]) - expected)) < 0.02);  // int8 rounding only
  }
  // The fitted line at the carrier: phase 0 (τ only contributes a slope); FIX evaluates there.
  CHECK(std::abs(std::arg(wsr::channel::CentreValue(p, wsr::channel::CentreValueRule::kFix))) < 0.02);
  // After removing the slope every subcarrier carries the carrier phase.
  for (const auto& v : wsr::channel::RemoveDelaySlope(p)) CHECK(std::abs(std::arg(v)) < 0.03);
}

TEST_CASE("The compat centre value evaluates the index-fit line at 15.5") {
  // A pure index slope of 0.1 rad per index, intercept 0.3: the reference returns 0.3 + 1.55.
  std::array<std::complex<double>, 30> p{};
  for (int s = 0; s < 30; ++s) p[s] = std::polar(2.0, wsr::WrapRadPi(0.3 + 0.1 * s));
  const auto v = wsr::channel::CentreValue(p, wsr::channel::CentreValueRule::kCompat);
  CHECK(std::arg(v) == Approx(0.3 + 1.55).margin(1e-9));
  CHECK(std::abs(v) == Approx(2.0));
}
