name: bad
seed: 1
duration_s: 10
network:
  nodes: ../networks/tiny.nod.xml
ego:
  route: [E0]
