# team4_all_ask.yaml — four ground robots in the default team's 10 m × 9 m office, line of sight, and every one
# of them a requester: each drives the default 1 m semicircle (radius 0.32 m) in turn, while the other three
# stand still, and asks for the channel only around its own drive (request_when: moving). Drives are 10 s
# apart (a drive takes 7.7 s, plus motion_margin_s before and after), so no two requesters want the air at
# once: the token passes three times. They stand at the default team's positions (the dataset's location
# L1). `wsr simulate --scenario config/scenarios/team4_all_ask.yaml --out DIR` writes one run per requester,
# in locations sim_team4_<robot>/, and `wsr eval --dataset DIR` gives each robot's bearings to the other
# three (docs/simulation.md, "Several requesters: one run each"). Keys not set here take the values
# documented in default.yaml (same schema; units in the key names).

name: team4_all_ask             # label used in messages and in sim_truth_<run>.json
seed: 4                         # random seed (whole number ≥ 0)
start_epoch_s: 1625200000.0     # host clock (Unix s) at t = 0 of a robot without clock_offset_s; names the run

radio:                          # radio and exchange protocol (defaults in default.yaml)
  channel: 108                  # 5 GHz channel number (108 → 5.54 GHz)
  snr_db: 20.0                  # SNR of every record in dB
  loss_probability: 0.02        # probability that each frame is lost
  token_turn_s: 2.0             # hold the channel at most this long in s while another requester waits
  token_handover_ms: 2.0        # air left idle in ms when the token passes
  motion_margin_s: 0.5          # request_when moving: ask from this long before a drive to this long after, s

room:                           # reflecting rectangular room (image sources): the default team's
  x_min_m: -5.0                 # room extent in m
  x_max_m: 5.0                  # room extent in m
  y_min_m: -4.5                 # room extent in m
  y_max_m: 4.5                  # room extent in m
  ceiling_z_m: 3.0              # ceiling height in m
  wall_reflection_coefficient: 0.3   # field amplitude kept per side-wall reflection
  floor_reflection_coefficient: 0.3  # field amplitude kept per floor/ceiling reflection
  reflection_order: 1           # up to one reflection per path

robots:                         # REQUIRED: here four requesters and no still neighbour
  # Each robot waits, drives its semicircle (1.005 m at 0.13 m/s: 7.7 s), then stands until the run ends;
  # the waits make every path 41.2 s long. In the others' runs a requester is a neighbour named tx<N>:
  # alpha tx2, bravo tx3, charlie tx4, delta tx5 (numbers after the team's highest tx<N>, here none).
  - name: alpha                 # any robot name ([A-Za-z][A-Za-z0-9_]*: it is a DDS topic path element)
    role: requester             # requester | neighbour
    mac: "00:21:6A:53:89:D2"    # six hex bytes, unique in the team
    clock_offset_s: 0.0         # host clock − simulation clock in s
    request_when: moving        # ask only from motion_margin_s before its drive to motion_margin_s after
    trajectory:                 # motion of the antenna: the default requester's
      start_m: [0.05, -0.48, 0.20]   # antenna position at t = 0, m
      start_heading_deg: 0.0    # deg CCW from +x
      speed_mps: 0.13           # m/s along the path
      segments:                 # driven in order
        - {type: wait, duration_s: 1.5}                # drives first: 1.5 s .. 9.2 s
        - {type: arc, radius_m: 0.32, sweep_deg: 180}  # left turn, 1.005 m of arc
        - {type: wait, duration_s: 32.0}               # stands while the others drive
  - name: bravo                 # robot name
    role: requester             # requester | neighbour
    mac: "00:21:6A:3F:17:5A"    # six hex bytes, unique in the team
    clock_offset_s: -38.4       # unsynchronised, like the dataset (pairing is by packet id)
    request_when: moving        # ask only around its drive
    trajectory:                 # at the default team's tx2
      start_m: [-2.42, 2.65, 0.72]   # antenna position at t = 0, m
      start_heading_deg: -90.0  # facing −y, deg CCW from +x
      speed_mps: 0.13           # m/s along the path
      segments:                 # driven in order
        - {type: wait, duration_s: 11.5}               # drives second: 11.5 s .. 19.2 s
        - {type: arc, radius_m: 0.32, sweep_deg: 180}  # left turn, 1.005 m of arc
        - {type: wait, duration_s: 22.0}               # stands until the end
  - name: charlie               # robot name
    role: requester             # requester | neighbour
    mac: "00:21:6A:30:D2:3C"    # six hex bytes, unique in the team
    clock_offset_s: -56.3       # host clock − simulation clock, s
    request_when: moving        # ask only around its drive
    trajectory:                 # at the default team's tx3
      start_m: [2.53, -2.65, 0.85]   # antenna position at t = 0, m
      start_heading_deg: 90.0   # facing +y, deg CCW from +x
      speed_mps: 0.13           # m/s along the path
      segments:                 # driven in order
        - {type: wait, duration_s: 21.5}               # drives third: 21.5 s .. 29.2 s
        - {type: arc, radius_m: 0.32, sweep_deg: 180}  # left turn, 1.005 m of arc
        - {type: wait, duration_s: 12.0}               # stands until the end
  - name: delta                 # robot name
    role: requester             # requester | neighbour
    mac: "00:21:6A:B2:6E:FA"    # six hex bytes, unique in the team
    clock_offset_s: -0.0004     # host clock − simulation clock, s
    request_when: moving        # ask only around its drive
    trajectory:                 # at the default team's tx4
      start_m: [-3.73, -1.49, 0.35]  # antenna position at t = 0, m
      start_heading_deg: 0.0    # facing +x, deg CCW from +x
      speed_mps: 0.13           # m/s along the path
      segments:                 # driven in order
        - {type: wait, duration_s: 31.5}               # drives last: 31.5 s .. 39.2 s
        - {type: arc, radius_m: 0.32, sweep_deg: -180} # right turn, 1.005 m of arc
        - {type: wait, duration_s: 2.0}                # stands until the end

output:                         # where the runs go in the dataset layout
  set: LOS_Set_Sim              # Dataset/2D-Displacement_raw_data/<set>/
  location: sim_team4           # one location per requester: .../<set>/sim_team4_<robot>/
  true_rx_position: 1           # location number of the first requester's run; the k-th requester's is 1 + k
