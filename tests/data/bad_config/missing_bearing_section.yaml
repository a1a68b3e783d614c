offline:
  channel: 108
