name: bad
seed: 1
duration_s: 10
network:
  opendrive: ../networks/nope.xodr
ego:
  route: ["1"]
