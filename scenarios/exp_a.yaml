# Experiment A (docs/experiments.md): box near the bottom edge, already aligned (its long side faces
# the goal), goal about 10 ft straight ahead (3.00 m centre to centre: the goal must fit inside the
# 3.353 m arena); stop when the box touches the goal. A used a low Δτ (more aligning).
extends: arena1.yaml

box:
  pose: {x_m: 1.829, y_m: 0.25, theta_deg: 0}

goal:
  pose: {x_m: 1.829, y_m: 3.25, theta_deg: 0}

# Docked behind the box (the −y side), facing it, one towards each end: 5.0 cm from the wall
# (the clearance) and 2.6 mm from the box. Used only with dock_robots_behind_box off; A docks
# its robots by rule (trial placement), so these do not move its trials.
robots:
  - id: 0
    pose: {x_m: 1.549, y_m: 0.1206, theta_deg: 90}
    top_led: [40, 40, 255]
  - id: 1
    pose: {x_m: 2.109, y_m: 0.1206, theta_deg: 90}
    top_led: [255, 40, 200]

behavior:
  d1d2_threshold_px: 20
  push_min_s: 4
  push_max_s: 6

experiment:
  name: exp_a
  trials: 20
  seed: 1001
  time_limit_s: 600
  stop: {kind: box_touches_goal}
  randomise:
    dock_robots_behind_box: true
