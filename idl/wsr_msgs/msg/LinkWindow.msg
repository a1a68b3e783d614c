# pairing-service -> aoa-engine: one link's paired packets of one motion window, with the poses.
# Topic /wsr/<robot>/link_window (internal to a robot, but an ordinary topic).
# stamp = the window's end (robot clock); frame_id = the trajectory's frame.
std_msgs/Header header
string robot
string neighbour
uint32 window_id
builtin_interfaces/Time window_start  # robot clock
builtin_interfaces/Time window_end
builtin_interfaces/Time last_packet_received  # wall clock
int32 status                 # Bearing.STATUS_OK, STATUS_NO_FORWARD_PACKETS or STATUS_NEIGHBOUR_STREAM_STOPPED
string status_message
uint32 packets_forward
uint32 packets_reverse
uint32 duplicate_forward
uint32 duplicate_reverse
uint32 restarts
float64[] packet_time_s      # per pair: forward record host time, robot clock
float64[] product            # per pair 30 x (re, im) of F[s]*R[s], subcarrier-major
float64[] packet_position_m  # per pair (x, y, z): the antenna position at packet_time_s, interpolated
                             # over the poses below; NaN outside them. Required (3 per pair): the
                             # aoa-engine steers each pair from it and does not interpolate again
float64[] pose_time_s        # the window's trajectory (antenna positions): its motion window and start
float64[] pose_position_m    # 3 per pose
