# What it is for: a tunnel and the exposure swings at its portals. A 300 m tunnel covers E0
# from 100 m to 400 m (and the opposite lane) on the straight two-way road; the ego enters it
# about 6 s after departing and leaves about 27 s in, so both the dark-adaptation at the entry
# and the over-exposure at the exit are inside the 30 s. Daylight outside; tunnel lamps and low
# beams on; auto exposure with a 0.8 s lag. Signs before, inside and after the tunnel.
name: tunnel
seed: 23
duration_s: 30
network:
  nodes: networks/straight_2lane.nod.xml
  edges: networks/straight_2lane.edg.xml
ego:
  route: [E0]
  depart_speed_mps: 13.89
  max_speed_mps: 13.89
  depart_pos_m: 20
lighting:
  preset: day
  lamp_intensity: 1
  headlight_intensity: 1
markings: standard
tunnels:
  - {edge: E0, start_m: 100, end_m: 400}
signs:
  - {class: speed_limit_50, edge: E0, pos_m: 60}
  - {class: bend_left, edge: E0, pos_m: 80, side: left}
  - {class: stop, edge: E0, pos_m: 250, lateral_offset_m: 0.3}
  - {class: parking, edge: E0, pos_m: 420}
scatter:
  spacing_m: 90
scenery:
  building_density: 0.3
  tree_density: 0.6
sensor:
  auto_exposure: true
  auto_exposure_tau_s: 0.8
# Regression thresholds, about 10% under what this scenario measured when they were set
# (MHT recall 0.941, precision 0.945; see docs/results.md, "Scenario library").
expect:
  lanes.mht.recall: {min: 0.84}
  lanes.mht.precision: {min: 0.85}
  signs_gt.views_counted: {min: 105}
  # GA sign detector (ades run, signs.*): guards 10% under 0.969 / 1.000.
  signs.circle.tpr: {min: 0.87}
  signs.triangle.tpr: {min: 0.9}
