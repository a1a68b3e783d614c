robot:
  name: 1rx
  mac: "00:21:6A:53:89:D2"
