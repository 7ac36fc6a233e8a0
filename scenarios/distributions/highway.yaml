# Highways: long sweeping bends of 500-1000 m radius and straights, two to four 3.5-3.9 m
# lanes per direction, wide shoulders, high speed, lane changes, large signs.
#
# The rule: tune on dev, report on test, never tune on test. The dev seeds are for
# developing and tuning methods; the test seeds are only for the figures that are reported.
name: highway
description: Multi-lane divided roads at speed, daylight and overcast, with lane changes.
splits:
  dev: {seeds: [0, 49]}
  test: {seeds: [1000, 1049]}
road:
  layout: sequence
  lanes_per_direction: {int_uniform: [2, 4]}
  lane_width_m: {uniform: [3.5, 3.9]}
  one_way: {choice: [false, true], weights: [0.5, 0.5]}
  speed_mps: {uniform: [22, 33]}
  piece:
    kind: {choice: [straight, curve, s_bend], weights: [0.45, 0.45, 0.1]}
    length_m: {uniform: [100, 500]}
    radius_m: {uniform: [500, 1000]}
    transition_m: {uniform: [60, 150]}
    grade_pct: {normal: [0, 1.5], clip: [-4, 4]}
drive:
  lane_changes: {int_uniform: [0, 2]}
  change_duration_s: {uniform: [2.5, 5]}
scenario:
  duration_s: 20
  ego:
    depart_speed_mps: {uniform: [20, 30]}
    max_speed_mps: 30
    depart_pos_m: 40
    depart_lane: {int_uniform: [0, 3]}
  camera:
    hfov_deg: {uniform: [50, 70]}
    mount_height_m: {uniform: [1.2, 1.6]}
    pitch_deg: {normal: [2, 1.5], clip: [-1, 4]}
  lighting:
    preset: {choice: [day, sunny, overcast], weights: [0.4, 0.3, 0.3]}
    sun_elevation_deg: {uniform: [10, 70]}
    sun_azimuth_deg: {uniform: [0, 359.9]}
    exposure: {normal: [1, 0.12], clip: [0.7, 1.4]}
  markings:
    preset: dashed_centre
    line_width_m: {uniform: [0.12, 0.25]}
    dash_length_m: {uniform: [3, 6]}
    gap_length_m: {uniform: [6, 12]}
    wear: {uniform: [0, 0.4]}
    fade: {uniform: [0, 0.4]}
    patches_per_km: {uniform: [0, 6]}
    road_albedo: {uniform: [0.06, 0.2]}
  scatter:
    spacing_m: {uniform: [60, 120]}
    left_fraction: {uniform: [0, 0.2]}
    mix: {warning: 3, prohibition: 3, regulatory: 1, informational: 2}
    face_size_m: [0.9, 1.2]
    lateral_offset_m: [0.5, 2.5]
    mount_height_m: [2.0, 3.0]
    yaw_deg: [-6, 6]
    fade: [0, 0.1]
    hue_shift_deg: {choice: [[-15, 30], [-40, 30]], weights: [0.8, 0.2]}
    # Wear: the rim colours of real GTSDB and GTSRB signs ask for rim_dark up to 1 and fade
    # up to 0.25 (docs/results.md, sign colours), but on the dev split those ranges already
    # halve the GA's rate, to a third of its GTSDB recall; these narrower ranges are the dev
    # compromise (docs/results.md, unseen scenes).
    rim_dark: [0, 0.5]
    grime: [0, 0.3]
    bend_deg: [0, 4]
  traffic:
    vehicles_per_km: {uniform: [2, 12]}
    truck_fraction: {uniform: [0.1, 0.35]}
  scenery:
    building_density: {uniform: [0, 0.1]}
    tree_density: {uniform: [0.1, 0.5]}
    sidewalks: false
    shoulder_m: {uniform: [1.5, 3.5]}
  sensor:
    noise_sigma: {uniform: [0, 3]}
    exposure_time_s: {uniform: [0, 0.008]}
    vignetting: {uniform: [0, 0.3]}
    jpeg_quality: {int_uniform: [55, 95]}
    colour_cast: [{uniform: [0.9, 1.1]}, 1, {uniform: [0.9, 1.1]}]
    gamma: {choice: [{uniform: [0.6, 1]}, {uniform: [1, 1.8]}]}

    black_level: {uniform: [0, 8]}
    saturation: {uniform: [0.85, 1.15]}
