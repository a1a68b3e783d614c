robot:
  name: rx
  mac: "00:21:6A:53:89:D2"
aoa_engine:
  auto_publish: false
aoa_engin:
  frame_id: world
