# What it is for: low sun ahead. The ego drives west (-E0) into the dusk sun (8 deg up, azimuth
# 260): glare near the horizon, warm colour cast, long shadows from the roadside thrown toward
# the camera, and street lamps and low beams at half strength. Straight two-way road.
name: dusk
seed: 17
duration_s: 25
network:
  nodes: networks/straight_2lane.nod.xml
  edges: networks/straight_2lane.edg.xml
ego:
  route: ["-E0"]
  depart_speed_mps: 13.89
  max_speed_mps: 13.89
  depart_pos_m: 20
lighting: dusk
markings: standard
signs:
  - {class: speed_limit_50, edge: "-E0", pos_m: 80}
  - {class: bend_left, edge: "-E0", pos_m: 150}
  - {class: parking, edge: "-E0", pos_m: 220, side: left}
  - {class: stop, edge: "-E0", pos_m: 300}
scatter:
  spacing_m: 70
  left_fraction: 0.2
scenery:
  building_density: 0.4
  tree_density: 0.5
# Regression thresholds, about 10% under what this scenario measured when they were set
# (MHT recall 0.000, precision undefined: no detections; see docs/results.md, "Scenario library").
# The MHT finds no marking here (Table 3.2's fixed thresholds, thesis Section 6), so the
# thresholds guard the ground truth the world provides instead.
expect:
  lanes.gt_boundaries: {min: 2022}
  signs_gt.views_counted: {min: 255}
  # GA sign detector (ades run, signs.*): Eq. 4.3 finds no sign here (0 of 141); the guard is on false positives.
  signs.fp_per_frame: {max: 0.05}
