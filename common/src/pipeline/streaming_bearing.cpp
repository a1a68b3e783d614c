#include "wsr/pipeline/streaming_bearing.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace wsr::pipeline {
namespace {

// DetectMotionSegment's test: some axis differs by more than the threshold.
bool Departs(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double threshold_m) {
  return ((a - b).cwiseAbs().array() > threshold_m).any();
}

aoa::IncrementalBartlett MakeProfile(const BearingConfig& config, const std::string& isa) {
  if (!StreamingBearing::Supports(config)) {
    throw std::invalid_argument("StreamingBearing: compat mode and max_packets need the whole window first");
  }
  const ProfileSetup setup = BearingProfileSetup(config);
  return aoa::IncrementalBartlett(setup.grid, setup.options, ChannelWavenumbers(config), 64, isa);
}

}  // namespace

bool StreamingBearing::Supports(const BearingConfig& config) { return !config.compat && config.max_packets <= 0; }

StreamingBearing::StreamingBearing(const BearingConfig& config, const std::string& isa)
    : config_(config), profile_(MakeProfile(config, isa)) {}

void StreamingBearing::AddPoses(const std::vector<trajectory::PoseSample>& poses) {
  for (const trajectory::PoseSample& pose : poses) {
    if (!poses_.empty() && pose.t_s < poses_.back().t_s) continue;
    poses_.push_back(pose);
    if (!motion_begin_ && Departs(pose.position_m, poses_.front().position_m, config_.motion_threshold_m)) {
      motion_begin_ = poses_.size() - 1;
    }
  }
  AddInside();
}

void StreamingBearing::AddPairs(const std::vector<PairedPacket>& pairs) {
  waiting_.insert(waiting_.end(), pairs.begin(), pairs.end());
  AddInside();
}

void StreamingBearing::AddInside() {
  if (!motion_begin_ || waiting_.empty()) return;
  const double t0 = poses_[*motion_begin_].t_s;
  // The motion so far ends before the last pose that differs from the latest one (DetectMotionSegment's
  // end, with the latest pose standing in for the final one).
  std::size_t end = poses_.size();
  for (std::size_t i = poses_.size(); i-- > *motion_begin_;) {
    if (Departs(poses_[i].position_m, poses_.back().position_m, config_.motion_threshold_m)) {
      end = i;
      break;
    }
  }
  const bool frontier_known = end != poses_.size() && end > *motion_begin_;
  const double t1 = frontier_known ? poses_[end - 1].t_s : t0;
  std::deque<PairedPacket> keep;
  for (PairedPacket& p : waiting_) {
    if (p.t_s < t0) continue;  // before the motion: never selected
    if (frontier_known && p.t_s <= t1) {
      Add(p);
    } else {
      keep.push_back(std::move(p));
    }
  }
  waiting_.swap(keep);
}

void StreamingBearing::Add(const PairedPacket& pair) {
  if (!pair.position_m.allFinite()) return;  // BuildApertureFromPairs skips it as well
  const trajectory::PoseSample& start = poses_[*motion_begin_];
  ChannelValues(pair, config_, &values_);
  profile_.AddPacket(PacketDisplacementM(pair, start.t_s, start.position_m), values_);
  added_t_s_.push_back(pair.t_s);
}

BearingEstimate StreamingBearing::Finish(const LinkAperture& aperture) {
  if (aperture.status != BearingStatus::kOk) return EstimateFromProfile(aperture, config_, {});
  // Match the added packets (in time order) against the selection (sorted: BuildApertureFromPairs sorts
  // the pairs). A match must be the same packet as the batch would sum: same displacement and values.
  const aoa::ApertureData& added = profile_.packets();
  std::vector<std::size_t> order(added_t_s_.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return added_t_s_[a] < added_t_s_[b]; });
  const auto same_packet = [&](std::size_t a, std::size_t i) {
    if (added.displacement_m[a] != aperture.data.displacement_m[i]) return false;
    for (std::size_t c = 0; c < added.channels.size(); ++c) {
      if (added.channels[c].values[a] != aperture.data.channels[c].values[i]) return false;
    }
    return true;
  };
  const std::vector<double>& selected = aperture.packet_times_s;
  std::vector<std::size_t> missing;
  std::size_t k = 0;
  bool consistent = true;
  for (std::size_t i = 0; i < selected.size() && consistent; ++i) {
    if (k < order.size() && added_t_s_[order[k]] == selected[i]) {
      consistent = same_packet(order[k], i);
      ++k;
    } else if (k < order.size() && added_t_s_[order[k]] < selected[i]) {
      consistent = false;  // an added packet the window does not select
    } else {
      missing.push_back(i);
    }
  }
  if (!consistent || k < order.size()) {
    ++refolds_;
    profile_.Reset();
    missing.resize(selected.size());
    for (std::size_t i = 0; i < selected.size(); ++i) missing[i] = i;
  }
  std::vector<std::complex<double>> values(aperture.data.channels.size());
  for (std::size_t i : missing) {
    for (std::size_t c = 0; c < values.size(); ++c) values[c] = aperture.data.channels[c].values[i];
    profile_.AddPacket(aperture.data.displacement_m[i], values);
  }
  added_t_s_.clear();
  waiting_.clear();
  return EstimateFromProfile(aperture, config_, profile_.Finish());
}

}  // namespace wsr::pipeline
