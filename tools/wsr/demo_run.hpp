#pragma once
// The DDS side of `wsr demo`: starts every robot's five services (the consumers first, so that nothing
// the producers publish is missed), requests a bearing from every moving robot to every neighbour,
// injects the faults asked for, and collects the answers and localizations.

#include <functional>
#include <string>

#include "demo_config.hpp"
#include "demo_report.hpp"
#include "demo_team.hpp"
#include "process_supervisor.hpp"
#include "wsr/dds/participant.hpp"

namespace wsr::cli {

// Fault injection (tests and demonstrations).
struct DemoFaults {
  // SIGKILL the first moving robot's aoa-engine this long after the producers started, then start a
  // new one; < 0: never.
  double restart_engine_after_s = -1.0;
  std::string stop_csi_robot;     // SIGKILL this robot's csi-capture for good ("" = none) ...
  double stop_csi_after_s = 1.0;  // ... this long after the producers started
};

struct DemoPlan {
  std::string work_dir;  // configs and service logs go here
  DemoSettings settings;
  dds::ParticipantOptions participant;  // the demo's own participant (same domain as the team's)
  double timeout_s = 0.0;               // give up on answers after this long; 0 = the run's length + 30 s
  // After the first round, request every moving robot's next motion again each time a round is answered,
  // until the run ends (soak runs); the later rounds are counted in DemoOutcome::repeats.
  bool repeat = false;
  DemoFaults faults;
};

// Runs the team under 'procs' (which stops the services when it goes) and returns what came back.
// Throws std::runtime_error when a service ends at startup or not all come up (the message names
// the work directory with their logs).
DemoOutcome RunDemoTeam(const DemoTeam& team, const DemoPlan& plan, ProcessSupervisor& procs,
                        const std::function<void(const std::string&)>& say);

}  // namespace wsr::cli
