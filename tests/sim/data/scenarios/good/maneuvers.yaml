# Ego manoeuvres: every action with and without its options.
name: maneuvers
seed: 3
duration_s: 20
network: {nodes: ../networks/tiny.nod.xml, edges: ../networks/tiny.edg.xml}
ego:
  route: [E0]
  max_speed_mps: 15
  depart_lane: 1
  maneuvers:
    - {at_s: 0, speed_mps: 10}
    - {at_s: 1.5, change_lane: left}
    - {at_s: 6, change_lane: right, duration_s: 4.5}
    - {at_s: 6, drift_m: -0.4}
    - at_s: 12
      drift_m: 0.25
      duration_s: 2
    - {at_s: 14, speed_mps: 15, accel_duration_s: 3}
    - {at_s: 18, change_lane: right}
