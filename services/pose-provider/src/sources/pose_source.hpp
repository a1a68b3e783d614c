#pragma once
// Where the pose-provider gets this robot's antenna poses from: one implementation per source kind
// (pose_provider_config.hpp), made by MakePoseSource (pose_source_factory.hpp). Every source yields
// antenna positions (the antenna offset already applied) in the order they are to be published.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pose_provider_config.hpp"
#include "wsr/trajectory/trajectory.hpp"

namespace wsr::pose_provider {

struct PoseSourceStats {
  uint64_t received = 0;  // samples taken from the source's input (file rows, messages, steps)
  uint64_t dropped = 0;   // malformed input samples, dropped
};

class PoseSource {
 public:
  virtual ~PoseSource() = default;
  virtual PoseSourceKind kind() const = 0;
  // Waits up to 'timeout' for the next pose that is due; nullopt on timeout, before a paced source's
  // start instant, and at the end of a finite source.
  virtual std::optional<trajectory::PoseSample> Next(std::chrono::milliseconds timeout) = 0;
  // True while a paced source waits for its start instant.
  virtual bool Waiting() const { return false; }
  // True once a finite source (file, simulation) has delivered everything.
  virtual bool AtEnd() const { return false; }
  virtual PoseSourceStats stats() const = 0;
  // Source-specific counters for the heartbeat.
  virtual std::vector<std::pair<std::string, uint64_t>> Counters() const { return {}; }
  virtual std::string Describe() const = 0;  // for logs and the heartbeat: "replay FILE", ...
  // The frame the poses are in when the input names one (an Odometry's header.frame_id): published as
  // is, never overwritten. Empty: the configured pose_provider.frame_id.
  virtual std::string FrameId() const { return {}; }
};

}  // namespace wsr::pose_provider
