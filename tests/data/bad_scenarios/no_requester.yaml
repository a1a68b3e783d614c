# Bad scenario: nobody requests. Loading must fail with error "no_requester".
robots:
  - {name: tx2, role: neighbour, mac: "00:21:6A:3F:17:5A", trajectory: {start_m: [3, 0, 0.5]}}
  - {name: tx3, role: neighbour, mac: "00:21:6A:30:D2:3C", trajectory: {start_m: [0, 3, 0.5]}}
