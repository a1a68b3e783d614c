robot:
  name: rx
  mac: "00:21:6A:53:89:D2"
csi_capture:
  source: dat_replay
  dat_replay:
    file: csi_rx.dat
  netlink:                  # not the chosen source, but checked all the same
    group: 26
    gruop: 26
