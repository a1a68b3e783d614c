# Loopback-radio team, robot B: a responder (static neighbour) of four csi-capture processes
# on one machine. The "air" is UDP on 127.0.0.1 (csi_capture.loopback_radio); each neighbour's kernel
# responder is emulated, so the whole round-robin exchange runs without a radio. Start all four with
# the same t0 (csi_capture.loopback_radio.t0_unix_ms: a wall-clock instant a few seconds ahead, the same
# in all four; tests/integration/capture/service_protocol_test.cpp writes it), e.g.
#   t0=$(( $(date +%s%3N) + 3000 ))
#   for r in a b c d; do
#     sed "s/t0_unix_ms: 0 /t0_unix_ms: $t0 /" config/robots/loopback-$r.yaml > /tmp/loopback-$r.yaml
#     build/services/csi-capture/wsr-csi-capture --config /tmp/loopback-$r.yaml &
#   done   # logs in /tmp/wsr-loopback; stop with kill -TERM (summary_file and a clean .dat end)
# Keys carry their units; relative paths are resolved against this file's directory.
# docs/capture.md "Configuration" lists every key.

robot:
  name: B                           # topics rt/wsr/B/...
  mac: "00:16:ea:00:00:0b"          # must equal this robot's mac on the air (below)
  neighbours:                       # the requester it answers
    - name: A
      mac: "00:16:ea:00:00:0a"
      position_m: [0.0, 0.0, 0.3]

dds:
  domain_id: 0                      # 0..101; give every test run its own
  profiles_file: ""                 # "" = built-in loopback-only participant; or deploy/dds/loopback.xml

csi_capture:
  source: loopback_radio            # dat_replay | netlink | simulated | loopback_radio
  kernel: wsr                       # wsr: the kernel replies and stamps MAC/id | stock: 0xC1 pairing + user-space responder
  ack_len: 57                       # my ack_len (odd, >= 33, unique on the channel); default: my entry on the air
  channel: 108                      # 5 GHz channel: the token's channel and the air's carrier
  wait_for_readers: 0               # start once this many CSI readers matched (0 = at once)
  wait_for_readers_timeout_s: 10
  status_period_s: 1.0
  summary_file: ""                  # JSON summary at exit (counts, latencies, token); "" = none
  loopback_radio:
    t0_unix_ms: 0                   # shared scenario time 0, ms since 1970, the same in every process; 0 = now
    channel_model: plane            # plane: plane-wave LOS (exact bearing truth) | sim: the simulator's channel
    room: true                      # sim model: image-source reflections of the default room
    strict_kernel: false            # emulated kernel also requires addr1 == magic (the real one does not)
    loss_probability: 0.0           # per frame and receiver
    duplicate_probability: 0.0
    latency_us: 20                  # air + driver delay
    jitter_us: 0                    # ± uniform on the latency (<= latency_us)
    turnaround_us: 100              # emulated kernel reply delay
    turnaround_jitter_us: 50        # ± uniform (<= turnaround_us)
    foreign_rate_hz: 0              # foreign frames of a neighbour's length per second
    seed: 2                         # random seed of loss/jitter/noise (give each robot its own)
    snr_db: 30                      # CSI SNR per subcarrier
    receive_chains: 3               # Nrx (chain A carries the signal)
    robots:                         # everyone on the air, this robot included
      - name: A
        mac: "00:16:ea:00:00:0a"
        ack_len: 59
        port: 40100                 # UDP port on 127.0.0.1
        start_m: [0.0, 0.0, 0.3]    # antenna start position
        heading_deg: 0              # initial direction of motion (CCW from +x)
        wait_s: 0.5                 # stand still this long after t0
        radius_m: 0.5               # then drive an arc of this radius ...
        sweep_deg: 180              # ... sweeping this angle (+ = CCW)
        speed_mps: 0.2
        nic_clock_offset_us: 0      # NIC timestamp_low offset
      - name: B
        mac: "00:16:ea:00:00:0b"
        ack_len: 57
        port: 40101
        start_m: [4.0, 1.0, 0.3]
        nic_clock_offset_us: 1000000
      - name: C
        mac: "00:16:ea:00:00:0c"
        ack_len: 61
        port: 40102
        start_m: [-1.0, 3.5, 0.3]
        nic_clock_offset_us: 2000000
      - name: D
        mac: "00:16:ea:00:00:0d"
        ack_len: 63
        port: 40103
        start_m: [-3.0, -2.5, 0.3]
        nic_clock_offset_us: 3000000
  # no requester section: this robot only answers (its emulated WSR kernel replies)
  logger:                           # the .dat log (exactly log_to_file's framing) and its sidecar
    enabled: true
    directory: /tmp/wsr-loopback    # created when missing; relative paths: against this file
    prefix: csi_B                   # csi_B.dat (csi_B-0000.dat ... when rotating), csi_B.jsonl
    rotate_bytes: 0                 # start a new part beyond this size (0 = never)
    rotate_s: 0                     # or after this long (0 = never)
    sync_interval_ms: 50            # fdatasync at most this often (every record is written at once)
    sidecar: true                   # JSON lines: role, frame length, monotonic time, overruns, requests sent
    log_all_codes: false            # also log 0xC1 frames
