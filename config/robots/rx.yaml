# wsr services of one robot: the moving ("SAR") robot of the WSR development dataset, run
# 0627_2D-multi-link_A_L1 / 2021-06-27_202550, replayed from its logs in the repository's fixture
# (tests/data/wsr-dataset-fixture). Every service reads the
# `robot:` and `dds:` sections and its own section; keys carry their units; relative paths are
# resolved against this file's directory; unknown keys are errors (docs/configuration.md lists every
# key). Start a service with
#   wsr-<service> --config config/robots/rx.yaml [--domain N] [--profiles deploy/dds/loopback.xml]
# (`wsr demo` writes configs like this one for a whole team by itself.)

robot:
  name: rx                          # robot name: topics are rt/wsr/<name>/...; [A-Za-z][A-Za-z0-9_]*
  mac: "00:21:6A:53:89:D2"          # this robot's WiFi MAC (transmitter address in the neighbours' CSI)
  neighbours:                       # every robot this one measures bearings to
    - name: tx2
      mac: "00:21:6A:3F:17:5A"
      position_m: [-2.42, 2.65, 0.72]   # known position (world frame), used by the localizer; optional
    - name: tx3
      mac: "00:21:6A:30:D2:3C"
      position_m: [2.53, -2.65, 0.85]
    - name: tx4
      mac: "00:21:6A:B2:6E:FA"
      position_m: [-3.73, -1.49, 0.35]

dds:
  domain_id: 0                      # 0..101 (higher ids overflow the RTPS port formula); default 0
  profiles_file: ""                 # Fast DDS XML (deploy/dds/robot.xml on robots); "" = built-in
                                    # loopback-only participant (127.0.0.1, unicast discovery)
  participant_profile: wsr_participant   # participant profile name in profiles_file
  max_initial_peers_range: 32       # built-in participant: participants per host to announce to
  security_enclave: ""               # DDS Security enclave directory (wsr security add, docs/security.md);
                                    # "" = an open participant (anyone on the network may read and write)

csi_capture:
  source: dat_replay                # dat_replay | netlink (Intel 5300 + CSI tool driver) | simulated | loopback_radio
  wait_for_readers: 4               # start once this many readers matched (own + 3 neighbours' pairing)
  wait_for_readers_timeout_s: 10    # then start anyway
  exit_at_end: false                # stay up (state FINISHED) after a finite source is done
  status_period_s: 1.0              # heartbeat period on rt/wsr/status
  frame_id: base_link               # header.frame_id of the CSI frames (the robot's body, REP-105)
  dat_replay:
    file: ../../tests/data/wsr-dataset-fixture/Dataset/2D-Displacement_raw_data/LOS_Set_A/0627_2D-multi-link_A_L1/csi_rx_2021-06-27_202550.dat
    speed_factor: 1.0               # 1 = recorded pace, 2 = twice as fast, 0 = as fast as possible
    reference_time_s: 1624839912.66065  # recorded time shown at the start instant (0 = first record):
                                    # the trajectory's first time, so CSI and poses stay aligned
    start_at_unix_ms: 0             # wall-clock start instant in ms since 1970 (0 = now)
    max_gap_s: 2.0                  # recorded gaps longer than this (clock steps) are shortened
    loop: false                     # start over at the end
  netlink:                          # only for source: netlink
    group: 26                       # connector group, CN_NETLINK_USERS + 0xf of the driver's kernel
    receive_buffer_bytes: 4194304   # socket receive buffer
    only_csi: false                 # drop non-0xBB messages (0xC1 is needed in stock mode)
  simulated:                        # only for source: simulated (the simulator live, no radio)
    scenario_file: ../scenarios/default.yaml  # relative to this file
    robot: rx                       # scenario robot whose log this process delivers (default: robot.name)
    speed_factor: 1.0               # simulated s per wall-clock s (0 = as fast as possible)
    start_at_unix_ms: 0             # wall-clock instant of simulation time 0, ms since 1970 (0 = now);
                                    # give every process of the team the same value

pose_provider:
  source: trajectory_file           # trajectory_file | odometry_topic | static | simulated
  frame_id: odom                    # frame of the published poses (odometry_topic keeps the Odometry's own)
  antenna_offset_m: [0.0, 0.0, 0.06]  # antenna position in the pose source's body frame (T265: 6 cm up)
  wait_for_readers: 1               # own pairing-service
  wait_for_readers_timeout_s: 10
  status_period_s: 1.0
  trajectory_file:
    file: ../../tests/data/wsr-dataset-fixture/Dataset/2D-Displacement_raw_data/LOS_Set_A/0627_2D-multi-link_A_L1/t265_rx_trajectory_2021-06-27_202550_.csv
    format: t265                    # mocap | t265 | odom | generic
    speed_factor: 1.0               # as csi_capture.dat_replay.speed_factor
    reference_time_s: 1624839912.66065  # same instant as the CSI replay's
    start_at_unix_ms: 0
  odometry_topic:                   # only for source: odometry_topic
    topic: rt/rx/odom               # DDS name of a nav_msgs/Odometry topic (ROS /rx/odom)
  simulated:                        # only for source: simulated (same scenario and start as csi_capture's)
    scenario_file: ../scenarios/default.yaml
    robot: rx                       # default: robot.name
    sensor: t265                    # the requester's pose sensor to publish: mocap | t265 | odom
                                    # (antenna_offset_m absent: the scenario's offset for that sensor)
    truth_rate_hz: 5.0              # robots without pose sensors publish their true position this often
    speed_factor: 1.0
    start_at_unix_ms: 0
  static:                           # only for source: static
    position_m: [0.0, 0.0, 0.0]
    rate_hz: 5.0

