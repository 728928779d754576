--set robots.0.pose.x_m=1.5
robots:
  - id: 0
    pose: {x_m: 1, y_m: 1, theta_deg: 30}
