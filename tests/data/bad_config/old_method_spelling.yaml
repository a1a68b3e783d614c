bearing:
  method: planar-free-scale
