robot:
  name: rx
  mac: "00:21:6A:53:89:D2"
aoa_engine:
  bearing:
    channel: 108
  grid:                     # the layout before the bearing sub-section: azimuth_bins is a bearing key
    n_azimuth_cells: 360
