bearing:
  channel: 0
