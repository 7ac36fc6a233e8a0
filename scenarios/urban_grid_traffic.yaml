# What it is for: a city block grid with traffic. netgenerate builds a 4 x 4 grid of 200 m
# blocks, two 3.2 m lanes per direction, priority junctions; the ego drives straight east
# across two junctions (A1B1 -> B1C1 -> C1D1) among 15 vehicles per km of lane, some of them
# trucks, which hide lane lines and signs. Buildings line the blocks densely; signs of every
# family are scattered along the route, with a stop sign at each junction approach.
name: urban_grid_traffic
seed: 11
duration_s: 30
network:
  netgenerate:
    type: grid
    options:
      grid.number: 4
      grid.length: 200
      default.lanenumber: 2
      default.lanewidth: 3.2
      default-junction-type: priority
      no-turnarounds: true
ego:
  route: [A1B1, B1C1, C1D1]
  depart_speed_mps: 11.11
  max_speed_mps: 13.89
  depart_pos_m: 15
  depart_lane: 0
lighting: day
markings: standard
signs:
  - {class: speed_limit_50, edge: A1B1, pos_m: 60}
  - {class: parking, edge: A1B1, pos_m: 110, side: left}
  - {class: stop, edge: A1B1, pos_m: 170}
  - {class: bend_left, edge: B1C1, pos_m: 80}
  - {class: stop, edge: B1C1, pos_m: 170}
scatter:
  spacing_m: 50
  left_fraction: 0.25
traffic:
  vehicles_per_km: 15
  truck_fraction: 0.15
  red_fraction: 0.15
scenery:
  building_density: 0.8
  tree_density: 0.4
  lamp_spacing_m: 30
# Regression thresholds, about 10% under what this scenario measured when they were set
# (MHT recall 0.156, precision 0.3; see docs/results.md, "Scenario library").
expect:
  lanes.mht.recall: {min: 0.14}
  lanes.mht.precision: {min: 0.26}
  signs_gt.views_counted: {min: 131}
  # GA sign detector (ades run, signs.*): guard 10% under 0.970.
  signs.circle.tpr: {min: 0.87}
  # Tracked lanes (lanes.tracked_method: the MHT with robustMhtParams(), then the HMM), by
  # TuSimple and CULane rules on the full lanes: measured 0.954 / 0.872 (the ROI's rows,
  # tusimple_roi: 0.846), lateral error at 20 m median 0.023 m.
  lanes.tusimple.accuracy: {min: 0.86}
  lanes.culane.f1: {min: 0.82}
  lanes.lateral_error_m.20m.median: {max: 0.05}
