# Settings for 'wsr aoa --config' and 'wsr eval --config'. Every key is optional; the values shown
# are the defaults. Units are in the key names; unknown keys are errors; enum values are
# case-insensitive. Every key with its range and its command-line flag: docs/configuration.md
# (the flags are the same names with '_' -> '-', e.g. --variance-threshold; flags win over this file).
bearing:
  # Reproduce the published toolbox: its rules, and its settings as the defaults of the keys below
  # (at most 1500 packets, at least 1).
  compat: false
  # 5 GHz channel number; the steering frequency is 5000 + 5·channel MHz. 'wsr eval' takes it from
  # each location's groundtruth_positions.json unless --channel is given.
  channel: 108
  # planar_free_scale (ground robots: 3D steering over a polar window, which absorbs odometry
  # scale error), planar (exact planar steering), spatial (3D motion: full sphere, elevation).
  method: planar_free_scale
  # all_slope_removed (30 subcarriers, each packet's delay slope removed, profiles summed), centre
  # (one interpolated value per packet) or all_true_frequency (30 raw subcarrier products at their
  # true frequencies).
  subcarriers: all_slope_removed
  # Profile grid: azimuth bins over 360° (half-open from −180°) and polar bins over 0..180°.
  azimuth_bins: 360
  polar_bins: 180
  # Polar window of planar_free_scale, degrees: sin(65°) = 0.906 allows ~10 % odometry scale error.
  planar_polar_min_deg: 65
  planar_polar_max_deg: 115
  # Outlier rejection: a bearing whose profile variance is at least this is rejected (0 = delta, 1 = flat).
  variance_threshold: 0.9
  # The 30-subcarrier profile over its leading eigen-channels: every cell of the normalized profile
  # stays within this fraction of its maximum of the all-subcarrier sum; 0 sums every subcarrier.
  profile_tolerance: 0.01
  # Where the variance is measured for planar methods: azimuth (marginal, default), full (the steered
  # grid) or sphere (a full-sphere profile: a stronger outlier test with a higher natural scale).
  variance_domain: azimuth
  # Fewer paired packets inside the motion window than this: status too_few_packets.
  min_packets: 50
  # Cap on packets (0 = none); kept packets are spread evenly over the motion window.
  max_packets: 0
  # The robot counts as moving once it is this far (per axis) from its start / end position.
  motion_threshold_m: 0.006
  peaks:
    max_count: 5                 # top-N multipath peaks reported
    min_relative_magnitude: 0.4  # a peak must reach this fraction of the maximum
    min_separation_deg: 4        # peaks closer than this are one peak
  threads: 1                     # worker threads per profile
  # Where the bearing is measured from: aperture_centroid (the plane-wave fit's own origin, no range),
  # start_pose (the antenna where the motion starts, as the dataset's ground truth) or end_pose (where
  # it ends). start_pose / end_pose add a near-field (spherical-wave) search that also estimates the
  # range to the neighbour, its 1-sigma and whether the data resolve it.
  origin: aperture_centroid
  near_field:                    # the near-field range grid (start_pose / end_pose only)
    range_min_m: 1               # nearest range, m
    range_max_m: 30              # farthest finite range, m (infinity is always on the grid)
    range_bins: 24               # log-spaced ranges between them
# Antenna position relative to the trajectory's origin, metres, in the robot frame at the start pose
# (overrides the dataset's per-sensor offsets when given; not a bearing setting).
# antenna_offset_m: [0.0, 0.0, 0.06]
