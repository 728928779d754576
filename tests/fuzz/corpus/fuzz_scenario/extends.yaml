extends: arena1.yaml
box:
  pose: {x_m: 1.0, y_m: 0.5}
