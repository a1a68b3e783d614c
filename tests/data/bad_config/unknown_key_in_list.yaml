robot:
  name: rx
  mac: "00:21:6A:53:89:D2"
  neighbours:
    - name: tx2
      mac: "00:21:6A:3F:17:5A"
      postion_m: [-2.42, 2.65, 0.72]
