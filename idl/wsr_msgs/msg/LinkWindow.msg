# pairing-service -> aoa-engine: one link's paired packets of one motion window, with the poses.
# Topic /wsr/<robot>/link_window (internal to a robot, but an ordinary topic).
# stamp = the window's end (robot clock); frame_id = the trajectory's frame.
# While a window is open its pairs can also come in parts, so that the engine sums the profile as they
# arrive (KIND_PART 0, 1, ...). The window itself is always one KIND_COMPLETE message at its close, with
# every pair: the engine checks what it summed against it and adds what it missed, so a lost part, an
# engine started mid-window or a pairing that changed at the close costs time, never a wrong bearing.
# After parts, a KIND_CLOSE comes first: the window without the pairs its parts carried. An engine that
# has every part joins them (sorted by packet_time_s, which are then distinct) and answers at once; the
# KIND_COMPLETE that follows is then a copy it skips. A reader that only wants whole windows skips
# KIND_PART and KIND_CLOSE.
uint8 KIND_COMPLETE=0        # the whole window: every pair, the whole trajectory, the counts and status
uint8 KIND_PART=1            # an open window: the pairs made since the previous part, and the poses since it;
                             # window_start = the window's first pose, window_end = its latest; status 0
uint8 KIND_CLOSE=2           # the closed window after parts 0 ... part_index - 1: as KIND_COMPLETE, but only
                             # the pairs that none of those parts had
std_msgs/Header header
uint8 kind                   # KIND_*
uint32 part_index            # KIND_PART: 0, 1, ... per (neighbour, window_id); else: the parts sent before it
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
                             # over the window's poses; NaN outside them (a part holds positioned pairs
                             # only). Required (3 per pair): the aoa-engine steers each pair from it and
                             # does not interpolate again
float64[] pose_time_s        # the window's trajectory (antenna positions): its motion window and start
float64[] pose_position_m    # 3 per pose
