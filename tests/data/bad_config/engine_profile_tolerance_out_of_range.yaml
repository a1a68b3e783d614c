robot:
  name: rx
  mac: "00:21:6A:53:89:D2"
aoa_engine:
  auto_publish: true
  bearing:
    channel: 108
    profile_tolerance: 0.5
