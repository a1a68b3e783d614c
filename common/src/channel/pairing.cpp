#include "wsr/channel/pairing.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "wsr/core/angles.hpp"
#include "wsr/core/constants.hpp"

namespace wsr::channel {
namespace {

// An id that falls back by more than this starts a new epoch (a restarted requester); smaller
// fall-backs are local reordering.
constexpr uint32_t kRestartDrop = 1000;

struct Epoch {
  std::vector<std::size_t> order;  // record indices sorted by id, duplicates removed
};

std::vector<Epoch> SplitEpochs(const std::vector<csi::CsiRecord>& records, std::size_t* duplicates,
                               std::size_t* restarts) {
  std::vector<Epoch> epochs;
  if (records.empty()) return epochs;
  epochs.emplace_back();
  uint32_t high = records[0].packet_id;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const uint32_t id = records[i].packet_id;
    if (i > 0 && id + kRestartDrop < high) {
      epochs.emplace_back();
      ++*restarts;
      high = id;
    }
    high = std::max(high, id);
    epochs.back().order.push_back(i);
  }
  for (Epoch& e : epochs) {
    std::stable_sort(e.order.begin(), e.order.end(),
                     [&](std::size_t a, std::size_t b) { return records[a].packet_id < records[b].packet_id; });
    std::vector<std::size_t> unique;
    unique.reserve(e.order.size());
    for (std::size_t idx : e.order) {
      if (!unique.empty() && records[unique.back()].packet_id == records[idx].packet_id) {
        ++*duplicates;  // the first copy in file order wins (stable sort)
        continue;
      }
      unique.push_back(idx);
    }
    e.order = std::move(unique);
  }
  return epochs;
}

template <typename Emit>
std::size_t MergeEpochs(const std::vector<csi::CsiRecord>& fwd, const Epoch& fe, const std::vector<csi::CsiRecord>& rev,
                        const Epoch& re, Emit emit) {
  std::size_t k = 0, l = 0, n = 0;
  while (k < re.order.size() && l < fe.order.size()) {
    const uint32_t rid = rev[re.order[k]].packet_id;
    const uint32_t fid = fwd[fe.order[l]].packet_id;
    if (rid == fid) {
      emit(fe.order[l], re.order[k]);
      ++n;
      ++k;
      ++l;
    } else if (rid < fid) {
      ++k;
    } else {
      ++l;
    }
  }
  return n;
}

std::vector<double> UnwrapPhase(const std::array<std::complex<double>, 30>& p) {
  std::vector<double> phase(30);
  double offset = 0.0;
  double prev = std::arg(p[0]);
  phase[0] = prev;
  for (int s = 1; s < 30; ++s) {
    const double cur = std::arg(p[s]);
    const double d = cur - prev;
    if (d > kPi) offset -= 2.0 * kPi;
    if (d < -kPi) offset += 2.0 * kPi;
    phase[s] = cur + offset;
    prev = cur;
  }
  return phase;
}

// Ordinary least squares φ ≈ a + b·x.
void FitLine(const std::vector<double>& x, const std::vector<double>& y, double* a, double* b) {
  const double n = static_cast<double>(x.size());
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  *b = sxx > 0.0 ? sxy / sxx : 0.0;
  *a = my - *b * mx;
}

std::vector<double> TrueSubcarrierAxis() {
  std::vector<double> x(30);
  for (int s = 0; s < 30; ++s) x[s] = kHt20SubcarrierIndex[s];
  return x;
}

}  // namespace

std::vector<csi::CsiRecord> FilterByMac(const std::vector<csi::CsiRecord>& records, const csi::MacAddress& mac) {
  std::vector<csi::CsiRecord> out;
  for (const csi::CsiRecord& r : records) {
    if (r.mac == mac) out.push_back(r);
  }
  return out;
}

