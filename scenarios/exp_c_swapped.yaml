# Experiment C swapped (docs/experiments.md: "some trials swap box and goal"): the box in the far
# corner of Arena 2, not aligned (45°), the goal at the camera's end; otherwise exactly Experiment
# C.
extends: exp_c.yaml

box:
  pose: {x_m: 5.956, y_m: 0.65, theta_deg: -45}

goal:
  pose: {x_m: 0.456, y_m: 1.219, theta_deg: 0}

# Docked on the box's +x side (away from the goal), facing it; the placement re-docks them.
robots:
  - id: 0
    pose: {x_m: 5.851, y_m: 0.941, theta_deg: -135}
    top_led: [40, 40, 255]
  - id: 1
    pose: {x_m: 6.247, y_m: 0.545, theta_deg: -135}
    top_led: [255, 40, 200]

experiment:
  name: exp_c_swapped
  seed: 3101
