name: bad
seed: 1
duration_s: 10
network: {}
ego:
  route: [E0]
