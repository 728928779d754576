# Experiment A (SPEC §6): box near the bottom edge, already aligned (its long side faces the
# goal), goal about 10 ft straight ahead (3.00 m centre to centre: the goal must fit inside
# the 3.353 m arena); stop when the box touches the goal. A used a low Δτ (more aligning).
extends: arena1.yaml

box:
  mass_kg: 0.6            # calibrated (was 0.35): one robot alone barely moves it
  pose: {x_m: 1.829, y_m: 0.25, theta_deg: 0}

goal:
  pose: {x_m: 1.829, y_m: 3.25, theta_deg: 0}

# Docked behind the box (the −y side), facing it, one towards each end.
robots:
  - id: 0
    pose: {x_m: 1.549, y_m: 0.1186, theta_deg: 90}
    top_led: [40, 40, 255]
  - id: 1
    pose: {x_m: 2.109, y_m: 0.1186, theta_deg: 90}
    top_led: [255, 40, 200]

behavior:
  push_speed_mps: 0.03     # calibrated (was 0.06)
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

floor:
  box_mu: 0.45            # calibrated (was 0.35)

robot_model:
  wheel_speed_noise_frac: 0.12  # calibrated (was 0.02): real robots drift apart when pushing

observer:
  rate_hz: 2               # 1920×1080 frames are the loop's main cost; see docs/calibration.md
