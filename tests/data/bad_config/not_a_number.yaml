bearing:
  min_packets: many
