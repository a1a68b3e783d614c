bearing:
  variance_threshold: .nan
