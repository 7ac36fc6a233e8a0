name: bad
seed: 1
duration_s: 10
network:
  netgenerate:
    type: grid
    options: {grid.number: 3, Grid_Length: 200}
ego:
  route: [E0]
