robot:
  name: rx
  mac: "00:21:6A:53:89:D2"
pairing_service:
  part_interval_s: 120
