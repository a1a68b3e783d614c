# Time of an event: seconds and nanoseconds since the epoch of its clock.
int32 sec
uint32 nanosec
