bearing:
  azimuth_bins: 3.5
