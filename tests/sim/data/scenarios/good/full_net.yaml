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
lighting:
  preset: dusk
  sun_azimuth_deg: 300
  fog_density: 0.02
  rain: 0.5
markings:
  preset: yellow_centre
  line_width_m: 0.2
  dash_length_m: 4
  gap_length_m: 8
  centre_dashed: true
sumo:
  step_length_s: 0.05
