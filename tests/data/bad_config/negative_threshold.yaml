bearing:
  variance_threshold: -1
