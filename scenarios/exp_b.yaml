# Experiment B (docs/experiments.md): box in the bottom-right corner, not aligned (its axis is 45°
# off the aligned direction), goal diagonally top-left, 3.66 m away; stop when the box centroid is
# within 160 px of the goal in the Observer's image, or when it touches the goal.
extends: arena1.yaml

box:
  pose: {x_m: 3.15, y_m: 0.45, theta_deg: 0}

goal:
  pose: {x_m: 0.55, y_m: 3.03, theta_deg: 0}

robots:
  - id: 0
    pose: {x_m: 2.87, y_m: 0.3186, theta_deg: 90}
    top_led: [40, 40, 255]
  - id: 1
    pose: {x_m: 3.43, y_m: 0.3186, theta_deg: 90}
    top_led: [255, 40, 200]

behavior:
  d1d2_threshold_px: 40
  push_min_s: 4
  push_max_s: 6

experiment:
  name: exp_b
  trials: 20
  seed: 2001
  time_limit_s: 600
  stop: {kind: centroid_within_px, within_px: 160, or_touches: true}
  randomise:
    dock_robots_behind_box: true
