# team7.yaml — seven robots in the default team's 10 m × 9 m office: the default requester (the same 1 m
# semicircle), the default team's three neighbours (the dataset's location L1) and three more, two of them
# behind a 10 dB wall on the east side (x = 3.5 m, y 0.5..4.5 m). The requester shares the channel with six
# neighbours in turn, so each link gets ≈ 1/6 of the requests (≈ 440 pairs over the motion instead of ≈ 880
# with three neighbours). Run it live: `wsr demo --scenario config/scenarios/team7.yaml`. Keys not set here
# take the values documented in default.yaml (same schema; units in the key names).

name: team7                     # label used in messages and in sim_truth_<run>.json
seed: 7                         # random seed (whole number ≥ 0)
start_epoch_s: 1625100000.0     # requester's host clock (Unix s) at t = 0; names the run (UTC)

radio:                          # radio and exchange protocol (defaults in default.yaml)
  channel: 108                  # 5 GHz channel number (108 → 5.54 GHz)
  snr_db: 20.0                  # SNR of every record in dB
  loss_probability: 0.02        # probability that each frame is lost

room:                           # reflecting rectangular room (image sources): the default team's
  x_min_m: -5.0                 # room extent in m
  x_max_m: 5.0                  # room extent in m
  y_min_m: -4.5                 # room extent in m
  y_max_m: 4.5                  # room extent in m
  ceiling_z_m: 3.0              # ceiling height in m
  wall_reflection_coefficient: 0.3   # field amplitude kept per side-wall reflection
  floor_reflection_coefficient: 0.3  # field amplitude kept per floor/ceiling reflection
  reflection_order: 1           # up to one reflection per path

walls:                          # vertical obstacles over a segment of the floor plan, full height
  - from_m: [3.5, 0.5]          # segment end point [x, y] in m: a brick wall on the east side
    to_m: [3.5, 4.5]            # segment end point [x, y], m
    attenuation_db: 10.0        # loss of every path crossing it, dB

robots:                         # REQUIRED: one requester, one or more neighbours
  - name: rx                    # the requester (SAR robot); its log is csi_rx_<run>.dat
    role: requester             # requester | neighbour
    mac: "00:21:6A:53:89:D2"    # six hex bytes, unique in the team
    trajectory:                 # motion of the antenna (the default team's)
      start_m: [0.05, -0.48, 0.20]   # antenna position at t = 0, m
      start_heading_deg: 0.0    # deg CCW from +x
      speed_mps: 0.13           # m/s along the path
      segments:                 # driven in order
        - {type: wait, duration_s: 1.5}
        - {type: arc, radius_m: 0.32, sweep_deg: 180}
        - {type: wait, duration_s: 0.5}
  - name: tx2                   # LOS, the default team's tx2, 4.0 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "00:21:6A:3F:17:5A"    # six hex bytes, unique in the team
    clock_offset_s: -38.4           # host clock − simulation clock, s
    trajectory: {start_m: [-2.42, 2.65, 0.72]}  # static antenna position [x, y, z], m
  - name: tx3                   # LOS, the default team's tx3, 3.3 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "00:21:6A:30:D2:3C"    # six hex bytes, unique in the team
    clock_offset_s: -56.3           # host clock − simulation clock, s
    trajectory: {start_m: [2.53, -2.65, 0.85]}  # static antenna position [x, y, z], m
  - name: tx4                   # LOS, the default team's tx4, 3.9 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "00:21:6A:B2:6E:FA"    # six hex bytes, unique in the team
    clock_offset_s: -0.0004         # host clock − simulation clock, s
    trajectory: {start_m: [-3.73, -1.49, 0.35]}  # static antenna position [x, y, z], m
  - name: tx5                   # LOS, 3.5 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "02:57:53:52:07:05"    # six hex bytes, unique in the team
    clock_offset_s: 12.9            # host clock − simulation clock, s
    trajectory: {start_m: [-0.9, -3.9, 0.5]}  # static antenna position [x, y, z], m
  - name: tx6                   # NLOS: behind the wall, 4.5 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "02:57:53:52:07:06"    # six hex bytes, unique in the team
    clock_offset_s: -21.5           # host clock − simulation clock, s
    trajectory: {start_m: [4.3, 1.0, 0.9]}  # static antenna position [x, y, z], m
  - name: tx7                   # NLOS: behind the wall, 5.4 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "02:57:53:52:07:07"    # six hex bytes, unique in the team
    clock_offset_s: 33.1            # host clock − simulation clock, s
    trajectory: {start_m: [4.4, 2.8, 0.6]}  # static antenna position [x, y, z], m

output:                         # where the run goes in the dataset layout
  set: LOS_Set_Sim              # the LOS set: wsr eval counts every link of this run as LOS (the
                                # NLOS links are named in the comments above and in sim_truth)
  location: sim_team7_L1        # Dataset/.../<set>/<location>/
  true_rx_position: 1           # groundtruth_positions.json true_rx_position
