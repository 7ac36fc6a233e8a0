# What it is for: hard shadows across the lanes. Sunny noon (sun 60 deg up in the south) over an
# east-west street lined by tall buildings (15-40 m) and trees close to the road on both sides:
# the southern buildings throw shadows across the whole carriageway, so the lane lines pass
# through bright and dark bands, and shadow borders parallel to the road are lane-line
# look-alikes (false positives). Straight two-way road, one lane per direction.
name: shadows_noon
seed: 5
duration_s: 25
network:
  nodes: networks/straight_2lane.nod.xml
  edges: networks/straight_2lane.edg.xml
ego:
  route: [E0]
  depart_speed_mps: 13.89
  max_speed_mps: 13.89
  depart_pos_m: 20
lighting: sunny
markings: standard
signs:
  - {class: speed_limit_50, edge: E0, pos_m: 80}
  - {class: bend_left, edge: E0, pos_m: 150}
  - {class: stop, edge: E0, pos_m: 220, side: left}
  - {class: parking, edge: E0, pos_m: 290}
scatter:
  spacing_m: 25
  left_fraction: 0.3
  mix: {prohibition: 3, warning: 3, regulatory: 1, informational: 1}
scenery:
  building_density: 0.9
  tree_density: 0.9
  building_height_m: [15, 40]
  building_setback_m: [1, 3]
  lamp_spacing_m: 40
# Regression thresholds, about 10% under what this scenario measured when they were set
# (MHT recall 0.178, precision 0.646; see docs/results.md, "Scenario library").
expect:
  lanes.mht.recall: {min: 0.16}
  lanes.mht.precision: {min: 0.58}
  signs_gt.views_counted: {min: 478}
  # GA sign detector (ades run, signs.*): the targets set for the thesis' detector (not guards
  # under a measurement).
  signs.circle.tpr: {min: 0.95}
  signs.triangle.tpr: {min: 0.9}
  signs.fp_per_frame: {max: 0.05}
  # Classification by models/default.model (grid+backprop; ades run loads it by default), on
  # the GA's properly detected signs: measured 0.000 / 0.106 / 0.061.
  classification.circle.error_rate: {max: 0.03}
  classification.triangle.error_rate: {max: 0.13}
  classification.overall.error_rate: {max: 0.08}
