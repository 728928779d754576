# Experiment C (docs/experiments.md), Arena 2: box in the corner near the camera, not aligned (45°),
# goal across the room at the far end; red cubes on the box's ends instead of patches; stop when the
# box centroid is within 40 px of the goal in the Observer's image.
extends: arena2.yaml

box:
  pose: {x_m: 0.75, y_m: 0.65, theta_deg: 45}
  markers:
    kind: cube
    size_m: 0.114

goal:
  pose: {x_m: 6.25, y_m: 1.219, theta_deg: 0}

# Docked on the box's −x side (away from the goal), facing it.
robots:
  - id: 0
    pose: {x_m: 0.855, y_m: 0.941, theta_deg: -45}
    top_led: [40, 40, 255]
  - id: 1
    pose: {x_m: 0.459, y_m: 0.545, theta_deg: -45}
    top_led: [255, 40, 200]

behavior:
  d1d2_threshold_px: 30
  push_min_s: 4
  push_max_s: 6

experiment:
  name: exp_c
  trials: 10
  seed: 3001
  time_limit_s: 900
  stop: {kind: centroid_within_px, within_px: 40, or_touches: false}
  randomise:
    dock_robots_behind_box: true
