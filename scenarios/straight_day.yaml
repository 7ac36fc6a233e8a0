# The default scenario: 30 s on a straight two-way road (one 3.5 m lane per direction, 2000 m),
# clear day, standard white markings. Format: README.md, "Scenario format".
name: straight_day
seed: 42
duration_s: 30
network:
  nodes: networks/straight_2lane.nod.xml
  edges: networks/straight_2lane.edg.xml
ego:
  route: [E0]
  depart_speed_mps: 13.89
  max_speed_mps: 13.89
  depart_pos_m: 20
  depart_lane: 0
lighting: day
markings: standard
# Regression thresholds on metrics.json values; `ades run` exits 3 when one fails.
expect:
  lanes.mht.recall: {min: 0.95}
  lanes.mht.precision: {min: 0.95}
