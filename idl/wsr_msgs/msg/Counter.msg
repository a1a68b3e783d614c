# A named service counter (ServiceStatus.counters).
string name
uint64 value
