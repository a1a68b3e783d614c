# default.yaml — the README demo's team: four ground robots in line of sight in an office-sized room.
# The requester ("rx", the SAR robot) drives a 1 m semicircle; three neighbours stand still 3.6–4 m
# away, at the positions of the published dataset's location L1. `wsr simulate --scenario
# config/scenarios/default.yaml --out DIR` writes the run in the dataset's layout.
# Every key is optional unless marked REQUIRED; the value shown is the default. Units are in the names.

name: default                   # label used in messages and in sim_truth_<run>.json
seed: 1                         # random seed (whole number ≥ 0); `wsr simulate --seed N` overrides
start_epoch_s: 1624839912.0     # requester's host clock (Unix s) at simulation time 0; names the run (UTC)
duration_s: 0                   # simulated time in s; 0 = until the last trajectory ends + tail_s
tail_s: 0.5                     # s simulated after the last trajectory ends (when duration_s is 0)

radio:                          # radio and exchange protocol (defaults in default.yaml)
  channel: 108                  # 5 GHz channel number, centre 5000 + 5·channel MHz (108 → 5.54 GHz), 1..196
  tx_power_dbm: 5.0             # transmit power in dBm (−30..30); sets rssi/agc, not the SNR
  snr_db: 20.0                  # SNR of every record in dB: mean signal power per subcarrier / noise (−20..80)
  request_period_ms: 2.7        # one request every period in ms, neighbours in turn (0.2..1000)
  request_jitter_ms: 0.05       # ± uniform jitter of each request time in ms (≤ 0.45·period)
  airtime_us: 70.0              # µs from the start of a frame to its CSI at the receiver
  turnaround_us: 100.0          # µs the responder's kernel takes to reply, mean
  turnaround_jitter_us: 50.0    # ± uniform spread of the turnaround in µs (≤ turnaround_us)
  loss_probability: 0.02        # probability that each frame (request or reply) is lost, 0..0.99
  phase_slope_std_ns: 25.0      # std of each record's packet-detection delay in ns (linear phase slope), 0..200
  receive_chains: 3             # Nrx in the records, 1..3 (the dataset: 3)
  signal_chains: 1              # chains that carry signal, 1..receive_chains (the dataset: only chain A)
  iq_rms_target: 40.0           # AGC: RMS int8 amplitude of the signal chains (1..90)
  rssi_target_db: 39            # AGC keeps rssi_a near this many dB; agc follows so TotalRss = received power
  noise_chain_rssi_db: 11       # rssi of chains without signal in dB (1..60)
  log_overheard: false          # true: neighbours also log frames not meant for them (the HEAD driver)
  torn_tail: true               # every .dat is cut at a 4 KiB boundary inside a record, like the dataset
  first_packet_id: 2            # first request's packet id (≥ 2; 1 was the old driver's sentinel)
  token_turn_s: 2.0             # several requesters: hold the channel at most this long in s while another waits
  token_handover_ms: 2.0        # several requesters: air left idle in ms when the token passes (0..1000)
  motion_margin_s: 0.5          # request_when moving: ask from this long before a drive to this long after, s

room:                           # rectangular room whose walls reflect (image sources)
  enabled: true                 # false = free space (direct path only, walls below still attenuate)
  x_min_m: -5.0                 # room extent in m (world = motion-capture frame)
  x_max_m: 5.0                  # room extent in m
  y_min_m: -4.5                 # room extent in m
  y_max_m: 4.5                  # room extent in m
  floor_z_m: 0.0                # floor height in m
  ceiling_z_m: 3.0              # ceiling height in m (> floor_z_m)
  floor_and_ceiling_reflect: true   # include floor/ceiling images
  wall_reflection_coefficient: 0.3  # field amplitude kept per side-wall reflection, 0..1
  floor_reflection_coefficient: 0.3 # field amplitude kept per floor/ceiling reflection, 0..1
  reflection_order: 1           # highest number of reflections per path, 0..4

walls: []                       # obstacles (see nlos_office.yaml): {from_m: [x, y], to_m: [x, y], attenuation_db}

