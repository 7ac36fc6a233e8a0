# straight_day with every target sign worn (no hand-placed signs, no expect): the wear and
# sensor ranges that docs/results.md "Sign colours, real and rendered" measured; gamma 1.0 here,
# the measurement also ran it with gamma 0.7 and 1.4. Format: docs/scenario_format.md.
name: worn_g10
seed: 42
duration_s: 30
network:
  nodes: ../../scenarios/networks/straight_2lane.nod.xml
  edges: ../../scenarios/networks/straight_2lane.edg.xml
ego:
  route: [E0]
  depart_speed_mps: 13.89
  max_speed_mps: 13.89
  depart_pos_m: 20
  depart_lane: 0
lighting: day
markings: standard
# The ego drives from 20 m to about 437 m along E0; these stand in that stretch.
# Dense scatter, weighted to the detector's targets (red-rimmed circles and triangles), so the
# sign scores rest on some twenty target signs rather than three.
scatter:
  spacing_m: 25
  left_fraction: 0.25
  mix: {prohibition: 3, warning: 3, regulatory: 1, informational: 1}
  rim_dark: [0, 1]
  grime: [0, 0.5]
  fade: [0, 0.25]
  hue_shift_deg: [-15, 30]
sensor:
  gamma: 1.0
  black_level: 4
scenery:
  building_density: 0.3
  tree_density: 0.25
  building_height_m: [6, 12]
  building_setback_m: [6, 12]
# Regression thresholds on metrics.json values; `ades run` exits 3 when one fails.
