#pragma once
// What the csi-capture app calls for source kind "loopback_radio".

#include <memory>
#include <string>

#include "radio/udp_loopback_radio.hpp"

namespace wsr::capture {

// model: "sim" (the simulator's channel; needs a build with wsr_sim) or "plane" (plane-wave LOS).
// 'room': image-source reflections of the simulator's default room. Throws CaptureSetupError for
// an unknown or unavailable model.
std::unique_ptr<AirChannel> MakeAirChannel(const std::string& model, const ChannelParams& params, bool room = true);

// The loopback radio: a CsiSource (Next/NextUntil) and the FrameSink for requests and user-space
// replies. Throws CaptureSetupError when its port cannot be bound.
std::unique_ptr<UdpLoopbackRadio> MakeLoopbackRadio(const LoopbackAirConfig& config, const std::string& model,
                                                    bool room = true);

}  // namespace wsr::capture
