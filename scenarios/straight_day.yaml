# The default scenario: 30 s on a straight two-way road (one 3.5 m lane per direction, 2000 m),
# clear day, standard white markings. Format: docs/scenario_format.md.
# What it is for: the baseline every other scenario is compared with. Lane detection on the
# easiest road must stay near perfect (expect 0.95). Signs of all four families stand along it,
# placed by hand and scattered; the roadside scenery is kept low and set back so that its
# shadows (day sun from the south-east) stay off the carriageway.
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
# The ego drives from 20 m to about 437 m along E0; these stand in that stretch.
signs:
  - {class: speed_limit_50, edge: E0, pos_m: 90}
  - {class: bend_left, edge: E0, pos_m: 170, face_size_m: 0.9}
  - {class: parking, edge: E0, pos_m: 250, side: left}
  - {class: stop, edge: E0, pos_m: 330}
  - {class: speed_limit_50, edge: "-E0", pos_m: 1650}  # for oncoming traffic: seen edge-on
# Dense scatter, weighted to the detector's targets (red-rimmed circles and triangles), so the
# sign scores rest on some twenty target signs rather than three.
scatter:
  spacing_m: 25
  left_fraction: 0.25
  mix: {prohibition: 3, warning: 3, regulatory: 1, informational: 1}
scenery:
  building_density: 0.3
  tree_density: 0.25
  building_height_m: [6, 12]
  building_setback_m: [6, 12]
# Regression thresholds on metrics.json values; `ades run` exits 3 when one fails.
expect:
  lanes.mht.recall: {min: 0.95}
  lanes.mht.precision: {min: 0.95}
  signs_gt.views_counted: {min: 523}
  # GA sign detector (ades run, signs.*): the targets set for the thesis' detector (not guards
  # under a measurement).
  signs.circle.tpr: {min: 0.95}
  signs.triangle.tpr: {min: 0.9}
  signs.fp_per_frame: {max: 0.05}
  # Classification by models/default.model (grid+backprop; ades run loads it by default), on
  # the GA's properly detected signs: measured 0.120 / 0.026 / 0.079.
  classification.circle.error_rate: {max: 0.15}
  classification.triangle.error_rate: {max: 0.05}
  classification.overall.error_rate: {max: 0.10}
  # Tracked lanes (lanes.tracked_method: the MHT with robustMhtParams(), then the HMM), by
  # TuSimple and CULane rules on the full lanes: measured 0.996 / 0.979 (the ROI's rows,
  # tusimple_roi: 0.993), lateral error at 20 m median 0.004 m.
  lanes.tusimple.accuracy: {min: 0.95}
  lanes.culane.f1: {min: 0.93}
  lanes.lateral_error_m.20m.median: {max: 0.05}