robots:                         # REQUIRED: one requester and at least one neighbour, or several requesters
                                # (wsr simulate writes one run per requester, see team4_all_ask.yaml;
                                # wsr demo runs them all live; docs/simulation.md)
  - name: rx                    # REQUIRED; the requester's log is csi_rx_<run>.dat whatever its name
    role: requester             # REQUIRED: requester (the moving SAR robot) | neighbour
    mac: "00:21:6A:53:89:D2"    # REQUIRED: six hex bytes, unique in the team
    clock_offset_s: 0.0         # host clock − simulation clock in s
    clock_drift_ppm: 0.0        # host clock rate error in ppm
    request_when: always        # requesters: always (the whole run) | moving (around each drive)
    trajectory:                 # REQUIRED
      start_m: [0.05, -0.48, 0.20]   # REQUIRED: antenna position at t = 0 in m
      start_heading_deg: 0.0    # heading at t = 0, deg CCW from +x
      speed_mps: 0.13           # driving speed along the path in m/s
      segments:                 # driven in order; none = stationary
        - {type: wait, duration_s: 1.5}                # stand still, s
        - {type: arc, radius_m: 0.32, sweep_deg: 180}  # circle arc, + = left turn (1.005 m of arc)
        - {type: wait, duration_s: 0.5}
  - name: tx2                   # neighbours are named tx<N>: their logs are csi_tx<N>_<run>.dat
    role: neighbour             # requester | neighbour
    mac: "00:21:6A:3F:17:5A"    # six hex bytes, unique in the team
    clock_offset_s: -38.4       # unsynchronised, like the dataset (pairing is by packet id)
    trajectory: {start_m: [-2.42, 2.65, 0.72]}  # static antenna position [x, y, z], m
  - name: tx3                   # neighbours are tx<N> (log file names)
    role: neighbour             # requester | neighbour
    mac: "00:21:6A:30:D2:3C"    # six hex bytes, unique in the team
    clock_offset_s: -56.3       # host clock − simulation clock, s
    trajectory: {start_m: [2.53, -2.65, 0.85]}  # static antenna position [x, y, z], m
  - name: tx4                   # neighbours are tx<N> (log file names)
    role: neighbour             # requester | neighbour
    mac: "00:21:6A:B2:6E:FA"    # six hex bytes, unique in the team
    clock_offset_s: -0.0004     # host clock − simulation clock, s
    trajectory: {start_m: [-3.73, -1.49, 0.35]}  # static antenna position [x, y, z], m

sensors:                        # pose sensors of the requester, written as the dataset's three CSVs
  mocap:                        # rx_trajectory_<run>_.csv: t, 0, x, y, z (world frame, ground truth)
    enabled: true               # write this sensor's CSV
    rate_hz: 44.0               # samples per second
    period_jitter_ratio: 0.05   # each interval is period·(1 ± U(ratio)), 0..0.5
    noise_std_m: 0.0003         # white position noise in m
    drift_std_m_per_sqrt_m: 0.0 # random-walk position error in m per √m travelled
    yaw_drift_std_deg_per_sqrt_m: 0.0  # random-walk heading error in deg per √m travelled
    scale_error_ratio: 0.0      # reported displacement = (1 + ratio)·true, −0.5..0.5
    antenna_offset_m: [0.0, 0.0, 0.0]  # antenna − sensor in m (dataset.json antenna_position_offset)
    start_delay_s: 0.0          # s after simulation start of the first sample
  t265:                         # t265_rx_trajectory_<run>_.csv (15 columns; own frame, axes = world's)
    rate_hz: 100.0              # samples per second
    noise_std_m: 0.001          # white position noise, m
    drift_std_m_per_sqrt_m: 0.005  # random-walk position error, m per √m travelled
    yaw_drift_std_deg_per_sqrt_m: 0.5  # random-walk heading error, deg per √m travelled
    scale_error_ratio: 0.0      # reported displacement = (1 + ratio)·true
    antenna_offset_m: [0.0, 0.0, 0.06]  # antenna − sensor, m
    frame_origin_m: [0.0, 0.0, 0.0]    # where this frame puts the start pose, m
  odom:                         # odom_rx_trajectory_<run>_.csv (15 columns, z = 0; wheel odometry)
    rate_hz: 13.0               # samples per second
    noise_std_m: 0.0005         # white position noise, m
    drift_std_m_per_sqrt_m: 0.01  # random-walk position error, m per √m travelled
    yaw_drift_std_deg_per_sqrt_m: 1.0  # random-walk heading error, deg per √m travelled
    scale_error_ratio: 0.02     # reported displacement = (1 + ratio)·true
    antenna_offset_m: [-0.15, -0.07, 0.06]  # antenna − sensor, m
    frame_origin_m: [-0.9, -6.6, 0.0]  # where this frame puts the start pose, m

output:                         # where the run goes in the dataset layout
  set: LOS_Set_Sim              # Dataset/2D-Displacement_raw_data/<set>/ ("NLOS" in the name marks NLOS)
  location: sim_default_L1      # .../<set>/<location>/ (several requesters: <location>_<requester>/ each)
  run: ""                       # run stamp YYYY-MM-DD_HHMMSS; "" = from start_epoch_s (UTC)
  true_rx_position: 1           # groundtruth_positions.json true_rx_position (location number; + k for the k-th requester)
