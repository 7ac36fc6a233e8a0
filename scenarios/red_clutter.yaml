# What it is for: red things that are not signs, the thesis' main source of false sign
# detections. Most other vehicles are red (red_fraction 0.6, 20 per km of lane) and most
# buildings have red or red-brown walls (a building_colours palette override); signs are
# mostly red-rimmed (prohibition and warning weighted up in the scatter). Straight road, two
# lanes per direction, clear day.
name: red_clutter
seed: 37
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
lighting: day
markings: standard
signs:
  - {class: speed_limit_50, edge: E0, pos_m: 70}
  - {class: bend_left, edge: E0, pos_m: 130}
  - {class: stop, edge: E0, pos_m: 190, side: left}
  - {class: parking, edge: E0, pos_m: 250}
scatter:
  spacing_m: 50
  left_fraction: 0.3
  mix: {prohibition: 3, warning: 2, regulatory: 1, informational: 1}
traffic:
  vehicles_per_km: 20
  truck_fraction: 0.1
  red_fraction: 0.6
scenery:
  building_density: 0.8
  tree_density: 0.2
  building_colours:
    - [0.60, 0.10, 0.08]
    - [0.70, 0.18, 0.12]
    - [0.50, 0.14, 0.10]
    - [0.62, 0.30, 0.22]
    - [0.72, 0.68, 0.60]
# Regression thresholds, about 10% under what this scenario measured when they were set
# (MHT recall 0.482, precision 0.67; see docs/results.md, "Scenario library").
expect:
  lanes.mht.recall: {min: 0.43}
  lanes.mht.precision: {min: 0.6}
  signs_gt.views_counted: {min: 251}
  # GA sign detector (ades run, signs.*): the target set for false positives among red clutter,
  # FP <= 0.1 per frame; TPR guards 10% under 0.903 / 0.568.
  signs.circle.tpr: {min: 0.81}
  signs.triangle.tpr: {min: 0.51}
  signs.fp_per_frame: {max: 0.1}
