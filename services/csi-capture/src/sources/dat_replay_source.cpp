#include "sources/dat_replay_source.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <thread>

#include "sources/wall_clock_wait.hpp"
#include "wsr/core/clock.hpp"
#include "wsr/core/error.hpp"
#include "wsr/csi/csi_record.hpp"
#include "wsr/csi/dat_io.hpp"

namespace wsr::csi_capture {

DatReplaySource::DatReplaySource(DatReplayConfig config) : config_(std::move(config)) {
  std::ifstream in(config_.path, std::ios::binary);
  if (!in) throw InputError(config_.path + ": cannot open .dat file for replay");
  const std::vector<uint8_t> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // The offline reader's walk (csi::ParseDat), so a replay delivers what a reader of the file sees:
  // a bad length or an undecodable CSI record is skipped by resyncing at the next plausible record,
  // a torn tail dropped; every kept message (any code) is replayed. docs/capture.md "Replay (dat_replay)".
  const csi::DatReadResult parsed = csi::ParseDat(data.data(), data.size());
  stats_.invalid = parsed.stats.bad_length + parsed.stats.bad_record + parsed.stats.torn_tail;
  stats_.skipped_bytes = data.size();
  double last_t = 0.0;
  bool have_t = false;
  double shift = 0.0;  // accumulated gap shortening
  uint32_t last_nic = 0;
  for (const csi::DatRecordRef& frame : parsed.frames) {
    stats_.skipped_bytes -= frame.size;
    Item item;
    item.message.code = data[frame.offset + 2];
    item.message.body.assign(data.begin() + static_cast<long>(frame.offset + 3),
                             data.begin() + static_cast<long>(frame.offset + frame.size));
    double t = have_t ? last_t : 0.0;
    if (item.message.code == csi::kBfeeCode) {
      const csi::DecodeResult d = csi::DecodeRecordBody(item.message.body.data(), item.message.body.size());
      if (d.record) {
        if (d.record->format == csi::RecordFormat::kWsr) {
          t = d.record->HostTimeS();
        } else if (have_t) {
          t = last_t + static_cast<uint32_t>(d.record->timestamp_low_us - last_nic) * 1e-6;  // u32 wrap
        }
        last_nic = d.record->timestamp_low_us;
      }
    }
    t -= shift;
    if (have_t && t - last_t > config_.max_gap_s) {
      shift += t - last_t - config_.max_gap_s;
      t = last_t + config_.max_gap_s;
    }
    if (have_t && t < last_t) t = last_t;  // clock stepped back: send at once
    item.t_s = t;
    if (!have_t) first_time_s_ = t;
    last_t = t;
    have_t = true;
    messages_.push_back(std::move(item));
  }
  // A record before the first timed one carries t = 0; give it the first real time.
  for (auto& m : messages_) {
    if (m.t_s == 0.0) m.t_s = first_time_s_;
  }
  if (config_.reference_time_s <= 0.0) config_.reference_time_s = first_time_s_;
}

std::string DatReplaySource::Describe() const {
  return "replay " + config_.path + " (" + std::to_string(messages_.size()) + " records, speed " +
         (config_.speed_factor > 0 ? std::to_string(config_.speed_factor) : std::string("max")) + ")";
}

std::optional<capture::ConnectorMessage> DatReplaySource::Next(std::chrono::milliseconds timeout) {
  if (next_ >= messages_.size()) {
    if (!config_.loop || messages_.empty()) {
      std::this_thread::sleep_for(std::min(timeout, std::chrono::milliseconds(20)));
      return std::nullopt;
    }
    next_ = 0;
    clock_.reset();  // re-anchor the pacing at the loop point
    config_.reference_time_s = first_time_s_;
    config_.start_at_unix_ms = 0;
  }
  if (!clock_) {
    const int64_t start_ns = config_.start_at_unix_ms > 0 ? config_.start_at_unix_ms * 1'000'000 : WallClockNs();
    clock_.emplace(config_.reference_time_s, config_.speed_factor, start_ns);
  }
  Item& item = messages_[next_];
  // Unpaced (speed 0) the record is due at the start instant, so only a start in the future waits.
  if (!WaitUntilWallNs(clock_->DueWallNs(item.t_s), timeout)) return std::nullopt;
  capture::ConnectorMessage out = config_.loop ? item.message : std::move(item.message);
  out.host_realtime_ns = WallClockNs();
  out.host_monotonic_ns = MonotonicNs();
  ++next_;
  ++stats_.messages;
  return out;
}

}  // namespace wsr::csi_capture
