#include "dat_replay_source.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <thread>

#include "wsr/core/error.hpp"
#include "wsr/csi/csi_record.hpp"
#include "wsr/csi/dat_io.hpp"

namespace wsr::capture {

DatReplaySource::DatReplaySource(DatReplayConfig config) : config_(std::move(config)) {
  std::ifstream in(config_.path, std::ios::binary);
  if (!in) throw InputError(config_.path + ": cannot open .dat file for replay");
  const std::vector<uint8_t> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // The same framing walk as ParseDat, keeping every record's code and body.
  std::size_t pos = 0;
  double last_t = 0.0;
  bool have_t = false;
  double shift = 0.0;  // accumulated gap shortening
  uint32_t last_nic = 0;
  while (pos + 2 <= data.size()) {
    const std::size_t len = (static_cast<std::size_t>(data[pos]) << 8) | data[pos + 1];
    if (len == 0) {  // zero padding
      pos += 2;
      continue;
    }
    if (len < 2 || len > kMaxRecordLength || pos + 2 + len > data.size()) {
      ++stats_.invalid;  // torn tail or garbage length: nothing after it can be framed reliably
      break;
    }
    Item item;
    item.message.code = data[pos + 2];
    item.message.body.assign(data.begin() + static_cast<long>(pos + 3),
                             data.begin() + static_cast<long>(pos + 2 + len));
    double t = have_t ? last_t : 0.0;
    if (item.message.code == kBfeeCode) {
      const DecodeResult d = DecodeRecordBody(item.message.body.data(), item.message.body.size());
      if (d.record) {
        if (d.record->format == RecordFormat::kWsr) {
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
    pos += 2 + len;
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

std::optional<ConnectorMessage> DatReplaySource::Next(std::chrono::milliseconds timeout) {
  using Clock = std::chrono::system_clock;
  if (next_ >= messages_.size()) {
    if (!config_.loop || messages_.empty()) {
      std::this_thread::sleep_for(std::min(timeout, std::chrono::milliseconds(20)));
      return std::nullopt;
    }
    next_ = 0;
    started_ = false;  // re-anchor the pacing at the loop point
    config_.reference_time_s = first_time_s_;
    config_.start_at_unix_ms = 0;
  }
  if (!started_) {
    start_wall_ = config_.start_at_unix_ms > 0 ? Clock::time_point(std::chrono::milliseconds(config_.start_at_unix_ms))
                                               : Clock::now();
    started_ = true;
  }
  Item& item = messages_[next_];
  if (config_.speed_factor > 0.0) {
    const double offset_s = (item.t_s - config_.reference_time_s) / config_.speed_factor;
    const auto due = start_wall_ + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(std::max(0.0, offset_s)));
    const auto now = Clock::now();
    if (due > now) {
      if (due - now > timeout) {
        std::this_thread::sleep_for(timeout);
        return std::nullopt;
      }
      std::this_thread::sleep_until(due);
    }
  } else if (config_.start_at_unix_ms > 0 && Clock::now() < start_wall_) {
    if (start_wall_ - Clock::now() > timeout) {
      std::this_thread::sleep_for(timeout);
      return std::nullopt;
    }
    std::this_thread::sleep_until(start_wall_);
  }
  ConnectorMessage out = config_.loop ? item.message : std::move(item.message);
  out.host_realtime_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
  out.host_monotonic_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
  ++next_;
  ++stats_.messages;
  return out;
}

}  // namespace wsr::capture
