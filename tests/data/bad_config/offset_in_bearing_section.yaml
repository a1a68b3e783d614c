bearing:
  channel: 108
  antenna_offset_m: [0.0, 0.0, 0.06]
