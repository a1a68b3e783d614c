# Bad scenario: a requester alone. Loading must fail with error "no_neighbours".
robots:
  - {name: rx, role: requester, mac: "00:21:6A:53:89:D2", trajectory: {start_m: [0, 0, 0.2], segments: [{type: line, length_m: 1.0}]}}
