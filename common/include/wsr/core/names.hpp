#pragma once
// Naming and addressing rules that the DDS layer and the config loaders share (the loaders need them
// without DDS): robot names and the range of DDS domain ids.

#include <string>

namespace wsr {

// A robot name usable as a ROS topic path element: [A-Za-z][A-Za-z0-9_]*.
inline bool IsValidRobotName(const std::string& name) {
  if (name.empty()) return false;
  const auto alpha = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); };
  if (!alpha(name[0])) return false;
  for (const char c : name) {
    if (!alpha(c) && !(c >= '0' && c <= '9') && c != '_') return false;
  }
  return true;
}

// DDS domain ids: 0..101. Higher ids overflow the RTPS port formula (7400 + 250·domain + offsets)
// near 232 and collide with Linux's ephemeral ports; ROS 2 recommends the same limit.
inline constexpr int kMaxDdsDomainId = 101;

}  // namespace wsr
