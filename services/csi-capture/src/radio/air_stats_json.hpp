#pragma once
// The loopback air's counters as JSON, for the summaries of csi-capture and wsr-radio-node.

#include <nlohmann/json.hpp>

#include "radio/udp_loopback_radio.hpp"

namespace wsr::capture {

inline nlohmann::json AirStatsJson(const LoopbackAirStats& a) {
  return {{"frames_sent", a.frames_sent},
          {"datagrams_received", a.datagrams_received},
          {"bad_datagrams", a.bad_datagrams},
          {"frames_lost", a.frames_lost},
          {"frames_duplicated", a.frames_duplicated},
          {"frames_delivered", a.frames_delivered},
          {"kernel_replies", a.kernel_replies},
          {"kernel_replies_to_foreign", a.kernel_replies_to_foreign},
          {"foreign_sent", a.foreign_sent},
          {"csi_emitted", a.csi_emitted},
          {"fcs_bad", a.fcs_bad},
          {"socket_drops", a.socket_drops},
          {"send_failures", a.send_failures},
          {"unreachable", a.unreachable},
          {"send_errors_other", a.send_errors_other}};
}

}  // namespace wsr::capture
