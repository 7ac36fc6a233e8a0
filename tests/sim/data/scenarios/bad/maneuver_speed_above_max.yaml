name: bad
seed: 1
duration_s: 10
network:
  nodes: ../networks/tiny.nod.xml
  edges: ../networks/tiny.edg.xml
ego:
  route: [E0]
  max_speed_mps: 13.89
  maneuvers:
    - {at_s: 1, speed_mps: 20}
