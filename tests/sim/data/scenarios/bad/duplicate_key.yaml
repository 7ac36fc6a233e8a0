name: bad
seed: 1
duration_s: 10
seed: 2
network:
  nodes: ../networks/tiny.nod.xml
  edges: ../networks/tiny.edg.xml
ego:
  route: [E0]
