# team20.yaml — twenty robots in a 24 m × 18 m hall: the default requester (the same 1 m semicircle)
# and 19 still neighbours at 3.3–13.5 m, 13 in line of sight and 6 behind two interior walls (a 12 dB
# concrete wall on the north-west side, an 8 dB partition on the south-east side). One requester shares
# the channel with every neighbour in turn, so each link gets ≈ 1/19 of the requests (≈ 150 pairs over
# the motion instead of ≈ 880 with three neighbours). Run it live: `wsr demo --scenario
# config/scenarios/team20.yaml` (its Discovery Server: docs/performance.md, "Discovery at scale"). Keys not
# set here take the values documented in default.yaml (same schema; units in the key names).

name: team20                    # label used in messages and in sim_truth_<run>.json
seed: 20                        # random seed (whole number ≥ 0)
start_epoch_s: 1625000000.0     # requester's host clock (Unix s) at t = 0; names the run (UTC)

radio:                          # radio and exchange protocol (defaults in default.yaml)
  channel: 108                  # 5 GHz channel number (108 → 5.54 GHz)
  snr_db: 20.0                  # SNR of every record in dB
  loss_probability: 0.02        # probability that each frame is lost

room:                           # reflecting rectangular hall (image sources)
  x_min_m: -12.0                # hall extent in m
  x_max_m: 12.0                 # hall extent in m
  y_min_m: -9.0                 # hall extent in m
  y_max_m: 9.0                  # hall extent in m
  ceiling_z_m: 3.0              # ceiling height in m
  wall_reflection_coefficient: 0.3   # field amplitude kept per side-wall reflection
  floor_reflection_coefficient: 0.3  # field amplitude kept per floor/ceiling reflection
  reflection_order: 1           # up to one reflection per path

