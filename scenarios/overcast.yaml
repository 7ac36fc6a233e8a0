# What it is for: flat, shadowless light. Overcast sky (diffuse light, grey sky, no shadows) on
# a straight road with two 3.5 m lanes per direction; the ego keeps the right lane, so a dashed
# lane line and the solid centre line are both in view, with light traffic in the other lanes.
# Lower contrast between paint and asphalt than on a clear day.
name: overcast
seed: 13
duration_s: 25
network:
  nodes: networks/straight_4lane.nod.xml
  edges: networks/straight_4lane.edg.xml
ego:
  route: [E0]
  depart_speed_mps: 13.89
  max_speed_mps: 13.89
  depart_pos_m: 20
  depart_lane: 0
lighting: overcast
markings: standard
signs:
  - {class: speed_limit_50, edge: E0, pos_m: 70}
  - {class: bend_left, edge: E0, pos_m: 140, side: left}
  - {class: stop, edge: E0, pos_m: 210}
  - {class: parking, edge: E0, pos_m: 290}
scatter:
  spacing_m: 75
  left_fraction: 0.2
traffic:
  vehicles_per_km: 5
scenery:
  building_density: 0.5
  tree_density: 0.5
# Regression thresholds, about 10% under what this scenario measured when they were set
# (MHT recall 0.460, precision 0.824; see docs/results.md, "Scenario library").
expect:
  lanes.mht.recall: {min: 0.41}
  lanes.mht.precision: {min: 0.74}
  signs_gt.views_counted: {min: 222}
  # GA sign detector (ades run, signs.*): guards 10% under 0.958 / 1.000.
  signs.circle.tpr: {min: 0.86}
  signs.triangle.tpr: {min: 0.9}
