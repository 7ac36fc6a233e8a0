name: bad
seed: 1
duration_s: 10
network:
  osm: ../networks/tiny.osm
  net: ../networks/tiny.net.xml
ego:
  route: [E0]
