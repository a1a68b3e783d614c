#include "radio/responder_runner.hpp"

#include <algorithm>
#include <cmath>

#include "wsr/core/clock.hpp"
#include "wsr/core/statistics.hpp"

namespace wsr::csi_capture {

void LatencyStats::Add(double latency_us) {
  const double v = std::max(0.0, latency_us);
  const std::size_t bin = std::min(kBins - 1, static_cast<std::size_t>(v / kBinUs));
  ++bins_[bin];
  min_us_ = count_ == 0 ? v : std::min(min_us_, v);
  ++count_;
  sum_us_ += v;
  max_us_ = std::max(max_us_, v);
}

double LatencyStats::OrderStatisticUs(uint64_t rank) const {
  uint64_t below = 0;  // samples in the bins before i
  for (std::size_t i = 0; i < kBins; ++i) {
    if (rank < below + bins_[i]) {
      const double lo = static_cast<double>(i) * kBinUs;
      // The last bin reaches up to the largest sample.
      const double width = i + 1 < kBins ? kBinUs : std::max(kBinUs, max_us_ - lo);
      const double v = lo + (static_cast<double>(rank - below) + 0.5) * width / bins_[i];
      return std::clamp(v, min_us_, max_us_);
    }
    below += bins_[i];
  }
  return max_us_;
}

double LatencyStats::Quantile(double q) const {
  if (count_ == 0) return 0.0;
  const double h = PercentileRank(count_, q);
  const uint64_t lo = static_cast<uint64_t>(std::floor(h));
  const uint64_t hi = std::min(count_ - 1, lo + 1);
  const double v_lo = OrderStatisticUs(lo);
  return v_lo + (h - static_cast<double>(lo)) * (OrderStatisticUs(hi) - v_lo);
}

bool ResponderRunner::OnFrame(const std::vector<uint8_t>& frame, int64_t rx_monotonic_ns, double* latency_us) {
  capture::ResponderDecision d = capture::DecideReply(config_, frame.data(), frame.size());
  if (d.verdict != capture::ResponderVerdict::kReply) {
    ++rejected_[static_cast<int>(d.verdict)];
    return false;
  }
  if (!sink_->Inject(d.reply)) {
    ++inject_failures_;
    return false;
  }
  const double us = static_cast<double>(MonotonicNs() - rx_monotonic_ns) / 1000.0;
  latency_.Add(us);
  if (latency_us) *latency_us = us;
  ++replies_;
  return true;
}

}  // namespace wsr::csi_capture
