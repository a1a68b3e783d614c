# Bad scenario: the requester drives through the +x wall of a 10 m room. Loading must fail with error "robot_outside_room".
robots:
  - {name: rx, role: requester, mac: "00:21:6A:53:89:D2", trajectory: {start_m: [0, 0, 0.2], segments: [{type: line, length_m: 6.0}]}}
  - {name: tx2, role: neighbour, mac: "00:21:6A:3F:17:5A", trajectory: {start_m: [3, 0, 0.5]}}
