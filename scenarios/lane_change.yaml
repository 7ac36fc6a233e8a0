# Ego manoeuvres for the lane trackers: 20 s on the straight 2+2-lane road (two 3.5 m lanes per
# direction, 1500 m), clear day, no traffic. Format: docs/scenario_format.md (ego.maneuvers).
# What it is for: lane markings that move across the image because the ego moves, not the
# road. The ego changes to the left lane, slows down, drifts sideways inside that lane and back,
# and changes back to the right lane; each time the dashed line between the two lanes passes
# under the camera and must keep its track identity while its role flips from the ego lane's
# left boundary to its right boundary and back (tests/harness/test_lane_change.cpp checks that
# frame by frame). Signs of all four families stand along the stretch driven.
# The lane line is painted in long dashes (6 m, 2 m gaps): with the standard 3 m / 5 m at
# 50 km/h the MHT sees the dashed line in only about a third of the frames, in bursts of 5-12
# frames, and the HMM starts a new track for nearly every dash, so identity would be lost in
# straight driving already and the test could not tell anything about the crossings (measured,
# see test_lane_change.cpp).
name: lane_change
seed: 61
duration_s: 20
network:
  nodes: networks/straight_4lane.nod.xml
  edges: networks/straight_4lane.edg.xml
ego:
  route: [E0]
  depart_speed_mps: 13.89
  max_speed_mps: 13.89
  depart_pos_m: 20
  depart_lane: 0
  # Times are s after frame 0. Lane 0 is the right lane, lane 1 the left one (next to the
  # solid centre line).
  maneuvers:
    - {at_s: 3, change_lane: left, duration_s: 3}        # 3-6 s, over the dashed line
    - {at_s: 8, speed_mps: 10, accel_duration_s: 2}      # 50 -> 36 km/h over 8-10 s
    - {at_s: 9.5, drift_m: 0.6, duration_s: 2}           # 0.6 m toward the centre line
    - {at_s: 12, drift_m: 0, duration_s: 2}              # and back to the lane centre
    - {at_s: 14.5, change_lane: right, duration_s: 3}    # 14.5-17.5 s, back over the line
lighting: day
markings: {dash_length_m: 6, gap_length_m: 2}
# The ego drives from 20 m to about 260 m along E0; these stand in that stretch.
signs:
  - {class: speed_limit_50, edge: E0, pos_m: 70}
  - {class: bend_left, edge: E0, pos_m: 120, side: left}
  - {class: stop, edge: E0, pos_m: 170}
  - {class: parking, edge: E0, pos_m: 230}
scenery:
  building_density: 0.3
  tree_density: 0.25
  building_height_m: [6, 12]
  building_setback_m: [6, 12]
# Regression thresholds, about 10% under what this scenario measured when they were set
# (MHT recall 0.598, precision 0.985; lanes.tracked, the robust MHT + HMM, recall 0.724 and
# TuSimple accuracy 0.951; 101 counted sign views, GA circles 29/29).
expect:
  lanes.mht.recall: {min: 0.54}
  lanes.mht.precision: {min: 0.89}
  lanes.tracked.recall: {min: 0.65}
  # Tracked lanes on the full lanes: TuSimple measured 0.973 (the ROI's rows, tusimple_roi: 0.950).
  lanes.tusimple.accuracy: {min: 0.88}
  signs_gt.views_counted: {min: 91}
  signs.circle.tpr: {min: 0.9}
