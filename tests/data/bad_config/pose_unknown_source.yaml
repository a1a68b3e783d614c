robot:
  name: rx
  mac: "00:21:6A:53:89:D2"
pose_provider:
  source: gps
