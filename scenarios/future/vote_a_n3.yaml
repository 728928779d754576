# Issue 17, item 2: vote_a_n2 (Experiment A, the 1.257 m box) with three robots.
extends: vote_a_n2.yaml

robots:
  - id: 0
    pose: {x_m: 1.3, y_m: 0.1206, theta_deg: 90}
    top_led: [40, 40, 255]
  - id: 1
    pose: {x_m: 1.8, y_m: 0.1206, theta_deg: 90}
    top_led: [255, 40, 200]
  - id: 2
    pose: {x_m: 2.3, y_m: 0.1206, theta_deg: 90}
    top_led: [255, 220, 40]

experiment:
  name: vote_a_n3
