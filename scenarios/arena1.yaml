# Arena 1 of the thesis: 12 × 11 ft (3.658 × 3.353 m). The Observer's webcam hangs near the
# ceiling (9.5 ft = 2.90 m) beyond the arena's bottom-left corner, looking diagonally across,
# so the floor appears as a warped quadrilateral (near edge at the image bottom).
# World frame: origin at the bottom-left corner, x along the 12 ft side, y along the 11 ft side.
extends: lab.yaml

arena:
  name: arena1
  width_m: 3.658
  length_m: 3.353
  walls: true
  wall_height_m: 0.10

floor:
  # The floor is not uniform: a sticky worn region in the top-right corner and one pit.
  patches:
    - area: {x_min_m: 2.90, y_min_m: 2.60, x_max_m: 3.658, y_max_m: 3.353}
      mu: 0.50
  bumps:
    - centre: {x_m: 0.30, y_m: 1.70}
      radius_m: 0.03
      hold_force_n: 2.0

# Default placements (experiments override them): box mid-bottom, goal near the top,
# robots docked behind the box.
box:
  pose: {x_m: 1.829, y_m: 0.60, theta_deg: 0}

goal:
  pose: {x_m: 1.829, y_m: 2.90, theta_deg: 0}

robots:
  - id: 0
    pose: {x_m: 1.549, y_m: 0.4686, theta_deg: 90}
    top_led: [40, 40, 255]
  - id: 1
    pose: {x_m: 2.109, y_m: 0.4686, theta_deg: 90}
    top_led: [255, 40, 200]

overhead:
  position: {x_m: -0.80, y_m: -1.80, z_m: 2.90}
  look_at: {x_m: 1.10, y_m: 1.17, z_m: 0.0}
