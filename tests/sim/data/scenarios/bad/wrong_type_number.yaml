name: bad
seed: 1
duration_s: thirty
network:
  nodes: ../networks/tiny.nod.xml
  edges: ../networks/tiny.edg.xml
ego:
  route: [E0]
