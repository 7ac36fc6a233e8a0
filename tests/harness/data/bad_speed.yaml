# depart_speed_mps is out of range: ades run must exit 2 with file:line:column.
name: bad_speed
seed: 1
duration_s: 5
network:
  nodes: networks/straight_2lane.nod.xml
  edges: networks/straight_2lane.edg.xml
ego:
  route: [E0]
  depart_speed_mps: 500
