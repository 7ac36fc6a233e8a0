name: bad
seed: 1
duration_s: 10
network:
  nodes: ../networks/tiny.nod.xml
  edges: ../networks/tiny.edg.xml
ego:
  route: [E0]
signs:
  - {class: speed_limit_50, edge: E0, pos_m: 50}
  - class: stopp
    edge: E0
    pos_m: 60
