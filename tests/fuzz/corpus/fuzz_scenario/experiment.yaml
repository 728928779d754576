arena: {name: a, width_m: 6.706, length_m: 2.438, walls: false}
floor:
  patches: [{area: {x_min_m: 0, y_min_m: 0, x_max_m: 1, y_max_m: 1}, mu: 0.5}]
  bumps: [{centre: {x_m: 2, y_m: 1}, radius_m: 0.03, hold_force_n: 1}]
box:
  pose: {x_m: 1, y_m: 1, theta_deg: 45}
  markers: {kind: cube, size_m: 0.114, inset_m: 0.05, on_top: false, on_sides: yes}
experiment:
  name: e
  trials: 3
  seed: 42
  stop: {kind: centroid_within_px, within_px: 40, or_touches: false}
  randomise:
    box_x_m: [0.5, 2.0]
    box_theta_deg: [-45, 45]
    dock_robots_behind_box: true
timing: {physics_hz: 100, control_hz: 20}
