# A real robot: a static neighbour (responder) of the team in robot-netlink.yaml. Its WSR driver answers
# alpha's requests in the kernel (module parameter ack_len); csi-capture only reads and logs the CSI of
# those requests (the reverse frames alpha's pairing needs) and publishes them. docs/robot-setup.md has
# the whole setup; check it with
#   wsr doctor --config /etc/wsr/robots/bravo.yaml
# Every value an operator must change is marked `# CHANGE:`. See robot-netlink.yaml for the keys.

robot:
  name: bravo                       # CHANGE: this robot's name; = WSR_ROBOT in robot.env
  mac: "00:21:6A:00:00:02"          # CHANGE: this card's MAC
  neighbours:
    - name: alpha                   # the moving robot: no fixed position
      mac: "00:21:6A:00:00:01"      # CHANGE: alpha's card MAC
    - name: charlie
      mac: "00:21:6A:00:00:03"      # CHANGE
      position_m: [0.0, 4.0, 0.3]   # CHANGE

dds:
  domain_id: 0                      # CHANGE: the team's domain
  profiles_file: /usr/share/wsr/dds/robot.xml
  security_enclave: /etc/wsr/security/bravo  # CHANGE: this robot's enclave (docs/security.md); "" = open

csi_capture:
  source: netlink
  kernel: wsr                       # the kernel replies; with kernel: stock add a responder: section
                                    # (user-space replies, connector_log=0x5)
  ack_len: 57                       # CHANGE: = the ack_len module parameter of this robot's driver
  channel: 108                      # CHANGE: the team's channel
  wait_for_readers: 2               # own pairing-service and alpha's
  netlink:
    group: 26
  mon0:
    interface: mon0
  logger:                           # no requester: it only answers (in the kernel) and logs
    enabled: true
    directory: /var/log/wsr
    prefix: csi_bravo               # CHANGE: robot name

pose_provider:
  source: static
  static:
    position_m: [4.0, 0.0, 0.3]     # CHANGE: this robot's surveyed position (world frame)
    rate_hz: 2.0

pairing_service:
  idle_close_s: 1.0

aoa_engine:
  bearing:
    channel: 108                    # CHANGE: = csi_capture.channel
  auto_publish: false

localizer:
  neighbour_positions: config
