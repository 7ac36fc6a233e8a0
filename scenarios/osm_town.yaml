# What it is for: a network imported from OpenStreetMap. networks/town.osm is a small town
# written by hand in OSM XML (a slightly bent secondary main street with two lanes each way,
# residential side streets, one of them one-way, a curved street); netconvert turns it into a
# SUMO net with joined junctions and guessed ramps. The ego drives the main street east through
# three junctions. Real-world edge ids ("1000#0": way 1000, first piece), lane widths from the
# OSM type defaults, mild barrel distortion and JPEG compression as from a dash camera.
name: osm_town
seed: 41
duration_s: 30
network:
  osm: networks/town.osm
ego:
  route: ["1000#0", "1000#1", "1000#2", "1000#3"]
  depart_speed_mps: 11.11
  max_speed_mps: 13.89
  depart_pos_m: 10
  depart_lane: 0
camera:
  k1: -0.04
  k2: 0.005
lighting: day
markings: standard
signs:
  - {class: speed_limit_50, edge: "1000#0", pos_m: 60}
  - {class: stop, edge: "1000#0", pos_m: 110}
  - {class: parking, edge: "1000#1", pos_m: 70, side: left}
  - {class: bend_left, edge: "1000#1", pos_m: 150}
scatter:
  spacing_m: 60
  left_fraction: 0.25
traffic:
  vehicles_per_km: 8
scenery:
  building_density: 0.7
  tree_density: 0.4
sensor:
  jpeg_quality: 80
  vignetting: 0.2
# Regression thresholds, about 10% under what this scenario measured when they were set
# (MHT recall 0.332, precision 0.726; see docs/results.md, "Scenario library").
expect:
  lanes.mht.recall: {min: 0.29}
  lanes.mht.precision: {min: 0.65}
  signs_gt.views_counted: {min: 157}
  # GA sign detector (ades run, signs.*): guards 10% under 0.500 / 0.758.
  signs.circle.tpr: {min: 0.45}
  signs.triangle.tpr: {min: 0.68}
