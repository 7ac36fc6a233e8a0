# What it is for: rain. Dim grey light, a wet road (rain 1: reflections, lower paint contrast),
# light haze, low beams on, some spray-making traffic in the neighbouring lanes, and a little
# motion blur (10 ms exposure). Straight road, two lanes per direction; the ego keeps the
# right lane.
name: rain
seed: 31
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
lighting: rain
markings: standard
signs:
  - {class: speed_limit_50, edge: E0, pos_m: 70}
  - {class: bend_left, edge: E0, pos_m: 140}
  - {class: parking, edge: E0, pos_m: 210, side: left}
  - {class: stop, edge: E0, pos_m: 280}
scatter:
  spacing_m: 70
  left_fraction: 0.2
traffic:
  vehicles_per_km: 10
scenery:
  building_density: 0.5
  tree_density: 0.4
sensor:
  noise_sigma: 1.5
  exposure_time_s: 0.01
# Regression thresholds, about 10% under what this scenario measured when they were set
# (MHT recall 0.000, precision undefined: no detections; see docs/results.md, "Scenario library").
# The MHT finds no marking here (Table 3.2's fixed thresholds, thesis Section 6), so the
# thresholds guard the ground truth the world provides instead.
expect:
  lanes.gt_boundaries: {min: 3263}
  signs_gt.views_counted: {min: 189}
  # GA sign detector (ades run, signs.*): guards 10% under 0.984 / 0.981.
  signs.circle.tpr: {min: 0.88}
  signs.triangle.tpr: {min: 0.88}
