#include "radio/responder_runner.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>

namespace wsr::capture {

void LatencyStats::Add(double latency_us) {
  const double v = std::max(0.0, latency_us);
  const std::size_t bin = std::min(kBins - 1, static_cast<std::size_t>(v / kBinUs));
  ++bins_[bin];
  ++count_;
  sum_us_ += v;
  max_us_ = std::max(max_us_, v);
}

double LatencyStats::Quantile(double q) const {
  if (count_ == 0) return 0.0;
  const uint64_t target = static_cast<uint64_t>(std::ceil(q * static_cast<double>(count_)));
  uint64_t seen = 0;
  for (std::size_t i = 0; i < kBins; ++i) {
    seen += bins_[i];
    if (seen >= std::max<uint64_t>(target, 1)) return (static_cast<double>(i) + 1.0) * kBinUs;
  }
  return kBins * kBinUs;
}

bool ResponderRunner::OnFrame(const std::vector<uint8_t>& frame, int64_t rx_monotonic_ns, double* latency_us) {
  ResponderDecision d = DecideReply(config_, frame.data(), frame.size());
  if (d.verdict != ResponderVerdict::kReply) {
    ++rejected_[static_cast<int>(d.verdict)];
    return false;
  }
  if (!sink_->Inject(d.reply)) {
    ++inject_failures_;
    return false;
  }
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  const int64_t now = static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
  const double us = static_cast<double>(now - rx_monotonic_ns) / 1000.0;
  latency_.Add(us);
  if (latency_us) *latency_us = us;
  ++replies_;
  return true;
}

}  // namespace wsr::capture