PairingResult PairByPacketId(const std::vector<csi::CsiRecord>& forward, const std::vector<csi::CsiRecord>& reverse) {
  PairingResult result;
  result.stats.forward_in = forward.size();
  result.stats.reverse_in = reverse.size();
  const std::vector<Epoch> fe = SplitEpochs(forward, &result.stats.duplicate_forward, &result.stats.restarts);
  const std::vector<Epoch> re = SplitEpochs(reverse, &result.stats.duplicate_reverse, &result.stats.restarts);
  // Match epochs in order: each forward epoch takes the remaining reverse epoch sharing most ids.
  std::size_t cursor = 0;
  for (const Epoch& f : fe) {
    std::size_t best = re.size(), best_count = 0;
    for (std::size_t r = cursor; r < re.size(); ++r) {
      const std::size_t c = MergeEpochs(forward, f, reverse, re[r], [](std::size_t, std::size_t) {});
      if (c > best_count) {
        best_count = c;
        best = r;
      }
    }
    if (best == re.size()) continue;
    MergeEpochs(forward, f, reverse, re[best], [&](std::size_t fi, std::size_t ri) {
      result.pairs.push_back({forward[fi].packet_id, forward[fi].HostTimeS(), fi, ri});
    });
    cursor = best + 1;
  }
  std::stable_sort(result.pairs.begin(), result.pairs.end(),
                   [](const PacketPair& a, const PacketPair& b) { return a.t_s < b.t_s; });
  result.stats.pairs = result.pairs.size();
  result.stats.unmatched_forward = forward.size() - result.stats.duplicate_forward - result.pairs.size();
  result.stats.unmatched_reverse = reverse.size() - result.stats.duplicate_reverse - result.pairs.size();
  return result;
}

PairingResult PairByTimestamp(const std::vector<csi::CsiRecord>& forward, const std::vector<csi::CsiRecord>& reverse,
                              double offset_s, double threshold_s) {
  PairingResult result;
  result.stats.forward_in = forward.size();
  result.stats.reverse_in = reverse.size();
  std::size_t k = 0, l = 0;
  while (k < reverse.size() && l < forward.size()) {
    const double tf = forward[l].HostTimeS();
    const double tr = reverse[k].HostTimeS();
    const double delta = tf - tr - offset_s;
    if (std::abs(delta) <= threshold_s) {
      result.pairs.push_back({forward[l].packet_id, tf, l, k});
      ++k;
      ++l;
    } else if (tf > tr + offset_s) {
      ++k;
    } else {
      ++l;
    }
  }
  result.stats.pairs = result.pairs.size();
  result.stats.unmatched_forward = forward.size() - result.pairs.size();
  result.stats.unmatched_reverse = reverse.size() - result.pairs.size();
  return result;
}

namespace {

// Reported chain that carries physical antenna 'antenna' (permutation applied when valid).
int ChainOf(const csi::CsiRecord& r, int antenna) {
  if (r.nrx > 1 && r.PermutationValid()) {
    const auto perm = r.Permutation();
    for (int c = 0; c < r.nrx; ++c) {
      if (perm[c] - 1 == antenna) return c;
    }
  }
  return std::min<int>(antenna, r.nrx - 1);
}

}  // namespace

std::array<std::complex<double>, 30> ChannelProduct(const csi::CsiRecord& forward, const csi::CsiRecord& reverse,
                                                    int antenna) {
  std::array<std::complex<double>, 30> p{};
  const int cf = ChainOf(forward, antenna), cr = ChainOf(reverse, antenna);
  for (int s = 0; s < 30; ++s) p[s] = forward.Raw(s, cf, 0) * reverse.Raw(s, cr, 0);
  return p;
}

std::complex<double> CentreValue(const std::array<std::complex<double>, 30>& product, CentreValueRule rule) {
  const std::vector<double> phase = UnwrapPhase(product);
  double a = 0.0, b = 0.0;
  if (rule == CentreValueRule::kCompat) {
    std::vector<double> x(30);
    std::iota(x.begin(), x.end(), 0.0);
    FitLine(x, phase, &a, &b);
    const double psi = WrapRadPi(a + 15.5 * b);
    const double m = 0.5 * (std::abs(product[14]) + std::abs(product[15]));
    return std::polar(m, psi);
  }
  static const std::vector<double> x = TrueSubcarrierAxis();
  FitLine(x, phase, &a, &b);
  const double m = 0.5 * (std::abs(product[14]) + std::abs(product[15]));
  return std::polar(m, a);  // the line at subcarrier index 0 = the carrier
}

std::array<std::complex<double>, 30> RemoveDelaySlope(const std::array<std::complex<double>, 30>& product) {
  static const std::vector<double> x = TrueSubcarrierAxis();
  const std::vector<double> phase = UnwrapPhase(product);
  double a = 0.0, b = 0.0;
  FitLine(x, phase, &a, &b);
  std::array<std::complex<double>, 30> out{};
  for (int s = 0; s < 30; ++s) out[s] = std::polar(std::abs(product[s]), phase[s] - b * x[s]);
  return out;
}

}  // namespace wsr::channel
