name: bad
seed: 1
duration_s: 10
network:
  nodes: ../networks/tiny.nod.xml
  edges: ../networks/tiny.edg.xml
ego:
  route: [E0]
scenery:
  building_colours: [[0.6, 0.1, 0.1], [1, 0, 2]]
