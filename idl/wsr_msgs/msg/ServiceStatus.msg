# Heartbeat of every service. Topic /wsr/status.

uint8 STATE_STARTING=0
uint8 STATE_RUNNING=1
uint8 STATE_DEGRADED=2
uint8 STATE_FINISHED=3       # a finite source (replay) has delivered everything
uint8 STATE_STOPPING=4

uint16 WIRE_VERSION=2        # this package's wire version (docs/dds.md, "Wire changes")

std_msgs/Header header       # stamp = wall clock when sent
string robot
string service               # csi-capture, pose-provider, pairing-service, aoa-engine, localizer
uint32 pid
uint8 state                  # STATE_*
string detail
float64 uptime_s
uint64 received              # samples taken from DDS (or from the source)
uint64 published             # samples written
uint64 dropped               # malformed / out-of-range samples, logged and dropped
uint64 rejected              # valid but refused (wrong robot, stale, over capacity ...)
uint64 errors                # internal failures
Counter[] counters           # service-specific counters
uint16 wire_version          # the sender's WIRE_VERSION
