# What it is for: lane tracking through a long left-hand bend. A two-way road (one 3.5 m lane
# per direction) runs 150 m east, then turns 90 deg left on a 250 m radius (393 m of arc), then
# 150 m north; the ego spends about 20 of its 30 s in the bend, where the lane lines are curves
# in the image and the straight-line lane model of the thesis is stretched. Clear day; a bend
# warning before the curve, scattered signs of every family, light scenery.
name: curve_day
seed: 7
duration_s: 30
network:
  nodes: networks/curve_2lane.nod.xml
  edges: networks/curve_2lane.edg.xml
ego:
  route: [E0]
  depart_speed_mps: 13.89
  max_speed_mps: 13.89
  depart_pos_m: 20
lighting: day
markings: standard
signs:
  - {class: bend_left, edge: E0, pos_m: 95}
  - {class: speed_limit_50, edge: E0, pos_m: 125, side: left}
  - {class: stop, edge: E0, pos_m: 260}
  - {class: parking, edge: E0, pos_m: 380}
scatter:
  spacing_m: 80
  left_fraction: 0.3
scenery:
  building_density: 0.2
  tree_density: 0.5
# Regression thresholds, about 10% under what this scenario measured when they were set
# (MHT recall 0.315, precision 0.321; see docs/results.md, "Scenario library").
expect:
  lanes.mht.recall: {min: 0.28}
  lanes.mht.precision: {min: 0.28}
  signs_gt.views_counted: {min: 236}
  # GA sign detector (ades run, signs.*): guards 10% under 0.981 / 0.954.
  signs.circle.tpr: {min: 0.88}
  signs.triangle.tpr: {min: 0.86}
  # Tracked lanes (lanes.tracked_method: the MHT with robustMhtParams(), then the HMM), by
  # TuSimple and CULane rules on the full lanes: measured 0.958 / 0.848 (the ROI's rows,
  # tusimple_roi: 0.920), lateral error at 20 m median 0.018 m.
  lanes.tusimple.accuracy: {min: 0.87}
  lanes.culane.f1: {min: 0.76}
  lanes.lateral_error_m.20m.median: {max: 0.05}
