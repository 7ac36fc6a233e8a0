name: bad
seed: 1
duration_s: 10
network:
  netgenerate: {type: hexagon}
ego:
  route: [E0]
