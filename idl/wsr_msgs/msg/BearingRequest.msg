# Ask robot `robot` for its bearing to `neighbour` (empty = every neighbour). Topic /wsr/bearing_request.
# The aoa-engine answers every request addressed to its robot on /wsr/bearing, success or failure.

uint8 MODE_LATEST=0          # the latest complete motion window
uint8 MODE_NEXT_MOTION=1     # the next motion window completed after header.stamp
uint8 MODE_TIME_WINDOW=2     # the window overlapping [window_start, window_end]

# stamp = wall clock when sent: required (a zero stamp is answered with STATUS_BAD_REQUEST); the
# request's deadline is stamp + timeout_s.
std_msgs/Header header
uint32 request_id            # unique per requester
string requester             # who asks (a robot name, "wsr-cli-<pid>", a base station ...)
string robot                 # the moving robot that measures
string neighbour             # neighbour robot name, or "" for all neighbours
uint8 mode                   # MODE_*
builtin_interfaces/Time window_start  # MODE_TIME_WINDOW only, robot clock
builtin_interfaces/Time window_end
bool want_profile            # also publish the AOA profile on /wsr/aoa_profile
float64 timeout_s            # give up (STATUS_TIMEOUT) this long after header.stamp; 0 = the engine's default
