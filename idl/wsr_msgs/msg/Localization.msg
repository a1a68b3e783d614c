# localizer's result with its diagnostics. Topic /wsr/localization.
# stamp = the measurement's time (the stamp of the bearings used: the instant of their origin);
# frame_id = the frame of the neighbours' known positions (localizer.frame_id, default map).
std_msgs/Header header
string robot
uint32 window_id
bool ok
string status_message
float64 x_m
float64 y_m
float64[4] covariance_m2     # row-major 2x2
int32 rays_used
float64 rms_residual_m
string[] neighbours_used
