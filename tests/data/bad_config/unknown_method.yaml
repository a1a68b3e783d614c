bearing:
  method: music
