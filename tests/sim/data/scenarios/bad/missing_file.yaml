name: bad
seed: 1
duration_s: 10
network:
  nodes: ../networks/nope.nod.xml
  edges: ../networks/tiny.edg.xml
ego:
  route: [E0]
