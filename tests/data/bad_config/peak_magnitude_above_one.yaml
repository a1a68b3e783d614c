bearing:
  peaks:
    min_relative_magnitude: 1.5
