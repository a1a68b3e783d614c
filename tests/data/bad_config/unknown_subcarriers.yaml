bearing:
  subcarriers: half
