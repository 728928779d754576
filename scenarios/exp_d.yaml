# Experiment D (docs/experiments.md): box pose (position and heading) and goal position drawn at
# random for each trial, box in the lower part and goal in the upper part of Arena 1; stop as in B.
# The poses below are only the defaults the randomisation replaces.
extends: arena1.yaml

box:
  pose: {x_m: 1.829, y_m: 0.70, theta_deg: 0}

goal:
  pose: {x_m: 1.829, y_m: 2.90, theta_deg: 0}

robots:
  - id: 0
    pose: {x_m: 1.549, y_m: 0.5686, theta_deg: 90}
    top_led: [40, 40, 255]
  - id: 1
    pose: {x_m: 2.109, y_m: 0.5686, theta_deg: 90}
    top_led: [255, 40, 200]

behavior:
  d1d2_threshold_px: 40
  push_min_s: 4
  push_max_s: 6

experiment:
  name: exp_d
  trials: 15
  seed: 4001
  time_limit_s: 600
  stop: {kind: centroid_within_px, within_px: 160, or_touches: true}
  randomise:
    box_x_m: [0.70, 2.95]
    box_y_m: [0.45, 1.30]
    box_theta_deg: [-45, 45]
    goal_x_m: [0.40, 3.25]
    goal_y_m: [2.40, 3.15]
    dock_robots_behind_box: true
    min_clearance_m: 0.05
