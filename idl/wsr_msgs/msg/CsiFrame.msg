# One CSI record (0xBB connector message) as csi-capture received it. Topic /wsr/<robot>/csi.

uint8 SOURCE_NETLINK=0
uint8 SOURCE_DAT_REPLAY=1
uint8 SOURCE_SIMULATED=2
uint8 SOURCE_LOOPBACK_RADIO=3

uint8 FORMAT_STOCK=0          # the CSI tool's 20-byte record header
uint8 FORMAT_WSR_EXTENDED=1   # the WSR driver's 38-byte header (MAC, frame id, host time)

# stamp = the record's host time (robot clock), the instant the frame was received;
# frame_id = the robot's base frame (csi_capture.frame_id, default base_link).
std_msgs/Header header
string robot                 # the capturing robot
uint32 frame_seq             # per-publisher counter, from 0, +1 per frame (gaps = loss)
uint8 source_kind            # SOURCE_*
uint8 format                 # FORMAT_*
string peer_mac              # transmitter of the frame, "00:21:6A:3F:17:5A" (empty for stock records)
uint32 packet_id             # WSR frame id (0 for stock records)
builtin_interfaces/Time host_time  # the record's host time (WSR records), robot clock
int64 host_monotonic_ns      # CLOCK_MONOTONIC at reception (0 for a replay)
uint32 nic_timestamp_us      # NIC 1 MHz clock, low 32 bits
uint16 bfee_count
uint8 nrx
uint8 ntx
uint8 rssi_a_db
uint8 rssi_b_db
uint8 rssi_c_db
int16 noise_dbm              # -127 = not available
uint8 agc_db
uint8 antenna_sel
uint8[3] permutation         # physical antenna (1-based) of reported chain k
uint16 rate_flags
uint8[] payload              # the 0xBB record body exactly as received (header + bit-packed CSI)
