# Bad scenario: a start heading that is not a number (NaN). Loading must fail with error "not_finite".
robots:
  - {name: rx, role: requester, mac: "00:21:6A:53:89:D2", trajectory: {start_m: [0, 0, 0.2], start_heading_deg: .nan, segments: [{type: line, length_m: 1.0}]}}
  - {name: tx2, role: neighbour, mac: "00:21:6A:3F:17:5A", trajectory: {start_m: [3, 0, 0.5]}}
