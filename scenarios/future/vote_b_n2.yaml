# Issue 17, item 2 (docs/future-work.md): Experiment B with a box 1.5 times as long (49.5 in,
# the same cardboard: 1.5 times the mass), pushed by two robots. The base of vote_b_n3/n4: the
# same box for every robot count, so the count is what changes. Run with
# --set behavior.push_vote_k=K (the default 0 is the thesis's rule: every peer WAITING).
extends: ../exp_b.yaml

box:
  # Moved 0.30 m left of exp_b's box so the longer box keeps its clearance to the right wall:
  # 3.46 m to the goal (B: 3.66 m), its axis 42° off the aligned direction (B: 45°).
  pose: {x_m: 2.85, y_m: 0.45, theta_deg: 0}
  length_m: 1.257
  mass_kg: 0.9

# The robots are docked by rule along the face away from the goal (experiment.randomise.
# dock_robots_behind_box, trial placement); these poses are unused.
robots:
  - id: 0
    pose: {x_m: 1.3, y_m: 0.3186, theta_deg: 90}
    top_led: [40, 40, 255]
  - id: 1
    pose: {x_m: 2.3, y_m: 0.3186, theta_deg: 90}
    top_led: [255, 40, 200]

observer:
  # Robots 2 and 3 (vote_*_n3, vote_*_n4): yellow and cyan LEDs, hues clear of red, green, blue
  # and magenta.
  robot_colours:
    2: {h_min: 18, h_max: 35, s_min: 120, s_max: 255, v_min: 70, v_max: 255}
    3: {h_min: 88, h_max: 100, s_min: 120, s_max: 255, v_min: 70, v_max: 255}

experiment:
  name: vote_b_n2
