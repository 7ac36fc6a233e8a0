name: bad
seed: 1
duration_s: 10
network:
  nodes: ../networks/tiny.nod.xml
  edges: ../networks/tiny.edg.xml
ego:
  route: [E0]
  depart_lane: 1
  maneuvers:
    - {at_s: 1, change_lane: right}
    - {at_s: 5, change_lane: right}
