#pragma once
// Physical constants and radio facts used throughout wsr. Kept in code, never in configuration.

#include <cstdint>

namespace wsr {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kSpeedOfLightMps = 3e8;  // the value the published toolbox uses
inline constexpr int kNumSubcarriers = 30;       // Intel 5300 reports 30 grouped subcarriers
inline constexpr double kSubcarrierSpacingHz = 312.5e3;

// Centre frequency of a 5 GHz channel: 5000 + 5·channel MHz (channel 108 -> 5.54 GHz), for the channel
// numbers that formula covers (kMinChannel..kMaxChannel); every reader of a channel checks that range.
inline constexpr int kMinChannel = 1, kMaxChannel = 196;
constexpr double ChannelCentreHz(int channel) { return (5000.0 + 5.0 * channel) * 1e6; }

// Two-way wavenumber κ = 4πf/c: forward × reverse doubles the propagation phase.
constexpr double TwoWayWavenumberRadPerM(double frequency_hz) { return 4.0 * kPi * frequency_hz / kSpeedOfLightMps; }

// Subcarrier indices of the 30 grouped values in HT20 (Ng = 2), in the order the NIC reports them.
inline constexpr int kHt20SubcarrierIndex[kNumSubcarriers] = {-28, -26, -24, -22, -20, -18, -16, -14, -12, -10,
                                                              -8,  -6,  -4,  -2,  -1,  1,   3,   5,   7,   9,
                                                              11,  13,  15,  17,  19,  21,  23,  25,  27,  28};

// True frequency offset from the centre of reported subcarrier 's' (0..29), HT20.
constexpr double SubcarrierOffsetHz(int s) { return kHt20SubcarrierIndex[s] * kSubcarrierSpacingHz; }

}  // namespace wsr
