name: bad
seed: 1
duration_s: 10
network:
  nodes: ../networks/tiny.nod.xml
  edges: ../networks/tiny.edg.xml
ego:
  route: [E0]
  maneuvers:
    - {at_s: 4, drift_m: 0.5}
    - {at_s: 3, drift_m: 0}
