#pragma once
// The user-space responder for stock CSI-tool kernels (Mode B): every received frame (0xC1 body)
// goes through the reply rule; a reply is injected at once (single shot) and the time from the
// frame's host receive stamp to the completed injection is recorded.

#include <array>
#include <cstdint>
#include <vector>

#include "radio/frame_sink.hpp"
#include "wsr/capture/responder.hpp"

namespace wsr::csi_capture {

// Latency histogram in 5 µs bins up to 20 ms (the last bin collects everything above): a responder
// runs for the service's lifetime, so a fixed 16 KB and O(1) per reply rather than every sample.
class LatencyStats {
 public:
  void Add(double latency_us);
  uint64_t count() const { return count_; }
  double mean_us() const { return count_ ? sum_us_ / static_cast<double>(count_) : 0.0; }
  double max_us() const { return max_us_; }
  // Quantile q ∈ [0, 1], estimated from the bins: the project's percentile rule (wsr::Percentile,
  // linear between the order statistics at rank q·(n − 1)) applied to the samples placed evenly
  // within their bin (the j-th of k in [a, a + w) at a + (j + ½)·w/k) and clamped to the exact
  // minimum and maximum. Within one bin width of the exact percentile; 0 when empty.
  double Quantile(double q) const;

 private:
  static constexpr double kBinUs = 5.0;
  static constexpr std::size_t kBins = 4000;
  double OrderStatisticUs(uint64_t rank) const;  // the rank-th smallest (0-based), placed as above
  std::array<uint32_t, kBins> bins_{};
  uint64_t count_ = 0;
  double sum_us_ = 0.0;
  double min_us_ = 0.0;
  double max_us_ = 0.0;
};

class ResponderRunner {
 public:
  ResponderRunner(capture::ResponderConfig config, FrameSink* sink) : config_(config), sink_(sink) {}
  // True when a reply was injected; 'latency_us' (optional) gets its latency.
  bool OnFrame(const std::vector<uint8_t>& frame, int64_t rx_monotonic_ns, double* latency_us = nullptr);
  const LatencyStats& latency() const { return latency_; }
  uint64_t replies() const { return replies_; }
  uint64_t inject_failures() const { return inject_failures_; }
  uint64_t rejected(capture::ResponderVerdict v) const { return rejected_[static_cast<int>(v)]; }

 private:
  capture::ResponderConfig config_;
  FrameSink* sink_;
  LatencyStats latency_;
  uint64_t replies_ = 0;
  uint64_t inject_failures_ = 0;
  std::array<uint64_t, 6> rejected_{};
};

}  // namespace wsr::csi_capture
