# A full AOA profile, published on request (BearingRequest.want_profile). Topic /wsr/aoa_profile.
# stamp and frame_id as in the Bearing it belongs to.
std_msgs/Header header
uint32 request_id
string robot
string neighbour
uint32 window_id
uint32 n_azimuth
uint32 n_polar
float64 azimuth_min_rad
float64 azimuth_max_rad
float64 polar_min_rad        # polar angle from +z (elevation = pi/2 - polar)
float64 polar_max_rad
bool inclusive_endpoints     # true: the last bin sits on the max, false: the grid is periodic
float32[] values             # values[k * n_azimuth + i], azimuth fastest, max = 1
