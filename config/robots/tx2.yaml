# wsr services of a static neighbour of the development dataset (tx2 of run 2021-06-27_202550):
# it replays its own CSI log (the moving robot's requests = reverse frames for rx) and publishes its
# known position. See rx.yaml for every key.

robot:
  name: tx2
  mac: "00:21:6A:3F:17:5A"
  neighbours:
    - name: rx                      # the moving robot: no fixed position
      mac: "00:21:6A:53:89:D2"
    - name: tx3
      mac: "00:21:6A:30:D2:3C"
      position_m: [2.53, -2.65, 0.85]
    - name: tx4
      mac: "00:21:6A:B2:6E:FA"
      position_m: [-3.73, -1.49, 0.35]

dds:
  domain_id: 0

csi_capture:
  source: dat_replay
  wait_for_readers: 4
  dat_replay:
    file: ../../tests/data/wsr-dataset-fixture/Dataset/2D-Displacement_raw_data/LOS_Set_A/0627_2D-multi-link_A_L1/csi_tx2_2021-06-27_202550.dat
    speed_factor: 1.0
    reference_time_s: 0             # its own first record (its clock is ~38 s off rx's)

pose_provider:
  source: static
  static:
    position_m: [-2.42, 2.65, 0.72]  # surveyed position (world frame)
    rate_hz: 2.0

pairing_service:
  idle_close_s: 1.0                 # a static robot never closes a motion window: it never moves

aoa_engine:
  bearing:
    channel: 108
  auto_publish: false

localizer:
  neighbour_positions: config
