# What it is for: darkness. No sun, a trace of sky light; the road is lit by the ego's low
# beams and by street lamps every 30 m (alternating sides), so lane lines fade in and out
# between lamp pools; signs and paint return the beams (retroreflection). Oncoming vehicles
# bring their own lights. The sensor runs at high gain: more noise. Straight two-way road.
name: night
seed: 19
duration_s: 25
network:
  nodes: networks/straight_2lane.nod.xml
  edges: networks/straight_2lane.edg.xml
ego:
  route: [E0]
  depart_speed_mps: 13.89
  max_speed_mps: 13.89
  depart_pos_m: 20
lighting: night
markings: standard
signs:
  - {class: speed_limit_50, edge: E0, pos_m: 70}
  - {class: bend_left, edge: E0, pos_m: 140}
  - {class: stop, edge: E0, pos_m: 210, side: left}
  - {class: parking, edge: E0, pos_m: 280}
scatter:
  spacing_m: 70
  left_fraction: 0.2
traffic:
  vehicles_per_km: 4
scenery:
  building_density: 0.4
  tree_density: 0.3
  street_lamps: true
  lamp_spacing_m: 30
sensor:
  gain: 4
  noise_sigma: 2
  shot_noise: 1
  auto_exposure: true
# Regression thresholds, about 10% under what this scenario measured when they were set
# (MHT recall 0.446, precision 0.447; see docs/results.md, "Scenario library").
expect:
  lanes.mht.recall: {min: 0.4}
  lanes.mht.precision: {min: 0.4}
  signs_gt.views_counted: {min: 232}
  # GA sign detector (ades run, signs.*): guard 10% under 0.438 (triangles: 2 of 32, not guarded).
  signs.circle.tpr: {min: 0.39}
  signs.fp_per_frame: {max: 0.05}
