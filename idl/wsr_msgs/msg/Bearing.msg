# The answer to a request, or a per-window bearing (request_id 0). Topic /wsr/bearing.

int32 STATUS_OK=0
int32 STATUS_NO_FORWARD_PACKETS=1
int32 STATUS_NO_REVERSE_PACKETS=2
int32 STATUS_NO_PAIRS=3
int32 STATUS_TOO_FEW_PACKETS=4
int32 STATUS_NO_MOTION=5
int32 STATUS_TRAJECTORY_GAP=6
int32 STATUS_NO_WINDOW=20
int32 STATUS_UNKNOWN_NEIGHBOUR=21
int32 STATUS_TIMEOUT=22
int32 STATUS_BAD_REQUEST=23
int32 STATUS_NEIGHBOUR_STREAM_STOPPED=24
int32 STATUS_INTERNAL_ERROR=25
int32 STATUS_TOO_MANY_REQUESTS=26  # the requesting participant already holds its share of the engine's pending requests

uint8 ORIGIN_APERTURE_CENTROID=0  # plane-wave fit: the bearing from the mean antenna position
uint8 ORIGIN_START=1              # from the antenna position at the motion window's start
uint8 ORIGIN_END=2                # from the antenna position at the motion window's end

# stamp = the measurement's time: the instant of the antenna position the bearing is measured from
# (window start for ORIGIN_START, window end for ORIGIN_END, the mean packet time for the centroid),
# robot clock; zero for a failure with no window. frame_id = the frame of the robot's trajectory
# (aoa_engine.frame_id, default odom): azimuth and elevation are measured in it.
std_msgs/Header header
uint32 request_id            # 0 = published unasked after a motion window
string requester
string robot                 # the moving robot
string neighbour
uint32 window_id             # motion window of `robot` (pairing-service counter)
builtin_interfaces/Time window_start  # robot clock
builtin_interfaces/Time window_end
builtin_interfaces/Time last_packet_received  # wall clock at pairing-service (latency origin)
int32 status                 # STATUS_*
string status_message        # human-readable reason (empty when OK)
float64 azimuth_rad          # counter-clockwise from +x of header.frame_id, (-pi, pi]
float64 elevation_rad        # above the x-y plane of header.frame_id (pi/2 - polar angle)
float64 profile_variance     # 0 = a delta, ~1 = flat
bool accepted                # variance below the engine's threshold
BearingPeak[] top_peaks
uint32 packets_forward
uint32 packets_reverse
uint32 packets_used
float64 compute_time_ms      # engine time for this bearing (profile + peaks)
geometry_msgs/Point start_position     # antenna position at the motion start (header.frame_id)
geometry_msgs/Point aperture_centroid  # mean antenna displacement over the packets used, from start_position
uint8 origin                 # ORIGIN_*: where the bearing is measured from
geometry_msgs/Point origin_position  # that point (header.frame_id): azimuth, elevation and range start here
float64 range_m              # distance from origin_position to the neighbour; NaN = not resolved
float64 range_sigma_m        # 1-sigma uncertainty of range_m; NaN = not resolved
