# nlos_office.yaml — the default team in an office with two interior walls: tx2 is behind a
# concrete wall (12 dB), tx3 behind a plasterboard partition (8 dB), tx4 stays in line of sight.
# The room reflects more (amplitude 0.5, up to second order), so the blocked direct paths compete
# with wall reflections — the NLOS case of the published dataset. Keys not set here take the values
# documented in default.yaml (same schema; units in the key names).

name: nlos_office               # label used in messages and in sim_truth_<run>.json
seed: 2                         # random seed (whole number ≥ 0)
start_epoch_s: 1624910049.0     # requester's host clock (Unix s) at t = 0; names the run (UTC)

radio:                          # radio and exchange protocol (defaults in default.yaml)
  channel: 108                  # 5 GHz channel number (108 → 5.54 GHz)
  snr_db: 20.0                  # SNR of every record in dB
  loss_probability: 0.02        # probability that each frame is lost

room:                           # reflecting rectangular room (image sources)
  x_min_m: -5.0                 # office extent in m
  x_max_m: 5.0                  # room extent in m
  y_min_m: -4.5                 # room extent in m
  y_max_m: 4.5                  # room extent in m
  ceiling_z_m: 2.8              # ceiling height in m
  wall_reflection_coefficient: 0.5   # field amplitude kept per side-wall reflection
  floor_reflection_coefficient: 0.4  # field amplitude kept per floor/ceiling reflection
  reflection_order: 2           # up to two reflections per path

walls:                          # vertical obstacles over a segment of the floor plan, full height
  - from_m: [-1.5, 0.8]         # segment end points [x, y] in m
    to_m: [-1.5, 4.5]           # segment end point [x, y], m
    attenuation_db: 12.0        # loss of every path crossing it, dB (concrete)
  - from_m: [1.2, -4.5]         # segment end point [x, y], m
    to_m: [1.2, -1.0]           # segment end point [x, y], m
    attenuation_db: 8.0         # plasterboard partition

robots:                         # REQUIRED: one requester, one or more neighbours
  - name: rx                    # the requester (SAR robot); its log is csi_rx_<run>.dat
    role: requester             # requester | neighbour
    mac: "00:21:6A:53:89:D2"    # six hex bytes, unique in the team
    trajectory:                 # motion of the antenna
      start_m: [0.05, -0.48, 0.20]   # antenna position at t = 0, m
      start_heading_deg: 0.0    # deg CCW from +x
      speed_mps: 0.13           # m/s along the path
      segments:                 # driven in order
        - {type: wait, duration_s: 1.5}
        - {type: arc, radius_m: 0.32, sweep_deg: 180}
        - {type: wait, duration_s: 0.5}
  - name: tx2                   # behind the concrete wall
    role: neighbour             # requester | neighbour
    mac: "00:21:6A:3F:17:5A"    # six hex bytes, unique in the team
    clock_offset_s: -38.4       # host clock − simulation clock, s
    trajectory: {start_m: [-3.0, 2.8, 0.72]}  # static antenna position [x, y, z], m
  - name: tx3                   # behind the partition
    role: neighbour             # requester | neighbour
    mac: "00:21:6A:30:D2:3C"    # six hex bytes, unique in the team
    clock_offset_s: -56.3       # host clock − simulation clock, s
    trajectory: {start_m: [3.0, -2.8, 0.85]}  # static antenna position [x, y, z], m
  - name: tx4                   # line of sight
    role: neighbour             # requester | neighbour
    mac: "00:21:6A:B2:6E:FA"    # six hex bytes, unique in the team
    clock_offset_s: -0.0004     # host clock − simulation clock, s
    trajectory: {start_m: [-3.73, -1.49, 0.35]}  # static antenna position [x, y, z], m

output:                         # where the run goes in the dataset layout
  set: NLOS_Set_Sim             # "NLOS" in the set name marks the runs as NLOS for wsr eval
  location: sim_nlos_office_L1  # Dataset/.../<set>/<location>/
  true_rx_position: 1           # groundtruth_positions.json true_rx_position
