# A real robot: the moving robot ("requester") of a team with Intel 5300 cards and the CSI tool's
# WSR driver. csi-capture reads CSI from the netlink connector and sends the round-robin requests on
# the monitor interface; its neighbours' kernels answer (robot-netlink-neighbour.yaml is one of them).
# docs/robot-setup.md walks through everything this file assumes (kernel, driver, mon0, channel,
# antenna offset, DDS profile, systemd); check a robot against it with
#   wsr doctor --config /etc/wsr/robots/alpha.yaml
# Every value an operator must change is marked `# CHANGE:`. Keys carry their units; relative paths are
# resolved against this file's directory; unknown keys are errors (docs/configuration.md).

robot:
  name: alpha                       # CHANGE: this robot's name (rt/wsr/<name>/...); = WSR_ROBOT in robot.env
  mac: "00:21:6A:00:00:01"          # CHANGE: this card's MAC (ip link show mon0 / the wlan interface)
  neighbours:                       # CHANGE: every robot this one measures bearings to
    - name: bravo
      mac: "00:21:6A:00:00:02"      # CHANGE: bravo's card MAC
      position_m: [4.0, 0.0, 0.3]   # CHANGE: bravo's surveyed position (world frame), for the localizer
    - name: charlie
      mac: "00:21:6A:00:00:03"      # CHANGE: charlie's card MAC
      position_m: [0.0, 4.0, 0.3]   # CHANGE: charlie's surveyed position

dds:
  domain_id: 0                      # CHANGE: the team's domain (WSR_DDS_DOMAIN in robot.env overrides it)
  profiles_file: /usr/share/wsr/dds/robot.xml  # the installed robot profile: shared memory on this robot,
                                    # UDP multicast discovery on the team network (WSR_DDS_PROFILES_FILE overrides)
  participant_profile: wsr_participant
  security_enclave: /etc/wsr/security/alpha  # CHANGE: this robot's DDS Security enclave, copied from
                                    # the team keystore (wsr security add; docs/security.md); "" = open

csi_capture:
  source: netlink                   # the CSI tool's driver, through the netlink connector
  kernel: wsr                       # wsr: the WSR driver replies and stamps MAC/id | stock: stock CSI tool driver
                                    # (connector_log=0x5) with csi-capture's user-space responder
  ack_len: 59                       # CHANGE: this robot's ack_len module parameter (odd, >= 33, unique in the team)
  channel: 108                      # CHANGE: the 5 GHz channel mon0 is set to (= aoa_engine.bearing.channel)
  wait_for_readers: 1               # own pairing-service
  wait_for_readers_timeout_s: 10
  status_period_s: 1.0
  summary_file: /var/log/wsr/summary_alpha.json  # CHANGE: robot name; JSON summary at exit
  netlink:
    group: 26                       # CN_NETLINK_USERS + 0xf of the kernel the driver was built for (26 on 4.15)
    receive_buffer_bytes: 4194304
    only_csi: false                 # keep 0xC1 (roles in the sidecar; required with kernel: stock)
  mon0:
    interface: mon0                 # the monitor interface requests are injected on
  requester:                        # this robot moves and asks
    enabled: true
    slot_period_us: 2700            # one request per slot (~370/s, as the dataset was recorded)
    requests_per_visit: 1
    start_delay_s: 0.3
    stop_after_s: 0                 # 0 = request until stopped
    packet_id_state_file: /var/lib/wsr/packet_id_alpha.state  # CHANGE: robot name; in the unit's StateDirectory
    id_block: 4096
    first_packet_id: 2              # CHANGE: with several requesters on a channel, each its own range (2, 1000000000)
    neighbours:                     # CHANGE: each neighbour's ack_len as request_length
      - {name: bravo, request_length: 57}
      - {name: charlie, request_length: 61}
    token:                          # one requester per channel at a time, over DDS
      enabled: true
      lease_ms: 500
      heartbeat_ms: 50
      turn_s: 2.0
  logger:                           # the .dat log (log_to_file's framing) and its sidecar
    enabled: true
    directory: /var/log/wsr         # the unit's LogsDirectory
    prefix: csi_alpha               # CHANGE: robot name
    rotate_bytes: 1073741824        # a new part every GiB
    rotate_s: 0
    sync_interval_ms: 50
    sidecar: true
    log_all_codes: false

pose_provider:
  source: odometry_topic            # the robot's own odometry (ROS 2 nav_msgs/Odometry over DDS)
  frame_id: odom                    # frame of the published poses (odometry_topic keeps the Odometry's own)
  antenna_offset_m: [0.0, 0.0, 0.25]  # CHANGE: antenna position in the odometry's body frame, m (measure it:
                                    # docs/robot-setup.md "The antenna offset")
  wait_for_readers: 1
  odometry_topic:
    topic: rt/alpha/odom            # CHANGE: DDS name of the odometry topic (ROS /alpha/odom)

pairing_service:
  idle_close_s: 1.0
  settle_s: 0.5                     # live robot: close the window once still this long after moving
  part_interval_s: 0                # s: while moving, send each link's new pairs this often for the engine to sum (0 = off)
  motion_threshold_m: 0.006
  reverse_wait_s: 3.0
  max_speed_m_per_s: 10             # a pose faster than this from the last accepted one is rejected
  max_pose_clock_ahead_s: 5         # poses stamped further ahead of this host's clock are rejected (s)

aoa_engine:
  bearing:
    channel: 108                    # CHANGE: = csi_capture.channel
    method: planar_free_scale       # ground robots; spatial for drones
    threads: 2
  auto_publish: true
  max_pending_per_participant: 32   # requests one DDS participant may have waiting (of max_pending_requests)

localizer:
  neighbour_positions: config       # robot.neighbours[].position_m; pose_topics when the neighbours move too
