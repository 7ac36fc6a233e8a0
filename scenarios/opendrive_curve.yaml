# What it is for: the OpenDRIVE network form. A hand-written .xodr road (networks/
# straight_curve.xodr) goes through netconvert: 300 m straight, then a 200 m arc of radius 400 m
# to the left, one 3.5 m driving lane each way. netconvert names the edges after the road: "-1"
# drives along the reference line (its right-hand lanes), "1" against it. Clear day, signs of
# every family, default scenery; the ego drives 25 s from 20 m in, well into the arc.
name: opendrive_curve
seed: 11
duration_s: 25
network:
  opendrive: networks/straight_curve.xodr
ego:
  route: ["-1"]
  depart_speed_mps: 13.89
  max_speed_mps: 13.89
  depart_pos_m: 20
lighting: day
markings: standard
signs:
  - {class: speed_limit_50, edge: "-1", pos_m: 90}
  - {class: bend_left, edge: "-1", pos_m: 220}
  - {class: parking, edge: "-1", pos_m: 160, side: left}
  - {class: stop, edge: "-1", pos_m: 330}
scatter:
  spacing_m: 60
  left_fraction: 0.25
  mix: {prohibition: 3, warning: 3, regulatory: 1, informational: 1}
# Regression guards about 10% under the measured figures (docs/results.md): MHT 0.733 / 0.903,
# 263 counted sign views, GA TPR 0.988 / 0.990, tracked lanes TuSimple 0.968, CULane 0.938,
# lateral error at 20 m median 0.009 m.
expect:
  lanes.mht.recall: {min: 0.66}
  lanes.mht.precision: {min: 0.81}
  signs_gt.views_counted: {min: 237}
  signs.circle.tpr: {min: 0.89}
  signs.triangle.tpr: {min: 0.89}
  signs.fp_per_frame: {max: 0.05}
  # Tracked lanes on the full lanes: TuSimple / CULane measured 0.983 / 0.936 (the ROI's rows,
  # tusimple_roi: 0.968).
  lanes.tusimple.accuracy: {min: 0.88}
  lanes.culane.f1: {min: 0.84}
  lanes.lateral_error_m.20m.median: {max: 0.05}
