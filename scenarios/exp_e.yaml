# Experiment E (docs/experiments.md): one robot at a random position and heading must find the box
# (SEARCH, APPROACH, GO AROUND BOX) and dock on the side away from the goal; the Observer
# tracks its top LED for the heading probe. Stop when it is docked on the correct side.
extends: arena1.yaml

box:
  pose: {x_m: 1.829, y_m: 1.40, theta_deg: 0}

goal:
  pose: {x_m: 1.829, y_m: 3.00, theta_deg: 0}

robots:
  - id: 0
    pose: {x_m: 0.50, y_m: 0.50, theta_deg: 45}
    top_led: [40, 40, 255]

behavior:
  d1d2_threshold_px: 40

experiment:
  name: exp_e
  trials: 15
  seed: 5001
  time_limit_s: 600
  stop: {kind: robot_docked}
  randomise:
    robot_x_m: [0.20, 3.45]
    robot_y_m: [0.20, 3.15]
    robot_theta_deg: [-180, 180]
    dock_robots_behind_box: false
    min_clearance_m: 0.05
