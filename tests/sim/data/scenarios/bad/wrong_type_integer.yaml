name: bad
seed: 4.5
duration_s: 10
network:
  nodes: ../networks/tiny.nod.xml
  edges: ../networks/tiny.edg.xml
ego:
  route: [E0]
