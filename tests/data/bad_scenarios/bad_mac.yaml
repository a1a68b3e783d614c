# Bad scenario: five bytes only. Loading must fail with error "bad_mac".
robots:
  - {name: rx, role: requester, mac: "00:21:6A:53:89:D2", trajectory: {start_m: [0, 0, 0.2], segments: [{type: line, length_m: 1.0}]}}
  - {name: tx2, role: neighbour, mac: "00:21:6A:3F:17", trajectory: {start_m: [3, 0, 0.5]}}
