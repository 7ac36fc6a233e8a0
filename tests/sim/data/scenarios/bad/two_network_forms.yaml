name: bad
seed: 1
duration_s: 10
network:
  nodes: ../networks/tiny.nod.xml
  edges: ../networks/tiny.edg.xml
  net: ../networks/tiny.net.xml
ego:
  route: [E0]