walls:                          # vertical obstacles over a segment of the floor plan, full height
  - from_m: [-4.0, 2.0]         # segment end point [x, y] in m: concrete wall, north-west
    to_m: [-4.0, 9.0]           # segment end point [x, y], m
    attenuation_db: 12.0        # loss of every path crossing it, dB
  - from_m: [3.0, -9.0]         # segment end point [x, y], m: plasterboard partition, south-east
    to_m: [3.0, -3.0]           # segment end point [x, y], m
    attenuation_db: 8.0         # loss of every path crossing it, dB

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
  - name: tx2                 # LOS, the default team's tx2, 4.0 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "02:57:53:52:14:02"    # six hex bytes, unique in the team
    clock_offset_s: -60.0           # host clock − simulation clock, s
    trajectory: {start_m: [-2.42, 2.65, 0.72]}  # static antenna position [x, y, z], m
  - name: tx3                 # LOS, the default team's tx3, 3.3 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "02:57:53:52:14:03"    # six hex bytes, unique in the team
    clock_offset_s: -52.7           # host clock − simulation clock, s
    trajectory: {start_m: [2.53, -2.65, 0.85]}  # static antenna position [x, y, z], m
  - name: tx4                 # LOS, the default team's tx4, 3.9 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "02:57:53:52:14:04"    # six hex bytes, unique in the team
    clock_offset_s: -45.4           # host clock − simulation clock, s
    trajectory: {start_m: [-3.73, -1.49, 0.35]}  # static antenna position [x, y, z], m
  - name: tx5                 # LOS, 5.2 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "02:57:53:52:14:05"    # six hex bytes, unique in the team
    clock_offset_s: -38.1           # host clock − simulation clock, s
    trajectory: {start_m: [5.0, 1.0, 0.5]}  # static antenna position [x, y, z], m
  - name: tx6                 # LOS, 9.1 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "02:57:53:52:14:06"    # six hex bytes, unique in the team
    clock_offset_s: -30.8           # host clock − simulation clock, s
    trajectory: {start_m: [8.0, 4.0, 0.6]}  # static antenna position [x, y, z], m
  - name: tx7                 # LOS, 6.6 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "02:57:53:52:14:07"    # six hex bytes, unique in the team
    clock_offset_s: -23.5           # host clock − simulation clock, s
    trajectory: {start_m: [1.5, 6.0, 0.4]}  # static antenna position [x, y, z], m
  - name: tx8                 # NLOS: behind the concrete wall, 8.2 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "02:57:53:52:14:08"    # six hex bytes, unique in the team
    clock_offset_s: -16.2           # host clock − simulation clock, s
    trajectory: {start_m: [-6.0, 5.0, 0.7]}  # static antenna position [x, y, z], m
  - name: tx9                 # NLOS: behind the concrete wall, 10.3 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "02:57:53:52:14:09"    # six hex bytes, unique in the team
    clock_offset_s: -8.9            # host clock − simulation clock, s
    trajectory: {start_m: [-8.0, 6.0, 0.5]}  # static antenna position [x, y, z], m
  - name: tx10                # NLOS: behind the concrete wall, 10.1 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "02:57:53:52:14:0A"    # six hex bytes, unique in the team
    clock_offset_s: -1.6            # host clock − simulation clock, s
    trajectory: {start_m: [-5.5, 8.0, 0.6]}  # static antenna position [x, y, z], m
  - name: tx11                # NLOS: behind the partition, 8.1 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "02:57:53:52:14:0B"    # six hex bytes, unique in the team
    clock_offset_s: 5.7             # host clock − simulation clock, s
    trajectory: {start_m: [6.0, -6.0, 0.5]}  # static antenna position [x, y, z], m
  - name: tx12                # NLOS: behind the partition, 10.9 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "02:57:53:52:14:0C"    # six hex bytes, unique in the team
    clock_offset_s: 13.0            # host clock − simulation clock, s
    trajectory: {start_m: [8.0, -8.0, 0.4]}  # static antenna position [x, y, z], m
  - name: tx13                # NLOS: behind the partition, 8.7 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "02:57:53:52:14:0D"    # six hex bytes, unique in the team
    clock_offset_s: 20.3            # host clock − simulation clock, s
    trajectory: {start_m: [4.5, -8.0, 0.7]}  # static antenna position [x, y, z], m
  - name: tx14                # LOS, 8.8 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "02:57:53:52:14:0E"    # six hex bytes, unique in the team
    clock_offset_s: 27.6            # host clock − simulation clock, s
    trajectory: {start_m: [-8.0, -4.0, 0.45]}  # static antenna position [x, y, z], m
  - name: tx15                # LOS, 12.0 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "02:57:53:52:14:0F"    # six hex bytes, unique in the team
    clock_offset_s: 34.9            # host clock − simulation clock, s
    trajectory: {start_m: [-10.0, -7.0, 0.55]}  # static antenna position [x, y, z], m
  - name: tx16                # LOS, 7.0 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "02:57:53:52:14:10"    # six hex bytes, unique in the team
    clock_offset_s: 42.2            # host clock − simulation clock, s
    trajectory: {start_m: [0.5, -7.5, 0.65]}  # static antenna position [x, y, z], m
  - name: tx17                # LOS, 10.0 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "02:57:53:52:14:11"    # six hex bytes, unique in the team
    clock_offset_s: 49.5            # host clock − simulation clock, s
    trajectory: {start_m: [10.0, 0.0, 0.5]}  # static antenna position [x, y, z], m
  - name: tx18                # LOS, 9.0 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "02:57:53:52:14:12"    # six hex bytes, unique in the team
    clock_offset_s: 56.8            # host clock − simulation clock, s
    trajectory: {start_m: [-1.0, 8.5, 0.5]}  # static antenna position [x, y, z], m
  - name: tx19                # LOS, 13.5 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "02:57:53:52:14:13"    # six hex bytes, unique in the team
    clock_offset_s: 64.1            # host clock − simulation clock, s
    trajectory: {start_m: [11.0, 7.5, 0.4]}  # static antenna position [x, y, z], m
  - name: tx20                # LOS, 11.1 m from the requester's start
    role: neighbour             # requester | neighbour
    mac: "02:57:53:52:14:14"    # six hex bytes, unique in the team
    clock_offset_s: 71.4            # host clock − simulation clock, s
    trajectory: {start_m: [-11.0, 1.0, 0.6]}  # static antenna position [x, y, z], m

output:                         # where the run goes in the dataset layout
  set: LOS_Set_Sim              # the LOS set: wsr eval counts every link of this run as LOS (the
                                # NLOS links are named in the comments above and in sim_truth)
  location: sim_team20_L1       # Dataset/.../<set>/<location>/
  true_rx_position: 1           # groundtruth_positions.json true_rx_position
