name: bad
seed: 1
duration_s: 10
network:
  osm: ../networks/nope.osm
ego:
  route: [E0]
