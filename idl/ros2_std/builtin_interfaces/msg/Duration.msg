# A signed duration: sec + nanosec (nanosec in [0, 1e9)).
int32 sec
uint32 nanosec
