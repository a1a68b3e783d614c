# drone_3d.yaml — a drone (the requester) flies one turn of a climbing helix, giving a 3D synthetic
# aperture, while three ground robots listen. Bearings are estimated in azimuth and elevation
# (SteeringMethod::kSpatial). Keys not set here take the values documented in default.yaml.

name: drone_3d                  # label used in messages and in sim_truth_<run>.json
seed: 3                         # random seed (whole number ≥ 0)
start_epoch_s: 1625000000.0     # requester's host clock (Unix s) at t = 0; names the run (UTC)

radio:                          # radio and exchange protocol (defaults in default.yaml)
  channel: 108                  # 5 GHz channel number (108 → 5.54 GHz)
  snr_db: 20.0                  # SNR of every record in dB
  loss_probability: 0.02        # probability that each frame is lost

room:                           # reflecting rectangular room (image sources)
  x_min_m: -6.0                 # hall extent in m
  x_max_m: 6.0                  # room extent in m
  y_min_m: -6.0                 # room extent in m
  y_max_m: 6.0                  # room extent in m
  ceiling_z_m: 4.0              # ceiling height in m
  wall_reflection_coefficient: 0.3   # field amplitude kept per side-wall reflection
  floor_reflection_coefficient: 0.3  # field amplitude kept per floor/ceiling reflection
  reflection_order: 1           # highest number of reflections per path

robots:                         # REQUIRED: one requester, one or more neighbours
  - name: rx                    # the drone
    role: requester             # requester | neighbour
    mac: "00:21:6A:53:89:D2"    # six hex bytes, unique in the team
    trajectory:                 # motion of the antenna
      start_m: [0.0, 0.0, 1.0]  # antenna position at t = 0, m (hovering 1 m up)
      start_heading_deg: 90.0   # deg CCW from +x
      speed_mps: 0.25           # m/s along the helix
      segments:                 # driven in order
        - {type: wait, duration_s: 1.5}                        # hover, s
        - {type: helix, radius_m: 0.4, turns: 1.0, climb_m: 0.6}  # one CCW turn, 0.6 m up (2.58 m)
        - {type: wait, duration_s: 0.5}
  - name: tx2                   # ground robots: antennas 0.3 m above the floor
    role: neighbour             # requester | neighbour
    mac: "00:21:6A:3F:17:5A"    # six hex bytes, unique in the team
    clock_offset_s: -38.4       # host clock − simulation clock, s
    trajectory: {start_m: [-3.0, 2.5, 0.3]}  # static antenna position [x, y, z], m
  - name: tx3                   # neighbours are tx<N> (log file names)
    role: neighbour             # requester | neighbour
    mac: "00:21:6A:30:D2:3C"    # six hex bytes, unique in the team
    clock_offset_s: -56.3       # host clock − simulation clock, s
    trajectory: {start_m: [3.5, -1.5, 0.3]}  # static antenna position [x, y, z], m
  - name: tx4                   # neighbours are tx<N> (log file names)
    role: neighbour             # requester | neighbour
    mac: "00:21:6A:B2:6E:FA"    # six hex bytes, unique in the team
    clock_offset_s: 12.5        # host clock − simulation clock, s
    trajectory: {start_m: [0.5, 4.0, 0.3]}  # static antenna position [x, y, z], m

sensors:                        # pose sensors of the requester
  odom:                         # odom_rx_trajectory_<run>_.csv
    enabled: false              # a drone has no wheel odometry: no odom_rx_trajectory file

output:                         # where the run goes in the dataset layout
  set: LOS_3D_Set_Sim           # Dataset/2D-Displacement_raw_data/<set>/ (the layout eval reads)
  location: sim_drone_3d_L1     # Dataset/.../<set>/<location>/
  true_rx_position: 1           # groundtruth_positions.json true_rx_position
