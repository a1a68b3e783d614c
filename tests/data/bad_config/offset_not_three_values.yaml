bearing:
  antenna_offset_m: [0, 1]
