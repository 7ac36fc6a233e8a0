# Every key given, with values different from the defaults.
name: full-net_1
seed: 4294967295
duration_s: 12.5
network:
  net: ../networks/tiny.net.xml
ego:
  route: [E0, "-E0"]
  depart_speed_mps: 5
  max_speed_mps: 20.5
  depart_pos_m: 7.25
  depart_lane: 1
camera:
  resolution: [512, 288]
  hfov_deg: 75
  mount_height_m: 1.6
  pitch_deg: -2.5
  forward_offset_m: -2
  lateral_offset_m: 0.4
  k1: -0.12
  k2: 0.03
lighting:
  preset: dusk
  sun_azimuth_deg: 300
  fog_density: 0.02
  rain: 0.5
  shadows: false
  headlight_intensity: 0.8
  lamp_intensity: 1.5
  retroreflection: 2
markings:
  preset: yellow_centre
  line_width_m: 0.2
  dash_length_m: 4
  gap_length_m: 8
  centre_dashed: true
signs:
  - class: speed_limit_50
    edge: E0
    pos_m: 40
    side: left
    lateral_offset_m: 1.2
    mount_height_m: 2.5
    yaw_deg: -10
    face_size_m: 0.9
    fade: 0.3
    tilt_deg: 5
  - {class: speed_limit_50, edge: "-E0", pos_m: 10}
scatter:
  enabled: true
  spacing_m: 45
  mix: {warning: 2, speed_limit_50: 0.5, informational: 0}
  face_size_m: 0.6
  left_fraction: 0.25
traffic:
  vehicles_per_km: 12
  truck_fraction: 0.2
  red_fraction: 0.5
scenery:
  enabled: false
  building_density: 0.8
  tree_density: 0.1
  sidewalks: false
  street_lamps: false
  lamp_spacing_m: 50
  building_colours: [[0.7, 0.1, 0.1], [0.5, 0.5, 0.5]]
  building_height_m: [10, 40]
  building_setback_m: [1, 3]
tunnels:
  - {edge: E0, start_m: 20, end_m: 60}
sensor:
  noise_sigma: 3
  shot_noise: 0.5
  gain: 2
  exposure_time_s: 0.01
  vignetting: 0.3
  auto_exposure: true
  auto_exposure_tau_s: 1.5
  jpeg_quality: 80
sumo:
  step_length_s: 0.05
methods: [mht_robust_hmm, mht, peer]
