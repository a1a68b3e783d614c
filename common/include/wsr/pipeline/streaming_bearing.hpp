#pragma once
// One link's bearing summed while its window's pairs arrive (issue 14: latency at the window's close no
// longer grows with the window). The profile is a sum over packets, so each pair inside the motion window
// is added to an aoa::IncrementalBartlett as soon as it is known to be inside; at the close only the last
// partial block, the squares, peaks and variance remain.
//
// Which pairs are inside is decided exactly as BuildApertureFromPairs decides it over the whole window
// (trajectory::DetectMotionSegment): the motion starts at the first pose that leaves the window's first
// pose by more than the threshold on some axis (fixed once seen), and ends before the last pose that
// differs from the final pose, which only the close knows. A pair is therefore added once it lies at or
// after the start and before the last pose that differs from the *latest* pose: a robot that has stopped
// adds nothing of its still tail. Finish() checks what was added against the closed window's selection
// (time, displacement and channel values, bitwise) and adds what is missing, so pairs that never came
// (a lost part, a stream started mid-window) cost time at the close, not accuracy. When something added
// is not in the selection as it was added (the robot ended within the threshold of a point it had
// passed; a pair re-associated at the close), it starts over from the selection (counted in refolds()).
//
// The result equals EstimateBearing on the same aperture with profile_tolerance 0 (every channel) to
// float32 rounding of the sums (the unit tests bound it); memory is the IncrementalBartlett's (≈ 4 floats
// per cell and channel, plus the added packets) and the pairs not yet added.

#include <cstddef>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "wsr/aoa/fast_bartlett.hpp"
#include "wsr/pipeline/bearing_pipeline.hpp"

namespace wsr::pipeline {

class StreamingBearing {
 public:
  // False for what has to see the whole window first: compat mode (the reference's grid and packet
  // rules) and a packet cap (max_packets spreads the kept packets over the whole window).
  static bool Supports(const BearingConfig& config);

  // Throws std::invalid_argument when !Supports(config).
  explicit StreamingBearing(const BearingConfig& config, const std::string& isa = "auto");

  // The window's poses in time order, appended as they arrive (the first call starts at the window's
  // first pose). Poses older than the newest one are ignored (the window's trajectory is sorted).
  void AddPoses(const std::vector<trajectory::PoseSample>& poses);
  // Positioned pairs of the window (any order; each is added once it is known to be inside).
  void AddPairs(const std::vector<PairedPacket>& pairs);

  // The closed window's estimate. 'aperture' = BuildApertureFromPairs over all of the window's pairs
  // and its whole trajectory (its selection, displacements and channel values are the reference).
  BearingEstimate Finish(const LinkAperture& aperture);

  std::size_t added_packets() const { return profile_.packet_count(); }
  std::size_t waiting_packets() const { return waiting_.size(); }
  std::size_t pose_count() const { return poses_.size(); }
  std::size_t refolds() const { return refolds_; }

 private:
  void AddInside();
  void Add(const PairedPacket& pair);

  BearingConfig config_;
  aoa::IncrementalBartlett profile_;
  std::vector<trajectory::PoseSample> poses_;
  std::optional<std::size_t> motion_begin_;   // index into poses_
  std::deque<PairedPacket> waiting_;          // not yet known to be inside
  std::vector<double> added_t_s_;             // parallel to profile_.packets()
  std::vector<std::complex<double>> values_;  // scratch
  std::size_t refolds_ = 0;
};

}  // namespace wsr::pipeline
