#pragma once
// What both capture protocol tests share: a four-robot team on the loopback air, configured from the
// shipped config/robots/loopback-{a,b,c,d}.yaml with only the run-specific keys changed, and the checks
// on what the team leaves behind (summaries, .dat logs, sidecars). The protocol test runs the team as
// wsr-radio-node processes (no DDS), the service test as wsr-csi-capture processes.

#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "wsr/csi/csi_record.hpp"
#include "wsr/csi/dat_io.hpp"

namespace loopback_team {

const std::vector<std::string> kNames = {"A", "B", "C", "D"};  // A requests, B, C, D answer

struct Team {
  std::string dir;
  int64_t t0_ns = 0;
  std::map<std::string, YAML::Node> config;  // as written to dir/<name>.yaml
  std::map<std::string, pid_t> pid;
};

// A fresh directory test-output/capture-<tag>-<pid>, and the shipped configs with t0 'lead_s' ahead,
// the air's ports from 'base_port', logs, sidecars, summaries and packet-id state in that directory.
// 'edit' changes the run's own keys before the files are written.
Team WriteConfigs(const std::string& tag, double lead_s, int base_port, const std::function<void(Team&)>& edit);
std::string ConfigPath(const Team& team, const std::string& name);

struct Result {
  std::string dir;
  int64_t t0_ns = 0;
  std::map<std::string, nlohmann::json> summary;
  std::map<std::string, std::vector<uint8_t>> dat_bytes;
  std::map<std::string, wsr::csi::DatReadResult> dat;
  std::map<std::string, YAML::Node> config;
};
// Reads every robot's .dat and, unless it was killed, its summary.
Result Load(const Team& team, const std::set<std::string>& killed = {});

wsr::csi::MacAddress Mac(const Result& r, const std::string& name);
std::vector<uint8_t> ReadAll(const std::string& path);

struct Sent {
  uint32_t id;
  std::string neighbour;
  int64_t realtime_ns;
};
// The requester's request_sent events, from its sidecar (a torn last line of a killed process skipped).
std::vector<Sent> SentRequests(const std::string& dir, const std::string& requester);

// Nothing was sent to a port nobody had bound (a robot not up yet): it would vanish uncounted otherwise.
void CheckAllUp(const Result& r);
// Ids strictly increasing per requester; a forward record carries an id sent to that neighbour only;
// a responder's log holds only ids the requester sent.
void CheckIds(const Result& r, const std::string& requester, const std::vector<Sent>& sent,
              const std::vector<std::string>& neighbours);
// The .dat is exactly the concatenation of its records re-framed (no torn tail after SIGTERM or
// SIGKILL), and holds as many records as the summary says were logged.
void CheckDatByteExact(const Result& r, const std::string& name);
// Pairs per request sent on one link. With two requesters a responder's replies to both land in each
// requester's log under the same MAC, and a requester that answers the others logs their ids under its
// MAC in the neighbour's log: 'ids' keeps the records (both sides) of this requester's own range.
double PairRate(const Result& r, const std::string& requester, const std::string& neighbour, std::size_t sent,
                std::pair<uint32_t, uint32_t> ids = {0, UINT32_MAX});
// Bearings of A's links from the logs against the geometry of the air as configured (a plane wave
// from each neighbour's start position). tolerance_deg <= 0: printed only (the simulator's channel,
// whose near field and reflections move the estimate a few degrees).
void CheckBearings(const Result& r, double tolerance_deg);

}  // namespace loopback_team
