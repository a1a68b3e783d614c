# Bad scenario: two requesters on one channel. Loading must fail with error "multiple_requesters".
robots:
  - {name: rx, role: requester, mac: "00:21:6A:53:89:D2", trajectory: {start_m: [0, 0, 0.2], segments: [{type: line, length_m: 1.0}]}}
  - {name: tx2, role: neighbour, mac: "00:21:6A:3F:17:5A", trajectory: {start_m: [3, 0, 0.5]}}
  - {name: rx2, role: requester, mac: "00:21:6A:30:D2:3C", trajectory: {start_m: [0, 3, 0.5]}}