pairing_service:
  idle_close_s: 1.0                 # close the motion window when own CSI and poses were silent this long
  settle_s: 0.0                     # live robots: close once still for this long after moving (0 = off)
  motion_threshold_m: 0.006         # moved / still: per-axis displacement threshold
  pre_motion_keep_s: 1.0            # live (settle) mode: still data kept before the motion starts
  reverse_wait_s: 3.0               # after closing, wait at most this long for neighbours' frames
  stale_neighbour_s: 2.0            # a neighbour silent this long at close is reported as stopped
  max_frames_per_stream: 50000      # bounded memory: frames kept per CSI stream (oldest dropped)
  max_poses: 100000                 # poses kept per window
  part_interval_s: 0                # s: while moving, send each link's new pairs this often for the engine to sum (0 = off)
  max_pose_clock_ahead_s: 5         # reject poses stamped further ahead of this host's clock (s)
  max_speed_m_per_s: 10             # reject a pose further from the last accepted one than this speed allows
  pose_jitter_m: 0.05               # tracking noise allowed on top of that (m)
  max_csi_clock_ahead_s: 60         # reject CSI records stamped further ahead (neighbours' clocks differ)
  status_period_s: 1.0

aoa_engine:
  bearing:                          # the bearing settings: keys, units, defaults and ranges in docs/configuration.md
    compat: false                   # reproduce the published toolbox (its rules and settings)
    channel: 108                    # 5 GHz channel (5.54 GHz): the steering frequency
    method: planar_free_scale       # planar_free_scale | planar | spatial (drones)
    subcarriers: all_slope_removed  # centre | all_slope_removed | all_true_frequency
    azimuth_bins: 360               # azimuth bins over [-180, 180)
    polar_bins: 180                 # polar bins over [0, 180)
    planar_polar_min_deg: 50        # planar_free_scale polar window (the core's default: 65..115)
    planar_polar_max_deg: 130
    variance_threshold: 0.9         # profile variance >= this: rejected (outlier)
    profile_tolerance: 0.01         # eigen-channel profile within this fraction of its max (0 = every subcarrier)
    variance_domain: azimuth        # azimuth | full | sphere: where the variance is measured
    min_packets: 50                 # fewer usable pairs: TOO_FEW_PACKETS
    max_packets: 0                  # 0 = all; else this many, evenly spread
    motion_threshold_m: 0.006       # moving once this far (per axis) from the start position
    peaks:
      max_count: 5                  # top-N peaks reported
      min_relative_magnitude: 0.4   # a peak must reach this fraction of the maximum
      min_separation_deg: 4         # closer peaks are one
    threads: 2                      # profile worker threads
  auto_publish: true                # also publish a bearing per link after every window (request_id 0)
  default_timeout_s: 30             # deadline of requests that give timeout_s 0
  max_clock_ahead_s: 60             # refuse requests (and link windows) stamped further ahead of our clock (s)
  max_pending_requests: 256         # requests waiting for a window, in all
  max_pending_per_participant: 32   # of those, per requesting DDS participant (TOO_MANY_REQUESTS beyond)
  windows_per_neighbour: 4          # windows kept per link for LATEST / time-window requests
  max_streaming_links: 4            # links whose profile is summed while their window is open (~4.5 MB each); 0 = off
  max_open_window_pairs: 50000      # an open window summed beyond this many pairs is computed at its close instead
  max_open_window_poses: 100000     # the same for its poses
  frame_id: odom                    # frame of the bearings when the poses name none (they do: it is kept)
  status_period_s: 1.0

localizer:
  neighbour_positions: config       # config (robot.neighbours[].position_m) | pose_topics
  variance_threshold: 0.9           # bearings at or above are not used
  azimuth_offset_deg: 0.0           # rotation from the trajectory frame to the world frame
  min_rays: 2                       # rays needed for a position
  min_angle_spread_deg: 5           # reject nearly parallel ray sets
  max_behind_m: 0.0
  windows_kept: 8
  frame_id: map                     # frame of the neighbours' positions and of the published position
  status_period_s: 1.0
