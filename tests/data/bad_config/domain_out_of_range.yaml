robot:
  name: rx
  mac: "00:21:6A:53:89:D2"
dds:
  domain_id: 200
