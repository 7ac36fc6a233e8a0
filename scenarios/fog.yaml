# What it is for: fog. Overcast light with exponential fog of 0.025 /m (contrast down to 5 % at
# about 120 m): the far part of the lane lines and every sign fade into grey before they are
# near. On the bend road (radius 250 m), where the lines' far ends matter most for the curve.
name: fog
seed: 29
duration_s: 25
network:
  nodes: networks/curve_2lane.nod.xml
  edges: networks/curve_2lane.edg.xml
ego:
  route: [E0]
  depart_speed_mps: 11.11
  max_speed_mps: 11.11
  depart_pos_m: 20
lighting: fog
markings: standard
signs:
  - {class: bend_left, edge: E0, pos_m: 90}
  - {class: speed_limit_50, edge: E0, pos_m: 120, side: left}
  - {class: stop, edge: E0, pos_m: 200}
  - {class: parking, edge: E0, pos_m: 260}
scatter:
  spacing_m: 70
scenery:
  building_density: 0.2
  tree_density: 0.6
sensor:
  noise_sigma: 1
# Regression thresholds, about 10% under what this scenario measured when they were set
# (MHT recall 0.369, precision 0.37; see docs/results.md, "Scenario library").
expect:
  lanes.mht.recall: {min: 0.33}
  lanes.mht.precision: {min: 0.33}
  signs_gt.views_counted: {min: 234}
  # GA sign detector (ades run, signs.*): guards 10% under 0.258 / 0.338.
  signs.circle.tpr: {min: 0.23}
  signs.triangle.tpr: {min: 0.3}
