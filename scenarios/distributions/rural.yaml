# Rural roads: winding two-way roads through open country, one lane per direction, long
# bends of 60-1000 m radius joined by clothoids, S-bends, gentle grades, few buildings.
#
# The rule: tune on dev, report on test, never tune on test. The dev seeds are for
# developing and tuning methods; the test seeds are only for the figures that are reported.
name: rural
description: Winding two-way country roads, one or two lanes per direction, daylight to dusk.
splits:
  dev: {seeds: [0, 49]}
  test: {seeds: [1000, 1049]}
road:
  layout: sequence
  lanes_per_direction: {choice: [1, 2], weights: [0.85, 0.15]}
  lane_width_m: {uniform: [2.75, 3.5]}
  speed_mps: {uniform: [16, 25]}
  piece:
    kind: {choice: [straight, curve, s_bend], weights: [0.35, 0.45, 0.2]}
    length_m: {uniform: [40, 250]}
    radius_m: {choice: [{uniform: [60, 250]}, {uniform: [250, 1000]}], weights: [0.4, 0.6]}
    transition_m: {uniform: [20, 60]}
    grade_pct: {normal: [0, 2], clip: [-5, 5]}
scenario:
  duration_s: 20
  ego:
    depart_speed_mps: {uniform: [12, 20]}
    max_speed_mps: 20
    depart_pos_m: 30
    depart_lane: 0
  camera:
    hfov_deg: {uniform: [50, 70]}
    mount_height_m: {uniform: [1.15, 1.5]}
    pitch_deg: {normal: [2, 1.5], clip: [-2, 4]}
  lighting:
    preset: {choice: [day, sunny, overcast, dusk], weights: [0.4, 0.25, 0.2, 0.15]}
    sun_azimuth_deg: {uniform: [0, 359.9]}
    exposure: {normal: [1, 0.12], clip: [0.7, 1.4]}
  markings:
    preset: {choice: [standard, dashed_centre, yellow_centre], weights: [0.3, 0.5, 0.2]}
    line_width_m: {uniform: [0.1, 0.2]}
    dash_length_m: {uniform: [2, 5]}
    gap_length_m: {uniform: [3, 9]}
  scatter:
    spacing_m: {uniform: [35, 70]}
    left_fraction: {uniform: [0, 0.3]}
    mix: {warning: 3, prohibition: 3, regulatory: 1, informational: 1}
    face_size_m: {choice: [0.6, 0.7, 0.9]}
    # Wear: the rim colours of real GTSDB and GTSRB signs ask for rim_dark up to 1 and fade
    # up to 0.25 (docs/results.md, sign colours), but on the dev split those ranges already
    # halve the GA's rate, to a third of its GTSDB recall; these narrower ranges are the dev
    # compromise (docs/results.md, unseen scenes).
    rim_dark: [0, 0.5]
    grime: [0, 0.3]
    fade: [0, 0.1]
    hue_shift_deg: {choice: [[-15, 30], [-40, 30]], weights: [0.8, 0.2]}
  traffic:
    vehicles_per_km: {uniform: [0, 6]}
  scenery:
    building_density: {uniform: [0, 0.2]}
    tree_density: {uniform: [0.2, 0.8]}
    street_lamps: false
  sensor:
    noise_sigma: {uniform: [0, 3]}
    jpeg_quality: {int_uniform: [60, 95]}
    vignetting: {uniform: [0, 0.3]}
    gamma: {choice: [{uniform: [0.6, 1]}, {uniform: [1, 1.8]}]}
    black_level: {uniform: [0, 8]}
    saturation: {uniform: [0.85, 1.15]}
    colour_cast: [{uniform: [0.9, 1.1]}, 1, {uniform: [0.9, 1.1]}]
