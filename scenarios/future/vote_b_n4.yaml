# Issue 17, item 2: vote_b_n2 (Experiment B, the 1.257 m box) with four robots.
extends: vote_b_n2.yaml

robots:
  - id: 0
    pose: {x_m: 1.2, y_m: 0.3186, theta_deg: 90}
    top_led: [40, 40, 255]
  - id: 1
    pose: {x_m: 1.6, y_m: 0.3186, theta_deg: 90}
    top_led: [255, 40, 200]
  - id: 2
    pose: {x_m: 2.0, y_m: 0.3186, theta_deg: 90}
    top_led: [255, 220, 40]
  - id: 3
    pose: {x_m: 2.4, y_m: 0.3186, theta_deg: 90}
    top_led: [40, 230, 255]

experiment:
  name: vote_b_n4
