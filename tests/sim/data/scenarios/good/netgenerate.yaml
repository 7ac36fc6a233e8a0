name: grid
seed: 0
duration_s: 3600
network:
  netgenerate:
    type: grid
    options: {grid.number: 3, grid.length: 200, default-junction-type: traffic_light, no-turnarounds: true}
ego:
  route:
    - A0B0
    - B0C0
lighting: overcast
markings: dashed_centre
