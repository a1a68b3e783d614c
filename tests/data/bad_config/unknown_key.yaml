bearing:
  planar_polar_min_deg: 80
  planar_polar_max_deg: 90
  polar_bins: 180
  colour: blue
