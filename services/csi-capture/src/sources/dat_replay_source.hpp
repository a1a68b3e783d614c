#pragma once
// A .dat log replayed as if the netlink connector delivered it (source: dat_replay): every framed
// record (any code) becomes one ConnectorMessage, paced by the records' host time (WSR records) or NIC
// clock (stock records) scaled by a speed factor (wsr::service::ReplayClock), or as fast as possible.
// Damaged input is handled exactly as the offline reader (csi::ParseDat) does: a bad length field or an
// undecodable CSI record is skipped by resyncing at the next plausible record, a torn tail dropped; each
// lost record counts in 'invalid', and 'skipped_bytes' is every byte of the file not replayed.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wsr/capture/csi_source.hpp"
#include "wsr/service/replay_clock.hpp"

namespace wsr::csi_capture {

struct DatReplayConfig {
  std::string path;
  double speed_factor = 1.0;      // 1 = recorded pace, 2 = twice as fast, 0 = as fast as possible
  double reference_time_s = 0.0;  // recorded time shown at the start instant; 0 = the first record's
  int64_t start_at_unix_ms = 0;   // wall-clock start instant; 0 = the first call to Next()
  double max_gap_s = 2.0;         // longer recorded gaps (clock steps) are shortened to this
  bool loop = false;              // start over at the end (a soak test source)
};

class DatReplaySource : public capture::CsiSource {
 public:
  // Reads the whole file; throws InputError naming it when it cannot be read.
  explicit DatReplaySource(DatReplayConfig config);

  std::optional<capture::ConnectorMessage> Next(std::chrono::milliseconds timeout) override;
  bool AtEnd() const override { return !config_.loop && next_ >= messages_.size(); }
  capture::SourceStats stats() const override { return stats_; }
  std::string Describe() const override;

  std::size_t size() const { return messages_.size(); }
  double first_time_s() const { return first_time_s_; }

 private:
  struct Item {
    capture::ConnectorMessage message;
    double t_s = 0.0;  // pacing time (recorded), monotone after gap shortening
  };
  DatReplayConfig config_;
  std::vector<Item> messages_;
  std::size_t next_ = 0;
  std::optional<service::ReplayClock> clock_;  // set by the first Next() (and again at each loop)
  double first_time_s_ = 0.0;
  capture::SourceStats stats_;
};

}  // namespace wsr::csi_capture
